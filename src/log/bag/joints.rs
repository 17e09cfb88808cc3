//! A sensor_msgs/msg/JointState read into buffers reused from message to message: the joint
//! names appended to one string, the arrays refilled in place. A bag's JointStates are most of
//! its messages at 100 Hz or more, and allocating each name and array per message cost a
//! third of the reading (the field order is that of [`super::messages::JointState`]).

use std::fmt;

use byteorder::{BigEndian, LittleEndian};
use cdr_encoding::CdrDeserializer;
use serde::de::{DeserializeSeed, Deserializer, Error as _, SeqAccess, Visitor};

use super::cdr::{self, Endian, StampOnly};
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
        let (endian, body) = cdr::encapsulated(data)?;
        let decoded = match endian {
            Endian::Big => Whole(self).deserialize(&mut CdrDeserializer::<BigEndian>::new(body)),
            Endian::Little => {
                Whole(self).deserialize(&mut CdrDeserializer::<LittleEndian>::new(body))
            }
        };
        decoded.map_err(|e| cdr::problem(e, data))
    }
}

/// The whole message, into its buffers.
struct Whole<'a>(&'a mut Joints);

impl<'de> DeserializeSeed<'de> for Whole<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        const FIELDS: [&str; 5] = ["header", "name", "position", "velocity", "effort"];
        d.deserialize_struct("JointState", &FIELDS, self)
    }
}

impl<'de> Visitor<'de> for Whole<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a sensor_msgs/msg/JointState")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let missing = || A::Error::custom("a JointState field is missing");
        let m = self.0;
        let header: StampOnly = seq.next_element()?.ok_or_else(missing)?;
        m.stamp = header.stamp.ns();
        std::mem::swap(&mut m.text, &mut m.previous.0);
        std::mem::swap(&mut m.ends, &mut m.previous.1);
        m.text.clear();
        m.ends.clear();
        seq.next_element_seed(Names(&mut m.text, &mut m.ends))?
            .ok_or_else(missing)?;
        m.same_names = m.text == m.previous.0 && m.ends == m.previous.1;
        for array in [&mut m.position, &mut m.velocity, &mut m.effort] {
            seq.next_element_seed(Floats(array))?.ok_or_else(missing)?;
        }
        Ok(())
    }
}

/// A string[]: each appended to the text, its end noted.
struct Names<'a>(&'a mut String, &'a mut Vec<usize>);

impl<'de> DeserializeSeed<'de> for Names<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Names<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("joint names")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        while seq.next_element_seed(Name(&mut *self.0))?.is_some() {
            self.1.push(self.0.len());
        }
        Ok(())
    }
}

/// One string, appended.
struct Name<'a>(&'a mut String);

impl<'de> DeserializeSeed<'de> for Name<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_str(self)
    }
}

impl Visitor<'_> for Name<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a joint name")
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<(), E> {
        self.0.push_str(v);
        Ok(())
    }
}

/// A float64[], refilled.
struct Floats<'a>(&'a mut Vec<f64>);

impl<'de> DeserializeSeed<'de> for Floats<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_seq(self)
    }
}

impl<'de> Visitor<'de> for Floats<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("float64 values")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        self.0.clear();
        while let Some(v) = seq.next_element::<f64>()? {
            self.0.push(v);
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
