//! Robot logs through the command line (issue 23): WPILib data logs and ROS 2 bags read by
//! every command through `--map`, `--topic` and `--clock`, bags written by `convert` and
//! `odometry`, and `inspect`. The fixtures were written by WPILib's and ROS's own writers
//! (scripts/wpilog_fixture.py, scripts/bag_fixture.py); their sidecars hold what the scripts
//! logged, and the true motion.

mod common;

use common::{omnidrive, parse_csv, root, text};

const FRC: &str = "robots/mecanum_frc.yaml";
const OMNI3: &str = "robots/ros_omni3.yaml";
const WPILOG: &str = "tests/data/logs/mecanum.wpilog";
const BAG: &str = "tests/data/bags/omni3.mcap";
const ENCODERS: &str = "pos_fl=/Drive/FL/Position,pos_fr=/Drive/FR/Position,\
                        pos_rl=/Drive/RL/Position,pos_rr=/Drive/RR/Position,gyro=/Gyro/Yaw";
const JOINTS: &str = "pos_1=/joint_states.wheel_1_joint,pos_2=/joint_states.wheel_2_joint,\
                      pos_3=/joint_states.wheel_3_joint,gyro=/imu/data";

fn run(args: &[&str]) -> std::process::Output {
    omnidrive(root(), args, None)
}

/// The CSV a successful run wrote on standard output.
fn csv_of(args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let out = run(args);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    parse_csv(&text(&out.stdout))
}

fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).expect(name)
}

/// What the fixture script logged, as its sidecar has it: (µs, value) per signal.
fn logged(signal: &str) -> Vec<(i64, f64)> {
    let path = root().join("tests/data/logs/mecanum.expected.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).expect("the sidecar is JSON");
    doc["values"][signal]
        .as_array()
        .expect(signal)
        .iter()
        .map(|p| (p[0].as_i64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

/// The bag script's truth for `topic`: (header ns, values).
fn truth(topic: &str) -> Vec<(i64, Vec<f64>)> {
    let text = std::fs::read_to_string(root().join("tests/data/bags/omni3_truth.csv")).unwrap();
    text.lines()
        .filter(|l| l.starts_with(&format!("{topic},")))
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            let values = cells[3..]
                .iter()
                .filter(|c| !c.is_empty())
                .map(|c| c.parse().unwrap())
                .collect();
            (cells[1].parse().unwrap(), values)
        })
        .collect()
}

/// Odometry of the data log's encoders and gyro ends where the script drove the robot: x = 2,
/// y = 0, φ = π/2 at t = 5 s (the gyro's last sample is 2.5 ms before, so the last row kept is
/// 4.99 s), and agrees with WPILib's own odometry logged beside them.
#[test]
fn odometry_of_a_wpilib_log_follows_the_driven_path() {
    let (header, rows) = csv_of(&["odometry", "-r", FRC, WPILOG, "--map", ENCODERS]);
    let (t, x, y, phi) = (
        column(&header, "t"),
        column(&header, "x"),
        column(&header, "y"),
        column(&header, "phi"),
    );
    let last = rows.last().unwrap();
    assert_eq!(last[t], 4.99);
    assert!((last[x] - 2.0).abs() < 1e-4, "{}", last[x]);
    assert!(last[y].abs() < 1e-4, "{}", last[y]);
    assert!((last[phi] - std::f64::consts::FRAC_PI_2).abs() < 1e-4);
    // WPILib's MecanumDriveOdometry, 50 Hz from 1.001 s: at each of its poses inside our
    // rows, our pose (interpolated between our 10 ms rows) is within 1 mm and 1 mrad.
    let wx = logged("/Odometry/Robot.translation.x");
    let wy = logged("/Odometry/Robot.translation.y");
    let mut compared = 0;
    for (k, &(us, xw)) in wx.iter().enumerate() {
        let ts = us as f64 / 1e6;
        let Some(i) = rows.windows(2).position(|w| w[0][t] <= ts && ts <= w[1][t]) else {
            continue;
        };
        let f = (ts - rows[i][t]) / (rows[i + 1][t] - rows[i][t]);
        let at = |c: usize| rows[i][c] + f * (rows[i + 1][c] - rows[i][c]);
        assert!((at(x) - xw).abs() < 1e-3, "x at {ts}: {} vs {xw}", at(x));
        assert!((at(y) - wy[k].1).abs() < 1e-3, "y at {ts}");
        compared += 1;
    }
    assert!(compared > 190, "{compared}");
}

/// The same encoders as elements of a `double[]` entry give the very same odometry, and the
/// log's own rows are those of the first mapped entry unless --clock says otherwise.
#[test]
fn array_elements_and_the_clock_choose_what_the_rows_are() {
    let by_entries = run(&["odometry", "-r", FRC, WPILOG, "--map", ENCODERS]);
    let elements = "pos_fl=/Drive/Positions[0],pos_fr=/Drive/Positions[1],\
                    pos_rl=/Drive/Positions[2],pos_rr=/Drive/Positions[3],gyro=/Gyro/Yaw";
    let by_elements = run(&["odometry", "-r", FRC, WPILOG, "--map", elements]);
    assert!(
        by_elements.status.success(),
        "{}",
        text(&by_elements.stderr)
    );
    assert_eq!(by_entries.stdout, by_elements.stdout);
    // On the gyro's clock (200 Hz from 1.0025 s) the rows are the gyro's times.
    let (header, rows) = csv_of(&[
        "odometry",
        "-r",
        FRC,
        WPILOG,
        "--map",
        ENCODERS,
        "--clock",
        "/Gyro/Yaw",
    ]);
    let t = column(&header, "t");
    let gyro: Vec<f64> = logged("/Gyro/Yaw")
        .iter()
        .map(|&(us, _)| us as f64 / 1e6)
        .collect();
    let mut sorted = gyro.clone();
    sorted.sort_by(f64::total_cmp);
    let ours: Vec<f64> = rows.iter().map(|r| r[t]).collect();
    assert_eq!(ours, sorted);
}

/// A pose entry converts as the same numbers written as CSV do: the log's struct:Pose2d,
/// its fields by default, against the script's own values of it.
#[test]
fn a_logged_pose_converts_as_the_csv_of_its_values() {
    let map = "x=/Odometry/Robot,y=/Odometry/Robot,phi=/Odometry/Robot";
    let from_log = run(&[
        "convert", "-r", FRC, WPILOG, "--map", map, "--emit", "state",
    ]);
    assert!(from_log.status.success(), "{}", text(&from_log.stderr));
    let (xs, ys, ps) = (
        logged("/Odometry/Robot.translation.x"),
        logged("/Odometry/Robot.translation.y"),
        logged("/Odometry/Robot.rotation.value"),
    );
    let mut csv = String::from("t,x,y,phi\n");
    for k in 0..xs.len() {
        let t = xs[k].0 as f64 / 1e6;
        csv += &format!("{t},{},{},{}\n", xs[k].1, ys[k].1, ps[k].1);
    }
    let from_csv = omnidrive(
        root(),
        &["convert", "-r", FRC, "-", "--emit", "state"],
        Some(csv.as_bytes()),
    );
    assert!(from_csv.status.success(), "{}", text(&from_csv.stderr));
    assert_eq!(text(&from_log.stdout), text(&from_csv.stdout));
}

/// A ROS 2 bag's JointState and Imu drive odometry along the script's true path (to 0.1 mm
/// after 4 s), on the joints' clock, with t counted from their first stamp (whose row is
/// dropped: the Imu starts 2.5 ms later).
#[test]
fn odometry_of_a_bag_follows_the_true_path() {
    let (header, rows) = csv_of(&["odometry", "-r", OMNI3, BAG, "--map", JOINTS]);
    let odom = truth("/odom");
    let t0 = truth("/joint_states")[0].0;
    let (t, x, y, phi) = (
        column(&header, "t"),
        column(&header, "x"),
        column(&header, "y"),
        column(&header, "phi"),
    );
    assert_eq!(rows[0][t], 0.01);
    let mut compared = 0;
    for row in &rows {
        let ns = t0 + (row[t] * 1e9).round() as i64;
        let Some((_, v)) = odom.iter().find(|(s, _)| *s == ns) else {
            continue;
        };
        assert!(
            (row[x] - v[0]).abs() < 1e-4,
            "x at {}: {} vs {}",
            row[t],
            row[x],
            v[0]
        );
        assert!((row[y] - v[1]).abs() < 1e-4, "y at {}", row[t]);
        assert!((row[phi] - v[2]).abs() < 1e-4, "phi at {}", row[t]);
        compared += 1;
    }
    assert!(compared > 190, "{compared}");
}

/// --topic reads a whole trajectory: /odom's poses convert, the rosbag2 folder reads as the
/// .mcap file, and a planned Path without stamps is for retime only.
#[test]
fn a_topic_is_a_whole_trajectory() {
    let file = run(&["convert", "-r", OMNI3, BAG, "--topic", "/odom"]);
    assert!(file.status.success(), "{}", text(&file.stderr));
    let folder = run(&[
        "convert",
        "-r",
        OMNI3,
        "tests/data/bags/omni3",
        "--topic",
        "/odom",
    ]);
    assert!(folder.status.success(), "{}", text(&folder.stderr));
    assert_eq!(file.stdout, folder.stdout);
    let (header, rows) = parse_csv(&text(&file.stdout));
    assert_eq!(header[..4], ["t", "omega_1", "omega_2", "omega_3"]);
    assert_eq!(rows.len(), truth("/odom").len());

    let check = run(&["check", "-r", OMNI3, BAG, "--topic", "/plan"]);
    assert_eq!(check.status.code(), Some(2));
    assert!(text(&check.stderr).contains("`omnidrive retime` times it"));
    let retimed = run(&[
        "retime",
        "-r",
        OMNI3,
        BAG,
        "--topic",
        "/plan",
        "--max-velocity",
        "0.5",
        "--max-acceleration",
        "1",
    ]);
    assert!(retimed.status.success(), "{}", text(&retimed.stderr));
    let (_, rows) = parse_csv(&text(&retimed.stdout));
    // The plan's 41 poses, now timed; the last is the plan's last pose.
    let plan = truth("/plan");
    assert_eq!(rows.len(), plan.len());
    let (last, want) = (rows.last().unwrap(), &plan.last().unwrap().1);
    assert_eq!(last[1..4], want[..3]);
    assert!(text(&retimed.stderr).contains("(the input has no timing)"));
}

/// convert -o NAME.mcap writes the wheels as JointState: read back by our reader, velocity
/// and effort are the CSV's numbers bit for bit, stamped at the bag's own times; written twice,
/// the bytes are the same. odometry -o NAME.mcap likewise writes Odometry.
#[test]
fn bags_written_read_back_as_their_csv() {
    let dir = tempfile::tempdir().unwrap();
    let wheels = dir.path().join("wheels.mcap");
    let wheels = wheels.to_str().unwrap();
    let args = ["convert", "-r", OMNI3, BAG, "--topic", "/odom"];
    let csv = run(&args);
    let (header, rows) = parse_csv(&text(&csv.stdout));
    let bag = run(&[&args[..], &["-o", wheels]].concat());
    assert!(bag.status.success(), "{}", text(&bag.stderr));
    let first = std::fs::read(wheels).unwrap();
    let again = run(&[&args[..], &["-o", wheels]].concat());
    assert!(again.status.success());
    assert_eq!(std::fs::read(wheels).unwrap(), first, "deterministic bytes");

    let inspect = run(&["inspect", wheels]);
    assert!(text(&inspect.stdout).contains("/omnidrive/wheels"));
    assert!(text(&inspect.stdout).contains("sensor_msgs/msg/JointState"));
    // Read back by the library's reader: the numbers themselves.
    let back = omnidrive::log::bag::Bag::open(std::path::Path::new(wheels)).unwrap();
    let wants = [
        omnidrive::log::Want::new("omega_1", "/omnidrive/wheels.1.velocity"),
        omnidrive::log::Want::new("torque_2", "/omnidrive/wheels.2.effort"),
    ];
    let series = back.series(&wants, omnidrive::log::Stamp::Header).unwrap();
    let (omega, torque) = (column(&header, "omega_1"), column(&header, "torque_2"));
    let t0 = truth("/odom")[0].0;
    assert_eq!(series[0].values.len(), rows.len());
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(series[0].values[k].to_bits(), row[omega].to_bits());
        assert_eq!(series[1].values[k].to_bits(), row[torque].to_bits());
        assert_eq!(series[0].times[k], t0 + (row[0] * 1e9).round() as i64);
    }

    let odom = dir.path().join("odom.mcap");
    let odom = odom.to_str().unwrap();
    let out = run(&["odometry", "-r", OMNI3, BAG, "--map", JOINTS, "-o", odom]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (header, rows) = csv_of(&["odometry", "-r", OMNI3, BAG, "--map", JOINTS]);
    let back = csv_of(&[
        "convert",
        "-r",
        OMNI3,
        odom,
        "--topic",
        "/omnidrive/odom",
        "--emit",
        "state",
    ]);
    let (x, y, phi) = (
        column(&header, "x"),
        column(&header, "y"),
        column(&header, "phi"),
    );
    let (bx, by, bphi) = (
        column(&back.0, "x"),
        column(&back.0, "y"),
        column(&back.0, "phi"),
    );
    assert_eq!(back.1.len(), rows.len());
    for (a, b) in rows.iter().zip(&back.1) {
        assert_eq!(a[x].to_bits(), b[bx].to_bits());
        assert_eq!(a[y].to_bits(), b[by].to_bits());
        assert!(
            (a[phi] - b[bphi]).abs() < 1e-12,
            "{} vs {}",
            a[phi],
            b[bphi]
        );
    }
    // The written twist is the body twist: against the script's true /odom twist (body
    // frame, at its stamps), within what a 10 ms chord of encoder angles can tell (the chord
    // ending at a row is the motion 5 ms before it: 1e-2 at these accelerations; a twist
    // turned the wrong way is off by 0.1 and more).
    let odom_bag = omnidrive::log::bag::Bag::open(std::path::Path::new(odom)).unwrap();
    let wants = [
        "twist.twist.linear.x",
        "twist.twist.linear.y",
        "twist.twist.angular.z",
    ]
    .map(|f| omnidrive::log::Want::new("omega", format!("/omnidrive/odom.{f}")));
    let twist = odom_bag
        .series(&wants, omnidrive::log::Stamp::Header)
        .unwrap();
    let truth_odom = truth("/odom");
    let mut compared = 0;
    for (k, &t) in twist[0].times.iter().enumerate() {
        let Some((_, v)) = truth_odom.iter().find(|(s, _)| *s == t) else {
            continue;
        };
        for (c, want) in v[3..6].iter().enumerate() {
            let got = twist[c].values[k];
            assert!(
                (got - want).abs() < 1e-2,
                "twist {c} at {t}: {got} vs {want}"
            );
        }
        compared += 1;
    }
    assert!(compared > 190, "{compared}");
}

/// inspect lists what a log holds; a log read without a map says what it holds and how to
/// map it.
#[test]
fn inspect_lists_entries_and_topics() {
    let out = run(&["inspect", WPILOG]);
    assert!(out.status.success());
    let shown = text(&out.stdout);
    assert!(
        shown.starts_with("WPILib data log: 20 entries\n"),
        "{shown}"
    );
    let gyro = shown.lines().find(|l| l.starts_with("/Gyro/Yaw ")).unwrap();
    let cells: Vec<&str> = gyro.split_whitespace().collect();
    assert_eq!(
        cells,
        ["/Gyro/Yaw", "double", "800", "1.002500", "4.997500"]
    );
    let out = run(&["inspect", BAG]);
    let shown = text(&out.stdout);
    assert!(shown.starts_with("ROS 2 bag: 6 topics\n"), "{shown}");
    assert!(shown.contains("/plan          nav_msgs/msg/Path               2"));

    let unmapped = run(&["convert", "-r", FRC, WPILOG]);
    assert_eq!(unmapped.status.code(), Some(2));
    let said = text(&unmapped.stderr);
    assert!(
        said.contains("say which entries are our columns with --map"),
        "{said}"
    );
    assert!(
        said.contains("/Odometry/Robot (struct:Pose2d, 200)"),
        "{said}"
    );
    let csv = run(&["inspect", "trajectories/s_curve.csv"]);
    assert_eq!(csv.status.code(), Some(2));
}

/// Bad input is refused with its place named, exit 2, and nothing written.
#[test]
fn bad_logs_and_flags_are_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.csv");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &str); 7] = [
        (
            &[
                "convert",
                "-r",
                FRC,
                WPILOG,
                "--map",
                "x=/Odometry/Robt",
                "-o",
                out,
            ],
            "/Odometry/Robot",
        ),
        (
            &[
                "odometry",
                "-r",
                OMNI3,
                BAG,
                "--map",
                "pos_1=/joint_state.wheel_1_joint",
                "-o",
                out,
            ],
            "/joint_states",
        ),
        (
            &["convert", "-r", FRC, WPILOG, "--topic", "/odom", "-o", out],
            "--topic reads a ROS 2 bag",
        ),
        (
            &[
                "convert",
                "-r",
                FRC,
                "trajectories/s_curve.csv",
                "--clock",
                "x",
                "-o",
                out,
            ],
            "--clock reads a robot log",
        ),
        (
            &[
                "convert",
                "-r",
                FRC,
                WPILOG,
                "--map",
                ENCODERS,
                "--time-unit",
                "ms",
                "-o",
                out,
            ],
            "--time-unit applies to CSV",
        ),
        (
            &["convert", "-r", OMNI3, BAG, "--map", "t=/odom", "-o", out],
            "a log's times are its own",
        ),
        (
            &[
                "convert",
                "-r",
                OMNI3,
                BAG,
                "--topic",
                "/odom",
                "--time-origin",
                "first",
                "-o",
                out,
            ],
            "--time-origin applies to CSV",
        ),
    ];
    for (args, says) in cases {
        let run = run(args);
        assert_eq!(
            run.status.code(),
            Some(2),
            "{args:?}: {}",
            text(&run.stderr)
        );
        let said = text(&run.stderr);
        assert!(said.contains(says), "{args:?}: {said}");
        assert!(!std::path::Path::new(out).exists(), "{args:?} wrote {out}");
    }
}

/// The README's section on robot logs shows what its commands print.
#[cfg(unix)]
#[test]
fn the_readmes_log_section_shows_what_the_commands_print() {
    let commands = common::run_readme_section(
        "### From a robot log: WPILib `.wpilog` and ROS 2 bags",
        &["robots", "tests"],
    );
    assert_eq!(commands, 6);
}

/// A rotation's angle (a Rotation2d's value, a quaternion's yaw) is radians by its type:
/// `--heading-unit deg`, the unit of plain numbers, leaves it as it is (it read a pose's
/// heading of π/2 as 0.027 rad).
#[test]
fn a_rotations_angle_is_radians_whatever_the_heading_unit() {
    let pose = "x=/Odometry/Robot,y=/Odometry/Robot,phi=/Odometry/Robot";
    for (robot, log, how) in [
        (FRC, WPILOG, ["--map", pose]),
        (OMNI3, BAG, ["--topic", "/odom"]),
    ] {
        let args = [
            "convert", "-r", robot, log, how[0], how[1], "--emit", "state",
        ];
        let (header, plain) = csv_of(&args);
        let (_, degrees) = csv_of(&[&args[..], &["--heading-unit", "deg"]].concat());
        let phi = column(&header, "phi");
        assert_eq!(plain.len(), degrees.len());
        for (a, b) in plain.iter().zip(&degrees) {
            assert!(
                (a[phi] - b[phi]).abs() < 1e-12,
                "{log}: {} vs {}",
                a[phi],
                b[phi]
            );
        }
    }
}

/// A log is told by its first bytes when its name says nothing (a `.log`, a `.dat`), and
/// `--format` reads one from standard input; an output named as a log that the command
/// does not write is refused, before anything is written.
#[test]
fn logs_are_told_by_their_magic_and_outputs_by_what_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let renamed = dir.path().join("robot.log");
    std::fs::copy(root().join(WPILOG), &renamed).unwrap();
    let encoders = ["odometry", "-r", FRC, "--map", ENCODERS];
    let by_name = run(&[&encoders[..], &[WPILOG]].concat());
    let by_magic = run(&[&encoders[..], &[renamed.to_str().unwrap()]].concat());
    assert!(by_magic.status.success(), "{}", text(&by_magic.stderr));
    assert_eq!(by_name.stdout, by_magic.stdout);
    let stdin = std::fs::read(root().join(WPILOG)).unwrap();
    let piped = omnidrive(
        root(),
        &[&encoders[..], &["-", "--format", "wpilog"]].concat(),
        Some(&stdin),
    );
    assert!(piped.status.success(), "{}", text(&piped.stderr));
    assert_eq!(by_name.stdout, piped.stdout);
    let bag = dir.path().join("bag.dat");
    std::fs::copy(root().join(BAG), &bag).unwrap();
    let shown = run(&["inspect", bag.to_str().unwrap()]);
    assert!(text(&shown.stdout).starts_with("ROS 2 bag: 6 topics"));

    for (args, says) in [
        (
            vec![
                "retime",
                "-r",
                FRC,
                "trajectories/frc_mecanum_example.path",
                "-o",
            ],
            "x.mcap: retime does not write a ROS 2 bag",
        ),
        (
            vec!["convert", "-r", FRC, "trajectories/s_curve.csv", "-o"],
            "x.wpilog: convert does not write a WPILib data log",
        ),
    ] {
        let name = if says.starts_with("x.mcap") {
            "x.mcap"
        } else {
            "x.wpilog"
        };
        let out = dir.path().join(name);
        let run = run(&[&args[..], &[out.to_str().unwrap()]].concat());
        assert_eq!(run.status.code(), Some(2));
        assert!(text(&run.stderr).contains(says), "{}", text(&run.stderr));
        assert!(!out.exists());
    }
}

/// A rosbag2 folder read as an input is never written into (writing its own .mcap or
/// metadata.yaml destroyed the recording).
#[test]
fn an_input_folder_is_never_written_into() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("bag");
    std::fs::create_dir(&bag).unwrap();
    for f in std::fs::read_dir(root().join("tests/data/bags/omni3")).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, bag.join(f.file_name().unwrap())).unwrap();
    }
    let before: Vec<Vec<u8>> = ["metadata.yaml", "omni3.mcap"]
        .iter()
        .map(|f| std::fs::read(bag.join(f)).unwrap())
        .collect();
    for target in ["omni3.mcap", "metadata.yaml"] {
        let out = bag.join(target);
        let args = [
            "convert",
            "-r",
            OMNI3,
            bag.to_str().unwrap(),
            "--topic",
            "/odom",
            "-o",
        ];
        let run = run(&[&args[..], &[out.to_str().unwrap()]].concat());
        assert_eq!(run.status.code(), Some(2), "{target}");
        assert!(text(&run.stderr).contains("is inside the input folder"));
    }
    let after: Vec<Vec<u8>> = ["metadata.yaml", "omni3.mcap"]
        .iter()
        .map(|f| std::fs::read(bag.join(f)).unwrap())
        .collect();
    assert_eq!(before, after);
}
