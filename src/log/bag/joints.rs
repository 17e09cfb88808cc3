//! A sensor_msgs/msg/JointState read into buffers reused from message to message: the joint
//! names appended to one string, the arrays refilled in place. A bag's JointStates are most of
//! its messages at 100 Hz or more, so this is the hot path of reading a bag, read by hand
//! rather than through serde (the field order is that of [`super::messages::JointState`]):
//! allocating each name and array per message cost a third of the reading, and serde's
//! per-element calls and UTF-8 checks of the same names in every message half of the rest.
//! Every result and error is the one `cdr::decode::<JointState>` gives (a test checks it on
//! damaged messages).

use super::cdr::{self, Endian};
use crate::error::BagProblem;

/// One JointState's numbers, its names kept in one string.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Joints {
    /// Header stamp, ns.
    pub stamp: i64,
    /// The names, one after another.
    text: String,
    /// Where each name ends in `text`.
    ends: Vec<usize>,
    /// The previous message's names and their ends, to tell whether these are the same.
    previous: (String, Vec<usize>),
    /// The raw bytes of the frame id and names `text` was read from (empty when none were):
    /// a message with the same bytes has the same, already checked, names.
    raw_names: Vec<u8>,
    /// Whether this message names the same joints, in the same order, as the previous one
    /// read (so indices found by name still hold).
    pub same_names: bool,
    /// Positions, one per joint, or empty.
    pub position: Vec<f64>,
    /// Velocities.
    pub velocity: Vec<f64>,
    /// Efforts.
    pub effort: Vec<f64>,
}

impl Joints {
    /// The joint names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        let starts = std::iter::once(0).chain(self.ends.iter().copied());
        starts.zip(&self.ends).map(|(a, &b)| &self.text[a..b])
    }

    /// How many joints the message names.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// The index of joint `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names().position(|n| n == name)
    }

    /// Decodes one JointState's CDR bytes into `self`.
    pub fn read(&mut self, data: &[u8]) -> Result<(), BagProblem> {
        let (endian, bytes) = cdr::encapsulated(data)?;
        let mut body = Body {
            bytes,
            at: 0,
            big: endian == Endian::Big,
            length: data.len(),
        };
        let sec = body.u32()? as i32;
        let nanosec = body.u32()?;
        self.stamp = i64::from(sec) * 1_000_000_000 + i64::from(nanosec);
        // The frame id and the names, from the same offset in every message (the stamp's 8
        // bytes): equal bytes are equal names, and their padding is the same.
        let from = body.at;
        let unchanged = {
            let mut scan = body.clone();
            skip_names(&mut scan).is_ok() && bytes[from..scan.at] == self.raw_names[..] && {
                body = scan;
                true
            }
        };
        if unchanged {
            self.same_names = true;
        } else {
            self.raw_names.clear();
            std::mem::swap(&mut self.text, &mut self.previous.0);
            std::mem::swap(&mut self.ends, &mut self.previous.1);
            self.text.clear();
            self.ends.clear();
            self.read_names(&mut body)?;
            self.same_names = self.text == self.previous.0 && self.ends == self.previous.1;
            self.raw_names.extend_from_slice(&bytes[from..body.at]);
        }
        for array in [&mut self.position, &mut self.velocity, &mut self.effort] {
            body.floats(array)?;
        }
        Ok(())
    }

    /// The frame id (checked, dropped) and the names (checked, appended to `text`).
    fn read_names(&mut self, body: &mut Body) -> Result<(), BagProblem> {
        utf8(body.string()?)?;
        let count = body.u32()?;
        for _ in 0..count {
            self.text.push_str(utf8(body.string()?)?);
            self.ends.push(self.text.len());
        }
        Ok(())
    }
}

/// Moves past the frame id and the names, unchecked.
fn skip_names(body: &mut Body) -> Result<(), BagProblem> {
    body.string()?;
    for _ in 0..body.u32()? {
        body.string()?;
    }
    Ok(())
}

/// A string's bytes as text, or the error the CDR crate gives.
fn utf8(bytes: &[u8]) -> Result<&str, BagProblem> {
    std::str::from_utf8(bytes)
        .map_err(|e| BagProblem::BadMessage(cdr_encoding::Error::BadUTF8(e).to_string()))
}

/// A CDR body read in place, XCDR1 alignment (each primitive on a multiple of its size)
/// counted from the body's start.
#[derive(Debug, Clone)]
struct Body<'a> {
    bytes: &'a [u8],
    /// The next byte to read.
    at: usize,
    /// Big endian (CDR_BE), else little.
    big: bool,
    /// The whole message's length, for the error when it ends too soon.
    length: usize,
}

impl<'a> Body<'a> {
    /// The next `n` bytes.
    fn take(&mut self, n: usize) -> Result<&'a [u8], BagProblem> {
        let Some(bytes) = self
            .at
            .checked_add(n)
            .and_then(|end| self.bytes.get(self.at..end))
        else {
            // Built only when it is the error: building and dropping one at every field
            // (`ok_or`) cost 6 % of a bag's reading.
            return Err(BagProblem::TooShort {
                length: self.length as u64,
            });
        };
        self.at += n;
        Ok(bytes)
    }

    /// Skips the padding up to a multiple of `size`.
    fn align(&mut self, size: usize) -> Result<(), BagProblem> {
        let pad = (size - self.at % size) % size;
        self.take(pad).map(drop)
    }

    /// A uint32 (or the bits of an int32).
    fn u32(&mut self) -> Result<u32, BagProblem> {
        self.align(4)?;
        let b: [u8; 4] = self.take(4)?.try_into().expect("4 bytes");
        Ok(if self.big {
            u32::from_be_bytes(b)
        } else {
            u32::from_le_bytes(b)
        })
    }

    /// A string's bytes, without its terminating NUL (the length counts it; a length of 0,
    /// which some writers send for "", has none).
    fn string(&mut self) -> Result<&'a [u8], BagProblem> {
        let n = self.u32()? as usize;
        let bytes = self.take(n)?;
        Ok(bytes.split_last().map_or(bytes, |(_, text)| text))
    }

    /// A float64[] into `out`, refilled.
    fn floats(&mut self, out: &mut Vec<f64>) -> Result<(), BagProblem> {
        out.clear();
        let n = self.u32()? as usize;
        if n == 0 {
            // No element, so no alignment to 8 either.
            return Ok(());
        }
        self.align(8)?;
        let bytes = self.take(n.saturating_mul(8))?;
        let words = bytes
            .chunks_exact(8)
            .map(|w| <[u8; 8]>::try_from(w).expect("8 bytes"));
        if self.big {
            out.extend(words.map(f64::from_be_bytes));
        } else {
            out.extend(words.map(f64::from_le_bytes));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::log::bag::messages::{Header, JointState, Time};
    use proptest::prelude::*;

    proptest! {
        /// The reused buffers read what the plain struct reads, message after message, each
        /// of its own length.
        #[test]
        fn reads_as_the_struct_does(messages in proptest::collection::vec(
            (any::<i32>(), proptest::collection::vec(("[a-z_0-9]{0,9}", any::<f64>(), any::<f64>()), 0..5), any::<bool>()), 1..6)) {
            let mut joints = Joints::default();
            let mut bytes = Vec::new();
            let mut previous: Vec<String> = Vec::new();
            for (sec, js, effort) in messages {
                let m = JointState {
                    header: Header { stamp: Time { sec, nanosec: 7 }, frame_id: "base".into() },
                    name: js.iter().map(|j| j.0.clone()).collect(),
                    position: js.iter().map(|j| j.1).collect(),
                    velocity: js.iter().map(|j| j.2).collect(),
                    effort: if effort { js.iter().map(|j| -j.1).collect() } else { vec![] },
                };
                cdr::encode(&m, &mut bytes).unwrap();
                joints.read(&bytes).unwrap();
                prop_assert_eq!(joints.stamp, m.header.stamp.ns());
                prop_assert_eq!(joints.names().collect::<Vec<_>>(), m.name.iter().map(String::as_str).collect::<Vec<_>>());
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                prop_assert_eq!(bits(&joints.position), bits(&m.position));
                prop_assert_eq!(bits(&joints.velocity), bits(&m.velocity));
                prop_assert_eq!(bits(&joints.effort), bits(&m.effort));
                prop_assert_eq!(joints.len(), m.name.len());
                if joints.same_names {
                    prop_assert_eq!(&previous, &m.name);
                }
                previous = m.name.clone();
                for (i, n) in m.name.iter().enumerate() {
                    prop_assert!(joints.index(n).is_some_and(|k| m.name[k] == *n && k <= i));
                }
                // The last byte is always an effort length's or an effort's.
                prop_assert!(joints.read(&bytes[..bytes.len() - 1]).is_err());
            }
        }
    }

    /// A message's stamp, names and the bits of its arrays (NaN compares equal to itself).
    type Read = Result<(i64, Vec<String>, [Vec<u64>; 3]), BagProblem>;

    /// The same message read by hand and by serde (the plain struct).
    fn both(joints: &mut Joints, bytes: &[u8]) -> (Read, Read) {
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let by_hand = joints.read(bytes).map(|()| {
            let names = joints.names().map(str::to_string).collect();
            let arrays = [&joints.position, &joints.velocity, &joints.effort].map(|a| bits(a));
            (joints.stamp, names, arrays)
        });
        let by_serde = cdr::decode::<JointState>(bytes).map(|m| {
            let arrays = [&m.position, &m.velocity, &m.effort].map(|a| bits(a));
            (m.header.stamp.ns(), m.name, arrays)
        });
        (by_hand, by_serde)
    }

    proptest! {
        /// Damaged messages (bytes changed, cut, in either byte order) read by hand give what
        /// serde gives: the same numbers and names, or the same error; a message after a
        /// damaged one is read whole, and its names told the same as the last whole one's
        /// only when they are.
        #[test]
        fn damaged_messages_read_as_serde_reads_them(
            names in proptest::collection::vec("[a-c]{0,3}", 0..4),
            frame in "[a-z]{0,6}",
            big in any::<bool>(),
            damage in proptest::collection::vec((any::<proptest::sample::Index>(), any::<u8>()), 0..3),
            cut in any::<proptest::sample::Index>(),
        ) {
            let m = JointState {
                header: Header { stamp: Time { sec: -3, nanosec: 9 }, frame_id: frame },
                position: names.iter().map(|_| 1.5).collect(),
                velocity: vec![],
                effort: names.iter().map(|_| -2.0).collect(),
                name: names,
            };
            let mut bytes = Vec::new();
            cdr::encode(&m, &mut bytes).unwrap();
            if big {
                bytes = to_big_endian(&m);
            }
            let mut joints = Joints::default();
            let (hand, serde) = both(&mut joints, &bytes);
            prop_assert_eq!(&hand, &serde);
            let mut damaged = bytes.clone();
            for (at, byte) in &damage {
                // Not the encapsulation header: another byte order is another message.
                if damaged.len() > 4 {
                    let k = 4 + at.index(damaged.len() - 4);
                    damaged[k] = *byte;
                }
            }
            damaged.truncate(cut.index(damaged.len() + 1));
            let (hand, serde) = both(&mut joints, &damaged);
            prop_assert_eq!(&hand, &serde);
            let names_before = joints.names().map(str::to_string).collect::<Vec<_>>();
            let (hand, serde) = both(&mut joints, &bytes);
            prop_assert_eq!(&hand, &serde);
            prop_assert!(hand.is_ok());
            if joints.same_names {
                prop_assert_eq!(names_before, m.name.clone());
            }
        }
    }

    /// `m` as big-endian CDR, written field by field (the CDR crate writes one byte order).
    fn to_big_endian(m: &JointState) -> Vec<u8> {
        let mut out = vec![0, 0, 0, 0];
        let align = |out: &mut Vec<u8>, size: usize| {
            while !(out.len() - 4).is_multiple_of(size) {
                out.push(0);
            }
        };
        let u32 = |out: &mut Vec<u8>, v: u32| {
            align(out, 4);
            out.extend_from_slice(&v.to_be_bytes());
        };
        let string = |out: &mut Vec<u8>, s: &str| {
            u32(out, s.len() as u32 + 1);
            out.extend_from_slice(s.as_bytes());
            out.push(0);
        };
        u32(&mut out, m.header.stamp.sec as u32);
        u32(&mut out, m.header.stamp.nanosec);
        string(&mut out, &m.header.frame_id);
        u32(&mut out, m.name.len() as u32);
        for n in &m.name {
            string(&mut out, n);
        }
        for array in [&m.position, &m.velocity, &m.effort] {
            u32(&mut out, array.len() as u32);
            for v in array {
                align(&mut out, 8);
                out.extend_from_slice(&v.to_be_bytes());
            }
        }
        out
    }

    #[test]
    fn big_endian_and_cut_messages() {
        // header (sec 1, nanosec 2, frame "" as length 1 and its NUL), 1 name "a", 1 position.
        let mut be = vec![0, 0, 0, 0];
        be.extend_from_slice(&1i32.to_be_bytes());
        be.extend_from_slice(&2u32.to_be_bytes());
        be.extend_from_slice(&1u32.to_be_bytes());
        be.extend_from_slice(&[0, 0, 0, 0]); // NUL, then padding to 4
        be.extend_from_slice(&1u32.to_be_bytes());
        be.extend_from_slice(&2u32.to_be_bytes());
        be.extend_from_slice(b"a\0\0\0");
        be.extend_from_slice(&1u32.to_be_bytes());
        be.extend_from_slice(&2.5f64.to_be_bytes()); // at body byte 32: aligned
        be.extend_from_slice(&0u32.to_be_bytes());
        be.extend_from_slice(&0u32.to_be_bytes());
        let mut j = Joints::default();
        j.read(&be).unwrap();
        assert_eq!(j.stamp, 1_000_000_002);
        assert_eq!(j.names().collect::<Vec<_>>(), ["a"]);
        assert_eq!(j.position, [2.5]);
        assert!(j.velocity.is_empty() && j.effort.is_empty());
        assert_eq!(
            j.read(&be[..be.len() - 4]),
            Err(BagProblem::TooShort {
                length: be.len() as u64 - 4
            })
        );
    }
}
