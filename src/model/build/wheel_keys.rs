//! One wheel of the robot file checked key by key and mapped from its dialect's angles onto
//! the one general wheel.

use std::f64::consts::FRAC_PI_2;

use crate::error::{Error, KeyPath, Result, num};
use crate::model::dialect::ModelKind;
use crate::model::spec::{AngleUnit, WheelSpec};
use crate::model::wheel::{Convention, Wheel};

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
pub(super) fn wheel_from_spec(
    model: ModelKind,
    unit: AngleUnit,
    i: usize,
    ws: &WheelSpec,
) -> Result<Wheel> {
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

    #[test]
    fn a_wheel_is_named_by_the_file_or_by_its_number() {
        let named = |name: &str| wheel_name(1, &WheelSpec::default().name(name));
        assert_eq!(wheel_name(1, &WheelSpec::default()).unwrap(), "2");
        assert_eq!(named("left").unwrap(), "left");
        assert_eq!(
            named(" ").unwrap_err().to_string(),
            "wheels[1].name: must not be empty"
        );
        for (name, problem) in [
            (" left", "begins or ends with whitespace"),
            ("a,b", "holds a comma or a quote"),
            ("a\"b", "holds a comma or a quote"),
            ("a\u{7}b", "holds a control character"),
        ] {
            let err = named(name).unwrap_err().to_string();
            assert_eq!(
                err,
                format!(
                    "wheels[1].name: {name:?} {problem}: its columns (omega_{name}, …) would not read back from a CSV file"
                )
            );
        }
    }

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
        let centre = WheelSpec::omni(0.05, 0.0, 0.0, 0.0);
        let (p, _, _) = k
            .placement(ModelKind::Omni, AngleUnit::Deg, &centre)
            .unwrap();
        assert_eq!(p, [-0.0, 0.0]);
        let behind = WheelSpec::omni(0.05, -0.2, 0.0, 0.0);
        assert_eq!(
            k.placement(ModelKind::Omni, AngleUnit::Deg, &behind)
                .unwrap_err()
                .to_string(),
            "wheels[2] ('left').distance: must be ≥ 0, got -0.2"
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
}
