//! `omnidrive retime` (SPEC 11): closed forms, an independent solver written here, and
//! properties (tighter limits are never faster, retiming is idempotent, the result passes
//! `check`).

mod common;

use common::*;
use nalgebra::{DMatrix, Vector3};
use omnidrive::check::check_limits;
use omnidrive::drive::limits::Limit;
use omnidrive::retime::{RetimeOptions, RetimeSummary, retime};
use omnidrive::{Converter, Options, Robot};
use proptest::prelude::*;

/// A kiwi of omni wheels in the `general` dialect: contact points at radius `r_big`, rolling
/// tangentially; no rolling resistance, no wheel inertia.
fn kiwi(limits: &str, mass: f64) -> (String, Vec<([f64; 2], f64)>) {
    let r_big: f64 = 0.2;
    let wheels: Vec<([f64; 2], f64)> = [90.0f64, 210.0, 330.0]
        .iter()
        .map(|deg| {
            let a = deg.to_radians();
            (
                [r_big * a.cos(), r_big * a.sin()],
                a + std::f64::consts::FRAC_PI_2,
            )
        })
        .collect();
    let mut yaml = format!("model: general\nmass: {mass}\ninertia: 0.2\nwheels:\n");
    for (p, beta) in &wheels {
        yaml += &format!(
            "  - {{radius: 0.05, position: [{:?}, {:?}], direction: {beta:?}{limits}}}\n",
            p[0], p[1]
        );
    }
    (yaml, wheels)
}

fn path_csv(poses: &[[f64; 3]]) -> String {
    let mut s = String::from("t,x,y,phi\n");
    for (k, p) in poses.iter().enumerate() {
        s += &format!("{},{:?},{:?},{:?}\n", k as f64 * 0.01, p[0], p[1], p[2]);
    }
    s
}

fn run(robot: &Robot, path: &str, margin: f64) -> (RetimeSummary, String) {
    let mut out = Vec::new();
    let options = RetimeOptions {
        margin,
        ..RetimeOptions::default()
    };
    let summary = retime(robot, path.as_bytes(), &mut out, options).unwrap();
    (summary, String::from_utf8(out).unwrap())
}

fn passes_check(robot: &Robot, text: &str) -> bool {
    let converter = Converter::new(robot, Options::default()).unwrap();
    check_limits(robot, &converter, text.as_bytes())
        .unwrap()
        .within_limits
}

/// Per unit of path acceleration along the unit vector `dir` (heading fixed at 0): each
/// wheel's speed per unit path speed and torque per unit path acceleration, from the geometry
/// (A's columns: roller-axis force and its moment; f = A⁺·F, T = r·f).
fn line_terms(wheels: &[([f64; 2], f64)], mass: f64, dir: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
    let a = DMatrix::from_fn(3, wheels.len(), |i, j| {
        let (p, beta) = wheels[j];
        let l = [beta.cos(), beta.sin()];
        [l[0], l[1], p[0] * l[1] - p[1] * l[0]][i]
    });
    let f = a.pseudo_inverse(1e-300).unwrap() * Vector3::new(mass * dir[0], mass * dir[1], 0.0);
    let speed = wheels
        .iter()
        .map(|(_, beta)| (beta.cos() * dir[0] + beta.sin() * dir[1]) / 0.05)
        .collect();
    (speed, f.iter().map(|f| 0.05 * f).collect())
}

/// The kiwi with box limits (max_speed 20 rad/s, max_torque 0.3 N·m, 10 kg) and, for a
/// straight line along +x, its wheels' speed and torque per unit motion and the trapezoid's
/// closed-form cruise speed v and acceleration a.
struct BoxedLine {
    yaml: String,
    max_torque: f64,
    mass: f64,
    speed: Vec<f64>,
    torque: Vec<f64>,
    v: f64,
    a: f64,
}

fn boxed_line() -> BoxedLine {
    let (max_speed, max_torque, mass) = (20.0, 0.3, 10.0);
    let (yaml, wheels) = kiwi(
        &format!(", max_speed: {max_speed}, max_torque: {max_torque}"),
        mass,
    );
    let (speed, torque) = line_terms(&wheels, mass, [1.0, 0.0]);
    let v = max_speed / speed.iter().map(|s| s.abs()).fold(0.0, f64::max);
    let a = max_torque / torque.iter().map(|t| t.abs()).fold(0.0, f64::max);
    BoxedLine {
        yaml,
        max_torque,
        mass,
        speed,
        torque,
        v,
        a,
    }
}

#[test]
fn a_straight_line_takes_the_trapezoid_time() {
    let BoxedLine { yaml, v, a, .. } = boxed_line();
    let robot = Robot::from_yaml(&yaml).unwrap();
    let length = 3.0;
    assert!(length > v * v / a, "the line is long enough to cruise");
    let want = length / v + v / a;
    let poses: Vec<[f64; 3]> = (0..=3000)
        .map(|k| [k as f64 * length / 3000.0, 0.0, 0.0])
        .collect();
    let (summary, text) = run(&robot, &path_csv(&poses), 0.0);
    assert!(
        (summary.duration - want).abs() <= 1e-3 * want,
        "{} s vs the trapezoid's {want} s",
        summary.duration
    );
    assert!(passes_check(&robot, &text));
}

/// With speeds at its ends the wheels' trapezoid still is the closed form, the rows written
/// pass `check` (whose one-sided stencils read the moving ends), and a planner's velocity
/// below the wheels' cruise speed takes over.
#[test]
fn a_line_with_speeds_at_its_ends_takes_the_trapezoid_time_and_passes_check() {
    let BoxedLine { yaml, v, a, .. } = boxed_line();
    let robot = Robot::from_yaml(&yaml).unwrap();
    let length = 3.0;
    let poses: Vec<[f64; 3]> = (0..=3000)
        .map(|k| [k as f64 * length / 3000.0, 0.0, 0.0])
        .collect();
    let trapezoid = |v: f64, (v0, v1): (f64, f64)| {
        let (up, down) = ((v * v - v0 * v0) / (2.0 * a), (v * v - v1 * v1) / (2.0 * a));
        assert!(up + down < length, "cruises");
        (v - v0) / a + (length - up - down) / v + (v - v1) / a
    };
    for (ends, planner_v) in [
        ((0.3 * v, 0.6 * v), None),
        ((0.5 * v, 0.2 * v), Some(0.8 * v)),
    ] {
        let mut out = Vec::new();
        let options = RetimeOptions {
            margin: 0.0,
            start_speed: ends.0,
            end_speed: ends.1,
            planner: omnidrive::retime::PlannerLimits {
                max_velocity: planner_v,
                ..Default::default()
            },
            ..RetimeOptions::default()
        };
        let summary = retime(&robot, path_csv(&poses).as_bytes(), &mut out, options).unwrap();
        let want = trapezoid(planner_v.unwrap_or(v), ends);
        let error = (summary.duration - want).abs() / want;
        eprintln!(
            "{ends:?}, {planner_v:?}: {} s vs {want} s ({error:e})",
            summary.duration
        );
        assert!(
            error <= 1e-3,
            "{} s vs the trapezoid's {want} s",
            summary.duration
        );
        assert!(passes_check(&robot, &String::from_utf8(out).unwrap()));
    }
}

#[test]
fn a_spin_in_place_takes_the_trapezoid_time() {
    let (max_speed, max_torque, mass) = (20.0, 0.3, 10.0);
    let (yaml, _) = kiwi(
        &format!(", max_speed: {max_speed}, max_torque: {max_torque}"),
        mass,
    );
    let robot = Robot::from_yaml(&yaml).unwrap();
    // Spinning: every wheel rolls R/r·φ̇ and shares the moment J·φ̈ equally: T = r·J·φ̈/(3R).
    let (r_big, r, j) = (0.2, 0.05, 0.2);
    let rate = max_speed * r / r_big;
    let accel = max_torque * 3.0 * r_big / (r * j);
    let turn = 2.0 * std::f64::consts::PI;
    let want = turn / rate + rate / accel;
    let poses: Vec<[f64; 3]> = (0..=3000)
        .map(|k| [0.0, 0.0, k as f64 * turn / 3000.0])
        .collect();
    let (summary, text) = run(&robot, &path_csv(&poses), 0.0);
    assert!(
        (summary.duration - want).abs() <= 1e-3 * want,
        "{} s vs {want} s",
        summary.duration
    );
    assert!(passes_check(&robot, &text));
}

/// Per point: wheel speeds per unit ṡ, and torque = (per s̈, per ṡ²) per wheel.
type PointTerms = (Vec<f64>, Vec<(f64, f64)>);

/// The numerical-integration method (Bobrow; Shin & McKay), written here independently of the
/// product's reachability passes: on a fine grid in s, the maximum velocity curve from the
/// speed limits, a forward sweep at the largest and a backward sweep at the smallest path
/// acceleration the torque limits allow, ṡ the least of the three, t = ∫ ds/ṡ.
fn independent_duration(
    wheels: &[([f64; 2], f64)],
    mass: f64,
    (max_speed, max_torque): (f64, f64),
    curve: &dyn Fn(f64) -> [f64; 2],
) -> f64 {
    let fine = 8_000;
    let pts: Vec<[f64; 2]> = (0..=fine).map(|k| curve(k as f64 / fine as f64)).collect();
    let mut s = vec![0.0];
    for k in 1..=fine {
        let d = ((pts[k][0] - pts[k - 1][0]).powi(2) + (pts[k][1] - pts[k - 1][1]).powi(2)).sqrt();
        s.push(s[k - 1] + d);
    }
    let n = fine + 1;
    let deriv = |k: usize| -> ([f64; 2], [f64; 2]) {
        let c = k.clamp(1, n - 2);
        let (h1, h2) = (s[c] - s[c - 1], s[c + 1] - s[c]);
        let (a, b, d) = (pts[c - 1], pts[c], pts[c + 1]);
        let d1 = std::array::from_fn(|j| (d[j] - a[j]) / (h1 + h2));
        let d2 =
            std::array::from_fn(|j| 2.0 * ((d[j] - b[j]) / h2 - (b[j] - a[j]) / h1) / (h1 + h2));
        (d1, d2)
    };
    // For each point: speed per unit ṡ, and torque = ta·s̈ + tb·ṡ² per wheel.
    let terms: Vec<PointTerms> = (0..n)
        .map(|k| {
            let (q1, q2) = deriv(k);
            let (sp, ta) = line_terms(wheels, mass, q1);
            let (_, tb) = line_terms(wheels, mass, q2);
            (sp, ta.into_iter().zip(tb).collect())
        })
        .collect();
    let accel_range = |k: usize, u: f64| -> (f64, f64) {
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for &(ta, tb) in &terms[k].1 {
            let (a1, a2) = ((-max_torque - tb * u) / ta, (max_torque - tb * u) / ta);
            lo = lo.max(a1.min(a2));
            hi = hi.min(a1.max(a2));
        }
        (lo, hi)
    };
    // The maximum velocity curve: the speed limits, and the largest u at which some path
    // acceleration still keeps every torque limit (found by bisection).
    let mvc: Vec<f64> = (0..n)
        .map(|k| {
            let speed =
                (max_speed / terms[k].0.iter().map(|w| w.abs()).fold(0.0, f64::max)).powi(2);
            let feasible = |u: f64| {
                let (lo, hi) = accel_range(k, u);
                lo <= hi
            };
            if feasible(speed) {
                return speed;
            }
            let (mut good, mut bad) = (0.0, speed);
            for _ in 0..100 {
                let mid = 0.5 * (good + bad);
                if feasible(mid) { good = mid } else { bad = mid }
            }
            good
        })
        .collect();
    let mut fwd = vec![0.0f64; n];
    for k in 0..n - 1 {
        let u = fwd[k].min(mvc[k]);
        let (_, hi) = accel_range(k, u);
        fwd[k + 1] = (u + 2.0 * hi * (s[k + 1] - s[k])).clamp(0.0, mvc[k + 1]);
    }
    let mut bwd = vec![0.0f64; n];
    for k in (1..n).rev() {
        let u = bwd[k].min(mvc[k]);
        let (lo, _) = accel_range(k, u);
        bwd[k - 1] = (u - 2.0 * lo * (s[k] - s[k - 1])).clamp(0.0, mvc[k - 1]);
    }
    let u: Vec<f64> = (0..n).map(|k| fwd[k].min(bwd[k]).min(mvc[k])).collect();
    (0..n - 1)
        .map(|k| 2.0 * (s[k + 1] - s[k]) / (u[k].sqrt() + u[k + 1].sqrt()))
        .sum()
}

/// The product's duration and the independent solver's on the quadratic Bézier curve
/// through (0, 0), `c1`, `c2` with heading fixed, and whether the product's result passes
/// check; `None` for a path too short to matter or one that turns back (the independent
/// solver does not stop at cusps; the product does).
fn against_independent(c1: [f64; 2], c2: [f64; 2], max_torque: f64) -> Option<(f64, f64, bool)> {
    let (max_speed, mass) = (25.0, 12.0);
    let (yaml, wheels) = kiwi(
        &format!(", max_speed: {max_speed}, max_torque: {max_torque}"),
        mass,
    );
    let robot = Robot::from_yaml(&yaml).unwrap();
    let curve = |t: f64| -> [f64; 2] {
        let m = 1.0 - t;
        std::array::from_fn(|j| 2.0 * m * t * c1[j] + t * t * c2[j])
    };
    let length = (0..100)
        .map(|k| {
            let (a, b) = (curve(k as f64 / 100.0), curve((k + 1) as f64 / 100.0));
            ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt()
        })
        .sum::<f64>();
    let forward = (1..400).all(|k| {
        let (a, b, c) = (
            curve((k - 1) as f64 / 400.0),
            curve(k as f64 / 400.0),
            curve((k + 1) as f64 / 400.0),
        );
        (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1]) > 0.0
    });
    if length <= 0.3 || !forward {
        return None;
    }
    let poses: Vec<[f64; 3]> = (0..=400)
        .map(|k| {
            let p = curve(k as f64 / 400.0);
            [p[0], p[1], 0.0]
        })
        .collect();
    let (summary, text) = run(&robot, &path_csv(&poses), 0.0);
    let want = independent_duration(&wheels, mass, (max_speed, max_torque), &curve);
    Some((summary.duration, want, passes_check(&robot, &text)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// Random quadratic Bézier curves, heading fixed: the product's duration agrees with the
    /// independent solver within the grid error of its 400 points, and its result passes check.
    #[test]
    fn duration_agrees_with_the_independent_solver_and_passes_check(
        c1 in prop::array::uniform2(-1.5..1.5f64),
        c2 in prop::array::uniform2(-1.5..1.5f64),
        max_torque in 0.2..0.8f64,
    ) {
        let run = against_independent(c1, c2, max_torque);
        prop_assume!(run.is_some(), "a path too short to matter, or one that turns back");
        let (duration, want, passes) = run.unwrap();
        prop_assert!((duration - want).abs() <= 0.015 * want, "retime {duration} s, independent {want} s");
        prop_assert!(passes);
    }
}

/// A corner the robot must nearly stop at (0.006 m/s): on a grid uniform in s the limits there
/// change too fast between points and the timing was 2.8 % slower than the independent
/// solver's (5.148 s against 5.007 s, found by the property test above); the grid is finer
/// where the path turns fast.
#[test]
fn a_sharp_corner_is_timed_on_a_finer_grid() {
    let (duration, want, passes) =
        against_independent([-0.6417, 0.5603], [1.2470, -1.0368], 0.2).expect("a forward path");
    assert!(
        (duration - want).abs() <= 0.002 * want,
        "retime {duration} s, independent {want} s"
    );
    assert!(passes);
}

/// A corner nearly stopped at, where the torque limits of the point after a grid point change
/// with its speed² far faster than an acceleration can follow (2·Δs·|∂a/∂u| ≫ 1): the fixed
/// point of the accelerations that keep both ends of an interval was missed (its steps swung
/// wider), the interval at a speed the backward pass had found controllable came out empty,
/// and retime refused the path ("no timing keeps the limits" at sample 112, found by the
/// property test above, though stopping there keeps every limit); now 5.233 s against the
/// independent solver's 5.229 s.
#[test]
fn a_corner_whose_limits_change_faster_than_the_step_is_timed() {
    let (duration, want, passes) = against_independent(
        [-0.7207034817341937, 0.6851800606238186],
        [1.1845146279769547, -1.0596035248356408],
        0.2,
    )
    .expect("a forward path");
    assert!(
        (duration - want).abs() <= 0.002 * want,
        "retime {duration} s, independent {want} s"
    );
    assert!(passes);
}

#[test]
fn tighter_limits_are_never_faster_and_retiming_twice_keeps_the_duration() {
    // A figure eight timed from rest to rest (quintic time scaling), so that the uniform
    // slowdown of its own timing is a fair comparison.
    let eight: Vec<[f64; 3]> = (0..=400)
        .map(|k| {
            let tau = k as f64 / 400.0;
            let q = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
            let s = std::f64::consts::TAU * q;
            [1.5 * s.sin(), 0.75 * (2.0 * s).sin(), 0.3 * s]
        })
        .collect();
    let path = path_csv(&eight);
    let mut last = 0.0;
    for max_torque in [0.9, 0.7, 0.5, 0.3] {
        let (yaml, _) = kiwi(&format!(", max_speed: 30, max_torque: {max_torque}"), 10.0);
        let robot = Robot::from_yaml(&yaml).unwrap();
        let (summary, text) = run(&robot, &path, 0.005);
        assert!(
            summary.duration >= last,
            "{max_torque}: {} < {last}",
            summary.duration
        );
        last = summary.duration;
        let (again, _) = run(&robot, &text, 0.005);
        assert!(
            (again.duration - summary.duration).abs() < 0.005 * summary.duration,
            "retimed twice: {} vs {}",
            again.duration,
            summary.duration
        );
        assert!(
            summary.uniform.unwrap() >= summary.duration,
            "never slower than the uniform slowdown"
        );
    }
}

#[test]
fn retime_without_limits_or_with_a_limit_broken_at_rest_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let (free, _) = kiwi("", 10.0);
    let broken = "model: general\nmass: 10\nrolling_resistance: 0.5\nwheels:\n  - {radius: 0.05, position: [0.2, 0], direction: 1.5707963, max_torque: 0.1}\n  - {radius: 0.05, position: [-0.1, 0.17], direction: 3.665, max_torque: 0.1}\n  - {radius: 0.05, position: [-0.1, -0.17], direction: 5.76, max_torque: 0.1}\n";
    std::fs::write(dir.path().join("free.yaml"), free).unwrap();
    std::fs::write(dir.path().join("broken.yaml"), broken).unwrap();
    let line: Vec<[f64; 3]> = (0..=50).map(|k| [k as f64 * 0.02, 0.0, 0.0]).collect();
    std::fs::write(dir.path().join("line.csv"), path_csv(&line)).unwrap();
    for (robot, needle) in [
        ("free.yaml", "nothing bounds the speed"),
        ("broken.yaml", "broken even at rest"),
    ] {
        let out = omnidrive(
            dir.path(),
            &["retime", "--robot", robot, "line.csv", "-o", "out.csv"],
            None,
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(needle), "{stderr}");
        assert!(!dir.path().join("out.csv").exists());
    }
}

#[test]
fn retime_pipes_into_convert_and_check_and_resamples_at_a_rate() {
    let dir = tempfile::tempdir().unwrap();
    let eight = dir.path().join("eight.csv");
    let eight = eight.to_str().unwrap();
    let ok = |args: &[&str], stdin: Option<&[u8]>| {
        let out = omnidrive(root(), args, stdin);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out
    };
    write_eight(std::path::Path::new(eight));
    for robot in ["robots/omni4.yaml", "robots/omni4_dc.yaml"] {
        for rate in [None, Some("100")] {
            let mut args = vec!["retime", "--robot", robot, eight];
            if let Some(r) = rate {
                args.extend(["--rate", r]);
            }
            let out = ok(&args, None);
            let summary = String::from_utf8_lossy(&out.stderr);
            assert!(
                summary.contains("retime: ") && summary.contains("uniform slowdown"),
                "{summary}"
            );
            let (header, rows) = parse_csv(&String::from_utf8(out.stdout.clone()).unwrap());
            assert_eq!(header, ["t", "x", "y", "phi"]);
            if rate.is_some() {
                for w in rows.windows(2).take(rows.len() - 2) {
                    assert!((w[1][0] - w[0][0] - 0.01).abs() < 1e-9);
                }
            } else {
                assert_eq!(rows.len(), 401);
            }
            ok(&["check", "--robot", robot, "-"], Some(&out.stdout));
            ok(&["convert", "--robot", robot, "-"], Some(&out.stdout));
        }
    }
}

/// Runs `retime` in `dir`, returns (status, stdout, stderr).
fn retime_in(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String, String) {
    let mut full = vec!["retime"];
    full.extend_from_slice(args);
    let out = omnidrive(dir, &full, None);
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn check_in(dir: &std::path::Path, robot: &str, text: &str) -> Option<i32> {
    omnidrive(
        dir,
        &["check", "--robot", robot, "-"],
        Some(text.as_bytes()),
    )
    .status
    .code()
}

#[test]
fn rates_that_ask_too_much_or_too_little_are_refused_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("three.csv"),
        "t,x,y,phi\n0,0,0,0\n1,0.5,0,0\n2,1,0,0\n",
    )
    .unwrap();
    let robot = root().join("robots/omni4.yaml");
    let robot = robot.to_str().unwrap();
    for (rate, needle) in [
        ("1e9", "rows over"),
        ("1e308", "rows over"),
        ("0.5", "at least 3"),
    ] {
        let (code, out, err) =
            retime_in(dir.path(), &["--robot", robot, "three.csv", "--rate", rate]);
        assert_eq!(code, Some(2), "{rate}: {err}");
        assert!(err.contains(needle) && out.is_empty(), "{rate}: {err}");
    }
    // A spin sampled once a second would turn more than π between rows: refused, not unwrapped.
    let spin: String = std::iter::once("t,x,y,phi\n".to_string())
        .chain((0..=200).map(|i| format!("{i},0,0,{}\n", i as f64 * 0.1)))
        .collect();
    std::fs::write(dir.path().join("spin.csv"), spin).unwrap();
    let (code, _, err) = retime_in(dir.path(), &["--robot", robot, "spin.csv", "--rate", "1"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("more than π"), "{err}");
}

#[test]
fn an_endless_line_is_refused_at_the_line_limit() {
    if !std::path::Path::new("/dev/zero").exists() {
        return;
    }
    let robot = root().join("robots/omni4.yaml");
    let (code, _, err) = retime_in(root(), &["--robot", robot.to_str().unwrap(), "/dev/zero"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("longer than 1 MiB"), "{err}");
}

#[test]
fn reversals_two_poses_and_jitter_are_timed_and_pass_check() {
    let dir = tempfile::tempdir().unwrap();
    let robot = root().join("robots/omni4.yaml");
    let robot = robot.to_str().unwrap();
    let mut jitter = String::from("t,x,y,phi\n");
    let mut seed = 12345u64;
    let mut noise = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.04
    };
    for i in 0..=200 {
        jitter += &format!(
            "{i},{},{},{}\n",
            i as f64 / 100.0 + noise(),
            noise(),
            noise()
        );
    }
    for (name, text) in [
        (
            "there_and_back",
            "t,x,y,phi\n0,0,0,0\n1,1,0,0\n2,0,0,0\n".to_string(),
        ),
        (
            "two_poses",
            "t,x,y,phi\n0,0,0,0\n1,0,0,0\n2,1,0,0\n".to_string(),
        ),
        (
            "zigzag",
            "t,x,y,phi\n0,0,0,0\n1,0.05,0,0\n2,0.1,0,0\n3,0.05,0,0\n4,0,0,0\n5,0.05,0,0\n"
                .to_string(),
        ),
        ("jitter", jitter),
    ] {
        std::fs::write(dir.path().join(format!("{name}.csv")), text).unwrap();
        let (code, out, err) = retime_in(dir.path(), &["--robot", robot, &format!("{name}.csv")]);
        assert_eq!(code, Some(0), "{name}: {err}");
        assert_eq!(
            check_in(dir.path(), robot, &out),
            Some(0),
            "{name}: check rejects the timing"
        );
    }
}

#[test]
fn motion_no_limit_bounds_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    // One wheel with a speed limit, on the diagonal along which that wheel does not turn.
    std::fs::write(
        dir.path().join("one.yaml"),
        "model: omni\nangle_unit: deg\nwheels:\n  - {radius: 0.0508, distance: 0.26, theta: -45, alpha: 45, max_speed: 30}\n  - {radius: 0.0508, distance: 0.26, theta: 45, alpha: 135}\n  - {radius: 0.0508, distance: 0.26, theta: 135, alpha: 225}\n  - {radius: 0.0508, distance: 0.26, theta: -135, alpha: -45}\n",
    )
    .unwrap();
    let diag: String = std::iter::once("t,x,y,phi\n".to_string())
        .chain((0..=100).map(|i| format!("{i},{},{},0\n", i as f64 / 100.0, i as f64 / 100.0)))
        .collect();
    std::fs::write(dir.path().join("diag.csv"), diag).unwrap();
    let (code, _, err) = retime_in(dir.path(), &["--robot", "one.yaml", "diag.csv"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("nothing bounds the speed"), "{err}");
}

#[test]
fn a_current_limit_just_above_the_free_current_still_retimes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("cl.yaml"),
        "model: omni\nangle_unit: deg\nmass: 14.0\nmotor: {type: neo, gear_ratio: 12, current_limit: 2.2}\nwheels:\n  - {radius: 0.0508, distance: 0.26, theta: -45, alpha: 45, inertia: 3.0e-4}\n  - {radius: 0.0508, distance: 0.26, theta: 45, alpha: 135, inertia: 3.0e-4}\n  - {radius: 0.0508, distance: 0.26, theta: 135, alpha: 225, inertia: 3.0e-4}\n  - {radius: 0.0508, distance: 0.26, theta: -135, alpha: -45, inertia: 3.0e-4}\n",
    )
    .unwrap();
    gen_line(dir.path(), "4");
    let (code, out, err) = retime_in(dir.path(), &["--robot", "cl.yaml", "line.csv"]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(check_in(dir.path(), "cl.yaml", &out), Some(0));
}

#[test]
fn a_sparse_path_is_timed_on_a_finer_grid() {
    // Three poses on a 10 m line: the optimum is the trapezoid, not a two-interval bang-bang.
    let BoxedLine { yaml, v, a, .. } = boxed_line();
    let robot = Robot::from_yaml(&yaml).unwrap();
    let want = 10.0 / v + v / a;
    let (summary, text) = run(
        &robot,
        &path_csv(&[[0.0; 3], [5.0, 0.0, 0.0], [10.0, 0.0, 0.0]]),
        0.0,
    );
    assert!(
        summary.duration <= 1.01 * want,
        "{} s vs the trapezoid's {want} s",
        summary.duration
    );
    assert_eq!(text.lines().count(), 4, "the input's three poses only");
    assert!(passes_check(&robot, &text));
}

#[test]
fn check_ignores_loads_and_traction_of_rounding_size() {
    // The centre of mass on the line between wheels b and c leaves wheel a 1e-13 N of load.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("tri.yaml"),
        "model: general\nangle_unit: deg\nmass: 10\nwheel_friction: 0.8\ncenter_of_mass: [-0.1, 0]\nwheels:\n  - {name: a, radius: 0.05, position: [0.2, 0], direction: 90}\n  - {name: b, radius: 0.05, position: [-0.1, 0.17], direction: 210}\n  - {name: c, radius: 0.05, position: [-0.1, -0.17], direction: 330}\n",
    )
    .unwrap();
    let line: String = std::iter::once("t,x,y,phi\n".to_string())
        .chain((0..=50).map(|i| format!("{},0,{},0\n", i as f64 * 0.02, i as f64 * 0.01)))
        .collect();
    assert_eq!(check_in(dir.path(), "tri.yaml", &line), Some(0));
}

#[test]
fn rolling_resistance_slows_the_start_and_helps_the_stop_of_a_line() {
    // |T_i| = |tq_i·a + s_i·ρ| ≤ T with s_i = sign ω_i and ρ = M·g·η/N on every wheel: the
    // wheels accelerate against ρ and brake with it, so the trapezoid's two ramps differ.
    let eta = 0.002;
    let BoxedLine {
        yaml,
        max_torque,
        mass,
        speed,
        torque,
        v,
        ..
    } = boxed_line();
    let yaml = yaml.replace(
        "inertia: 0.2\n",
        &format!("inertia: 0.2\nrolling_resistance: {eta}\n"),
    );
    let robot = Robot::from_yaml(&yaml).unwrap();
    let rho = mass * 9.80665 * eta / 3.0;
    // The largest |a| of each sign that keeps every rolling wheel's torque.
    let ramp = |dir: f64| {
        speed
            .iter()
            .zip(&torque)
            .filter(|(w, _)| w.abs() > 1e-9)
            .map(|(w, tq)| {
                let s = w.signum() * rho;
                // |tq·a·dir + s| ≤ T for a ≥ 0.
                let k = tq * dir;
                if k == 0.0 {
                    f64::INFINITY
                } else {
                    (max_torque - s * k.signum()) / k.abs()
                }
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (accelerate, brake) = (ramp(1.0), ramp(-1.0));
    assert!(
        brake > 1.2 * accelerate,
        "rolling resistance matters here: {accelerate} vs {brake}"
    );
    let length = 3.0;
    let want = length / v + v / (2.0 * accelerate) + v / (2.0 * brake);
    let poses: Vec<[f64; 3]> = (0..=3000)
        .map(|k| [k as f64 * length / 3000.0, 0.0, 0.0])
        .collect();
    let (summary, text) = run(&robot, &path_csv(&poses), 0.0);
    // Within 0.5 %: next to each rest pose check sees the wheels at rest, without the
    // rolling resistance that helps the braking elsewhere (measured +0.28 %).
    assert!(
        (summary.duration - want).abs() <= 5e-3 * want,
        "{} s vs the asymmetric trapezoid's {want} s",
        summary.duration
    );
    assert!(passes_check(&robot, &text));
    // The cruise is speed-bound, the ramps torque-bound: the summary says so.
    let share = |limit| {
        summary
            .binding
            .iter()
            .find(|(l, _)| *l == limit)
            .map(|b| b.1)
    };
    let (speed, torque) = (share(Limit::Speed).unwrap(), share(Limit::Torque).unwrap());
    assert!(
        speed > 0.4 && torque > 0.2 && speed + torque > 0.95,
        "{:?}",
        summary.binding
    );
}
