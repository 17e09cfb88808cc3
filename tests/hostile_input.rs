//! No panic, no abort, bounded time and memory, no non-finite output, nothing in a robot file
//! ignored, and messages that blame the right thing, on the real binary.

mod common;

use std::fs;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::root;

use common::{SHORT_PATH, folder_with_path, kiwi_file, text};

/// Runs `args` in `dir` (standard input empty), failing if it takes longer than `limit`.
fn run_within(dir: &Path, args: &[&str], limit: Duration) -> (Output, Duration) {
    let start = Instant::now();
    let mut child = common::command(dir, args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read the pipes on threads so that a large output cannot block the child.
    let mut stdout = child.stdout.take().unwrap();
    let mut stderr = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut stdout, &mut v).unwrap();
        v
    });
    let err = std::thread::spawn(move || {
        let mut v = Vec::new();
        std::io::Read::read_to_end(&mut stderr, &mut v).unwrap();
        v
    });
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("{args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let elapsed = start.elapsed();
    let output = Output {
        status,
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
    };
    (output, elapsed)
}

fn run(dir: &Path, args: &[&str]) -> Output {
    run_within(dir, args, Duration::from_secs(60)).0
}

/// Exit status 2, no panic, and every needle in the one message.
fn assert_bad_input(out: &Output, needles: &[&str]) {
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.starts_with("omnidrive: "), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "expected {needle:?} in: {stderr}");
    }
}

/// A kiwi robot without mass whose wheels sit `distance` from the centre, with `extra` keys
/// on the first wheel.
fn kiwi_at(distance: &str, extra: &str) -> String {
    format!(
        "model: omni\nangle_unit: deg\nwheels:\n  - {{radius: 0.05, distance: {distance}, theta: -90, alpha: 0{extra}}}\n  - {{radius: 0.05, distance: {distance}, theta: 30, alpha: 120}}\n  - {{radius: 0.05, distance: {distance}, theta: 150, alpha: 240}}\n"
    )
}

#[test]
fn completions_into_a_full_disk_or_a_closed_pipe_do_not_panic() {
    let dir = tempfile::tempdir().unwrap();
    let full = fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let out = common::command(dir.path(), &["completions", "bash"])
        .stdout(full)
        .output()
        .unwrap();
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("No space left"), "{stderr}");
    let out = Command::new("bash")
        .args([
            "-c",
            "set -o pipefail; \"$B\" completions bash | head -c 10",
        ])
        .env("B", env!("CARGO_BIN_EXE_omnidrive"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(out.stderr.is_empty(), "{}", text(&out.stderr));
}

#[test]
fn error_messages_on_a_full_stderr_keep_their_status() {
    let dir = folder_with_path();
    for (args, status) in [
        (vec!["convert", "--robot", "missing.yaml", "path.csv"], 2),
        (vec!["diff", "path.csv", "missing.csv"], 2),
    ] {
        let full = fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let out = common::command(dir.path(), &args)
            .stderr(full)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(status), "{args:?}");
    }
}

#[test]
fn windows_larger_than_the_file_are_too_short_not_an_abort() {
    let dir = folder_with_path();
    for window in ["1000000001", "18446744073709551615"] {
        let out = run(
            dir.path(),
            &[
                "convert",
                "--robot",
                &kiwi_file(),
                "path.csv",
                "--window",
                window,
            ],
        );
        assert_bad_input(&out, &["4 samples", window, "derivative window"]);
    }
}

#[test]
fn a_failed_thread_spawn_falls_back_to_one_thread() {
    let dir = folder_with_path();
    let d = dir.path();
    fs::copy(root().join("trajectories/s_curve.csv"), d.join("a.csv")).unwrap();
    let expected = run(d, &["convert", "--robot", &kiwi_file(), "a.csv"]).stdout;
    // No thread can get a stack this large: every spawn fails.
    let huge_stack = (1u64 << 50).to_string();
    let out = common::command(d, &["convert", "--robot", &kiwi_file(), "a.csv"])
        .env("RUST_MIN_STACK", &huge_stack)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(out.stdout, expected);
    let out = common::command(
        d,
        &[
            "convert",
            "--robot",
            &kiwi_file(),
            "a.csv",
            "path.csv",
            "--out-dir",
            "out",
            "-j",
            "2",
        ],
    )
    .env("RUST_MIN_STACK", &huge_stack)
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(fs::read(d.join("out/a.csv")).unwrap(), expected);
}

#[test]
fn plot_of_extreme_values_is_an_error_not_a_panic_or_a_hang() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (name, rows) in [
        ("speeds.csv", "t,omega_a\n0,1e308\n1,-1e308\n"),
        (
            "path.csv",
            "t,omega_a,x,y\n0,0,1e308,1e308\n1,0,1e308,1e308\n",
        ),
        ("wide.csv", "t,omega_a,x,y\n0,0,-1e308,0\n1,0,1e308,1\n"),
    ] {
        fs::write(d.join(name), rows).unwrap();
        let (out, _) = run_within(d, &["plot", name], Duration::from_secs(30));
        assert_bad_input(&out, &[name, "line 2", "too large to plot"]);
    }
    // Large values that can be drawn are drawn.
    fs::write(
        d.join("big.csv"),
        "t,omega_a,x,y\n0,1e300,1e300,-1e300\n1,1e300,1e300,1e300\n",
    )
    .unwrap();
    let (out, _) = run_within(d, &["plot", "big.csv"], Duration::from_secs(30));
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn csv_lines_longer_than_a_mebibyte_are_an_error_naming_the_line() {
    let dir = folder_with_path();
    let d = dir.path();
    let (out, _) = run_within(
        d,
        &["convert", "--robot", &kiwi_file(), "/dev/zero"],
        Duration::from_secs(30),
    );
    assert_bad_input(&out, &["/dev/zero: line 1", "longer than 1 MiB"]);
    let long = format!("{SHORT_PATH}{}\n", "1".repeat(2 << 20));
    fs::write(d.join("long.csv"), long).unwrap();
    let out = run(d, &["convert", "--robot", &kiwi_file(), "long.csv"]);
    assert_bad_input(&out, &["long.csv: line 6", "longer than 1 MiB"]);
    let out = run(d, &["diff", "long.csv", "path.csv"]);
    assert_bad_input(&out, &["line 6", "longer than 1 MiB"]);
}

#[test]
fn robot_file_reading_is_capped() {
    let dir = folder_with_path();
    let (out, _) = run_within(
        dir.path(),
        &["check", "--robot", "/dev/zero"],
        Duration::from_secs(30),
    );
    assert_bad_input(&out, &["/dev/zero", "larger than 1 MiB"]);
}

#[test]
fn deeply_nested_yaml_is_refused_in_well_under_a_second() {
    let dir = folder_with_path();
    let d = dir.path();
    let flow = format!(
        "model: omni\nwheels: {}{}\n",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let block = format!("model: omni\nwheels:\n{}x\n", "- ".repeat(100_000));
    for (name, yaml) in [("flow.yaml", flow), ("block.yaml", block)] {
        fs::write(d.join(name), yaml).unwrap();
        let (out, took) = run_within(d, &["check", "--robot", name], Duration::from_secs(30));
        assert_bad_input(&out, &[name, "nested deeper than"]);
        assert!(took < Duration::from_millis(900), "{name} took {took:?}");
    }
}

#[test]
fn gen_refuses_sizes_whose_output_overflows() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (args, needle) in [
        (["gen", "spin", "--turns", "1e308"], "--turns"),
        (["gen", "circle", "--radius", "1e308"], "--radius"),
    ] {
        let out = run(d, &args);
        assert_bad_input(&out, &[needle, "too large"]);
        assert!(out.stdout.is_empty());
    }
    let out = run(d, &["gen", "circle", "--radius", "8e307"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    for cell in text(&out.stdout).lines().skip(1).flat_map(|l| l.split(',')) {
        assert!(cell.parse::<f64>().unwrap().is_finite(), "{cell}");
    }
}

#[test]
fn max_torque_or_wheel_inertia_without_mass_is_refused() {
    let dir = folder_with_path();
    let d = dir.path();
    for key in ["max_torque", "inertia"] {
        fs::write(d.join("r.yaml"), kiwi_at("0.19", &format!(", {key}: 0.1"))).unwrap();
        let out = run(d, &["check", "--robot", "r.yaml", "path.csv"]);
        assert_bad_input(&out, &[&format!("wheels[0] ('1').{key}"), "without `mass`"]);
    }
}

#[test]
fn huge_distance_is_blamed_on_distance_not_radius() {
    check_refuses(
        &kiwi_at("1e308", ""),
        &["wheels[0] ('1').distance", "1e308"],
        "radius",
    );
}

/// `check` refuses the robot file `yaml` as bad input with a message saying all of `says`
/// and never `never`.
fn check_refuses(yaml: &str, says: &[&str], never: &str) {
    let dir = folder_with_path();
    let d = dir.path();
    fs::write(d.join("r.yaml"), yaml).unwrap();
    let out = run(d, &["check", "--robot", "r.yaml"]);
    assert_bad_input(&out, says);
    assert!(!text(&out.stderr).contains(never), "{}", text(&out.stderr));
}

/// Wheels 1e154 m and more from the centre are not on one line; but next to 5 cm wheels the
/// spin column of J₀ dwarfs the others, J₀ is numerically singular, and odometry's J₀⁺ would
/// give inf (or, for a robot 1e-300 m small, a wrong path): refused as singular, not as
/// collinear.
#[test]
fn far_apart_wheels_are_not_called_collinear() {
    for distance in ["1.4e154", "1e200", "1e250", "1e-300"] {
        check_refuses(
            &kiwi_at(distance, ""),
            &["numerically singular"],
            "straight line",
        );
    }
    let dir = folder_with_path();
    let d = dir.path();
    fs::write(d.join("r.yaml"), kiwi_at("1e6", "")).unwrap();
    let out = run(d, &["check", "--robot", "r.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn mass_beyond_f64_is_out_of_range_not_a_string() {
    let robot = fs::read_to_string(root().join("robots/kiwi.yaml")).unwrap();
    check_refuses(
        &robot.replace("mass: 8.5", "mass: 1e400"),
        &["mass", "1e400 is out of range"],
        "string",
    );
}

#[test]
fn order_too_high_names_the_order_not_a_time_step() {
    let dir = folder_with_path();
    let out = run(
        dir.path(),
        &[
            "convert",
            "--robot",
            &kiwi_file(),
            "path.csv",
            "--window",
            "201",
            "--order",
            "200",
        ],
    );
    assert_bad_input(&out, &["--order", "200"]);
    assert!(
        !text(&out.stderr).contains("times"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn cr_only_files_report_the_physical_line() {
    let dir = folder_with_path();
    let d = dir.path();
    fs::write(
        d.join("cr.csv"),
        "t,x,y,phi\r0,0,0,0\r\r0.1,0,0,0\r0.2,zz,0,0\r",
    )
    .unwrap();
    let out = run(d, &["convert", "--robot", &kiwi_file(), "cr.csv"]);
    assert_bad_input(&out, &["cr.csv: line 5, column 'x'"]);
}

#[test]
fn diff_line_numbers_count_blank_lines() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fs::write(d.join("a.csv"), "t,x\n\n0,1\n\n\n1,2\n").unwrap();
    fs::write(d.join("b.csv"), "t,x\n\n0,1\n\n\n1,3\n").unwrap();
    let out = run(d, &["diff", "a.csv", "b.csv"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("line 6, column 'x'"),
        "{}",
        text(&out.stdout)
    );
    fs::write(d.join("c.csv"), "t,x\r0,1\r\r1,3\r").unwrap();
    let out = run(d, &["diff", "a.csv", "c.csv"]);
    assert!(
        text(&out.stdout).contains("line 6, column 'x'"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn diff_of_inf_and_nan_with_itself_reports_no_error() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fs::write(d.join("a.csv"), "t,x,y\n0,inf,nan\n1,-inf,1\n").unwrap();
    let out = run(d, &["diff", "a.csv", "a.csv"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    assert!(!text(&out.stdout).contains("inf"), "{}", text(&out.stdout));
}

#[test]
fn one_row_plot_does_not_mention_the_derivative_window() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("one.csv"), "t,omega_a\n0,1\n").unwrap();
    let out = run(dir.path(), &["plot", "one.csv"]);
    assert_bad_input(&out, &["one.csv", "at least 2"]);
    assert!(
        !text(&out.stderr).contains("derivative"),
        "{}",
        text(&out.stderr)
    );
}
