//! End-to-end: the real binary on every shipped robot × trajectory, and on the options that
//! change the numbers, compared byte for byte with golden files under `tests/golden/`.
//!
//! Regenerate after an intended change with
//!     OMNIDRIVE_BLESS=1 cargo test --test golden
//! and review the diff: a golden file freezes whatever the code did, right or wrong. The
//! physics itself is checked by `tests/physics.rs` and `tests/numerics.rs`.

use std::path::Path;
mod common;

use common::TRAJECTORIES;

const ROBOTS: [&str; 4] = ["kiwi", "omni4", "mecanum", "mixed"];

/// Option variants: (robot, trajectory, name, extra arguments).
const VARIANTS: [(&str, &str, &str, &[&str]); 7] = [
    ("mecanum", "s_curve", "state", &["--emit", "state"]),
    (
        "mecanum",
        "s_curve",
        "as_printed",
        &["--as-printed", "--emit", "state"],
    ),
    (
        "kiwi",
        "s_curve",
        "window7",
        &["--window", "7", "--order", "3", "--emit", "state"],
    ),
    (
        "omni4",
        "arc_body_twist",
        "start",
        &["--start=1,-0.5,0.3", "--emit", "state"],
    ),
    (
        "mixed",
        "strafe_twist",
        "start_deg",
        &[
            "--start",
            "0,0,90",
            "--heading-unit",
            "deg",
            "--emit",
            "state",
        ],
    ),
    ("mixed", "spin", "precision", &["--precision", "6"]),
    (
        "kiwi",
        "spin",
        "no_unwrap",
        &["--no-unwrap", "--emit", "state"],
    ),
];

fn run(robot: &str, trajectory: &str, extra: &[&str]) -> String {
    let mut cmd = common::command(common::root(), &[]);
    cmd.arg("convert")
        .arg("--robot")
        .arg(format!("robots/{robot}.yaml"))
        .arg(format!("trajectories/{trajectory}.csv"))
        .args(extra);
    if trajectory.ends_with("_deg") {
        cmd.args(["--heading-unit", "deg"]);
    }
    let out = cmd.output().expect("the binary runs");
    assert!(
        out.status.success(),
        "{robot} × {trajectory}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

fn compare(name: &str, actual: &str) -> Result<(), String> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.csv"));
    if std::env::var_os("OMNIDRIVE_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, actual).unwrap();
        return Ok(());
    }
    let expected = std::fs::read_to_string(&path)
        .map_err(|e| format!("{name}: cannot read {}: {e}", path.display()))?;
    if expected == actual {
        return Ok(());
    }
    let (e, a): (Vec<&str>, Vec<&str>) = (expected.lines().collect(), actual.lines().collect());
    let first = e
        .iter()
        .zip(&a)
        .position(|(x, y)| x != y)
        .unwrap_or(e.len().min(a.len()));
    Err(format!(
        "{name}: differs from its golden file at line {} ({} vs {} lines)\n  - {}\n  + {}",
        first + 1,
        e.len(),
        a.len(),
        e.get(first).unwrap_or(&"<end>"),
        a.get(first).unwrap_or(&"<end>")
    ))
}

#[test]
fn every_robot_and_trajectory_matches_its_golden_file() {
    let mut failures = Vec::new();
    for robot in ROBOTS {
        for trajectory in TRAJECTORIES {
            let out = run(robot, trajectory, &[]);
            if let Err(e) = compare(&format!("{robot}__{trajectory}"), &out) {
                failures.push(e);
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn option_variants_match_their_golden_files() {
    let mut failures = Vec::new();
    for (robot, trajectory, name, extra) in VARIANTS {
        let out = run(robot, trajectory, extra);
        if let Err(e) = compare(&format!("{robot}__{trajectory}__{name}"), &out) {
            failures.push(e);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn output_is_deterministic() {
    let a = run("mixed", "jittered_deg", &["--emit", "state"]);
    let b = run("mixed", "jittered_deg", &["--emit", "state"]);
    assert_eq!(a, b);
}
