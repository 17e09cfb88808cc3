//! Real robot logs and planner files (issue 13): the published odometry cases of
//! ros2_controllers and WPILib, encoder positions against speeds, the gyro, column maps and
//! time units against the unmapped file, and the chassis dialects against their general
//! equivalents and the published kinematics.

mod common;

use common::{omnidrive, parse_csv, root, text};
use omnidrive::drive::Kinematics;
use omnidrive::{Convention, Robot};
use proptest::prelude::*;

fn run(args: &[&str], stdin: Option<&[u8]>) -> String {
    let out = omnidrive(root(), args, stdin);
    assert!(out.status.success(), "{args:?}: {}", text(&out.stderr));
    text(&out.stdout)
}

fn fails(args: &[&str], stdin: Option<&[u8]>) -> String {
    let out = omnidrive(root(), args, stdin);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{args:?}: {}",
        text(&out.stdout)
    );
    text(&out.stderr)
}

/// The last row's (x, y, phi) of odometry on `csv` for the robot file text `robot`.
fn odometry_end(robot: &str, csv: &str, extra: &[&str]) -> [f64; 3] {
    let dir = tempfile::tempdir().unwrap();
    let (r, w) = (dir.path().join("robot.yaml"), dir.path().join("log.csv"));
    std::fs::write(&r, robot).unwrap();
    std::fs::write(&w, csv).unwrap();
    let mut args = vec![
        "odometry",
        "--robot",
        r.to_str().unwrap(),
        w.to_str().unwrap(),
    ];
    args.extend(extra);
    let (h, rows) = parse_csv(&run(&args, None));
    let last = rows.last().unwrap();
    let col = |n: &str| last[h.iter().position(|c| c == n).unwrap()];
    [col("x"), col("y"), col("phi")]
}

/// ros2_controllers `omni_wheel_drive_controller/test/test_odometry.cpp`: a 4-wheel omni
/// robot, robot radius 1 m, wheel radius 0.1 m, wheel offset 0, one update of dt = 1 s.
const ROS_OMNI: &str = "model: omni_ring\nwheel_count: 4\nrobot_radius: 1.0\nradius: 0.1\n";

#[test]
fn ros2_controllers_omni_odometry_cases() {
    // (wheel speeds, expected x, y, heading), tolerance 1e-5 as in the published test.
    let curved = (
        1.5 * 1f64.sin() + 0.5 * (1f64.cos() - 1.0),
        -1.5 * (1f64.cos() - 1.0) + 0.5 * 1f64.sin(),
    );
    let cases = [
        (
            "TestLinearMotionX",
            [0.0, 10.0, 0.0, -10.0],
            [1.0, 0.0, 0.0],
        ),
        (
            "TestLinearMotionY",
            [-10.0, 0.0, 10.0, 0.0],
            [0.0, 1.0, 0.0],
        ),
        ("TestPureRotation", [-20.0; 4], [0.0, 0.0, 2.0]),
        (
            "TestCurvedMotion_ExactArc",
            [-15.0, 5.0, -5.0, -25.0],
            [curved.0, curved.1, 1.0],
        ),
    ];
    for (name, w, want) in cases {
        let csv = format!(
            "t,omega_1,omega_2,omega_3,omega_4\n0,{0},{1},{2},{3}\n1,{0},{1},{2},{3}\n",
            w[0], w[1], w[2], w[3]
        );
        let got = odometry_end(ROS_OMNI, &csv, &[]);
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() < 1e-5,
                "{name}: {got:?} vs {want:?}"
            );
        }
    }
    // The printed values of the curved case.
    let got = odometry_end(
        ROS_OMNI,
        "t,omega_1,omega_2,omega_3,omega_4\n0,-15,5,-5,-25\n1,-15,5,-5,-25\n",
        &[],
    );
    assert!(
        (got[0] - 1.03236).abs() < 1e-5 && (got[1] - 1.11028).abs() < 1e-5,
        "{got:?}"
    );
    // TestUpdateFromPosition: positions {0, 10, 0, −10} after 1 s → x = 1.
    let got = odometry_end(
        ROS_OMNI,
        "t,pos_1,pos_2,pos_3,pos_4\n0,0,0,0,0\n1,0,10,0,-10\n",
        &[],
    );
    assert!(
        (got[0] - 1.0).abs() < 1e-5 && got[1].abs() < 1e-5,
        "{got:?}"
    );
    // From positions the trapezoid rule rotates the interval's mean body velocity at both
    // ends: ½·(Rot(0) + Rot(1))·(1.5, 0.5), heading 1.
    let got = odometry_end(
        ROS_OMNI,
        "t,pos_1,pos_2,pos_3,pos_4\n0,0,0,0,0\n1,-15,5,-5,-25\n",
        &["--integrator", "trapezoid"],
    );
    let (s1, c1) = 1f64.sin_cos();
    let want = [
        0.5 * (1.5 + 1.5 * c1 - 0.5 * s1),
        0.5 * (0.5 + 1.5 * s1 + 0.5 * c1),
        1.0,
    ];
    for k in 0..3 {
        assert!((got[k] - want[k]).abs() < 1e-12, "{got:?} vs {want:?}");
    }
    // The trapezoid rule is not the exact arc on the curve.
    let trapezoid = odometry_end(
        ROS_OMNI,
        "t,omega_1,omega_2,omega_3,omega_4\n0,-15,5,-5,-25\n1,-15,5,-5,-25\n",
        &["--integrator", "trapezoid"],
    );
    assert!((trapezoid[0] - 1.03236).abs() > 0.05, "{trapezoid:?}");
}

#[test]
fn each_row_carries_its_own_twist() {
    // Speeds that grow each row: a row's dphi is its own body rate (1, 2, 3 rad/s).
    let mut speeds = String::from("t,omega_1,omega_2,omega_3,omega_4\n");
    let mut positions = String::from("t,pos_1,pos_2,pos_3,pos_4\n");
    let w = [-15.0, 5.0, -5.0, -25.0];
    for k in 0..3 {
        let (t, f) = (0.5 * k as f64, (k + 1) as f64);
        speeds += &format!("{t},{},{},{},{}\n", w[0] * f, w[1] * f, w[2] * f, w[3] * f);
        positions += &format!("{t},{},{},{},{}\n", w[0] * t, w[1] * t, w[2] * t, w[3] * t);
    }
    let dphi = |csv: &str| -> Vec<f64> {
        let dir = tempfile::tempdir().unwrap();
        let (r, f) = (dir.path().join("r.yaml"), dir.path().join("w.csv"));
        std::fs::write(&r, ROS_OMNI).unwrap();
        std::fs::write(&f, csv).unwrap();
        let (h, rows) = parse_csv(&run(
            &[
                "odometry",
                "--robot",
                r.to_str().unwrap(),
                f.to_str().unwrap(),
            ],
            None,
        ));
        let d = h.iter().position(|n| n == "dphi").unwrap();
        rows.iter().map(|r| r[d]).collect()
    };
    let got = dphi(&speeds);
    for (g, want) in got.iter().zip([1.0, 2.0, 3.0]) {
        assert!((g - want).abs() < 1e-12, "{got:?}");
    }
    // Positions of a constant twist every 0.5 s: every row, the first included, has the
    // interval's rate 1 rad/s (the angle changes divided by 0.5 s).
    let got = dphi(&positions);
    assert_eq!(got.len(), 3);
    for g in &got {
        assert!((g - 1.0).abs() < 1e-12, "{got:?}");
    }
    // Positions of a straight run at 1 m/s (TestLinearMotionX's wheels): dx, dy are the
    // interval's world velocity, the first row's included.
    let mut straight = String::from("t,pos_1,pos_2,pos_3,pos_4\n");
    for k in 0..3 {
        let t = 0.5 * k as f64;
        straight += &format!("{t},0,{},0,{}\n", 10.0 * t, -10.0 * t);
    }
    let dir = tempfile::tempdir().unwrap();
    let (r, f) = (dir.path().join("r.yaml"), dir.path().join("w.csv"));
    std::fs::write(&r, ROS_OMNI).unwrap();
    std::fs::write(&f, &straight).unwrap();
    let args = [
        "odometry",
        "--robot",
        r.to_str().unwrap(),
        f.to_str().unwrap(),
    ];
    let (h, rows) = parse_csv(&run(&args, None));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    for row in &rows {
        assert!(
            (row[col("dx")] - 1.0).abs() < 1e-12 && row[col("dy")].abs() < 1e-12,
            "{rows:?}"
        );
    }
    // A gyro every 0.5 s beside speeds that grow: dphi is the gyro's rate (2 rad/s), dx the
    // row's own velocity (the first row keeps its own).
    let mut gyro = String::from("t,omega_1,omega_2,omega_3,omega_4,gyro\n");
    for k in 0..3 {
        let (t, f) = (0.5 * k as f64, (k + 1) as f64);
        gyro += &format!("{t},0,{},0,{},{}\n", 10.0 * f, -10.0 * f, 2.0 * t);
    }
    std::fs::write(&f, &gyro).unwrap();
    let (h, rows) = parse_csv(&run(&args, None));
    let col = |n: &str| h.iter().position(|c| c == n).unwrap();
    for (k, row) in rows.iter().enumerate() {
        assert!((row[col("dphi")] - 2.0).abs() < 1e-12, "{rows:?}");
        let speed = row[col("dx")].hypot(row[col("dy")]);
        assert!((speed - (k + 1) as f64).abs() < 1e-12, "{rows:?}");
    }
    // One row of a gyro file is too short to give its rate.
    std::fs::write(&f, "t,omega_1,omega_2,omega_3,omega_4,gyro\n0,0,0,0,0,0\n").unwrap();
    let e = fails(&args, None);
    assert!(
        e.contains("a gyro gives a heading rate only between two rows"),
        "{e}"
    );
    // A file longer than the reading thread's batches (1 024 rows) comes out whole.
    let mut long = String::from("t,omega_1,omega_2,omega_3,omega_4\n");
    for k in 0..5000 {
        long += &format!("{},-15,5,-5,-25\n", k as f64 * 1e-3);
    }
    std::fs::write(&f, &long).unwrap();
    let out = run(&args, None);
    assert_eq!(out.lines().count(), 5001);
    // The library counts the rows it wrote.
    let robot = Robot::from_yaml(ROS_OMNI).unwrap();
    let mut out = Vec::new();
    let summary = omnidrive::tools::odometry::Odometry::new(&robot)
        .run(positions.as_bytes(), &mut out, &Default::default())
        .unwrap();
    assert_eq!(summary.rows, 3);
}

/// WPILib `MecanumDriveOdometryTest`: wheels at (±12, ±12), r = 1 (positions are distances
/// in WPILib, so wheel angles with r = 1), the gyro giving the heading.
const WPILIB_MECANUM: &str = "model: mecanum\nwheelbase: 24\ntrack: 24\nradius: 1\n";

#[test]
fn wpilib_mecanum_odometry_cases() {
    // testTwoIterations: 0.3536 on every wheel, gyro 0 → (0.3536, 0, 0°) within 0.01.
    let got = odometry_end(
        WPILIB_MECANUM,
        "t,pos_fl,pos_fr,pos_rl,pos_rr,gyro\n0,0,0,0,0,0\n0.1,0.3536,0.3536,0.3536,0.3536,0\n",
        &["--heading-unit", "deg"],
    );
    assert!((got[0] - 0.3536).abs() < 0.01 && got[1].abs() < 0.01 && got[2].abs() < 0.01);
    // test90degreeTurn: → (8.4855, 8.4855, 90°) within 0.01.
    let got = odometry_end(
        WPILIB_MECANUM,
        "t,pos_fl,pos_fr,pos_rl,pos_rr,gyro\n0,0,0,0,0,0\n1,-13.328,39.986,-13.329,39.986,90\n",
        &["--heading-unit", "deg"],
    );
    assert!((got[0] - 8.4855).abs() < 0.01, "{got:?}");
    assert!((got[1] - 8.4855).abs() < 0.01, "{got:?}");
    assert!((got[2].to_degrees() - 90.0).abs() < 0.01, "{got:?}");
    // Without the gyro the wheels' own heading (63.6°) gives another pose.
    let wheels_only = odometry_end(
        WPILIB_MECANUM,
        "t,pos_fl,pos_fr,pos_rl,pos_rr\n0,0,0,0,0\n1,-13.328,39.986,-13.329,39.986\n",
        &[],
    );
    assert!(
        (wheels_only[2].to_degrees() - 63.64).abs() < 0.01,
        "{wheels_only:?}"
    );
}

/// Wheel speeds of a converted trajectory, and the same motion as encoder positions (the
/// trapezoid integral of the speeds, so both describe the same interval displacements).
fn speeds_and_positions(robot: &str, traj: &str) -> (String, String, Vec<String>) {
    let converted = run(&["convert", "--robot", robot, traj], None);
    let (h, rows) = parse_csv(&converted);
    let mut angle = vec![0.0; h.len()];
    let mut out = String::new();
    let names: Vec<String> = h
        .iter()
        .filter(|n| n.starts_with("omega_"))
        .cloned()
        .collect();
    out += "t";
    for n in &names {
        out += &format!(",pos_{}", &n["omega_".len()..]);
    }
    out += "\n";
    for (k, row) in rows.iter().enumerate() {
        if k > 0 {
            let dt = row[0] - rows[k - 1][0];
            for c in 1..h.len() {
                angle[c] += 0.5 * (row[c] + rows[k - 1][c]) * dt;
            }
        }
        out += &format!("{:?}", row[0]);
        for (c, n) in h.iter().enumerate() {
            if names.contains(n) {
                out += &format!(",{:?}", angle[c]);
            }
        }
        out += "\n";
    }
    (converted, out, names)
}

#[test]
fn positions_and_speeds_of_one_motion_give_one_path() {
    for robot in [
        "robots/kiwi.yaml",
        "robots/mecanum.yaml",
        "robots/omni4.yaml",
    ] {
        for integrator in ["exact", "trapezoid"] {
            let (speeds, positions, _) = speeds_and_positions(robot, "trajectories/s_curve.csv");
            let args = ["odometry", "--robot", robot, "--integrator", integrator];
            let (ha, a) = parse_csv(&run(&args, Some(speeds.as_bytes())));
            let (hb, b) = parse_csv(&run(&args, Some(positions.as_bytes())));
            assert_eq!(ha, hb);
            assert_eq!(a.len(), b.len());
            let mut worst = 0.0f64;
            for (ra, rb) in a.iter().zip(&b) {
                for k in 1..4 {
                    worst = worst.max((ra[k] - rb[k]).abs());
                }
            }
            // Exact arc: the same displacements, so the same path up to the rounding of the
            // summed angles. Trapezoid: speeds rotate each end's own velocity, positions the
            // interval's mean one, so the two differ by the rule's O(h²) (1.1e-4 m measured).
            let bound = if integrator == "exact" { 1e-9 } else { 1e-3 };
            assert!(worst < bound, "{robot} {integrator}: {worst:e}");
        }
    }
}

#[test]
fn a_file_with_speeds_and_positions_uses_the_positions() {
    let (speeds, positions, _) =
        speeds_and_positions("robots/kiwi.yaml", "trajectories/s_curve.csv");
    // Paste the speeds (times 3: a wrong motion) beside the positions.
    let both: String = speeds
        .lines()
        .zip(positions.lines())
        .enumerate()
        .map(|(k, (s, p))| {
            let s: Vec<String> = s
                .split(',')
                .skip(1)
                .map(|c| {
                    if k == 0 {
                        c.to_string()
                    } else {
                        (c.parse::<f64>().unwrap() * 3.0).to_string()
                    }
                })
                .collect();
            format!("{p},{}\n", s.join(","))
        })
        .collect();
    let args = ["odometry", "--robot", "robots/kiwi.yaml"];
    assert_eq!(
        run(&args, Some(both.as_bytes())),
        run(&args, Some(positions.as_bytes()))
    );
    // Some positions and every speed: the speeds (the stray column is not a set).
    let stray: String = speeds
        .lines()
        .enumerate()
        .map(|(k, l)| {
            if k == 0 {
                format!("{l},pos_front\n")
            } else {
                format!("{l},0\n")
            }
        })
        .collect();
    assert_eq!(
        run(&args, Some(stray.as_bytes())),
        run(&args, Some(speeds.as_bytes()))
    );
    // Some positions, no full set of either: refused, naming the missing positions.
    let partial = "t,pos_front,omega_front\n0,0,0\n";
    let e = fails(&args, Some(partial.as_bytes()));
    assert!(e.contains("'pos_rear_left', 'pos_rear_right'"), "{e}");
    // No rows at all.
    let e = fails(
        &args,
        Some(b"t,omega_front,omega_rear_left,omega_rear_right\n"),
    );
    assert!(e.contains("0 samples"), "{e}");
}

#[test]
fn a_gyro_that_counts_on_or_wraps_reads_the_same() {
    // A spin at 4 rad/s sampled at 1 Hz: more than π per row, so only the wheels can tell
    // which whole turn the gyro's change belongs to.
    let spin = |gyro: &dyn Fn(f64) -> f64| -> String {
        let mut s = String::from("t,omega_1,omega_2,omega_3,omega_4,gyro\n");
        for k in 0..5 {
            let t = k as f64;
            s += &format!("{t},-40,-40,-40,-40,{:?}\n", gyro(4.0 * t));
        }
        s
    };
    let on = odometry_end(ROS_OMNI, &spin(&|g| g), &[]);
    let wrapped = odometry_end(
        ROS_OMNI,
        &spin(&|g| {
            (g + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
        }),
        &[],
    );
    assert!((on[2] - 16.0).abs() < 1e-12, "{on:?}");
    assert!((wrapped[2] - 16.0).abs() < 1e-12, "{wrapped:?}");
    // With a gyro, dphi is the gyro's rate (WPILib's turn: π/2 in 1 s), not the wheels'.
    let dir = tempfile::tempdir().unwrap();
    let (r, w) = (dir.path().join("r.yaml"), dir.path().join("w.csv"));
    std::fs::write(&r, WPILIB_MECANUM).unwrap();
    std::fs::write(
        &w,
        "t,pos_fl,pos_fr,pos_rl,pos_rr,gyro\n0,0,0,0,0,0\n1,-13.328,39.986,-13.329,39.986,90\n",
    )
    .unwrap();
    let out = run(
        &[
            "odometry",
            "--robot",
            r.to_str().unwrap(),
            w.to_str().unwrap(),
            "--heading-unit",
            "deg",
        ],
        None,
    );
    let (h, rows) = parse_csv(&out);
    let d = h.iter().position(|n| n == "dphi").unwrap();
    for row in &rows {
        assert!(
            (row[d] - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
            "{out}"
        );
    }
}

#[test]
fn the_gyro_gives_the_heading_when_a_wheel_slips() {
    let (speeds, _, names) = speeds_and_positions("robots/omni4.yaml", "trajectories/s_curve.csv");
    let truth = parse_csv(&run(
        &[
            "convert",
            "--robot",
            "robots/omni4.yaml",
            "trajectories/s_curve.csv",
            "--emit",
            "state",
        ],
        None,
    ));
    let phi_col = truth.0.iter().position(|n| n == "phi").unwrap();
    // One wheel reads 20 % fast (a slipping wheel), the gyro reads the true heading in degrees.
    let (h, rows) = parse_csv(&speeds);
    let slipping = h.iter().position(|n| n == &names[0]).unwrap();
    let mut log = format!("{},gyro\n", h.join(","));
    for (row, truth_row) in rows.iter().zip(&truth.1) {
        let cells: Vec<String> = row
            .iter()
            .enumerate()
            .map(|(c, v)| format!("{:?}", if c == slipping { v * 1.2 } else { *v }))
            .collect();
        log += &format!(
            "{},{:?}\n",
            cells.join(","),
            truth_row[phi_col].to_degrees()
        );
    }
    let args = [
        "odometry",
        "--robot",
        "robots/omni4.yaml",
        "--heading-unit",
        "deg",
    ];
    let (hb, back) = parse_csv(&run(&args, Some(log.as_bytes())));
    let p = hb.iter().position(|n| n == "phi").unwrap();
    let worst = back
        .iter()
        .zip(&truth.1)
        .map(|(b, t)| (b[p] - t[phi_col]).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "heading off the gyro by {worst:e}");
    // Without the gyro the slipping wheel turns the heading away.
    let no_gyro: String = log
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    let (_, wheels_only) = parse_csv(&run(&args, Some(no_gyro.as_bytes())));
    let drift = wheels_only
        .iter()
        .zip(&truth.1)
        .map(|(b, t)| (b[p] - t[phi_col]).abs())
        .fold(0.0, f64::max);
    assert!(drift > 1e-3, "a 20 % slip moved the heading only {drift:e}");
}

/// `trajectories/s_curve.csv` as a planner would write it: time in milliseconds, other
/// names, other column order. Every time must come back exactly in seconds.
fn planner_file() -> String {
    let original = std::fs::read_to_string(root().join("trajectories/s_curve.csv")).unwrap();
    let mut out = String::from("yaw,pos_y,time_ms,X\n");
    for line in original.lines().skip(1) {
        let c: Vec<&str> = line.split(',').collect();
        let t: f64 = c[0].parse().unwrap();
        let ms = (t * 1e3).round();
        assert_eq!(ms / 1e3, t, "{t} s is not a whole number of ms");
        out += &format!("{},{},{ms},{}\n", c[3], c[2], c[1]);
    }
    out
}

#[test]
fn maps_and_time_units_give_the_bytes_of_the_unmapped_file() {
    let mapped = planner_file();
    let map = [
        "--map",
        "t=time_ms,x=X,y=pos_y,phi=yaw",
        "--time-unit",
        "ms",
    ];
    for command in [
        vec![
            "convert",
            "--robot",
            "robots/mecanum.yaml",
            "--emit",
            "state",
        ],
        vec!["check", "--robot", "robots/omni4.yaml", "--json", "-"],
        vec!["retime", "--robot", "robots/omni4.yaml", "-q"],
    ] {
        let mut plain: Vec<&str> = command.iter().copied().filter(|a| *a != "-").collect();
        plain.push("trajectories/s_curve.csv");
        let want = omnidrive(root(), &plain, None);
        let mut with_map = command.clone();
        with_map.extend(map);
        let got = omnidrive(root(), &with_map, Some(mapped.as_bytes()));
        assert_eq!(
            got.status.code(),
            want.status.code(),
            "{command:?}: {}",
            text(&got.stderr)
        );
        assert_eq!(text(&got.stdout), text(&want.stdout), "{command:?}");
    }
    // Odometry and plot read a wheel file: its columns renamed and its time in µs.
    let wheels = run(
        &[
            "convert",
            "--robot",
            "robots/kiwi.yaml",
            "trajectories/s_curve.csv",
        ],
        None,
    );
    let (h, rows) = parse_csv(&wheels);
    let mut renamed = String::from("stamp_us,w0,w1,w2\n");
    let mut plain = String::from("t,omega_front,omega_rear_left,omega_rear_right\n");
    for (line, row) in wheels.lines().skip(1).zip(&rows) {
        let c: Vec<&str> = line.split(',').collect();
        let us = (row[0] * 1e6).round();
        assert_eq!(us / 1e6, row[0]);
        renamed += &format!("{us},{},{},{}\n", c[1], c[2], c[3]);
        plain += &format!("{},{},{},{}\n", c[0], c[1], c[2], c[3]);
    }
    assert_eq!(
        h[1..4],
        ["omega_front", "omega_rear_left", "omega_rear_right"]
    );
    let map = "t=stamp_us,omega_front=w0,omega_rear_left=w1,omega_rear_right=w2";
    let odo = ["odometry", "--robot", "robots/kiwi.yaml"];
    let mut mapped_odo = odo.to_vec();
    mapped_odo.extend(["--map", map, "--time-unit", "us"]);
    assert_eq!(
        run(&mapped_odo, Some(renamed.as_bytes())),
        run(&odo, Some(plain.as_bytes()))
    );
    let plot = run(
        &["plot", "--title", "p", "--map", map, "--time-unit", "us"],
        Some(renamed.as_bytes()),
    );
    let plain_plot = run(&["plot", "--title", "p"], Some(plain.as_bytes()));
    assert!(plot == plain_plot, "the mapped file's plot differs");
}

#[test]
fn a_missing_column_suggests_the_map() {
    let e = fails(
        &["convert", "--robot", "robots/kiwi.yaml"],
        Some(planner_file().as_bytes()),
    );
    assert!(
        e.contains("pass --map t=time_ms,x=X,y=pos_y --time-unit ms"),
        "{e}"
    );
    let e = fails(
        &["odometry", "--robot", "robots/kiwi.yaml"],
        Some(b"timestamp,omega_front,omega_rear_left,omega_rear_right\n0,1,2,3\n"),
    );
    assert!(e.contains("'timestamp': pass --map t=timestamp"), "{e}");
    // A map the command does not read is refused, not ignored.
    let with_extra: String = planner_file()
        .lines()
        .enumerate()
        .map(|(k, l)| format!("{l},{}\n", if k == 0 { "junk" } else { "0" }))
        .collect();
    for (command, map) in [
        (
            vec!["convert", "--robot", "robots/kiwi.yaml"],
            "t=time_ms,x=X,y=pos_y,gyro=junk",
        ),
        (
            vec!["convert", "--robot", "robots/kiwi.yaml"],
            "t=time_ms,x=X,y=pos_y,omega_zz=junk",
        ),
    ] {
        let mut args = command.clone();
        args.extend(["--map", map]);
        let e = fails(&args, Some(with_extra.as_bytes()));
        assert!(e.contains("this command does not read"), "{map}: {e}");
    }
    let e = fails(
        &["plot", "--map", "t=time_ms,gyro=junk"],
        Some(b"time_ms,omega_a,junk\n0,1,0\n20,2,0\n"),
    );
    assert!(e.contains("this command does not read 'gyro'"), "{e}");
    let e = fails(
        &["check", "--robot", "robots/kiwi.yaml", "--map", "t=time"],
        None,
    );
    assert!(e.contains("give one"), "{e}");
    for (map, says) in [
        ("t=nope", "the file has no column 'nope'"),
        ("omega_back=w0", "the robot has no wheel 'back'"),
        ("tt=time_ms", "'tt' is not a column omnidrive reads"),
    ] {
        let e = fails(
            &["odometry", "--robot", "robots/kiwi.yaml", "--map", map],
            Some(planner_file().as_bytes()),
        );
        assert!(e.contains(says), "{map}: {e}");
    }
}

/// A general-dialect robot file with the chassis dialect's wheels written out by hand.
const MECANUM_GENERAL: &str = "model: general\nangle_unit: deg\nmass: 20\nwheels:
  - {name: fl, radius: 0.05, position: [0.2, 0.15], direction: 0, roller: -45}
  - {name: fr, radius: 0.05, position: [0.2, -0.15], direction: 0, roller: 45}
  - {name: rl, radius: 0.05, position: [-0.2, 0.15], direction: 0, roller: 45}
  - {name: rr, radius: 0.05, position: [-0.2, -0.15], direction: 0, roller: -45}
";
const MECANUM_CHASSIS: &str =
    "model: mecanum\nangle_unit: deg\nmass: 20\nwheelbase: 0.4\ntrack: 0.3\nradius: 0.05\n";
const RING_GENERAL: &str = "model: general\nangle_unit: deg\nmass: 5\nwheels:
  - {radius: 0.03, position: [0.0, 0.12], direction: 0, inertia: 1e-4}
  - {radius: 0.03, position: [-0.12, 0.0], direction: 90, inertia: 1e-4}
  - {radius: 0.03, position: [0.0, -0.12], direction: 180, inertia: 1e-4}
  - {radius: 0.03, position: [0.12, 0.0], direction: 270, inertia: 1e-4}
";
const RING_CHASSIS: &str = "model: omni_ring\nangle_unit: deg\nmass: 5\nwheel_count: 4
robot_radius: 0.12\nradius: 0.03\nwheel_offset: 90
wheels: [{inertia: 1e-4}, {inertia: 1e-4}, {inertia: 1e-4}, {inertia: 1e-4}]
";

#[test]
fn the_chassis_dialects_equal_their_general_equivalents() {
    let dir = tempfile::tempdir().unwrap();
    for (chassis, general) in [
        (MECANUM_CHASSIS, MECANUM_GENERAL),
        (RING_CHASSIS, RING_GENERAL),
    ] {
        let (a, b) = (dir.path().join("a.yaml"), dir.path().join("b.yaml"));
        std::fs::write(&a, chassis).unwrap();
        std::fs::write(&b, general).unwrap();
        for traj in ["s_curve", "spin", "arc_body_twist"] {
            let traj = format!("trajectories/{traj}.csv");
            let convert = |robot: &std::path::Path| {
                run(
                    &["convert", "--robot", robot.to_str().unwrap(), &traj],
                    None,
                )
            };
            let (x, y) = (convert(&a), convert(&b));
            assert_eq!(x.lines().count(), y.lines().count());
            // The ring's contact points come from cos/sin of 90°·k: equal to rounding.
            let (hx, rx) = parse_csv(&x);
            let (hy, ry) = parse_csv(&y);
            assert_eq!(hx, hy);
            for (p, q) in rx.iter().zip(&ry) {
                for (u, v) in p.iter().zip(q) {
                    assert!(
                        (u - v).abs() <= 1e-12 * (1.0 + v.abs()),
                        "{traj}: {u} vs {v}"
                    );
                }
            }
        }
    }
}

#[test]
fn chassis_keys_are_checked() {
    let dir = tempfile::tempdir().unwrap();
    let r = dir.path().join("r.yaml");
    for (yaml, says) in [
        (
            "model: roller\nwheelbase: 0.4\nwheels: []\n",
            "wheelbase: not a key of model roller (it belongs to model mecanum)",
        ),
        (
            "model: mecanum\ntrack: 0.3\nradius: 0.05\n",
            "wheelbase: missing (model mecanum needs it)",
        ),
        (
            "model: mecanum\nwheelbase: 0.4\ntrack: -0.3\nradius: 0.05\n",
            "track: must be a number > 0",
        ),
        (
            "model: mecanum\nwheelbase: 0.4\ntrack: 0.3\nradius: 0.05\nwheels: [{}, {}]\n",
            "model mecanum has 4 wheels, the file lists 2",
        ),
        (
            "model: mecanum\nwheelbase: 0.4\ntrack: 0.3\nradius: 0.05\nwheels: [{}, {position: [1, 1]}, {}, {}]\n",
            "wheels[1]",
        ),
        (
            "model: omni_ring\nwheel_count: 2.5\nrobot_radius: 0.2\nradius: 0.05\n",
            "wheel_count: must be a whole number",
        ),
        (
            "model: omni_ring\nwheel_count: 2\nrobot_radius: 0.2\nradius: 0.05\n",
            "wheel_count: must be a whole number from 3",
        ),
        (
            "model: omni_ring\nwheel_count: 3.5\nrobot_radius: 0.2\nradius: 0.05\n",
            "wheel_count: must be a whole number from 3",
        ),
        (
            "model: omni_ring\nwheel_count: 3\nrobot_radius: 0.2\nradius: 0.05\nwheel_offset: .inf\n",
            "wheel_offset: must be a finite angle",
        ),
        (
            "model: omni_ring\nwheel_count: 3\nrobot_radius: 0.2\nradius: 0.05\nwheelbase: 1\n",
            "wheelbase: not a key of model omni_ring (it belongs to model mecanum)",
        ),
        (
            "model: omni\nradius: 0.05\nwheels: []\n",
            "radius: not a key of model omni (it belongs to model mecanum or omni_ring",
        ),
    ] {
        std::fs::write(&r, yaml).unwrap();
        let e = fails(&["check", "--robot", r.to_str().unwrap()], None);
        assert!(e.contains(says), "{yaml}: {e}");
    }
}

fn chassis_kinematics(yaml: &str) -> Kinematics {
    let robot = Robot::from_yaml(yaml).unwrap();
    Kinematics::new(&robot, Convention::Corrected)
}

proptest! {
    /// ros2_controllers' mecanum_drive_controller: ω_fl = (v_x − v_y − (l_x + l_y)·ω)/r,
    /// ω_fr = (v_x + v_y + (l_x + l_y)·ω)/r, ω_rl = (v_x + v_y − (l_x + l_y)·ω)/r,
    /// ω_rr = (v_x − v_y + (l_x + l_y)·ω)/r.
    #[test]
    fn mecanum_follows_ros2_controllers(
        base in 0.1f64..2.0, track in 0.1f64..2.0, r in 0.02f64..0.2,
        vx in -3.0f64..3.0, vy in -3.0f64..3.0, w in -6.0f64..6.0,
    ) {
        let k = chassis_kinematics(&format!(
            "model: mecanum\nwheelbase: {base:?}\ntrack: {track:?}\nradius: {r:?}\n"
        ));
        let mut omega = [0.0; 4];
        k.apply(omnidrive::frame::BodyTwist([vx, vy, w]), &mut omega);
        let l = (base + track) / 2.0;
        let want = [(vx - vy - l * w) / r, (vx + vy + l * w) / r, (vx + vy - l * w) / r, (vx - vy + l * w) / r];
        for (g, e) in omega.iter().zip(want) {
            prop_assert!((g - e).abs() <= 1e-12 * (1.0 + e.abs()), "{omega:?} vs {want:?}");
        }
    }

    /// ros2_controllers' omni_wheel_drive_controller: r·ω_i = sin θ_i·v_x − cos θ_i·v_y − R·ω,
    /// θ_i = offset + 2π·i/N.
    #[test]
    fn omni_ring_follows_ros2_controllers(
        n in 3usize..8, big_r in 0.05f64..1.0, r in 0.02f64..0.2, offset in -3.2f64..3.2,
        vx in -3.0f64..3.0, vy in -3.0f64..3.0, w in -6.0f64..6.0,
    ) {
        let k = chassis_kinematics(&format!(
            "model: omni_ring\nwheel_count: {n}\nrobot_radius: {big_r:?}\nradius: {r:?}\nwheel_offset: {offset:?}\n"
        ));
        let mut omega = vec![0.0; n];
        k.apply(omnidrive::frame::BodyTwist([vx, vy, w]), &mut omega);
        for (i, g) in omega.iter().enumerate() {
            let theta = offset + std::f64::consts::TAU * i as f64 / n as f64;
            let e = (theta.sin() * vx - theta.cos() * vy - big_r * w) / r;
            prop_assert!((g - e).abs() <= 1e-12 * (1.0 + e.abs()), "wheel {i}: {g} vs {e}");
        }
    }
}

/// A gyro read in the wrong unit turns 180/π times as far as the wheels (or π/180 of it):
/// odometry says so on standard error and still writes its output; a gyro in the unit it is
/// read in, a file without a gyro and a robot that hardly turns give no warning.
#[test]
fn a_gyro_in_the_wrong_unit_is_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    let robot = dir.path().join("omni.yaml");
    std::fs::write(&robot, ROS_OMNI).unwrap();
    let robot = robot.display().to_string();
    // 4 rad/s for 1 s at 100 Hz (wheels −40 rad/s), a gyro wrapping at ±180° or ±π.
    let spin = |deg: bool, rate: f64| -> String {
        let mut s = String::from("t,omega_1,omega_2,omega_3,omega_4,gyro\n");
        for k in 0..=100 {
            let t = k as f64 / 100.0;
            let g = (rate * t + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            let w = -10.0 * rate;
            let g = if deg { g.to_degrees() } else { g };
            s += &format!("{t},{w},{w},{w},{w},{g:?}\n");
        }
        s
    };
    let stderr = |csv: &str, extra: &[&str]| -> String {
        let file = dir.path().join("log.csv");
        std::fs::write(&file, csv).unwrap();
        let file = file.display().to_string();
        let out = omnidrive(
            root(),
            &[&["odometry", "--robot", &robot, &file][..], extra].concat(),
            None,
        );
        assert!(out.status.success(), "{}", text(&out.stderr));
        assert_eq!(text(&out.stdout).lines().count(), 102);
        text(&out.stderr)
    };
    let deg = ["--heading-unit", "deg"];
    let warned = stderr(&spin(true, 4.0), &[]);
    assert!(
        warned.contains("the gyro turns 57.296 times as far as the wheels")
            && warned.contains("is it in degrees? Then pass --heading-unit deg"),
        "{warned}"
    );
    let warned = stderr(&spin(false, 4.0), &deg);
    assert!(
        warned.contains("the gyro turns 0.017 times as far as the wheels")
            && warned.contains("is it in radians?"),
        "{warned}"
    );
    assert_eq!(stderr(&spin(true, 4.0), &deg), "");
    assert_eq!(stderr(&spin(false, 4.0), &[]), "");
    // Turning 0.2 rad in all is too little to tell.
    assert_eq!(stderr(&spin(true, 0.2), &[]), "");
    let no_gyro: String = spin(true, 4.0)
        .lines()
        .map(|l| l.rsplit_once(',').unwrap().0.to_string() + "\n")
        .collect();
    assert_eq!(stderr(&no_gyro, &[]), "");
}
