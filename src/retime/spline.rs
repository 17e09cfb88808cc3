//! The path's one C2 geometry: a cubic spline in the path parameter s through a segment's
//! poses (x, y and the unwrapped heading φ), with scipy's `CubicSpline` default ends
//! ("not-a-knot": the third derivative is continuous at the second and the last-but-one
//! pose). The optimiser's path derivatives q′(s), q″(s) and the poses written at `--rate`
//! both come from it, so what is timed is what is written, and q″ has no jumps at the poses
//! for `check`'s stencil to see.
//!
//! Three poses give the parabola through them, two the line (not-a-knot's own limits).

/// A cubic spline through the knots (s_j, q_j), by its second derivatives at the knots.
#[derive(Debug, Clone, PartialEq)]
pub struct Spline {
    /// Knots, strictly increasing.
    s: Vec<f64>,
    /// The poses at the knots.
    q: Vec<[f64; 3]>,
    /// q″ at the knots.
    m: Vec<[f64; 3]>,
}

impl Spline {
    /// The not-a-knot spline through `q` at the strictly increasing knots `s` (at least 2).
    pub fn new(s: Vec<f64>, q: Vec<[f64; 3]>) -> Spline {
        let n = s.len();
        debug_assert!(n >= 2 && q.len() == n);
        let mut m = vec![[0.0; 3]; n];
        if n == 3 {
            // The parabola through three points: one second derivative.
            let (h0, h1) = (s[1] - s[0], s[2] - s[1]);
            for c in 0..3 {
                let d0 = (q[1][c] - q[0][c]) / h0;
                let d1 = (q[2][c] - q[1][c]) / h1;
                let curvature = 2.0 * (d1 - d0) / (h0 + h1);
                for mj in &mut m {
                    mj[c] = curvature;
                }
            }
        } else if n >= 4 {
            not_a_knot(&s, &q, &mut m);
        }
        Spline { s, q, m }
    }

    /// The largest size of q″ at the two ends of knot interval `j`, the heading's scaled by
    /// `rho` (m per rad): the path's curvature there, near enough (|q′| ≈ 1 in chord length).
    pub fn curvature(&self, j: usize, rho: f64) -> f64 {
        let size = |m: [f64; 3]| (m[0] * m[0] + m[1] * m[1] + (rho * m[2]).powi(2)).sqrt();
        size(self.m[j]).max(size(self.m[j + 1]))
    }

    /// The knots.
    pub fn knots(&self) -> &[f64] {
        &self.s
    }

    /// The knot interval holding `s` (clamped to the ends).
    pub fn interval(&self, s: f64) -> usize {
        self.s
            .partition_point(|&k| k <= s)
            .clamp(1, self.s.len() - 1)
            - 1
    }

    /// q, q′ and q″ at `s` within knot interval `j`.
    pub fn eval(&self, j: usize, s: f64) -> [[f64; 3]; 3] {
        let (s0, s1) = (self.s[j], self.s[j + 1]);
        let h = s1 - s0;
        let (a, b) = ((s1 - s) / h, (s - s0) / h);
        let (mut q, mut q1, mut q2) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for c in 0..3 {
            let (y0, y1) = (self.q[j][c], self.q[j + 1][c]);
            let (m0, m1) = (self.m[j][c], self.m[j + 1][c]);
            q[c] = a * y0 + b * y1 + h * h / 6.0 * ((a * a * a - a) * m0 + (b * b * b - b) * m1);
            q1[c] = (y1 - y0) / h + h / 6.0 * ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1);
            q2[c] = a * m0 + b * m1;
        }
        [q, q1, q2]
    }

    /// q, q′ and q″ at knot `j` itself (its pose exactly).
    pub fn at_knot(&self, j: usize) -> [[f64; 3]; 3] {
        let k = j.min(self.s.len() - 2);
        let [_, q1, q2] = self.eval(k, self.s[j]);
        [self.q[j], q1, q2]
    }
}

/// The second derivatives of the not-a-knot spline (at least 4 knots) into `m`.
///
/// The interior equations h_{j−1}·M_{j−1} + 2(h_{j−1} + h_j)·M_j + h_j·M_{j+1} = 6·(Δ_j − Δ_{j−1})
/// with M_0 and M_n eliminated by the not-a-knot conditions leave a tridiagonal system in
/// M_1 … M_{n−1}, strictly diagonally dominant, solved by the Thomas algorithm.
fn not_a_knot(s: &[f64], q: &[[f64; 3]], m: &mut [[f64; 3]]) {
    let n = s.len() - 1; // intervals, ≥ 3
    let h: Vec<f64> = s.windows(2).map(|w| w[1] - w[0]).collect();
    let unknowns = n - 1;
    let (mut sub, mut diag, mut sup) = (
        vec![0.0; unknowns],
        vec![0.0; unknowns],
        vec![0.0; unknowns],
    );
    let mut rhs = vec![[0.0; 3]; unknowns];
    for i in 0..unknowns {
        let j = i + 1;
        sub[i] = h[j - 1];
        diag[i] = 2.0 * (h[j - 1] + h[j]);
        sup[i] = h[j];
        for c in 0..3 {
            let d1 = (q[j + 1][c] - q[j][c]) / h[j];
            let d0 = (q[j][c] - q[j - 1][c]) / h[j - 1];
            rhs[i][c] = 6.0 * (d1 - d0);
        }
    }
    // M_0 = M_1·(1 + h0/h1) − M_2·h0/h1 into the first row, M_n likewise into the last.
    let (h0, h1) = (h[0], h[1]);
    diag[0] += h0 * (1.0 + h0 / h1);
    sup[0] -= h0 * h0 / h1;
    let (ha, hb) = (h[n - 1], h[n - 2]);
    diag[unknowns - 1] += ha * (1.0 + ha / hb);
    sub[unknowns - 1] -= ha * ha / hb;
    // Thomas: forward elimination, back substitution.
    for i in 1..unknowns {
        let w = sub[i] / diag[i - 1];
        diag[i] -= w * sup[i - 1];
        let prev = rhs[i - 1];
        for c in 0..3 {
            rhs[i][c] -= w * prev[c];
        }
    }
    let mut x = vec![[0.0; 3]; unknowns];
    for i in (0..unknowns).rev() {
        for c in 0..3 {
            let next = if i + 1 < unknowns {
                sup[i] * x[i + 1][c]
            } else {
                0.0
            };
            x[i][c] = (rhs[i][c] - next) / diag[i];
        }
    }
    m[1..n].copy_from_slice(&x);
    let (m1, m2, ma, mb) = (m[1], m[2], m[n - 1], m[n - 2]);
    m[0] = std::array::from_fn(|c| m1[c] * (1.0 + h0 / h1) - m2[c] * h0 / h1);
    m[n] = std::array::from_fn(|c| ma[c] * (1.0 + ha / hb) - mb[c] * ha / hb);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic is its own not-a-knot spline: values, slopes and curvatures exact at any s,
    /// on uneven knots.
    #[test]
    fn a_cubic_is_reproduced_exactly_on_uneven_knots() {
        let f = |s: f64| [s * s * s - 2.0 * s, 0.5 * s * s, 3.0 - s];
        let f1 = |s: f64| [3.0 * s * s - 2.0, s, -1.0];
        let f2 = |s: f64| [6.0 * s, 1.0, 0.0];
        let s = vec![0.0, 0.3, 0.35, 1.0, 1.7, 2.0];
        let spline = Spline::new(s.clone(), s.iter().map(|&x| f(x)).collect());
        for x in [0.0, 0.1, 0.33, 0.8, 1.2, 1.99, 2.0] {
            let j = spline.interval(x);
            let [q, q1, q2] = spline.eval(j, x);
            for c in 0..3 {
                assert!((q[c] - f(x)[c]).abs() < 1e-12, "q at {x}");
                assert!((q1[c] - f1(x)[c]).abs() < 1e-11, "q' at {x}");
                assert!((q2[c] - f2(x)[c]).abs() < 1e-10, "q'' at {x}: {q2:?}");
            }
        }
    }

    /// Continuity: value, slope and curvature agree from both sides of every knot.
    #[test]
    fn value_slope_and_curvature_are_continuous_at_the_knots() {
        let s: Vec<f64> = (0..9).map(|j| (j as f64).powf(1.3)).collect();
        let q: Vec<[f64; 3]> = s
            .iter()
            .map(|&x| [x.sin(), (0.7 * x).cos(), 0.1 * x * x])
            .collect();
        let spline = Spline::new(s.clone(), q.clone());
        for j in 1..s.len() - 1 {
            let left = spline.eval(j - 1, s[j]);
            let right = spline.eval(j, s[j]);
            for d in 0..3 {
                for c in 0..3 {
                    assert!(
                        (left[d][c] - right[d][c]).abs() < 1e-9,
                        "derivative {d} at knot {j}"
                    );
                }
            }
            assert!((right[0][0] - q[j][0]).abs() < 1e-14);
        }
    }

    #[test]
    fn three_knots_are_the_parabola_and_two_the_line() {
        let p = Spline::new(
            vec![0.0, 1.0, 3.0],
            vec![[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [9.0, 1.0, 0.0]],
        );
        // y = s².
        let [q, q1, q2] = p.eval(1, 2.0);
        assert!((q[0] - 4.0).abs() < 1e-12 && (q1[0] - 4.0).abs() < 1e-12);
        assert!((q2[0] - 2.0).abs() < 1e-12 && q2[1] == 0.0);
        let l = Spline::new(vec![0.0, 2.0], vec![[0.0; 3], [2.0, 4.0, 1.0]]);
        let [q, q1, q2] = l.eval(0, 0.5);
        assert_eq!((q, q1, q2), ([0.5, 1.0, 0.25], [1.0, 2.0, 0.5], [0.0; 3]));
    }
}
