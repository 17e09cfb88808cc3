//! The one validator: a robot file's schema becomes a [`Robot`], every dialect mapped onto the
//! one general wheel, every value checked and named by its key when it is bad, and the robot
//! refused when it cannot follow an arbitrary path (document section 3, SPEC 1.4).

use std::collections::HashSet;
use std::f64::consts::FRAC_PI_2;

use nalgebra::DMatrix;

use super::chassis::{self, expand};
use super::motor::Motor;
use super::robot::{Body, Matrices, Robot, STANDARD_GRAVITY, max_distance, pseudo_inverse};
use super::spec::{AngleUnit, RobotSpec, WheelSpec};
use super::usable::{check_usable, warnings};
use super::dialect::ModelKind;
use super::wheel::{Convention, Wheel};
use crate::error::{Error, KeyPath, Result, num};

/// Why a key that only torques use is refused in a robot file without `mass`.
const WITHOUT_MASS: &str = "given without `mass`; torques need the mass (add `mass`, or remove this key for kinematics only)";

impl TryFrom<RobotSpec> for Robot {
    type Error = Error;

    fn try_from(spec: RobotSpec) -> Result<Robot> {
        let spec = expand(spec)?;
        let unit = spec.angle_unit;
        let n = spec.wheels.len();
        let mut wheels = Vec::with_capacity(n);
        let mut names = HashSet::new();
        for (i, ws) in spec.wheels.iter().enumerate() {
            let mut wheel = wheel_from_spec(spec.model.wheels(), unit, i, ws)?;
            if let Some(text) = chassis::as_written(&spec, i) {
                wheel.as_written = text;
            }
            wheel.motor = match (&ws.motor, &spec.motor) {
                (Some(m), _) => Some(Motor::from_spec(m, &|key: &str| {
                    KeyPath::wheel(i, &wheel.name, format!("motor.{key}"))
                })?),
                (None, Some(m)) => Some(Motor::from_spec(m, &|key: &str| {
                    KeyPath::top(format!("motor.{key}"))
                })?),
                (None, None) => None,
            };
            if !names.insert(wheel.name.clone()) {
                return Err(Error::key(
                    KeyPath::unnamed_wheel(i, "name"),
                    format!("duplicate wheel name '{}'", wheel.name),
                ));
            }
            wheels.push(wheel);
        }
        check_usable(&wheels)?;

        let body = match spec.mass {
            None => {
                let motor = spec.motor.is_some() || spec.wheels.iter().any(|w| w.motor.is_some());
                for (key, given) in [
                    ("inertia", spec.inertia.is_some()),
                    ("rolling_resistance", spec.rolling_resistance.is_some()),
                    ("gravity", spec.gravity.is_some()),
                    ("wheel_friction", spec.wheel_friction.is_some()),
                    ("center_of_mass", spec.center_of_mass.is_some()),
                    ("com_height", spec.com_height.is_some()),
                    ("motor", motor),
                ] {
                    if given {
                        return Err(Error::key(KeyPath::top(key), WITHOUT_MASS));
                    }
                }
                // A wheel's torque limit and its own inertia are about torques too: without
                // the mass no torque is computed, and `check` would call the limit kept.
                for (i, (ws, wheel)) in spec.wheels.iter().zip(&wheels).enumerate() {
                    for (key, given) in [
                        ("max_torque", ws.max_torque.is_some()),
                        ("inertia", ws.inertia.is_some()),
                    ] {
                        if given {
                            return Err(Error::key(
                                KeyPath::wheel(i, &wheel.name, key),
                                WITHOUT_MASS,
                            ));
                        }
                    }
                }
                None
            }
            Some(mass) => {
                let mass = non_negative("mass", mass)?;
                let max_r = max_distance(&wheels);
                let (inertia, inertia_is_default) = match spec.inertia {
                    Some(j) => (non_negative("inertia", j)?, false),
                    None => (0.5 * mass * max_r * max_r, true),
                };
                if !inertia.is_finite() {
                    return Err(Error::key(
                        KeyPath::top("mass"),
                        format!("{} kg makes the default inertia ½·M·R² overflow", num(mass)),
                    ));
                }
                let rolling_resistance =
                    non_negative("rolling_resistance", spec.rolling_resistance.unwrap_or(0.0))?;
                let gravity = non_negative("gravity", spec.gravity.unwrap_or(STANDARD_GRAVITY))?;
                if !(mass * gravity).is_finite() {
                    return Err(Error::key(
                        KeyPath::top("mass"),
                        format!("{} kg makes the weight M·g overflow", num(mass)),
                    ));
                }
                if !(mass * gravity * rolling_resistance).is_finite() {
                    return Err(Error::key(
                        KeyPath::top("rolling_resistance"),
                        "M·g·η overflows: check mass, gravity and rolling_resistance",
                    ));
                }
                let center_of_mass = match spec.center_of_mass {
                    None => [0.0; 2],
                    Some([x, y]) if x.is_finite() && y.is_finite() => [x, y],
                    Some(_) => {
                        return Err(Error::key(
                            KeyPath::top("center_of_mass"),
                            "must be two finite numbers [c_x, c_y] in metres",
                        ));
                    }
                };
                let com_height = non_negative("com_height", spec.com_height.unwrap_or(0.0))?;
                let wheel_friction = match spec.wheel_friction {
                    None => None,
                    Some(mu) if mu.is_finite() && mu > 0.0 => Some(mu),
                    Some(mu) => {
                        let why = if mu == 0.0 {
                            " (μ = 0 is no traction at all: no wheel could move the robot; \
                             leave the key out to not check traction)"
                        } else {
                            ""
                        };
                        return Err(Error::key(
                            KeyPath::top("wheel_friction"),
                            format!("must be a number > 0, got {}{why}", num(mu)),
                        ));
                    }
                };
                let load_model = spec.center_of_mass.is_some() || spec.com_height.is_some();
                let load_map = load_map(&wheels, center_of_mass)?;
                Some(Body {
                    mass,
                    inertia,
                    inertia_is_default,
                    rolling_resistance,
                    gravity,
                    center_of_mass,
                    com_height,
                    load_model,
                    wheel_friction,
                    load_map,
                })
            }
        };
        let battery = match spec.battery {
            None => None,
            Some(_) if !wheels.iter().any(|w| w.motor.is_some()) => {
                return Err(Error::key(
                    KeyPath::top("battery"),
                    "given, but no wheel has a `motor`",
                ));
            }
            Some(v) if v.is_finite() && v > 0.0 => Some(v),
            Some(v) => {
                return Err(Error::key(
                    KeyPath::top("battery"),
                    format!("must be a number > 0 (volts), got {}", num(v)),
                ));
            }
        };
        let mut robot = Robot {
            name: spec.name,
            model: spec.model,
            battery,
            corrected: Matrices::new(&wheels, Convention::Corrected)?,
            as_printed: Matrices::new(&wheels, Convention::AsPrinted)?,
            wheels,
            body,
            warnings: Vec::new(),
        };
        // A chassis dialect's wheels were written by `chassis`, not by the file: its own
        // angle is wheel_offset.
        let written: &[_] = if spec.model.wheels() == spec.model {
            &spec.wheels
        } else {
            &[]
        };
        robot.warnings = warnings(written, unit, &robot);
        if let Some(v) = spec
            .wheel_offset
            .filter(|v| unit == AngleUnit::Rad && v.abs() > std::f64::consts::TAU)
        {
            robot.warnings.push(format!(
                "wheel_offset: {} rad is more than a full turn; degrees need `angle_unit: deg`",
                num(v)
            ));
        }
        Ok(robot)
    }
}

/// Rows of P⁺ (N×3), P = [1; p_x − c_x; p_y − c_y] (3×N): the minimum-norm normal loads
/// N = P⁺·(M·g, −h·M·a_x, −h·M·a_y) of SPEC 9 (a body-frame acceleration of the centre of
/// mass). P has rank 3 because the contact points are not all on one line.
fn load_map(wheels: &[Wheel], c: [f64; 2]) -> Result<Vec<[f64; 3]>> {
    let n = wheels.len();
    let p = DMatrix::from_fn(3, n, |i, j| match i {
        0 => 1.0,
        1 => wheels[j].position[0] - c[0],
        _ => wheels[j].position[1] - c[1],
    });
    let pinv = pseudo_inverse(&p)?;
    Ok((0..n)
        .map(|i| [pinv[(i, 0)], pinv[(i, 1)], pinv[(i, 2)]])
        .collect())
}

fn non_negative(key: &str, v: f64) -> Result<f64> {
    if !v.is_finite() {
        return Err(Error::key(
            KeyPath::top(key),
            format!("must be a finite number, got {}", num(v)),
        ));
    }
    if v < 0.0 {
        return Err(Error::key(
            KeyPath::top(key),
            format!("must be ≥ 0, got {}", num(v)),
        ));
    }
    Ok(v)
}

/// Why a wheel name cannot be part of a column name that reads back (the reader trims
/// names; a comma or quote splits or quotes the header; a control character is no text).
fn unreadable_name(name: &str) -> Option<&'static str> {
    if name.trim() != name {
        Some("begins or ends with whitespace")
    } else if name.contains([',', '"']) {
        Some("holds a comma or a quote")
    } else if name.chars().any(char::is_control) {
        Some("holds a control character")
    } else {
        None
    }
}

/// The keys each dialect needs and allows, besides `name`, `radius` and `inertia`.
fn dialect_keys(model: ModelKind) -> (&'static [&'static str], &'static [&'static str]) {
    match model {
        ModelKind::Omni => (&["distance", "alpha", "theta"], &[]),
        ModelKind::Roller => (&["distance", "alpha", "delta"], &[]),
        ModelKind::General | ModelKind::Mecanum | ModelKind::OmniRing => {
            (&["position", "direction"], &["roller"])
        }
    }
}

fn wheel_from_spec(model: ModelKind, unit: AngleUnit, i: usize, ws: &WheelSpec) -> Result<Wheel> {
    let name = match &ws.name {
        Some(n) if n.trim().is_empty() => {
            return Err(Error::key(
                KeyPath::unnamed_wheel(i, "name"),
                "must not be empty",
            ));
        }
        Some(n) => {
            if let Some(problem) = unreadable_name(n) {
                return Err(Error::key(
                    KeyPath::unnamed_wheel(i, "name"),
                    format!(
                        "{n:?} {problem}: its columns (omega_{n}, …) would not read back from a CSV file"
                    ),
                ));
            }
            n.clone()
        }
        None => (i + 1).to_string(),
    };
    let at = |key: &str| KeyPath::wheel(i, &name, key);
    let (required, optional) = dialect_keys(model);
    for (key, present) in ws.dialect_keys() {
        let known = required.contains(&key) || optional.contains(&key);
        if present && !known {
            return Err(Error::key(
                at(key),
                format!(
                    "not a key of model {} (it needs {})",
                    model.name(),
                    required.join(", ")
                ),
            ));
        }
        if !present && required.contains(&key) {
            return Err(Error::key(
                at(key),
                format!("missing (model {} needs it)", model.name()),
            ));
        }
    }
    let finite = |key: &str, v: Option<f64>| -> Result<f64> {
        let v = v.unwrap_or(0.0);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Error::key(
                at(key),
                format!("must be a finite number, got {}", num(v)),
            ))
        }
    };
    let radius = match ws.radius {
        None => return Err(Error::key(at("radius"), "missing")),
        Some(r) => finite("radius", Some(r))?,
    };
    if radius <= 0.0 {
        return Err(Error::key(
            at("radius"),
            format!("must be > 0, got {}", num(radius)),
        ));
    }
    let inertia = finite("inertia", ws.inertia)?;
    if inertia < 0.0 {
        return Err(Error::key(
            at("inertia"),
            format!("must be ≥ 0, got {}", num(inertia)),
        ));
    }
    let roller_key = if model == ModelKind::Roller {
        "delta"
    } else {
        "roller"
    };
    let roller_given = finite(roller_key, ws.delta.or(ws.roller))?;
    if roller_given.abs() >= unit.right_angle() {
        return Err(Error::key(
            at(roller_key),
            format!(
                "roller angle must be strictly between -{r} and {r}, got {roller_given}",
                r = unit.right_angle()
            ),
        ));
    }
    let roller = unit.to_rad(roller_given);

    let (position, direction, dialect) = match model {
        ModelKind::Omni | ModelKind::Roller => {
            let distance = finite("distance", ws.distance)?;
            if distance < 0.0 {
                return Err(Error::key(
                    at("distance"),
                    format!("must be ≥ 0, got {}", num(distance)),
                ));
            }
            let alpha = unit.to_rad(finite("alpha", ws.alpha)?);
            if model == ModelKind::Omni {
                let theta = unit.to_rad(finite("theta", ws.theta)?);
                let (s, c) = theta.sin_cos();
                (
                    [-distance * s, distance * c],
                    alpha + FRAC_PI_2,
                    ModelKind::Omni,
                )
            } else {
                let (s, c) = alpha.sin_cos();
                ([distance * c, distance * s], 0.0, ModelKind::Roller)
            }
        }
        ModelKind::General | ModelKind::Mecanum | ModelKind::OmniRing => {
            let [x, y] = ws.position.unwrap_or_default();
            let x = finite("position", Some(x))?;
            let y = finite("position", Some(y))?;
            let direction = unit.to_rad(finite("direction", ws.direction)?);
            ([x, y], direction, ModelKind::General)
        }
    };
    let limit = |key: &str, v: Option<f64>| -> Result<Option<f64>> {
        match v {
            None => Ok(None),
            Some(v) if v.is_finite() && v > 0.0 => Ok(Some(v)),
            Some(v) => Err(Error::key(
                at(key),
                format!("must be a number > 0, got {}", num(v)),
            )),
        }
    };
    let max_speed = limit("max_speed", ws.max_speed)?;
    let max_torque = limit("max_torque", ws.max_torque)?;
    let key_radius = at("radius");
    let key_position = at(if model == ModelKind::General {
        "position"
    } else {
        "distance"
    });
    let wheel = Wheel {
        name,
        position,
        direction,
        roller,
        radius,
        inertia,
        dialect,
        max_speed,
        max_torque,
        motor: None,
        as_written: ws.as_written(unit),
    };
    if wheel
        .row(Convention::Corrected)
        .iter()
        .any(|v| !v.is_finite())
    {
        // Either the radius is so small that 1/(r·cos δ) overflows, or the contact point so
        // far out that its lever arm R/(r·cos δ) does.
        let inverse = 1.0 / (radius * wheel.roller.cos());
        return Err(if inverse.is_finite() {
            let distance = wheel.position[0].hypot(wheel.position[1]);
            Error::key(
                key_position,
                format!(
                    "{} m from the centre makes the spin term R/(r·cos δ) overflow",
                    num(distance)
                ),
            )
        } else {
            Error::key(
                key_radius,
                format!("{} m makes 1/(r·cos δ) overflow", num(radius)),
            )
        });
    }
    Ok(wheel)
}
