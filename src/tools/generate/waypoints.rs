//! A path through waypoints (`gen waypoints`): x, y and the heading each a natural cubic
//! spline through the points, so the path is C2 (continuous acceleration and angular
//! acceleration) and passes through every point with its heading.
//!
//! The knots are spaced by the chord between consecutive poses in (x, y, φ·1 m/rad), so a
//! long leg gets more of the parameter than a short one and a turn in place gets some too;
//! the parameter runs over the whole length with the quintic time scaling of every shape,
//! which starts and stops at rest (the spline's own end conditions, zero curvature, need
//! not). Headings are unwrapped first, each within π of the one before: the cart turns the
//! short way between consecutive points.

use std::f64::consts::{PI, TAU};

use crate::error::{Error, Field, OptionProblem, Result, WaypointProblem};

/// Poses to pass through, and the splines through them.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoints {
    /// The knots: 0, then the running chord length.
    knots: Vec<f64>,
    /// x, y and the unwrapped heading at each knot, and their second derivatives.
    values: [Vec<f64>; 3],
    curvatures: [Vec<f64>; 3],
}

impl Waypoints {
    /// The path through `points` (x, y in metres, φ in radians), in order: at least two,
    /// finite, none the same pose as the one before.
    pub fn new(points: &[[f64; 3]]) -> Result<Waypoints> {
        let bad = |point, problem| {
            Err(Error::option(
                Field::Points,
                OptionProblem::Waypoint { point, problem },
            ))
        };
        if points.len() < 2 {
            let given = points.len();
            return bad(0, WaypointProblem::TooFew { given });
        }
        if let Some(k) = points.iter().position(|p| p.iter().any(|v| !v.is_finite())) {
            return bad(k + 1, WaypointProblem::NotFinite);
        }
        let mut phi = vec![points[0][2]];
        for p in &points[1..] {
            let before = phi[phi.len() - 1];
            phi.push(before + wrap(p[2] - before));
        }
        let mut knots = vec![0.0];
        for k in 1..points.len() {
            let (a, b) = (points[k - 1], points[k]);
            let chord = (b[0] - a[0]).hypot(b[1] - a[1]).hypot(phi[k] - phi[k - 1]);
            if chord == 0.0 || !chord.is_finite() {
                return bad(k + 1, WaypointProblem::Repeated);
            }
            knots.push(knots[k - 1] + chord);
        }
        let values = [
            points.iter().map(|p| p[0]).collect::<Vec<_>>(),
            points.iter().map(|p| p[1]).collect(),
            phi,
        ];
        let curvatures = [0, 1, 2].map(|c| natural(&knots, &values[c]));
        Ok(Waypoints {
            knots,
            values,
            curvatures,
        })
    }

    /// The pose at `s` ∈ [0, 1] of the way along the knots.
    pub fn at(&self, s: f64) -> [f64; 3] {
        let end = self.knots[self.knots.len() - 1];
        let u = (s * end).clamp(0.0, end);
        // The segment [knots[i], knots[i + 1]] holding u.
        let i = self
            .knots
            .partition_point(|&k| k <= u)
            .clamp(1, self.knots.len() - 1)
            - 1;
        let (u0, u1) = (self.knots[i], self.knots[i + 1]);
        let h = u1 - u0;
        let (a, b) = ((u1 - u) / h, (u - u0) / h);
        [0, 1, 2].map(|c| {
            let (y, m) = (&self.values[c], &self.curvatures[c]);
            a * y[i]
                + b * y[i + 1]
                + ((a * a * a - a) * m[i] + (b * b * b - b) * m[i + 1]) * h * h / 6.0
        })
    }
}

/// An angle difference in (−π, π].
fn wrap(d: f64) -> f64 {
    let w = d - TAU * (d / TAU).round();
    if w <= -PI { w + TAU } else { w }
}

/// The second derivatives of the natural cubic spline through (`knots`, `y`): zero at both
/// ends, the tridiagonal system of continuity of the first derivative solved by the Thomas
/// algorithm (diagonally dominant: no pivoting needed).
fn natural(knots: &[f64], y: &[f64]) -> Vec<f64> {
    let n = knots.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
    // Forward sweep over the inner knots 1..n−1.
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    for i in 1..n - 1 {
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        rhs[i] = 6.0 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
        if i > 1 {
            let f = h[i - 1] / diag[i - 1];
            diag[i] -= f * h[i - 1];
            rhs[i] -= f * rhs[i - 1];
        }
    }
    for i in (1..n - 1).rev() {
        let next = if i + 1 < n - 1 { h[i] * m[i + 1] } else { 0.0 };
        m[i] = (rhs[i] - next) / diag[i];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path() -> Waypoints {
        Waypoints::new(&[
            [0.0, 0.0, 0.0],
            [1.0, 0.5, 3.0],
            [2.0, -0.5, -3.0],
            [3.0, 0.0, 0.5],
        ])
        .unwrap()
    }

    #[test]
    fn passes_through_every_point_turning_the_short_way() {
        let w = path();
        let end = w.knots[3];
        let at_knot = |k: usize| w.at(w.knots[k] / end);
        assert_eq!(at_knot(0), [0.0, 0.0, 0.0]);
        let p = at_knot(1);
        assert!(
            (p[0] - 1.0).abs() < 1e-12 && (p[1] - 0.5).abs() < 1e-12 && (p[2] - 3.0).abs() < 1e-12
        );
        // From 3 rad to −3 rad the short way is +0.28 rad, through π: −3 + 2π.
        let p = at_knot(2);
        assert!((p[2] - (TAU - 3.0)).abs() < 1e-12, "{p:?}");
        let p = w.at(1.0);
        assert!(
            (p[0] - 3.0).abs() < 1e-12 && (p[2] - 0.5).abs() < 1e-12,
            "{p:?}"
        );
    }

    /// C2: the second difference quotient is continuous across an inner knot.
    #[test]
    fn second_derivative_is_continuous_at_the_knots() {
        let w = path();
        let end = w.knots[3];
        for k in 1..3 {
            let s = w.knots[k] / end;
            let h = 1e-4;
            let second = |s0: f64| {
                let (a, b, c) = (w.at(s0 - h), w.at(s0), w.at(s0 + h));
                [0, 1, 2].map(|i| (a[i] - 2.0 * b[i] + c[i]) / (h * h))
            };
            let (left, right) = (second(s - h), second(s + h));
            for i in 0..3 {
                assert!(
                    (left[i] - right[i]).abs() < 1e-2 * (1.0 + left[i].abs()),
                    "{k} {i}"
                );
            }
            // The curvature at the knot is the solved one, in s: m·end².
            let mid = second(s);
            assert!((mid[0] - w.curvatures[0][k] * end * end).abs() < 1e-3 * end * end);
        }
    }

    #[test]
    fn bad_points_are_refused_by_number() {
        let e = Waypoints::new(&[[0.0; 3]]).unwrap_err().to_string();
        assert_eq!(e, "Waypoints::points has 1 point; a path needs at least 2");
        let e = Waypoints::new(&[[0.0; 3], [1.0, f64::NAN, 0.0]]).unwrap_err();
        assert!(
            e.to_string()
                .contains("point 2: X, Y and PHI must be finite"),
            "{e}"
        );
        let e = Waypoints::new(&[[0.0; 3], [1.0, 0.0, 0.0], [1.0, 0.0, TAU]]).unwrap_err();
        assert!(
            e.to_string()
                .contains("point 3: is the pose before it again"),
            "{e}"
        );
        // A turn in place is a move.
        assert!(Waypoints::new(&[[0.0; 3], [0.0, 0.0, 1.0]]).is_ok());
    }
}
