//! `omnidrive retime` (SPEC 11): the fastest timing of a path's geometry that keeps every limit
//! of SPEC 10, from rest to rest or between given speeds at the ends, and a path planner's
//! limits on the path's reference point where given ([`PlannerLimits`], [`LimitZone`]).
//!
//! The poses (`grid`) are timed by reachability on the path's own points (`passes`) under
//! the limits as intervals of path acceleration (`bounds`). `convert`'s numeric derivatives
//! of the timed samples are not the model's (they overshoot where the acceleration switches),
//! so the result is then checked exactly as `omnidrive check` would check it, and where a limit
//! is broken the speed there is capped lower and the profile solved again, until it passes.
//!
//! The planner's limits are constraints on (s̈, ṡ²) like the wheels' (`planner`), kept
//! exactly rather than at the margin, and verified on the model's own profile: at every grid
//! point with the acceleration leaving and the one arriving (to rounding, 1e-9, else an
//! internal error), which the rows' [`TimedRow`] motion follows (rows between grid points,
//! at a `rate` or where poses are denser than the grid, read the spline's own derivatives
//! there: within a few parts in a million on a curve, exactly on a line). `check`'s numeric
//! derivatives of the rows are not held to them: they smear every step of the acceleration
//! over the stencil, which a planner's follower (fed the model's twist) never sees.

mod arriving;
mod bench;
mod bounds;
mod bus;
mod ends;
mod grid;
mod lines;
mod passes;
mod pieces;
mod planner;
mod problem;
mod rounds;
mod sample;
mod spline;
mod verify;

pub use bench::{SolverTiming, solver_timing};
pub use planner::{LimitZone, PlannerLimit, PlannerLimits};

use crate::io::Source;
use std::io::Write;

use crate::check::check_states;
use crate::convert::{Converter, Options};
use crate::drive::limits::{Limit, WheelLimits};
use crate::error::{Error, Field, OptionProblem, Range, Result, RetimeProblem, Unit};
use crate::frame::{Pose, WorldAccel, WorldTwist};
use crate::io::pipeline::join;
use crate::io::{Columns, RowWriter};
use crate::model::Robot;
use crate::path::read::states;
use crate::path::{HeadingSpan, PathOptions, State};

use rounds::{Motion, time_path};

/// How to retime.
#[derive(Debug, Clone, PartialEq)]
pub struct RetimeOptions {
    /// Aim at (1 − margin) of every wheel limit (room for `check`'s numeric derivatives; the
    /// planner's limits are kept exactly).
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
    /// A path planner's limits on the path's reference point, everywhere but in `zones`;
    /// kept exactly, without the margin.
    pub planner: PlannerLimits,
    /// Stretches of the path with planner limits of their own.
    pub zones: Vec<LimitZone>,
    /// The reference point's speed at the path's first pose, m/s along the path (≥ 0; 0:
    /// from rest).
    pub start_speed: f64,
    /// The reference point's speed at the path's last pose, m/s along the path (≥ 0; 0: to
    /// rest). The timing ends at exactly this speed, or fails where the limits cannot.
    pub end_speed: f64,
    /// Write the model's own world twist and acceleration (vx, vy, omega, ax, ay, alpha; SI,
    /// rad) after t, x, y, phi.
    pub emit_twist: bool,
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
            planner: PlannerLimits::default(),
            zones: Vec::new(),
            start_speed: 0.0,
            end_speed: 0.0,
            emit_twist: false,
        }
    }
}

/// What a retiming found.
#[derive(Debug, Clone, PartialEq)]
pub struct RetimeSummary {
    /// Duration of the new timing, s.
    pub duration: f64,
    /// Duration of the input's own timing, s (`None`: the input carries no timing).
    pub input_duration: Option<f64>,
    /// The input run by its uniform slowdown k (SPEC 10): k·input duration; `None` when no k
    /// suffices, or the input carries no timing.
    pub uniform: Option<f64>,
    /// Per limit kind, the share of the path's points where it binds (within 1 % of its aim,
    /// with the acceleration leaving or arriving at the point).
    pub binding: Vec<(Limit, f64)>,
    /// The same for the planner's limits (within 1 % of the limit).
    pub planner_binding: Vec<(PlannerLimit, f64)>,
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

/// A retiming with its rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Retimed {
    /// What the retiming found.
    pub summary: RetimeSummary,
    /// The rows written, in time order.
    pub rows: Vec<TimedRow>,
}

/// One row of a retiming: its time, the pose, and the model's own motion there (q′·ṡ and
/// q′·s̈ + q″·ṡ² of the profile solved, not numeric derivatives of the rows).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedRow {
    /// Time from the start, s.
    pub t: f64,
    /// x, y (m), φ (rad).
    pub pose: Pose,
    /// World twist ẋ, ẏ (m/s), φ̇ (rad/s).
    pub vel: WorldTwist,
    /// World acceleration ẍ, ÿ (m/s²), φ̈ (rad/s²).
    pub acc: WorldAccel,
}

/// Retimes the path read from `input` for `robot`, writing `t,x,y,phi` (and the twist with
/// [`RetimeOptions::emit_twist`]) to `output`.
pub fn retime<S: Source, W: Write>(
    robot: &Robot,
    input: S,
    output: W,
    options: RetimeOptions,
) -> Result<RetimeSummary> {
    validate(robot, &options)?;
    // Read once through the one CSV reader (its line-length guard included); the states are
    // those `check` computes from the same input, so the summary's uniform slowdown is
    // check's own without reading the input again.
    let states = states(input, options.delimiter, &options.columns, options.path)?;
    let (delimiter, twist) = (options.output_delimiter, options.emit_twist);
    // The model's motion only where it is written: the plain rows are the timing's own.
    let motion = if twist { Motion::With } else { Motion::Without };
    let (summary, timing) = solve(robot, &states, true, options, motion)?;
    let motion = twist.then_some(&timing.motion);
    let rows = timing.rows.iter().enumerate().map(|(i, r)| {
        let motion = motion.map(|m| m[i]);
        (*r, motion)
    });
    write_rows(output, delimiter, twist, rows)?;
    Ok(summary)
}

/// Writes retimed `rows` as [`retime`] does, with `delimiter`: t, x, y, phi, and with
/// `twist` the model's motion vx, vy, omega, ax, ay, alpha.
pub fn write_csv<W: Write>(output: W, delimiter: u8, twist: bool, rows: &[TimedRow]) -> Result<()> {
    let rows = rows.iter().map(|r| {
        let [x, y, phi] = r.pose.0;
        ([r.t, x, y, phi], twist.then_some((r.vel.0, r.acc.0)))
    });
    write_rows(output, delimiter, twist, rows)
}

/// The CSV of rows (t, x, y, φ) with their motion where `twist` asks for it.
fn write_rows<W: Write>(
    output: W,
    delimiter: u8,
    twist: bool,
    rows: impl Iterator<Item = ([f64; 4], Option<([f64; 3], [f64; 3])>)>,
) -> Result<()> {
    let mut w = RowWriter::new(output, None, delimiter);
    let names: &[&str] = if twist {
        &[
            "t", "x", "y", "phi", "vx", "vy", "omega", "ax", "ay", "alpha",
        ]
    } else {
        &["t", "x", "y", "phi"]
    };
    w.header(&names.iter().map(|n| n.to_string()).collect::<Vec<_>>())?;
    let mut values = [0.0; 10];
    for (r, motion) in rows {
        values[..4].copy_from_slice(&r);
        let width = match motion {
            Some((vel, acc)) => {
                values[4..7].copy_from_slice(&vel);
                values[7..].copy_from_slice(&acc);
                10
            }
            None => 4,
        };
        w.row(&values[..width])?;
    }
    w.finish()?;
    Ok(())
}

/// Retimes the path of `states` (their poses, in order; each with its input line, as the
/// readers give them) for `robot`. `timed`: whether the states' times are the input's own
/// timing (a trajectory), or carry none (a planner's path), when the summary has no input
/// duration and no uniform slowdown (their times then only name samples in messages; the
/// geometry is the poses' alone either way). The rows' motion is the model's own: what a
/// follower is fed (`retime` writes it with [`RetimeOptions::emit_twist`]).
pub fn retime_states(
    robot: &Robot,
    states: &[(State, u64)],
    timed: bool,
    options: RetimeOptions,
) -> Result<Retimed> {
    let (summary, timing) = solve(robot, states, timed, options, Motion::With)?;
    let rows = timing
        .rows
        .iter()
        .zip(&timing.motion)
        .map(|(r, (vel, acc))| TimedRow {
            t: r[0],
            pose: Pose([r[1], r[2], r[3]]),
            vel: WorldTwist(*vel),
            acc: WorldAccel(*acc),
        })
        .collect();
    Ok(Retimed { summary, rows })
}

/// [`retime_states`]: the summary and the timing, with the model's motion at its rows or
/// without.
fn solve(
    robot: &Robot,
    states: &[(State, u64)],
    timed: bool,
    options: RetimeOptions,
    motion: Motion,
) -> Result<(RetimeSummary, rounds::Timing)> {
    let limits = validate(robot, &options)?;
    if states.is_empty() {
        return Err(Error::retime(RetimeProblem::NoPath));
    }
    if let Some((zone, z)) = options
        .zones
        .iter()
        .enumerate()
        .find(|(_, z)| z.from > z.to || z.to >= states.len())
    {
        return Err(Error::retime(RetimeProblem::BadZone {
            zone,
            from: z.from,
            to: z.to,
            samples: states.len(),
        }));
    }
    let samples: Vec<(f64, [f64; 3])> = states.iter().map(|(s, _)| (s.t, s.pose.0)).collect();
    let input_duration = samples[samples.len() - 1].0 - samples[0].0;
    let check_options = Options {
        path: options.path,
        delimiter: options.delimiter,
        columns: options.columns.clone(),
        ..Options::default()
    };
    let uniform = &|| -> Result<Option<f64>> {
        if !timed {
            return Ok(None);
        }
        let converter = Converter::new(robot, check_options.clone())?;
        let report = check_states(robot, &converter, states)?;
        Ok(report.slowdown.map(|k| k * input_duration))
    };
    // The summary's uniform slowdown on a second thread while the timing is solved; on this
    // one when no thread is to be had.
    let (uniform, timing) = join(uniform, || {
        time_path(robot, &samples, limits, options.clone(), motion)
    });
    let timing = explain_margin(robot, &samples, &options, timing).map_err(|e| match e {
        // An input without timing has no times to show where.
        Error::Retime { problem } if !timed => Error::retime(problem.untimed()),
        e => e,
    });
    let (uniform, mut timing) = (uniform?, timing?);
    let summary = RetimeSummary {
        duration: timing.duration,
        input_duration: timed.then_some(input_duration),
        uniform,
        binding: std::mem::take(&mut timing.binding.0),
        planner_binding: std::mem::take(&mut timing.planner_binding),
        bound: timing.binding.1,
        repairs: timing.repairs,
        peak: timing.peak,
        dropped: timing.dropped,
        rows: timing.rows.len(),
        heading: states.iter().fold(HeadingSpan::default(), |mut h, (s, _)| {
            h.push(s);
            h
        }),
    };
    Ok((summary, timing))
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
        for (field, v) in [
            (Field::StartSpeed, self.start_speed),
            (Field::EndSpeed, self.end_speed),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                let problem =
                    OptionProblem::out_of_range(v, Range::AtLeast(0.0), Unit::MetresPerSecond);
                return Err(Error::option(field, problem));
            }
        }
        self.planner.check()?;
        for z in &self.zones {
            z.limits.check()?;
        }
        Ok(())
    }
}

/// The options' margin, rate, speeds and planner limits, and some limit to time by: every
/// wheel's limits, or a planner's.
fn validate(robot: &Robot, options: &RetimeOptions) -> Result<Vec<WheelLimits>> {
    options.check()?;
    let limits = WheelLimits::of(robot);
    let planner = !options.planner.is_empty() || options.zones.iter().any(|z| !z.limits.is_empty());
    if !planner && !limits.iter().any(|l| Limit::ALL.iter().any(|&k| l.has(k))) {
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
            let limits = WheelLimits::of(robot);
            let without_margin = time_path(robot, samples, limits, without, Motion::Without)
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
