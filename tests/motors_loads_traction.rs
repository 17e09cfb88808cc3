//! Motors, normal loads and traction (SPEC 8–10): the robot-file keys and their validation,
//! `--emit electrical,loads`, the load model as properties, and `check`'s limits and slowdown
//! against an independent implementation.
//!
//! `tests/reference/` holds robots, paths and outputs of a reference written from SPEC.md alone
//! in Python (numpy; the force pseudo-inverse taken per sample with `numpy.linalg.pinv`, the
//! slowdown found by brute force over 22 000 values of k and bisection), not by omnidrive.

mod common;

use std::f64::consts::PI;

use common::*;
use omnidrive::drive::{Dynamics, Kinematics, STANDSTILL};
use omnidrive::{Convention, Robot, State};
use proptest::prelude::*;

fn reference(name: &str) -> String {
    format!("{}/tests/reference/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn run_ok(args: &[&str]) -> String {
    let out = omnidrive(root(), args, None);
    assert!(
        out.status.success() || out.status.code() == Some(3),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Every column of our output against the reference's, relative to the column's largest value.
fn assert_matches_reference(robot: &str, path: &str, expected: &str, tol: f64) {
    let (robot, path) = (reference(robot), reference(path));
    let text = run_ok(&[
        "convert",
        "--robot",
        &robot,
        &path,
        "--emit",
        "loads,state,electrical",
    ]);
    let (header, rows) = parse_csv(&text);
    let (want_header, want) = parse_csv(&std::fs::read_to_string(reference(expected)).unwrap());
    assert_eq!(header, want_header, "columns in SPEC 4.3's order");
    assert_eq!(rows.len(), want.len());
    for (j, name) in header.iter().enumerate() {
        let scale = want.iter().map(|r| r[j].abs()).fold(1e-300, f64::max);
        let worst = rows
            .iter()
            .zip(&want)
            .map(|(a, b)| (a[j] - b[j]).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= tol * scale,
            "{expected}: column {name} differs by {worst:e} (scale {scale:e})"
        );
    }
}

#[test]
fn convert_emits_what_the_reference_computes_with_an_offset_centre_of_mass() {
    // Roller X-drive, NEO motors, 8.45:1 at 90 %, 40 A limit, μ = 1, c = (0.05, −0.02), h = 0.3.
    assert_matches_reference(
        "mecanum_x_com.yaml",
        "lemniscate.csv",
        "mecanum_x_com__lemniscate.csv",
        1e-10,
    );
}

#[test]
fn convert_emits_what_the_reference_computes_with_per_wheel_motors() {
    // Kiwi, custom motor for two wheels, a pair of CIMs on the third; non-uniform time steps.
    assert_matches_reference(
        "kiwi_motors.yaml",
        "s_curve_nonuniform.csv",
        "kiwi_motors__s_curve_nonuniform.csv",
        1e-10,
    );
}

fn check_json(robot: &str, path: &str) -> (serde_json::Value, Option<i32>) {
    let out = omnidrive(
        root(),
        &[
            "check",
            "--robot",
            &reference(robot),
            &reference(path),
            "--json",
        ],
        None,
    );
    let json = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!("{e}: {}", String::from_utf8_lossy(&out.stderr));
    });
    (json, out.status.code())
}

#[test]
fn slowdown_matches_the_brute_force_reference() {
    // (robot, path, the reference's slowdown, the limit it names as binding).
    let cases = [
        (
            "mecanum_x_com.yaml",
            "lemniscate.csv",
            Some(1.535782288863258),
            ("rl", "traction"),
        ),
        (
            "five.yaml",
            "lemniscate.csv",
            Some(1.5239318404622548),
            ("mec_l", "speed"),
        ),
        (
            "five.yaml",
            "s_curve_nonuniform.csv",
            Some(1.0233502049605996),
            ("omni_r", "traction"),
        ),
        (
            "five_tight.yaml",
            "spin_wrapped.csv",
            Some(3.2273173613458095),
            ("mid", "torque"),
        ),
        ("five_tight.yaml", "lemniscate.csv", None, ("mid", "torque")),
    ];
    for (robot, path, want, (wheel, limit)) in cases {
        let (json, code) = check_json(robot, path);
        assert_eq!(code, Some(3), "{robot} × {path}: a limit is exceeded");
        let got = json["slowdown"].as_f64();
        match (got, want) {
            (Some(g), Some(w)) => {
                assert!((g - w).abs() <= 1e-12 * w, "{robot} × {path}: {g} vs {w}")
            }
            (None, None) => {}
            _ => panic!("{robot} × {path}: slowdown {got:?}, reference {want:?}"),
        }
        let binding = limit_of(&json, wheel, limit).clone();
        // The limit the reference names as binding is the one that sets our slowdown.
        assert_eq!(
            binding["slowdown"], json["slowdown"],
            "{robot} × {path}: {wheel} {limit}"
        );
    }
}

#[test]
fn the_path_run_by_the_slowdown_keeps_the_motor_curve_and_slower_is_too_fast() {
    // The shipped X-drive with DC motors on the figure eight of the README (issue: 2.41).
    let dir = tempfile::tempdir().unwrap();
    let eight = dir.path().join("eight.csv");
    write_eight(&eight);
    let eight = eight.to_str().unwrap();
    let robot = "robots/omni4_dc.yaml";
    let out = omnidrive(root(), &["check", "--robot", robot, eight, "--json"], None);
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let k = json["slowdown"].as_f64().unwrap();
    assert!((k - 2.4133).abs() < 1e-4, "slowdown {k}");
    for (factor, code) in [(1.0 + 1e-9, 0), (1.5, 0), (0.999, 3)] {
        let file = dir.path().join(format!("slow_{factor}.csv"));
        let path = std::fs::read_to_string(eight).unwrap();
        std::fs::write(&file, retimed(&path, k * factor)).unwrap();
        let out = omnidrive(
            root(),
            &["check", "--robot", robot, file.to_str().unwrap()],
            None,
        );
        assert_eq!(
            out.status.code(),
            Some(code),
            "k·{factor}: {}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
}

#[test]
fn emit_groups_come_in_one_order_and_need_what_they_report() {
    let robot = reference("mecanum_x_com.yaml");
    let path = reference("lemniscate.csv");
    let a = run_ok(&[
        "convert",
        "--robot",
        &robot,
        &path,
        "--emit",
        "loads,electrical",
    ]);
    let b = run_ok(&[
        "convert",
        "--robot",
        &robot,
        &path,
        "--emit",
        "electrical",
        "--emit",
        "loads",
    ]);
    assert_eq!(a, b);
    let header = a.lines().next().unwrap();
    assert!(header.starts_with("t,omega_fl,"), "{header}");
    let at = |c: &str| header.split(',').position(|h| h == c).unwrap();
    assert!(at("torque_rr") < at("current_fl") && at("current_rr") < at("voltage_fl"));
    assert!(at("voltage_rr") < at("load_fl") && at("load_rr") < at("traction_fl"));
    // electrical without motors, loads without mass: bad input naming what is missing.
    let dir = tempfile::tempdir().unwrap();
    let massless = dir.path().join("massless.yaml");
    std::fs::write(&massless, robot_with("", "")).unwrap();
    for (robot, emit, needle) in [
        (
            "robots/mecanum.yaml",
            "electrical",
            "no motor on wheel fl, fr, rl, rr",
        ),
        (massless.to_str().unwrap(), "loads", "loads needs `mass`"),
        (
            massless.to_str().unwrap(),
            "electrical",
            "needs `mass` and a `motor`",
        ),
    ] {
        let out = omnidrive(
            root(),
            &[
                "convert",
                "--robot",
                robot,
                "trajectories/s_curve.csv",
                "--emit",
                emit,
            ],
            None,
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(needle), "{stderr}");
        assert!(out.stdout.is_empty());
    }
}

/// A robot file with `motor`/body keys spliced in, for the validation cases.
fn robot_with(top: &str, wheel0: &str) -> String {
    format!(
        "model: general
angle_unit: deg
{top}
wheels:
  - {{name: a, radius: 0.05, position: [0.2, 0], direction: 90{wheel0}}}
  - {{name: b, radius: 0.05, position: [-0.1, 0.17], direction: 210}}
  - {{name: c, radius: 0.05, position: [-0.1, -0.17], direction: 330}}
"
    )
}

#[test]
fn motor_and_load_keys_are_validated_by_name() {
    let neo = "mass: 10\nmotor: {type: neo, gear_ratio: 10}";
    let cases: [(String, &str); 14] = [
        (
            robot_with("mass: 10\nmotor: {type: neo99, gear_ratio: 10}", ""),
            "motor.type: unknown motor 'neo99'",
        ),
        (
            robot_with("mass: 10\nmotor: {type: neo, gear_ratio: 0}", ""),
            "motor.gear_ratio: must be a finite number > 0, got 0",
        ),
        (
            robot_with("mass: 10\nmotor: {type: neo}", ""),
            "motor.gear_ratio: missing",
        ),
        (
            robot_with(
                "mass: 10\nmotor: {type: neo, gear_ratio: 5, efficiency: 1.2}",
                "",
            ),
            "motor.efficiency: must be in (0, 1]",
        ),
        (
            robot_with(
                "mass: 10\nmotor: {type: neo, gear_ratio: 5, efficiency: 0}",
                "",
            ),
            "motor.efficiency",
        ),
        (
            robot_with(
                "mass: 10\nmotor: {type: neo, gear_ratio: 5, count: 1.5}",
                "",
            ),
            "motor.count: must be a positive integer",
        ),
        (
            robot_with("mass: 10\nmotor: {type: neo, gear_ratio: 5, count: 0}", ""),
            "motor.count",
        ),
        (
            robot_with(
                "mass: 10\nmotor: {type: custom, gear_ratio: 5, stall_torque: 1, stall_current: 50, free_current: 1, free_speed: 5000}",
                "",
            ),
            "motor.nominal_voltage: missing",
        ),
        (
            robot_with(
                "mass: 10\nmotor: {type: custom, gear_ratio: 5, stall_torque: 1, stall_current: 50, free_current: 60, free_speed: 5000, nominal_voltage: 12}",
                "",
            ),
            "motor.free_current: must be less than stall_current",
        ),
        (
            robot_with(neo, ", motor: {type: cim, gear_ratio: -1}"),
            "wheels[0] ('a').motor.gear_ratio: must be a finite number > 0, got -1",
        ),
        (
            robot_with("mass: 10\nwheel_friction: -0.5", ""),
            "wheel_friction: must be a number > 0",
        ),
        (
            robot_with("mass: 10\ncom_height: -0.1", ""),
            "com_height: must be ≥ 0",
        ),
        (
            robot_with("wheel_friction: 1", ""),
            "wheel_friction: given without `mass`",
        ),
        (
            robot_with("mass: 10\nbattery: 12", ""),
            "battery: given, but no wheel has a `motor`",
        ),
    ];
    for (text, needle) in cases {
        let err = Robot::from_yaml(&text).unwrap_err().to_string();
        assert!(
            err.contains(needle),
            "expected {needle:?} in {err:?} for\n{text}"
        );
    }
    for key in [
        "motor: {type: neo, gear_ratio: 5}",
        "center_of_mass: [0, 0]",
        "com_height: 0.2",
    ] {
        let err = Robot::from_yaml(&robot_with(key, ""))
            .unwrap_err()
            .to_string();
        assert!(err.contains("given without `mass`"), "{key}: {err}");
    }
    // A preset takes its numbers from the table; giving one is an error, not ignored.
    let err = Robot::from_yaml(&robot_with(
        "mass: 10\nmotor: {type: neo, gear_ratio: 5, stall_torque: 3}",
        "",
    ))
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("motor.stall_torque: only for `type: custom`"),
        "{err}"
    );
    // A wheel's own motor replaces the robot's whole.
    let robot = Robot::from_yaml(&robot_with(
        neo,
        ", motor: {type: cim, gear_ratio: 7, count: 2}",
    ))
    .unwrap();
    let (own, shared) = (
        robot.wheels()[0].motor.as_ref().unwrap(),
        robot.wheels()[1].motor.as_ref().unwrap(),
    );
    assert_eq!(
        (own.kind(), own.gear_ratio(), own.count(), own.efficiency()),
        ("cim", 7.0, 2, 1.0)
    );
    assert_eq!(
        (shared.kind(), shared.gear_ratio(), shared.count()),
        ("neo", 10.0, 1)
    );
}

/// A random `general` robot with a centre of mass and its height.
fn robot_with_com(wheels: &[GenWheel], mass: f64, com: [f64; 2], h: f64) -> Option<Robot> {
    let yaml = general_yaml(wheels, Some((mass, 0.4, 0.0))).replace(
        "wheels:\n",
        &format!(
            "center_of_mass: [{:?}, {:?}]\ncom_height: {h:?}\nwheels:\n",
            com[0], com[1]
        ),
    );
    Robot::from_yaml(&yaml)
        .ok()
        .filter(|r| r.conditioning().condition_number < 1e5)
}

proptest! {
    /// SPEC 9's loads: Σ N_i = M·g and Σ N_i·(p_i − c) = −h·M·Rot(−φ)·a_c, with a_c the
    /// acceleration of the centre of mass computed here from its world position
    /// p + Rot(φ)·c by a central finite difference; and, with that a_c, the power balance
    /// Σ T_i·ω_i = M·a_c·v_c + J_r·φ̈·φ̇ (η = 0, no wheel inertia).
    #[test]
    fn loads_balance_the_weight_and_the_inertial_moment_and_power_balances(
        wheels in wheels_strategy(),
        mass in 1.0..50.0f64,
        com in prop::array::uniform2(-0.1..0.1f64),
        h in 0.0..0.5f64,
        coef in prop::array::uniform3(prop::array::uniform4(-1.5..1.5f64)),
        t in 0.0..5.0f64,
    ) {
        let robot = robot_with_com(&wheels, mass, com, h);
        prop_assume!(robot.is_some(), "unusable or badly conditioned robot");
        let robot = robot.unwrap();
        let pose = |t: f64| -> [f64; 3] {
            let mut q = [0.0; 3];
            for (j, [a, b, c, d]) in coef.iter().copied().enumerate() {
                q[j] = a + b * t + c * (d * t).sin();
            }
            q
        };
        let h_fd = 1e-4;
        let (q0, qp, qm) = (pose(t), pose(t + h_fd), pose(t - h_fd));
        let state = State {
            t,
            pose: q0.into(),
            vel: std::array::from_fn(|j| (qp[j] - qm[j]) / (2.0 * h_fd)).into(),
            acc: std::array::from_fn(|j| (qp[j] - 2.0 * q0[j] + qm[j]) / (h_fd * h_fd)).into(),
        };
        let centre = |q: [f64; 3]| {
            let (s, c) = q[2].sin_cos();
            [q[0] + c * com[0] - s * com[1], q[1] + s * com[0] + c * com[1]]
        };
        let (c0, cp, cm) = (centre(q0), centre(qp), centre(qm));
        let a_c: [f64; 2] = std::array::from_fn(|j| (cp[j] - 2.0 * c0[j] + cm[j]) / (h_fd * h_fd));
        let v_c: [f64; 2] = std::array::from_fn(|j| (cp[j] - cm[j]) / (2.0 * h_fd));
        let d = Dynamics::new(&robot, Convention::Corrected, STANDSTILL).unwrap();
        let n = wheels.len();
        let (mut load, mut traction) = (vec![0.0; n], vec![0.0; n]);
        d.loads_at(q0[2].sin_cos(), &state, &mut load, &mut traction);
        let weight = mass * 9.80665;
        let sum: f64 = load.iter().sum();
        prop_assert!((sum - weight).abs() <= 1e-9 * weight, "Σ N = {sum}, M·g = {weight}");
        let (s, c) = q0[2].sin_cos();
        let a_body = [c * a_c[0] + s * a_c[1], -s * a_c[0] + c * a_c[1]];
        let scale = weight + mass * h * (a_body[0].abs() + a_body[1].abs()) + 1.0;
        for k in 0..2 {
            let moment: f64 = wheels.iter().zip(&load).map(|(w, l)| l * (w.position[k] - com[k])).sum();
            let want = -h * mass * a_body[k];
            // The finite-difference a_c is good to about 1e-6 relative here.
            prop_assert!((moment - want).abs() <= 1e-5 * scale, "moment {k}: {moment} vs {want}");
        }
        let kin = Kinematics::new(&robot, Convention::Corrected);
        let (mut omega, mut torque) = (vec![0.0; n], vec![0.0; n]);
        kin.wheel_speeds(q0[2], state.vel, &mut omega);
        d.torques(&kin, &state, &omega, &mut torque);
        let power: f64 = torque.iter().zip(&omega).map(|(t, o)| t * o).sum();
        let body_inertia = robot.body().as_ref().unwrap().inertia();
        let want = mass * (a_c[0] * v_c[0] + a_c[1] * v_c[1]) + body_inertia * state.acc[2] * state.vel[2];
        let pscale = mass * (a_c[0].abs() + a_c[1].abs() + state.acc[2].abs() + 1.0)
            * (v_c[0].abs() + v_c[1].abs() + state.vel[2].abs() + 1.0);
        prop_assert!((power - want).abs() <= 1e-5 * pscale, "Σ T·ω = {power}, M·a_c·v_c + J·φ̈·φ̇ = {want}");
    }

    /// With the centre of mass at the origin and no height, torques are section 2's exactly.
    #[test]
    fn a_centre_of_mass_at_the_origin_changes_nothing(
        wheels in wheels_strategy(),
        mass in 1.0..50.0f64,
        phi in -PI..PI,
        vel in prop::array::uniform3(-3.0..3.0f64),
        acc in prop::array::uniform3(-5.0..5.0f64),
    ) {
        let plain = Robot::from_yaml(&general_yaml(&wheels, Some((mass, 0.4, 0.0))));
        prop_assume!(plain.is_ok(), "unusable robot");
        let plain = plain.unwrap();
        // robot_with_com also leaves out badly conditioned robots (condition number ≥ 1e5),
        // which `plain` accepts: those say nothing here.
        let offset = robot_with_com(&wheels, mass, [0.0, 0.0], 0.0);
        prop_assume!(offset.is_some(), "badly conditioned robot");
        let offset = offset.unwrap();
        let n = wheels.len();
        let state = State { t: 0.0, pose: [0.0, 0.0, phi].into(), vel: vel.into(), acc: acc.into() };
        let torques = |robot: &Robot| {
            let kin = Kinematics::new(robot, Convention::Corrected);
            let d = Dynamics::new(robot, Convention::Corrected, STANDSTILL).unwrap();
            let (mut omega, mut torque) = (vec![0.0; n], vec![0.0; n]);
            kin.wheel_speeds(phi, vel.into(), &mut omega);
            d.torques(&kin, &state, &omega, &mut torque);
            torque
        };
        prop_assert_eq!(torques(&plain), torques(&offset));
    }
}

proptest! {
    /// Along a path q(s), the affine terms retime uses reproduce the torque, traction and load
    /// of the state (q̇, q̈) = (q'·ṡ, q'·s̈ + q''·ṡ²) computed by the converter's own dynamics,
    /// with rolling resistance and an offset centre of mass.
    #[test]
    fn path_terms_reproduce_the_state_they_describe(
        wheels in prop::collection::vec(inertial_wheel_strategy(), 3..=5),
        mass in 1.0..50.0f64,
        com in prop::array::uniform2(-0.1..0.1f64),
        h in 0.0..0.5f64,
        pose in prop::array::uniform3(-2.0..2.0f64),
        q1 in prop::array::uniform3(-1.0..1.0f64),
        q2 in prop::array::uniform3(-3.0..3.0f64),
        sdot in 0.1..3.0f64,
        sddot in -5.0..5.0f64,
        load_model in any::<bool>(),
    ) {
        let mut yaml = general_yaml(&wheels, Some((mass, 0.4, 0.003)));
        if load_model {
            yaml = yaml.replace(
                "wheels:\n",
                &format!("center_of_mass: [{:?}, {:?}]\ncom_height: {h:?}\nwheels:\n", com[0], com[1]),
            );
        }
        let robot = Robot::from_yaml(&yaml).ok().filter(|r| r.conditioning().condition_number < 1e5);
        prop_assume!(robot.is_some(), "unusable or badly conditioned robot");
        let robot = robot.unwrap();
        let kin = Kinematics::new(&robot, Convention::Corrected);
        let d = Dynamics::new(&robot, Convention::Corrected, STANDSTILL).unwrap();
        let n = wheels.len();
        let u = sdot * sdot;
        let state = State {
            t: 0.0,
            pose: pose.into(),
            vel: q1.map(|v| v * sdot).into(),
            acc: std::array::from_fn(|j| q1[j] * sddot + q2[j] * u).into(),
        };
        let (mut omega, mut torque) = (vec![0.0; n], vec![0.0; n]);
        kin.wheel_speeds(pose[2], state.vel, &mut omega);
        d.torques(&kin, &state, &omega, &mut torque);
        let (mut load, mut traction) = (vec![0.0; n], vec![0.0; n]);
        d.loads_at(pose[2].sin_cos(), &state, &mut load, &mut traction);
        let mut terms = vec![omnidrive::drive::PathTerms::default(); n];
        d.path_terms(&kin, pose, (q1, q2), &mut terms);
        for i in 0..n {
            let p = terms[i];
            let sign = if d.rolls(i, omega[i]) { omega[i].signum() } else { 0.0 };
            let r = d.rolling_terms(i, sign, p.load);
            let t = p.torque[0] * sddot + p.torque[1] * u + r[0] + r[1] * sddot + r[2] * u;
            let g = p.traction[0] * sddot + p.traction[1] * u;
            let nl = p.load[0] + p.load[1] * sddot + p.load[2] * u;
            let scale = 1.0 + torque[i].abs() + traction[i].abs() + load[i].abs();
            prop_assert!((p.speed * sdot - omega[i]).abs() <= 1e-9 * (1.0 + omega[i].abs()), "speed {i}");
            prop_assert!((t - torque[i]).abs() <= 1e-9 * scale, "torque {i}: {t} vs {}", torque[i]);
            prop_assert!((g - traction[i]).abs() <= 1e-9 * scale, "traction {i}: {g} vs {}", traction[i]);
            prop_assert!((nl - load[i]).abs() <= 1e-9 * scale, "load {i}: {nl} vs {}", load[i]);
        }
    }
}

#[test]
fn check_without_a_path_shows_the_motors_at_the_wheel() {
    let out = omnidrive(
        root(),
        &["check", "--robot", "robots/mecanum_frc.yaml"],
        None,
    );
    let report = String::from_utf8(out.stdout).unwrap();
    // NEO through 10.71:1 at 90 %: free speed 5676 rpm/10.71 = 55.4985 rad/s, stall torque
    // 2.6·10.71·0.9 = 25.0614 N·m, at 40 A k_t·(40 − 1.8)·10.71·0.9/0.0762 = 121.74 N.
    let row = report
        .lines()
        .find(|l| l.starts_with("fl     neo"))
        .expect("a motor row");
    for want in ["10.71", "55.4985", "25.0614", "121.74"] {
        assert!(row.contains(want), "{want} in {row}");
    }
    assert!(
        report.contains("normal loads: centre of mass at (-0.04, 0.02) m, 0.25 m above the floor")
    );
}

/// A pose CSV of `path` sampled at `n` points over `duration` seconds.
fn smooth_csv(coef: &[[f64; 4]; 3], n: usize, duration: f64, k: f64) -> String {
    let mut s = String::from("t,x,y,phi\n");
    for j in 0..n {
        let t = duration * j as f64 / (n - 1) as f64;
        let q: Vec<f64> = coef
            .iter()
            .map(|[a, b, c, d]| a + b * t + c * (d * t).sin())
            .collect();
        s += &format!("{:?},{:?},{:?},{:?}\n", k * t, q[0], q[1], q[2]);
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, max_global_rejects: 100_000, ..ProptestConfig::default() })]

    /// On random robots with motors, friction and an offset centre of mass, and random paths:
    /// the path run k·(1 + 1e-4) slower keeps every limit, k·(1 − 1e-3) breaks one, and the
    /// traction scales as 1/k²; loads are M·g/N each when neither load key is given.
    #[test]
    fn the_slowdown_is_the_boundary_on_random_robots_and_paths(
        wheels in prop::collection::vec(wheel_strategy(), 3..=5),
        mass in 5.0..40.0f64,
        gear in 4.0..20.0f64,
        mu in 0.3..1.2f64,
        com in prop::array::uniform2(-0.05..0.05f64),
        h in 0.0..0.4f64,
        coef in prop::array::uniform3(prop::array::uniform4(-1.0..1.0f64)),
    ) {
        let base = general_yaml(&wheels, Some((mass, 0.4, 0.002)));
        let yaml = base.replace(
            "wheels:\n",
            &format!(
                "motor: {{type: neo, gear_ratio: {gear:?}, efficiency: 0.9, current_limit: 40}}\nwheel_friction: {mu:?}\ncenter_of_mass: [{:?}, {:?}]\ncom_height: {h:?}\nwheels:\n",
                com[0], com[1]
            ),
        );
        let robot = Robot::from_yaml(&yaml).ok().filter(|r| r.conditioning().condition_number < 1e4);
        prop_assume!(robot.is_some(), "unusable or badly conditioned robot");
        let robot = robot.unwrap();
        let check = |text: &str| {
            let c = omnidrive::Converter::new(&robot, omnidrive::Options::default()).unwrap();
            omnidrive::check::check_limits(&robot, &c, text.as_bytes()).unwrap()
        };
        let report = check(&smooth_csv(&coef, 200, 2.0, 1.0));
        let k = report.slowdown;
        prop_assume!(k.is_some_and(|k| k > 1.001 && k < 1e3), "no finite slowdown above 1");
        let k = k.unwrap();
        prop_assert!(check(&smooth_csv(&coef, 200, 2.0, k * (1.0 + 1e-4))).within_limits, "k·(1 + 1e-4) = {}", k * (1.0 + 1e-4));
        prop_assert!(!check(&smooth_csv(&coef, 200, 2.0, k * (1.0 - 1e-3))).within_limits, "k·(1 − 1e-3) = {}", k * (1.0 - 1e-3));
        // Traction scales as 1/k²: compare the traction columns of the two timings.
        let emit = |text: &str| {
            let options = omnidrive::Options {
                emit: omnidrive::convert::Emit { loads: true, ..Default::default() },
                ..omnidrive::Options::default()
            };
            let mut out = Vec::new();
            omnidrive::Converter::new(&robot, options).unwrap().run(text.as_bytes(), &mut out).unwrap();
            parse_csv(&String::from_utf8(out).unwrap())
        };
        let (header, fast) = emit(&smooth_csv(&coef, 200, 2.0, 1.0));
        let (_, slow) = emit(&smooth_csv(&coef, 200, 2.0, k));
        for (j, name) in header.iter().enumerate().filter(|(_, n)| n.starts_with("traction_")) {
            // Column-scaled: a wheel's traction is a small difference of large shares when
            // the force it carries is not its own, so its rounding is relative to the column.
            let scale = fast.iter().map(|r| r[j].abs()).fold(1.0, f64::max);
            for (a, b) in fast.iter().zip(&slow) {
                prop_assert!(
                    (a[j] / (k * k) - b[j]).abs() <= 1e-8 * scale,
                    "{name}: k {k}, fast {} slow {} t {}", a[j], b[j], a[0]
                );
            }
        }
        // Without center_of_mass and com_height every wheel carries M·g/N.
        let plain = Robot::from_yaml(&base).unwrap();
        let d = Dynamics::new(&plain, Convention::Corrected, STANDSTILL).unwrap();
        let n = wheels.len();
        let (mut load, mut traction) = (vec![0.0; n], vec![0.0; n]);
        let state = State { t: 0.0, pose: [0.0, 0.0, 0.3].into(), vel: [1.0, 0.5, 0.2].into(), acc: [2.0, -1.0, 3.0].into() };
        d.loads_at(state.pose[2].sin_cos(), &state, &mut load, &mut traction);
        for l in load {
            prop_assert!((l - mass * 9.80665 / n as f64).abs() <= 1e-12 * mass * 10.0);
        }
    }
}

/// The slowdown a voltage limit needs grows as the gear ratio, however large (issue 20,
/// finding 3: from 1e154 the discriminant overflowed and `check` said "slowdown: 1" beside
/// "a limit is exceeded"; the coefficients are now scaled first).
#[test]
fn slowdown_is_right_for_extreme_gear_ratios() {
    let dir = tempfile::tempdir().unwrap();
    let path = root().join("trajectories/s_curve.csv");
    let per_ratio = |g: f64| {
        let robot = dir.path().join(format!("g{g:e}.yaml"));
        std::fs::write(
            &robot,
            robot_with(
                &format!("mass: 10\nmotor: {{type: neo, gear_ratio: {g:e}}}"),
                "",
            ),
        )
        .unwrap();
        let out = omnidrive(
            root(),
            &[
                "check",
                "--robot",
                robot.to_str().unwrap(),
                path.to_str().unwrap(),
                "--json",
            ],
            None,
        );
        assert_eq!(out.status.code(), Some(3), "gear ratio {g:e}");
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(json["within_limits"], false);
        json["slowdown"].as_f64().unwrap() / g
    };
    let want = per_ratio(1e10);
    for g in [1e150, 1e154, 1e160, 1e200, 1e300] {
        let got = per_ratio(g);
        assert!(
            (got - want).abs() <= 1e-12 * want,
            "gear ratio {g:e}: k/G {got} against {want}"
        );
    }
}

/// `check`'s report on a path text, in process.
fn check_text(robot: &Robot, text: &str) -> omnidrive::check::LimitReport {
    let c = omnidrive::Converter::new(robot, omnidrive::Options::default()).unwrap();
    omnidrive::check::check_limits(robot, &c, text.as_bytes()).unwrap()
}

/// The least k ≥ 1 found by brute force: `check` on the path run k times slower, for k on a
/// geometric grid from 1 to 1000 (steps of 2 %), then bisection between the last k that
/// breaks a limit and the next; `None` when k = 1000 still does.
fn brute_force_slowdown(robot: &Robot, path: &str) -> Option<f64> {
    let within = |k: f64| check_text(robot, &retimed(path, k)).within_limits;
    let grid: Vec<f64> = (0..=349).map(|j| 1.02f64.powi(j)).collect();
    let Some(last) = grid.iter().rposition(|&k| !within(k)) else {
        return Some(1.0);
    };
    if last + 1 == grid.len() {
        return None;
    }
    let (mut bad, mut good) = (grid[last], grid[last + 1]);
    while good - bad > 1e-12 * good {
        let mid = 0.5 * (bad + good);
        if within(mid) { good = mid } else { bad = mid }
    }
    Some(good)
}

/// A generated `gen line` path of `length` m in `duration` s.
fn line(length: f64, duration: f64) -> String {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("line.csv");
    let out = omnidrive(
        root(),
        &[
            "gen",
            "line",
            "--length",
            &length.to_string(),
            "--duration",
            &duration.to_string(),
            "-o",
            file.to_str().unwrap(),
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    std::fs::read_to_string(file).unwrap()
}

/// The slowdown the limit `binding` of wheel `wheel` sets is the report's and a brute-force
/// search's (to 1e-9).
fn assert_brute_force(robot: &Robot, path: &str, wheel: &str, binding: &str) -> f64 {
    let report = check_text(robot, path);
    let k = report.slowdown.unwrap();
    let want = brute_force_slowdown(robot, path).unwrap();
    assert!(
        (k - want).abs() <= 1e-9 * want,
        "slowdown {k}, brute force {want}"
    );
    let w = report.wheels.iter().find(|w| w.name == wheel).unwrap();
    let limit = w.limits.iter().find(|l| l.limit.name() == binding).unwrap();
    // (to rounding: a symmetric wheel may set it a few ulps higher)
    let own = limit.slowdown.unwrap();
    assert!(
        (own - k).abs() <= 1e-12 * k,
        "{wheel} {binding} sets the slowdown: {own} of {k}"
    );
    k
}

/// Two more cases for the brute-force reference above (issue 20): a slowdown set by a wheel
/// lifting (no traction or motor limit, an offset centre of mass 0.4 m up), and one set by the
/// motor current where the torque of the binding wheel reverses (braking at k = 1, driving
/// through the gearbox against rolling resistance at the slowdown) inside the range searched.
#[test]
fn slowdown_matches_a_brute_force_search_when_lift_or_a_reversing_current_binds() {
    let wheels = "wheels:
  - {name: a, radius: 0.05, position: [0.2, 0.2], direction: 135}
  - {name: b, radius: 0.05, position: [-0.2, 0.2], direction: 225}
  - {name: c, radius: 0.05, position: [-0.2, -0.2], direction: 315}
  - {name: d, radius: 0.05, position: [0.2, -0.2], direction: 45}
";
    let path = line(2.0, 1.0);
    let lifting = Robot::from_yaml(&format!(
        "model: general\nangle_unit: deg\nmass: 40\ncenter_of_mass: [0.05, 0.02]\ncom_height: 0.4\n{wheels}"
    ))
    .unwrap();
    let k = assert_brute_force(&lifting, &path, "c", "lift");
    assert!(k > 1.2, "{k}");

    let motors = Robot::from_yaml(&format!(
        "model: general\nangle_unit: deg\nmass: 40\nrolling_resistance: 0.01\nmotor: {{type: neo, gear_ratio: 10, efficiency: 0.7, current_limit: 10}}\n{wheels}"
    ))
    .unwrap();
    let k = assert_brute_force(&motors, &path, "a", "current");
    assert!(k > 2.0, "{k}");
    // Wheel a brakes somewhere at k = 1 and drives at the same point at the slowdown.
    let columns = |text: &str| {
        let mut out = Vec::new();
        omnidrive::Converter::new(&motors, omnidrive::Options::default())
            .unwrap()
            .run(text.as_bytes(), &mut out)
            .unwrap();
        parse_csv(&String::from_utf8(out).unwrap())
    };
    let (header, fast) = columns(&path);
    let (_, slow) = columns(&retimed(&path, k));
    let (w, t) = (
        header.iter().position(|h| h == "omega_a").unwrap(),
        header.iter().position(|h| h == "torque_a").unwrap(),
    );
    assert!(
        fast.iter()
            .zip(&slow)
            .any(|(f, s)| f[w] * f[t] < 0.0 && s[w] * s[t] > 0.0),
        "no torque reversal inside the range searched"
    );
}
