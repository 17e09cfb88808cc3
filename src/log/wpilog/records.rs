//! The container: the header, the records one after another, and the control records that
//! start and finish entries. Nothing here looks inside a data record's payload.

use std::collections::HashMap;

use crate::error::{WpilogError, WpilogProblem};

/// The magic at a data log's start.
const MAGIC: &[u8; 6] = b"WPILOG";
/// The one version read: 1.0.
const VERSION: u16 = 0x0100;
/// The bytes of the fixed part of the header: magic, version, extra header's length.
const FIXED_HEADER: usize = 12;

/// Where the records start, after the header of the log in `bytes`.
pub(super) fn records_start(bytes: &[u8]) -> Result<usize, WpilogError> {
    if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
        return Err(WpilogError::at(0, WpilogProblem::BadMagic));
    }
    let truncated = |needed: usize| {
        WpilogError::at(
            0,
            WpilogProblem::Truncated {
                needed: needed as u64,
                available: bytes.len() as u64,
            },
        )
    };
    if bytes.len() < FIXED_HEADER {
        return Err(truncated(FIXED_HEADER));
    }
    let version = u16::from_le_bytes([bytes[6], bytes[7]]);
    if version != VERSION {
        return Err(WpilogError::at(
            6,
            WpilogProblem::UnsupportedVersion { version },
        ));
    }
    let extra = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize;
    let start = FIXED_HEADER.saturating_add(extra);
    if bytes.len() < start {
        return Err(truncated(start));
    }
    Ok(start)
}

/// One record: its entry id, timestamp (µs) and payload.
#[derive(Debug, Clone, Copy)]
pub(super) struct Record<'a> {
    /// Byte offset of the record's header in the file.
    pub offset: usize,
    /// Its entry id (0: a control record).
    pub id: u32,
    /// Its timestamp, µs.
    pub micros: u64,
    /// Its payload.
    pub payload: &'a [u8],
}

/// The file ends inside the record at `offset`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Cut {
    /// Byte offset of the record cut off.
    pub offset: usize,
    /// Bytes the record needs from there.
    pub needed: u64,
    /// Bytes the file has from there.
    pub available: u64,
}

impl Cut {
    /// The cut as an error.
    pub fn error(self) -> WpilogError {
        WpilogError::at(
            self.offset as u64,
            WpilogProblem::Truncated {
                needed: self.needed,
                available: self.available,
            },
        )
    }
}

/// The records of a log, one after another, from `pos` on.
pub(super) struct Records<'a> {
    bytes: &'a [u8],
    pos: usize,
}

/// The low `len` (1 to 8) bytes of a word.
#[inline]
fn mask(len: usize) -> u64 {
    if len >= 8 {
        u64::MAX
    } else {
        (1u64 << (8 * len)) - 1
    }
}

/// The little-endian unsigned integer of the `len` (1 to 8) bytes at `at` of `bytes`, which
/// the caller has checked are there.
#[inline]
fn uint(bytes: &[u8], at: usize, len: usize) -> u64 {
    if let Some(eight) = bytes.get(at..at + 8) {
        // One unaligned load and a mask: the fast path for every record not at the very end.
        let word = u64::from_le_bytes(eight.try_into().expect("8 bytes"));
        if len == 8 {
            word
        } else {
            word & ((1u64 << (8 * len)) - 1)
        }
    } else {
        bytes[at..at + len]
            .iter()
            .rev()
            .fold(0u64, |acc, &b| (acc << 8) | u64::from(b))
    }
}

impl<'a> Records<'a> {
    /// The records of `bytes` from `pos`, the first record's offset.
    pub fn new(bytes: &'a [u8], pos: usize) -> Records<'a> {
        Records { bytes, pos }
    }

    /// The next record's offset.
    pub fn pos(&self) -> usize {
        self.pos
    }

    /// The next record; `Ok(None)` at the end of the file, `Err` when the file ends inside
    /// a record (every record before it is whole).
    #[inline(always)]
    pub fn next_record(&mut self) -> Result<Option<Record<'a>>, Cut> {
        let bytes = self.bytes;
        let offset = self.pos;
        let available = (bytes.len() - offset) as u64;
        let Some(&lengths) = bytes.get(offset) else {
            return Ok(None);
        };
        let id_len = usize::from(lengths & 0b11) + 1;
        let size_len = usize::from((lengths >> 2) & 0b11) + 1;
        let time_len = usize::from((lengths >> 4) & 0b111) + 1;
        let head = 1 + id_len + size_len + time_len;
        if bytes.len() - offset < head {
            return Err(Cut {
                offset,
                needed: head as u64,
                available,
            });
        }
        let (id, size, micros) = match bytes.get(offset + 1..offset + 17) {
            // The longest header is 17 bytes: two unaligned loads read every field.
            Some(fields) => {
                let word =
                    |at: usize| u64::from_le_bytes(fields[at..at + 8].try_into().expect("8 bytes"));
                let ids_and_size = word(0);
                let id = ids_and_size & mask(id_len);
                let size = (ids_and_size >> (8 * id_len)) & mask(size_len);
                let micros = word(id_len + size_len) & mask(time_len);
                (id as u32, size as usize, micros)
            }
            None => (
                uint(bytes, offset + 1, id_len) as u32,
                uint(bytes, offset + 1 + id_len, size_len) as usize,
                uint(bytes, offset + 1 + id_len + size_len, time_len),
            ),
        };
        let start = offset + head;
        if bytes.len() - start < size {
            return Err(Cut {
                offset,
                needed: (head + size) as u64,
                available,
            });
        }
        self.pos = start + size;
        Ok(Some(Record {
            offset,
            id,
            micros,
            payload: &bytes[start..start + size],
        }))
    }
}

/// A control record (entry id 0).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) enum Control<'a> {
    /// An entry starts: its id, name and type.
    Start {
        /// The id its records use.
        id: u32,
        /// Its name.
        name: &'a str,
        /// Its type string.
        kind: &'a str,
    },
    /// An entry's id is no longer valid.
    Finish {
        /// The id.
        id: u32,
    },
    /// An entry's metadata changes (ignored: it carries nothing the reader needs).
    Metadata,
}

/// Reads a control record's fields in order.
struct Fields<'a> {
    payload: &'a [u8],
    pos: usize,
}

impl<'a> Fields<'a> {
    fn u32(&mut self, what: &str) -> Result<u32, WpilogProblem> {
        let four = self
            .payload
            .get(self.pos..self.pos + 4)
            .ok_or_else(|| bad(format!("it ends before its {what}")))?;
        self.pos += 4;
        Ok(u32::from_le_bytes(four.try_into().expect("4 bytes")))
    }

    fn text(&mut self, what: &str) -> Result<&'a str, WpilogProblem> {
        let len = self.u32(what)? as usize;
        let raw = self
            .payload
            .get(self.pos..self.pos.saturating_add(len))
            .ok_or_else(|| bad(format!("its {what} runs past its end")))?;
        self.pos += len;
        std::str::from_utf8(raw).map_err(|_| bad(format!("its {what} is not UTF-8")))
    }
}

fn bad(why: String) -> WpilogProblem {
    WpilogProblem::BadControl { why }
}

/// The control record whose payload is `payload`.
pub(super) fn control(payload: &[u8]) -> Result<Control<'_>, WpilogProblem> {
    let Some(&kind) = payload.first() else {
        return Err(bad("it is empty".into()));
    };
    let mut fields = Fields { payload, pos: 1 };
    match kind {
        0 => {
            let id = fields.u32("entry id")?;
            let name = fields.text("name")?;
            let kind = fields.text("type")?;
            let _metadata = fields.text("metadata")?;
            Ok(Control::Start { id, name, kind })
        }
        1 => Ok(Control::Finish {
            id: fields.u32("entry id")?,
        }),
        2 => Ok(Control::Metadata),
        other => Err(bad(format!("unknown control record type {other}"))),
    }
}

/// Which started entry (an index into the file's starts, in order) each entry id names now.
#[derive(Debug, Default)]
pub(super) struct Ids {
    /// Ids below [`DENSE`], by index: `u32::MAX` for none (WPILib numbers entries from 1).
    dense: Vec<u32>,
    /// Any larger id.
    sparse: HashMap<u32, u32>,
}

/// Ids stored in a plain vector rather than the map.
const DENSE: u32 = 1 << 16;
const NONE: u32 = u32::MAX;

impl Ids {
    /// The started entry `id` names now.
    #[inline]
    pub fn get(&self, id: u32) -> Option<u32> {
        if id < DENSE {
            match self.dense.get(id as usize) {
                Some(&k) if k != NONE => Some(k),
                _ => None,
            }
        } else {
            self.sparse.get(&id).copied()
        }
    }

    /// `id` names started entry `k` from now on.
    pub fn start(&mut self, id: u32, k: u32) {
        if id < DENSE {
            let i = id as usize;
            if self.dense.len() <= i {
                self.dense.resize(i + 1, NONE);
            }
            self.dense[i] = k;
        } else {
            self.sparse.insert(id, k);
        }
    }

    /// `id` names nothing from now on; whether it named an entry.
    pub fn finish(&mut self, id: u32) -> bool {
        if id < DENSE {
            match self.dense.get_mut(id as usize) {
                Some(k) if *k != NONE => {
                    *k = NONE;
                    true
                }
                _ => false,
            }
        } else {
            self.sparse.remove(&id).is_some()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_specs_example_record_reads_back() {
        // datalog.adoc: an int64 record, id 1, value 3, at 1 s.
        let bytes = [0x20, 0x01, 0x08, 0x40, 0x42, 0x0f, 3, 0, 0, 0, 0, 0, 0, 0];
        let mut records = Records::new(&bytes, 0);
        let r = records.next_record().unwrap().unwrap();
        assert_eq!((r.id, r.micros, r.payload.len()), (1, 1_000_000, 8));
        assert_eq!(r.payload[0], 3);
        assert!(records.next_record().unwrap().is_none());
    }

    #[test]
    fn the_specs_example_start_record_reads_back() {
        let payload = [
            0x00, 0x01, 0, 0, 0, 0x04, 0, 0, 0, b't', b'e', b's', b't', 0x05, 0, 0, 0, b'i', b'n',
            b't', b'6', b'4', 0, 0, 0, 0,
        ];
        assert_eq!(
            control(&payload).unwrap(),
            Control::Start {
                id: 1,
                name: "test",
                kind: "int64"
            }
        );
        assert_eq!(
            control(&[1, 1, 0, 0, 0]).unwrap(),
            Control::Finish { id: 1 }
        );
        assert!(matches!(
            control(&payload[..12]),
            Err(WpilogProblem::BadControl { .. })
        ));
    }

    #[test]
    fn a_record_cut_short_is_a_cut_at_its_offset() {
        let bytes = [0x20, 0x01, 0x08, 0x40, 0x42, 0x0f, 3, 0, 0];
        let cut = Records::new(&bytes, 0).next_record().unwrap_err();
        assert_eq!(
            cut,
            Cut {
                offset: 0,
                needed: 14,
                available: 9
            }
        );
        let cut = Records::new(&bytes[..3], 0).next_record().unwrap_err();
        assert_eq!((cut.needed, cut.available), (6, 3));
    }

    #[test]
    fn the_header_is_checked() {
        let good = [
            b'W', b'P', b'I', b'L', b'O', b'G', 0, 1, 2, 0, 0, 0, b'h', b'i',
        ];
        assert_eq!(records_start(&good).unwrap(), 14);
        assert_eq!(
            records_start(b"WPILOX\0\x01\0\0\0\0").unwrap_err().problem,
            WpilogProblem::BadMagic
        );
        assert_eq!(
            records_start(b"WPILOG\0\x02\0\0\0\0").unwrap_err().problem,
            WpilogProblem::UnsupportedVersion { version: 0x0200 }
        );
        assert!(matches!(
            records_start(&good[..13]).unwrap_err().problem,
            WpilogProblem::Truncated { needed: 14, .. }
        ));
    }

    #[test]
    fn ids_map_and_unmap() {
        let mut ids = Ids::default();
        ids.start(3, 0);
        ids.start(1 << 20, 1);
        assert_eq!(
            (ids.get(3), ids.get(1 << 20), ids.get(2)),
            (Some(0), Some(1), None)
        );
        assert!(ids.finish(3) && !ids.finish(3) && ids.finish(1 << 20));
        assert_eq!(ids.get(3), None);
    }
}
