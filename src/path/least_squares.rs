//! Least-squares derivative weights over one window of samples (SPEC 3, `--window W --order P`).
//!
//! The weights are rows of the pseudo-inverse of the window's Vandermonde matrix. Two ways to
//! them: [`orthogonal`], the fast one, builds the polynomials orthogonal on the window's own
//! times by their three-term recurrence (Forsythe 1957) in a centred and scaled abscissa, each
//! new one made orthogonal to the two before it once more, in O(W·P) operations and no
//! allocation after the first window; [`qr`], the reference, factors the Vandermonde matrix
//! (Householder QR), O(W²·P) with several allocations. [`fit`] is the one to call. The recurrence is used where it is well conditioned; where a polynomial of
//! the basis is nearly explained by the lower ones (times bunched together), [`orthogonal`]
//! declines and the QR decides, so a singular window is refused exactly as before.

use nalgebra::DMatrix;

/// The highest polynomial degree of a least-squares window: above it a polynomial cannot be
/// fitted reliably in double precision.
pub const MAX_ORDER: usize = 10;

/// The least-squares fit of a window is singular: its times are too close to tell apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Singular;

/// Below this share of its column that the lower degrees do not explain, a degree is left to
/// the QR: far above the QR's own singular threshold ([`SINGULAR`]), far below what a sane grid gives
/// (about 1e-3 for degree 10 on an even grid).
const WELL_CONDITIONED: f64 = 1e-6;
/// A column whose part the earlier columns do not explain is below this share of its size is
/// a rounding error's worth (ε times the window's few dozen terms, and some): the fit is
/// singular.
const SINGULAR: f64 = 1e-12;

/// Four times within a few ulps and one far away: no cubic fits them (for the tests).
#[cfg(test)]
pub(super) const BUNCHED: [f64; 5] = [
    1.0,
    1.0 + f64::EPSILON,
    1.0 + 2.0 * f64::EPSILON,
    1.0 + 3.0 * f64::EPSILON,
    2.0,
];

/// Reusable buffers for [`orthogonal`]: the basis polynomials at the window's times.
#[derive(Debug, Default, Clone)]
pub struct Scratch {
    x: Vec<f64>,
    prev: Vec<f64>,
    cur: Vec<f64>,
    next: Vec<f64>,
    power: Vec<f64>,
}

/// First and second derivative weights of the degree-`order` least-squares polynomial over
/// all of `t`, at `t[at]`, by the orthogonal polynomials of the window. `None` when a degree
/// is too poorly determined for the recurrence to be trusted (the caller then asks [`qr`]).
pub fn orthogonal(
    t: &[f64],
    at: usize,
    order: usize,
    d1: &mut [f64],
    d2: &mut [f64],
    s: &mut Scratch,
) -> Option<()> {
    let w = t.len();
    // x in [−1, 1]: the window's centre at 0, its ends at ±1.
    let centre = 0.5 * (t[0] + t[w - 1]);
    let half = 0.5 * (t[w - 1] - t[0]);
    for v in [&mut s.x, &mut s.prev, &mut s.cur, &mut s.next, &mut s.power] {
        v.clear();
    }
    s.x.extend(t.iter().map(|&tj| (tj - centre) / half));
    let xa = (t[at] - centre) / half;
    s.prev.resize(w, 0.0);
    s.cur.resize(w, 1.0);
    s.power.resize(w, 1.0);
    d1.fill(0.0);
    d2.fill(0.0);
    // p_m and its first two derivatives at xa; p_{m−1} likewise; ‖p_{m−1}‖².
    let (mut v, mut dv, mut ddv) = (1.0, 0.0, 0.0);
    let (mut v0, mut dv0, mut ddv0) = (0.0, 0.0, 0.0);
    let mut norm0 = 1.0;
    for m in 0..=order {
        let norm: f64 = s.cur.iter().map(|p| p * p).sum();
        if m > 0 {
            // ‖p_m‖ against ‖x^m‖: the share of x^m the lower degrees do not explain.
            for (pw, x) in s.power.iter_mut().zip(&s.x) {
                *pw *= x;
            }
            let column: f64 = s.power.iter().map(|p| p * p).sum();
            if !norm.is_finite() || norm <= WELL_CONDITIONED * WELL_CONDITIONED * column {
                return None;
            }
        }
        let (c1, c2) = (dv / norm, ddv / norm);
        for ((a, b), p) in d1.iter_mut().zip(d2.iter_mut()).zip(&s.cur) {
            *a += c1 * p;
            *b += c2 * p;
        }
        if m == order {
            break;
        }
        // p_{m+1} = (x − a)·p_m − b·p_{m−1}, made orthogonal to p_m and p_{m−1} once more
        // (what rounding left of them), the same correction applied at xa.
        let a = s.x.iter().zip(&s.cur).map(|(x, p)| x * p * p).sum::<f64>() / norm;
        let b = if m == 0 { 0.0 } else { norm / norm0 };
        s.next.clear();
        s.next.extend(
            s.x.iter()
                .zip(&s.cur)
                .zip(&s.prev)
                .map(|((x, p), p0)| (x - a) * p - b * p0),
        );
        let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
        let c1 = dot(&s.next, &s.cur) / norm;
        let c0 = if m == 0 {
            0.0
        } else {
            dot(&s.next, &s.prev) / norm0
        };
        for ((n, p), p0) in s.next.iter_mut().zip(&s.cur).zip(&s.prev) {
            *n -= c1 * p + c0 * p0;
        }
        std::mem::swap(&mut s.prev, &mut s.cur);
        std::mem::swap(&mut s.cur, &mut s.next);
        let e = xa - a;
        (v, v0, dv, dv0, ddv, ddv0) = (
            e * v - b * v0 - (c1 * v + c0 * v0),
            v,
            v + e * dv - b * dv0 - (c1 * dv + c0 * dv0),
            dv,
            2.0 * dv + e * ddv - b * ddv0 - (c1 * ddv + c0 * ddv0),
            ddv,
        );
        norm0 = norm;
    }
    let (k1, k2) = (1.0 / half, 1.0 / (half * half));
    for (a, b) in d1.iter_mut().zip(d2.iter_mut()) {
        *a *= k1;
        *b *= k2;
    }
    d1.iter()
        .chain(d2.iter())
        .all(|v| v.is_finite())
        .then_some(())
}

/// The weights by [`orthogonal`], or by [`qr`] where the recurrence declines.
pub fn fit(
    t: &[f64],
    at: usize,
    order: usize,
    d1: &mut [f64],
    d2: &mut [f64],
    s: &mut Scratch,
) -> Result<(), Singular> {
    match orthogonal(t, at, order, d1, d2, s) {
        Some(()) => Ok(()),
        None => qr(t, at, order, d1, d2),
    }
}

/// The same weights by a QR factorisation of the window's Vandermonde matrix: the reference.
/// Fails when the fit is singular (a degree the lower ones explain to rounding) or its
/// weights are not finite.
pub fn qr(
    t: &[f64],
    at: usize,
    order: usize,
    d1: &mut [f64],
    d2: &mut [f64],
) -> Result<(), Singular> {
    let w = t.len();
    // Local, scaled abscissae keep the Vandermonde matrix well conditioned.
    let h = (t[w - 1] - t[0]) / (w - 1) as f64;
    let v = DMatrix::from_fn(w, order + 1, |j, m| ((t[j] - t[at]) / h).powi(m as i32));
    let qr = v.clone().qr();
    let r = qr.r();
    // R_kk is the part of column k that the earlier columns do not explain: when it is a
    // rounding error's worth of the column, the fit cannot tell the times apart.
    for k in 0..=order {
        if r[(k, k)].abs() <= SINGULAR * v.column(k).norm() {
            return Err(Singular);
        }
    }
    let q = qr.q();
    // V⁺ = R⁻¹·Qᵀ; rows 1 and 2 give the coefficients of τ and τ².
    let pinv = r.solve_upper_triangular(&q.transpose()).ok_or(Singular)?;
    for j in 0..w {
        d1[j] = pinv[(1, j)] / h;
        d2[j] = 2.0 * pinv[(2, j)] / (h * h);
    }
    if d1.iter().chain(d2.iter()).all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Singular)
    }
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// Times from a start, a typical step and steps of 0.2–1.8 of it.
    fn grid(start: f64, step: f64, shares: &[f64]) -> Vec<f64> {
        let mut t = vec![start];
        for s in shares {
            t.push(t[t.len() - 1] + s * step);
        }
        t
    }

    fn max_abs(v: &[f64]) -> f64 {
        v.iter().fold(0.0, |m, x| m.max(x.abs()))
    }

    /// A window size, a degree below it (up to `top`), step shares and a start and step.
    fn window(top: usize) -> impl Strategy<Value = (usize, Vec<f64>, f64, f64)> {
        (2usize..=15)
            .prop_flat_map(move |half| {
                let w = 2 * half + 1;
                (
                    2..=top.min(w - 1),
                    prop::collection::vec(0.2..1.8f64, w - 1),
                )
            })
            .prop_flat_map(|(p, shares)| (Just(p), Just(shares), -1e3..1e3f64, -3.0..1.0f64))
            .prop_map(|(p, shares, start, log_step)| (p, shares, start, 10f64.powf(log_step)))
    }

    proptest! {
        /// On any non-uniform grid the recurrence's weights are the QR's to 1e-12 of the
        /// largest weight, at every position in the window (degrees up to 5, where the QR
        /// itself is that accurate).
        #[test]
        fn orthogonal_weights_equal_the_qr_weights((p, shares, start, step) in window(5)) {
            let t = grid(start, step, &shares);
            let w = t.len();
            let mut s = Scratch::default();
            for at in 0..w {
                let (mut a1, mut a2, mut b1, mut b2) = (vec![0.0; w], vec![0.0; w], vec![0.0; w], vec![0.0; w]);
                prop_assert!(orthogonal(&t, at, p, &mut a1, &mut a2, &mut s).is_some(), "declined at {}", at);
                qr(&t, at, p, &mut b1, &mut b2).unwrap();
                let (m1, m2) = (max_abs(&b1), max_abs(&b2));
                for j in 0..w {
                    prop_assert!((a1[j] - b1[j]).abs() <= 1e-12 * m1, "d1 at {} of W {} P {}: {} vs {}", at, w, p, a1[j], b1[j]);
                    prop_assert!((a2[j] - b2[j]).abs() <= 1e-12 * m2, "d2 at {} of W {} P {}: {} vs {}", at, w, p, a2[j], b2[j]);
                }
            }
        }

        /// The recurrence's weights differentiate a polynomial of degree ≤ P exactly (to the
        /// rounding of the sum of weighted samples, 1e-11 of its size and P/4 times that above
        /// degree 4), for every degree up to the maximum.
        #[test]
        fn orthogonal_weights_are_exact_on_their_degree(
            (p, shares, _, step) in window(MAX_ORDER),
            c in prop::collection::vec(-3.0..3.0f64, 11),
        ) {
            let t = grid(0.0, step, &shares);
            let w = t.len();
            let mut s = Scratch::default();
            // In units of the window, so that no coefficient dwarfs the others.
            let span = t[w - 1];
            let f = |x: f64| (0..=p).rev().fold(0.0, |acc, m| acc * x / span + c[m]);
            let df = |x: f64| (1..=p).rev().fold(0.0, |acc, m| acc * x / span + m as f64 * c[m]) / span;
            let ddf = |x: f64| {
                (2..=p).rev().fold(0.0, |acc, m| acc * x / span + (m * (m - 1)) as f64 * c[m]) / (span * span)
            };
            let values: Vec<f64> = t.iter().map(|&x| f(x)).collect();
            for at in 0..w {
                let (mut d1, mut d2) = (vec![0.0; w], vec![0.0; w]);
                prop_assert!(orthogonal(&t, at, p, &mut d1, &mut d2, &mut s).is_some(), "declined at {}", at);
                let sum = |d: &[f64]| d.iter().zip(&values).map(|(a, b)| a * b).sum::<f64>();
                let size = |d: &[f64]| d.iter().zip(&values).map(|(a, b)| (a * b).abs()).sum::<f64>();
                // The rounding grows with the degree: at P = 8 on a window of seven 0.2 steps
                // and one of 1.38 (proptest-regressions/path/) the curvature at the window's edge
                // is off by 1.15e-11 of the weighted samples' size.
                let tol = 1e-11 * (p as f64 / 4.0).max(1.0);
                prop_assert!((sum(&d1) - df(t[at])).abs() <= tol * size(&d1), "d1 at {} of W {} P {}", at, w, p);
                prop_assert!((sum(&d2) - ddf(t[at])).abs() <= tol * size(&d2), "d2 at {} of W {} P {}: error {:e} of size {:e}", at, w, p, (sum(&d2) - ddf(t[at])).abs(), size(&d2));
            }
        }
    }

    #[test]
    fn bunched_times_are_left_to_the_qr() {
        let t = BUNCHED;
        let (mut d1, mut d2) = ([0.0; 5], [0.0; 5]);
        let mut s = Scratch::default();
        assert_eq!(orthogonal(&t, 2, 3, &mut d1, &mut d2, &mut s), None);
        assert_eq!(qr(&t, 2, 3, &mut d1, &mut d2), Err(Singular));
        // Spread apart to a thousandth of the window they are fine for both.
        let t = [1.0, 1.001, 1.002, 1.003, 2.0];
        assert!(orthogonal(&t, 2, 3, &mut d1, &mut d2, &mut s).is_some());
        assert!(qr(&t, 2, 3, &mut d1, &mut d2).is_ok());
    }
}
