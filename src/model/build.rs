//! The one validator: a robot file's schema becomes a [`Robot`], every dialect mapped onto the
//! one general wheel, every value checked and named by its key when it is bad, and the robot
//! refused when it cannot follow an arbitrary path (document section 3, SPEC 1.4).
//!
//! Each step is its own function, in the order the checks run (the first bad key is the one
//! reported): the chassis written out as wheels, each wheel (`wheel_from_spec`), the wheel
//! set (`check_usable`), the body, the battery, then the warnings.

use std::collections::HashSet;

use nalgebra::DMatrix;

use super::battery::Battery;
use super::chassis::{self, expand};
use super::motor::Motor;
use super::robot::{Body, Matrices, Robot, STANDARD_GRAVITY, max_distance, pseudo_inverse};
use super::spec::{AngleUnit, BatterySpec, RobotSpec};
use super::usable::{check_usable, warnings};
use super::wheel::{Convention, Wheel};
use crate::error::{Error, KeyPath, Result, num};
use wheel_keys::wheel_from_spec;

mod wheel_keys;

/// Why a key that only torques use is refused in a robot file without `mass`.
const WITHOUT_MASS: &str = "given without `mass`; torques need the mass (add `mass`, or remove this key for kinematics only)";

impl TryFrom<RobotSpec> for Robot {
    type Error = Error;

    fn try_from(spec: RobotSpec) -> Result<Robot> {
        let spec = expand(spec)?;
        let wheels = wheels_from_spec(&spec)?;
        check_usable(&wheels)?;
        let body = match spec.mass {
            None => {
                refuse_torque_keys(&spec, &wheels)?;
                None
            }
            Some(mass) => Some(body_from_spec(&spec, mass, &wheels)?),
        };
        let (battery, battery_map) = battery(spec.battery, &wheels)?;
        let mut robot = Robot {
            name: spec.name.clone(),
            model: spec.model,
            battery,
            battery_map,
            corrected: Matrices::new(&wheels, Convention::Corrected)?,
            as_printed: Matrices::new(&wheels, Convention::AsPrinted)?,
            wheels,
            body,
            warnings: Vec::new(),
        };
        robot.warnings = robot_warnings(&spec, &robot);
        Ok(robot)
    }
}

/// Every wheel of an expanded spec, with its motor, names unique.
fn wheels_from_spec(spec: &RobotSpec) -> Result<Vec<Wheel>> {
    let mut wheels = Vec::with_capacity(spec.wheels.len());
    let mut names = HashSet::new();
    for (i, ws) in spec.wheels.iter().enumerate() {
        let mut wheel = wheel_from_spec(spec.model.wheels(), spec.angle_unit, i, ws)?;
        if let Some(text) = chassis::as_written(spec, i) {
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
    Ok(wheels)
}

/// Without `mass` no torque is computed: a key that only torques use is refused, the
/// robot's first, then the wheels'.
fn refuse_torque_keys(spec: &RobotSpec, wheels: &[Wheel]) -> Result<()> {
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
    // A wheel's torque limit and its own inertia are about torques too: without the mass no
    // torque is computed, and `check` would call the limit kept.
    for (i, (ws, wheel)) in spec.wheels.iter().zip(wheels).enumerate() {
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
    Ok(())
}

/// The body of a robot with `mass`: every mass key checked, the defaults filled in, and the
/// load map of the wheels' contact points built.
fn body_from_spec(spec: &RobotSpec, mass: f64, wheels: &[Wheel]) -> Result<Body> {
    let mass = non_negative("mass", mass)?;
    let max_r = max_distance(wheels);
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
    check_weight(mass, gravity, rolling_resistance)?;
    let center_of_mass = center_of_mass(spec.center_of_mass)?;
    let com_height = non_negative("com_height", spec.com_height.unwrap_or(0.0))?;
    let wheel_friction = wheel_friction(spec.wheel_friction)?;
    Ok(Body {
        mass,
        inertia,
        inertia_is_default,
        rolling_resistance,
        gravity,
        center_of_mass,
        com_height,
        load_model: spec.center_of_mass.is_some() || spec.com_height.is_some(),
        wheel_friction,
        load_map: load_map(wheels, center_of_mass)?,
    })
}

/// M·g and M·g·η must be finite numbers: every normal load and rolling torque uses them.
fn check_weight(mass: f64, gravity: f64, rolling_resistance: f64) -> Result<()> {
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
    Ok(())
}

/// `center_of_mass`, default the path's reference point.
fn center_of_mass(given: Option<[f64; 2]>) -> Result<[f64; 2]> {
    match given {
        None => Ok([0.0; 2]),
        Some([x, y]) if x.is_finite() && y.is_finite() => Ok([x, y]),
        Some(_) => Err(Error::key(
            KeyPath::top("center_of_mass"),
            "must be two finite numbers [c_x, c_y] in metres",
        )),
    }
}

/// `wheel_friction`, if given: μ > 0.
fn wheel_friction(given: Option<f64>) -> Result<Option<f64>> {
    match given {
        None => Ok(None),
        Some(mu) if mu.is_finite() && mu > 0.0 => Ok(Some(mu)),
        Some(mu) => {
            let why = if mu == 0.0 {
                " (μ = 0 is no traction at all: no wheel could move the robot; \
                 leave the key out to not check traction)"
            } else {
                ""
            };
            Err(Error::key(
                KeyPath::top("wheel_friction"),
                format!("must be a number > 0, got {}{why}", num(mu)),
            ))
        }
    }
}

/// `battery`, if given, and only for a robot with motors: a number of volts > 0, or a map
/// (SPEC 12) of voltage > 0, resistance ≥ 0 (default 0) and 0 < brownout < voltage.
fn battery(given: Option<BatterySpec>, wheels: &[Wheel]) -> Result<(Option<f64>, Option<Battery>)> {
    let Some(given) = given else {
        return Ok((None, None));
    };
    if !wheels.iter().any(|w| w.motor.is_some()) {
        return Err(Error::key(
            KeyPath::top("battery"),
            "given, but no wheel has a `motor`",
        ));
    }
    let volts = |key: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(Error::key(
                KeyPath::top(key),
                format!("must be a number > 0 (volts), got {}", num(v)),
            ))
        }
    };
    let map = match given {
        BatterySpec::Volts(v) => return Ok((Some(volts("battery", v)?), None)),
        BatterySpec::Map(map) => map,
    };
    let Some(voltage) = map.voltage else {
        return Err(Error::key(
            KeyPath::top("battery.voltage"),
            "missing: the open-circuit voltage V_b (volts); the map also takes resistance (Ω) and brownout (V)",
        ));
    };
    let voltage = volts("battery.voltage", voltage)?;
    let resistance = map.resistance.unwrap_or(0.0);
    if !(resistance.is_finite() && resistance >= 0.0) {
        return Err(Error::key(
            KeyPath::top("battery.resistance"),
            format!(
                "must be a number ≥ 0 (Ω: battery, leads and breaker together), got {}",
                num(resistance)
            ),
        ));
    }
    if let Some(b) = map.brownout
        && !(b.is_finite() && b > 0.0 && b < voltage)
    {
        return Err(Error::key(
            KeyPath::top("battery.brownout"),
            format!(
                "must be a number > 0 and below battery.voltage ({} V), got {}",
                num(voltage),
                num(b)
            ),
        ));
    }
    let battery = Battery {
        voltage,
        resistance,
        brownout: map.brownout,
    };
    Ok((Some(voltage), Some(battery)))
}

/// The warnings of a built robot: its wheels' angles and conditioning, then `wheel_offset`.
fn robot_warnings(spec: &RobotSpec, robot: &Robot) -> Vec<String> {
    let unit = spec.angle_unit;
    // A chassis dialect's wheels were written by `chassis`, not by the file: its own angle is
    // wheel_offset.
    let written: &[_] = if spec.model.wheels() == spec.model {
        &spec.wheels
    } else {
        &[]
    };
    let mut out = warnings(written, unit, robot);
    if let Some(v) = spec
        .wheel_offset
        .filter(|v| unit == AngleUnit::Rad && v.abs() > std::f64::consts::TAU)
    {
        out.push(format!(
            "wheel_offset: {} rad is more than a full turn; degrees need `angle_unit: deg`",
            num(v)
        ));
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_keys_are_checked_one_by_one() {
        assert_eq!(center_of_mass(None).unwrap(), [0.0; 2]);
        assert_eq!(center_of_mass(Some([0.1, -0.2])).unwrap(), [0.1, -0.2]);
        assert!(center_of_mass(Some([f64::INFINITY, 0.0])).is_err());
        assert_eq!(wheel_friction(None).unwrap(), None);
        assert_eq!(wheel_friction(Some(0.7)).unwrap(), Some(0.7));
        assert!(
            wheel_friction(Some(0.0))
                .unwrap_err()
                .to_string()
                .contains("μ = 0 is no traction")
        );
        assert!(
            !wheel_friction(Some(-1.0))
                .unwrap_err()
                .to_string()
                .contains("μ = 0")
        );
        assert!(check_weight(1.0, 9.8, 0.01).is_ok());
        assert!(
            check_weight(1e308, 9.8, 0.0)
                .unwrap_err()
                .to_string()
                .starts_with("mass: ")
        );
        assert!(
            check_weight(1e300, 9.8, 1e10)
                .unwrap_err()
                .to_string()
                .starts_with("rolling_resistance: ")
        );
        assert_eq!(battery(None, &[]).unwrap(), (None, None));
        assert!(
            battery(Some(BatterySpec::Volts(12.0)), &[])
                .unwrap_err()
                .to_string()
                .contains("no wheel has a `motor`")
        );
    }
}
