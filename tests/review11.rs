//! Review 11 of d1f40ab..c4b44dd (issue 23): checks of the bag errors' record byte (those of
//! the split data-log scan are in `src/log/wpilog/scan.rs`, of the rows' shortest texts in
//! `src/io/csv_out.rs`).

use std::path::{Path, PathBuf};

#[path = "common/mcap_writer.rs"]
mod mcap_writer;

use mcap_writer::chunk_starts;

use omnidrive::Error;
use omnidrive::error::BagError;
use omnidrive::log::bag::Bag;
use omnidrive::log::{Stamp, Want};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/bags")
        .join(name)
}

fn bag_error(e: Error) -> BagError {
    match e {
        Error::Bag(b) => *b,
        other => panic!("not a bag error: {other}"),
    }
}

/// omni3.mcap with the compressed records of its middle chunk damaged; and that chunk's byte.
fn damaged_omni3() -> (Vec<u8>, usize) {
    let mut bytes = std::fs::read(data("omni3.mcap")).unwrap();
    let (starts, _) = chunk_starts(&bytes);
    let chunk = starts[starts.len() / 2];
    for b in &mut bytes[chunk + 60..chunk + 68] {
        *b ^= 0x5a;
    }
    (bytes, chunk)
}

const MAP: &str = "pos_1=/joint_states.wheel_1_joint,pos_2=/joint_states.wheel_2_joint,pos_3=/joint_states.wheel_3_joint,gyro=/imu/data";

/// `omnidrive odometry` of `path` (a bag or folder): its exit code and stderr.
fn odometry(path: &Path) -> (Option<i32>, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_omnidrive"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["odometry", "--robot", "robots/ros_omni3.yaml"])
        .arg(path)
        .args(["--map", MAP])
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A rosbag2 folder of two files, the second with a damaged chunk: the error names that
/// file and the chunk's byte in it (not the byte counted across both files), read whole
/// (the library) and streamed (the command).
#[test]
fn a_damaged_chunk_in_the_second_file_of_a_folder() {
    let (damaged, chunk) = damaged_omni3();
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(data("omni3.mcap"), dir.path().join("a.mcap")).unwrap();
    std::fs::write(dir.path().join("b.mcap"), &damaged).unwrap();
    let meta = std::fs::read_to_string(data("omni3/metadata.yaml")).unwrap();
    std::fs::write(
        dir.path().join("metadata.yaml"),
        meta.replace("  - omni3.mcap\n", "  - a.mcap\n  - b.mcap\n"),
    )
    .unwrap();
    let bag = Bag::open(dir.path()).unwrap();
    let e = bag_error(
        bag.series(&[Want::new("gyro", "/imu/data")], Stamp::Header)
            .unwrap_err(),
    );
    assert_eq!(e.file.as_deref(), Some("b.mcap"), "{e}");
    assert_eq!(e.record_at(), Some(chunk as u64), "{e}");
    let (code, stderr) = odometry(dir.path());
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("b.mcap"), "{stderr}");
    assert!(
        stderr.contains(&format!("the record at byte {chunk}:")),
        "{stderr}"
    );
}

/// A bag without a summary (cut short after its data end record, so read through by
/// records in runs): the damaged chunk is named by its byte at open, and by the command.
#[test]
fn a_damaged_chunk_of_a_bag_without_a_summary() {
    let (mut damaged, chunk) = damaged_omni3();
    let (_, data_end) = chunk_starts(&damaged);
    damaged.truncate(data_end);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bag.mcap");
    std::fs::write(&path, &damaged).unwrap();
    let e = bag_error(Bag::open(&path).unwrap_err());
    assert_eq!(e.record_at(), Some(chunk as u64), "{e}");
    assert!(
        e.to_string().contains("a chunk that does not decompress"),
        "{e}"
    );
    let (code, stderr) = odometry(&path);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains(&format!("the record at byte {chunk}:")),
        "{stderr}"
    );
}

/// The same bag undamaged and without a summary reads as with one (the runs cut at record
/// boundaries; nothing located wrongly as damage).
#[test]
fn a_bag_without_a_summary_reads_as_with_one() {
    let whole = std::fs::read(data("omni3.mcap")).unwrap();
    let (_, data_end) = chunk_starts(&whole);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bag.mcap");
    std::fs::write(&path, &whole[..data_end]).unwrap();
    let wants = [Want::new("gyro", "/imu/data")];
    let cut = Bag::open(&path)
        .unwrap()
        .series(&wants, Stamp::Header)
        .unwrap();
    let full = Bag::open(&data("omni3.mcap"))
        .unwrap()
        .series(&wants, Stamp::Header)
        .unwrap();
    assert_eq!(cut.len(), full.len());
    for (a, b) in cut.iter().zip(&full) {
        assert_eq!(a.times, b.times);
        assert_eq!(a.values, b.values);
        assert!(!a.times.is_empty());
    }
}

/// A bag of messages outside chunks (read through by records), the second message record
/// too short for a message header: the error names that record's own byte.
#[test]
fn a_short_message_record_outside_chunks_is_named_by_its_byte() {
    let mut out = std::io::Cursor::new(Vec::new());
    let options = mcap::WriteOptions::new().use_chunks(false);
    let mut writer = mcap::Writer::with_options(&mut out, options).unwrap();
    let schema = writer
        .add_schema("sensor_msgs/msg/Imu", "ros2msg", b"")
        .unwrap();
    let channel = writer
        .add_channel(
            schema,
            "/imu/data",
            "cdr",
            &std::collections::BTreeMap::new(),
        )
        .unwrap();
    for k in 0..3u64 {
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: k as u32,
            log_time: 1_000 + k,
            publish_time: 1_000 + k,
        };
        writer
            .write_to_known_channel(&header, &[0, 1, 0, 0, 1, 2, 3, 4])
            .unwrap();
    }
    writer.finish().unwrap();
    drop(writer);
    let bytes = out.into_inner();
    // The records by hand: the second message's, replaced by one of a 10-byte body.
    let mut at = 8;
    let mut messages = vec![];
    while at + 9 <= bytes.len() {
        let len = u64::from_le_bytes(bytes[at + 1..at + 9].try_into().unwrap()) as usize;
        if bytes[at] == 0x05 {
            messages.push((at, 9 + len));
        }
        if bytes[at] == 0x0f {
            break;
        }
        at += 9 + len;
    }
    assert_eq!(messages.len(), 3, "{messages:?}");
    let (second, len) = messages[1];
    let mut short = vec![0x05];
    short.extend(10u64.to_le_bytes());
    short.extend([0; 10]);
    let damaged = [&bytes[..second], &short[..], &bytes[second + len..at]].concat();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bag.mcap");
    std::fs::write(&path, &damaged).unwrap();
    let e = bag_error(Bag::open(&path).unwrap_err());
    assert_eq!(e.record_at(), Some(second as u64), "{e}");
    assert!(
        e.to_string().contains("shorter than a message header"),
        "{e}"
    );
}
