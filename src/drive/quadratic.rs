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
pub fn first_violation(p: &Piece) -> Option<f64> {
    let [a, b, c] = p.c;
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
}
