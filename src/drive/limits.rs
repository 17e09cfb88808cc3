//! The limit model of one wheel (SPEC 8–10): which limits it has, its ratio to each at one
//! state, and how much slower the state must be run to keep them all.
//!
//! Running a path k times slower (t → k·t) scales the wheel speed by x = 1/k and every
//! inertial quantity (torque, traction, the inertial part of the load) by x², and leaves the
//! weight and the rolling resistance on it alone (their signs as at k = 1). Each limit then
//! reads p(x) ≤ 0 for a function p that is quadratic in x on at most two pieces (the gearbox
//! switches between driving and braking where the torque changes sign), so the least safe k
//! follows from the roots of those quadratics, exactly.

use serde::Serialize;
use smallvec::{SmallVec, smallvec};

use super::quadratic::{Piece, Pieces, first_violation};

use super::battery::{Bus, least_slowdown, plainly_within, supply_ratio};
use super::dynamics::{Dynamics, Split};
use crate::model::motor::Motion;
use crate::model::{Motor, Robot};
use crate::path::State;
use crate::tolerance::{LIMIT, NEGLIGIBLE_FORCE, ROUNDING_GUARD};

/// The kinds of limit a wheel can have, in the order reports list them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
// Not #[non_exhaustive]: a new limit should stop every report and test that matches on the
// limits from compiling until it handles it.
pub enum Limit {
    /// |ω_i| ≤ max_speed.
    Speed,
    /// |T_i| ≤ max_torque.
    Torque,
    /// |V_i| ≤ V_bus (V_b without sag): the motor's torque–speed curve.
    Voltage,
    /// |I_i| ≤ n·current_limit.
    Current,
    /// |V_i·I_i|/V_bus ≤ n·supply_current_limit: what the wheel's controllers draw from the
    /// bus (SPEC 12).
    SupplyCurrent,
    /// |g_i| ≤ μ·N_i: the wheel does not slip.
    Traction,
    /// N_i ≥ 0: the wheel stays on the floor.
    Lift,
    /// V_bus ≥ brownout: a limit of the robot's bus, not of one wheel (SPEC 12); no
    /// [`WheelLimits`] has it.
    Brownout,
}

impl Limit {
    /// Every kind, in report order.
    pub const ALL: &'static [Limit] = &[
        Limit::Speed,
        Limit::Torque,
        Limit::Voltage,
        Limit::Current,
        Limit::SupplyCurrent,
        Limit::Traction,
        Limit::Lift,
        Limit::Brownout,
    ];

    /// The name reports use.
    pub fn name(self) -> &'static str {
        match self {
            Limit::Speed => "speed",
            Limit::Torque => "torque",
            Limit::Voltage => "voltage",
            Limit::Current => "current",
            Limit::SupplyCurrent => "supply_current",
            Limit::Traction => "traction",
            Limit::Lift => "lift",
            Limit::Brownout => "brownout",
        }
    }
}

/// One wheel at one state, split by how each part scales with a slower run.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelState {
    /// ω_i, rad/s (scales with x).
    pub omega: f64,
    /// Whether the wheel rolls (SPEC 2's standstill rule) at k = 1.
    pub rolling: bool,
    /// The inertial part of T_i, N·m (scales with x²).
    pub dynamic_torque: f64,
    /// Rolling resistance on the weight, N·m (does not scale).
    pub static_torque: f64,
    /// g_i, N (scales with x²).
    pub traction: f64,
    /// The weight's share of N_i, N (does not scale).
    pub static_load: f64,
    /// The inertial share of N_i, N (scales with x²).
    pub dynamic_load: f64,
}

impl WheelState {
    /// The state at rest (run infinitely slower): the static parts alone.
    fn at_rest(&self) -> WheelState {
        WheelState {
            omega: 0.0,
            dynamic_torque: 0.0,
            traction: 0.0,
            dynamic_load: 0.0,
            ..*self
        }
    }

    /// T_i at k = 1.
    pub fn torque(&self) -> f64 {
        self.dynamic_torque + self.static_torque
    }

    /// N_i at k = 1.
    pub fn load(&self) -> f64 {
        self.static_load + self.dynamic_load
    }

    /// Whether the wheel rolls, as the motor model reads it.
    fn motion(&self) -> Motion {
        Motion::rolling_if(self.rolling)
    }
}

/// Every wheel's [`WheelState`] at state `s`, given the wheel speeds and torques computed for it
/// (`torque` empty without mass); `splits` is scratch of one entry per wheel.
pub fn wheel_states(
    dynamics: Option<&Dynamics>,
    s: &State,
    (omega, torque): (&[f64], &[f64]),
    splits: &mut [Split],
    out: &mut [WheelState],
) {
    if let Some(d) = dynamics {
        d.split_at(s.pose[2].sin_cos(), s, omega, splits);
    }
    for (i, w) in out.iter_mut().enumerate() {
        let sp = splits[i];
        *w = WheelState {
            omega: omega[i],
            rolling: dynamics.is_some_and(|d| d.rolls(i, omega[i])),
            // The converter's own torque, so that the peaks are those it writes.
            dynamic_torque: torque.get(i).map_or(0.0, |t| t - sp.static_torque),
            static_torque: sp.static_torque,
            traction: sp.traction,
            static_load: sp.static_load,
            dynamic_load: sp.dynamic_load,
        };
    }
}

/// The limits of one wheel, as its robot file gives them.
#[derive(Debug, Clone, PartialEq)]
pub struct WheelLimits {
    /// max_speed, rad/s.
    pub max_speed: Option<f64>,
    /// max_torque, N·m.
    pub max_torque: Option<f64>,
    /// The motor and V_b.
    pub motor: Option<(Motor, f64)>,
    /// μ.
    pub friction: Option<f64>,
    /// The lift check is on (the load model is on).
    pub lift: bool,
    /// M·g/N, the scale of the lift ratio.
    pub fair_load: f64,
}

impl WheelLimits {
    /// The limits of every wheel of `robot`; with `mass`, the motors and traction apply.
    pub fn of(robot: &Robot) -> Vec<WheelLimits> {
        let n = robot.wheels().len() as f64;
        robot
            .wheels()
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let body = robot.body();
                WheelLimits {
                    max_speed: w.max_speed,
                    max_torque: body.and(w.max_torque),
                    motor: body.and(w.motor.clone()).zip(robot.battery_for(i)),
                    friction: body.and_then(|b| b.wheel_friction()),
                    lift: body.is_some_and(|b| b.load_model()),
                    fair_load: body.map_or(0.0, |b| b.mass() * b.gravity() / n),
                }
            })
            .collect()
    }

    /// Whether this wheel has `limit`.
    pub fn has(&self, limit: Limit) -> bool {
        match limit {
            Limit::Speed => self.max_speed.is_some(),
            Limit::Torque => self.max_torque.is_some(),
            Limit::Voltage => self.motor.is_some(),
            Limit::Current => self
                .motor
                .as_ref()
                .is_some_and(|(m, _)| m.current_limit().is_some()),
            Limit::SupplyCurrent => self.supply_limit().is_some(),
            Limit::Traction => self.friction.is_some(),
            Limit::Lift => self.lift,
            Limit::Brownout => false,
        }
    }

    /// The fastest the wheel may turn at constant speed and no load, rad/s: `max_speed`, or
    /// its motors' free speed at V_b (where the voltage limit meets zero torque), whichever is
    /// lower; `None` without either. A free speed below zero (a bus too weak to turn the motors)
    /// counts as 0.
    pub fn speed_limit(&self) -> Option<f64> {
        let free = self
            .motor
            .as_ref()
            .map(|(m, battery)| m.free_speed(*battery).max(0.0));
        match (self.max_speed, free) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// n·supply_current_limit of the wheel's motors, A.
    pub fn supply_limit(&self) -> Option<f64> {
        self.motor
            .as_ref()
            .and_then(|(m, _)| m.total_supply_current_limit())
    }

    /// Current (A) and voltage (V) of the motor in state `s`.
    pub fn electrics(&self, s: &WheelState) -> Option<(f64, f64)> {
        let (m, _) = self.motor.as_ref()?;
        let amps = m.current(s.torque(), s.omega, s.motion());
        Some((amps, m.voltage(s.omega, amps)))
    }

    /// The motor's (V_i, I_i) with state `s` run 1/x times slower: ω·x, T = D·x² + S, the
    /// free current in its sense at k = 1 (as the exact slowdown takes it); (0, 0) without a
    /// motor. At x = 1 this is [`WheelLimits::electrics`], swapped.
    pub fn draw_slowed(&self, s: &WheelState, x: f64) -> (f64, f64) {
        let Some((m, _)) = self.motor.as_ref() else {
            return (0.0, 0.0);
        };
        let free = m.free_current(s.torque(), s.omega, s.motion());
        let (omega, torque) = (s.omega * x, s.dynamic_torque * x * x + s.static_torque);
        let amps = m.motor_torque_current(m.torque(torque, omega)) + free;
        (m.voltage(omega, amps), amps)
    }

    /// Bounds over every slower run (x in [0, 1]) of |V_i| and |I_i| (V, A): the current is
    /// monotone in x (see [`WheelLimits::slowdown`]), so its extremes are at rest and at
    /// k = 1, and |V_i| ≤ |G·ω/k_v| + R·max|I_i|. (0, 0) without a motor.
    pub fn draw_bounds(&self, s: &WheelState) -> (f64, f64) {
        let Some((m, _)) = self.motor.as_ref() else {
            return (0.0, 0.0);
        };
        let amps = self
            .draw_slowed(s, 0.0)
            .1
            .abs()
            .max(self.draw_slowed(s, 1.0).1.abs());
        (m.back_emf(s.omega).abs() + m.resistive_voltage(amps), amps)
    }

    /// A force of a rounding error's size (below [`NEGLIGIBLE_FORCE`] of M·g/N) is zero: a
    /// centre of mass exactly on the line between two wheels leaves the third with 1e-13 N of
    /// load and of traction, whose ratio is noise.
    fn clean(&self, force: f64) -> f64 {
        if force.abs() <= NEGLIGIBLE_FORCE * self.fair_load {
            0.0
        } else {
            force
        }
    }

    /// μ·N_i, the largest |g_i| that does not slip on a normal load `load` (N); `None` without
    /// `wheel_friction`. A rounding error's load counts as none (see `clean`).
    pub fn grip(&self, load: f64) -> Option<f64> {
        Some(self.friction? * self.clean(load))
    }

    /// The ratio of the state to `limit` at k = 1 (> 1: exceeded); `None` without the limit.
    /// Traction on a lifted wheel is infinite; lift is 1 − N_i/(M·g/N), above 1 once N_i < 0.
    pub fn ratio(&self, limit: Limit, s: &WheelState) -> Option<f64> {
        if !self.has(limit) {
            return None;
        }
        Some(match limit {
            Limit::Speed => s.omega.abs() / self.max_speed?,
            Limit::Torque => s.torque().abs() / self.max_torque?,
            Limit::Voltage => self.electrics(s)?.1.abs() / self.motor.as_ref()?.1,
            Limit::Current => {
                let (m, _) = self.motor.as_ref()?;
                self.electrics(s)?.0.abs() / m.total_current_limit()?
            }
            Limit::SupplyCurrent => {
                let (amps, volts) = self.electrics(s)?;
                self.supply_ratio(amps, volts)?
            }
            Limit::Brownout => return None,
            Limit::Traction => {
                let grip = self.grip(s.load())?;
                if self.clean(s.traction) == 0.0 {
                    0.0
                } else if grip > 0.0 {
                    s.traction.abs() / grip
                } else {
                    f64::INFINITY
                }
            }
            Limit::Lift => 1.0 - self.clean(s.load()) / self.fair_load,
        })
    }

    /// The largest [`WheelLimits::ratio`] of the state over every limit the wheel has (0
    /// without limits), with the motor's current and voltage computed once for both.
    pub fn worst_ratio(&self, s: &WheelState) -> f64 {
        let mut worst = 0.0f64;
        for limit in [Limit::Speed, Limit::Torque, Limit::Traction, Limit::Lift] {
            if let Some(r) = self.ratio(limit, s) {
                worst = worst.max(r);
            }
        }
        if let (Some((amps, volts)), Some((m, battery))) = (self.electrics(s), &self.motor) {
            worst = worst.max(volts.abs() / battery);
            if let Some(limit) = m.total_current_limit() {
                worst = worst.max(amps.abs() / limit);
            }
            if let Some(r) = self.supply_ratio(amps, volts) {
                worst = worst.max(r);
            }
        }
        worst
    }

    /// The supply current's ratio at a bus that stays at V_b.
    fn supply_ratio(&self, amps: f64, volts: f64) -> Option<f64> {
        let (_, battery) = self.motor.as_ref()?;
        let bus = Bus {
            power: volts * amps,
            voltage: Some(*battery),
        };
        Some(supply_ratio(&bus, (volts, amps), self.supply_limit()?))
    }

    /// The least slowdown of the supply current at a bus that stays at V_b: |V_i·I_i| is no
    /// quadratic in x, so it is scanned ([`least_slowdown`]) unless plainly within.
    fn supply_slowdown(&self, s: &WheelState) -> f64 {
        let (Some((_, battery)), Some(limit)) = (&self.motor, self.supply_limit()) else {
            return 1.0;
        };
        let (volts, amps) = self.draw_bounds(s);
        if plainly_within(volts * amps, limit * battery) {
            return 1.0;
        }
        least_slowdown(|x| {
            let (v, i) = self.draw_slowed(s, x);
            (v * i).abs() / battery / limit <= LIMIT
        })
    }

    /// The least slowdown k ≥ 1 such that the state run k′ times slower keeps `limit` for
    /// every k′ ≥ k; infinite when no k helps (the limit is broken at rest).
    /// `ratio` is the state's own [`WheelLimits::ratio`] to `limit`, which the caller has.
    pub fn slowdown(&self, limit: Limit, s: &WheelState, ratio: Option<f64>) -> f64 {
        if !self.has(limit) {
            return 1.0;
        }
        if limit == Limit::SupplyCurrent {
            return self.supply_slowdown(s);
        }
        // Speed is linear in x = 1/k, torque, traction and load affine in x²: such a limit
        // holds for every slower run when it holds at rest (x → 0) and as the path is (x = 1).
        if limit != Limit::Voltage
            && limit != Limit::Current
            && ratio.is_none_or(|r| r <= LIMIT)
            && self.holds_near_rest(limit, s)
        {
            return 1.0;
        }
        if self.electrics_hold(limit, s) {
            return 1.0;
        }
        let x = self
            .constraints(limit, s)
            .iter()
            .filter_map(first_violation)
            .fold(f64::INFINITY, f64::min);
        if x == f64::INFINITY {
            1.0
        } else if x <= 0.0 {
            f64::INFINITY
        } else {
            (1.0 / x).max(1.0)
        }
    }

    /// Whether `limit` holds as the run slows towards rest (x → 0⁺). That is its ratio at
    /// rest, except for traction: at rest the wheel pushes nothing, but just short of it the
    /// traction g·x² needs grip μ·N_i that a wheel the weight alone lifts (N_i < 0 at rest)
    /// does not have.
    fn holds_near_rest(&self, limit: Limit, s: &WheelState) -> bool {
        if limit == Limit::Traction {
            return self.clean(s.traction) == 0.0
                || self.friction.unwrap_or(0.0) * self.clean(s.static_load) > 0.0;
        }
        self.ratio(limit, &s.at_rest()).is_none_or(|r| r <= LIMIT)
    }

    /// Whether the current or voltage limit plainly holds for every slower run, without its
    /// pieces: the current I(T(x)) is monotone in x (T = D·x² + S, I(T) nondecreasing, the
    /// free current's sense as at k = 1), so its extremes are at rest and at k = 1; the voltage
    /// is at most |G·ω/k_v| + R·max|I| in size. [`ROUNDING_GUARD`] of headroom keeps this a
    /// shortcut of the exact answer, never a different one.
    fn electrics_hold(&self, limit: Limit, s: &WheelState) -> bool {
        let Some((m, battery)) = &self.motor else {
            return false;
        };
        let free = m.free_current(s.torque(), s.omega, s.motion());
        let amps = |t: f64| (m.motor_torque_current(m.torque(t, s.omega)) + free).abs();
        let most = amps(s.static_torque).max(amps(s.torque()));
        let headroom = 1.0 - ROUNDING_GUARD;
        match limit {
            Limit::Current => m
                .total_current_limit()
                .is_some_and(|c| most <= headroom * c),
            Limit::Voltage => {
                m.back_emf(s.omega).abs() + m.resistive_voltage(most) <= headroom * battery
            }
            _ => false,
        }
    }

    /// The limit as pieces p(x) ≤ 0 over (0, 1].
    fn constraints(&self, limit: Limit, s: &WheelState) -> Pieces {
        match limit {
            Limit::Speed => both(
                smallvec![whole([0.0, s.omega, 0.0])],
                self.max_speed.unwrap_or(f64::INFINITY),
            ),
            Limit::Torque => both(
                smallvec![whole([s.dynamic_torque, 0.0, s.static_torque])],
                self.max_torque.unwrap_or(f64::INFINITY),
            ),
            Limit::Traction if self.clean(s.traction) == 0.0 => Pieces::new(),
            Limit::Traction => {
                let mu = self.friction.unwrap_or(0.0);
                let grip = [mu * s.dynamic_load, 0.0, mu * s.static_load];
                smallvec![
                    whole([s.traction - grip[0], 0.0, -grip[2]]),
                    whole([-s.traction - grip[0], 0.0, -grip[2]]),
                ]
            }
            Limit::Lift if self.clean(s.load()) == 0.0 && self.clean(s.dynamic_load) == 0.0 => {
                Pieces::new()
            }
            Limit::Lift => smallvec![whole([-s.dynamic_load, 0.0, -s.static_load])],
            Limit::Current | Limit::Voltage => self.electric_constraints(limit, s),
            // Neither is a quadratic in x: see `supply_slowdown` and `drive::battery`.
            Limit::SupplyCurrent | Limit::Brownout => Pieces::new(),
        }
    }

    /// The current or voltage limit as pieces, one per direction of the gearbox.
    fn electric_constraints(&self, limit: Limit, s: &WheelState) -> Pieces {
        let Some((m, battery)) = &self.motor else {
            return Pieces::new();
        };
        let free = m.free_current(s.torque(), s.omega, s.motion());
        let pieces: Pieces = gearbox_pieces(s)
            .windows(2)
            .map(|w| {
                let i = current_on_piece(m, s, free, 0.5 * (w[0] + w[1]));
                let c = if limit == Limit::Current {
                    i
                } else {
                    let back_emf = m.back_emf(s.omega);
                    [
                        m.resistive_voltage(i[0]),
                        back_emf,
                        m.resistive_voltage(i[2]),
                    ]
                };
                Piece {
                    lo: w[0],
                    hi: w[1],
                    c,
                }
            })
            .collect();
        let l = if limit == Limit::Current {
            m.total_current_limit().unwrap_or(f64::INFINITY)
        } else {
            *battery
        };
        both(pieces, l)
    }
}

/// p(x) = c₀·x² + c₁·x + c₂ over all of (0, 1].
fn whole(c: [f64; 3]) -> Piece {
    Piece {
        lo: 0.0,
        hi: 1.0,
        c,
    }
}

/// |q| ≤ L as q − L ≤ 0 and −q − L ≤ 0, on each piece of q.
fn both(pieces: Pieces, l: f64) -> Pieces {
    pieces
        .into_iter()
        .flat_map(|p| {
            let [a, b, c] = p.c;
            [
                Piece {
                    c: [a, b, c - l],
                    ..p
                },
                Piece {
                    c: [-a, -b, -c - l],
                    ..p
                },
            ]
        })
        .collect()
}

/// The ends of the pieces of constant gearbox direction over [0, 1]: T(x) = D·x² + S changes
/// sign at most once.
fn gearbox_pieces(s: &WheelState) -> SmallVec<[f64; 3]> {
    let (d, st) = (s.dynamic_torque, s.static_torque);
    let mut cuts: SmallVec<[f64; 3]> = smallvec![0.0, 1.0];
    if d != 0.0 && -st / d > 0.0 && -st / d < 1.0 {
        cuts.insert(1, (-st / d).sqrt());
    }
    cuts
}

/// The current I(x) = i₀·x² + i₂ on the piece of constant gearbox direction around `mid`,
/// with the free current `free` in its sense at k = 1.
fn current_on_piece(m: &Motor, s: &WheelState, free: f64, mid: f64) -> [f64; 3] {
    let (d, st) = (s.dynamic_torque, s.static_torque);
    // τ_m per unit wheel torque on this piece.
    let per = m.torque(d * mid * mid + st, s.omega * mid) / (d * mid * mid + st);
    let per = if per.is_finite() {
        per
    } else {
        m.torque(1.0, s.omega) // T = 0 at mid: either rule gives 0
    };
    [
        m.motor_torque_current(per * d),
        0.0,
        m.motor_torque_current(per * st) + free,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The worst ratio is the largest of the ratios one by one, for wheels with a motor and
    /// a current limit, traction and lift, and without: driving, braking, lifting, at rest.
    #[test]
    fn worst_ratio_is_the_largest_ratio() {
        for yaml in [
            include_str!("../../robots/omni4_dc.yaml"),
            include_str!("../../robots/mecanum_frc.yaml"),
            include_str!("../../robots/ros_omni3.yaml"),
        ] {
            let robot = Robot::from_yaml(yaml).unwrap();
            for l in WheelLimits::of(&robot) {
                for k in 0..200 {
                    let x = f64::from(k);
                    let s = WheelState {
                        omega: 40.0 * (0.37 * x).sin(),
                        rolling: k % 7 != 0,
                        dynamic_torque: 2.0 * (0.91 * x).cos(),
                        static_torque: 0.05 * (0.13 * x).sin(),
                        traction: 60.0 * (0.53 * x).sin(),
                        static_load: 30.0,
                        dynamic_load: 40.0 * (0.29 * x).cos(),
                    };
                    let each = Limit::ALL
                        .iter()
                        .filter_map(|&kind| l.ratio(kind, &s))
                        .fold(0.0, f64::max);
                    assert_eq!(l.worst_ratio(&s), each, "{s:?}");
                }
            }
        }
    }
}
