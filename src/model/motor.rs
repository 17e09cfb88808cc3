//! DC motors behind gearboxes (SPEC 8): the presets (WPILib's `DCMotor` constants), custom
//! motors, and the constants of the model derived once per wheel.
//!
//! The constants are WPILib's, the model is not quite its `DCMotor`: the free current is the
//! motor's friction, k_t = τ_stall/(I_stall − I_free) (as the common FRC gearing calculators
//! take it), where WPILib's `DCMotor.current(τ)` is τ/K_t with K_t = τ_stall/I_stall. At one
//! torque the two currents differ by n·I_free·(s − τ_m/(n·τ_stall)).

use super::spec::MotorSpec;
use crate::error::{Error, KeyPath, Result, num};

/// A motor's datasheet: nominal voltage, stall torque and current, free current and speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Datasheet {
    /// V_n, V.
    pub nominal_voltage: f64,
    /// τ_stall, N·m.
    pub stall_torque: f64,
    /// I_stall, A.
    pub stall_current: f64,
    /// I_free, A.
    pub free_current: f64,
    /// ω_f, rpm.
    pub free_speed_rpm: f64,
}

/// The presets (WPILib 2026 `DCMotor`): name, V_n, τ_stall, I_stall, I_free, rpm.
pub const PRESETS: [(&str, [f64; 5]); 11] = [
    ("cim", [12.0, 2.42, 133.0, 2.7, 5310.0]),
    ("minicim", [12.0, 1.41, 89.0, 3.0, 5840.0]),
    ("bag", [12.0, 0.43, 53.0, 1.8, 13180.0]),
    ("775pro", [12.0, 0.71, 134.0, 0.7, 18730.0]),
    ("neo", [12.0, 2.6, 105.0, 1.8, 5676.0]),
    ("neo550", [12.0, 0.97, 100.0, 1.4, 11000.0]),
    ("neo_vortex", [12.0, 3.60, 211.0, 3.615, 6784.0]),
    ("falcon500", [12.0, 4.69, 257.0, 1.5, 6380.0]),
    ("falcon500_foc", [12.0, 5.84, 304.0, 1.5, 6080.0]),
    ("kraken_x60", [12.0, 7.09, 366.0, 2.0, 6000.0]),
    ("kraken_x60_foc", [12.0, 9.37, 483.0, 2.0, 5800.0]),
];

/// The most motors `count` may gear to one wheel.
const MAX_COUNT: f64 = 1e6;

/// The datasheet of a preset, by name.
pub fn preset(name: &str) -> Option<Datasheet> {
    PRESETS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, [v, t, is, ifr, rpm])| Datasheet {
            nominal_voltage: *v,
            stall_torque: *t,
            stall_current: *is,
            free_current: *ifr,
            free_speed_rpm: *rpm,
        })
}

/// One wheel's drive: n motors through a gearbox, with the model's constants.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    /// The preset name, or `custom`.
    pub kind: String,
    /// The datasheet of one motor.
    pub datasheet: Datasheet,
    /// n, motors geared to the wheel.
    pub count: u32,
    /// G, motor turns per wheel turn.
    pub gear_ratio: f64,
    /// η_g, gearbox efficiency.
    pub efficiency: f64,
    /// Current limit per motor, A.
    pub current_limit: Option<f64>,
    /// R = V_n/(n·I_stall), Ω.
    pub resistance: f64,
    /// k_v = ω_f/(V_n − R·n·I_free), rad/s per V.
    pub kv: f64,
    /// k_t = τ_stall/(I_stall − I_free), N·m per A.
    pub kt: f64,
}

impl Motor {
    /// Validates a motor of the file; `at` names its keys (`motor.gear_ratio`, or the
    /// wheel's `wheels[1] ('fl').motor.gear_ratio`).
    pub(crate) fn from_spec(spec: &MotorSpec, at: &dyn Fn(&str) -> KeyPath) -> Result<Motor> {
        let bad = |key: &str, problem: String| Err(Error::key(at(key), problem));
        let Some(kind) = spec.kind.clone() else {
            return bad(
                "type",
                "missing: a preset (cim, neo, falcon500, …) or `custom`".into(),
            );
        };
        let custom = [
            ("stall_torque", spec.stall_torque),
            ("stall_current", spec.stall_current),
            ("free_current", spec.free_current),
            ("free_speed", spec.free_speed),
            ("nominal_voltage", spec.nominal_voltage),
        ];
        let datasheet = if kind == "custom" {
            let mut v = [0.0; 5];
            for (slot, (key, value)) in v.iter_mut().zip(custom) {
                match value {
                    None => return bad(key, "missing (a custom motor needs all five of stall_torque, stall_current, free_current, free_speed, nominal_voltage)".into()),
                    Some(x) if !x.is_finite() || x <= 0.0 => {
                        let why = if key == "free_current" {
                            " (the motor's own friction: every motor draws some current unloaded)"
                        } else {
                            ""
                        };
                        return bad(key, format!("must be a finite number > 0{why}, got {}", num(x)));
                    }
                    Some(x) => *slot = x,
                }
            }
            Datasheet {
                stall_torque: v[0],
                stall_current: v[1],
                free_current: v[2],
                free_speed_rpm: v[3],
                nominal_voltage: v[4],
            }
        } else {
            let Some(d) = preset(&kind) else {
                let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
                return bad(
                    "type",
                    format!(
                        "unknown motor '{kind}' (presets: {}; or custom)",
                        names.join(", ")
                    ),
                );
            };
            if let Some((key, _)) = custom.iter().find(|(_, v)| v.is_some()) {
                return bad(
                    key,
                    format!("only for `type: custom`; the preset '{kind}' has its own"),
                );
            }
            d
        };
        if datasheet.free_current >= datasheet.stall_current {
            return bad(
                "free_current",
                format!(
                    "must be less than stall_current ({} A), got {} A",
                    num(datasheet.stall_current),
                    num(datasheet.free_current)
                ),
            );
        }
        let count = match spec.count {
            None => 1,
            Some(c) if c.is_finite() && c >= 1.0 && c.fract() == 0.0 && c <= MAX_COUNT => c as u32,
            Some(c) => {
                return bad(
                    "count",
                    format!(
                        "must be a positive integer up to {}, got {}",
                        num(MAX_COUNT),
                        num(c)
                    ),
                );
            }
        };
        let gear_ratio = match spec.gear_ratio {
            None => return bad("gear_ratio", "missing (motor turns per wheel turn)".into()),
            Some(g) if g.is_finite() && g > 0.0 => g,
            Some(g) => {
                return bad(
                    "gear_ratio",
                    format!("must be a finite number > 0, got {}", num(g)),
                );
            }
        };
        let efficiency = match spec.efficiency {
            None => 1.0,
            Some(e) if e > 0.0 && e <= 1.0 => e,
            Some(e) => return bad("efficiency", format!("must be in (0, 1], got {}", num(e))),
        };
        let current_limit = match spec.current_limit {
            None => None,
            Some(c) if c.is_finite() && c > datasheet.free_current => Some(c),
            Some(c) if c.is_finite() && c > 0.0 => {
                return bad(
                    "current_limit",
                    format!(
                        "must be above the motor's free current ({} A), got {} A: at or below it no current is left for torque once the motor turns",
                        num(datasheet.free_current),
                        num(c)
                    ),
                );
            }
            Some(c) => {
                return bad(
                    "current_limit",
                    format!("must be a finite number > 0 (A per motor), got {}", num(c)),
                );
            }
        };
        let n = f64::from(count);
        let d = datasheet;
        let resistance = d.nominal_voltage / (n * d.stall_current);
        let free_speed = d.free_speed_rpm * std::f64::consts::TAU / 60.0;
        let kv = free_speed / (d.nominal_voltage - resistance * n * d.free_current);
        let kt = d.stall_torque / (d.stall_current - d.free_current);
        if ![resistance, kv, kt]
            .iter()
            .all(|v| v.is_finite() && *v > 0.0)
        {
            return bad(
                "type",
                "the datasheet gives no finite motor constants".into(),
            );
        }
        Ok(Motor {
            kind,
            datasheet,
            count,
            gear_ratio,
            efficiency,
            current_limit,
            resistance,
            kv,
            kt,
        })
    }

    /// The free current of all n motors together, n·I_free, A.
    pub fn total_free_current(&self) -> f64 {
        f64::from(self.count) * self.datasheet.free_current
    }

    /// The current limit of all n motors together, A.
    pub fn total_current_limit(&self) -> Option<f64> {
        self.current_limit.map(|c| c * f64::from(self.count))
    }
}
