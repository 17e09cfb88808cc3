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
use super::pieces::{Affine, Piece, Quads, edges, pieces, product, representative, sublevel};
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
