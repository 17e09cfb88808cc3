//! DC motors behind gearboxes (SPEC 8): the presets (WPILib's `DCMotor` constants), custom
//! motors, and the model itself, the one place that turns a wheel's torque and speed into the
//! current and voltage of its motors and back.
//!
//! The constants are WPILib's, the model is not quite its `DCMotor`: the free current is the
//! motor's friction, k_t = τ_stall/(I_stall − I_free) (as the common FRC gearing calculators
//! take it), where WPILib's `DCMotor.current(τ)` is τ/K_t with K_t = τ_stall/I_stall. At one
//! torque the two currents differ by n·I_free·(s − τ_m/(n·τ_stall)).
//!
//! Motor speed ω_m = G·ω. Driving (T·ω ≥ 0) the gearbox loses: τ_m = T/(G·η_g); braking the
//! loss helps: τ_m = T·η_g/G. The current I = τ_m/k_t + s_m·n·I_free, where the free current
//! is the motor's own friction, drawn in the sense of motion (s_m = sign ω while the wheel
//! rolls, sign T while it stands); the voltage V = ω_m/k_v + R·I.
//!
//! Nothing here assumes a bus voltage: every quantity that depends on one takes it, so that a
//! voltage that varies along a path (a sagging battery) needs no second model.

mod builder;
mod datasheet;
#[cfg(test)]
mod tests;

pub use builder::MotorBuilder;
pub use datasheet::{Datasheet, PRESETS, preset};

/// Whether a wheel rolls or stands (SPEC 2's standstill rule), which decides the sense of
/// its motors' free current.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// The free current flows in the sense of the wheel's speed.
    Rolling,
    /// The free current flows in the sense of the wheel's torque (none without torque).
    Standing,
}

impl Motion {
    /// [`Motion::Rolling`] when `rolls`, else [`Motion::Standing`].
    #[inline]
    pub fn rolling_if(rolls: bool) -> Motion {
        if rolls {
            Motion::Rolling
        } else {
            Motion::Standing
        }
    }
}

/// Which way power flows through the gearbox (SPEC 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PowerFlow {
    /// T·ω ≥ 0: the motors drive the wheel and the gearbox loses.
    Driving,
    /// T·ω < 0: the wheel drives the motors and the loss helps.
    Braking,
}

impl PowerFlow {
    /// The flow of a wheel with torque `torque` at speed `omega` (a standing wheel drives).
    #[inline]
    pub fn of(torque: f64, omega: f64) -> PowerFlow {
        if torque * omega >= 0.0 {
            PowerFlow::Driving
        } else {
            PowerFlow::Braking
        }
    }
}

/// One wheel's drive: n motors through a gearbox, with the model's constants derived once.
///
/// Built by [`Motor::builder`] or [`Motor::preset`], or from a robot file; every quantity is
/// of the wheel and all n motors together (wheel torque and speed, the n motors' current).
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    /// The preset name, or `custom`.
    kind: String,
    /// The datasheet of one motor.
    datasheet: Datasheet,
    /// n, motors geared to the wheel.
    count: u32,
    /// G, motor turns per wheel turn.
    gear_ratio: f64,
    /// η_g, gearbox efficiency.
    efficiency: f64,
    /// Current limit per motor, A.
    current_limit: Option<f64>,
    /// Supply current limit per motor, A: what it may draw from the bus (SPEC 12).
    supply_current_limit: Option<f64>,
    /// R = V_n/(n·I_stall), Ω.
    resistance: f64,
    /// k_v = ω_f/(V_n − R·n·I_free), rad/s per V.
    kv: f64,
    /// k_t = τ_stall/(I_stall − I_free), N·m per A.
    kt: f64,
}

impl Motor {
    /// The motor of validated parts with its constants, or `None` if they are not finite
    /// and positive.
    fn derive(
        kind: String,
        datasheet: Datasheet,
        count: u32,
        (gear_ratio, efficiency, current_limit): (f64, f64, Option<f64>),
        supply_current_limit: Option<f64>,
    ) -> Option<Motor> {
        let n = f64::from(count);
        let d = datasheet;
        let resistance = d.nominal_voltage / (n * d.stall_current);
        let free_speed = d.free_speed_rpm * std::f64::consts::TAU / 60.0;
        let kv = free_speed / (d.nominal_voltage - resistance * n * d.free_current);
        let kt = d.stall_torque / (d.stall_current - d.free_current);
        [resistance, kv, kt]
            .iter()
            .all(|v| v.is_finite() && *v > 0.0)
            .then_some(Motor {
                kind,
                datasheet,
                count,
                gear_ratio,
                efficiency,
                current_limit,
                supply_current_limit,
                resistance,
                kv,
                kt,
            })
    }

    /// The preset name, or `custom`.
    pub fn kind(&self) -> &str {
        &self.kind
    }

    /// The datasheet of one motor.
    pub fn datasheet(&self) -> &Datasheet {
        &self.datasheet
    }

    /// n, motors geared to the wheel.
    pub fn count(&self) -> u32 {
        self.count
    }

    /// G, motor turns per wheel turn.
    pub fn gear_ratio(&self) -> f64 {
        self.gear_ratio
    }

    /// η_g, the gearbox efficiency.
    pub fn efficiency(&self) -> f64 {
        self.efficiency
    }

    /// The current limit per motor, A.
    pub fn current_limit(&self) -> Option<f64> {
        self.current_limit
    }

    /// The supply current limit per motor, A: what its controller may draw from the bus.
    pub fn supply_current_limit(&self) -> Option<f64> {
        self.supply_current_limit
    }

    /// The supply current limit of all n motors together, A.
    pub fn total_supply_current_limit(&self) -> Option<f64> {
        self.supply_current_limit.map(|c| c * f64::from(self.count))
    }

    /// R = V_n/(n·I_stall), Ω: the n motors' resistance.
    pub fn resistance(&self) -> f64 {
        self.resistance
    }

    /// k_v = ω_f/(V_n − R·n·I_free), motor rad/s per V.
    pub fn kv(&self) -> f64 {
        self.kv
    }

    /// k_t = τ_stall/(I_stall − I_free), N·m of one motor per A.
    pub fn kt(&self) -> f64 {
        self.kt
    }

    /// The free current of all n motors together, n·I_free, A.
    pub fn total_free_current(&self) -> f64 {
        f64::from(self.count) * self.datasheet.free_current
    }

    /// The current limit of all n motors together, A.
    pub fn total_current_limit(&self) -> Option<f64> {
        self.current_limit.map(|c| c * f64::from(self.count))
    }

    /// τ_m, the torque of all n motors together (N·m) for wheel torque `torque` at wheel
    /// speed `omega`, through the gearbox's loss.
    #[inline]
    pub fn torque(&self, torque: f64, omega: f64) -> f64 {
        match PowerFlow::of(torque, omega) {
            PowerFlow::Driving => torque / (self.gear_ratio * self.efficiency),
            PowerFlow::Braking => torque * self.efficiency / self.gear_ratio,
        }
    }

    /// τ_m/k_t: the current (A) the n motors draw for their torque `motor_torque` (N·m), beyond
    /// their free current.
    #[inline]
    pub fn motor_torque_current(&self, motor_torque: f64) -> f64 {
        motor_torque / self.kt
    }

    /// s_m·n·I_free: the free current (A) of a wheel with torque `torque` at speed `omega`,
    /// signed in the sense it flows.
    #[inline]
    pub fn free_current(&self, torque: f64, omega: f64, motion: Motion) -> f64 {
        let sense = match motion {
            Motion::Rolling => omega.signum(),
            Motion::Standing if torque == 0.0 => 0.0,
            Motion::Standing => torque.signum(),
        };
        sense * self.total_free_current()
    }

    /// I, the current of all n motors together (A) for wheel torque `torque` at wheel speed
    /// `omega`.
    #[inline]
    pub fn current(&self, torque: f64, omega: f64, motion: Motion) -> f64 {
        self.motor_torque_current(self.torque(torque, omega))
            + self.free_current(torque, omega, motion)
    }

    /// G·ω/k_v: the back-EMF (V) at wheel speed `omega`.
    #[inline]
    pub fn back_emf(&self, omega: f64) -> f64 {
        self.gear_ratio * omega / self.kv
    }

    /// R·I: the voltage (V) across the motors' resistance at current `current`.
    #[inline]
    pub fn resistive_voltage(&self, current: f64) -> f64 {
        self.resistance * current
    }

    /// V, the voltage across the motors (V) at wheel speed `omega` drawing `current`.
    #[inline]
    pub fn voltage(&self, omega: f64, current: f64) -> f64 {
        self.back_emf(omega) + self.resistive_voltage(current)
    }

    /// The wheel torque (N·m) the motors give driving and rolling forwards at current
    /// `current` (all n motors, A): k_t·(I − n·I_free)·G·η_g, the inverse of
    /// [`Motor::current`] there.
    pub fn torque_at_current(&self, current: f64) -> f64 {
        self.kt * (current - self.total_free_current()) * self.gear_ratio * self.efficiency
    }

    /// The driving wheel torque (N·m) at the current limit, if there is one.
    pub fn torque_at_current_limit(&self) -> Option<f64> {
        self.total_current_limit()
            .map(|c| self.torque_at_current(c))
    }

    /// The current (A) the motors draw at rest across `bus_voltage` (V): V_b/R.
    pub fn stall_current(&self, bus_voltage: f64) -> f64 {
        bus_voltage / self.resistance
    }

    /// The wheel's stall torque (N·m) at `bus_voltage`: the torque at rest drawing V_b/R.
    /// Below R·n·I_free (the voltage the free current alone needs) it is negative: such a bus
    /// cannot even turn the motors unloaded.
    pub fn stall_torque(&self, bus_voltage: f64) -> f64 {
        self.torque_at_current(self.stall_current(bus_voltage))
    }

    /// The wheel's free speed (rad/s) at `bus_voltage`: V_b = G·ω/k_v + R·n·I_free; negative
    /// below R·n·I_free, where the motors stand.
    pub fn free_speed(&self, bus_voltage: f64) -> f64 {
        self.kv * (bus_voltage - self.resistance * self.total_free_current()) / self.gear_ratio
    }

    /// Wheel torque per ampere above the free current (N·m/A): G·η_g·k_t driving,
    /// G·k_t/η_g braking.
    pub fn torque_per_amp(&self, flow: PowerFlow) -> f64 {
        match flow {
            PowerFlow::Driving => self.gear_ratio * self.efficiency * self.kt,
            PowerFlow::Braking => self.gear_ratio * self.kt / self.efficiency,
        }
    }

    /// The current as the retime bounds invert it, its constants taken once.
    pub fn current_law(&self) -> CurrentLaw {
        CurrentLaw {
            emf: self.gear_ratio / self.kv,
            conductance: 1.0 / self.resistance,
            free: self.total_free_current(),
            per_amp: (
                self.torque_per_amp(PowerFlow::Driving),
                self.torque_per_amp(PowerFlow::Braking),
            ),
        }
    }
}

/// A wheel's motor current as a function of its torque and speed, in the affine pieces the
/// retime bounds invert: the current through the resistance is (V − e·ω)/R, and the torque a
/// current gives is linear on each side of T = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurrentLaw {
    /// G/k_v.
    emf: f64,
    /// 1/R.
    conductance: f64,
    /// n·I_free.
    free: f64,
    /// Wheel torque per ampere above the free current, driving and braking.
    per_amp: (f64, f64),
}

impl CurrentLaw {
    /// G/k_v: the back-EMF (V) per rad/s of wheel speed.
    #[inline]
    pub fn emf_per_speed(&self) -> f64 {
        self.emf
    }

    /// 1/R, S.
    #[inline]
    pub fn conductance(&self) -> f64 {
        self.conductance
    }

    /// n·I_free, A.
    #[inline]
    pub fn free_current(&self) -> f64 {
        self.free
    }

    /// The wheel torques T whose motor current I(T) lies in `amps`, at wheel speed `omega`.
    ///
    /// I(T) = τ_m(T)/k_t + s_m·n·I_free is nondecreasing in T, linear on each side of T = 0
    /// and possibly jumping at 0 (a standing wheel's free current follows the sign of T).
    /// Crossed ends (lo > hi) give crossed ends.
    pub fn torque_range(&self, omega: f64, motion: Motion, (lo, hi): (f64, f64)) -> (f64, f64) {
        let (drive, brake) = self.per_amp;
        // Torque per ampere for T > 0 and T < 0: driving when T·ω ≥ 0 (SPEC 8).
        let (kp, kn) = if omega < 0.0 {
            (brake, drive)
        } else if omega > 0.0 {
            (drive, brake)
        } else {
            (drive, drive)
        };
        // The free current's offset for T > 0, T = 0, T < 0.
        let (fp, f0, fneg) = match motion {
            Motion::Rolling => {
                let f = omega.signum() * self.free;
                (f, f, f)
            }
            Motion::Standing => (self.free, 0.0, -self.free),
        };
        let t_hi = if fp <= hi {
            (hi - fp) * kp
        } else if f0 <= hi {
            0.0
        } else {
            ((hi - fneg) * kn).min(0.0)
        };
        let t_lo = if fneg >= lo {
            (lo - fneg) * kn
        } else if f0 >= lo {
            0.0
        } else {
            ((lo - fp) * kp).max(0.0)
        };
        (t_lo, t_hi)
    }
}
