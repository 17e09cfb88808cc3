//! Review of issue 23's streamed logs (commits acd2306..dbb64e0): attacks on the rule that
//! a streamed log's rows, warnings and errors are those of reading it whole and aligning
//! it, and on the two-thread first pass over a data log.
//!
//! Tests marked `FAILED on dbb64e0:` showed a bug, fixed since (each fix's commit names the
//! review); the others confirm an attack that found nothing and stay as guards.

use std::io::Read;
use std::process::{Command, Stdio};

use omnidrive::log::{self, AlignOptions, Clock, Tell, Told, Want};

#[path = "common/datalog.rs"]
mod datalog;
use datalog::Log;
#[path = "common/mcap_writer.rs"]
mod mcap_writer;

mod common;

/// What was told, as text.
fn listener() -> (Tell, std::sync::Arc<std::sync::Mutex<Vec<String>>>) {
    let heard = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let ears = std::sync::Arc::clone(&heard);
    let tell: Tell = Box::new(move |told: Told<'_>| {
        ears.lock().unwrap().push(match told {
            Told::Cut { at } => format!("cut at {at}"),
            Told::Dropped { clock, dropped } => format!("{clock}: dropped {dropped:?}"),
        })
    });
    (tell, heard)
}

/// A scratch folder, removed at the end.
fn scratch() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

/// `omnidrive ARGS`, its status and standard error.
fn run(args: &[&str]) -> (Option<i32>, String) {
    let out = common::omnidrive(common::root(), args, None);
    (out.status.code(), common::text(&out.stderr))
}

/// A data log of a pose (`/x`, `/y`, `/phi`), every record in time order, 100 Hz, `n`
/// samples; `/phi`'s sample `nan_at` (if any) a NaN, and `/y` starting `late` samples in.
fn pose_log(n: u64, nan_at: Option<u64>, late: u64) -> Vec<u8> {
    let mut log = Log::new();
    log.start(1, "/x", "double")
        .start(2, "/y", "double")
        .start(3, "/phi", "double");
    for i in 0..n {
        let t = 10_000 * (i + 1);
        let s = i as f64 * 0.01;
        log.double(1, t, 0.3 * s);
        if i >= late {
            log.double(2, t, 0.1 * s);
        }
        let phi = if nan_at == Some(i) {
            f64::NAN
        } else {
            0.05 * s
        };
        log.double(3, t, phi);
    }
    log.bytes()
}

const POSE_MAP: &str = "x=/x,y=/y,phi=/phi";

/// FAILED on dbb64e0: `convert LOG -o /dev/full` of a log with a NaN late in it. Reading the log whole
/// (what `--strict` does, and what the streamed rows must equal) refuses it before any row is
/// written: "NaN is not a finite number", exit 2. Streamed, the output fails first, and
/// `convert_one`'s `located` (src/bin/omnidrive/main.rs:473) does not call `at.locate` on an
/// output failure, so `RowClock::settle` never runs: the log's error is lost and the run
/// says "No space left on device" (exit 1).
#[test]
fn an_output_failure_hides_the_logs_own_error() {
    let dir = scratch();
    let path = dir.path().join("late.wpilog");
    std::fs::write(&path, pose_log(20_000, Some(19_000), 0)).unwrap();
    let log = path.to_str().unwrap();
    let robot = "robots/kiwi.yaml";
    let args = ["convert", "-q", "-r", robot, log, "--map", POSE_MAP];
    // The reference: the same log read whole (--strict reads a log whole; it has no warning).
    let (code, whole) = run(&[&args[..], &["--strict", "-o", "/dev/full"]].concat());
    assert_eq!(code, Some(2), "{whole}");
    assert!(whole.contains("NaN is not a finite number"), "{whole}");
    let (code, streamed) = run(&[&args[..], &["-o", "/dev/full"]].concat());
    assert_eq!((code, streamed.as_str()), (Some(2), whole.as_str()));
}

/// FAILED on dbb64e0: `convert LOG | head -1` of a log with a NaN late in it: reading whole says the
/// log's error (exit 2, nothing on standard output); streamed, rows are written, the pipe
/// closes and the run exits 0 without a word (the closed pipe is an output failure:
/// main.rs:473 skips `at.locate`, so the log's verdict is never asked).
#[test]
fn a_closed_pipe_hides_the_logs_own_error() {
    let dir = scratch();
    let path = dir.path().join("late.wpilog");
    std::fs::write(&path, pose_log(20_000, Some(19_000), 0)).unwrap();
    let log = path.to_str().unwrap();
    let args = [
        "convert",
        "-q",
        "-r",
        "robots/kiwi.yaml",
        log,
        "--map",
        POSE_MAP,
    ];
    let head_1 = |extra: &[&str]| {
        let mut child = common::command(common::root(), &[&args[..], extra].concat())
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdout = child.stdout.take().unwrap();
        // `head -1`: one line read, then the pipe closed.
        let mut first = Vec::new();
        let mut byte = [0u8];
        while stdout.read(&mut byte).unwrap_or(0) == 1 && byte[0] != b'\n' {
            first.push(byte[0]);
        }
        drop(stdout);
        let mut err = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        (child.wait().unwrap().code(), err)
    };
    let (code, whole) = head_1(&["--strict"]);
    assert_eq!(code, Some(2), "{whole}");
    assert!(whole.contains("NaN is not a finite number"), "{whole}");
    assert_eq!(head_1(&[]), (Some(2), whole));
}

/// FAILED on dbb64e0: `convert LOG -o /dev/full` of a log whose `/y` starts 3 samples late (3 rows dropped
/// at the start, a warning). Read whole, the warning is told before any row, then the write
/// fails. Streamed, the dropped rows are told only when the rows end (`Maker::last`) or when
/// the log's verdict is asked (`RowClock::settle`); an output failure does neither
/// (main.rs:473), so the warning is never told.
#[test]
fn an_output_failure_loses_the_dropped_rows_warning() {
    let dir = scratch();
    let path = dir.path().join("late_y.wpilog");
    std::fs::write(&path, pose_log(20_000, None, 3)).unwrap();
    let log = path.to_str().unwrap();
    let out = dir.path().join("out.csv");
    let args = [
        "convert",
        "-r",
        "robots/kiwi.yaml",
        log,
        "--map",
        POSE_MAP,
        "-o",
    ];
    // Written to a file, the run warns (and succeeds).
    let (code, warned) = run(&[&args[..], &[out.to_str().unwrap()]].concat());
    assert_eq!(code, Some(0), "{warned}");
    let warning = "dropped 3 rows of '/x' before the first sample of '/y'";
    assert!(warned.contains(warning), "{warned}");
    let (code, said) = run(&[&args[..], &["/dev/full"]].concat());
    assert_eq!(code, Some(1), "{said}");
    assert!(said.contains("No space left"), "{said}");
    assert!(said.contains(warning), "{said}");
}

/// One message of a bag: the channel (an index into the bag's topics), log time, header
/// stamp (ns), and x (a PoseStamped's position x and yaw; a Twist's linear x).
#[derive(Debug, Clone, Copy)]
struct Msg {
    topic: usize,
    log: u64,
    stamp: u64,
    x: f64,
}

/// The x of a message whose bytes decode as no message.
const BAD: f64 = -1.25e300;

/// The CDR bytes of `m`, of type `kind`.
fn cdr(kind: &str, m: &Msg) -> Vec<u8> {
    use omnidrive::log::bag::messages::{PoseStamped, Twist};
    let header = mcap_writer::header(m.stamp);
    let mut bytes = Vec::new();
    if m.x == BAD {
        // Too short for any message: a decoding error at this message.
        return vec![0, 1, 0, 0, 7];
    }
    if kind.ends_with("PoseStamped") {
        let mut p = PoseStamped {
            header,
            ..PoseStamped::default()
        };
        p.pose.position.x = m.x;
        p.pose.orientation.z = (m.x / 2.0).sin();
        p.pose.orientation.w = (m.x / 2.0).cos();
        omnidrive::log::bag::encode(&p, &mut bytes).unwrap();
    } else {
        let mut t = Twist::default();
        t.linear.x = m.x;
        omnidrive::log::bag::encode(&t, &mut bytes).unwrap();
    }
    bytes
}

/// An MCAP file (mcap crate) of `topics` ((name, type), one channel each, or two when a name
/// comes twice), the messages in the order given, in chunks of about `chunk` bytes.
fn bag(topics: &[(&str, &str)], messages: &[Msg], chunk: u64, indexed: bool) -> Vec<u8> {
    let messages = messages
        .iter()
        .map(|m| (m.topic, m.log, cdr(topics[m.topic].1, m)));
    mcap_writer::bag(topics, messages, chunk, indexed)
}

/// `n` messages of topic 0, 10 ms apart from 1 s, stamped as logged, x = k / 100.
fn pose_messages(n: u64) -> Vec<Msg> {
    (0..n)
        .map(|k| Msg {
            topic: 0,
            log: 1_000_000_000 + 10_000_000 * k,
            stamp: 1_000_000_000 + 10_000_000 * k,
            x: k as f64 / 100.0,
        })
        .collect()
}

/// What reading the bag at `path` whole gives (`Bag::series` then `align`), and what
/// streaming it gives (`Bag::stream`, every row read): the rows as bits, or the error.
fn bag_both(
    path: &std::path::Path,
    wants: &[Want],
    stamp: log::Stamp,
    options: &AlignOptions,
) -> (Result<Vec<u64>, String>, Result<Vec<u64>, String>) {
    let whole = log::bag::Bag::open(path)
        .and_then(|bag| bag.series(wants, stamp))
        .and_then(|series| log::align(series, options))
        .map(|a| {
            let columns = a.table.columns();
            (0..a.table.rows())
                .flat_map(|r| columns.iter().map(move |c| c[r].to_bits()))
                .collect()
        })
        .map_err(|e| e.to_string());
    let (tell, _) = listener();
    let streamed = log::bag::Bag::open(path)
        .and_then(|bag| bag.stream(wants, stamp, options, tell))
        .map_err(|e| e.to_string())
        .and_then(|s| {
            let rows = all_rows(s.table);
            match s.rows.settle() {
                Some(verdict) => Err(verdict.to_string()),
                None => rows,
            }
        });
    (whole, streamed)
}

/// Every row of a streamed table, as bits, or the error that ends them.
fn all_rows(table: omnidrive::io::Table) -> Result<Vec<u64>, String> {
    use omnidrive::io::{Columns, CsvIn, Record};
    let width = table.names().len();
    let mut csv = CsvIn::<std::io::Empty>::table(table, &Columns::default()).unwrap();
    let mut record = Record::default();
    let mut rows = Vec::new();
    loop {
        match csv.next_record(&mut record) {
            Ok(Some(line)) => {
                for k in 0..width {
                    rows.push(record.number(k, line, "?").unwrap().to_bits());
                }
            }
            Ok(None) => return Ok(rows),
            Err(e) => return Err(e.to_string()),
        }
    }
}

/// A bag in `dir` of 50 `/pose` PoseStampeds in log-time order (as [`pose_messages`]),
/// message 30's x (and so its yaw) a NaN.
fn nan_pose_bag(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("nan.mcap");
    let mut messages = pose_messages(50);
    messages[30].x = f64::NAN;
    let topics = [("/pose", "geometry_msgs/msg/PoseStamped")];
    std::fs::write(&path, bag(&topics, &messages, 1000, true)).unwrap();
    path
}

/// FAILED on dbb64e0: a bag whose messages are in log-time order, one of them a NaN, read with a
/// `--clock` that names no mapped signal. Reading whole, `align` checks the series
/// (`prepare`: the NaN) before it looks for the clock: "NaN is not a finite number".
/// `Bag::stream` builds its `Aligner` first (src/log/bag/streamed.rs:45, `Aligner::new(..)?`),
/// whose `clock_of` refuses the clock before a message is read: "no clock" instead. (The
/// data log's `stream` falls back to reading whole when `Aligner::new` fails; the bag's does
/// not.)
#[test]
fn a_bags_clock_not_mapped_hides_its_own_error() {
    let dir = scratch();
    let path = nan_pose_bag(dir.path());
    let options = AlignOptions {
        clock: Clock::Of("/nowhere".into()),
        from_clock_start: true,
        ..AlignOptions::default()
    };
    let (whole, streamed) = bag_both(
        &path,
        &[Want::new("x", "/pose")],
        log::Stamp::Header,
        &options,
    );
    let said = whole.clone().unwrap_err();
    assert!(said.contains("NaN is not a finite number"), "{said}");
    assert_eq!(streamed, whole);
}

/// FAILED on dbb64e0: the same through the command line: `convert BAG --map x=/pose,y=…,phi=/pose
/// --clock /nowhere` says the clock is not mapped, where `--strict` (which reads a bag whole)
/// says the bag's error (the NaN's yaw: message 30's orientation is unknown).
#[test]
fn a_bags_clock_not_mapped_hides_its_own_error_on_the_command_line() {
    let dir = scratch();
    let path = nan_pose_bag(dir.path());
    let bag = path.to_str().unwrap();
    let args = [
        "convert",
        "-q",
        "-r",
        "robots/kiwi.yaml",
        bag,
        "--map",
        "x=/pose,y=/pose.pose.position.y,phi=/pose",
        "--clock",
        "/nowhere",
    ];
    let (code, whole) = run(&[&args[..], &["--strict"]].concat());
    assert_eq!(code, Some(2), "{whole}");
    // The NaN yaw is the message's own error: "message 30: its orientation is unknown".
    assert!(whole.contains("message 30"), "{whole}");
    assert_eq!(run(&args), (Some(2), whole));
}

/// `bytes` (an MCAP file of uncompressed chunks) with the log time of the `k`th message of
/// its first chunk set to `log` in the message itself, not in the chunk's message index, and
/// the chunk's CRC set to 0 (none: MCAP's rule): an index that disagrees with its messages.
fn relog(mut bytes: Vec<u8>, k: usize, log: u64) -> Vec<u8> {
    let u64_at = |b: &[u8], at: usize| u64::from_le_bytes(b[at..at + 8].try_into().unwrap());
    let mut at = 8;
    loop {
        let (op, len) = (bytes[at], u64_at(&bytes, at + 1) as usize);
        if op == 0x06 {
            let body = at + 9;
            bytes[body + 24..body + 28].fill(0);
            let name = u32::from_le_bytes(bytes[body + 28..body + 32].try_into().unwrap());
            let records = body + 32 + name as usize + 8;
            let (mut inner, mut seen) = (records, 0);
            loop {
                let (op, len) = (bytes[inner], u64_at(&bytes, inner + 1) as usize);
                if op == 0x05 {
                    if seen == k {
                        // channel u16, sequence u32, then log_time.
                        let t = inner + 9 + 6;
                        bytes[t..t + 8].copy_from_slice(&log.to_le_bytes());
                        return bytes;
                    }
                    seen += 1;
                }
                inner += 9 + len;
            }
        }
        at += 9 + len;
    }
}

/// A bag whose chunk's message index gives its messages' log times in order, while the
/// messages themselves say message 1 was logged at 35 ms (after messages 2 and 3).
/// The review found reading whole sorted them and succeeded while `Bag::stream`, trusting the
/// index's order, pushed 35 ms then 20 ms and ended the rows with "repeated time". Fixed by
/// refusing the bag both ways, at the message the index misplaces: the order can only be
/// known before the chunks are read from the index, and an index that does not match its
/// messages is a damaged bag.
#[test]
fn a_message_index_that_disagrees_with_its_messages_is_refused_both_ways() {
    let dir = scratch();
    let path = dir.path().join("lying.mcap");
    let messages = pose_messages(50);
    let topics = [("/pose", "geometry_msgs/msg/PoseStamped")];
    let bytes = relog(bag(&topics, &messages, 100_000, true), 1, 1_035_000_000);
    std::fs::write(&path, bytes).unwrap();
    let options = AlignOptions {
        from_clock_start: true,
        ..AlignOptions::default()
    };
    let wants = [Want::new("x", "/pose")];
    let (whole, streamed) = bag_both(&path, &wants, log::Stamp::Log, &options);
    let said = whole.as_ref().expect_err("refused").clone();
    assert!(
        said.contains("message 2") && said.contains("the index does not match the messages"),
        "{said}"
    );
    assert_eq!(streamed, whole);
}

/// A data log of `bytes` bytes or more: entries `/a` (id 1) and `/w` (id `w`) started, then
/// `/a`'s records in order up to byte `from` (past the middle), then pairs of a metadata
/// control record (the shortest: its type alone) and an empty record of `/w`, to the end.
fn controls_log(bytes: usize, from: usize, w: u32) -> Vec<u8> {
    let mut log = Log::new();
    log.start(1, "/a", "double").start(w, "/w", "raw");
    let mut t = 1;
    while log.0.len() < from {
        log.double(1, t, t as f64);
        t += 1;
    }
    while log.0.len() < bytes {
        log.record(0, t, &[2]).record(w, t, &[]);
        t += 1;
    }
    log.bytes()
}

// `many_control_records_make_the_split_walk_slow` was a timed test (0.84 s against 0.010 s
// for the same log with a small id, before the fix): the unit test
// `many_control_records_are_walked_on_one_thread` in src/log/wpilog/scan.rs checks the fix
// (the second thread reuses one vector of sums, and gives up past a bound of parts); this one
// checks that such a log is still counted right.
#[test]
fn many_control_records_after_the_middle_are_counted() {
    for w in [2, 4095] {
        let bytes = controls_log(5 << 20, 3 << 20, w);
        let inventory = log::wpilog::inventory(&bytes).unwrap();
        // A pair is 13 bytes (headers of 1 + 1 + 1 + 3 bytes, a 1-byte payload), 14 with a
        // 2-byte id.
        let pairs = inventory.items[1].count;
        let per_pair = if w < 256 { 13 } else { 14 };
        assert!(
            (pairs as usize).abs_diff((2 << 20) / per_pair) < 100,
            "{w}: {pairs} pairs"
        );
    }
}

/// A rosbag2 folder in `dir` of one file per list of messages (topics `/pose` and `/cmd`).
fn folder(dir: &std::path::Path, files: &[Vec<Msg>], indexed: bool) -> std::path::PathBuf {
    let topics = [
        ("/pose", "geometry_msgs/msg/PoseStamped"),
        ("/cmd", "geometry_msgs/msg/Twist"),
    ];
    let bag_dir = dir.join("folder");
    std::fs::create_dir_all(&bag_dir).unwrap();
    let mut names = String::new();
    for (k, messages) in files.iter().enumerate() {
        let name = format!("folder_{k}.mcap");
        std::fs::write(bag_dir.join(&name), bag(&topics, messages, 700, indexed)).unwrap();
        names += &format!("    - {name}\n");
    }
    let meta = format!(
        "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: mcap\n  \
         relative_file_paths:\n{names}"
    );
    std::fs::write(bag_dir.join("metadata.yaml"), meta).unwrap();
    bag_dir
}

/// `n` messages of both topics of [`folder`], 10 ms apart from `from` ms, `/cmd`'s 5 ms
/// after `/pose`'s.
fn two_topics(from: u64, n: u64) -> Vec<Msg> {
    (0..n)
        .flat_map(|k| {
            let t = (from + 10 * k) * 1_000_000;
            [
                Msg {
                    topic: 0,
                    log: t,
                    stamp: t,
                    x: k as f64 / 7.0,
                },
                Msg {
                    topic: 1,
                    log: t + 5_000_000,
                    stamp: t + 5_000_000,
                    x: (k as f64).sin(),
                },
            ]
        })
        .collect()
}

/// Passes: a rosbag2 folder of three files, in log-time order across them, a file whose
/// first message is at its previous file's last time (a repeated time, an error), a file
/// without `/cmd`, the files' order not their times' (read whole, sorted), indexed or not,
/// header stamps or log times: streaming gives what reading whole gives.
#[test]
fn a_folder_of_files_streams_as_it_reads_whole() {
    let wants = [Want::new("x", "/pose"), Want::new("vx_body", "/cmd")];
    let only_pose = |ms: Vec<Msg>| ms.into_iter().filter(|m| m.topic == 0).collect();
    let cases: Vec<Vec<Vec<Msg>>> = vec![
        vec![
            two_topics(1000, 40),
            two_topics(1400, 40),
            two_topics(1800, 40),
        ],
        // The second file's first /pose at the first file's last /pose's time.
        vec![two_topics(1000, 40), two_topics(1390, 40)],
        vec![
            two_topics(1000, 40),
            only_pose(two_topics(1400, 40)),
            two_topics(1800, 5),
        ],
        // Files listed out of time order.
        vec![two_topics(1400, 40), two_topics(1000, 40)],
    ];
    for (k, files) in cases.iter().enumerate() {
        for indexed in [true, false] {
            for stamp in [log::Stamp::Header, log::Stamp::Log] {
                let dir = scratch();
                let path = folder(dir.path(), files, indexed);
                for clock in [Clock::First, Clock::Of("/cmd".into())] {
                    let options = AlignOptions {
                        clock,
                        from_clock_start: true,
                        ..AlignOptions::default()
                    };
                    let (whole, streamed) = bag_both(&path, &wants, stamp, &options);
                    assert!(
                        streamed == whole,
                        "case {k}, {indexed}, {stamp:?}: {:?} / {:?}",
                        whole.as_ref().map(Vec::len),
                        streamed.as_ref().map(Vec::len)
                    );
                    if k == 1 {
                        assert!(whole.is_err());
                    }
                }
            }
        }
    }
}

/// Passes: a bag cut short inside a chunk (no summary: read through up to its last whole
/// record), at many places: streaming gives what reading whole gives.
#[test]
fn a_truncated_bag_streams_as_it_reads_whole() {
    let topics = [
        ("/pose", "geometry_msgs/msg/PoseStamped"),
        ("/cmd", "geometry_msgs/msg/Twist"),
    ];
    let full = bag(&topics, &two_topics(1000, 200), 2000, true);
    let wants = [Want::new("x", "/pose"), Want::new("vx_body", "/cmd")];
    let dir = scratch();
    let path = dir.path().join("cut.mcap");
    let mut read = 0;
    for keep in (100..full.len()).step_by(977) {
        std::fs::write(&path, &full[..keep]).unwrap();
        let options = AlignOptions {
            from_clock_start: true,
            ..AlignOptions::default()
        };
        let (whole, streamed) = bag_both(&path, &wants, log::Stamp::Header, &options);
        assert!(streamed == whole, "cut at {keep}: {whole:?} / {streamed:?}");
        read += usize::from(whole.is_ok_and(|rows| !rows.is_empty()));
    }
    // Most cuts leave rows to read.
    assert!(read > 20, "{read}");
}

/// `omnidrive ARGS` on one core (`taskset -c 0`: the first pass walks a data log on one
/// thread) and on all: status, standard output and standard error of each.
fn one_and_two_threads(args: &[&str]) -> [(Option<i32>, String, String); 2] {
    let exe = env!("CARGO_BIN_EXE_omnidrive");
    let said = |mut cmd: Command| {
        let out = cmd.current_dir(common::root()).output().unwrap();
        (
            out.status.code(),
            common::text(&out.stdout),
            common::text(&out.stderr),
        )
    };
    let mut one = Command::new("taskset");
    one.args(["-c", "0", exe]).args(args);
    let mut two = Command::new(exe);
    two.args(args);
    [said(one), said(two)]
}

/// Whether `taskset` runs here and the machine has two cores (else the split walk is not
/// reached from the binary, or cannot be compared with the one-thread walk).
fn can_compare_walks() -> bool {
    std::thread::available_parallelism().is_ok_and(|n| n.get() >= 2)
        && Command::new("taskset")
            .args(["-c", "0", "true"])
            .status()
            .is_ok_and(|s| s.success())
}

/// A data log of `/x`, `/y`, `/phi` in order (100 Hz) filling `size` bytes, with `middle`
/// written when half of it is: the records the first pass walks on two threads.
fn split_log(size: usize, middle: impl FnOnce(&mut Log, u64)) -> Vec<u8> {
    let mut log = Log::new();
    log.start(1, "/x", "double")
        .start(2, "/y", "double")
        .start(3, "/phi", "double");
    let mut middle = Some(middle);
    let mut i = 0u64;
    while log.0.len() < size {
        let t = 10_000 * (i + 1);
        let s = i as f64 * 1e-4;
        log.double(1, t, s)
            .double(2, t, 0.5 * s)
            .double(3, t, 0.1 * s);
        if log.0.len() >= size / 2
            && let Some(f) = middle.take()
        {
            f(&mut log, t);
        }
        i += 1;
    }
    log.bytes()
}

/// Passes: the first pass on two threads gives what it gives on one, through `inspect` and
/// `convert` (rows, warnings, errors), for logs of 4 MiB and more built to trouble it: a
/// schema and a struct entry started after the middle, an entry finished and started again,
/// a finish of an id not started, a record of an id not started, a schema that is not UTF-8,
/// a second entry of a live name, a payload straddling the middle that holds a chain of fake
/// records (the second thread's guess is then wrong), records out of order after the middle,
/// a cut, logs of exactly the split size and one byte less, and garbage after the middle.
#[test]
fn the_split_walk_is_the_one_thread_walk_on_hostile_logs() {
    if !can_compare_walks() {
        return;
    }
    const SPLIT: usize = 1 << 22;
    let point = b"double x;double y";
    let mut logs: Vec<(&str, Vec<u8>)> = vec![
        (
            "schema after the middle",
            split_log(SPLIT + 1000, |log, t| {
                log.start(9, "/.schema/struct:P", "structschema")
                    .record(9, t, point)
                    .start(10, "/p", "struct:P");
                log.record(10, t, &[0u8; 16]);
            }),
        ),
        (
            "finished and started again",
            split_log(SPLIT + 5000, |log, t| {
                log.finish(2).start(2, "/y", "double").double(2, t, 1.0);
            }),
        ),
        (
            "finish not started",
            split_log(SPLIT + 5000, |log, _| {
                log.finish(77);
            }),
        ),
        (
            "record not started",
            split_log(SPLIT + 5000, |log, t| {
                log.double(78, t, 0.0);
            }),
        ),
        (
            "schema not UTF-8",
            split_log(SPLIT + 5000, |log, t| {
                log.start(9, "/.schema/struct:Q", "structschema")
                    .record(9, t, &[0xff, 0xfe]);
            }),
        ),
        (
            "a twin",
            split_log(SPLIT + 5000, |log, t| {
                log.start(20, "/x", "double").double(20, t, 0.0);
            }),
        ),
        (
            "out of order",
            split_log(SPLIT + 5000, |log, _| {
                log.double(1, 5, 0.0);
            }),
        ),
        ("exactly the split", split_log(SPLIT, |_, _| {})),
    ];
    // A raw entry whose one record, across the middle, holds 4 KiB of fake records (empty
    // records of id 1, which chain from any of their starts).
    let mut fake = Log::new();
    fake.start(40, "/raw", "raw");
    let mut chain = Log(Vec::new());
    while chain.0.len() < 4096 {
        chain.record(1, 7, &[]);
    }
    let mut straddle = Log::new();
    straddle
        .start(1, "/x", "double")
        .start(2, "/y", "double")
        .start(3, "/phi", "double")
        .start(40, "/raw", "raw");
    let mut i = 0u64;
    while straddle.0.len() < SPLIT + 200_000 {
        let t = 10_000 * (i + 1);
        straddle
            .double(1, t, 0.0)
            .double(2, t, 0.0)
            .double(3, t, 0.0);
        if (SPLIT / 2 + 100_000 - 3000..SPLIT / 2 + 100_000).contains(&straddle.0.len()) {
            straddle.record(40, t, &chain.0);
        }
        i += 1;
    }
    logs.push(("fake records across the middle", straddle.bytes()));
    // Exactly the split from the first record (13 header bytes), and one byte less: the log
    // is cut inside its last record.
    let mut exact = split_log(SPLIT + 13 + 100, |_, _| {});
    exact.truncate(SPLIT + 13);
    logs.push(("cut at the split", exact.clone()));
    exact.truncate(SPLIT + 12);
    logs.push(("cut one byte before the split", exact));
    let mut garbage = split_log(SPLIT + 1000, |_, _| {});
    let n = garbage.len();
    for (k, b) in garbage[n / 2..].iter_mut().enumerate() {
        *b = (k as u32).wrapping_mul(2_654_435_761).to_le_bytes()[3];
    }
    logs.push(("garbage after the middle", garbage));

    let dir = scratch();
    for (what, bytes) in &logs {
        let path = dir.path().join("hostile.wpilog");
        std::fs::write(&path, bytes).unwrap();
        let log = path.to_str().unwrap();
        let inspect = one_and_two_threads(&["inspect", log]);
        assert_eq!(inspect[0], inspect[1], "{what}: inspect");
        let map = "x=/x,y=/y,phi=/phi";
        let convert =
            one_and_two_threads(&["convert", "-r", "robots/kiwi.yaml", log, "--map", map]);
        assert_eq!(convert[0], convert[1], "{what}: convert");
    }
}

/// What reading the data log `bytes` whole gives (`wpilog::read` then `align`), and what
/// streaming it gives (every row read), with what each told: the rows as bits, or the error.
type Outcome = (Result<Vec<u64>, String>, Vec<String>);

fn wpilog_both(bytes: Vec<u8>, wants: &[Want], options: &AlignOptions) -> (Outcome, Outcome) {
    let mut told = Vec::new();
    let whole = log::wpilog::read(&bytes, wants)
        .and_then(|read| {
            if let Some(at) = read.truncated_at {
                told.push(format!("cut at {at}"));
            }
            let a = log::align(read.series, options)?;
            told.push(format!("{}: dropped {:?}", a.clock, a.dropped));
            let columns = a.table.columns();
            Ok((0..a.table.rows())
                .flat_map(|r| columns.iter().map(move |c| c[r].to_bits()))
                .collect())
        })
        .map_err(|e| e.to_string());
    let (tell, heard) = listener();
    let streamed = log::wpilog::stream(bytes, wants, options, tell)
        .map_err(|e| e.to_string())
        .and_then(|s| {
            let rows = all_rows(s.table);
            match s.rows.settle() {
                Some(verdict) => Err(verdict.to_string()),
                None => rows,
            }
        });
    let heard = heard.lock().unwrap().clone();
    ((whole, told), (streamed, heard))
}

/// A small deterministic generator (xorshift).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
}

/// Passes: long logs (beyond the aligner's trimming, 4096 samples) of three signals at
/// different rates, with gaps, one starting late and one ending early (the rows then wait for
/// the end), an angle wrapping many times, in every clock and with `--hold` and degrees:
/// streaming gives the rows and warnings of reading whole, bit for bit.
#[test]
fn long_logs_of_uneven_signals_stream_as_they_read_whole() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for case in 0..6u64 {
        let mut log = Log::new();
        log.start(1, "/a", "double")
            .start(2, "/gyro", "double")
            .start(3, "/c", "float");
        let n = 30_000 + 5_000 * case;
        let mut t = 1_000u64;
        let (late, early) = (rng.next() % 8000, n - rng.next() % 8000);
        for i in 0..n {
            t += 1 + rng.next() % 50;
            if rng.next().is_multiple_of(500) {
                t += 100_000;
            }
            log.double(1, t, (i as f64 * 0.01).sin());
            if i >= late && !rng.next().is_multiple_of(3) {
                // Many turns: an angle that keeps wrapping.
                let a = (i as f64 * 0.37) % 6.0 - 3.0;
                log.double(2, t + 1, a);
            }
            if i < early && rng.next().is_multiple_of(5) {
                log.record(3, t + 2, &((i as f32) * 0.5).to_le_bytes());
            }
        }
        let wants = [
            Want::new("x", "/a"),
            Want::new("gyro", "/gyro"),
            Want::new("y", "/c"),
        ];
        let clocks = [
            Clock::First,
            Clock::Of("/gyro".into()),
            Clock::Of("y".into()),
        ];
        for clock in clocks {
            let options = AlignOptions {
                clock,
                hold: case % 2 == 1,
                turn: (case % 3 == 2).then_some(360.0),
                from_clock_start: false,
            };
            let (whole, streamed) = wpilog_both(log.bytes(), &wants, &options);
            assert!(whole.0.is_ok(), "{:?}", whole.0.err());
            assert!(streamed == whole, "case {case}: {:?}", streamed.0.err());
        }
    }
}

/// `convert BAG --topic /pose --map vx_body=/cmd`, where `/pose`'s message 20 is stamped
/// before message 19 and `/cmd`'s message 5 (earlier in the file) does not decode. The
/// review found a change from 545ea2a, which read the trajectory first and so told `/pose`'s
/// stamp order; now the trajectory's topic and the mapped ones are read in one pass, and the
/// first problem in the file is told: `/cmd`'s message. Kept (one pass, one rule: the first
/// problem in the file), streamed and `--strict` alike.
#[test]
fn topic_and_map_read_together_tell_the_first_problem_in_the_file() {
    let topics = [
        ("/pose", "geometry_msgs/msg/PoseStamped"),
        ("/cmd", "geometry_msgs/msg/Twist"),
    ];
    let mut messages = two_topics(1000, 40);
    // /pose's message 20: stamped before message 19.
    messages[40].stamp = messages[36].stamp;
    // /cmd's message 5: no message.
    messages[11].x = BAD;
    let dir = scratch();
    let path = dir.path().join("topic.mcap");
    std::fs::write(&path, bag(&topics, &messages, 700, true)).unwrap();
    let bag = path.to_str().unwrap();
    let args = [
        "convert",
        "-q",
        "-r",
        "robots/kiwi.yaml",
        bag,
        "--topic",
        "/pose",
        "--map",
        "vx_body=/cmd",
    ];
    let (code, said) = run(&args);
    assert_eq!(code, Some(2), "{said}");
    assert!(
        said.contains("topic '/cmd', message 5: the CDR message ends before its last field"),
        "{said}"
    );
    let strict: Vec<&str> = std::iter::once("--strict").chain(args).collect();
    assert_eq!(run(&strict), (code, said));
}

/// FAILED on dbb64e0: the shipped fixture `tests/data/bags/odd.mcap` (its `/odom` has a repeated header
/// stamp at message 3), `convert --topic /odom --clock /imu/data`: 545ea2a's binary and
/// `--strict` (reading whole) say the repeated stamp, with the hint to pass --log-time; the
/// streamed bag says "--clock /imu/data: not a mapped signal" (streamed.rs:45, as in
/// [`a_bags_clock_not_mapped_hides_its_own_error`]).
#[test]
fn the_odd_fixtures_stamp_error_gives_way_to_the_clock() {
    let args = [
        "convert",
        "-r",
        "robots/ros_omni3.yaml",
        "tests/data/bags/odd.mcap",
        "--topic",
        "/odom",
        "--clock",
        "/imu/data",
    ];
    let (code, whole) = run(&[&args[..], &["--strict"]].concat());
    assert_eq!(code, Some(2), "{whole}");
    assert!(
        whole.contains("topic '/odom', message 3: header stamp 1700000000020000000 ns is the same"),
        "{whole}"
    );
    assert_eq!(run(&args), (Some(2), whole));
}

/// Passes: bags (indexed or not) with a few bytes changed at random and now and then cut
/// short: streaming gives what reading whole gives, errors included, and nothing panics
/// (3000 such bags tried while reviewing; 200 here).
#[test]
fn mutated_bags_stream_as_they_read_whole() {
    let topics = [
        ("/pose", "geometry_msgs/msg/PoseStamped"),
        ("/cmd", "geometry_msgs/msg/Twist"),
    ];
    let wants = [Want::new("x", "/pose"), Want::new("vx_body", "/cmd")];
    let mut rng = Rng(12345);
    let dir = scratch();
    let path = dir.path().join("mutated.mcap");
    let mut read = 0;
    for it in 0..200 {
        let indexed = it % 3 != 0;
        let mut bytes = bag(&topics, &two_topics(1000, 300), 3000, indexed);
        for _ in 0..1 + rng.next() % 4 {
            let p = (rng.next() as usize) % bytes.len();
            bytes[p] = rng.next() as u8;
        }
        if rng.next().is_multiple_of(4) {
            let keep = (rng.next() as usize) % bytes.len();
            bytes.truncate(keep.max(8));
        }
        std::fs::write(&path, &bytes).unwrap();
        for stamp in [log::Stamp::Header, log::Stamp::Log] {
            let options = AlignOptions {
                from_clock_start: true,
                ..AlignOptions::default()
            };
            let (whole, streamed) = bag_both(&path, &wants, stamp, &options);
            assert!(
                streamed == whole,
                "bag {it}, {stamp:?}: {whole:?} / {streamed:?}"
            );
            read += usize::from(whole.is_ok());
        }
    }
    // Some still read; most are refused (a chunk whose CRC no longer matches, mostly).
    assert!(read > 10 && read < 390, "{read}");
}
