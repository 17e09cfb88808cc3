//! `--strict`: every warning a command gives becomes an error, exit 2, with nothing written.
//! Each case below warns without the flag (and then writes its output), and with it fails
//! with the same words and leaves no output file behind.

mod common;

use std::fs;
use std::path::Path;

use common::{omnidrive, root, text};

/// A file of the repository, as an absolute path.
fn shipped(relative: &str) -> String {
    root().join(relative).display().to_string()
}

/// A command that warns: its arguments (in a temporary folder that `setup` filled), the
/// file it writes (`None`: it prints on standard output) and words of its warning.
struct Case {
    name: &'static str,
    args: Vec<String>,
    output: Option<&'static str>,
    warning: &'static str,
}

/// Runs `case` without and with `--strict` in `dir` and checks what each does.
fn check_case(dir: &Path, case: &Case) {
    let args: Vec<&str> = case.args.iter().map(String::as_str).collect();
    let out_file = case.output.map(|name| dir.join(name));
    let loose = omnidrive(dir, &args, None);
    let err = text(&loose.stderr);
    assert!(loose.status.success(), "{}: {err}", case.name);
    assert!(
        err.contains("omnidrive: warning: ") && err.contains(case.warning),
        "{}: without --strict it warns: {err}",
        case.name
    );
    match &out_file {
        Some(file) => {
            assert!(file.is_file(), "{}: written without --strict", case.name);
            fs::remove_file(file).unwrap();
        }
        None => assert!(!loose.stdout.is_empty(), "{}", case.name),
    }
    // The flag is global: after the command's name, or before it.
    let after = [&args[..1], &["--strict"], &args[1..]].concat();
    let before = [&["--strict"], &args[..]].concat();
    for strict in [after, before] {
        let out = omnidrive(dir, &strict, None);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {err}", case.name);
        assert!(
            err.contains(case.warning) && err.contains("(an error with --strict)"),
            "{}: the warning is the error: {err}",
            case.name
        );
        assert_eq!(
            err.matches(case.warning).count(),
            1,
            "{}: said once, as the error: {err}",
            case.name
        );
        assert!(out.stdout.is_empty(), "{}: nothing printed", case.name);
        if let Some(file) = &out_file {
            assert!(!file.exists(), "{}: nothing written", case.name);
        }
        let left: Vec<_> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with('.') || n.contains("tmp"))
            .collect();
        assert!(
            left.is_empty(),
            "{}: no temporary file left: {left:?}",
            case.name
        );
    }
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

#[test]
fn a_heading_in_degrees_read_as_radians_stops_convert_check_and_retime() {
    let dir = tempfile::tempdir().unwrap();
    let (robot, path) = (
        shipped("robots/mecanum.yaml"),
        shipped("trajectories/jittered_deg.csv"),
    );
    // Retime needs limits: the FRC base's motors.
    let frc = shipped("robots/mecanum_frc.yaml");
    let warning = "is it in degrees? Then pass --heading-unit deg";
    let cases = [
        Case {
            name: "convert",
            args: strings(&["convert", "--robot", &robot, &path, "-o", "out.csv"]),
            output: Some("out.csv"),
            warning,
        },
        Case {
            name: "check",
            args: strings(&["check", "--robot", &robot, &path]),
            output: None,
            warning,
        },
        Case {
            name: "retime",
            args: strings(&["retime", "--robot", &frc, &path, "-o", "out.csv"]),
            output: Some("out.csv"),
            warning,
        },
    ];
    for case in &cases {
        check_case(dir.path(), case);
    }
}

#[test]
fn quiet_hides_a_warning_but_not_from_strict() {
    let dir = tempfile::tempdir().unwrap();
    let (robot, path) = (
        shipped("robots/mecanum_frc.yaml"),
        shipped("trajectories/jittered_deg.csv"),
    );
    for command in ["convert", "retime"] {
        let args = [
            command, "--robot", &robot, &path, "-o", "out.csv", "--quiet",
        ];
        let quiet = omnidrive(dir.path(), &args, None);
        assert!(quiet.status.success(), "{}", text(&quiet.stderr));
        assert_eq!(text(&quiet.stderr), "", "{command}: --quiet says nothing");
        fs::remove_file(dir.path().join("out.csv")).unwrap();
        let strict = omnidrive(dir.path(), &[&args[..], &["--strict"]].concat(), None);
        assert_eq!(strict.status.code(), Some(2), "{}", text(&strict.stderr));
        assert!(text(&strict.stderr).contains("is it in degrees?"));
        assert!(!dir.path().join("out.csv").exists(), "{command}");
    }
}

#[test]
fn a_robot_that_looks_wrong_stops_check_and_convert() {
    let dir = tempfile::tempdir().unwrap();
    // The kiwi with one angle written in degrees in a radian file.
    let kiwi = fs::read_to_string(root().join("robots/kiwi.yaml")).unwrap();
    let radian = kiwi
        .replace("angle_unit: deg", "angle_unit: rad")
        .replace("theta: -90", "theta: -1.5707963267948966")
        .replace("alpha: 0", "alpha: 0.0")
        .replace("theta: 30", "theta: 0.5235987755982988")
        .replace("theta: 150", "theta: 2.6179938779914944")
        .replace("alpha: 240", "alpha: 4.1887902047863905");
    fs::write(dir.path().join("robot.yaml"), radian).unwrap();
    let path = shipped("trajectories/s_curve.csv");
    let warning = "rad is more than a full turn; degrees need `angle_unit: deg`";
    for case in [
        Case {
            name: "check a robot",
            args: strings(&["check", "--robot", "robot.yaml"]),
            output: None,
            warning,
        },
        Case {
            name: "convert",
            args: strings(&["convert", "--robot", "robot.yaml", &path, "-o", "out.csv"]),
            output: Some("out.csv"),
            warning,
        },
    ] {
        check_case(dir.path(), &case);
    }
}

#[test]
fn epoch_times_stop_a_command_that_reads_them() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("t,x,y,phi\n");
    for k in 0..200 {
        let t = 1.7e9 + k as f64 / 100.0;
        let s = k as f64 / 200.0;
        csv += &format!("{t:.2},{:?},0,0\n", 0.5 * s * s);
    }
    fs::write(dir.path().join("epoch.csv"), csv).unwrap();
    let robot = shipped("robots/mecanum.yaml");
    check_case(
        dir.path(),
        &Case {
            name: "epoch",
            args: strings(&["convert", "--robot", &robot, "epoch.csv", "-o", "out.csv"]),
            output: Some("out.csv"),
            warning: "which looks like an epoch",
        },
    );
}

#[test]
fn a_gyro_in_the_other_unit_and_an_inverted_wheel_stop_odometry() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // ros2_controllers' omni base turning 0.5 rad per row, its gyro logged in degrees.
    fs::write(
        d.join("omni.yaml"),
        "model: omni_ring\nwheel_count: 4\nrobot_radius: 1.0\nradius: 0.1\n",
    )
    .unwrap();
    let mut log = String::from("t,omega_1,omega_2,omega_3,omega_4,gyro\n");
    for k in 0..=20 {
        let w = -10.0 * 0.05 / 0.1;
        let gyro = (0.05 * k as f64).to_degrees();
        log += &format!("{:?},{w:?},{w:?},{w:?},{w:?},{gyro:?}\n", k as f64 / 10.0);
    }
    fs::write(d.join("gyro.csv"), log).unwrap();
    check_case(
        d,
        &Case {
            name: "gyro unit",
            args: strings(&[
                "odometry",
                "--robot",
                "omni.yaml",
                "gyro.csv",
                "-o",
                "odo.csv",
            ]),
            output: Some("odo.csv"),
            warning: "is it in degrees? Then pass --heading-unit deg",
        },
    );
    // A mecanum log whose front-left encoder counts backwards.
    let robot = shipped("robots/mecanum.yaml");
    let wheels = common::wheel_log(d);
    let flipped = common::flipped(&wheels, "omega_fl");
    fs::write(d.join("flipped.csv"), flipped).unwrap();
    check_case(
        d,
        &Case {
            name: "inverted wheel",
            args: strings(&[
                "odometry",
                "--robot",
                &robot,
                "flipped.csv",
                "-o",
                "odo.csv",
            ]),
            output: Some("odo.csv"),
            warning: "with wheel 'fl''s sign flipped",
        },
    );
}

#[test]
fn a_log_with_rows_dropped_or_cut_short_stops_the_commands_that_read_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let robot = shipped("robots/mecanum_frc.yaml");
    let map = "pos_fl=/Drive/FL/Position,pos_fr=/Drive/FR/Position,pos_rl=/Drive/RL/Position,\
               pos_rr=/Drive/RR/Position,gyro=/Gyro/Yaw";
    let log = shipped("tests/data/logs/mecanum.wpilog");
    let odometry = |file: &str| {
        strings(&[
            "odometry", "--robot", &robot, file, "--map", map, "-o", "odo.csv",
        ])
    };
    check_case(
        d,
        &Case {
            name: "dropped rows",
            args: odometry(&log),
            output: Some("odo.csv"),
            warning: "before the first sample of '/Gyro/Yaw' and 1 row after its last",
        },
    );
    // The log cut inside its last record: read up to the record before, with a warning.
    let bytes = fs::read(&log).unwrap();
    fs::write(d.join("cut.wpilog"), &bytes[..bytes.len() - 3]).unwrap();
    for case in [
        Case {
            name: "cut log",
            args: odometry("cut.wpilog"),
            output: Some("odo.csv"),
            warning: "the log is cut short inside the record at byte",
        },
        Case {
            name: "inspect a cut log",
            args: strings(&["inspect", "cut.wpilog"]),
            output: None,
            warning: "the log is cut short inside the record at byte",
        },
    ] {
        check_case(d, &case);
    }
}

#[test]
fn a_truncated_bag_stops_the_commands_that_read_it() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let bytes = fs::read(root().join("tests/data/bags/omni3.mcap")).unwrap();
    fs::write(d.join("cut.mcap"), &bytes[..bytes.len() * 2 / 3]).unwrap();
    let robot = shipped("robots/ros_omni3.yaml");
    let map = "pos_1=/joint_states.wheel_1_joint,pos_2=/joint_states.wheel_2_joint,\
               pos_3=/joint_states.wheel_3_joint";
    for case in [
        Case {
            name: "cut bag",
            args: strings(&[
                "odometry", "--robot", &robot, "cut.mcap", "--map", map, "-o", "o.csv",
            ]),
            output: Some("o.csv"),
            warning: "cut.mcap: ",
        },
        Case {
            name: "inspect a cut bag",
            args: strings(&["inspect", "cut.mcap"]),
            output: None,
            warning: "cut.mcap: ",
        },
    ] {
        check_case(d, &case);
    }
}

#[test]
fn strict_retime_refuses_to_drop_repeated_poses_and_nothing_else_changes() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A 1 m line whose middle pose is written twice.
    let csv = "t,x,y,phi\n0,0,0,0\n1,0.5,0,0\n1.5,0.5,0,0\n2,1,0,0\n";
    fs::write(d.join("line.csv"), csv).unwrap();
    let robot = shipped("robots/mecanum_frc.yaml");
    let args = ["retime", "--robot", &robot, "line.csv", "-o", "out.csv"];
    let loose = omnidrive(d, &args, None);
    assert!(loose.status.success(), "{}", text(&loose.stderr));
    assert!(
        text(&loose.stderr).contains("1 poses dropped"),
        "{}",
        text(&loose.stderr)
    );
    fs::remove_file(d.join("out.csv")).unwrap();
    let strict = omnidrive(d, &[&args[..], &["--strict"]].concat(), None);
    let err = text(&strict.stderr);
    assert_eq!(strict.status.code(), Some(2), "{err}");
    assert!(
        err.contains("the output has fewer rows than the input"),
        "{err}"
    );
    assert!(!d.join("out.csv").exists());
    // At a --rate the rows are the rate's, so a dropped repeat loses none.
    let rated = omnidrive(
        d,
        &[&args[..], &["--strict", "--rate", "50"]].concat(),
        None,
    );
    assert!(rated.status.success(), "{}", text(&rated.stderr));
    // And a file that warns of nothing converts to the same bytes with and without it.
    let path = shipped("trajectories/s_curve.csv");
    let convert = ["convert", "--robot", &robot, &path];
    let plain = omnidrive(d, &convert, None);
    let strict = omnidrive(d, &[&convert[..], &["--strict"]].concat(), None);
    assert!(plain.status.success() && strict.status.success());
    assert_eq!(text(&plain.stderr), "");
    assert_eq!(plain.stdout, strict.stdout);
}

#[cfg(unix)]
#[test]
fn the_readme_shows_what_strict_prints() {
    let commands =
        common::run_readme_section("## Warnings, and `--strict`", &["robots", "trajectories"]);
    assert_eq!(commands, 1);
}

/// Standard output too gets nothing: with --strict the rows are held until the command ends
/// without a warning (a heading's, or odometry's flipped wheel, is known only after the last
/// row). Found by the review: the whole CSV was printed, then the error.
#[test]
fn strict_to_standard_output_prints_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let (mecanum, frc) = (
        shipped("robots/mecanum.yaml"),
        shipped("robots/mecanum_frc.yaml"),
    );
    let path = shipped("trajectories/jittered_deg.csv");
    let wheels = common::wheel_log(d);
    fs::write(d.join("flipped.csv"), common::flipped(&wheels, "omega_fl")).unwrap();
    for args in [
        ["convert", "--strict", "--robot", &mecanum, &path],
        ["odometry", "--strict", "--robot", &mecanum, "flipped.csv"],
        ["retime", "--strict", "--robot", &frc, &path],
    ] {
        let out = omnidrive(d, &args, None);
        assert_eq!(out.status.code(), Some(2), "{}", text(&out.stderr));
        assert!(
            out.stdout.is_empty(),
            "{}: --strict printed {} bytes on stdout before its error",
            args[0],
            out.stdout.len()
        );
    }
}

#[test]
fn a_batch_under_strict_converts_the_files_that_warn_of_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let robot = shipped("robots/mecanum.yaml");
    let (deg, plain) = (
        shipped("trajectories/jittered_deg.csv"),
        shipped("trajectories/s_curve.csv"),
    );
    let batch = |files: &[&str]| {
        let args = [
            &["convert", "--strict", "--robot", &robot][..],
            files,
            &["--out-dir", "out"],
        ];
        omnidrive(dir.path(), &args.concat(), None)
    };
    let out = batch(&[&deg, &plain]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("is it in degrees?") && err.contains("1 of 2 files failed"),
        "{err}"
    );
    assert!(dir.path().join("out/s_curve.csv").is_file());
    assert!(!dir.path().join("out/jittered_deg.csv").exists());
    // Every file failing is said so, not "the others were converted".
    let copy = dir.path().join("other_deg.csv");
    fs::copy(&deg, &copy).unwrap();
    let out = batch(&[&deg, copy.to_str().unwrap()]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.ends_with("omnidrive: all 2 files failed\n"), "{err}");
}
