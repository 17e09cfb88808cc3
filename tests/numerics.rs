//! The numerics of SPEC 3 as properties: the derivative rule, its order of convergence, the
//! heading unwrap and the trapezoid integration.

mod common;

use std::f64::consts::{PI, TAU};

use common::states;
use omnidrive::path::integrate::Unwrapper;
use omnidrive::{PathOptions, Stencil};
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
        let path = PathOptions { start: [1.0, 2.0, phi0], ..PathOptions::default() };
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
