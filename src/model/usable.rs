//! The controllability criterion of document section 3 (SPEC 1.4): a robot is usable only if
//! J₀ has rank 3 — at least three wheels, roller axes not all parallel, contact points not all
//! on one line — tested in units of the robot's own size; and the warnings for a robot that is
//! usable but probably not what its author meant.

use nalgebra::DMatrix;

use super::robot::Robot;
use super::robot::{conditioning, max_distance};
use super::spec::{AngleUnit, WheelSpec};
use super::wheel::{Convention, Wheel};
use crate::error::{Error, KeyPath, Result, UnusableReason, num};

/// The controllability criterion of document section 3, then the rank of J₀ as a catch-all.
pub(crate) fn check_usable(wheels: &[Wheel]) -> Result<()> {
    let n = wheels.len();
    if n < 3 {
        return Err(Error::Unusable {
            reason: UnusableReason::TooFewWheels { wheels: n },
        });
    }
    check_axes(wheels)?;
    check_contact_points(wheels)?;
    check_rank(wheels)
}

/// The roller axes are not all parallel.
fn check_axes(wheels: &[Wheel]) -> Result<()> {
    let a0 = wheels[0].axis_angle();
    if wheels
        .iter()
        .all(|w| (w.axis_angle() - a0).sin().abs() <= 1e-9)
    {
        return Err(Error::Unusable {
            reason: UnusableReason::ParallelRollers {
                degrees: a0.to_degrees().rem_euclid(180.0),
            },
        });
    }
    Ok(())
}

/// The contact points are not all on one line: the scatter of the points about their mean
/// has no null direction.
fn check_contact_points(wheels: &[Wheel]) -> Result<()> {
    let n = wheels.len();
    // The points are measured in units of the robot's size first, so that neither squares of
    // huge distances overflow nor those of tiny ones underflow.
    let scale = max_distance(wheels);
    let unit = if scale > 0.0 { scale } else { 1.0 };
    let at = |w: &Wheel| [w.position[0] / unit, w.position[1] / unit];
    let (mx, my) = wheels.iter().fold((0.0, 0.0), |(sx, sy), w| {
        let [x, y] = at(w);
        (sx + x / n as f64, sy + y / n as f64)
    });
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for w in wheels {
        let [x, y] = at(w);
        let (dx, dy) = (x - mx, y - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    let trace = sxx + syy;
    let det = sxx * syy - sxy * sxy;
    // Smallest eigenvalue of the 2×2 scatter, against the robot's size (now 1).
    let small = 0.5 * (trace - (trace * trace - 4.0 * det).max(0.0).sqrt());
    if small <= (1e-9f64).powi(2) * n as f64 {
        return Err(Error::Unusable {
            reason: UnusableReason::Collinear,
        });
    }
    Ok(())
}

/// J₀ has rank 3, in the robot's own length unit and in metres.
fn check_rank(wheels: &[Wheel]) -> Result<()> {
    let n = wheels.len();
    let scale = max_distance(wheels);
    // Rank of J₀ with the rows freed of 1/(r·cos δ) and the spin column of its length unit:
    // the same rank, but not hidden by one extreme radius.
    let c = conditioning(&DMatrix::from_fn(n, 3, |i, j| {
        let w = &wheels[i];
        let row = w.row(Convention::Corrected);
        let unit = if j == 2 { scale } else { 1.0 };
        row[j] * w.radius * w.roller.cos() / unit
    }));
    if c.rank < 3 {
        return Err(Error::Unusable {
            reason: UnusableReason::Rank {
                rank: c.rank,
                singular_values: c.singular_values,
            },
        });
    }
    // The same rows in metres: a robot whose size is lost next to its wheels' (contact points
    // 1e-300 m from the centre) has the right shape but a numerically singular J₀.
    let metres = conditioning(&DMatrix::from_fn(n, 3, |i, j| {
        let w = &wheels[i];
        w.row(Convention::Corrected)[j] * w.radius * w.roller.cos()
    }));
    if metres.rank < 3 {
        return Err(Error::Unusable {
            reason: UnusableReason::TooSmall {
                singular_values: metres.singular_values,
                scale,
            },
        });
    }
    Ok(())
}

/// cond(J₀) above which a robot with rollers gets a warning: a standard mecanum base is
/// near 2–3, the same base with its rollers on the wrong wheels above 30.
pub const ROLLER_CONDITION_WARNING: f64 = 10.0;

/// What looks like a mistake but is not an error: an angle of more than a full turn in a
/// radian file (degrees written without `angle_unit: deg`), and rollers whose robot can hardly
/// turn for its size (rollers probably mirrored).
pub(crate) fn warnings(specs: &[WheelSpec], unit: AngleUnit, robot: &Robot) -> Vec<String> {
    let mut out = Vec::new();
    if unit == AngleUnit::Rad {
        for (i, (ws, w)) in specs.iter().zip(&robot.wheels).enumerate() {
            for (key, v) in ws.angles() {
                if let Some(v) = v.filter(|v| v.abs() > std::f64::consts::TAU) {
                    out.push(format!(
                        "{}: {} rad is more than a full turn; degrees need `angle_unit: deg`",
                        KeyPath::wheel(i, &w.name, key),
                        num(v)
                    ));
                }
            }
        }
    }
    let cond = robot.conditioning().condition_number;
    if robot.wheels.iter().any(|w| w.roller != 0.0) && cond > ROLLER_CONDITION_WARNING {
        out.push(format!(
            "cond(J₀) = {cond:.1} (above {ROLLER_CONDITION_WARNING}): the rollers give little authority over one motion, \
             which usually means they are mirrored: in a standard mecanum base the axis of each \
             wheel's floor roller is square to the line from the centre to that wheel \
             (seen from above the floor rollers form an O, the top rollers an X)"
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ModelKind;

    fn wheel(position: [f64; 2], direction: f64) -> Wheel {
        Wheel {
            name: "w".into(),
            position,
            direction,
            roller: 0.0,
            radius: 0.05,
            inertia: 0.0,
            dialect: ModelKind::General,
            max_speed: None,
            max_torque: None,
            motor: None,
            as_written: String::new(),
        }
    }

    #[test]
    fn each_criterion_refuses_its_own_robot() {
        let square = [
            wheel([0.2, 0.0], 1.6),
            wheel([0.0, 0.2], 3.1),
            wheel([-0.2, 0.0], -1.5),
        ];
        assert!(check_usable(&square).is_ok());
        let parallel = [
            wheel([0.2, 0.0], 0.0),
            wheel([0.0, 0.2], 0.0),
            wheel([-0.2, 0.1], std::f64::consts::PI),
        ];
        assert!(
            check_axes(&parallel)
                .unwrap_err()
                .to_string()
                .contains("parallel")
        );
        assert!(check_contact_points(&parallel).is_ok());
        let line = [
            wheel([0.2, 0.0], 1.0),
            wheel([0.0, 0.0], 2.0),
            wheel([-0.2, 0.0], 3.0),
        ];
        assert!(check_axes(&line).is_ok());
        assert!(
            check_contact_points(&line)
                .unwrap_err()
                .to_string()
                .contains("one straight line")
        );
        // Rolling radially: every line of action through the centre.
        let radial = [
            wheel([0.2, 0.0], 0.0),
            wheel([0.0, 0.2], std::f64::consts::FRAC_PI_2),
            wheel([-0.2, -0.1], (-0.1f64).atan2(-0.2)),
        ];
        assert!(check_contact_points(&radial).is_ok());
        assert!(
            check_rank(&radial)
                .unwrap_err()
                .to_string()
                .contains("rank 2 < 3")
        );
    }
}
