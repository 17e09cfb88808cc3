//! The piecewise quadratics of the bus limits ([`super::bus`]): the s̈ axis cut into pieces
//! between the wheels' gearbox switches, on which every wheel's current and voltage are
//! affine and P a quadratic, and the set where a function made of quadratics on those pieces is
//! at most 0, from the quadratics' roots.

use smallvec::SmallVec;

use super::lines::Interval;

/// A quadratic c2·a² + c1·a + c0.
pub(super) type Quadratic = [f64; 3];

/// (I, V) of a wheel as affine functions of a: ((i1, i0), (v1, v0)).
pub(super) type Affine = ((f64, f64), (f64, f64));

/// A piece (l, r) of the a axis with P as a quadratic and every wheel's (I, V) there.
pub(super) struct Piece {
    pub(super) l: f64,
    pub(super) r: f64,
    pub(super) power: Quadratic,
    pub(super) wheels: SmallVec<[Option<Affine>; 8]>,
}

/// (v1·a + v0)·(i1·a + i0) as a quadratic.
pub(super) fn product((v1, v0): (f64, f64), (i1, i0): (f64, f64)) -> Quadratic {
    [v1 * i1, v1 * i0 + v0 * i1, v0 * i0]
}

/// The pieces of (lo, hi) between sorted `breaks` (within it).
pub(super) fn pieces(breaks: &[f64], (lo, hi): Interval) -> SmallVec<[(f64, f64); 9]> {
    let mut out = SmallVec::new();
    let mut from = lo;
    for &b in breaks {
        out.push((from, b));
        from = b;
    }
    out.push((from, hi));
    out
}

/// A point inside (l, r), which may be unbounded.
pub(super) fn representative(l: f64, r: f64) -> f64 {
    match (l.is_finite(), r.is_finite()) {
        (true, true) => 0.5 * (l + r),
        (true, false) => l + l.abs().max(1.0),
        (false, true) => r - r.abs().max(1.0),
        (false, false) => 0.0,
    }
}

/// Quadratics on sub-pieces (l, r, q).
pub(super) type Quads = SmallVec<[(f64, f64, Quadratic); 16]>;

/// A function of a given as quadratics on pieces: `f(piece, out)` pushes (l′, r′, q) for
/// sub-pieces of the piece.
pub(super) type OnPieces<'a> = dyn Fn(&Piece, &mut Quads) + 'a;

/// The set where a piecewise quadratic function is ≤ 0 over `pieces`, as one interval: the
/// component with most room where the set falls apart (a regenerating motor's supply current,
/// whose hole leaves a band of hard braking beyond it), `None`-free crossed ends where it is
/// empty, apart by the width the nearest quadratic lacks.
pub(super) fn sublevel(pieces: &[Piece], f: &OnPieces<'_>) -> Option<Interval> {
    let mut quads = Quads::new();
    for p in pieces {
        f(p, &mut quads);
    }
    if quads.is_empty() {
        return Some((f64::NEG_INFINITY, f64::INFINITY));
    }
    let mut parts: SmallVec<[Interval; 8]> = SmallVec::new();
    for &(l, r, q) in &quads {
        for (a, b) in below_zero(q) {
            let (a, b) = (a.max(l), b.min(r));
            if a > b {
                continue;
            }
            match parts.last_mut() {
                Some(last) if last.1 >= a => last.1 = last.1.max(b),
                _ => parts.push((a, b)),
            }
        }
    }
    if let Some(best) = parts
        .iter()
        .copied()
        .max_by(|x, y| (x.1 - x.0).total_cmp(&(y.1 - y.0)))
    {
        return Some(best);
    }
    // Empty: the least value of the function, and how far its quadratic is from a root.
    let (mut at, mut least, mut curve) = (0.0, f64::INFINITY, 0.0);
    for &(l, r, [c2, c1, c0]) in &quads {
        let vertex = if c2 > 0.0 {
            -c1 / (2.0 * c2)
        } else {
            l.max(r.min(0.0))
        };
        let a = vertex.clamp(l, r);
        let a = if a.is_finite() {
            a
        } else {
            representative(l, r)
        };
        let v = (c2 * a + c1) * a + c0;
        if v < least {
            (at, least, curve) = (a, v, c2);
        }
    }
    let width = if curve > 0.0 {
        (least / curve).sqrt()
    } else {
        least.max(0.0)
    };
    Some((at + width, at - width))
}

/// The set where a convex piecewise quadratic function is ≤ 0 over `pieces` (an interval), by
/// its ends alone: from the left for the lower end where `need[0]`, from the right for the
/// upper where `need[1]` (else the pieces' own end), each scan stopping at the first sub-piece
/// that holds some of the set; [`sublevel`] where the set is empty, for its measure.
pub(super) fn edges(pieces: &[Piece], need: [bool; 2], f: &OnPieces<'_>) -> Option<Interval> {
    let (first, last) = (pieces.first()?, pieces.last()?);
    let mut quads = Quads::new();
    let mut lower = None;
    if need[0] {
        'scan: for p in pieces {
            quads.clear();
            f(p, &mut quads);
            for &(l, r, q) in &quads {
                let set = below_zero(q);
                let meets = |s: &&Interval| s.0.max(l) <= s.1.min(r);
                if let Some(a) = set.iter().find(meets).map(|s| s.0.max(l)) {
                    lower = Some(a);
                    break 'scan;
                }
            }
        }
    } else {
        lower = Some(first.l);
    }
    let Some(lower) = lower else {
        return sublevel(pieces, f);
    };
    let mut upper = None;
    if need[1] {
        'back: for p in pieces.iter().rev() {
            quads.clear();
            f(p, &mut quads);
            for &(l, r, q) in quads.iter().rev() {
                let set = below_zero(q);
                let meets = |s: &&Interval| s.0.max(l) <= s.1.min(r);
                if let Some(b) = set.iter().rev().find(meets).map(|s| s.1.min(r)) {
                    upper = Some(b);
                    break 'back;
                }
            }
        }
    } else {
        upper = Some(last.r);
    }
    match upper {
        Some(upper) => Some((lower, upper)),
        None => sublevel(pieces, f),
    }
}

/// The a where c2·a² + c1·a + c0 ≤ 0: at most two intervals (two where it opens downwards).
pub(super) fn below_zero([c2, c1, c0]: Quadratic) -> SmallVec<[Interval; 2]> {
    let mut out = SmallVec::new();
    let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
    if c2 == 0.0 {
        if c1 > 0.0 {
            out.push((ninf, -c0 / c1));
        } else if c1 < 0.0 {
            out.push((-c0 / c1, inf));
        } else if c0 <= 0.0 {
            out.push((ninf, inf));
        }
        return out;
    }
    let disc = c1 * c1 - 4.0 * c2 * c0;
    if disc < 0.0 {
        if c2 < 0.0 {
            out.push((ninf, inf));
        }
        return out;
    }
    // The numerically stable pair q/c2 and c0/q.
    let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
    let (mut r1, mut r2) = if q == 0.0 {
        (0.0, 0.0)
    } else {
        (q / c2, c0 / q)
    };
    if r2 < r1 {
        std::mem::swap(&mut r1, &mut r2);
    }
    if c2 > 0.0 {
        out.push((r1, r2));
    } else {
        out.push((ninf, r1));
        out.push((r2, inf));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn below_zero_of_each_shape() {
        let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
        // (a − 1)(a − 3) ≤ 0 on [1, 3].
        assert_eq!(below_zero([1.0, -4.0, 3.0]).as_slice(), &[(1.0, 3.0)]);
        // −(a − 1)(a − 3) ≤ 0 outside (1, 3).
        assert_eq!(
            below_zero([-1.0, 4.0, -3.0]).as_slice(),
            &[(ninf, 1.0), (3.0, inf)]
        );
        assert!(below_zero([1.0, 0.0, 1.0]).is_empty());
        assert_eq!(below_zero([0.0, 2.0, -4.0]).as_slice(), &[(ninf, 2.0)]);
        assert_eq!(below_zero([0.0, 0.0, 1.0]).len(), 0);
    }

    /// A convex function of pieces keeps one interval, and an empty set crosses its ends by the
    /// width its quadratic lacks.
    #[test]
    fn the_sublevel_set_of_pieces() {
        let (inf, ninf) = (f64::INFINITY, f64::NEG_INFINITY);
        let pieces: Vec<Piece> = pieces(&[0.0], (ninf, inf))
            .into_iter()
            .map(|(l, r)| Piece {
                l,
                r,
                power: [0.0; 3],
                wheels: SmallVec::new(),
            })
            .collect();
        // a² − 4 on both sides of 0, seen as two pieces: [−2, 2].
        let f = |p: &Piece, out: &mut Quads| out.push((p.l, p.r, [1.0, 0.0, -4.0]));
        assert_eq!(sublevel(&pieces, &f), Some((-2.0, 2.0)));
        let g = |p: &Piece, out: &mut Quads| out.push((p.l, p.r, [1.0, -2.0, 5.0]));
        // (a − 1)² + 4 > 0: crossed ends 1 ± 2.
        assert_eq!(sublevel(&pieces, &g), Some((3.0, -1.0)));
    }
}
