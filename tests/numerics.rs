//! The numerics of SPEC 3 as properties: the derivative rule, its order of convergence, the
//! heading unwrap and the trapezoid integration; and the pseudo-inverses of SPEC 1.3 and 2
//! (J₀⁺, A₀⁺ and the load map's P⁺) exact to rounding.

mod common;

use std::f64::consts::{PI, TAU};

use common::{GenWheel, general_yaml, states, wheels_strategy};
use omnidrive::path::integrate::Unwrapper;
use omnidrive::{Convention, PathOptions, Robot, Stencil};
use proptest::prelude::*;

fn increasing_times() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.01..1.0f64, 3..30).prop_map(|steps| {
        steps
            .iter()
            .scan(0.0, |t, h| {
                let now = *t;
                *t += h;
                Some(now)
            })
            .collect()
    })
}

proptest! {
    /// The default rule is exact on quadratics, on any non-uniform grid, at every sample
    /// including both ends: first derivative b + 2ct, second 2c.
    #[test]
    fn three_point_rule_is_exact_on_quadratics(
        times in increasing_times(),
        c in prop::array::uniform3(-10.0..10.0f64),
    ) {
        let f = |t: f64| c[0] + c[1] * t + c[2] * t * t;
        let mut text = String::from("t,x,y,phi\n");
        for &t in &times {
            text += &format!("{t:?},{:?},0,0\n", f(t));
        }
        let rows = states(&text, PathOptions::default());
        prop_assert_eq!(rows.len(), times.len());
        let scale = 1.0 + c.iter().map(|v| v.abs()).sum::<f64>() * 30.0;
        for (row, &t) in rows.iter().zip(&times) {
            let (d1, d2) = (row[4], row[7]);
            prop_assert!((d1 - (c[1] + 2.0 * c[2] * t)).abs() < 1e-7 * scale, "d1 {} at t {}", d1, t);
            prop_assert!((d2 - 2.0 * c[2]).abs() < 1e-6 * scale, "d2 {} at t {}", d2, t);
        }
    }

    /// The least-squares rule of degree P is exact on polynomials of degree P.
    #[test]
    fn least_squares_rule_is_exact_on_its_degree(
        steps in prop::collection::vec(0.05..0.2f64, 12..20),
        c in prop::array::uniform4(-3.0..3.0f64),
    ) {
        let stencil = Stencil::new(9, 3).unwrap();
        let times: Vec<f64> = steps.iter().scan(0.0, |t, h| { *t += h; Some(*t) }).collect();
        let f = |t: f64| c[0] + c[1] * t + c[2] * t * t + c[3] * t * t * t;
        let mut text = String::from("t,x,y,phi\n");
        for &t in &times {
            text += &format!("{t:?},{:?},0,0\n", f(t));
        }
        let rows = states(&text, PathOptions { stencil, ..PathOptions::default() });
        for (row, &t) in rows.iter().zip(&times) {
            let d1 = c[1] + 2.0 * c[2] * t + 3.0 * c[3] * t * t;
            let d2 = 2.0 * c[2] + 6.0 * c[3] * t;
            prop_assert!((row[4] - d1).abs() < 1e-6 * (1.0 + d1.abs()), "d1 {} vs {}", row[4], d1);
            prop_assert!((row[7] - d2).abs() < 1e-5 * (1.0 + d2.abs()), "d2 {} vs {}", row[7], d2);
        }
    }

    /// The trapezoid rule integrates a linear rate exactly, on any grid, from the start pose.
    #[test]
    fn trapezoid_is_exact_on_linear_rates(
        times in increasing_times(),
        a in -2.0..2.0f64, b in -2.0..2.0f64, phi0 in -3.0..3.0f64,
    ) {
        let mut text = String::from("t,vx,vy,omega\n");
        for &t in &times {
            text += &format!("{t:?},{:?},0,{:?}\n", b, a + b * t);
        }
        let path = PathOptions { start: [1.0, 2.0, phi0].into(), ..PathOptions::default() };
        for (row, &t) in states(&text, path).iter().zip(&times) {
            let phi = phi0 + a * t + 0.5 * b * t * t;
            prop_assert!((row[3] - phi).abs() < 1e-10 * (1.0 + phi.abs()), "phi {} vs {}", row[3], phi);
            prop_assert!((row[1] - (1.0 + b * t)).abs() < 1e-10 * (1.0 + t), "x");
            prop_assert!((row[9] - b).abs() < 1e-8, "ddphi {} vs {}", row[9], b);
        }
    }

    /// Unwrapping undoes any wrapping into (−π, π]: the result differs from the input by whole
    /// turns and reproduces the original continuous heading.
    #[test]
    fn unwrap_recovers_a_wrapped_heading(
        steps in prop::collection::vec(-3.0..3.0f64, 2..60),
        start in -3.0..3.0f64,
    ) {
        let mut unwrap = Unwrapper::default();
        let mut truth = start;
        for (k, step) in std::iter::once(0.0).chain(steps).enumerate() {
            truth += step;
            let wrapped = truth.sin().atan2(truth.cos());
            let got = unwrap.next(wrapped);
            let turns = (got - wrapped) / TAU;
            prop_assert!((turns - turns.round()).abs() < 1e-9);
            if k == 0 {
                prop_assert_eq!(got, wrapped);
            } else {
                prop_assert!((got - (truth - (start - start.sin().atan2(start.cos())))).abs() < 1e-9);
            }
        }
    }
}

/// Observed order of accuracy of the default rule on sin(t): ≈ 2 for the first derivative on a
/// non-uniform grid, ≈ 2 for the second derivative on a uniform grid (interior samples).
#[test]
fn three_point_rule_converges_at_second_order() {
    let error = |n: usize, uniform: bool| -> (f64, f64) {
        let grid = |k: usize| {
            let s = k as f64 / (n - 1) as f64;
            if uniform {
                s
            } else {
                s + 0.1 * (PI * s).sin() / PI
            }
        };
        let mut text = String::from("t,x,y,phi\n");
        for k in 0..n {
            let t = grid(k);
            text += &format!("{t:?},{:?},0,0\n", t.sin());
        }
        let rows = states(&text, PathOptions::default());
        let (mut e1, mut e2) = (0.0f64, 0.0f64);
        for (k, row) in rows.iter().enumerate() {
            let t = row[0];
            e1 = e1.max((row[4] - t.cos()).abs());
            if k > 0 && k + 1 < n {
                e2 = e2.max((row[7] + t.sin()).abs());
            }
        }
        (e1, e2)
    };
    let order = |coarse: f64, fine: f64| (coarse / fine).log2();
    let (a1, _) = error(41, false);
    let (b1, _) = error(81, false);
    let (_, a2) = error(41, true);
    let (_, b2) = error(81, true);
    let (p1, p2) = (order(a1, b1), order(a2, b2));
    assert!((1.8..2.3).contains(&p1), "first-derivative order {p1}");
    assert!((1.8..2.3).contains(&p2), "second-derivative order {p2}");
}

/// The spin example wraps its yaw into (−π, π]; the state carries the unwrapped heading.
#[test]
fn unwrap_applies_to_pose_files_and_can_be_turned_off() {
    let text = "t,x,y,yaw\n0,0,0,3.0\n0.1,0,0,-3.1\n0.2,0,0,-2.9\n0.3,0,0,3.1\n";
    let on = states(text, PathOptions::default());
    let phis: Vec<f64> = on.iter().map(|r| r[3]).collect();
    let want = [3.0, -3.1 + TAU, -2.9 + TAU, 3.1];
    for (g, w) in phis.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{phis:?}");
    }
    let off = states(
        text,
        PathOptions {
            unwrap: false,
            ..PathOptions::default()
        },
    );
    assert_eq!(off[1][3], -3.1);
}

/// The largest entry of X·Y − I, X 3×N and Y N×3 given as the N terms of each entry.
fn off_identity(term: impl Fn(usize, usize, usize) -> f64, n: usize) -> f64 {
    let mut worst = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let sum: f64 = (0..n).map(|k| term(i, j, k)).sum();
            worst = worst.max((sum - f64::from(u8::from(i == j))).abs());
        }
    }
    worst
}

/// max|J₀⁺·J₀ − I|, max|A₀·A₀⁺ − I| (A₀ = J₀ᵀ·diag(r), the robot keeps diag(r)·A₀⁺, so
/// A₀·A₀⁺ = J₀ᵀ·(diag(r)·A₀⁺)) and, with a mass, max|P·P⁺ − I| of the load map
/// (P = [1; p_x − c_x; p_y − c_y]), for both conventions.
fn inverse_errors(robot: &Robot) -> [f64; 3] {
    let mut worst = [0.0f64; 3];
    for convention in [Convention::Corrected, Convention::AsPrinted] {
        let m = robot.matrices(convention);
        let n = m.j0.len();
        let j = off_identity(|i, j, k| m.j0_pinv[i][k] * m.j0[k][j], n);
        let a = off_identity(|i, j, k| m.j0[k][i] * m.torque[k][j], n);
        worst[0] = worst[0].max(j);
        worst[1] = worst[1].max(a);
    }
    if let Some(body) = robot.body() {
        let c = body.center_of_mass();
        let p = |i: usize, k: usize| match i {
            0 => 1.0,
            1 => robot.wheels()[k].position[0] - c[0],
            _ => robot.wheels()[k].position[1] - c[1],
        };
        let n = robot.wheels().len();
        worst[2] = off_identity(|i, j, k| p(i, k) * body.load_map()[k][j], n);
    }
    worst
}

/// The 4-wheel mecanum base of issue 20 (wheels at arbitrary positions), on which nalgebra's
/// SVD left max|J₀⁺·J₀ − I| = 1.6e-10 and `convert | odometry` showed a slip of 1e-8 rad/s.
const ISSUE_20_MECANUM: &str = "
model: general
angle_unit: deg
mass: 20
center_of_mass: [0.02, -0.01]
wheels:
  - {radius: 0.05, position: [0.31, 0.22], direction: 0, roller: -45}
  - {radius: 0.05, position: [0.27, -0.25], direction: 0, roller: 45}
  - {radius: 0.05, position: [-0.18, 0.29], direction: 0, roller: 45}
  - {radius: 0.05, position: [-0.24, -0.2], direction: 0, roller: -45}
";

/// J₀⁺·J₀ = I, A₀·A₀⁺ = I and P·P⁺ = I to 1e-14 on every shipped robot and on the robot of
/// issue 20 (all of condition number below 5).
#[test]
fn pseudo_inverses_are_exact_on_shipped_robots() {
    let mut robots = vec![("issue 20".to_string(), ISSUE_20_MECANUM.to_string())];
    for entry in std::fs::read_dir(common::root().join("robots")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "yaml") {
            robots.push((
                path.display().to_string(),
                std::fs::read_to_string(&path).unwrap(),
            ));
        }
    }
    assert!(robots.len() > 8, "{} robots", robots.len());
    for (name, text) in robots {
        let robot = Robot::from_yaml(&text).unwrap();
        let errors = inverse_errors(&robot);
        assert!(errors.iter().all(|&e| e <= 1e-14), "{name}: {errors:?}");
    }
}

/// A random `general` robot of size 10⁻³ to 10³ m whose roller axes are squeezed towards
/// one direction by up to 10⁴: condition numbers from 1 to beyond 10⁶.
fn conditioned_wheels() -> impl Strategy<Value = Vec<GenWheel>> {
    (wheels_strategy(), -3.0..3.0f64, 0.0..4.0f64, -PI..PI).prop_map(
        |(mut wheels, size, squeeze, axis)| {
            let (k, s) = (10f64.powf(size), 10f64.powf(-squeeze));
            for w in &mut wheels {
                w.position = [w.position[0] * k, w.position[1] * k];
                w.direction = axis + (w.direction + w.roller) * s - w.roller;
            }
            wheels
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// On random robots up to cond(J₀) = 10⁶ the pseudo-inverses are exact to rounding: a
    /// backward-stable left inverse X of J₀ has ‖X·J₀ − I‖ of order ε·cond(J₀), which no
    /// method beats (forming the product rounds as much); 8·ε·cond(J₀) with a floor of 1e-14
    /// (QR measures at most 2.2·ε·cond on 4 000 such robots).
    #[test]
    fn pseudo_inverses_are_exact_to_rounding(
        wheels in conditioned_wheels(),
        mass in 1.0..50.0f64,
    ) {
        let robot = Robot::from_yaml(&general_yaml(&wheels, Some((mass, 1.0, 0.0))));
        prop_assume!(robot.is_ok());
        let robot = robot.unwrap();
        let cond = robot.conditioning().condition_number;
        prop_assume!(cond <= 1e6);
        let errors = inverse_errors(&robot);
        let tolerance = (8.0 * f64::EPSILON * cond).max(1e-14);
        prop_assert!(errors[0] <= tolerance && errors[1] <= tolerance, "cond {cond:e}: {errors:?}");
    }
}
