//! The records of an MCAP data section, walked in place: each record is an opcode, a u64
//! length and its body, and a chunk's records are its body's, decompressed whole into one
//! reused buffer. Nothing is copied per record, which is what makes reading a bag as fast as
//! reading its numbers from CSV; the mcap crate still parses the schema and channel records
//! and the summary.

use std::collections::BTreeMap;
use std::io::Read;

use mcap::records::op;

use crate::error::{BagError, BagProblem};

/// The largest chunk decompressed, 256 MiB: a corrupt size or a decompression bomb cannot
/// make us allocate more (real recorders write chunks of a few MiB; rosbag2's default is
/// 768 KiB), and memory stays bounded by one chunk.
pub(crate) const MAX_CHUNK: u64 = 1 << 28;

/// Walks the records of `piece` (a run of whole records: the data section after the magic,
/// or chunk records one after another), which starts at byte `base` of the file, chunks
/// unpacked by `unpacker`, up to the data end record, calling `each` with each record's
/// opcode and body. An error of the container (a record that runs past its end, a chunk that
/// does not unpack, a message record too short) names the byte its record starts at (the
/// chunk's, for a record inside one).
pub fn walk(
    unpacker: &mut Unpacker,
    (base, piece): (usize, &[u8]),
    mut each: impl FnMut(u8, &[u8]) -> Result<(), BagError>,
) -> Result<(), BagError> {
    let mut at = 0;
    loop {
        let start = at;
        let located = |e: BagError| e.at_record((base + start) as u64);
        // `each`'s own errors are the messages' (located by topic and message), but for
        // the container's (a message record too short).
        let container_located = |e: BagError| match e.problem {
            BagProblem::Container(_) => located(e),
            _ => e,
        };
        let Some((opcode, body)) = next(piece, &mut at, "file").map_err(located)? else {
            return Ok(());
        };
        match opcode {
            op::DATA_END => return Ok(()),
            op::CHUNK => {
                let records = unpacker.unpack(body).map_err(located)?;
                let mut inner = 0;
                while let Some((opcode, body)) =
                    next(records, &mut inner, "chunk").map_err(located)?
                {
                    each(opcode, body).map_err(container_located)?;
                }
            }
            _ => each(opcode, body).map_err(container_located)?,
        }
    }
}

/// The messages of `piece` (as [`walk`] reads it, with the byte it starts at) on the
/// channels `wanted` picks, each with its slot, log time and data, in file order.
pub fn messages<S: Copy>(
    unpacker: &mut Unpacker,
    piece: (usize, &[u8]),
    wanted: &BTreeMap<u16, S>,
    mut each: impl FnMut(S, u64, &[u8]) -> Result<(), BagError>,
) -> Result<(), BagError> {
    walk(unpacker, piece, |opcode, body| {
        if opcode == op::MESSAGE {
            let (id, t, data) = message(body)?;
            if let Some(&slot) = wanted.get(&id) {
                each(slot, t, data)?;
            }
        }
        Ok(())
    })
}

/// `data` (a data section after the magic) cut at record boundaries into runs of whole
/// records of at least `size` bytes each (the last may be shorter), up to its data end record,
/// so that runs can be read apart, each by [`walk`]. A record that runs past the end stays
/// in the last run, for its walk to report.
pub fn runs(data: &[u8], size: usize) -> Vec<&[u8]> {
    let mut runs = Vec::new();
    let (mut start, mut at) = (0, 0);
    loop {
        let before = at;
        match next(data, &mut at, "file") {
            Ok(Some((op::DATA_END, _))) => {
                at = before;
                break;
            }
            Ok(Some(_)) => {
                if at - start >= size {
                    runs.push(&data[start..at]);
                    start = at;
                }
            }
            Ok(None) => break,
            Err(_) => {
                at = data.len();
                break;
            }
        }
    }
    if at > start {
        runs.push(&data[start..at]);
    }
    runs
}

/// The record at `*at` in `bytes`, moving `*at` past it; None at the end.
fn next<'b>(
    bytes: &'b [u8],
    at: &mut usize,
    within: &str,
) -> Result<Option<(u8, &'b [u8])>, BagError> {
    let Some(rest) = bytes.get(*at..).filter(|r| !r.is_empty()) else {
        return Ok(None);
    };
    let past = || {
        BagError::new(BagProblem::Container(format!(
            "a record runs past the end of its {within}"
        )))
    };
    let head = rest.get(..9).ok_or_else(past)?;
    let len = u64::from_le_bytes(head[1..9].try_into().expect("8 bytes"));
    let body = usize::try_from(len)
        .ok()
        .and_then(|len| rest.get(9..9usize.checked_add(len)?))
        .ok_or_else(past)?;
    *at += 9 + body.len();
    Ok(Some((head[0], body)))
}

/// Decompresses chunks into one buffer, reused: one per thread reading, so memory is one
/// chunk per thread.
#[derive(Default)]
pub struct Unpacker {
    buffer: Vec<u8>,
    zstd: Option<zstd::bulk::Decompressor<'static>>,
}

impl Unpacker {
    /// The records of a chunk record's `body`.
    fn unpack<'b>(&'b mut self, body: &'b [u8]) -> Result<&'b [u8], BagError> {
        let bad = |what: &str| BagError::new(BagProblem::Container(format!("a chunk {what}")));
        // message_start_time u64, message_end_time u64, uncompressed_size u64,
        // uncompressed_crc u32, compression (u32 length, UTF-8), records (u64 length, bytes).
        let fixed = body
            .get(..32)
            .ok_or_else(|| bad("shorter than its header"))?;
        let size = u64::from_le_bytes(fixed[16..24].try_into().expect("8 bytes"));
        let crc = u32::from_le_bytes(fixed[24..28].try_into().expect("4 bytes"));
        let name_len = u32::from_le_bytes(fixed[28..32].try_into().expect("4 bytes")) as usize;
        let name = body
            .get(32..32 + name_len)
            .ok_or_else(|| bad("shorter than its header"))?;
        let after = 32 + name_len;
        let records_len = body
            .get(after..after + 8)
            .map(|b| u64::from_le_bytes(b.try_into().expect("8 bytes")))
            .ok_or_else(|| bad("shorter than its header"))?;
        let records = usize::try_from(records_len)
            .ok()
            .and_then(|n| body.get(after + 8..(after + 8).checked_add(n)?))
            .ok_or_else(|| bad("whose records run past its end"))?;
        // A CRC of 0 means none was written (MCAP's rule).
        let check = |bytes: &[u8]| -> Result<(), BagError> {
            let found = crc32fast::hash(bytes);
            if crc != 0 && found != crc {
                return Err(bad(&format!(
                    "whose records do not match its checksum (CRC-32 {found:#010x}, the chunk \
                     says {crc:#010x}): the file is damaged"
                )));
            }
            Ok(())
        };
        if name.is_empty() {
            check(records)?;
            return Ok(records);
        }
        if size > MAX_CHUNK {
            return Err(bad(&format!(
                "of {size} bytes uncompressed, beyond {MAX_CHUNK}"
            )));
        }
        let size = size as usize;
        self.buffer.clear();
        self.buffer.reserve(size);
        let failed = |e: std::io::Error| bad(&format!("that does not decompress: {e}"));
        match name {
            b"zstd" => {
                let zstd = match &mut self.zstd {
                    Some(z) => z,
                    None => self
                        .zstd
                        .insert(zstd::bulk::Decompressor::new().map_err(failed)?),
                };
                zstd.decompress_to_buffer(records, &mut self.buffer)
                    .map_err(failed)?;
            }
            b"lz4" => {
                lz4::Decoder::new(records)
                    .map_err(failed)?
                    .take(size as u64 + 1)
                    .read_to_end(&mut self.buffer)
                    .map_err(failed)?;
            }
            other => {
                return Err(BagError::new(BagProblem::Compression {
                    codec: String::from_utf8_lossy(other).into_owned(),
                }));
            }
        }
        if self.buffer.len() != size {
            return Err(bad(&format!(
                "that decompresses to {} bytes, not the {size} it says",
                self.buffer.len()
            )));
        }
        check(&self.buffer)?;
        Ok(&self.buffer)
    }
}

/// A message record's channel, log time and data.
pub fn message(body: &[u8]) -> Result<(u16, u64, &[u8]), BagError> {
    // channel_id u16, sequence u32, log_time u64, publish_time u64, then the data.
    if body.len() < 22 {
        return Err(BagError::new(BagProblem::Container(format!(
            "a message record of {} bytes, shorter than a message header (22)",
            body.len()
        ))));
    }
    let id = u16::from_le_bytes([body[0], body[1]]);
    let log_time = u64::from_le_bytes(body[6..14].try_into().expect("8 bytes"));
    Ok((id, log_time, &body[22..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(opcode: u8, body: &[u8]) -> Vec<u8> {
        let mut out = vec![opcode];
        out.extend_from_slice(&(body.len() as u64).to_le_bytes());
        out.extend_from_slice(body);
        out
    }

    fn chunk(codec: &str, records: &[u8], stored: &[u8]) -> Vec<u8> {
        chunk_with_crc(codec, records, stored, 0)
    }

    fn chunk_with_crc(codec: &str, records: &[u8], stored: &[u8], crc: u32) -> Vec<u8> {
        let mut body = vec![0; 16];
        body.extend_from_slice(&(records.len() as u64).to_le_bytes());
        body.extend_from_slice(&crc.to_le_bytes());
        body.extend_from_slice(&(codec.len() as u32).to_le_bytes());
        body.extend_from_slice(codec.as_bytes());
        body.extend_from_slice(&(stored.len() as u64).to_le_bytes());
        body.extend_from_slice(stored);
        record(op::CHUNK, &body)
    }

    /// The byte the tests' pieces start at in their (imagined) file.
    const BASE: usize = 100;

    fn opcodes(bytes: &[u8]) -> Result<Vec<(u8, usize)>, BagError> {
        let mut seen = Vec::new();
        walk(&mut Unpacker::default(), (BASE, bytes), |op, body| {
            seen.push((op, body.len()));
            Ok(())
        })?;
        Ok(seen)
    }

    #[test]
    fn chunks_of_every_codec_are_unpacked_and_data_end_ends() {
        let inner = [record(op::MESSAGE, &[0; 30]), record(op::CHANNEL, &[1; 5])].concat();
        let zstd = zstd::bulk::compress(&inner, 3).unwrap();
        let mut lz4 = lz4::EncoderBuilder::new().build(Vec::new()).unwrap();
        std::io::Write::write_all(&mut lz4, &inner).unwrap();
        let lz4 = lz4.finish().0;
        let file = [
            record(op::SCHEMA, &[2; 3]),
            chunk("", &inner, &inner),
            chunk("zstd", &inner, &zstd),
            chunk("lz4", &inner, &lz4),
            record(op::DATA_END, &[0; 4]),
            record(op::FOOTER, &[0; 20]),
        ]
        .concat();
        let inner_ops = [(op::MESSAGE, 30), (op::CHANNEL, 5)];
        let want: Vec<(u8, usize)> = std::iter::once((op::SCHEMA, 3))
            .chain(inner_ops.iter().copied().cycle().take(6))
            .collect();
        assert_eq!(opcodes(&file).unwrap(), want);
    }

    /// A chunk's records must match its CRC-32 (0: none written), the error at the byte the
    /// chunk starts; a bomb's size is refused before anything is decompressed.
    #[test]
    fn checksums_are_checked_and_huge_chunks_refused() {
        let inner = record(op::MESSAGE, &[5; 30]);
        let mut flipped = inner.clone();
        flipped[20] ^= 1;
        let crc = crc32fast::hash(&inner);
        let zstd = zstd::bulk::compress(&flipped, 3).unwrap();
        assert!(opcodes(&chunk_with_crc("", &inner, &inner, crc)).is_ok());
        assert!(opcodes(&chunk_with_crc("", &flipped, &flipped, 0)).is_ok());
        let good = chunk_with_crc("", &inner, &inner, crc);
        for damaged in [
            chunk_with_crc("", &flipped, &flipped, crc),
            chunk_with_crc("zstd", &flipped, &zstd, crc),
        ] {
            let e = opcodes(&[good.clone(), damaged].concat())
                .unwrap_err()
                .to_string();
            assert!(e.contains("do not match its checksum"), "{e}");
            let at = format!("the record at byte {}:", BASE + good.len());
            assert!(e.contains(&at), "{e}");
        }
        let mut bomb = chunk("zstd", &inner, &zstd);
        // The uncompressed size, after the two times.
        bomb[9 + 16..9 + 24].copy_from_slice(&(MAX_CHUNK + 1).to_le_bytes());
        let e = opcodes(&bomb).unwrap_err().to_string();
        assert!(e.contains("beyond 268435456"), "{e}");
    }

    #[test]
    fn damage_is_an_error_not_a_panic() {
        let inner = record(op::MESSAGE, &[0; 30]);
        let cases = [
            chunk("brotli", &inner, &inner),
            chunk("zstd", &inner, b"not zstd at all"),
            chunk("", &inner, &inner[..20]),
            record(op::MESSAGE, &[0; 30])[..20].to_vec(),
        ];
        for (k, case) in cases.iter().enumerate() {
            let e = opcodes(case).unwrap_err();
            assert_eq!(e.record_at(), Some(BASE as u64), "{e}");
            if k == 0 {
                assert_eq!(
                    e.problem,
                    BagProblem::Compression {
                        codec: "brotli".into()
                    }
                );
            }
        }
        assert!(message(&[0; 21]).is_err());
        // A message record too short, inside a chunk after another record: at the chunk.
        let short = chunk(
            "",
            &record(op::MESSAGE, &[0; 10]),
            &record(op::MESSAGE, &[0; 10]),
        );
        let file = [record(op::SCHEMA, &[2; 3]), short].concat();
        let wanted = BTreeMap::from([(0u16, ())]);
        let e = messages(
            &mut Unpacker::default(),
            (BASE, &file),
            &wanted,
            |_, _, _| Ok(()),
        )
        .unwrap_err();
        assert_eq!(e.record_at(), Some((BASE + 9 + 3) as u64), "{e}");
        assert!(
            e.to_string().contains("shorter than a message header"),
            "{e}"
        );
        let mut body = vec![7, 0, 1, 0, 0, 0];
        body.extend_from_slice(&42u64.to_le_bytes());
        body.extend_from_slice(&[0; 8]);
        body.push(9);
        assert_eq!(message(&body).unwrap(), (7, 42, &[9u8][..]));
    }
}
