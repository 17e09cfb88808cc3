//! Regressions of issue 20's attacker pass, on the real binary: each test is named after what
//! it guards.

mod common;

use std::path::Path;
use std::process::Output;

use common::{omnidrive, root, text};

/// The shipped robot `name` under `robots/`, as an absolute path.
fn robot(name: &str) -> String {
    root().join("robots").join(name).display().to_string()
}

/// Writes `contents` to `dir/name` and returns its path as text.
fn write(dir: &Path, name: &str, contents: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path.display().to_string()
}

/// Runs `args` in `dir` without standard input.
fn run(dir: &Path, args: &[&str]) -> Output {
    omnidrive(dir, args, None)
}

/// Exit status 2, no panic, and every needle in the one message.
fn assert_bad_input(out: &Output, needles: &[&str]) {
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "expected {needle:?} in: {stderr}");
    }
}

/// The shipped kiwi's text with `from` replaced by `to` (which must occur).
fn kiwi_with(from: &str, to: &str) -> String {
    let kiwi = std::fs::read_to_string(robot("kiwi.yaml")).unwrap();
    assert!(kiwi.contains(from), "{from}");
    kiwi.replace(from, to)
}

// Finding 10.
#[test]
fn retime_to_standard_output_follows_a_tsv_input_with_tabs() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        &["gen", "line", "--duration", "2", "-o", "line.tsv"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out = run(
        dir.path(),
        &["retime", "--robot", &robot("omni4.yaml"), "line.tsv", "-q"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let written = text(&out.stdout);
    assert!(written.starts_with("t\tx\ty\tphi\n"), "{written}");
    assert!(!written.contains(','), "{written}");
    // A named output keeps its own rule: `.csv` is commas.
    let out = run(
        dir.path(),
        &[
            "retime",
            "--robot",
            &robot("omni4.yaml"),
            "line.tsv",
            "-q",
            "-o",
            "fast.csv",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let written = std::fs::read_to_string(dir.path().join("fast.csv")).unwrap();
    assert!(written.starts_with("t,x,y,phi\n"), "{written}");
}

// Finding 13.
#[test]
fn no_friction_at_all_is_refused_at_load_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (mu, says) in [
        ("0", "no traction at all"),
        ("-0.5", "must be a number > 0, got -0.5"),
    ] {
        let file = write(
            dir.path(),
            "kiwi.yaml",
            &kiwi_with("wheel_friction: 0.8", &format!("wheel_friction: {mu}")),
        );
        let out = run(dir.path(), &["check", "--robot", &file]);
        assert_bad_input(&out, &["wheel_friction: must be a number > 0", says]);
        assert!(!text(&out.stderr).contains("rolling resistance"));
    }
}

// Finding 14.
#[test]
fn wheel_names_that_cannot_be_read_back_are_refused_naming_the_wheel() {
    let dir = tempfile::tempdir().unwrap();
    for (name, says) in [
        ("\"front \"", "begins or ends with whitespace"),
        ("\" front\"", "begins or ends with whitespace"),
        ("\"fr,ont\"", "holds a comma or a quote"),
        ("'fr\"ont'", "holds a comma or a quote"),
        ("\"fr\\tont\"", "holds a control character"),
    ] {
        let file = write(
            dir.path(),
            "kiwi.yaml",
            &kiwi_with("name: front", &format!("name: {name}")),
        );
        let out = run(dir.path(), &["check", "--robot", &file]);
        assert_bad_input(&out, &["kiwi.yaml: wheels[0].name: ", says]);
    }
    // Inner spaces and other punctuation read back: still accepted.
    let file = write(
        dir.path(),
        "kiwi.yaml",
        &kiwi_with("name: front", "name: \"front wheel-1\""),
    );
    let out = run(dir.path(), &["check", "--robot", &file]);
    assert!(out.status.success(), "{}", text(&out.stderr));
}

// Finding 15.
#[test]
fn chassis_errors_name_an_unnamed_wheel_by_its_default_name() {
    let dir = tempfile::tempdir().unwrap();
    let mecanum = write(
        dir.path(),
        "m.yaml",
        "model: mecanum\nwheelbase: 0.4\ntrack: 0.3\nradius: 0.05\nwheels:\n  - {}\n  - {delta: 3}\n  - {}\n  - {}\n",
    );
    let out = run(dir.path(), &["check", "--robot", &mecanum]);
    assert_bad_input(&out, &["wheels[1] ('fr').delta: not a wheel key"]);
    assert!(!text(&out.stderr).contains("('')"));
    let ring = write(
        dir.path(),
        "r.yaml",
        "model: omni_ring\nwheel_count: 3\nrobot_radius: 0.2\nradius: 0.05\nwheels:\n  - {}\n  - {}\n  - {radius: 1}\n",
    );
    let out = run(dir.path(), &["check", "--robot", &ring]);
    assert_bad_input(&out, &["wheels[2] ('3').radius: not a wheel key"]);
}
