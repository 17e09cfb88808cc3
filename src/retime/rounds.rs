//! The rounds of a retiming: solve the profile (`passes`, through [`Timed::solve`]), write
//! the rows, judge them as `check` would (`verify`), and where a row is above the aim, aim
//! lower around it and solve again, until every row passes.

use super::RetimeOptions;
use super::bounds::Bounds;
use super::ends;
use super::grid::Grid;
use super::lines::{Lines, PointLines};
use super::planner::{Planner, PlannerLimit};
use super::problem::{self, Problem, Terms};
use super::sample::{Limits, Timed, Written};
use super::verify::{Checker, Verdicts};
use crate::drive::limits::{Limit, WheelLimits};
use crate::error::{Error, Field, InputSample, OptionProblem, Result, RetimeProblem};
use crate::model::Robot;
use crate::tolerance::{CHECK_NOISE, LIMIT};

/// Rounds of repair before giving up.
const REPAIRS: usize = 200;

/// A limit binds at a point (for the summary) from this share of its aim.
const BINDS: f64 = 0.99;

/// Rows a `--rate` may ask for at most.
const MAX_ROWS: f64 = 1e8;

/// A timing that passes `check`.
pub(super) struct Timing {
    pub duration: f64,
    /// Per limit kind and overall, the share of the points where it binds.
    pub binding: (Vec<(Limit, f64)>, f64),
    pub repairs: usize,
    pub peak: f64,
    pub dropped: usize,
    /// t, x, y, φ.
    pub rows: Vec<[f64; 4]>,
    /// The model's world twist and acceleration at each row (none with [`Motion::Without`]).
    pub motion: Vec<([f64; 3], [f64; 3])>,
    /// Per planner limit, the share of the points where it binds.
    pub planner_binding: Vec<(PlannerLimit, f64)>,
}

/// Whether a timing gives the model's motion at its rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Motion {
    /// [`Timing::motion`] holds every row's.
    With,
    /// [`Timing::motion`] is empty (the rows alone are written).
    Without,
}

/// Solves the timing of `samples` (t and pose) and repairs it until `check` passes it.
pub(super) fn time_path(
    robot: &Robot,
    samples: &[(f64, [f64; 3])],
    limits: Vec<WheelLimits>,
    options: RetimeOptions,
    motion: Motion,
) -> Result<Timing> {
    let pose_list: Vec<[f64; 3]> = samples.iter().map(|s| s.1).collect();
    let Problem {
        grid,
        dynamics,
        terms,
    } = Problem::new(robot, &pose_list)?;
    let bounds = Bounds::new(limits.clone(), dynamics.as_ref(), options.margin)
        .with_bus(robot.battery_model(), options.margin);
    let caps = problem::caps(&terms, &bounds);
    let planner = Planner::new(&grid, &options.planner, &options.zones);
    let ends = ends::speeds(&grid, &options, &caps, planner.as_ref())?;
    let aim = repair_above(options.margin);
    let mut rounds = Rounds {
        samples,
        options: &options,
        grid: &grid,
        terms: &terms,
        bounds: &bounds,
        at_aim: PointLines::new(&terms, &bounds),
        check: Checker::new(robot, aim, options.margin)?,
        aim,
        tighten: caps.iter().map(|c| vec![None; c.len()]).collect(),
        same: caps.iter().map(|c| vec![true; c.len()]).collect(),
        caps,
        planner: planner.as_ref(),
        ends,
        repairs: 0,
    };
    let mut previous: Option<Timed> = None;
    loop {
        let timed = rounds.solve(previous.as_ref())?;
        let (rows, untimed) = rounds.rows(&timed)?;
        let (broken, peak) = rounds.judge(&timed, previous.as_ref(), &rows)?;
        if broken.is_empty() {
            let planner_binding = match &planner {
                Some(p) => p.binding(&grid, &|seg, k| {
                    (timed.state(seg, k), timed.arriving(seg, k))
                })?,
                None => Vec::new(),
            };
            return Ok(Timing {
                duration: timed.duration(),
                binding: binding(
                    &grid,
                    &timed,
                    &terms,
                    &rounds.check,
                    &bounds,
                    options.margin,
                ),
                repairs: rounds.repairs,
                peak,
                dropped: grid.dropped + untimed,
                motion: match motion {
                    Motion::With => timed.motion(&grid, &rows),
                    Motion::Without => Vec::new(),
                },
                rows,
                planner_binding,
            });
        }
        rounds.repair(&timed, &rows, &broken)?;
        previous = Some(timed);
    }
}

/// What the rounds of one retiming share: the path, its limits, and where a repair has aimed
/// lower.
struct Rounds<'a> {
    samples: &'a [(f64, [f64; 3])],
    options: &'a RetimeOptions,
    grid: &'a Grid,
    terms: &'a Terms,
    bounds: &'a Bounds<'a>,
    /// Every point's limits as lines at the robot's aim (none with a motor).
    at_aim: PointLines,
    check: Checker<'a>,
    /// A row above this fraction of a limit is repaired.
    aim: f64,
    /// Per point, the factor (< 1) by which repairs have scaled its aim down; `None` where
    /// no repair has (the robot's aim, whose lines [`Rounds::at_aim`] holds).
    tighten: Vec<Vec<Option<f64>>>,
    /// Per point: its limits are those of the previous solution (no repair there since).
    same: Vec<Vec<bool>>,
    /// Per point, the speed² cap at the robot's aim.
    caps: Vec<Vec<f64>>,
    /// The planner's limits (none set: `None`), which no repair tightens.
    planner: Option<&'a Planner>,
    /// ṡ² at the path's first and last point.
    ends: (f64, f64),
    /// Rounds of repair so far.
    repairs: usize,
}

impl Rounds<'_> {
    /// The profile under the limits as repaired so far (`previous`, the last round's, speeds
    /// the passes up); fails where no speed passes a point.
    fn solve(&self, previous: Option<&Timed>) -> Result<Timed> {
        let (bounds, terms, tighten) = (self.bounds, self.terms, &self.tighten);
        let planner = self.planner;
        let wheels = |seg: usize, k: usize, u: f64| {
            bounds.interval(terms.point(seg, k), u, tighten[seg][k].unwrap_or(1.0))
        };
        let wheel_lines = |seg: usize, k: usize, l: &mut Lines| match tighten[seg][k] {
            None => self.at_aim.get(seg, k, l),
            Some(t) => bounds.lines(terms.point(seg, k), t, l),
        };
        // The speed caps at every point's aim (ṡ ∝ the aim of the speed limit).
        // The planner's caps are no aim of the robot's: no repair scales them.
        let at_caps: Vec<Vec<f64>> = self
            .caps
            .iter()
            .zip(tighten)
            .enumerate()
            .map(|(seg, (c, t))| {
                c.iter()
                    .zip(t)
                    .enumerate()
                    .map(|(k, (c, t))| {
                        let c = t.map_or(*c, |t| c * t * t);
                        planner.map_or(c, |p| c.min(p.cap(seg, k)))
                    })
                    .collect()
            })
            .collect();
        let limits = Limits {
            wheels: &wheels,
            lines: bounds.has_lines().then_some(&wheel_lines),
            planner,
        };
        let timed = Timed::solve(
            self.grid,
            &at_caps,
            limits,
            previous.map(|p| (p, &self.same[..])),
            match self.options.rate {
                None => Written::AtPoses,
                Some(_) => Written::AtRate,
            },
            self.ends,
        )
        .map_err(|(seg, k)| self.infeasible(seg, k))?;
        ends::reached(self.grid, &timed, self.ends, self.options.end_speed)?;
        if let Some((seg, k)) = timed.unbounded() {
            let i = self.input(seg, k);
            return Err(Error::retime(RetimeProblem::Unbounded {
                at: self.sample(i),
            }));
        }
        Ok(timed)
    }

    /// The input index of point `k` of segment `seg`.
    fn input(&self, seg: usize, k: usize) -> usize {
        self.grid.input[self.grid.segments[seg].points[k]]
    }

    /// Input sample `i` as a message names it.
    fn sample(&self, i: usize) -> InputSample {
        InputSample {
            number: i + 1,
            t: Some(self.samples[i].0),
        }
    }

    /// Why no timing passes point `k` of segment `seg`.
    fn infeasible(&self, seg: usize, k: usize) -> Error {
        if (seg, k) == (0, 0) && self.ends.0 > 0.0 {
            return Error::retime(RetimeProblem::StartUnkept {
                speed: self.options.start_speed,
            });
        }
        Error::retime(RetimeProblem::Infeasible {
            at: self.sample(self.input(seg, k)),
            repairs: self.repairs,
            resampled: self.options.rate.is_some(),
            without_margin: None,
        })
    }

    /// The rows `timed` gives (and how many poses it could not time apart), refused where a
    /// `--rate` asks for too many or too few, or turns too far between rows.
    fn rows(&self, timed: &Timed) -> Result<(Vec<[f64; 4]>, usize)> {
        let rate = self.options.rate;
        if let Some(rate) = rate
            && timed.duration() * rate > MAX_ROWS
        {
            return Err(Error::option(
                Field::RetimeRate,
                OptionProblem::TooManyRows {
                    rate,
                    rows: timed.duration() * rate,
                    duration: timed.duration(),
                    max: MAX_ROWS,
                },
            ));
        }
        let (rows, untimed) = timed.rows(self.grid, rate);
        if rows.len() < 3 {
            return Err(Error::option(
                Field::RetimeRate,
                OptionProblem::TooFewRows {
                    rows: rows.len(),
                    duration: timed.duration(),
                    min: 3,
                },
            ));
        }
        // At the poses the rows turn as the input did (a reader unwraps them as it did).
        if let Some(w) = rows
            .windows(2)
            .filter(|_| rate.is_some())
            .find(|w| (w[1][3] - w[0][3]).abs() >= std::f64::consts::PI)
        {
            return Err(Error::option(
                Field::RetimeRate,
                OptionProblem::HeadingJump {
                    turn: w[1][3] - w[0][3],
                    from: w[0][0],
                    to: w[1][0],
                },
            ));
        }
        Ok((rows, untimed))
    }

    /// The rows above the aim, and the highest fraction of a limit of all.
    ///
    /// A round of repair changes the profile only near what it repaired: the rows around the
    /// changes are checked first, the rest once they pass (the rest keep their states but for
    /// the rounding of their shifted times, and a timing is only taken whole).
    fn judge(
        &self,
        timed: &Timed,
        previous: Option<&Timed>,
        rows: &[[f64; 4]],
    ) -> Result<Verdicts> {
        match previous {
            Some(before) if self.options.rate.is_none() => {
                let near = timed.changed_rows(before, rows);
                let (broken, peak) = self.check.broken_at(rows, &near)?;
                if broken.is_empty() {
                    let (rest, rest_peak) =
                        self.check.broken_at(rows, &complement(&near, rows.len()))?;
                    Ok((rest, peak.max(rest_peak)))
                } else {
                    Ok((broken, peak))
                }
            }
            _ => self.check.broken(rows),
        }
    }

    /// Aims lower around the `broken` rows of `timed` (giving up after [`REPAIRS`] rounds).
    fn repair(&mut self, timed: &Timed, rows: &[[f64; 4]], broken: &[(usize, f64)]) -> Result<()> {
        self.repairs += 1;
        if self.repairs > REPAIRS {
            return Err(Error::retime(RetimeProblem::StillBroken {
                rounds: REPAIRS,
                t: rows[broken[0].0][0],
            }));
        }
        let at: Vec<(f64, f64, f64)> = broken
            .iter()
            .map(|&(row, r)| {
                let from = rows[row.saturating_sub(1)][0];
                let to = rows[(row + 1).min(rows.len() - 1)][0];
                (from, to, r / self.aim)
            })
            .collect();
        let before = self.tighten.clone();
        timed.tighten_at(&at, &mut self.tighten);
        for ((same, now), before) in self.same.iter_mut().zip(&self.tighten).zip(&before) {
            for ((s, t), b) in same.iter_mut().zip(now).zip(before) {
                *s = t.map(f64::to_bits) == b.map(f64::to_bits);
            }
        }
        Ok(())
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
/// thousandth of the margin above it (at least [`CHECK_NOISE`]) for `check`'s derivatives,
/// whose rounding alone moves a ratio by that much; `check`'s own threshold, [`LIMIT`], at
/// `--margin 0`, where the passes aim [`crate::tolerance::AIM_BELOW`] below it.
fn repair_above(margin: f64) -> f64 {
    let aim = 1.0 - margin;
    (aim + (CHECK_NOISE * aim).max(0.001 * margin)).min(LIMIT)
}

/// Per limit kind, the share of points where some wheel is within 1 % of the aimed limit
/// with the acceleration leaving the point or the one arriving there; and the share where
/// any limit is.
fn binding(
    grid: &Grid,
    timed: &Timed,
    terms: &Terms,
    check: &Checker<'_>,
    bounds: &Bounds,
    margin: f64,
) -> (Vec<(Limit, f64)>, f64) {
    let mut count = [0usize; Limit::ALL.len()];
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
            let ratios: Vec<_> = states.iter().map(|s| check.ratios(s)).collect();
            for (j, _) in Limit::ALL.iter().enumerate() {
                let active = ratios.iter().any(|r| r[j] >= (1.0 - margin) * BINDS);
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
    use super::{complement, repair_above};
    use crate::tolerance::{AIM_BELOW, CHECK_NOISE, LIMIT};

    /// A row is repaired above the margin's aim plus check's noise, never above check's own
    /// threshold, and the passes' aim (AIM_BELOW lower) plus that noise is not repaired: at
    /// `--margin 0` the threshold is check's own.
    #[test]
    fn repairs_start_above_the_passes_aim_and_noise_and_never_above_checks_threshold() {
        assert_eq!(repair_above(0.0), LIMIT);
        for margin in [0.0, 1e-9, 1e-6, 1e-4, 0.001, 0.005, 0.05, 0.2, 0.499] {
            let above = repair_above(margin);
            let aim = 1.0 - margin;
            let passes = aim * (1.0 - AIM_BELOW);
            assert!(above <= LIMIT, "{margin}: {above}");
            assert!(passes * (1.0 + CHECK_NOISE) < above, "{margin}: {above}");
            assert!(
                above >= (aim * (1.0 + CHECK_NOISE)).min(LIMIT),
                "{margin}: {above}"
            );
            // Within a thousandth of the margin (or check's noise) of the aim, to the rounding
            // of the sum near 1.
            let room = (0.001 * margin).max(CHECK_NOISE * aim);
            assert!(
                above - aim <= room + 2.0 * f64::EPSILON,
                "{margin}: {above}"
            );
        }
    }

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
