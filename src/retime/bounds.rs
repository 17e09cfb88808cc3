//! The limits of SPEC 10 along a path, at one point: for a squared path speed u = ṡ², the
//! interval of path accelerations a = s̈ that keeps every limit of every wheel.
//!
//! Torque, traction and load are affine in (a, u) ([`PathTerms`]); wheel speed is linear in
//! √u; the motor's current is a nondecreasing, piecewise linear function of the wheel torque
//! (the gearbox loses driving and helps braking, the free current flows with the motion), so
//! its voltage and current limits are an interval of torque for each u, hence of a.

use super::bus::BusBounds;
use super::lines::{Interval, Lines};
use crate::drive::limits::{WheelLimits, WheelState};
use crate::drive::{Dynamics, PathTerms};
use crate::model::motor::{CurrentLaw, Motion};
use crate::model::{Battery, Motor};
use crate::tolerance::{AIM_BELOW, ROUNDING_GUARD};

/// The limits of every wheel, each aimed at (1 − margin) of its value.
pub struct Bounds<'a> {
    limits: Vec<WheelLimits>,
    /// Each wheel's motor constants as the current limits use them.
    motors: Vec<Option<Electric>>,
    /// Some wheel has a motor.
    electric: bool,
    dynamics: Option<&'a Dynamics>,
    /// 1 − margin.
    keep: f64,
    /// The least load kept on a wheel: margin · M·g/N.
    min_load: f64,
    /// The bus's limits (SPEC 12), where the battery sags or a motor limits its supply
    /// current.
    bus: Option<BusBounds>,
}

impl<'a> Bounds<'a> {
    /// The bounds of `limits` (SPEC 10, per wheel) with `dynamics` (a robot with mass).
    pub fn new(limits: Vec<WheelLimits>, dynamics: Option<&'a Dynamics>, margin: f64) -> Self {
        let fair = limits.first().map_or(0.0, |l| l.fair_load);
        // The passes aim below 1 − margin, by what check's rounding needs.
        let keep = (1.0 - margin) * (1.0 - AIM_BELOW);
        Bounds {
            electric: limits.iter().any(|l| l.motor.is_some()),
            motors: limits
                .iter()
                .map(|l| l.motor.as_ref().map(|(m, v)| Electric::new(m, *v, keep)))
                .collect(),
            limits,
            dynamics,
            keep,
            min_load: margin * fair,
            bus: None,
        }
    }

    /// These bounds with the bus of `battery` (the robot's map, if any; SPEC 12) at `margin`:
    /// where it sags, every motor's voltage limit is the bus's (V_bus rises above V_b when the
    /// motors brake), and the brownout and the deliverable power bound P; a supply current
    /// limit bounds |V_i·I_i|. Without either the bounds are as they were.
    pub fn with_bus(mut self, battery: Option<&Battery>, margin: f64) -> Self {
        self.bus = BusBounds::new(battery, &self.limits, margin);
        if self.bus.as_ref().is_some_and(BusBounds::sags) {
            for e in self.motors.iter_mut().flatten() {
                e.battery = f64::INFINITY;
            }
        }
        self
    }

    /// The largest u that the speed limits allow at a point (∞ without speed limits).
    pub fn speed_cap(&self, terms: &[PathTerms]) -> f64 {
        terms
            .iter()
            .zip(&self.limits)
            .filter_map(|(p, l)| l.max_speed.map(|m| (self.keep * m / p.speed.abs()).powi(2)))
            .fold(f64::INFINITY, f64::min)
    }

    /// The feasible a at one point with wheel terms `terms` and squared speed `u`, or `None`
    /// when a speed limit is broken or a limit holds for no a with a measure of by how much;
    /// `tighten` (≤ 1) scales the aim of every limit at this point further down.
    ///
    /// An interval whose ends cross (lo > hi) is empty, its width −(hi − lo) how far apart the
    /// limits are: the passes' root finding reads it as a continuous measure of infeasibility.
    pub fn interval(&self, terms: &[PathTerms], u: f64, tighten: f64) -> Option<Interval> {
        let keep = self.keep * tighten;
        let tight = keep / self.keep;
        let root = u.sqrt();
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        // A tight loop (it runs a few times per point and solve): every limit narrows (lo, hi)
        // by plain comparisons, which keep the ends' values exactly (no NaN arises here).
        let mut narrow = |r: Option<Interval>| -> Option<()> {
            let (a, b) = r?;
            lo = if a > lo { a } else { lo };
            hi = if b < hi { b } else { hi };
            Some(())
        };
        for (i, (p, l)) in terms.iter().zip(&self.limits).enumerate() {
            let omega = p.speed * root;
            if let Some(m) = l.max_speed
                && omega.abs() > keep * m
            {
                return None;
            }
            let Some(d) = self.dynamics else { continue };
            let rolling = d.rolls(i, omega);
            let torque = self.torque_bounds(i, omega, rolling, (keep, tight));
            // Below v_ε `check` drops the rolling resistance (SPEC 2); a wheel the path turns
            // must keep its limits both ways there, so that creeping under v_ε is no way
            // around rolling resistance, and braking to rest cannot lean on it. "Turns" is an
            // exact nonzero q′ here, on purpose: a rounding-sized q′ (a wheel the motion does
            // not turn) only adds the rolling resistance's side to this wheel's limits, which
            // is conservative, never a limit check breaks; exactly 0 (the QR pseudo-inverses
            // give exact zeros on symmetric robots) is a wheel no speed turns, which check
            // never sees rolling. A scaled test would have to prove the reverse: that the
            // wheel stays under v_ε at every speed the passes may reach.
            let (first, second) = match rolling {
                true => (omega.signum(), None),
                false if p.speed != 0.0 => (0.0, Some(p.speed.signum())),
                false => (0.0, None),
            };
            for sign in std::iter::once(first).chain(second) {
                // T(a) = alpha·a + beta.
                let r = d.rolling_terms(i, sign, p.load);
                let alpha = p.torque[0] + r[1];
                let beta = (p.torque[1] + r[2]) * u + r[0];
                narrow(linear_range(alpha, beta, torque))?;
            }
            if !(l.lift || l.friction.is_some()) {
                continue;
            }
            let [n0, na, nu] = p.load;
            // N(a) = na·a + (n0 + nu·u); g(a) = ga·a + gu·u.
            let (nc, gc) = (n0 + nu * u, p.traction[1] * u);
            if l.lift {
                let min_load = self.least_load(tighten, l.fair_load, n0);
                narrow(at_most(-na, nc - min_load))?;
            }
            if let Some(mu) = l.friction {
                let mu = keep * mu;
                let ga = p.traction[0];
                // ±g ≤ μ·N.
                narrow(at_most(ga - mu * na, mu * nc - gc))?;
                narrow(at_most(-ga - mu * na, mu * nc + gc))?;
            }
        }
        if let (Some(bus), Some(d)) = (&self.bus, self.dynamics) {
            return Some(bus.narrow(d, terms, u, (keep, tight), (lo, hi)));
        }
        Some((lo, hi))
    }
}

impl Bounds<'_> {
    /// The least normal load a wheel keeps at a point whose static load (at rest) is `n0`:
    /// the margin's share of the fair load, raised by a repair's `tighten`, but never more
    /// than the static load itself: what no timing changes is not subject to the margin (a
    /// centre of mass that leaves a wheel 0.46 % of its fair share at rest is drivable, if
    /// only slowly, at the default margin of 0.5 %).
    #[inline]
    fn least_load(&self, tighten: f64, fair: f64, n0: f64) -> f64 {
        let aim = self.min_load + (1.0 - tighten) * fair;
        if n0 > 0.0 {
            aim.min(n0 * (1.0 - ROUNDING_GUARD))
        } else {
            aim
        }
    }

    /// Whether [`Bounds::lines`] can give lines at all (no wheel has a motor).
    pub fn has_lines(&self) -> bool {
        !self.electric
    }

    /// [`Bounds::interval`] at one point as [`Lines`] (into `lines`, emptied first), where
    /// every limit is affine in (a, u) once the wheels roll: torque, traction and lift. False
    /// with a motor (its voltage limit has a term in √u) or a limit that bounds u alone.
    pub fn lines(&self, terms: &[PathTerms], tighten: f64, lines: &mut Lines) -> bool {
        let keep = self.keep * tighten;
        lines.from = 0.0;
        lines.to = terms
            .iter()
            .zip(&self.limits)
            .filter_map(|(p, l)| l.max_speed.map(|m| (keep * m / p.speed.abs()).powi(2)))
            .fold(f64::INFINITY, f64::min);
        lines.lower.clear();
        lines.upper.clear();
        let Some(d) = self.dynamics else {
            return true;
        };
        if self.electric {
            return false;
        }
        for (i, (p, l)) in terms.iter().zip(&self.limits).enumerate() {
            // A wheel the path turns rolls from here on (a guard above, for rounding);
            // one it does not turn never rolls, and its rolling resistance is none. An exact
            // test, as in `interval`: a rounding-sized q′ puts `from` beyond any reachable u,
            // where the lines are not used and the interval decides, which is only slower.
            let sign = if p.speed != 0.0 {
                let from =
                    d.rolling_speed_squared(i) / (p.speed * p.speed) * (1.0 + ROUNDING_GUARD);
                lines.from = lines.from.max(from);
                p.speed.signum()
            } else {
                0.0
            };
            if let Some(m) = l.max_torque {
                // T(a) = alpha·a + bu·u + b0 within ±keep·m: both ends have the slope −bu/alpha.
                let r = d.rolling_terms(i, sign, p.load);
                let (alpha, bu, b0) = (p.torque[0] + r[1], p.torque[1] + r[2], r[0]);
                if alpha == 0.0 {
                    // No acceleration turns this wheel's torque here: |bu·u + b0| ≤ m bounds
                    // u alone (an exact zero, on a symmetric robot, since the QR).
                    let m = keep * m;
                    if !(lines.push(0.0, (m - b0, -bu)) && lines.push(0.0, (m + b0, bu))) {
                        return false;
                    }
                    continue;
                }
                let (inv, m) = (1.0 / alpha, keep * m);
                let (lo, hi) = ((-m - b0) * inv, (m - b0) * inv);
                let slope = -bu * inv;
                lines.lower.push((lo.min(hi), slope));
                lines.upper.push((lo.max(hi), slope));
            }
            let [n0, na, nu] = p.load;
            if l.lift {
                let min_load = self.least_load(tighten, l.fair_load, n0);
                if !lines.push(-na, (n0 - min_load, nu)) {
                    return false;
                }
            }
            if let Some(mu) = l.friction {
                let mu = keep * mu;
                let (ga, gu) = (p.traction[0], p.traction[1]);
                // ±g ≤ μ·N.
                if !(lines.push(ga - mu * na, (mu * n0, mu * nu - gu))
                    && lines.push(-ga - mu * na, (mu * n0, mu * nu + gu)))
                {
                    return false;
                }
            }
        }
        true
    }

    /// The wheel torques that keep a wheel's torque, current and voltage limits at wheel
    /// speed `omega` (they do not depend on the path acceleration); crossed ends when none.
    #[inline]
    /// `keep` is the aim at this point, with `tight` its ratio to the robot's.
    fn torque_bounds(
        &self,
        i: usize,
        omega: f64,
        rolling: bool,
        (keep, tight): (f64, f64),
    ) -> Interval {
        let mut torque = (f64::NEG_INFINITY, f64::INFINITY);
        if let Some(m) = self.limits[i].max_torque {
            torque = (-keep * m, keep * m);
        }
        if let Some(e) = &self.motors[i] {
            let (emf, g, free) = (
                e.law.emf_per_speed(),
                e.law.conductance(),
                e.law.free_current(),
            );
            let emf = emf * omega;
            let v = keep * e.battery;
            let mut amps = ((-v - emf) * g, (v - emf) * g);
            if let Some((aim, headroom)) = e.current_aim {
                // Tightening takes from the headroom above the free current, never below it
                // (a limit just above the free current would otherwise close altogether).
                let c = if aim > free {
                    free + tight * headroom
                } else {
                    aim
                };
                amps = (amps.0.max(-c), amps.1.min(c));
            }
            let t = e.law.torque_range(omega, Motion::rolling_if(rolling), amps);
            torque = (torque.0.max(t.0), torque.1.min(t.1));
        }
        torque
    }

    /// The wheel states at one point for (ṡ², s̈) = (u, a), as `check` would judge them.
    pub fn wheel_states(&self, terms: &[PathTerms], u: f64, a: f64) -> Vec<WheelState> {
        terms
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let omega = p.speed * u.sqrt();
                let Some(d) = self.dynamics else {
                    return WheelState {
                        omega,
                        ..WheelState::default()
                    };
                };
                let rolling = d.rolls(i, omega);
                let r = d.rolling_terms(i, d.sign(i, omega), p.load);
                WheelState {
                    omega,
                    rolling,
                    dynamic_torque: p.torque[0] * a + p.torque[1] * u + r[1] * a + r[2] * u,
                    static_torque: r[0],
                    traction: p.traction[0] * a + p.traction[1] * u,
                    static_load: p.load[0],
                    dynamic_load: p.load[1] * a + p.load[2] * u,
                }
            })
            .collect()
    }
}

/// The a with c·a ≤ d.
fn at_most(c: f64, d: f64) -> Option<Interval> {
    if c > 0.0 {
        Some((f64::NEG_INFINITY, d / c))
    } else if c < 0.0 {
        Some((d / c, f64::INFINITY))
    } else if d >= 0.0 {
        Some((f64::NEG_INFINITY, f64::INFINITY))
    } else {
        None
    }
}

/// The a with alpha·a + beta in `range` (crossed ends map to crossed ends).
fn linear_range(alpha: f64, beta: f64, (lo, hi): Interval) -> Option<Interval> {
    if alpha > 0.0 {
        Some(((lo - beta) / alpha, (hi - beta) / alpha))
    } else if alpha < 0.0 {
        Some(((hi - beta) / alpha, (lo - beta) / alpha))
    } else if lo <= beta && beta <= hi {
        Some((f64::NEG_INFINITY, f64::INFINITY))
    } else {
        None
    }
}

/// A wheel's motor (SPEC 8) with the constants the bounds need taken once.
struct Electric {
    /// The motor's current as the bounds invert it.
    law: CurrentLaw,
    /// V_b.
    battery: f64,
    /// n·current_limit at the robot's aim, and how far that is above the free current.
    current_aim: Option<(f64, f64)>,
}

impl Electric {
    fn new(m: &Motor, battery: f64, keep: f64) -> Self {
        let free = m.total_free_current();
        Electric {
            law: m.current_law(),
            battery,
            current_aim: m.total_current_limit().map(|c| (keep * c, keep * c - free)),
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::convert::{Converter, Options};
    use crate::drive::limits::{Limit, wheel_states};
    use crate::drive::{Kinematics, STANDSTILL, Split};
    use crate::frame::{Pose, WorldAccel, WorldTwist};
    use crate::model::{Convention, Robot};
    use crate::path::State;

    /// A figure eight of `n` + 1 poses, turning `spin` rad per loop as it goes: limits that
    /// change along the path.
    pub(in crate::retime) fn eight(n: u32, spin: f64) -> Vec<[f64; 3]> {
        (0..=n)
            .map(|k| {
                let s = f64::from(k) / f64::from(n) * std::f64::consts::TAU;
                [1.5 * s.sin(), 0.75 * (2.0 * s).sin(), spin * s]
            })
            .collect()
    }

    /// The test robot of the retime unit tests: a kiwi of 10 kg on 2 N·m torque boxes, with
    /// `body` added to the robot's keys and `wheel` to every wheel's.
    pub(in crate::retime) fn kiwi(body: &str, wheel: &str) -> Robot {
        let wheels = [
            ("[0, 0.2]", 180),
            ("[-0.173205, -0.1]", 300),
            ("[0.173205, -0.1]", 60),
        ]
        .map(|(at, dir)| {
            format!(
                "  - {{radius: 0.05, position: {at}, direction: {dir}, max_torque: 2{wheel}}}\n"
            )
        })
        .concat();
        Robot::from_yaml(&format!(
            "model: general\nmass: 10\ninertia: 0.2\n{body}wheels:\n{wheels}angle_unit: deg\n"
        ))
        .unwrap()
    }

    /// The ends of a point's interval are where check's own limit model (the converter's
    /// torques and loads at the state (q′·ṡ, q′·s̈ + q″·ṡ²), not the path terms) puts the
    /// largest ratio at the aim, inside it is below: on a curve, with load transfer and a
    /// rolling resistance large enough that its share of the inertial load (per s̈ and per
    /// ṡ²) moves the ends by several per cent.
    #[test]
    fn interval_ends_are_where_checks_model_meets_the_limit_with_load_transfer() {
        let robot = kiwi("rolling_resistance: 0.02\ncom_height: 0.08\n", "");
        let kinematics = Kinematics::new(&robot, Convention::Corrected);
        let dynamics = Dynamics::new(&robot, Convention::Corrected, STANDSTILL).unwrap();
        let margin = 0.01;
        let bounds = Bounds::new(WheelLimits::of(&robot), Some(&dynamics), margin);
        let converter = Converter::new(&robot, Options::default()).unwrap();
        let limits = WheelLimits::of(&robot);
        let (pose, q1, q2) = ([0.3, 0.2, 0.5], [0.6, 0.7, 1.2], [-1.4, 1.2, 0.8]);
        let mut terms = vec![PathTerms::default(); 3];
        dynamics.path_terms(&kinematics, pose, (q1, q2), &mut terms);
        let worst = |u: f64, a: f64| {
            let s = State {
                t: 0.0,
                pose: Pose(pose),
                vel: WorldTwist(q1.map(|v| v * u.sqrt())),
                acc: WorldAccel(std::array::from_fn(|c| q1[c] * a + q2[c] * u)),
            };
            let (mut omega, mut torque) = (vec![0.0; 3], vec![0.0; 3]);
            converter.commands(&s, &mut omega, &mut torque);
            let (mut splits, mut states) =
                (vec![Split::default(); 3], vec![WheelState::default(); 3]);
            wheel_states(
                converter.dynamics(),
                &s,
                (&omega, &torque),
                &mut splits,
                &mut states,
            );
            let ratio = |k| {
                states
                    .iter()
                    .zip(&limits)
                    .filter_map(move |(st, l)| l.ratio(k, st))
            };
            assert!(
                ratio(Limit::Lift).all(|r| r < 0.9),
                "the torque binds, not lift"
            );
            ratio(Limit::Torque).fold(0.0, f64::max)
        };
        // The aim, and the passes' own part below it for check's rounding.
        let aim = (1.0 - margin) * (1.0 - AIM_BELOW);
        for u in [0.3, 2.0] {
            let (lo, hi) = bounds.interval(&terms, u, 1.0).unwrap();
            assert!(lo < hi, "{lo} {hi}");
            for a in [lo, hi] {
                assert!(
                    (worst(u, a) - aim).abs() < 1e-9,
                    "u {u}, a {a}: {}",
                    worst(u, a)
                );
            }
            assert!(worst(u, 0.5 * (lo + hi)) < aim);
            let out = 0.01 * (hi - lo);
            assert!(worst(u, hi + out) > aim && worst(u, lo - out) > aim);
        }
    }

    #[test]
    fn linear_pieces() {
        assert_eq!(linear_range(2.0, 1.0, (-3.0, 5.0)), Some((-2.0, 2.0)));
        assert_eq!(linear_range(-2.0, 1.0, (-3.0, 5.0)), Some((-2.0, 2.0)));
        assert_eq!(linear_range(0.0, 6.0, (-3.0, 5.0)), None);
        assert_eq!(at_most(2.0, 4.0), Some((f64::NEG_INFINITY, 2.0)));
        assert_eq!(at_most(-2.0, 4.0), Some((-2.0, f64::INFINITY)));
        assert_eq!(at_most(0.0, -1.0), None);
    }
}
