//! The one validator: a robot file's schema becomes a [`Robot`], every dialect mapped onto the
//! one general wheel, every value checked and named by its key when it is bad, and the robot
//! refused when it cannot follow an arbitrary path (document section 3, SPEC 1.4).
//!
//! Each step is its own function, in the order the checks run (the first bad key is the one
//! reported): the chassis written out as wheels, each wheel (`wheel_from_spec`), the wheel
//! set (`check_usable`), the body, the battery, then the warnings.

use std::collections::HashSet;
use std::f64::consts::FRAC_PI_2;

use nalgebra::DMatrix;

use super::chassis::{self, expand};
use super::dialect::ModelKind;
use super::motor::Motor;
use super::robot::{Body, Matrices, Robot, STANDARD_GRAVITY, max_distance, pseudo_inverse};
use super::spec::{AngleUnit, RobotSpec, WheelSpec};
use super::usable::{check_usable, warnings};
use super::wheel::{Convention, Wheel};
use crate::error::{Error, KeyPath, Result, num};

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
        let battery = battery(spec.battery, &wheels)?;
        let mut robot = Robot {
            name: spec.name.clone(),
            model: spec.model,
            battery,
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

/// `battery`, if given: volts > 0, and only for a robot with motors.
fn battery(given: Option<f64>, wheels: &[Wheel]) -> Result<Option<f64>> {
    match given {
        None => Ok(None),
        Some(_) if !wheels.iter().any(|w| w.motor.is_some()) => Err(Error::key(
            KeyPath::top("battery"),
            "given, but no wheel has a `motor`",
        )),
        Some(v) if v.is_finite() && v > 0.0 => Ok(Some(v)),
        Some(v) => Err(Error::key(
            KeyPath::top("battery"),
            format!("must be a number > 0 (volts), got {}", num(v)),
        )),
    }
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

/// Wheel `i` of a file in dialect `model` (a chassis dialect's wheels already written out as
/// general ones), angles in `unit`; its motor is added by the caller.
fn wheel_from_spec(model: ModelKind, unit: AngleUnit, i: usize, ws: &WheelSpec) -> Result<Wheel> {
    let keys = WheelKeys {
        index: i,
        name: wheel_name(i, ws)?,
    };
    keys.check_dialect(model, ws)?;
    let radius = keys.radius(ws.radius)?;
    let inertia = keys.finite("inertia", ws.inertia)?;
    if inertia < 0.0 {
        return Err(keys.error("inertia", format!("must be ≥ 0, got {}", num(inertia))));
    }
    let roller = keys.roller(model, unit, ws)?;
    let (position, direction, dialect) = keys.placement(model, unit, ws)?;
    let wheel = Wheel {
        position,
        direction,
        roller,
        radius,
        inertia,
        dialect,
        max_speed: keys.limit("max_speed", ws.max_speed)?,
        max_torque: keys.limit("max_torque", ws.max_torque)?,
        motor: None,
        as_written: ws.as_written(unit),
        name: keys.name.clone(),
    };
    keys.check_row(model, &wheel)?;
    Ok(wheel)
}

/// The name of wheel `i`: the file's, if it can be part of a column name, else "1".."N".
fn wheel_name(i: usize, ws: &WheelSpec) -> Result<String> {
    match &ws.name {
        Some(n) if n.trim().is_empty() => Err(Error::key(
            KeyPath::unnamed_wheel(i, "name"),
            "must not be empty",
        )),
        Some(n) => match unreadable_name(n) {
            Some(problem) => Err(Error::key(
                KeyPath::unnamed_wheel(i, "name"),
                format!(
                    "{n:?} {problem}: its columns (omega_{n}, …) would not read back from a CSV file"
                ),
            )),
            None => Ok(n.clone()),
        },
        None => Ok((i + 1).to_string()),
    }
}

/// One wheel's keys, each checked and named `wheels[i] ('name').key` when it is bad.
struct WheelKeys {
    index: usize,
    name: String,
}

impl WheelKeys {
    fn error(&self, key: &str, problem: impl Into<String>) -> Error {
        Error::key(KeyPath::wheel(self.index, &self.name, key), problem)
    }

    /// Every key the dialect needs is present, and none of another dialect.
    fn check_dialect(&self, model: ModelKind, ws: &WheelSpec) -> Result<()> {
        let (required, optional) = dialect_keys(model);
        for (key, present) in ws.dialect_keys() {
            let known = required.contains(&key) || optional.contains(&key);
            if present && !known {
                return Err(self.error(
                    key,
                    format!(
                        "not a key of model {} (it needs {})",
                        model.name(),
                        required.join(", ")
                    ),
                ));
            }
            if !present && required.contains(&key) {
                return Err(self.error(key, format!("missing (model {} needs it)", model.name())));
            }
        }
        Ok(())
    }

    /// A finite number, 0 when not given.
    fn finite(&self, key: &str, v: Option<f64>) -> Result<f64> {
        let v = v.unwrap_or(0.0);
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(key, format!("must be a finite number, got {}", num(v))))
        }
    }

    /// `radius`, required, > 0.
    fn radius(&self, given: Option<f64>) -> Result<f64> {
        let radius = match given {
            None => return Err(self.error("radius", "missing")),
            Some(r) => self.finite("radius", Some(r))?,
        };
        if radius <= 0.0 {
            return Err(self.error("radius", format!("must be > 0, got {}", num(radius))));
        }
        Ok(radius)
    }

    /// The roller angle (`delta` of a roller wheel, else `roller`), strictly inside ±90°, in
    /// radians.
    fn roller(&self, model: ModelKind, unit: AngleUnit, ws: &WheelSpec) -> Result<f64> {
        let key = if model == ModelKind::Roller {
            "delta"
        } else {
            "roller"
        };
        let given = self.finite(key, ws.delta.or(ws.roller))?;
        if given.abs() >= unit.right_angle() {
            return Err(self.error(
                key,
                format!(
                    "roller angle must be strictly between -{r} and {r}, got {given}",
                    r = unit.right_angle()
                ),
            ));
        }
        Ok(unit.to_rad(given))
    }

    /// The contact point, the rolling direction and the dialect of the wheel's row, from
    /// the dialect's own angles.
    fn placement(
        &self,
        model: ModelKind,
        unit: AngleUnit,
        ws: &WheelSpec,
    ) -> Result<([f64; 2], f64, ModelKind)> {
        match model {
            ModelKind::Omni | ModelKind::Roller => self.polar_placement(model, unit, ws),
            ModelKind::General | ModelKind::Mecanum | ModelKind::OmniRing => {
                let [x, y] = ws.position.unwrap_or_default();
                let x = self.finite("position", Some(x))?;
                let y = self.finite("position", Some(y))?;
                let direction = unit.to_rad(self.finite("direction", ws.direction)?);
                Ok(([x, y], direction, ModelKind::General))
            }
        }
    }

    /// [`WheelKeys::placement`] of an omni or roller wheel: `distance` and `alpha`, with
    /// `theta` for an omni wheel.
    fn polar_placement(
        &self,
        model: ModelKind,
        unit: AngleUnit,
        ws: &WheelSpec,
    ) -> Result<([f64; 2], f64, ModelKind)> {
        let distance = self.finite("distance", ws.distance)?;
        if distance < 0.0 {
            return Err(self.error("distance", format!("must be ≥ 0, got {}", num(distance))));
        }
        let alpha = unit.to_rad(self.finite("alpha", ws.alpha)?);
        if model == ModelKind::Omni {
            let theta = unit.to_rad(self.finite("theta", ws.theta)?);
            let (s, c) = theta.sin_cos();
            Ok((
                [-distance * s, distance * c],
                alpha + FRAC_PI_2,
                ModelKind::Omni,
            ))
        } else {
            let (s, c) = alpha.sin_cos();
            Ok(([distance * c, distance * s], 0.0, ModelKind::Roller))
        }
    }

    /// A motor limit, if given: a number > 0.
    fn limit(&self, key: &str, v: Option<f64>) -> Result<Option<f64>> {
        match v {
            None => Ok(None),
            Some(v) if v.is_finite() && v > 0.0 => Ok(Some(v)),
            Some(v) => Err(self.error(key, format!("must be a number > 0, got {}", num(v)))),
        }
    }

    /// The wheel's row of J₀ is finite: either the radius is so small that 1/(r·cos δ)
    /// overflows, or the contact point so far out that its lever arm R/(r·cos δ) does.
    fn check_row(&self, model: ModelKind, wheel: &Wheel) -> Result<()> {
        if wheel
            .row(Convention::Corrected)
            .iter()
            .all(|v| v.is_finite())
        {
            return Ok(());
        }
        let inverse = 1.0 / (wheel.radius * wheel.roller.cos());
        Err(if inverse.is_finite() {
            let key = if model == ModelKind::General {
                "position"
            } else {
                "distance"
            };
            self.error(
                key,
                format!(
                    "{} m from the centre makes the spin term R/(r·cos δ) overflow",
                    num(wheel.distance())
                ),
            )
        } else {
            self.error(
                "radius",
                format!("{} m makes 1/(r·cos δ) overflow", num(wheel.radius)),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys() -> WheelKeys {
        WheelKeys {
            index: 2,
            name: "left".into(),
        }
    }

    #[test]
    fn wheel_keys_name_the_wheel_and_the_key() {
        let k = keys();
        assert_eq!(
            k.radius(Some(-0.1)).unwrap_err().to_string(),
            "wheels[2] ('left').radius: must be > 0, got -0.1"
        );
        assert_eq!(
            k.radius(None).unwrap_err().to_string(),
            "wheels[2] ('left').radius: missing"
        );
        assert_eq!(k.radius(Some(0.05)).unwrap(), 0.05);
        assert_eq!(k.finite("alpha", None).unwrap(), 0.0);
        assert!(k.finite("alpha", Some(f64::NAN)).is_err());
        assert_eq!(k.limit("max_speed", None).unwrap(), None);
        assert_eq!(k.limit("max_speed", Some(3.0)).unwrap(), Some(3.0));
        assert_eq!(
            k.limit("max_speed", Some(0.0)).unwrap_err().to_string(),
            "wheels[2] ('left').max_speed: must be a number > 0, got 0"
        );
    }

    #[test]
    fn placement_follows_each_dialects_angles() {
        let k = keys();
        // Omni: θ = -90° puts the contact point on +x, rolling at α + 90°.
        let omni = WheelSpec::omni(0.05, 0.2, 0.0, -90.0);
        let (p, dir, dialect) = k.placement(ModelKind::Omni, AngleUnit::Deg, &omni).unwrap();
        assert!((p[0] - 0.2).abs() < 1e-15 && p[1].abs() < 1e-15, "{p:?}");
        assert_eq!((dir, dialect), (FRAC_PI_2, ModelKind::Omni));
        // Roller: α from the x axis to the contact point, rolling along x.
        let roller = WheelSpec::roller_wheel(0.05, 0.2, 90.0, 45.0);
        let (p, dir, dialect) = k
            .placement(ModelKind::Roller, AngleUnit::Deg, &roller)
            .unwrap();
        assert!(p[0].abs() < 1e-15 && (p[1] - 0.2).abs() < 1e-15, "{p:?}");
        assert_eq!((dir, dialect), (0.0, ModelKind::Roller));
        assert_eq!(
            k.roller(ModelKind::Roller, AngleUnit::Deg, &roller)
                .unwrap(),
            45f64.to_radians()
        );
        let flat = WheelSpec::roller_wheel(0.05, 0.2, 90.0, 90.0);
        assert!(
            k.roller(ModelKind::Roller, AngleUnit::Deg, &flat)
                .unwrap_err()
                .to_string()
                .starts_with("wheels[2] ('left').delta: roller angle must be strictly between")
        );
    }

    #[test]
    fn an_overflowing_row_blames_the_radius_or_the_distance() {
        let k = keys();
        let ws = WheelSpec::general(1e-300, [1e10, 0.0], 1.0);
        let mut wheel = wheel_from_spec(ModelKind::General, AngleUnit::Rad, 0, &ws).unwrap_err();
        assert!(wheel.to_string().contains("position: "), "{wheel}");
        let tiny = WheelSpec::general(1e-320, [0.1, 0.0], 1.0);
        wheel = wheel_from_spec(ModelKind::General, AngleUnit::Rad, 0, &tiny).unwrap_err();
        assert!(wheel.to_string().contains("radius: "), "{wheel}");
        let fine = WheelSpec::general(0.05, [0.1, 0.0], 1.0);
        let w = wheel_from_spec(ModelKind::General, AngleUnit::Rad, 0, &fine).unwrap();
        assert!(k.check_row(ModelKind::General, &w).is_ok());
    }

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
        assert_eq!(battery(None, &[]).unwrap(), None);
        assert!(
            battery(Some(12.0), &[])
                .unwrap_err()
                .to_string()
                .contains("no wheel has a `motor`")
        );
    }
}
