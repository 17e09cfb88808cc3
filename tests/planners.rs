//! The planners' files through the command line (issue 22): Choreo `.traj` and PathPlanner
//! `.path` in, a Choreo `.traj` out, and the verdicts of check and retime on them agreeing.

mod common;

use common::{omnidrive, parse_csv, root, text};

const FRC: &str = "robots/mecanum_frc.yaml";
const TRAJ: &str = "trajectories/frc_mecanum_example.traj";
const PATH: &str = "trajectories/frc_mecanum_example.path";

/// Runs the binary in the repository's root.
fn run(args: &[&str]) -> std::process::Output {
    omnidrive(root(), args, None)
}

/// The retime summary's duration, s.
fn summary_duration(stderr: &str) -> f64 {
    let at = stderr.find("retime: ").expect("a summary") + "retime: ".len();
    stderr[at..].split(' ').next().unwrap().parse().unwrap()
}

/// A Choreo trajectory's samples (JSON values) from its text.
fn traj_samples(text: &str) -> Vec<serde_json::Value> {
    let doc: serde_json::Value = serde_json::from_str(text).unwrap();
    doc["trajectory"]["samples"].as_array().unwrap().clone()
}

/// convert takes a Choreo trajectory's velocities and accelerations as given: `--emit state`
/// writes them back, and differentiating its poses instead gives the same within the
/// stencil's error on 20 ms samples.
#[test]
fn a_choreo_trajectory_converts_with_its_own_motion() {
    let given = run(&["convert", "-r", FRC, TRAJ, "--emit", "state"]);
    assert!(given.status.success(), "{}", text(&given.stderr));
    let (header, rows) = parse_csv(&text(&given.stdout));
    assert_eq!(
        &header[..10],
        [
            "t", "x", "y", "phi", "dx", "dy", "dphi", "ddx", "ddy", "ddphi"
        ]
    );
    let samples = traj_samples(&std::fs::read_to_string(root().join(TRAJ)).unwrap());
    assert_eq!(rows.len(), samples.len());
    for (row, s) in rows.iter().zip(&samples) {
        for (col, key) in [
            "t", "x", "y", "heading", "vx", "vy", "omega", "ax", "ay", "alpha",
        ]
        .iter()
        .enumerate()
        {
            assert_eq!(row[col], s[key].as_f64().unwrap(), "{key}");
        }
    }
    let derived = run(&[
        "convert",
        "-r",
        FRC,
        TRAJ,
        "--emit",
        "state",
        "--differentiate",
    ]);
    assert!(derived.status.success(), "{}", text(&derived.stderr));
    let (_, derived) = parse_csv(&text(&derived.stdout));
    // Inside the ends (one-sided there), the central difference of the poses is the mean
    // velocity over [t − h, t + h]: it misses v(t) by at most h/2 times how far the
    // acceleration strays from a(t) there (read at the samples, with room for between
    // them), plus Choreo's 1e-5 rounding of the poses over 2h.
    let n = rows.len();
    let mut checked = 0;
    for i in 2..n - 2 {
        for c in 4..7 {
            let stray = [i - 1, i + 1]
                .iter()
                .map(|&j| (rows[j][c + 3] - rows[i][c + 3]).abs())
                .fold(0.0f64, f64::max);
            let h = (rows[i + 1][0] - rows[i - 1][0]) / 2.0;
            let bound = 1.5 * h / 2.0 * stray + 2e-5 / (2.0 * h);
            let error = (rows[i][c] - derived[i][c]).abs();
            assert!(error <= bound, "row {i}, {}: {error} > {bound}", header[c]);
            checked += 1;
        }
    }
    assert_eq!(checked, 3 * (n - 4));
}

/// check on the example trajectory (PathPlannerLib's swerve timing) finds the mecanum base
/// over its limits, says where, and its slowed and retimed durations; retime's .traj of the
/// same passes check, and its summary duration is the check's retimed one.
#[test]
fn check_and_retime_agree_on_a_choreo_trajectory() {
    let checked = run(&["check", "-r", FRC, TRAJ]);
    assert_eq!(checked.status.code(), Some(3), "{}", text(&checked.stderr));
    let out = text(&checked.stdout);
    assert!(
        out.contains("Choreo trajectory \"frc_mecanum_example\": 3.971 s"),
        "{out}"
    );
    assert!(out.contains("broken from t = "), "{out}");
    assert!(out.contains("after waypoint 1 (t = 1.404 s)"), "{out}");
    let json = run(&["check", "-r", FRC, TRAJ, "--json"]);
    let report: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let planner = &report["planner"];
    let k = report["slowdown"].as_f64().unwrap();
    assert!(k > 1.1, "{k}");
    assert!((planner["slowed_duration"].as_f64().unwrap() - k * 3.97128).abs() < 1e-9);
    let breaks = planner["breaks"].as_array().unwrap();
    assert!(!breaks.is_empty());
    // Every break is a limit the report calls exceeded, and they come first broken first.
    for pair in breaks.windows(2) {
        assert!(pair[0]["first_exceeded_t"].as_f64() <= pair[1]["first_exceeded_t"].as_f64());
    }
    let retimed_in_check = planner["retimed_duration"].as_f64().unwrap();

    let dir = tempfile::tempdir().unwrap();
    let fast = dir.path().join("fast.traj");
    let fast = fast.to_str().unwrap();
    let retimed = run(&["retime", "-r", FRC, TRAJ, "-o", fast]);
    assert!(retimed.status.success(), "{}", text(&retimed.stderr));
    assert_eq!(
        summary_duration(&text(&retimed.stderr)),
        (retimed_in_check * 1e3).round() / 1e3
    );
    let again = run(&["check", "-r", FRC, fast]);
    assert_eq!(again.status.code(), Some(0), "{}", text(&again.stdout));
    let written = std::fs::read_to_string(fast).unwrap();
    let doc: serde_json::Value = serde_json::from_str(&written).unwrap();
    assert_eq!(doc["version"], 3);
    assert_eq!(doc["trajectory"]["sampleType"], "Swerve");
    let waypoints = doc["trajectory"]["waypoints"].as_array().unwrap();
    assert_eq!(waypoints.len(), 4, "the input's waypoints are kept");
    let samples = traj_samples(&written);
    let last = samples.last().unwrap();
    assert!((last["t"].as_f64().unwrap() - retimed_in_check).abs() < 1e-9);
    assert_eq!(waypoints[3].as_f64(), last["t"].as_f64());
    // The module forces of a 4-wheel robot with mass are the forces its wheels put on it:
    // at every sample they sum to M·a_c (a_c the centre of mass's acceleration, SPEC 9, the
    // centre of mass at (−0.04, 0.02) m) and their moments about the frame centre to
    // J·φ̈ + M·(c_w × a_c), each module at its own wheel (FL (0.275, 0.25), FR, BL, BR; the
    // file gives the wheels' positions to 6 digits, hence the moments' tolerance).
    let (m, j, c) = (54.0, 0.5 * 54.0 * 0.371652f64.powi(2), [-0.04, 0.02]);
    let wheels = [
        [0.275, 0.25],
        [0.275, -0.25],
        [-0.275, 0.25],
        [-0.275, -0.25],
    ];
    let (mut sums, mut moments, mut largest) = (0.0f64, 0.0f64, 0.0f64);
    for s in &samples {
        let get = |k: &str| s[k].as_f64().unwrap();
        let forces = |k: &str| -> Vec<f64> {
            s[k].as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        };
        let (fx, fy) = (forces("fx"), forces("fy"));
        let (sin, cos) = get("heading").sin_cos();
        let rot = |v: [f64; 2]| [cos * v[0] - sin * v[1], sin * v[0] + cos * v[1]];
        let (w, alpha) = (get("omega"), get("alpha"));
        let (r1, r2) = (rot([-c[1], c[0]]), rot(c));
        let a = [
            get("ax") + alpha * r1[0] - w * w * r2[0],
            get("ay") + alpha * r1[1] - w * w * r2[1],
        ];
        let sum = [fx.iter().sum::<f64>(), fy.iter().sum::<f64>()];
        sums = sums
            .max((sum[0] - m * a[0]).abs())
            .max((sum[1] - m * a[1]).abs());
        largest = largest.max(sum[0].abs()).max(sum[1].abs());
        let moment: f64 = (0..4)
            .map(|i| {
                let p = rot(wheels[i]);
                p[0] * fy[i] - p[1] * fx[i]
            })
            .sum();
        let want = j * alpha + m * (r2[0] * a[1] - r2[1] * a[0]);
        moments = moments.max((moment - want).abs());
    }
    assert!(
        largest > 100.0,
        "the robot accelerates hard somewhere: {largest} N"
    );
    assert!(sums < 1e-9, "forces against M·a_c: {sums} N");
    assert!(moments < 1e-3, "moments against the wrench: {moments} N·m");
}

/// retime times a PathPlanner path under its own constraints: its max velocity everywhere,
/// the lower one of its constraint zone (waypoint 2.6 to the end), at rest at both ends; the
/// robot alone (--ignore-path-constraints) is faster; convert and check refuse the path as
/// untimed.
#[test]
fn a_pathplanner_path_is_timed_under_its_own_constraints() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("path.csv");
    let csv = csv.to_str().unwrap();
    let own = run(&["retime", "-r", FRC, PATH, "--emit", "twist", "-o", csv]);
    assert!(own.status.success(), "{}", text(&own.stderr));
    let stderr = text(&own.stderr);
    assert!(stderr.contains("the input has no timing"), "{stderr}");
    let (header, rows) = parse_csv(&std::fs::read_to_string(csv).unwrap());
    assert_eq!(
        header,
        [
            "t", "x", "y", "phi", "vx", "vy", "omega", "ax", "ay", "alpha"
        ]
    );
    let speed = |r: &Vec<f64>| r[4].hypot(r[5]);
    let fastest = rows.iter().map(speed).fold(0.0, f64::max);
    assert!(fastest <= 4.0 * (1.0 + 1e-9), "{fastest}");
    // The zone is the last 0.4 of the last segment; its end is at rest.
    let tail = &rows[rows.len() - 3..];
    assert!(
        tail.iter().all(|r| speed(r) <= 1.5 * (1.0 + 1e-9)),
        "{tail:?}"
    );
    assert_eq!(speed(rows.last().unwrap()), 0.0);
    assert_eq!(speed(&rows[0]), 0.0);
    let checked = omnidrive(
        dir.path(),
        &[
            "check",
            "-r",
            &root().join(FRC).display().to_string(),
            "path.csv",
        ],
        None,
    );
    assert_eq!(checked.status.code(), Some(0), "{}", text(&checked.stdout));

    let free = run(&[
        "retime",
        "-r",
        FRC,
        PATH,
        "--ignore-path-constraints",
        "-o",
        csv,
    ]);
    assert!(free.status.success(), "{}", text(&free.stderr));
    assert!(summary_duration(&text(&free.stderr)) < summary_duration(&stderr));

    // A path has points, not times: where no timing keeps the limits, the point is named
    // without a time the file does not have (the zone allows 1.5 m/s before the end).
    let too_fast = run(&["retime", "-r", FRC, PATH, "--end-speed", "3", "-o", csv]);
    assert_eq!(too_fast.status.code(), Some(2));
    let e = text(&too_fast.stderr);
    assert!(!e.contains("t = ") && !e.contains("in the input"), "{e}");

    for command in ["convert", "check"] {
        let refused = run(&[command, "-r", FRC, PATH]);
        assert_eq!(refused.status.code(), Some(2));
        let e = text(&refused.stderr);
        assert!(
            e.contains("PathPlanner path: it has no timing: retime it"),
            "{e}"
        );
    }
}

/// A split of a Choreo trajectory is read alone; one that does not exist, a split of a CSV
/// file, and a plot of a trajectory without a robot are refused by name.
#[test]
fn splits_and_refusals() {
    let out_of_range = run(&["check", "-r", FRC, TRAJ, "--split", "1"]);
    assert_eq!(out_of_range.status.code(), Some(2));
    let e = text(&out_of_range.stderr);
    assert!(e.contains("there is no split 1"), "{e}");
    let first = run(&["convert", "-r", FRC, TRAJ, "--split", "0"]);
    assert!(first.status.success(), "{}", text(&first.stderr));
    let csv = run(&[
        "convert",
        "-r",
        FRC,
        "trajectories/s_curve.csv",
        "--split",
        "0",
    ]);
    assert_eq!(csv.status.code(), Some(2));
    assert!(text(&csv.stderr).contains("--split applies to a Choreo trajectory"));
    let plot = run(&["plot", TRAJ]);
    assert_eq!(plot.status.code(), Some(2));
    assert!(
        text(&plot.stderr).contains("needs --robot"),
        "{}",
        text(&plot.stderr)
    );
    let plot = run(&["plot", TRAJ, "-r", FRC]);
    assert!(plot.status.success(), "{}", text(&plot.stderr));
    assert!(text(&plot.stdout).starts_with("<svg"));
}

/// Bad planner files: exit 2, the place named, and nothing written where an output was
/// asked for.
#[test]
fn bad_planner_files_are_located_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let robot = root().join(FRC).display().to_string();
    let cases: [(&str, String, &str); 6] = [
        ("broken.traj", "{\"version\": 3,\n \"trajectory\": {,}}".into(), "line 2, column 17"),
        (
            "typed.traj",
            std::fs::read_to_string(root().join(TRAJ))
                .unwrap()
                .replacen("\"vx\": 0.0", "\"vx\": \"fast\"", 1),
            "trajectory.samples[0].vx",
        ),
        ("old.traj", "{\"version\": 2, \"trajectory\": {}}".into(), "version 2"),
        (
            "one.path",
            std::fs::read_to_string(root().join(PATH)).unwrap().replacen(
                "\"waypoints\": [",
                "\"waypoints\": [{\"anchor\": {\"x\": 1, \"y\": 1}, \"prevControl\": null, \"nextControl\": null, \"isLocked\": false, \"linkedName\": null}], \"unused\": [",
                1,
            ),
            "two waypoints",
        ),
        ("empty.path", String::new(), "line 1: not valid JSON"),
        // A zone's numbers are used even where it says `unlimited` (as in PathPlannerLib).
        (
            "zone.path",
            std::fs::read_to_string(root().join(PATH))
                .unwrap()
                .replacen("\"maxVelocity\": 1.5,", "\"maxVelocity\": -1,", 1)
                .replacen("\"nominalVoltage\": 12.0,\n    \"unlimited\": false", "\"nominalVoltage\": 12.0,\n    \"unlimited\": true", 1),
            "constraintZones[0].constraints.maxVelocity",
        ),
    ];
    for (name, body, place) in &cases {
        std::fs::write(dir.path().join(name), body).unwrap();
        for args in [
            vec!["retime", "-r", &robot, name, "-o", "out.traj"],
            vec!["convert", "-r", &robot, name, "-o", "out.csv"],
        ] {
            let out = omnidrive(dir.path(), &args, None);
            let e = text(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{name}: {e}");
            assert!(e.contains(name) && e.contains(place), "{name}: {e}");
            assert!(!dir.path().join("out.traj").exists() && !dir.path().join("out.csv").exists());
        }
    }
}

/// A planner's file over 256 MiB is refused from its size, before it is read.
#[test]
fn a_planner_file_over_256_mib_is_refused_before_reading() {
    let dir = tempfile::tempdir().unwrap();
    let big = std::fs::File::create(dir.path().join("big.traj")).unwrap();
    // Sparse: no disk and no time is spent on it unless it is read.
    big.set_len(257 << 20).unwrap();
    let robot = root().join(FRC).display().to_string();
    let out = omnidrive(dir.path(), &["check", "-r", &robot, "big.traj"], None);
    assert_eq!(out.status.code(), Some(2));
    let e = text(&out.stderr);
    assert!(
        e.contains("big.traj: Choreo trajectory: the file has 269484032 bytes"),
        "{e}"
    );
}

/// The README's section on the planners shows what the commands print: each `$ omnidrive …`
/// of its console blocks is run (in a folder with the shipped robots and trajectories) and
/// its output (standard output, then standard error; `| tail -N` its last N lines) is the
/// block's.
#[cfg(unix)]
#[test]
fn the_readmes_planner_section_shows_what_the_commands_print() {
    let commands = common::run_readme_section(
        "### From PathPlanner or Choreo to a mecanum robot",
        &["robots", "trajectories"],
    );
    assert_eq!(commands, 3);
}

/// The command line's planner limits add to a path's own: inside a constraint zone too the
/// tighter holds; a zone marked `unlimited` keeps its numbers (as PathPlannerLib reads it).
#[test]
fn flags_and_zones_both_hold_and_an_unlimited_zone_keeps_its_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let robot = root().join(FRC).display().to_string();
    let speeds = |path: &str, extra: &[&str]| -> Vec<f64> {
        let mut args = vec![
            "retime", "-r", &robot, path, "--emit", "twist", "-o", "out.csv",
        ];
        args.extend_from_slice(extra);
        let out = omnidrive(dir.path(), &args, None);
        assert!(out.status.success(), "{path}: {}", text(&out.stderr));
        let (_, rows) = parse_csv(&std::fs::read_to_string(dir.path().join("out.csv")).unwrap());
        rows.iter().map(|r| r[4].hypot(r[5])).collect()
    };
    let zones = root().join("tests/data/pathplanner/constraint_zones.path");
    let zones = zones.to_str().unwrap();
    let own = speeds(zones, &[]);
    let fastest = own.iter().copied().fold(0.0, f64::max);
    let cap = 0.8 * fastest;
    let capped = speeds(zones, &["--max-velocity", &cap.to_string()]);
    let over = capped.iter().copied().fold(0.0, f64::max);
    assert!(over <= cap * (1.0 + 1e-9), "{over} > {cap}");
    // A looser flag than the path's own changes nothing.
    let loose = speeds(zones, &["--max-velocity", "100"]);
    assert_eq!(loose, own);

    let example = std::fs::read_to_string(root().join(PATH)).unwrap();
    let marked = example.replacen(
        "\"nominalVoltage\": 12.0,\n    \"unlimited\": false",
        "\"nominalVoltage\": 12.0,\n    \"unlimited\": true",
        1,
    );
    assert_ne!(marked, example, "the example's zone is marked unlimited");
    std::fs::write(dir.path().join("marked.path"), marked).unwrap();
    let tail = speeds("marked.path", &[]);
    let tail = &tail[tail.len() - 3..];
    assert!(tail.iter().all(|&v| v <= 1.5 * (1.0 + 1e-9)), "{tail:?}");
}

/// A split of a Choreo trajectory is retimed from and to its own speeds at its ends, so that
/// it joins its neighbours; where the robot cannot keep them, the error says whose they are.
#[test]
fn a_split_keeps_its_speeds_at_its_ends() {
    let dir = tempfile::tempdir().unwrap();
    let robot = root().join(FRC).display().to_string();
    // The example (PathPlanner's timing, too fast for the robot) split where it is fastest
    // (sample 62, 3.10 m/s) and at sample 118 (1.72 m/s).
    let text = std::fs::read_to_string(root().join(TRAJ)).unwrap();
    let split = text.replacen("\"splits\": [0]", "\"splits\": [0, 62, 118]", 1);
    assert_ne!(split, text);
    std::fs::write(dir.path().join("split.traj"), &split).unwrap();
    let samples = traj_samples(&split);
    let speed = |s: &serde_json::Value| s["vx"].as_f64().unwrap().hypot(s["vy"].as_f64().unwrap());
    let retime = |k: &str| {
        let args = [
            "retime",
            "-r",
            &robot,
            "split.traj",
            "--split",
            k,
            "--emit",
            "twist",
            "-o",
            "s.csv",
        ];
        omnidrive(dir.path(), &args, None)
    };
    // From 3.10 m/s the robot cannot brake in time for the limits: refused, saying whose
    // speed that is.
    let fast = retime("1");
    assert_eq!(fast.status.code(), Some(2));
    let e = text_of(&fast.stderr);
    assert!(
        e.contains("timed from 3.10012 m/s to 1.72474 m/s, the input's own speeds"),
        "{e}"
    );
    // The last split starts at 1.72 m/s and ends at rest, as the trajectory does.
    let last = retime("2");
    assert!(last.status.success(), "{}", text_of(&last.stderr));
    let (_, rows) = parse_csv(&std::fs::read_to_string(dir.path().join("s.csv")).unwrap());
    let (first, end) = (rows.first().unwrap(), rows.last().unwrap());
    let want = speed(&samples[118]);
    assert!(
        (first[4].hypot(first[5]) - want).abs() < 1e-6 * want,
        "{first:?}"
    );
    assert!(end[4].hypot(end[5]) < 1e-6, "{end:?}");
    let check = omnidrive(dir.path(), &["check", "-r", &robot, "s.csv"], None);
    assert_eq!(check.status.code(), Some(0), "{}", text_of(&check.stdout));
}

/// Standard output or error as text.
fn text_of(bytes: &[u8]) -> String {
    text(bytes)
}
