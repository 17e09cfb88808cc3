//! Building a [`Motor`]: the one validator, for a robot file's motor and a library user's.

use super::{Datasheet, Motor, PRESETS, preset};
use crate::error::{Error, KeyPath, Result, num};
use crate::model::spec::MotorSpec;

/// The most motors `count` may gear to one wheel.
const MAX_COUNT: f64 = 1e6;

/// A motor under construction: a datasheet and a gear ratio are needed, the rest has
/// defaults (one motor, a lossless gearbox, no current limit). [`MotorBuilder::build`]
/// validates it.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorBuilder {
    kind: String,
    datasheet: Datasheet,
    /// A float, so that a file's count (a YAML number) is validated here too.
    count: f64,
    gear_ratio: Option<f64>,
    efficiency: f64,
    current_limit: Option<f64>,
    supply_current_limit: Option<f64>,
}

/// A built motor as a robot file would write it: its preset (or `custom` with the datasheet),
/// count, gear ratio, efficiency and current limit. So a [`Motor`] goes on a robot through
/// `RobotBuilder::motor` or `WheelSpec::motor`, and is validated there once more, as a file's.
impl From<&Motor> for MotorSpec {
    fn from(m: &Motor) -> MotorSpec {
        let mut spec = MotorSpec::new(m.kind());
        spec.count = Some(f64::from(m.count()));
        spec.gear_ratio = Some(m.gear_ratio());
        spec.efficiency = Some(m.efficiency());
        spec.current_limit = m.current_limit();
        spec.supply_current_limit = m.supply_current_limit();
        if m.kind() == "custom" {
            let d = m.datasheet();
            spec.stall_torque = Some(d.stall_torque);
            spec.stall_current = Some(d.stall_current);
            spec.free_current = Some(d.free_current);
            spec.free_speed = Some(d.free_speed_rpm);
            spec.nominal_voltage = Some(d.nominal_voltage);
        }
        spec
    }
}

impl From<Motor> for MotorSpec {
    fn from(m: Motor) -> MotorSpec {
        MotorSpec::from(&m)
    }
}

impl Motor {
    /// A motor of datasheet `datasheet` (its kind `custom`).
    pub fn builder(datasheet: Datasheet) -> MotorBuilder {
        MotorBuilder::new("custom".into(), datasheet)
    }

    /// A motor of the preset `name` ([`PRESETS`]), or `None` if there is no such preset.
    pub fn preset(name: &str) -> Option<MotorBuilder> {
        preset(name).map(|d| MotorBuilder::new(name.into(), d))
    }

    /// Validates a motor of the file; `at` names its keys (`motor.gear_ratio`, or the
    /// wheel's `wheels[1] ('fl').motor.gear_ratio`).
    pub(crate) fn from_spec(spec: &MotorSpec, at: &dyn Fn(&str) -> KeyPath) -> Result<Motor> {
        let Some(kind) = spec.kind.clone() else {
            return Err(Error::key(
                at("type"),
                "missing: a preset (cim, neo, falcon500, …) or `custom`",
            ));
        };
        let datasheet = if kind == "custom" {
            custom_datasheet(spec, at)?
        } else {
            preset_datasheet(&kind, spec, at)?
        };
        MotorBuilder {
            count: spec.count.unwrap_or(1.0),
            gear_ratio: spec.gear_ratio,
            efficiency: spec.efficiency.unwrap_or(1.0),
            current_limit: spec.current_limit,
            supply_current_limit: spec.supply_current_limit,
            ..MotorBuilder::new(kind, datasheet)
        }
        .build_at(at)
    }
}

/// A datasheet key of a custom motor: its name in the file, its value there, its field.
struct Key {
    name: &'static str,
    given: fn(&MotorSpec) -> Option<f64>,
    field: fn(&mut Datasheet) -> &mut f64,
}

/// A custom motor's keys, in the order the file's messages name them.
const KEYS: [Key; 5] = [
    Key {
        name: "stall_torque",
        given: |s| s.stall_torque,
        field: |d| &mut d.stall_torque,
    },
    Key {
        name: "stall_current",
        given: |s| s.stall_current,
        field: |d| &mut d.stall_current,
    },
    Key {
        name: "free_current",
        given: |s| s.free_current,
        field: |d| &mut d.free_current,
    },
    Key {
        name: "free_speed",
        given: |s| s.free_speed,
        field: |d| &mut d.free_speed_rpm,
    },
    Key {
        name: "nominal_voltage",
        given: |s| s.nominal_voltage,
        field: |d| &mut d.nominal_voltage,
    },
];

/// What is wrong with `value` for the datasheet key `key`, if anything: each is a finite
/// number > 0.
fn field_problem(key: &str, value: f64) -> Option<String> {
    if value.is_finite() && value > 0.0 {
        return None;
    }
    let why = if key == "free_current" {
        " (the motor's own friction: every motor draws some current unloaded)"
    } else {
        ""
    };
    Some(format!(
        "must be a finite number > 0{why}, got {}",
        num(value)
    ))
}

/// A custom motor's datasheet: all five keys, each valid, checked in order.
fn custom_datasheet(spec: &MotorSpec, at: &dyn Fn(&str) -> KeyPath) -> Result<Datasheet> {
    let mut d = Datasheet {
        nominal_voltage: 0.0,
        stall_torque: 0.0,
        stall_current: 0.0,
        free_current: 0.0,
        free_speed_rpm: 0.0,
    };
    for key in &KEYS {
        let Some(x) = (key.given)(spec) else {
            let all: Vec<&str> = KEYS.iter().map(|k| k.name).collect();
            return Err(Error::key(
                at(key.name),
                format!(
                    "missing (a custom motor needs all five of {})",
                    all.join(", ")
                ),
            ));
        };
        if let Some(problem) = field_problem(key.name, x) {
            return Err(Error::key(at(key.name), problem));
        }
        *(key.field)(&mut d) = x;
    }
    Ok(d)
}

/// A preset's datasheet, which a custom motor's keys may not amend.
fn preset_datasheet(
    kind: &str,
    spec: &MotorSpec,
    at: &dyn Fn(&str) -> KeyPath,
) -> Result<Datasheet> {
    let Some(d) = preset(kind) else {
        let names: Vec<&str> = PRESETS.iter().map(|(n, _)| *n).collect();
        return Err(Error::key(
            at("type"),
            format!(
                "unknown motor '{kind}' (presets: {}; or custom)",
                names.join(", ")
            ),
        ));
    };
    if let Some(key) = KEYS.iter().find(|k| (k.given)(spec).is_some()) {
        return Err(Error::key(
            at(key.name),
            format!("only for `type: custom`; the preset '{kind}' has its own"),
        ));
    }
    Ok(d)
}

impl MotorBuilder {
    fn new(kind: String, datasheet: Datasheet) -> Self {
        MotorBuilder {
            kind,
            datasheet,
            count: 1.0,
            gear_ratio: None,
            efficiency: 1.0,
            current_limit: None,
            supply_current_limit: None,
        }
    }

    /// n, motors geared to the wheel (default 1).
    pub fn count(mut self, count: u32) -> Self {
        self.count = f64::from(count);
        self
    }

    /// G, motor turns per wheel turn (required).
    pub fn gear_ratio(mut self, gear_ratio: f64) -> Self {
        self.gear_ratio = Some(gear_ratio);
        self
    }

    /// η_g, the gearbox efficiency in (0, 1] (default 1).
    pub fn efficiency(mut self, efficiency: f64) -> Self {
        self.efficiency = efficiency;
        self
    }

    /// The current limit per motor, A (default none).
    pub fn current_limit(mut self, amps: f64) -> Self {
        self.current_limit = Some(amps);
        self
    }

    /// The supply current limit per motor, A: what its controller may draw from the bus
    /// (default none).
    pub fn supply_current_limit(mut self, amps: f64) -> Self {
        self.supply_current_limit = Some(amps);
        self
    }

    /// The motor, or an error naming the field (`gear_ratio`, `free_current`, …) at fault.
    pub fn build(self) -> Result<Motor> {
        self.build_at(&|key: &str| KeyPath::top(key))
    }

    /// [`MotorBuilder::build`] with the keys named by `at`.
    fn build_at(self, at: &dyn Fn(&str) -> KeyPath) -> Result<Motor> {
        let bad = |key: &str, problem: String| Err(Error::key(at(key), problem));
        let mut d = self.datasheet;
        for key in &KEYS {
            if let Some(problem) = field_problem(key.name, *(key.field)(&mut d)) {
                return bad(key.name, problem);
            }
        }
        if d.free_current >= d.stall_current {
            return bad(
                "free_current",
                format!(
                    "must be less than stall_current ({} A), got {} A",
                    num(d.stall_current),
                    num(d.free_current)
                ),
            );
        }
        let c = self.count;
        if !(c.is_finite() && c >= 1.0 && c.fract() == 0.0 && c <= MAX_COUNT) {
            return bad(
                "count",
                format!(
                    "must be a positive integer up to {}, got {}",
                    num(MAX_COUNT),
                    num(c)
                ),
            );
        }
        let gear_ratio = match self.gear_ratio {
            None => return bad("gear_ratio", "missing (motor turns per wheel turn)".into()),
            Some(g) if g.is_finite() && g > 0.0 => g,
            Some(g) => {
                return bad(
                    "gear_ratio",
                    format!("must be a finite number > 0, got {}", num(g)),
                );
            }
        };
        let e = self.efficiency;
        if !(e > 0.0 && e <= 1.0) {
            return bad("efficiency", format!("must be in (0, 1], got {}", num(e)));
        }
        if let Some(problem) = current_limit_problem(self.current_limit, d.free_current) {
            return bad("current_limit", problem);
        }
        if let Some(c) = self.supply_current_limit
            && !(c.is_finite() && c > 0.0)
        {
            return bad(
                "supply_current_limit",
                format!(
                    "must be a finite number > 0 (A per motor, drawn from the bus), got {}",
                    num(c)
                ),
            );
        }
        let supply = self.supply_current_limit;
        Motor::derive(
            self.kind,
            d,
            c as u32,
            (gear_ratio, e, self.current_limit),
            supply,
        )
        .ok_or_else(|| Error::key(at("type"), "the datasheet gives no finite motor constants"))
    }
}

/// What is wrong with a current limit per motor, if anything: it must leave current for
/// torque above the free current.
fn current_limit_problem(limit: Option<f64>, free_current: f64) -> Option<String> {
    match limit {
        None => None,
        Some(c) if c.is_finite() && c > free_current => None,
        Some(c) if c.is_finite() && c > 0.0 => Some(format!(
            "must be above the motor's free current ({} A), got {} A: at or below it no current is left for torque once the motor turns",
            num(free_current),
            num(c)
        )),
        Some(c) => Some(format!(
            "must be a finite number > 0 (A per motor), got {}",
            num(c)
        )),
    }
}
