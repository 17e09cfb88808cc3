//! The chassis dialects (`model: mecanum`, `model: omni_ring`): a robot described by its
//! dimensions, as ros2_controllers and WPILib users know it, written out as general wheels
//! (contact point, rolling direction, roller angle) before the one validator reads them.
//!
//! - mecanum: wheels fl, fr, rl, rr at (±l_x, ±l_y), l_x = wheelbase/2, l_y = track/2,
//!   rolling along +x, rollers at −45°, +45°, +45°, −45° (an X seen from above), so that
//!   ω_fl = (v_x − v_y − (l_x + l_y)·ω)/r, ω_fr = (v_x + v_y + (l_x + l_y)·ω)/r,
//!   ω_rl = (v_x + v_y − (l_x + l_y)·ω)/r, ω_rr = (v_x − v_y + (l_x + l_y)·ω)/r
//!   (ros2_controllers' `mecanum_drive_controller`, WPILib's `MecanumDriveKinematics`).
//! - omni_ring: wheel i at θ_i = wheel_offset + i·360°/N on a circle of `robot_radius` R,
//!   counter-clockwise from the body x axis, rolling clockwise along the circle, so that
//!   r·ω_i = sin θ_i·v_x − cos θ_i·v_y − R·ω (ros2_controllers' `omni_wheel_drive_controller`).

use super::dialect::ModelKind;
use super::spec::{RobotSpec, WheelSpec};
use crate::error::{Error, KeyPath, Result, num};

/// The most wheels an omni_ring may have.
const MAX_RING: f64 = 1000.0;

/// `spec` with a chassis dialect's wheels written out as general wheels; other dialects
/// unchanged, except that they may not use the chassis keys.
pub(super) fn expand(mut spec: RobotSpec) -> Result<RobotSpec> {
    refuse_foreign_keys(&spec)?;
    let geometry = match spec.model {
        ModelKind::Mecanum => mecanum(&spec)?,
        ModelKind::OmniRing => omni_ring(&spec)?,
        _ => return Ok(spec),
    };
    let radius = positive("radius", spec.radius, spec.model)?;
    let n = geometry.len();
    if spec.wheels.is_empty() {
        spec.wheels = vec![WheelSpec::default(); n];
    }
    if spec.wheels.len() != n {
        return Err(Error::key(
            KeyPath::top("wheels"),
            format!(
                "model {} has {n} wheels, the file lists {}",
                spec.model.name(),
                spec.wheels.len()
            ),
        ));
    }
    let model = spec.model;
    for (i, (ws, placed)) in spec.wheels.iter_mut().zip(geometry).enumerate() {
        place(model, i, ws, placed, radius)?;
    }
    Ok(spec)
}

/// A wheel's place on a chassis: contact point, rolling direction, roller angle (the last
/// two in the file's unit).
type Placement = ([f64; 2], f64, f64);

/// The mecanum wheels' names, in the order the file lists them.
const MECANUM_NAMES: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// A chassis key given in a model it does not belong to.
fn refuse_foreign_keys(spec: &RobotSpec) -> Result<()> {
    // Each chassis key and the dialects it belongs to (`radius`: both chassis dialects).
    let chassis = [ModelKind::Mecanum, ModelKind::OmniRing];
    let keys: [(&str, bool, &[ModelKind]); 6] = [
        ("wheelbase", spec.wheelbase.is_some(), &chassis[..1]),
        ("track", spec.track.is_some(), &chassis[..1]),
        ("wheel_count", spec.wheel_count.is_some(), &chassis[1..]),
        ("robot_radius", spec.robot_radius.is_some(), &chassis[1..]),
        ("wheel_offset", spec.wheel_offset.is_some(), &chassis[1..]),
        ("radius", spec.radius.is_some(), &chassis),
    ];
    for (key, given, owners) in keys {
        if given && !owners.contains(&spec.model) {
            let belongs = match owners {
                [one] => one.name(),
                _ => "mecanum or omni_ring; other models give each wheel's radius",
            };
            return Err(Error::key(
                KeyPath::top(key),
                format!(
                    "not a key of model {} (it belongs to model {belongs})",
                    spec.model.name()
                ),
            ));
        }
    }
    Ok(())
}

/// The four wheels of a mecanum base, fl, fr, rl, rr.
fn mecanum(spec: &RobotSpec) -> Result<Vec<Placement>> {
    let lx = positive("wheelbase", spec.wheelbase, spec.model)? / 2.0;
    let ly = positive("track", spec.track, spec.model)? / 2.0;
    let x = spec.angle_unit.right_angle() / 2.0;
    Ok(vec![
        ([lx, ly], 0.0, -x),
        ([lx, -ly], 0.0, x),
        ([-lx, ly], 0.0, x),
        ([-lx, -ly], 0.0, -x),
    ])
}

/// The wheels of an omni ring, counter-clockwise from `wheel_offset`.
fn omni_ring(spec: &RobotSpec) -> Result<Vec<Placement>> {
    let n = match spec.wheel_count {
        Some(n) if n.fract() == 0.0 && (3.0..=MAX_RING).contains(&n) => n as usize,
        Some(n) => {
            return Err(Error::key(
                KeyPath::top("wheel_count"),
                format!(
                    "must be a whole number from 3 to {MAX_RING}, got {}",
                    num(n)
                ),
            ));
        }
        None => {
            return Err(Error::key(
                KeyPath::top("wheel_count"),
                "missing (model omni_ring needs it)",
            ));
        }
    };
    let r = positive("robot_radius", spec.robot_radius, spec.model)?;
    let offset = match spec.wheel_offset.unwrap_or(0.0) {
        v if v.is_finite() => v,
        v => {
            return Err(Error::key(
                KeyPath::top("wheel_offset"),
                format!("must be a finite angle, got {}", num(v)),
            ));
        }
    };
    let unit = spec.angle_unit;
    let full = 4.0 * unit.right_angle();
    Ok((0..n)
        .map(|i| {
            let theta = offset + full * i as f64 / n as f64;
            let (s, c) = unit.to_rad(theta).sin_cos();
            ([r * c, r * s], theta - unit.right_angle(), 0.0)
        })
        .collect())
}

/// Writes chassis wheel `i` into `ws` as a general wheel; the file may give it only a name,
/// its inertia, limits and motor.
fn place(
    model: ModelKind,
    i: usize,
    ws: &mut WheelSpec,
    (position, direction, roller): Placement,
    radius: f64,
) -> Result<()> {
    let set = ws
        .dialect_keys()
        .into_iter()
        .find(|(_, present)| *present)
        .map(|(k, _)| k);
    let own = [("radius", ws.radius.is_some())]
        .into_iter()
        .find(|(_, p)| *p)
        .map(|(k, _)| k);
    if let Some(key) = set.or(own) {
        // A wheel without a name is called by the name it gets (fl..rr, or 1..N).
        let default = match model {
            ModelKind::Mecanum => MECANUM_NAMES[i].to_string(),
            _ => (i + 1).to_string(),
        };
        return Err(Error::key(
            KeyPath::wheel(i, ws.name.as_deref().unwrap_or(&default), key),
            format!(
                "not a wheel key of model {}: the chassis dimensions place every wheel (a wheel may give name, inertia, max_speed, max_torque, motor)",
                model.name()
            ),
        ));
    }
    if model == ModelKind::Mecanum {
        mecanum_name(i, ws)?;
    }
    ws.radius = Some(radius);
    ws.position = Some(position);
    ws.direction = Some(direction);
    ws.roller = Some(roller);
    Ok(())
}

/// Mecanum wheel `i` is named by its corner when the file does not name it; a corner's name
/// on another corner is refused.
fn mecanum_name(i: usize, ws: &mut WheelSpec) -> Result<()> {
    let names = MECANUM_NAMES;
    match ws.name.as_deref() {
        None => ws.name = Some(names[i].to_string()),
        Some(name) if names.contains(&name) && name != names[i] => {
            return Err(Error::key(
                KeyPath::wheel(i, name, "name"),
                format!(
                    "the mecanum wheels are listed in the order fl, fr, rl, rr: entry {} sits at {}, not {name}",
                    i + 1,
                    names[i]
                ),
            ));
        }
        Some(_) => {}
    }
    Ok(())
}

/// What the file wrote for wheel `i` of a chassis dialect (`None` for the other dialects),
/// for the "as written" column of `check`.
pub(super) fn as_written(spec: &RobotSpec, i: usize) -> Option<String> {
    let m = |v: Option<f64>| num(v.unwrap_or(0.0));
    match spec.model {
        ModelKind::Mecanum => Some(format!(
            "wheelbase {} m, track {} m, radius {} m",
            m(spec.wheelbase),
            m(spec.track),
            m(spec.radius)
        )),
        ModelKind::OmniRing => Some(format!(
            "wheel {} of {} on robot_radius {} m, wheel_offset {}{}",
            i + 1,
            m(spec.wheel_count),
            m(spec.robot_radius),
            m(spec.wheel_offset),
            if spec.angle_unit == super::spec::AngleUnit::Deg {
                "°"
            } else {
                " rad"
            }
        )),
        _ => None,
    }
}

fn positive(key: &str, v: Option<f64>, model: ModelKind) -> Result<f64> {
    match v {
        Some(v) if v.is_finite() && v > 0.0 => Ok(v),
        Some(v) => Err(Error::key(
            KeyPath::top(key),
            format!("must be a number > 0 (metres), got {}", num(v)),
        )),
        None => Err(Error::key(
            KeyPath::top(key),
            format!("missing (model {} needs it)", model.name()),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(model: ModelKind) -> RobotSpec {
        RobotSpec::new(model)
    }

    #[test]
    fn chassis_keys_belong_to_their_dialects() {
        let mut s = spec(ModelKind::Omni);
        s.track = Some(0.3);
        assert_eq!(
            refuse_foreign_keys(&s).unwrap_err().to_string(),
            "track: not a key of model omni (it belongs to model mecanum)"
        );
        let mut s = spec(ModelKind::Mecanum);
        s.radius = Some(0.05);
        s.track = Some(0.3);
        assert!(refuse_foreign_keys(&s).is_ok());
        s.wheel_count = Some(4.0);
        assert!(refuse_foreign_keys(&s).is_err());
    }

    #[test]
    fn a_ring_places_its_wheels_counter_clockwise_rolling_clockwise() {
        let mut s = spec(ModelKind::OmniRing);
        s.angle_unit = super::super::spec::AngleUnit::Deg;
        s.wheel_count = Some(4.0);
        s.robot_radius = Some(0.2);
        s.wheel_offset = Some(90.0);
        let ring = omni_ring(&s).unwrap();
        assert_eq!(ring.len(), 4);
        let ([x, y], direction, roller) = ring[0];
        assert!(x.abs() < 1e-15 && (y - 0.2).abs() < 1e-15, "{x} {y}");
        assert_eq!((direction, roller), (0.0, 0.0));
        assert_eq!(ring[1].1, 90.0);
        s.wheel_count = Some(2.0);
        assert!(omni_ring(&s).is_err());
    }

    #[test]
    fn mecanum_wheels_take_their_corner_names() {
        let mut ws = WheelSpec::default();
        mecanum_name(2, &mut ws).unwrap();
        assert_eq!(ws.name.as_deref(), Some("rl"));
        let mut ws = WheelSpec::default().name("fl");
        assert!(
            mecanum_name(1, &mut ws)
                .unwrap_err()
                .to_string()
                .contains("entry 2 sits at fr, not fl")
        );
        let mut ws = WheelSpec::default().name("left front");
        mecanum_name(0, &mut ws).unwrap();
        assert_eq!(ws.name.as_deref(), Some("left front"));
        let mut ws = WheelSpec::default().inertia(1e-4);
        place(
            ModelKind::Mecanum,
            3,
            &mut ws,
            ([-0.2, -0.1], 0.0, -45.0),
            0.05,
        )
        .unwrap();
        assert_eq!(ws.position, Some([-0.2, -0.1]));
        assert_eq!((ws.radius, ws.roller), (Some(0.05), Some(-45.0)));
        let mut given = WheelSpec::default().roller(10.0);
        assert!(
            place(
                ModelKind::Mecanum,
                0,
                &mut given,
                ([0.2, 0.1], 0.0, 45.0),
                0.05
            )
            .is_err()
        );
    }
}
