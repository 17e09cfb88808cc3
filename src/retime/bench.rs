//! The solver's own run time, for `examples/retime_solver.rs`: the reachability passes alone on
//! a path's grid (what `toppra`'s `compute_parameterization` does), without reading, the
//! check of the result, its repair or writing.

use std::time::Instant;

use super::bounds::Bounds;
use super::lines::PointLines;
use super::problem::{self, Problem};
use super::sample::{Timed, Written};
use crate::drive::limits::WheelLimits;
use crate::error::{Error, Result, RetimeProblem};
use crate::model::Robot;

/// Best-of-runs times of the solver, s.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverTiming {
    /// Grid points (every segment's, the shared cusps counted once per segment).
    pub points: usize,
    /// The grid and every point's wheel terms, speed caps and (without motors) lines.
    pub setup: f64,
    /// The backward and forward passes of every segment (the first solution, before any
    /// repair).
    pub passes: f64,
    /// The first solution's duration, s.
    pub duration: f64,
}

/// Times the solver on `poses` for `robot` at `margin`, best of `runs` (at least 1).
#[doc(hidden)]
pub fn solver_timing(
    robot: &Robot,
    poses: &[[f64; 3]],
    margin: f64,
    runs: usize,
) -> Result<SolverTiming> {
    let limits = WheelLimits::of(robot);
    let (mut setup, mut passes) = (f64::INFINITY, f64::INFINITY);
    let mut out = None;
    for _ in 0..runs.max(1) {
        let start = Instant::now();
        let p = Problem::new(robot, poses)?;
        let bounds = Bounds::new(limits.clone(), p.dynamics.as_ref(), margin)
            .with_bus(robot.battery_model(), margin);
        let caps = problem::caps(&p.terms, &bounds);
        let at_aim = PointLines::new(&p.terms, &bounds);
        let solve = Instant::now();
        let timed = Timed::at_aim(&p, &bounds, (&caps, &at_aim), Written::AtPoses)
            .map_err(|_| Error::retime(RetimeProblem::NoTiming))?;
        let end = Instant::now();
        setup = setup.min((solve - start).as_secs_f64());
        passes = passes.min((end - solve).as_secs_f64());
        let points = p.grid.segments.iter().map(|s| s.points.len()).sum();
        out = Some((points, timed.duration()));
    }
    let (points, duration) = out.unwrap_or_default();
    Ok(SolverTiming {
        points,
        setup,
        passes,
        duration,
    })
}
