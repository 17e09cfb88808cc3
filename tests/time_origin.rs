//! `--time-origin first` on the real binary: epoch nanosecond stamps keep their steps.

mod common;

use std::fs;

use common::{kiwi_file, omnidrive, text};

/// A pose path of 300 rows stamped in ROS epoch nanoseconds, 10 ms apart.
fn epoch_path() -> String {
    let mut csv = String::from("stamp_ns,x,y,phi\n");
    for k in 0..300u64 {
        let s = k as f64 / 300.0;
        let x = 0.5 * s * s * (3.0 - 2.0 * s);
        csv.push_str(&format!(
            "{},{x},0,0\n",
            1_700_000_000_000_000_000u64 + k * 10_000_000
        ));
    }
    csv
}

/// Guards the precision of epoch stamps: every step is 0.01 s to the last bit.
#[test]
fn epoch_nanoseconds_from_the_first_keep_every_step_exactly() {
    let dir = tempfile::tempdir().unwrap();
    fs::write(dir.path().join("epoch.csv"), epoch_path()).unwrap();
    let args = [
        "convert",
        "--robot",
        &kiwi_file(),
        "epoch.csv",
        "--map",
        "t=stamp_ns",
        "--time-unit",
        "ns",
    ];
    let first = [&args[..], &["--time-origin", "first"]].concat();
    let out = omnidrive(dir.path(), &first, None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        !text(&out.stderr).contains("epoch"),
        "{}",
        text(&out.stderr)
    );
    let rows = text(&out.stdout);
    let times: Vec<f64> = rows
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 300);
    for (k, t) in times.iter().enumerate() {
        assert_eq!(*t, k as f64 / 100.0, "row {k}");
    }
    // As written, the first time is 1.7e9 s: a warning says so and names the option; the
    // stamps as doubles lose the step (no two rows 0.01 s apart in doubles of that size).
    let out = omnidrive(dir.path(), &args, None);
    let err = text(&out.stderr);
    assert!(
        err.contains("epoch.csv: the first time is 1.7e9 s, which looks like an epoch")
            && err.contains("pass --time-origin first"),
        "{err}"
    );
}

#[test]
fn time_origin_without_a_trajectory_is_a_usage_error() {
    let out = omnidrive(
        common::root(),
        &["check", "--robot", &kiwi_file(), "--time-origin", "first"],
        None,
    );
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
}
