//! The bus limits of SPEC 12 at one point of the path, as an interval of s̈ for a fixed ṡ²:
//! V_bus ≥ brownout·(1 + M), the battery's deliverable power, every motor's |V_i| ≤ V_bus and
//! the supply current |V_i·I_i| ≤ n·supply_current_limit·V_bus.
//!
//! At fixed ṡ every wheel's torque is affine in s̈, its current piecewise affine (the gearbox
//! switches between driving and braking where the torque changes sign), so on each piece
//! between the wheels' switches P = Σ V_i·I_i is a quadratic, convex over all pieces. V_bus
//! ≥ v is R_b·P ≤ v·(V_b − v) for v ≥ V_b/2 (the larger root), that is
//! max(v − V_b/2, 0)² + R_b·P − V_b²/4 ≤ 0: with v = |V_i|/keep (convex in s̈, affine on each
//! piece of its own sign) a quadratic on every piece, whose roots give the interval exactly.
//! The supply current with a bus that does not sag is |P_i| ≤ keep·n·c·V_b, a quadratic too.
//! With a sagging bus it is no quadratic (P_i/V_bus); it is left to the rounds' check and
//! repair, which judge it at V_bus.

use smallvec::SmallVec;

use super::lines::Interval;
use crate::drive::battery::power_for_bus;
use crate::drive::limits::WheelLimits;
use crate::drive::{Dynamics, PathTerms};
use crate::model::motor::Motion;
use crate::model::{Battery, Motor};
use crate::tolerance::AIM_BELOW;

/// The bus limits of a robot whose battery sags, or whose motors limit their supply current.
pub struct BusBounds {
    /// The battery map; `None`: a bus that stays at each motor's V_b.
    battery: Option<Battery>,
    /// brownout·(1 + M), aimed [`AIM_BELOW`] further, V (`None` without a brownout).
    floor: Option<f64>,
    /// Per wheel: its motor, V_b and n·supply_current_limit.
    motors: Vec<Option<(Motor, f64, Option<f64>)>>,
}

/// A quadratic c2·a² + c1·a + c0.
type Quadratic = [f64; 3];

/// A wheel's current on either side of the s̈ where its torque changes sign: I = i1·a + i0.
#[derive(Clone, Copy)]
struct Draw {
    /// G·ω/k_v, V.
    emf: f64,
    /// R of the wheel's motors, Ω.
    resistance: f64,
    /// The s̈ of the switch (∞: none).
    at: f64,
    /// (i1, i0) below and above it.
    sides: [(f64, f64); 2],
}

impl Draw {
    /// (I, V) as affine functions of a on the side holding `a`.
    fn at(&self, a: f64) -> ((f64, f64), (f64, f64)) {
        let (i1, i0) = self.sides[usize::from(a > self.at)];
        let r = self.resistance;
        ((i1, i0), (r * i1, self.emf + r * i0))
    }
}

impl BusBounds {
    /// The bus limits of `limits` (every wheel's) with `battery` (the robot's map), aimed at
    /// (1 − `margin`); `None` where the bus neither sags nor limits a supply current: the
    /// wheels' own limits are then all there is.
    pub fn new(battery: Option<&Battery>, limits: &[WheelLimits], margin: f64) -> Option<Self> {
        let sags = battery.is_some_and(Battery::sags);
        let supply = limits.iter().any(|l| l.supply_limit().is_some());
        if !(sags || supply) {
            return None;
        }
        Some(BusBounds {
            battery: battery.copied().filter(Battery::sags),
            floor: battery
                .filter(|b| b.sags())
                .and_then(Battery::brownout)
                .map(|b| b * (1.0 + margin) / (1.0 - AIM_BELOW)),
            motors: limits
                .iter()
                .map(|l| {
                    let (m, vb) = l.motor.as_ref()?;
                    Some((m.clone(), *vb, l.supply_limit()))
                })
                .collect(),
        })
    }

    /// Whether the bus sags: the motors' voltage limits are then the bus's, not V_b.
    pub fn sags(&self) -> bool {
        self.battery.is_some()
    }

    /// Narrows `(lo, hi)`, the point's interval under the wheels' own limits, by the bus's
    /// at wheel terms `terms` and speed² `u`; `keep` the aim of the motor limits here, `tight`
    /// its ratio to the robot's (a repair's). Crossed ends where nothing is left, apart by a
    /// continuous measure of how far.
    pub fn narrow(
        &self,
        d: &Dynamics,
        terms: &[PathTerms],
        u: f64,
        (keep, tight): (f64, f64),
        (lo, hi): Interval,
    ) -> Interval {
        if lo > hi {
            // Crossed already: the wheels' own limits measure how far.
            return (lo, hi);
        }
        let draws: SmallVec<[Option<Draw>; 8]> = terms
            .iter()
            .enumerate()
            .map(|(i, p)| draw(d, i, p, u, self.motors.get(i)?.as_ref()?))
            .collect();
        let active = self.active(&draws, keep, tight, (lo, hi));
        if active.is_empty() {
            return (lo, hi);
        }
        // The pieces within (lo, hi) between the wheels' switches, each with every wheel's
        // (I, V) as affine functions and P as a quadratic there.
        let mut breaks: SmallVec<[f64; 8]> = draws
            .iter()
            .flatten()
            .map(|w| w.at)
            .filter(|&a| a > lo && a < hi)
            .collect();
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        let pieces: SmallVec<[Piece; 9]> = pieces(&breaks, (lo, hi))
            .into_iter()
            .map(|(l, r)| {
                let rep = representative(l, r);
                let mut power = [0.0; 3];
                let mut wheels: SmallVec<[Option<Affine>; 8]> = SmallVec::new();
                for w in &draws {
                    let w = w.map(|w| w.at(rep));
                    if let Some((i, v)) = w {
                        let p = product(v, i);
                        power = std::array::from_fn(|c| power[c] + p[c]);
                    }
                    wheels.push(w);
                }
                Piece {
                    l,
                    r,
                    power,
                    wheels,
                }
            })
            .collect();
        let (mut lo, mut hi) = (lo, hi);
        for (constraint, need) in active {
            let set = match constraint {
                Constraint::Power(most) => {
                    let rb = self.battery.map_or(0.0, |b| b.resistance());
                    edges(&pieces, need, &|p, out| {
                        let q = p.power;
                        out.push((p.l, p.r, [rb * q[0], rb * q[1], rb * (q[2] - most)]));
                    })
                }
                Constraint::Voltage(i) => match &self.battery {
                    Some(b) => edges(&pieces, need, &|p, out| voltage_on(p, i, keep, b, out)),
                    None => continue,
                },
                Constraint::Supply(i, sign, most) => sublevel(&pieces, &|p, out| {
                    if let Some((c, v)) = p.wheels[i] {
                        let q = product(v, c);
                        out.push((p.l, p.r, [sign * q[0], sign * q[1], sign * q[2] - most]));
                    }
                }),
            };
            let (a, b) = set.unwrap_or((f64::INFINITY, f64::NEG_INFINITY));
            lo = lo.max(a);
            hi = hi.min(b);
        }
        (lo, hi)
    }

    /// The bus limits that may bind within (lo, hi), each with which of its ends it may move
    /// (lower, upper): P and every voltage limit's function of a are convex, so one that an
    /// end keeps leaves that end where it is; a regenerating motor's power is at most
    /// emf²/(4·R).
    fn active(
        &self,
        draws: &[Option<Draw>],
        keep: f64,
        tight: f64,
        (lo, hi): Interval,
    ) -> SmallVec<[(Constraint, [bool; 2]); 8]> {
        let mut out = SmallVec::new();
        // (V_i, I_i) of every wheel at a, and P there (`None` at an unbounded end).
        let at = |a: f64| {
            a.is_finite().then(|| {
                let vi: SmallVec<[Option<(f64, f64)>; 8]> = draws
                    .iter()
                    .map(|w| {
                        w.map(|w| {
                            let ((i1, i0), (v1, v0)) = w.at(a);
                            (v1 * a + v0, i1 * a + i0)
                        })
                    })
                    .collect();
                let p: f64 = vi.iter().flatten().map(|(v, i)| v * i).sum();
                (p, vi)
            })
        };
        let ends = [at(lo), at(hi)];
        if let Some(b) = &self.battery {
            let (vb, rb) = (b.voltage(), b.resistance());
            let quarter = 0.25 * vb * vb;
            let most = self
                .floor
                .map_or(f64::INFINITY, |f| power_for_bus(b, f / tight))
                .min(keep * quarter / rb);
            let need = ends
                .each_ref()
                .map(|e| !e.as_ref().is_some_and(|(p, _)| *p <= most));
            if need.contains(&true) {
                out.push((Constraint::Power(most), need));
            }
            // max(|V_i|/keep − V_b/2, 0)² + R_b·P − V_b²/4 ≤ 0 at a.
            let keeps = |p: f64, v: f64| {
                let w = (v.abs() / keep - 0.5 * vb).max(0.0);
                w * w + rb * p - quarter <= 0.0
            };
            for (i, w) in draws.iter().enumerate() {
                if w.is_none() {
                    continue;
                }
                let need = ends.each_ref().map(|e| {
                    !e.as_ref()
                        .is_some_and(|(p, vi)| vi[i].is_some_and(|(v, _)| keeps(*p, v)))
                });
                if need.contains(&true) {
                    out.push((Constraint::Voltage(i), need));
                }
            }
            return out;
        }
        for (i, w) in draws.iter().enumerate() {
            let (Some(w), Some(Some((_, vb, Some(c))))) = (w, self.motors.get(i)) else {
                continue;
            };
            let most = keep * c * vb;
            let within = |e: &Option<Ends>| {
                e.as_ref()
                    .is_some_and(|(_, vi)| vi[i].is_none_or(|(v, c)| v * c <= most))
            };
            if !(within(&ends[0]) && within(&ends[1])) {
                out.push((Constraint::Supply(i, 1.0, most), [true; 2]));
            }
            if w.emf * w.emf / (4.0 * w.resistance) > most {
                out.push((Constraint::Supply(i, -1.0, most), [true; 2]));
            }
        }
        out
    }
}

/// P and every wheel's (V_i, I_i) at one end of an interval.
type Ends = (f64, SmallVec<[Option<(f64, f64)>; 8]>);

/// A bus limit at one point.
#[derive(Clone, Copy)]
enum Constraint {
    /// P ≤ the power (W) the bus delivers above its floor.
    Power(f64),
    /// Wheel i's |V_i| ≤ keep·V_bus.
    Voltage(usize),
    /// Wheel i's sign·P_i ≤ the power (W) of its supply current limit at V_b.
    Supply(usize, f64, f64),
}

/// (I, V) of a wheel as affine functions of a: ((i1, i0), (v1, v0)).
type Affine = ((f64, f64), (f64, f64));

/// A piece (l, r) of the a axis with P as a quadratic and every wheel's (I, V) there.
struct Piece {
    l: f64,
    r: f64,
    power: Quadratic,
    wheels: SmallVec<[Option<Affine>; 8]>,
}

/// Wheel `i`'s max(|V_i|/keep − V_b/2, 0)² + R_b·P − V_b²/4 on piece `p`, by sub-pieces of
/// V_i's sign and of |V_i|/keep against V_b/2.
fn voltage_on(p: &Piece, i: usize, keep: f64, b: &Battery, out: &mut Quads) {
    let Some((_, (v1, v0))) = p.wheels[i] else {
        return;
    };
    let (vb, rb) = (b.voltage(), b.resistance());
    let (v1, v0) = (v1 / keep, v0 / keep);
    let half = 0.5 * vb;
    let mut cuts: SmallVec<[f64; 3]> = SmallVec::new();
    if v1 != 0.0 {
        for level in [-half, 0.0, half] {
            let a = (level - v0) / v1;
            if a > p.l && a < p.r {
                cuts.push(a);
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    let ends: SmallVec<[f64; 5]> = std::iter::once(p.l)
        .chain(cuts.iter().copied())
        .chain(std::iter::once(p.r))
        .collect();
    let q = p.power;
    let base = [rb * q[0], rb * q[1], rb * q[2] - half * half];
    for w in ends.windows(2) {
        let v = v1 * representative(w[0], w[1]) + v0;
        if v.abs() <= half {
            out.push((w[0], w[1], base));
            continue;
        }
        let s = v.signum();
        let (w1, w0) = (s * v1, s * v0 - half);
        let q = [
            w1 * w1 + base[0],
            2.0 * w1 * w0 + base[1],
            w0 * w0 + base[2],
        ];
        out.push((w[0], w[1], q));
    }
}

/// (v1·a + v0)·(i1·a + i0) as a quadratic.
fn product((v1, v0): (f64, f64), (i1, i0): (f64, f64)) -> Quadratic {
    [v1 * i1, v1 * i0 + v0 * i1, v0 * i0]
}

/// Wheel `i`'s current as affine pieces in a at speed² `u`, as `check` computes it: the torque
/// T = ta·a + tb with the rolling resistance in the sense of the wheel's motion, the motor's
/// current on either side of T = 0. `None` for a wheel without a motor.
fn draw(
    d: &Dynamics,
    i: usize,
    p: &PathTerms,
    u: f64,
    motor: &(Motor, f64, Option<f64>),
) -> Option<Draw> {
    let m = &motor.0;
    let omega = p.speed * u.sqrt();
    let motion = Motion::rolling_if(d.rolls(i, omega));
    let r = d.rolling_terms(i, d.sign(i, omega), p.load);
    let (ta, tb) = (p.torque[0] + r[1], (p.torque[1] + r[2]) * u + r[0]);
    // (current per N·m, free current) for T > 0 and T < 0.
    let side = |t: f64| {
        let per = m.motor_torque_current(m.torque(t, omega)) / t;
        (per, m.free_current(t, omega, motion))
    };
    let (pos, neg) = (side(1.0), side(-1.0));
    let line = |(per, free): (f64, f64)| (per * ta, per * tb + free);
    let (at, sides) = if ta > 0.0 {
        (-tb / ta, [line(neg), line(pos)])
    } else if ta < 0.0 {
        (-tb / ta, [line(pos), line(neg)])
    } else {
        let i0 = m.current(tb, omega, motion);
        (f64::INFINITY, [(0.0, i0), (0.0, i0)])
    };
    Some(Draw {
        emf: m.back_emf(omega),
        resistance: m.resistance(),
        at,
        sides,
    })
}

/// The pieces of (lo, hi) between sorted `breaks` (within it).
fn pieces(breaks: &[f64], (lo, hi): Interval) -> SmallVec<[(f64, f64); 9]> {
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
fn representative(l: f64, r: f64) -> f64 {
    match (l.is_finite(), r.is_finite()) {
        (true, true) => 0.5 * (l + r),
        (true, false) => l + l.abs().max(1.0),
        (false, true) => r - r.abs().max(1.0),
        (false, false) => 0.0,
    }
}

/// Quadratics on sub-pieces (l, r, q).
type Quads = SmallVec<[(f64, f64, Quadratic); 16]>;

/// A function of a given as quadratics on pieces: `f(piece, out)` pushes (l′, r′, q) for
/// sub-pieces of the piece.
type OnPieces<'a> = dyn Fn(&Piece, &mut Quads) + 'a;

/// The set where a piecewise quadratic function is ≤ 0 over `pieces`, as one interval: the
/// component with most room where the set falls apart (a regenerating motor's supply current,
/// whose hole leaves a band of hard braking beyond it), `None`-free crossed ends where it is
/// empty, apart by the width the nearest quadratic lacks.
fn sublevel(pieces: &[Piece], f: &OnPieces<'_>) -> Option<Interval> {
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
fn edges(pieces: &[Piece], need: [bool; 2], f: &OnPieces<'_>) -> Option<Interval> {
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
fn below_zero([c2, c1, c0]: Quadratic) -> SmallVec<[Interval; 2]> {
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
