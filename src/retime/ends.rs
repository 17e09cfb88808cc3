//! The path's speeds at its ends ([`super::RetimeOptions::start_speed`], `end_speed`) as
//! ṡ² at its first and last point, and the check that a timing ends at its end speed.

use super::RetimeOptions;
use super::grid::Grid;
use super::planner::{PLANNER_ROUNDING, Planner};
use super::sample::Timed;
use crate::error::{Error, PathEnd, Result, RetimeProblem};

/// ṡ² at the path's first and last point for the options' speeds of the reference point
/// there; fails where one is asked of an end that only turns in place, or is above what
/// the speed limits there allow (`caps`, the wheels', and the planner's).
pub(super) fn speeds(
    grid: &Grid,
    options: &RetimeOptions,
    caps: &[Vec<f64>],
    planner: Option<&Planner>,
) -> Result<(f64, f64)> {
    let segs = grid.segments.len() - 1;
    let last = grid.segments[segs].q1.len() - 1;
    let at = |(seg, k): (usize, usize), speed: f64, end: PathEnd| -> Result<f64> {
        if speed == 0.0 {
            return Ok(0.0);
        }
        let q1 = grid.segments[seg].q1[k];
        let along = q1[0].hypot(q1[1]);
        if along == 0.0 {
            return Err(Error::retime(RetimeProblem::SpinAtEnd { end, speed }));
        }
        let u = (speed / along).powi(2);
        let cap = planner.map_or(caps[seg][k], |p| caps[seg][k].min(p.cap(seg, k)));
        if u > cap {
            return Err(Error::retime(RetimeProblem::EndTooFast {
                end,
                speed,
                most: cap.sqrt() * along,
            }));
        }
        Ok(u)
    };
    Ok((
        at((0, 0), options.start_speed, PathEnd::Start)?,
        at((segs, last), options.end_speed, PathEnd::End)?,
    ))
}

/// Fails where `timed` ends slower than the end speed asked for, `end_speed` (m/s; ṡ² `ends.1`
/// at the path's last point): the passes end at most at it, and at it wherever the limits let
/// them.
pub(super) fn reached(grid: &Grid, timed: &Timed, ends: (f64, f64), end_speed: f64) -> Result<()> {
    let want = ends.1;
    if want == 0.0 {
        return Ok(());
    }
    let seg = grid.segments.len() - 1;
    let last = grid.segments[seg].s.len() - 1;
    let (u, _) = timed.state(seg, last);
    if u >= want * (1.0 - PLANNER_ROUNDING) {
        return Ok(());
    }
    Err(Error::retime(RetimeProblem::EndUnreached {
        speed: end_speed,
        reached: (u / want).sqrt() * end_speed,
    }))
}
