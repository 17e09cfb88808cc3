//! `omnidrive retime` (SPEC 11): the fastest timing of a path's geometry that keeps every limit
//! of SPEC 10, from rest to rest.
//!
//! The poses (`grid`) are timed by reachability on the path's own points (`passes`) under
//! the limits as intervals of path acceleration (`bounds`). `convert`'s numeric derivatives
//! of the timed samples are not the model's (they overshoot where the acceleration switches),
//! so the result is then checked exactly as `omnidrive check` would check it, and where a limit
//! is broken the speed there is capped lower and the profile solved again, until it passes.

mod arriving;
mod bench;
mod bounds;
mod grid;
mod lines;
mod passes;
mod problem;
mod rounds;
mod sample;
mod spline;
mod verify;

pub use bench::{SolverTiming, solver_timing};

use std::io::{Read, Write};

use crate::check::check_states;
use crate::convert::{Converter, Options};
use crate::drive::limits::{Limit, WheelLimits};
use crate::error::{Error, Field, OptionProblem, Range, Result, RetimeProblem, Unit};
use crate::io::pipeline::join;
use crate::io::{Columns, RowWriter};
use crate::model::Robot;
use crate::path::read::states;
use crate::path::{HeadingSpan, PathOptions};

use rounds::time_path;

/// How to retime.
#[derive(Debug, Clone, PartialEq)]
pub struct RetimeOptions {
    /// Aim at (1 − margin) of every limit.
    pub margin: f64,
    /// Resample every 1/rate s instead of timing the input's poses.
    pub rate: Option<f64>,
    /// How the input is read (heading unit, start pose of twist files, unwrap).
    pub path: PathOptions,
    /// Field delimiter of the input.
    pub delimiter: u8,
    /// Column map and time unit of the input.
    pub columns: Columns,
    /// Field delimiter of the output.
    pub output_delimiter: u8,
}

impl Default for RetimeOptions {
    fn default() -> Self {
        RetimeOptions {
            margin: 0.005,
            rate: None,
            path: PathOptions::default(),
            delimiter: b',',
            columns: Columns::default(),
            output_delimiter: b',',
        }
    }
}

/// What a retiming found.
#[derive(Debug, Clone, PartialEq)]
pub struct RetimeSummary {
    /// Duration of the new timing, s.
    pub duration: f64,
    /// Duration of the input's own timing, s.
    pub input_duration: f64,
    /// The input run by its uniform slowdown k (SPEC 10): k·input duration; `None` when no k
    /// suffices.
    pub uniform: Option<f64>,
    /// Per limit kind, the share of the path's points where it binds (within 1 % of its aim,
    /// with the acceleration leaving or arriving at the point).
    pub binding: Vec<(Limit, f64)>,
    /// The share of the path's points where some limit binds.
    pub bound: f64,
    /// Rounds of local repair after the first solution.
    pub repairs: usize,
    /// The highest fraction of any limit that the written timing reaches, as `check` judges
    /// the rows written.
    pub peak: f64,
    /// Input poses dropped as repeats of the pose before them, or closer to it than their
    /// times can tell apart (not written).
    pub dropped: usize,
    /// Rows written.
    pub rows: usize,
    /// How far and how fast the input's heading turned (a heading in degrees read as
    /// radians shows here).
    pub heading: HeadingSpan,
}

/// Retimes the path read from `input` for `robot`, writing `t,x,y,phi` to `output`.
pub fn retime<R: Read, W: Write>(
    robot: &Robot,
    mut input: R,
    output: W,
    options: RetimeOptions,
) -> Result<RetimeSummary> {
    let limits = validate(robot, &options)?;
    // Read once through the one CSV reader (its line-length guard included); the states are
    // those `check` computes from the same input, so the summary's uniform slowdown is
    // check's own without reading the input again.
    let states = states(
        &mut input,
        options.delimiter,
        &options.columns,
        options.path,
    )?;
    let samples: Vec<(f64, [f64; 3])> = states.iter().map(|(s, _)| (s.t, s.pose.0)).collect();
    let input_duration = samples[samples.len() - 1].0 - samples[0].0;
    let check_options = Options {
        path: options.path,
        delimiter: options.delimiter,
        columns: options.columns.clone(),
        ..Options::default()
    };
    let uniform = &|| -> Result<Option<f64>> {
        let converter = Converter::new(robot, check_options.clone())?;
        let report = check_states(robot, &converter, &states)?;
        Ok(report.slowdown.map(|k| k * input_duration))
    };
    // The summary's uniform slowdown on a second thread while the timing is solved; on this
    // one when no thread is to be had.
    let (uniform, timing) = join(uniform, || {
        time_path(robot, &samples, limits, options.clone())
    });
    let timing = explain_margin(robot, &samples, &options, timing);
    let (uniform, timing) = (uniform?, timing?);
    let mut w = RowWriter::new(output, None, options.output_delimiter);
    w.header(&["t", "x", "y", "phi"].map(String::from))?;
    for r in &timing.rows {
        w.row(r)?;
    }
    w.finish()?;
    Ok(RetimeSummary {
        duration: timing.duration,
        input_duration,
        uniform,
        binding: timing.binding.0,
        bound: timing.binding.1,
        repairs: timing.repairs,
        peak: timing.peak,
        dropped: timing.dropped,
        rows: timing.rows.len(),
        heading: states.iter().fold(HeadingSpan::default(), |mut h, (s, _)| {
            h.push(s);
            h
        }),
    })
}

impl RetimeOptions {
    /// Fails unless the margin is in [0, 0.5) and the rate, if any, is a positive number.
    pub fn check(&self) -> Result<()> {
        if !(0.0..0.5).contains(&self.margin) {
            let range = Range::HalfOpen(0.0, 0.5);
            let problem = OptionProblem::out_of_range(self.margin, range, Unit::Fraction);
            return Err(Error::option(Field::Margin, problem));
        }
        if let Some(r) = self.rate
            && !(r.is_finite() && r > 0.0)
        {
            let problem = OptionProblem::out_of_range(r, Range::Positive, Unit::SamplesPerSecond);
            return Err(Error::option(Field::RetimeRate, problem));
        }
        Ok(())
    }
}

/// The options' margin and rate, and some limit to time by: every wheel's limits.
fn validate(robot: &Robot, options: &RetimeOptions) -> Result<Vec<WheelLimits>> {
    options.check()?;
    let limits = WheelLimits::of(robot);
    if !limits.iter().any(|l| Limit::ALL.iter().any(|&k| l.has(k))) {
        return Err(Error::retime(RetimeProblem::NoLimits));
    }
    Ok(limits)
}

/// Where no timing keeps the limits at the margin but one does without it, says so.
fn explain_margin(
    robot: &Robot,
    samples: &[(f64, [f64; 3])],
    options: &RetimeOptions,
    timing: Result<rounds::Timing>,
) -> Result<rounds::Timing> {
    match timing {
        Err(Error::Retime {
            problem:
                RetimeProblem::Infeasible {
                    at,
                    repairs: 0,
                    resampled,
                    without_margin: None,
                },
        }) if options.margin > 0.0 => {
            let without = RetimeOptions {
                margin: 0.0,
                ..options.clone()
            };
            let without_margin = time_path(robot, samples, WheelLimits::of(robot), without)
                .ok()
                .map(|t| (options.margin, t.duration));
            Err(Error::retime(RetimeProblem::Infeasible {
                at,
                repairs: 0,
                resampled,
                without_margin,
            }))
        }
        timing => timing,
    }
}
