//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::f64::consts::PI;

use proptest::prelude::*;

/// One wheel of a `general` robot: position, rolling direction, roller angle (rad), radius.
#[derive(Debug, Clone)]
pub struct GenWheel {
    pub position: [f64; 2],
    pub direction: f64,
    pub roller: f64,
    pub radius: f64,
}

/// YAML text of a `general` robot in radians.
pub fn general_yaml(wheels: &[GenWheel], body: Option<(f64, f64, f64)>) -> String {
    let mut s = String::from("model: general\nangle_unit: rad\n");
    if let Some((mass, inertia, eta)) = body {
        s += &format!("mass: {mass:?}\ninertia: {inertia:?}\nrolling_resistance: {eta:?}\n");
    }
    s += "wheels:\n";
    for w in wheels {
        s += &format!(
            "  - {{radius: {:?}, position: [{:?}, {:?}], direction: {:?}, roller: {:?}}}\n",
            w.radius, w.position[0], w.position[1], w.direction, w.roller
        );
    }
    s
}

pub fn wheel_strategy() -> impl Strategy<Value = GenWheel> {
    (
        -0.5..0.5f64,
        -0.5..0.5f64,
        -PI..PI,
        -1.2..1.2f64,
        0.02..0.2f64,
    )
        .prop_map(|(x, y, direction, roller, radius)| GenWheel {
            position: [x, y],
            direction,
            roller,
            radius,
        })
}

pub fn wheels_strategy() -> impl Strategy<Value = Vec<GenWheel>> {
    prop::collection::vec(wheel_strategy(), 3..=6)
}

/// Relative closeness with an absolute floor scaled by `scale`.
pub fn assert_close(got: f64, want: f64, scale: f64, what: &str) {
    let tol = 1e-9 * (scale + want.abs());
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (|diff| {:e} > {tol:e})",
        (got - want).abs()
    );
}

/// Parses the output CSV of the converter into its header and rows.
pub fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    (header, rows)
}
