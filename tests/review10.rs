//! Review of issue 23's streamed logs (commits acd2306..dbb64e0): attacks on the rule that
//! a streamed log's rows, warnings and errors are those of reading it whole and aligning
//! it, and on the two-thread first pass over a data log.
//!
//! Tests marked `FAILS:` show a bug (they fail on dbb64e0); the others confirm an attack
//! that found nothing and stay as guards.

use std::io::{Read, Write};
use std::process::{Command, Stdio};

use omnidrive::log::{self, AlignOptions, Clock, Tell, Told, Want};

#[path = "common/datalog.rs"]
mod datalog;
use datalog::Log;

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

/// The map of [`encoder_log`]'s entries for a mecanum robot.
const MAP: &str = "pos_fl=/Drive/FL/Position,pos_fr=/Drive/FR/Position,\
                   pos_rl=/Drive/RL/Position,pos_rr=/Drive/RR/Position,gyro=/Gyro/Yaw";

/// A data log of four encoders and a gyro, every record in time order, 100 Hz; the gyro's
/// sample `nan_at` (if any) a NaN, and the gyro starting `late` samples after the encoders.
fn encoder_log(n: u64, nan_at: Option<u64>, late: u64) -> Vec<u8> {
    let names = [
        "/Drive/FL/Position",
        "/Drive/FR/Position",
        "/Drive/RL/Position",
        "/Drive/RR/Position",
        "/Gyro/Yaw",
    ];
    let mut log = Log::new();
    for (k, name) in names.iter().enumerate() {
        log.start(k as u32 + 1, name, "double");
    }
    for i in 0..n {
        let t = 10_000 * (i + 1);
        for k in 0..4u32 {
            log.double(k + 1, t, i as f64 * 0.01 * f64::from(k + 1));
        }
        if i >= late {
            let gyro = if nan_at == Some(i) {
                f64::NAN
            } else {
                i as f64 * 1e-3
            };
            log.double(5, t, gyro);
        }
    }
    log.bytes()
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
        let phi = if nan_at == Some(i) { f64::NAN } else { 0.05 * s };
        log.double(3, t, phi);
    }
    log.bytes()
}

const POSE_MAP: &str = "x=/x,y=/y,phi=/phi";

/// FAILS: `convert LOG -o /dev/full` of a log with a NaN late in it. Reading the log whole
/// (what `--strict` does, and what the streamed rows must equal) refuses it before any row is
/// written: "NaN is not a finite number", exit 2. Streamed, the output fails first, and
/// `convert_one`'s `located` (src/bin/omnidrive/main.rs:468) does not call `at.locate` on an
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

/// FAILS: `convert LOG | head -1` of a log with a NaN late in it: reading whole says the
/// log's error (exit 2, nothing on standard output); streamed, rows are written, the pipe
/// closes and the run exits 0 without a word (the closed pipe is an output failure:
/// main.rs:468 skips `at.locate`, so the log's verdict is never asked).
#[test]
fn a_closed_pipe_hides_the_logs_own_error() {
    let dir = scratch();
    let path = dir.path().join("late.wpilog");
    std::fs::write(&path, pose_log(20_000, Some(19_000), 0)).unwrap();
    let log = path.to_str().unwrap();
    let args = ["convert", "-q", "-r", "robots/kiwi.yaml", log, "--map", POSE_MAP];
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
        child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
        (child.wait().unwrap().code(), err)
    };
    let (code, whole) = head_1(&["--strict"]);
    assert_eq!(code, Some(2), "{whole}");
    assert!(whole.contains("NaN is not a finite number"), "{whole}");
    assert_eq!(head_1(&[]), (Some(2), whole));
}

/// FAILS: `convert LOG -o /dev/full` of a log whose `/y` starts 3 samples late (3 rows dropped
/// at the start, a warning). Read whole, the warning is told before any row, then the write
/// fails. Streamed, the dropped rows are told only when the rows end (`Maker::last`) or when
/// the log's verdict is asked (`RowClock::settle`); an output failure does neither
/// (main.rs:468), so the warning is never told.
#[test]
fn an_output_failure_loses_the_dropped_rows_warning() {
    let dir = scratch();
    let path = dir.path().join("late_y.wpilog");
    std::fs::write(&path, pose_log(20_000, None, 3)).unwrap();
    let log = path.to_str().unwrap();
    let args = [
        "convert", "-q", "-r", "robots/kiwi.yaml", log, "--map", POSE_MAP, "-o", "/dev/full",
    ];
    let (code, said) = run(&args);
    assert_eq!(code, Some(1), "{said}");
    assert!(said.contains("No space left"), "{said}");
    assert!(
        said.contains("dropped 3 rows of '/x' before the first sample of '/y'"),
        "{said}"
    );
}
