//! Batch conversion, golden-file comparison and pipeline manners, on the real binary.

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Output;

use common::{root, text};

fn omnidrive(dir: &Path, args: &[&str]) -> Output {
    common::omnidrive(dir, args, None)
}

/// A folder with copies of every shipped CSV trajectory (a planner's path, untimed, is no
/// input for convert).
fn batch_folder() -> (tempfile::TempDir, Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    let mut names = Vec::new();
    for entry in fs::read_dir(root().join("trajectories")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "csv") {
            continue;
        }
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        fs::copy(&path, dir.path().join(&name)).unwrap();
        names.push(name);
    }
    names.sort();
    (dir, names)
}

fn robot() -> String {
    root().join("robots/mixed.yaml").display().to_string()
}

#[test]
fn batch_outputs_equal_single_conversions_for_any_job_count() {
    let (dir, names) = batch_folder();
    let mut outputs: Vec<Vec<Vec<u8>>> = Vec::new();
    for jobs in ["1", "4"] {
        let out_dir = format!("out{jobs}");
        let robot = robot();
        let mut args = vec![
            "convert",
            "--robot",
            robot.as_str(),
            "--out-dir",
            out_dir.as_str(),
            "-j",
            jobs,
        ];
        args.extend(names.iter().map(String::as_str));
        let out = omnidrive(dir.path(), &args);
        assert!(out.status.success(), "{}", text(&out.stderr));
        // Only the warning that jittered_deg.csv (in degrees, read here as radians) earns.
        assert!(
            text(&out.stderr)
                .lines()
                .all(|l| l.starts_with("omnidrive: warning: jittered_deg.csv: the heading spans")),
            "{}",
            text(&out.stderr)
        );
        assert!(out.stdout.is_empty());
        outputs.push(
            names
                .iter()
                .map(|n| fs::read(dir.path().join(&out_dir).join(n)).unwrap())
                .collect(),
        );
    }
    assert_eq!(outputs[0], outputs[1], "-j 1 and -j 4 differ");
    for (name, batch) in names.iter().zip(&outputs[0]) {
        let single = omnidrive(dir.path(), &["convert", "--robot", &robot(), name]);
        assert_eq!(
            &single.stdout, batch,
            "{name}: batch output differs from a single conversion"
        );
    }
}

#[test]
fn a_bad_file_does_not_stop_the_others() {
    let (dir, names) = batch_folder();
    fs::write(
        dir.path().join("broken.csv"),
        "t,x,y,phi\n0,0,0,0\n0.1,oops,0,0\n0.2,0,0,0\n",
    )
    .unwrap();
    let robot = robot();
    let mut args = vec![
        "convert",
        "--robot",
        robot.as_str(),
        "--out-dir",
        "out",
        "broken.csv",
    ];
    args.extend(names.iter().map(String::as_str));
    let out = omnidrive(dir.path(), &args);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("omnidrive: broken.csv: line 3, column 'x': \"oops\" is not a number"),
        "{stderr}"
    );
    assert!(
        stderr.contains(&format!("1 of {} files failed", names.len() + 1)),
        "{stderr}"
    );
    assert!(!dir.path().join("out/broken.csv").exists());
    for name in &names {
        assert!(
            dir.path().join("out").join(name).exists(),
            "{name} was not converted"
        );
    }
    let leftovers: Vec<_> = fs::read_dir(dir.path().join("out")).unwrap().collect();
    assert_eq!(leftovers.len(), names.len(), "temporary files left behind");
}

#[test]
fn duplicate_names_are_refused_before_any_work() {
    let (dir, _) = batch_folder();
    fs::create_dir(dir.path().join("again")).unwrap();
    fs::copy(
        dir.path().join("spin.csv"),
        dir.path().join("again/spin.csv"),
    )
    .unwrap();
    let out = omnidrive(
        dir.path(),
        &[
            "convert",
            "--robot",
            &robot(),
            "--out-dir",
            "out",
            "spin.csv",
            "s_curve.csv",
            "again/spin.csv",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr)
            .contains("spin.csv and again/spin.csv would both be written to out/spin.csv"),
        "{}",
        text(&out.stderr)
    );
    assert!(!dir.path().join("out").exists(), "work started");
    let out = omnidrive(
        dir.path(),
        &[
            "convert",
            "--robot",
            &robot(),
            "spin.csv",
            "s_curve.csv",
            "-o",
            "x.csv",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(!dir.path().join("x.csv").exists());
}

fn golden() -> PathBuf {
    root().join("tests/golden/mecanum__s_curve.csv")
}

#[test]
fn diff_identical_files_exit_zero() {
    let g = golden().display().to_string();
    let out = omnidrive(root(), &["diff", &g, &g]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    assert!(
        text(&out.stdout).starts_with("0 of 3609 cells differ"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn diff_names_a_perturbed_cell_and_accepts_tolerable_ones() {
    let dir = tempfile::tempdir().unwrap();
    let original = fs::read_to_string(golden()).unwrap();
    let mut lines: Vec<String> = original.lines().map(String::from).collect();
    // line 7 (1-based), column 3 = omega_fr
    let mut cells: Vec<String> = lines[6].split(',').map(String::from).collect();
    let v: f64 = cells[2].parse().unwrap();
    cells[2] = format!("{:?}", v * (1.0 + 1e-6));
    lines[6] = cells.join(",");
    fs::write(dir.path().join("off.csv"), lines.join("\n") + "\n").unwrap();
    let g = golden().display().to_string();
    let out = omnidrive(dir.path(), &["diff", &g, "off.csv"]);
    assert_eq!(out.status.code(), Some(1));
    let report = text(&out.stdout);
    assert!(
        report.starts_with("line 7, column 'omega_fr': expected"),
        "{report}"
    );
    assert!(report.contains("1 of 3609 cells differ"), "{report}");
    assert!(report.contains("omega_fr: worst |a - e|"), "{report}");
    let out = omnidrive(dir.path(), &["diff", &g, "off.csv", "--rtol", "1e-5"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    let out = omnidrive(
        dir.path(),
        &["diff", &g, "off.csv", "--columns", "t,omega_fl"],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
}

#[test]
fn diff_header_mismatch_is_one_and_missing_file_is_two() {
    let dir = tempfile::tempdir().unwrap();
    let original = fs::read_to_string(golden()).unwrap();
    fs::write(
        dir.path().join("renamed.csv"),
        original.replacen("omega_fl", "omega_FL", 1),
    )
    .unwrap();
    let g = golden().display().to_string();
    let out = omnidrive(dir.path(), &["diff", &g, "renamed.csv"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        text(&out.stdout).starts_with("headers differ"),
        "{}",
        text(&out.stdout)
    );
    let out = omnidrive(dir.path(), &["diff", &g, "missing.csv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("missing.csv: cannot open"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn tsv_in_gives_tsv_out_and_delimiter_sets_both() {
    let dir = tempfile::tempdir().unwrap();
    let csv = fs::read_to_string(root().join("trajectories/spin.csv")).unwrap();
    fs::write(dir.path().join("spin.tsv"), csv.replace(',', "\t")).unwrap();
    fs::write(dir.path().join("spin.ssv"), csv.replace(',', ";")).unwrap();
    let plain = omnidrive(
        dir.path(),
        &[
            "convert",
            "--robot",
            &robot(),
            &root().join("trajectories/spin.csv").display().to_string(),
        ],
    );
    let want = text(&plain.stdout).replace(',', "\t");
    let tsv = omnidrive(dir.path(), &["convert", "--robot", &robot(), "spin.tsv"]);
    assert_eq!(text(&tsv.stdout), want);
    let out = omnidrive(
        dir.path(),
        &["convert", "--robot", &robot(), "spin.tsv", "-o", "out.csv"],
    );
    assert!(out.status.success());
    assert_eq!(
        fs::read_to_string(dir.path().join("out.csv")).unwrap(),
        text(&plain.stdout)
    );
    let ssv = omnidrive(
        dir.path(),
        &[
            "convert",
            "--robot",
            &robot(),
            "spin.ssv",
            "--delimiter",
            ";",
        ],
    );
    assert_eq!(text(&ssv.stdout), text(&plain.stdout).replace(',', ";"));
}

/// check, retime, odometry and plot take `--delimiter` as convert does: a `;` file gives
/// what the `,` file gives (with `;` in the output where there is one); check without a
/// trajectory refuses it.
#[test]
fn every_command_that_reads_a_file_takes_the_delimiter() {
    let dir = tempfile::tempdir().unwrap();
    let path = fs::read_to_string(root().join("trajectories/s_curve.csv")).unwrap();
    fs::write(dir.path().join("path.csv"), &path).unwrap();
    fs::write(dir.path().join("path.ssv"), path.replace(',', ";")).unwrap();
    // A robot with limits, for retime.
    let robot = root().join("robots/omni4.yaml").display().to_string();
    let run = |args: &[&str]| {
        let out = omnidrive(dir.path(), args);
        assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
        text(&out.stdout)
    };
    let wheels = run(&["convert", "--robot", &robot, "path.csv"]);
    fs::write(dir.path().join("wheels.csv"), &wheels).unwrap();
    fs::write(dir.path().join("wheels.ssv"), wheels.replace(',', ";")).unwrap();
    let semi = ["--delimiter", ";"];
    for (command, file) in [
        ("check", "path"),
        ("retime", "path"),
        ("odometry", "wheels"),
        ("plot", "wheels"),
    ] {
        let mut args = vec![command, "--robot", robot.as_str()];
        let csv = format!("{file}.csv");
        let ssv = format!("{file}.ssv");
        if command == "check" {
            args.push("--json");
        }
        if command == "retime" {
            args.push("-q");
        }
        let plain = run(&[&args[..], &[csv.as_str()]].concat());
        let other = run(&[&args[..], &[ssv.as_str()], &semi[..]].concat());
        let want = match command {
            "retime" | "odometry" => plain.replace(',', ";"),
            // plot's title is the file's name.
            "plot" => plain.replace("wheels.csv", "wheels.ssv"),
            _ => plain.clone(),
        };
        assert_eq!(other, want, "{command}");
        assert!(!plain.is_empty(), "{command}");
    }
    let out = omnidrive(
        dir.path(),
        &["check", "--robot", &robot, "--delimiter", ";"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("--delimiter"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn completions_for_bash_zsh_fish() {
    for shell in ["bash", "zsh", "fish"] {
        let out = omnidrive(root(), &["completions", shell]);
        assert!(out.status.success());
        let script = text(&out.stdout);
        assert!(
            script.contains("omnidrive") && script.contains("convert") && script.contains("robot"),
            "{shell}"
        );
    }
}
