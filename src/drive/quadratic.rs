//! The one piece of algebra the slowdown needs: on a piece [lo, hi] of (0, 1], the least x at
//! which a quadratic c2·x² + c1·x + c0 turns positive (a limit starts to be broken).

use smallvec::SmallVec;

/// A limit's pieces: at most 2 gearbox pieces × 2 signs (no allocation per sample).
pub type Pieces = SmallVec<[Piece; 4]>;

/// A quadratic c2·x² + c1·x + c0 on [lo, hi].
#[derive(Debug, Clone, Copy)]
pub struct Piece {
    /// Left end.
    pub lo: f64,
    /// Right end.
    pub hi: f64,
    /// [c2, c1, c0].
    pub c: [f64; 3],
}

/// The least x in [lo, hi) with p(x) > 0, if any (x = 0: broken at rest).
///
/// The coefficients are first scaled by a power of two that brings the largest to [1, 2):
/// the roots are the same, bit for bit where nothing overflows, and b² − 4ac no longer
/// overflows when a coefficient is beyond 1e154 (a gear ratio of 1e160 has a back-EMF term of
/// that size, and the overflowed discriminant gave no root: a slowdown of 1). A coefficient
/// that is itself infinite or NaN (a motor speed beyond f64) counts as broken from `lo` on:
/// no slowdown that f64 can write keeps the limit, so none is claimed.
pub fn first_violation(p: &Piece) -> Option<f64> {
    let [a, b, c] = p.c;
    if c == f64::NEG_INFINITY && a.is_finite() && b.is_finite() {
        return None;
    }
    if !(a.is_finite() && b.is_finite() && c.is_finite()) {
        return Some(p.lo);
    }
    let scale = power_of_two_below(a.abs().max(b.abs()).max(c.abs()));
    let [a, b, c] = [a, b, c].map(|v| v / scale);
    let value = |x: f64| (a * x + b) * x + c;
    let slope = |x: f64| 2.0 * a * x + b;
    let (v, d) = (value(p.lo), slope(p.lo));
    if v > 0.0 || (v == 0.0 && (d > 0.0 || (d == 0.0 && a > 0.0))) {
        return Some(p.lo);
    }
    // p(lo) ≤ 0: the first root in (lo, hi) where p turns positive.
    let mut roots = [f64::NAN; 2];
    if a == 0.0 {
        if b != 0.0 {
            roots[0] = -c / b;
        }
    } else {
        let disc = b * b - 4.0 * a * c;
        if disc >= 0.0 {
            // The numerically stable pair q/a and c/q.
            let q = -0.5 * (b + if b >= 0.0 { 1.0 } else { -1.0 } * disc.sqrt());
            roots = if q == 0.0 {
                [0.0, f64::NAN]
            } else {
                [q / a, c / q]
            };
        }
    }
    if roots[1] < roots[0] {
        roots.swap(0, 1);
    }
    roots
        .into_iter()
        .find(|&r| r > p.lo && r < p.hi && slope(r) > 0.0)
}

/// The largest power of two not above `m` (1 for 0 and subnormal m, whose scaling gains
/// nothing).
fn power_of_two_below(m: f64) -> f64 {
    if m < f64::MIN_POSITIVE {
        1.0
    } else {
        f64::from_bits(m.to_bits() & (0x7ff << 52))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn piece(c: [f64; 3]) -> Piece {
        Piece {
            lo: 0.0,
            hi: 1.0,
            c,
        }
    }

    #[test]
    fn first_violation_finds_the_crossing() {
        // 8x² − 4 > 0 from x = 1/√2.
        let x = first_violation(&piece([8.0, 0.0, -4.0])).unwrap();
        assert!((x - 0.5f64.sqrt()).abs() < 1e-15);
        // 3x − 1: from 1/3.
        assert!((first_violation(&piece([0.0, 3.0, -1.0])).unwrap() - 1.0 / 3.0).abs() < 1e-15);
        // Never positive on (0, 1].
        assert_eq!(first_violation(&piece([1.0, 0.0, -2.0])), None);
        assert_eq!(first_violation(&piece([-1.0, 0.5, -0.1])), None);
        // Broken at rest.
        assert_eq!(first_violation(&piece([0.0, 0.0, 0.5])), Some(0.0));
        // x² − 3x + 2 = (x − 1)(x − 2) is positive below 1: broken at rest too.
        assert_eq!(first_violation(&piece([1.0, -3.0, 2.0])), Some(0.0));
        // −(x − 0.2)(x − 0.6) > 0 between 0.2 and 0.6.
        let x = first_violation(&piece([-1.0, 0.8, -0.12])).unwrap();
        assert!((x - 0.2).abs() < 1e-15, "{x}");
    }

    /// The least x with p(x) > 0 by scanning 200 001 points of [lo, hi): an independent,
    /// slow answer to compare with.
    fn scanned(p: &Piece) -> Option<f64> {
        let [a, b, c] = p.c;
        let n = 200_000;
        (0..n)
            .map(|k| p.lo + (p.hi - p.lo) * k as f64 / n as f64)
            .find(|&x| a * x * x + b * x + c > 1e-12)
    }

    proptest::proptest! {
        #[test]
        fn first_violation_agrees_with_a_scan(
            a in -5.0..5.0f64,
            b in -5.0..5.0f64,
            c in -2.0..1.0f64,
            lo in 0.0..0.6f64,
            width in 0.1..0.4f64,
        ) {
            let p = Piece { lo, hi: lo + width, c: [a, b, c] };
            let got = first_violation(&p);
            let want = scanned(&p);
            match (got, want) {
                (None, None) => {}
                (Some(g), Some(w)) => proptest::prop_assert!(
                    (g - w).abs() <= 2e-5 * width + 1e-9,
                    "{p:?}: {g} vs scan {w}"
                ),
                // A root within a scan step of hi, or a tangency the scan cannot see.
                (Some(g), None) => proptest::prop_assert!(
                    p.hi - g <= 2e-5 * width || (a * g * g + b * g + c).abs() < 1e-9,
                    "{p:?}: {g}, scan none"
                ),
                (None, Some(w)) => proptest::prop_assert!(
                    p.hi - w <= 2e-5 * width,
                    "{p:?}: none, scan {w}"
                ),
            }
        }
    }

    #[test]
    fn edges_of_first_violation() {
        let at = |lo: f64, hi: f64, c: [f64; 3]| first_violation(&Piece { lo, hi, c });
        // Zero at lo and rising: broken right there; zero and falling: not.
        assert_eq!(at(0.5, 1.0, [0.0, 1.0, -0.5]), Some(0.5));
        assert_eq!(at(0.5, 1.0, [0.0, -1.0, 0.5]), None);
        // Zero with zero slope at lo, opening upwards: broken there; downwards: not.
        assert_eq!(at(0.5, 1.0, [1.0, -1.0, 0.25]), Some(0.5));
        assert_eq!(at(0.5, 1.0, [-1.0, 1.0, -0.25]), None);
        // A double root inside (tangency from below) is not a crossing.
        assert_eq!(at(0.0, 1.0, [-1.0, 1.0, -0.25]), None);
        // Roots on both sides of b = 0, and negative b: the first crossing upwards.
        let x = at(0.2, 1.0, [1.0, -0.2, -0.35]).unwrap();
        assert!((x - 0.7).abs() < 1e-12, "{x}");
        let x = at(0.0, 1.0, [-2.0, 2.2, -0.48]).unwrap();
        assert!((x - 0.3).abs() < 1e-12, "{x}");
        // A crossing exactly at hi belongs to the next piece.
        assert_eq!(at(0.0, 0.5, [0.0, 2.0, -1.0]), None);
    }

    /// Scaling the coefficients by any power of two leaves the answer as it is, up to where
    /// b² alone would overflow (1e160) or underflow (1e-170), and an infinite coefficient is
    /// broken from lo on (issue 20, finding 3: a gear ratio of 1e160 gave a slowdown of 1).
    #[test]
    fn first_violation_is_scale_free() {
        let cases = [
            [8.0, 0.0, -4.0],
            [0.0, 3.0, -1.0],
            [-1.0, 0.8, -0.12],
            [1e-3, 250.0, -12.0],
            [1.0, -0.2, -0.35],
        ];
        for c in cases {
            let want = first_violation(&piece(c));
            for e in [-560, -300, -1, 1, 300, 530, 600] {
                let s = 2f64.powi(e / 2) * 2f64.powi(e - e / 2);
                let got = first_violation(&piece(c.map(|v| v * s)));
                assert_eq!(got, want, "{c:?} × 2^{e}");
            }
        }
        // The back-EMF line of a 1e160 gear ratio: ω_m/k_v·x − 12 > 0 from x = 12/(ω_m/k_v).
        let x = first_violation(&piece([1e-160, 3e160, -12.0])).unwrap();
        assert!((x - 4e-160).abs() <= 1e-15 * 4e-160, "{x:e}");
        assert_eq!(
            first_violation(&piece([0.0, f64::INFINITY, -12.0])),
            Some(0.0)
        );
        assert_eq!(first_violation(&piece([f64::NAN, 1.0, -12.0])), Some(0.0));
        assert_eq!(first_violation(&piece([1.0, 1.0, f64::NEG_INFINITY])), None);
    }
}
