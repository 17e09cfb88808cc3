//! A ROS 2 bag written by the mcap crate, and its chunks found by hand, for the tests of the
//! bag readers (each test crate uses part of it, hence the allowance).
#![allow(dead_code)]

/// An MCAP file of `topics` ((name, type), one channel each: a name given twice has two
/// channels), with `messages` (its topic's index in `topics`, log time, CDR bytes) in the
/// order given, uncompressed, in chunks of about `chunk` bytes; `indexed`: with chunk and
/// message indexes (else a reader reads it through).
pub fn bag(
    topics: &[(&str, &str)],
    messages: impl IntoIterator<Item = (usize, u64, Vec<u8>)>,
    chunk: u64,
    indexed: bool,
) -> Vec<u8> {
    let mut out = std::io::Cursor::new(Vec::new());
    let options = mcap::WriteOptions::new()
        .compression(None)
        .chunk_size(Some(chunk))
        .emit_chunk_indexes(indexed)
        .emit_message_indexes(indexed);
    let mut writer = mcap::Writer::with_options(&mut out, options).unwrap();
    let mut channels = Vec::new();
    for (topic, kind) in topics {
        let schema = writer.add_schema(kind, "ros2msg", b"").unwrap();
        channels.push(
            writer
                .add_channel(schema, topic, "cdr", &std::collections::BTreeMap::new())
                .unwrap(),
        );
    }
    for (sequence, (topic, log, data)) in messages.into_iter().enumerate() {
        let header = mcap::records::MessageHeader {
            channel_id: channels[topic],
            sequence: sequence as u32,
            log_time: log,
            publish_time: log,
        };
        writer.write_to_known_channel(&header, &data).unwrap();
    }
    writer.finish().unwrap();
    drop(writer);
    out.into_inner()
}

/// The byte offsets of the chunk records of an MCAP file's data section (walked by hand),
/// and the offset of its data end record.
pub fn chunk_starts(bytes: &[u8]) -> (Vec<usize>, usize) {
    let (mut at, mut starts) = (8, vec![]);
    while at + 9 <= bytes.len() {
        let (op, len) = (
            bytes[at],
            u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()),
        );
        match op {
            0x06 => starts.push(at),
            0x0f => break,
            _ => {}
        }
        at += 9 + len as usize;
    }
    (starts, at)
}

/// A message header stamped `ns` after the epoch, in frame `base`.
pub fn header(ns: u64) -> omnidrive::log::bag::messages::Header {
    use omnidrive::log::bag::messages::{Header, Time};
    Header {
        stamp: Time {
            sec: (ns / 1_000_000_000) as i32,
            nanosec: (ns % 1_000_000_000) as u32,
        },
        frame_id: "base".into(),
    }
}
