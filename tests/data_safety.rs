//! Data safety and exit statuses a CI job can trust, on the real binary: an output never
//! replaces an input, only regular files are replaced, a signal leaves nothing behind, a closed
//! pipe never turns a verdict into success, and statuses follow the cause.

mod common;

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::root;

use common::{SHORT_PATH, folder_with_path, kiwi_file, text};

fn run(dir: &Path, args: &[&str]) -> Output {
    common::omnidrive(dir, args, None)
}

/// Exit status 2, no panic, and every needle in the message.
fn assert_refused(out: &Output, needles: &[&str]) {
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "expected {needle:?} in: {stderr}");
    }
}

/// Temporary files (`.omnidrive-*.tmp`) in `dir`.
fn temp_files(dir: &Path) -> Vec<PathBuf> {
    fs::read_dir(dir)
        .map(|entries| {
            entries
                .map(|e| e.unwrap().path())
                .filter(|p| {
                    p.file_name()
                        .unwrap()
                        .to_string_lossy()
                        .starts_with(".omnidrive-")
                })
                .collect()
        })
        .unwrap_or_default()
}

fn mkfifo(path: &Path) {
    let status = Command::new("mkfifo").arg(path).status().unwrap();
    assert!(status.success());
}

#[test]
fn output_onto_the_trajectory_is_refused_by_file_not_spelling() {
    let dir = folder_with_path();
    let d = dir.path();
    fs::write(d.join("wheels.csv"), "t,omega_1\n0,1\n").unwrap();
    std::os::unix::fs::symlink("path.csv", d.join("link.csv")).unwrap();
    fs::hard_link(d.join("path.csv"), d.join("hard.csv")).unwrap();
    let robot = kiwi_file();
    for (input, output) in [
        ("path.csv", "./path.csv"),
        ("path.csv", "path.csv"),
        ("link.csv", "path.csv"),
        ("path.csv", "link.csv"),
        ("hard.csv", "path.csv"),
    ] {
        let out = run(d, &["convert", "--robot", &robot, input, "-o", output]);
        assert_refused(&out, &[input, output, "same file"]);
    }
    let out = run(d, &["convert", "--robot", &robot, "path.csv", "-o", &robot]);
    assert_refused(&out, &["same file"]);
    let out = run(
        d,
        &[
            "odometry",
            "--robot",
            &robot,
            "wheels.csv",
            "-o",
            "./wheels.csv",
        ],
    );
    assert_refused(&out, &["./wheels.csv", "same file"]);
    let out = run(d, &["plot", "wheels.csv", "-o", "wheels.csv"]);
    assert_refused(&out, &["wheels.csv", "same file"]);
    assert_eq!(fs::read_to_string(d.join("path.csv")).unwrap(), SHORT_PATH);
    assert_eq!(
        fs::read_to_string(d.join("wheels.csv")).unwrap(),
        "t,omega_1\n0,1\n"
    );
    assert!(temp_files(d).is_empty());
}

#[test]
fn out_dir_that_would_replace_an_input_is_refused_before_any_work() {
    let dir = folder_with_path();
    let d = dir.path();
    fs::create_dir(d.join("out")).unwrap();
    fs::write(d.join("out/a.csv"), SHORT_PATH).unwrap();
    let out = run(
        d,
        &[
            "convert",
            "--robot",
            &kiwi_file(),
            "path.csv",
            "out/a.csv",
            "--out-dir",
            "out",
        ],
    );
    assert_refused(&out, &["out/a.csv", "same file"]);
    assert_eq!(fs::read_to_string(d.join("out/a.csv")).unwrap(), SHORT_PATH);
    assert!(
        !d.join("out/path.csv").exists(),
        "no work before the refusal"
    );
}

#[test]
fn fifo_output_is_written_straight_through() {
    let dir = folder_with_path();
    let d = dir.path();
    let expected = run(d, &["convert", "--robot", &kiwi_file(), "path.csv"]).stdout;
    let fifo = d.join("out.fifo");
    mkfifo(&fifo);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read(fifo).unwrap())
    };
    let out = run(
        d,
        &[
            "convert",
            "--robot",
            &kiwi_file(),
            "path.csv",
            "-o",
            "out.fifo",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(reader.join().unwrap(), expected);
    use std::os::unix::fs::FileTypeExt;
    assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    assert!(temp_files(d).is_empty());
}

#[test]
fn devices_are_never_renamed_over() {
    use std::os::unix::fs::FileTypeExt;
    let dir = folder_with_path();
    let d = dir.path();
    let out = run(
        d,
        &[
            "convert",
            "--robot",
            &kiwi_file(),
            "path.csv",
            "-o",
            "/dev/null",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    let expected = run(d, &["convert", "--robot", &kiwi_file(), "path.csv"]).stdout;
    let out = run(
        d,
        &[
            "convert",
            "--robot",
            &kiwi_file(),
            "path.csv",
            "-o",
            "/dev/stdout",
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(out.stdout, expected);
    assert!(
        fs::symlink_metadata("/dev/stdout")
            .unwrap()
            .file_type()
            .is_symlink()
    );
}

#[test]
fn output_folder_or_missing_folder_fails_before_the_conversion_starts() {
    let dir = folder_with_path();
    let d = dir.path();
    fs::create_dir(d.join("sub")).unwrap();
    for (output, needle) in [
        ("sub", "sub: is a folder"),
        ("no/such/out.csv", "cannot write in folder no/such"),
    ] {
        // Standard input stays open: the command must fail without waiting for it.
        let mut child = common::command(d, &["convert", "--robot", &kiwi_file(), "-o", output])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let stdin = child.stdin.take();
        let out = wait_within(child, Duration::from_secs(20));
        drop(stdin);
        assert_refused(&out, &[needle]);
    }
    assert!(d.join("sub").is_dir());
}

#[test]
fn folder_as_trajectory_is_bad_input() {
    let dir = folder_with_path();
    let d = dir.path();
    let out = run(d, &["convert", "--robot", &kiwi_file(), "."]);
    assert_refused(&out, &[".: is a folder"]);
    let out = run(d, &["diff", ".", "path.csv"]);
    assert_refused(&out, &["is a folder"]);
    let out = run(d, &["check", "--robot", ".", "path.csv"]);
    assert_refused(&out, &["is a folder"]);
}

#[test]
fn too_many_open_files_for_the_temp_file_is_a_system_failure() {
    let dir = folder_with_path();
    let d = dir.path();
    let bin = env!("CARGO_BIN_EXE_omnidrive");
    let robot = kiwi_file();
    let mut seen = false;
    for limit in 3..24 {
        let out = Command::new("bash")
            .args(["-c", &format!("ulimit -n {limit} && exec \"$0\" \"$@\"")])
            .args([
                bin, "convert", "--robot", &robot, "path.csv", "-o", "out.csv",
            ])
            .current_dir(d)
            .output()
            .unwrap();
        let stderr = text(&out.stderr);
        assert!(!stderr.contains("panicked"), "{stderr}");
        if stderr.contains("cannot create a temporary file") {
            assert_eq!(out.status.code(), Some(1), "{stderr}");
            assert!(stderr.contains("Too many open files"), "{stderr}");
            seen = true;
        }
        if out.status.success() {
            break;
        }
    }
    assert!(seen, "no descriptor limit made the temporary file fail");
    assert!(temp_files(d).is_empty());
}

/// Waits for `child` at most `limit`, killing it (and failing) when it takes longer.
fn wait_within(mut child: Child, limit: Duration) -> Output {
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    child.wait_with_output().unwrap()
}

/// Waits until a temporary output file exists in `dir`.
fn wait_for_temp(dir: &Path) {
    let start = Instant::now();
    while temp_files(dir).is_empty() {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "no temporary file appeared"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Starts `args` in `dir` with `feed` on a standard input left open, waits for its temporary
/// file in `out_dir`, sends `signal`, and returns the output.
fn interrupt(dir: &Path, args: &[&str], feed: &[u8], out_dir: &Path, signal: &str) -> Output {
    let mut child = common::command(dir, args)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    stdin.write_all(feed).unwrap();
    wait_for_temp(out_dir);
    let status = Command::new("kill")
        .args(["-s", signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = wait_within(child, Duration::from_secs(30));
    drop(stdin);
    out
}

/// The conventional status after `signal`: 128 + its number.
fn status_after(signal: &str) -> i32 {
    128 + match signal {
        "HUP" => 1,
        "INT" => 2,
        "TERM" => 15,
        _ => unreachable!(),
    }
}

#[test]
fn signals_remove_the_temp_file_and_keep_the_previous_output() {
    let dir = folder_with_path();
    let d = dir.path();
    let robot = kiwi_file();
    let wheels = "t,omega_front,omega_rear_left,omega_rear_right\n0,0,0,0\n";
    let cases: [(&[&str], &[u8]); 4] = [
        (
            &["convert", "--robot", &robot, "-o", "out.csv"],
            SHORT_PATH.as_bytes(),
        ),
        (
            &["odometry", "--robot", &robot, "-o", "out.csv"],
            wheels.as_bytes(),
        ),
        (&["plot", "-o", "out.csv"], b"t,omega_a\n0,1\n"),
        (
            &[
                "gen",
                "line",
                "--duration",
                "1e5",
                "--rate",
                "1e4",
                "-o",
                "out.csv",
            ],
            b"",
        ),
    ];
    for signal in ["INT", "TERM", "HUP"] {
        for (args, feed) in cases {
            fs::write(d.join("out.csv"), "precious\n").unwrap();
            let out = interrupt(d, args, feed, d, signal);
            let what = format!("{args:?} on SIG{signal}: {}", text(&out.stderr));
            assert_eq!(out.status.code(), Some(status_after(signal)), "{what}");
            assert!(temp_files(d).is_empty(), "{what}");
            assert_eq!(fs::read_to_string(d.join("out.csv")).unwrap(), "precious\n");
        }
    }
}

#[test]
fn a_signal_during_a_batch_removes_every_temp_file() {
    let dir = folder_with_path();
    let d = dir.path();
    fs::create_dir(d.join("out")).unwrap();
    fs::write(d.join("out/slow.csv"), "precious\n").unwrap();
    mkfifo(&d.join("slow.csv"));
    let robot = kiwi_file();
    let args = [
        "convert",
        "--robot",
        &robot,
        "path.csv",
        "slow.csv",
        "--out-dir",
        "out",
    ];
    let child = common::command(d, &args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Opening the FIFO waits for the batch to open it; the rows then stop half-way.
    let mut fifo = fs::OpenOptions::new()
        .write(true)
        .open(d.join("slow.csv"))
        .unwrap();
    fifo.write_all(SHORT_PATH.as_bytes()).unwrap();
    wait_for_temp(&d.join("out"));
    let status = Command::new("kill")
        .args(["-s", "TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = wait_within(child, Duration::from_secs(30));
    drop(fifo);
    assert_eq!(out.status.code(), Some(143), "{}", text(&out.stderr));
    assert!(temp_files(&d.join("out")).is_empty());
    assert_eq!(
        fs::read_to_string(d.join("out/slow.csv")).unwrap(),
        "precious\n"
    );
}

/// Runs `script` under bash with pipefail, `$B` being the binary.
fn pipeline(dir: &Path, script: &str) -> Output {
    Command::new("bash")
        .args(["-c", &format!("set -o pipefail; {script}")])
        .env("B", env!("CARGO_BIN_EXE_omnidrive"))
        .current_dir(dir)
        .output()
        .unwrap()
}

#[test]
fn closed_pipe_keeps_the_diff_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Enough differing columns that the report overflows any pipe buffer.
    let columns = 5000;
    let header: Vec<String> = (0..columns).map(|k| format!("column_{k}")).collect();
    let row = |v: f64| vec![v.to_string(); columns].join(",");
    let a = format!("{}\n{}\n", header.join(","), row(1.0));
    let b = format!("{}\n{}\n", header.join(","), row(2.0));
    fs::write(d.join("a.csv"), a).unwrap();
    fs::write(d.join("b.csv"), b).unwrap();
    for _ in 0..5 {
        let out = pipeline(d, "\"$B\" diff a.csv b.csv | head -1");
        assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
        assert_eq!(text(&out.stdout).lines().count(), 1);
        assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
    }
}

#[test]
fn closed_pipe_keeps_the_check_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let robot = fs::read_to_string(root().join("robots/omni4.yaml")).unwrap();
    fs::write(
        d.join("slow.yaml"),
        robot.replace("max_speed: 30", "max_speed: 0.5"),
    )
    .unwrap();
    let path = root()
        .join("trajectories/s_curve.csv")
        .display()
        .to_string();
    for json in ["", "--json"] {
        for _ in 0..10 {
            let out = pipeline(
                d,
                &format!("\"$B\" check --robot slow.yaml '{path}' {json} | true"),
            );
            assert_eq!(out.status.code(), Some(3), "{}", text(&out.stderr));
            assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
        }
    }
}
