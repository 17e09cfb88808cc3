//! `omnidrive retime` (SPEC 11): the fastest timing of a path's geometry that keeps every limit
//! of SPEC 10, from rest to rest.
//!
//! The poses (`grid`) are timed by reachability on the path's own points (`passes`) under
//! the limits as intervals of path acceleration (`bounds`). `convert`'s numeric derivatives
//! of the timed samples are not the model's (they overshoot where the acceleration switches),
//! so the result is then checked exactly as `omnidrive check` would check it, and where a limit
//! is broken the speed there is capped lower and the profile solved again, until it passes.

mod bench;
mod bounds;
mod grid;
mod lines;
mod passes;
mod problem;
mod sample;
mod spline;
mod verify;

pub use bench::{SolverTiming, solver_timing};

use std::io::{Read, Write};

use crate::convert::{Converter, Options};
use crate::drive::limits::{Limit, WheelLimits};
use crate::error::{Error, Result};
use crate::io::{Columns, RowWriter};
use crate::model::Robot;
use crate::path::read::states;
use crate::path::{HeadingSpan, PathOptions};
use crate::tools::limits::check_states;

use bounds::Bounds;
use grid::Grid;
use lines::{Lines, PointLines};
use problem::{Problem, Terms};
use sample::Timed;
use verify::Checker;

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

/// Rounds of repair before giving up.
const REPAIRS: usize = 200;

/// Retimes the path read from `input` for `robot`, writing `t,x,y,phi` to `output`.
pub fn retime<R: Read, W: Write>(
    robot: &Robot,
    mut input: R,
    output: W,
    options: RetimeOptions,
) -> Result<RetimeSummary> {
    if !(0.0..0.5).contains(&options.margin) {
        return Err(Error::option("--margin", "must be in [0, 0.5)"));
    }
    if let Some(r) = options.rate
        && !(r.is_finite() && r > 0.0)
    {
        return Err(Error::option(
            "--rate",
            "must be a positive number of samples per second",
        ));
    }
    let limits = WheelLimits::of(robot);
    if !limits.iter().any(|l| Limit::ALL.iter().any(|&k| l.has(k))) {
        return Err(Error::Retime {
            problem: "nothing bounds the speed: the robot file gives no max_speed, max_torque, \
                      motor or wheel_friction (and no mass for the motor and traction limits)"
                .into(),
        });
    }
    // Read once through the one CSV reader (its line-length guard included); the states are
    // those `check` computes from the same input, so the summary's uniform slowdown is
    // check's own without reading the input again.
    let states = states(
        &mut input,
        options.delimiter,
        &options.columns,
        options.path,
    )?;
    let samples: Vec<(f64, [f64; 3])> = states.iter().map(|(s, _)| (s.t, s.pose)).collect();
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
    let (uniform, timing) = std::thread::scope(|scope| {
        match std::thread::Builder::new().spawn_scoped(scope, uniform) {
            Ok(handle) => {
                let timing = time_path(robot, &samples, limits, options.clone());
                let uniform = handle
                    .join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
                (uniform, timing)
            }
            Err(_) => (
                uniform(),
                time_path(robot, &samples, limits, options.clone()),
            ),
        }
    });
    let timing = match timing {
        Err(Error::Retime { problem })
            if options.margin > 0.0 && problem.starts_with("no timing") =>
        {
            // Where it is the margin that cannot be met, say so.
            let limits = WheelLimits::of(robot);
            let without = RetimeOptions {
                margin: 0.0,
                ..options.clone()
            };
            Err(Error::Retime {
                problem: match time_path(robot, &samples, limits, without) {
                    Ok(t) => format!(
                        "{problem}; it is the margin ({}) that cannot be met there: without it a timing of {:.3} s keeps every limit",
                        options.margin, t.duration
                    ),
                    Err(_) => problem,
                },
            })
        }
        timing => timing,
    };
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

/// A timing that passes `check`.
struct Timing {
    duration: f64,
    binding: (Vec<(Limit, f64)>, f64),
    repairs: usize,
    peak: f64,
    dropped: usize,
    /// t, x, y, φ.
    rows: Vec<[f64; 4]>,
}

/// Solves the timing of `samples` (t and pose) and repairs it until `check` passes it.
fn time_path(
    robot: &Robot,
    samples: &[(f64, [f64; 3])],
    limits: Vec<WheelLimits>,
    options: RetimeOptions,
) -> Result<Timing> {
    let pose_list: Vec<[f64; 3]> = samples.iter().map(|s| s.1).collect();
    let Problem {
        grid,
        dynamics,
        terms,
    } = Problem::new(robot, &pose_list)?;
    let bounds = Bounds::new(limits.clone(), dynamics.as_ref(), options.margin);
    let caps = problem::caps(&terms, &bounds);
    let at_aim = PointLines::new(&terms, &bounds);
    let mut tighten: Vec<Vec<f64>> = caps.iter().map(|c| vec![1.0; c.len()]).collect();
    let aim = repair_above(options.margin);
    let check = Checker::new(robot, aim)?;
    let mut repairs = 0;
    let mut previous: Option<Timed> = None;
    // Per point: its limits are those of the previous solution (no repair there since).
    let mut same: Vec<Vec<bool>> = caps.iter().map(|c| vec![true; c.len()]).collect();
    loop {
        let interval =
            |seg: usize, k: usize, u: f64| bounds.interval(terms.point(seg, k), u, tighten[seg][k]);
        let lines = |seg: usize, k: usize, l: &mut Lines| match tighten[seg][k] {
            1.0 => at_aim.get(seg, k, l),
            t => bounds.lines(terms.point(seg, k), t, l),
        };
        // The speed caps at every point's aim (ṡ ∝ the aim of the speed limit).
        let at_caps: Vec<Vec<f64>> = caps
            .iter()
            .zip(&tighten)
            .map(|(c, t)| c.iter().zip(t).map(|(c, t)| c * t * t).collect())
            .collect();
        let timed = Timed::solve(
            &grid,
            &at_caps,
            &interval,
            bounds.has_lines().then_some(&lines),
            previous.as_ref().map(|p| (p, &same[..])),
            options.rate.is_none(),
        )
        .map_err(|(seg, k)| {
            let i = grid.input[grid.segments[seg].points[k]];
            let at = format!("the path's sample {} (t = {} in the input)", i + 1, samples[i].0);
            Error::Retime {
                problem: if repairs == 0 {
                    format!(
                        "no timing keeps the limits at {at}: a limit is broken even at rest there, \
                         or no acceleration that starts or stops the robot there keeps them all"
                    )
                } else {
                    format!(
                        "after {repairs} rounds of aiming lower where check found a limit broken, no timing keeps the limits at {at}{}",
                        if options.rate.is_some() { "; a higher --rate samples the motion closely enough for check" } else { "" }
                    )
                },
            }
        })?;
        if let Some((seg, k)) = timed.unbounded() {
            let i = grid.input[grid.segments[seg].points[k]];
            return Err(Error::Retime {
                problem: format!(
                    "nothing bounds the speed near the path's sample {} (t = {} in the input): \
                     none of the limits the robot file gives binds this motion",
                    i + 1,
                    samples[i].0
                ),
            });
        }
        if let Some(rate) = options.rate
            && timed.duration() * rate > MAX_ROWS
        {
            return Err(Error::option(
                "--rate",
                format!(
                    "({rate} Hz) asks for {:.3e} rows over {:.3} s; at most {MAX_ROWS:e}",
                    timed.duration() * rate,
                    timed.duration()
                ),
            ));
        }
        let (rows, untimed) = timed.rows(&grid, options.rate);
        if rows.len() < 3 {
            return Err(Error::option(
                "--rate",
                format!(
                    "gives {} samples over {:.3} s; a reader needs at least 3",
                    rows.len(),
                    timed.duration()
                ),
            ));
        }
        // At the poses the rows turn as the input did (a reader unwraps them as it did).
        if let Some(w) = rows
            .windows(2)
            .filter(|_| options.rate.is_some())
            .find(|w| (w[1][3] - w[0][3]).abs() >= std::f64::consts::PI)
        {
            return Err(Error::option(
                "--rate",
                format!(
                    "is too low: the heading turns {:.3} rad between the samples at t = {:.4} s and {:.4} s, \
                     which a reader would unwrap into a different motion (more than π)",
                    w[1][3] - w[0][3],
                    w[0][0],
                    w[1][0]
                ),
            ));
        }
        // A round of repair changes the profile only near what it repaired: the rows around
        // the changes are checked first, the rest once they pass (the rest keep their states
        // but for the rounding of their shifted times, and a timing is only taken whole).
        let (broken, peak) = match &previous {
            Some(before) if options.rate.is_none() => {
                let near = timed.changed_rows(before, &rows);
                let (broken, peak) = check.broken_at(&rows, &near)?;
                if broken.is_empty() {
                    let (rest, rest_peak) =
                        check.broken_at(&rows, &complement(&near, rows.len()))?;
                    (rest, peak.max(rest_peak))
                } else {
                    (broken, peak)
                }
            }
            _ => check.broken(&rows)?,
        };
        if broken.is_empty() {
            return Ok(Timing {
                duration: timed.duration(),
                binding: binding(&grid, &timed, &terms, &limits, &bounds, options.margin),
                repairs,
                peak,
                dropped: grid.dropped + untimed,
                rows,
            });
        }
        repairs += 1;
        if repairs > REPAIRS {
            return Err(Error::Retime {
                problem: format!(
                    "the timing still breaks a limit after {REPAIRS} rounds of repair (first at t = {})",
                    rows[broken[0].0][0]
                ),
            });
        }
        let at: Vec<(f64, f64, f64)> = broken
            .iter()
            .map(|&(row, r)| {
                let from = rows[row.saturating_sub(1)][0];
                let to = rows[(row + 1).min(rows.len() - 1)][0];
                (from, to, r / aim)
            })
            .collect();
        let before = tighten.clone();
        timed.tighten_at(&at, &mut tighten);
        for ((same, now), before) in same.iter_mut().zip(&tighten).zip(&before) {
            for ((s, t), b) in same.iter_mut().zip(now).zip(before) {
                *s = t.to_bits() == b.to_bits();
            }
        }
        previous = Some(timed);
    }
}

/// The rows of `0..len` outside the sorted, disjoint `ranges`.
fn complement(ranges: &[std::ops::Range<usize>], len: usize) -> Vec<std::ops::Range<usize>> {
    let mut rest = Vec::with_capacity(ranges.len() + 1);
    let mut from = 0;
    for r in ranges {
        if r.start > from {
            rest.push(from..r.start);
        }
        from = r.end;
    }
    if from < len {
        rest.push(from..len);
    }
    rest
}

/// The fraction of a limit above which a written row is repaired: the aim 1 − margin, and a
/// thousandth of the margin above it (at least a part in 10⁶) for `check`'s derivatives, whose
/// rounding alone moves a ratio by about a part in 10⁶ where samples are 10 µs apart (ε·|x|/Δt²
/// in the acceleration); `check`'s own threshold, 1, at `--margin 0`, where the passes aim
/// [`bounds::AIM_BELOW`] below it.
fn repair_above(margin: f64) -> f64 {
    let aim = 1.0 - margin;
    (aim + (1e-6 * aim).max(0.001 * margin)).min(1.0)
}

/// Rows a `--rate` may ask for at most.
const MAX_ROWS: f64 = 1e8;

/// Per limit kind, the share of points where some wheel is within 1 % of the aimed limit
/// with the acceleration leaving the point or the one arriving there; and the share where
/// any limit is.
fn binding(
    grid: &Grid,
    timed: &Timed,
    terms: &Terms,
    limits: &[WheelLimits],
    bounds: &Bounds,
    margin: f64,
) -> (Vec<(Limit, f64)>, f64) {
    let mut count = [0usize; 6];
    let (mut points, mut any) = (0, 0);
    for seg in 0..grid.segments.len() {
        for (k, point) in terms.points(seg).enumerate() {
            points += 1;
            let (u, a) = timed.state(seg, k);
            let arriving = timed.arriving(seg, k);
            let states = [Some(a), arriving]
                .into_iter()
                .flatten()
                .map(|a| bounds.wheel_states(point, u, a))
                .collect::<Vec<_>>();
            let mut bound = false;
            for (j, &kind) in Limit::ALL.iter().enumerate() {
                let active = states.iter().any(|states| {
                    states.iter().zip(limits).any(|(st, l)| {
                        l.ratio(kind, st)
                            .is_some_and(|r| r >= (1.0 - margin) * 0.99)
                    })
                });
                count[j] += usize::from(active);
                bound |= active;
            }
            any += usize::from(bound);
        }
    }
    let share = |c: usize| c as f64 / points.max(1) as f64;
    let kinds = Limit::ALL
        .iter()
        .zip(count)
        .filter(|(_, c)| *c > 0)
        .map(|(&k, c)| (k, share(c)))
        .collect();
    (kinds, share(any))
}

#[cfg(test)]
mod tests {
    use super::complement;

    /// The rows a repair round checks after the changed ones are every other row: with the
    /// changed ones, the whole timing.
    #[test]
    #[allow(clippy::single_range_in_vec_init)] // one range of rows is what is meant
    fn the_rest_of_the_changed_rows_is_every_other_row() {
        assert_eq!(complement(&[2..4, 6..7], 10), [0..2, 4..6, 7..10]);
        assert_eq!(complement(&[0..3, 3..5], 5), []);
        assert_eq!(complement(&[], 4), [0..4]);
        assert_eq!(complement(&[1..9], 9), [0..1]);
    }
}
