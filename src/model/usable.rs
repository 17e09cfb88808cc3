//! The controllability criterion of document section 3 (SPEC 1.4): a robot is usable only if
//! J₀ has rank 3 — at least three wheels, roller axes not all parallel, contact points not all
//! on one line — tested in units of the robot's own size.

use nalgebra::DMatrix;

use super::robot::{conditioning, max_distance};
use super::wheel::{Convention, Wheel};
use crate::error::{Error, Result};

/// The controllability criterion of document section 3, then the rank of J₀ as a catch-all.
pub(crate) fn check_usable(wheels: &[Wheel]) -> Result<()> {
    let n = wheels.len();
    if n < 3 {
        return Err(Error::Unusable {
            reason: format!("needs at least 3 wheels, the file has {n}"),
        });
    }
    let a0 = wheels[0].axis_angle();
    if wheels
        .iter()
        .all(|w| (w.axis_angle() - a0).sin().abs() <= 1e-9)
    {
        return Err(Error::Unusable {
            reason: format!(
                "the roller axes of all wheels are parallel (at {:.3}° in the body frame), so no wheel can drive across them",
                a0.to_degrees().rem_euclid(180.0)
            ),
        });
    }
    // Collinear contact points: the scatter of the points about their mean has a null direction.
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
            reason: "all contact points lie on one straight line (document section 3 criterion)"
                .into(),
        });
    }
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
            reason: format!(
                "J₀ has rank {} < 3 (singular values {:.3e}, {:.3e}, {:.3e}): the wheels' lines of action meet in one point or are parallel",
                c.rank, c.singular_values[0], c.singular_values[1], c.singular_values[2]
            ),
        });
    }
    Ok(())
}
