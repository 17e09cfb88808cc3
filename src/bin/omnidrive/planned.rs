//! The planners' files on the command line: opening a trajectory in any format, a
//! PathPlanner path's constraints as retime's options, and a retimed path written as a
//! Choreo trajectory.

use std::io::{Read, Write};

use anyhow::{Context, Result};
use omnidrive::drive::{Dynamics, STANDSTILL};
use omnidrive::path::{PathOptions, State};
use omnidrive::planner::pathplanner::{Constraints, Path as PlannerPath};
use omnidrive::planner::{self, Format, Planned, choreo};
use omnidrive::retime::{LimitZone, PlannerLimits, RetimeOptions, TimedRow};
use omnidrive::{Convention, Robot};

use crate::config::{Source, Stream};
use crate::files::reader;

/// A trajectory as a command reads it.
pub enum Input {
    /// CSV, to be streamed.
    Csv(Box<dyn Read + Send>),
    /// A planner's file, read whole.
    Planned(Planned),
}

/// Opens `source` in its format (a planner's file is read whole, and one over
/// [`planner::MAX_BYTES`] is refused before reading); `wrap` wraps the reader (a progress
/// bar).
pub fn open(
    source: &Source,
    path: PathOptions,
    wrap: impl FnOnce(Box<dyn Read + Send>) -> Box<dyn Read + Send>,
) -> Result<Input> {
    let input = wrap(reader(&source.stream)?);
    let Some(file) = source.format.planner() else {
        return Ok(Input::Csv(input));
    };
    let name = source.name();
    if let Stream::File(p) = &source.stream
        && let Ok(meta) = std::fs::metadata(p)
        && meta.len() > planner::MAX_BYTES
    {
        return Err(anyhow::Error::from(planner::too_large(file, meta.len())).context(name));
    }
    let bytes = planner::read_limited(input, file).with_context(|| name.clone())?;
    let planned =
        planner::read(&bytes, source.format, source.planner, path).with_context(|| name)?;
    Ok(Input::Planned(planned))
}

/// A PathPlanner path's points as states for retime: their poses, and times that only order
/// them (the path has no timing).
pub fn path_states(path: &PlannerPath) -> Vec<(State, u64)> {
    path.points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let state = State {
                t: i as f64,
                pose: omnidrive::frame::Pose([p.x, p.y, p.heading]),
                ..State::default()
            };
            (state, i as u64)
        })
        .collect()
}

/// The planner limits of a PathPlanner path's constraints: their numbers, none where
/// infinite (the reader makes `unlimited` global constraints infinite; a zone's `unlimited`
/// flag is ignored and its numbers used, as PathPlannerLib does).
fn limits(c: &Constraints) -> PlannerLimits {
    let finite = |v: f64| v.is_finite().then_some(v);
    PlannerLimits {
        max_velocity: finite(c.max_velocity),
        max_acceleration: finite(c.max_acceleration),
        max_angular_velocity: finite(c.max_angular_velocity),
        max_angular_acceleration: finite(c.max_angular_acceleration),
    }
}

/// Each of `a`'s and `b`'s limits, the tighter where both set one.
fn tighter(a: PlannerLimits, b: PlannerLimits) -> PlannerLimits {
    let min = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) => Some(x.min(y)),
        (x, y) => x.or(y),
    };
    PlannerLimits {
        max_velocity: min(a.max_velocity, b.max_velocity),
        max_acceleration: min(a.max_acceleration, b.max_acceleration),
        max_angular_velocity: min(a.max_angular_velocity, b.max_angular_velocity),
        max_angular_acceleration: min(a.max_angular_acceleration, b.max_angular_acceleration),
    }
}

/// `options` with a PathPlanner path's own constraints: the global ones, and its constraint
/// zones as runs of points, each with the command line's limits where those are tighter;
/// its start and goal speeds unless the command line gives them.
pub fn path_options(
    path: &PlannerPath,
    mut options: RetimeOptions,
    given: &Given,
) -> RetimeOptions {
    let flags = options.planner;
    options.planner = tighter(flags, limits(&path.global));
    // Runs of points whose constraints are not the global ones: PathPlanner's zones, as
    // the points resolved them.
    let mut zones: Vec<LimitZone> = Vec::new();
    for (i, p) in path.points.iter().enumerate() {
        if p.constraints == path.global {
            continue;
        }
        let here = tighter(flags, limits(&p.constraints));
        match zones.last_mut() {
            Some(z) if z.to + 1 == i && z.limits == here => z.to = i,
            _ => zones.push(LimitZone {
                from: i,
                to: i,
                limits: here,
            }),
        }
    }
    options.zones = zones;
    if !given.start_speed {
        options.start_speed = path.start_speed;
    }
    if !given.end_speed {
        options.end_speed = path.end_speed;
    }
    options
}

/// Which of the path's own settings the command line gave.
#[derive(Debug, Clone, Copy, Default)]
pub struct Given {
    pub start_speed: bool,
    pub end_speed: bool,
}

/// Where the input's marks (waypoints, split starts: increasing indices of input poses)
/// fall in the retimed rows: for each, the row nearest its pose (turning counted at the
/// robot's size `rho`), searched forward from the row of the mark before, so that a path
/// that comes back near itself keeps its order; the ends are the ends.
fn marks_in_rows(input: &[[f64; 3]], marks: &[usize], rows: &[TimedRow], rho: f64) -> Vec<usize> {
    let last_input = input.len() - 1;
    let mut from = 0;
    marks
        .iter()
        .map(|&m| {
            let j = match m.min(last_input) {
                0 => 0,
                m if m == last_input => rows.len() - 1,
                m => {
                    let q = input[m];
                    let apart = |r: &TimedRow| {
                        let p = r.pose.0;
                        (p[0] - q[0]).hypot(p[1] - q[1]) + rho * (p[2] - q[2]).abs()
                    };
                    (from..rows.len())
                        .min_by(|&a, &b| apart(&rows[a]).total_cmp(&apart(&rows[b])))
                        .unwrap_or(from)
                }
            };
            from = j;
            j
        })
        .collect()
}

/// What a retimed Choreo trajectory keeps of its input: its waypoints and split starts as
/// indices of the input's states.
pub struct Marks {
    pub waypoints: Vec<usize>,
    pub splits: Vec<usize>,
}

/// Writes `rows` (retimed from the input poses `input`) as a Choreo trajectory named `name`
/// (Choreo keeps a trajectory's name equal to its file's stem) for `robot`, its waypoints and
/// splits where the input had them; returns a note for the user when the module forces could
/// not be given.
pub fn write_traj(
    out: &mut dyn Write,
    name: &str,
    robot: &Robot,
    input: &[[f64; 3]],
    rows: &[TimedRow],
    marks: &Marks,
) -> Result<Option<String>> {
    let rho = robot.max_distance();
    let waypoints = marks_in_rows(input, &marks.waypoints, rows, rho)
        .into_iter()
        .map(|j| rows[j].t)
        .collect();
    let splits = marks_in_rows(input, &marks.splits, rows, rho);
    let (samples, note) = samples_of(robot, rows);
    let written = choreo::Written {
        name: name.to_string(),
        samples,
        waypoints,
        splits,
        config: choreo::Config::of(robot),
    };
    choreo::write(out, &written)?;
    Ok(note)
}

/// Choreo's samples of `rows`: the model's motion, and each wheel's push as a module force
/// where the wheels map to Choreo's four modules; the note says why not where they do not.
fn samples_of(robot: &Robot, rows: &[TimedRow]) -> (Vec<choreo::Sample>, Option<String>) {
    let map = choreo::ModuleMap::of(robot);
    let dynamics = Dynamics::new(robot, Convention::Corrected, STANDSTILL);
    let samples = rows
        .iter()
        .map(|r| {
            let s = State {
                t: r.t,
                pose: r.pose,
                vel: r.vel,
                acc: r.acc,
            };
            let forces = dynamics
                .as_ref()
                .map_or(([0.0; 4], [0.0; 4]), |d| map.forces(d, &s));
            choreo::Sample::of(&s, forces)
        })
        .collect();
    (samples, map.note().map(|n| n.to_string()))
}

/// Whether `stream` is to be written as a Choreo trajectory (a `.traj` file).
pub fn writes_traj(stream: &Stream) -> bool {
    matches!(stream, Stream::File(p) if Format::of_name(p) == Format::Choreo)
}

/// What `retime` times: the states (with whether their times are a timing), the robot and
/// options they are timed with, and what a Choreo output keeps of the input.
pub struct RetimeJob {
    pub states: Vec<(State, u64)>,
    pub timed: bool,
    pub robot: Robot,
    pub options: RetimeOptions,
    pub marks: Marks,
}

impl RetimeJob {
    /// The job for `input`: a CSV file's states, a Choreo trajectory's, or a PathPlanner
    /// path's points under its own constraints (unless `ignore_path`) with its nominal
    /// voltage as the battery where the robot file gives none.
    pub fn new(
        input: Input,
        robot: Robot,
        mut options: RetimeOptions,
        ignore_path: bool,
        given: &Given,
    ) -> omnidrive::Result<RetimeJob> {
        let (states, timed, marks, robot) = match input {
            Input::Csv(reader) => {
                let states = omnidrive::path::read::states(
                    reader,
                    options.delimiter,
                    &options.columns,
                    options.path,
                )?;
                let marks = Marks::ends(states.len());
                (states, true, marks, robot)
            }
            Input::Planned(Planned::Timed(t)) => {
                let marks = Marks::of_trajectory(&t);
                let (start, end) = end_speeds(&t.states);
                if !given.start_speed {
                    options.start_speed = start;
                }
                if !given.end_speed {
                    options.end_speed = end;
                }
                (t.states, true, marks, robot)
            }
            Input::Planned(Planned::Untimed(path)) => {
                let states = path_states(&path);
                let waypoints = (0..path.waypoints.len())
                    .map(|k| {
                        let at = k as f64 - 1e-9;
                        path.points.partition_point(|p| p.waypoint_pos < at)
                    })
                    .map(|i| i.min(states.len() - 1))
                    .collect();
                let marks = Marks {
                    waypoints,
                    splits: vec![0],
                };
                let robot = if ignore_path {
                    robot
                } else {
                    options = path_options(&path, options, given);
                    robot.with_default_battery(path.global.nominal_voltage)
                };
                (states, false, marks, robot)
            }
        };
        Ok(RetimeJob {
            states,
            timed,
            robot,
            options,
            marks,
        })
    }

    /// Where the speeds at the ends are the input's own (a PathPlanner path's, a Choreo
    /// trajectory's) and not at rest, a note saying so, for an error of the retiming.
    pub fn own_speeds(&self, given: &Given) -> Option<String> {
        let (start, end) = (self.options.start_speed, self.options.end_speed);
        let own = (!given.start_speed && start > 0.0) || (!given.end_speed && end > 0.0);
        own.then(|| {
            format!(
                "timed from {} m/s to {} m/s, the input's own speeds at its ends \
                 (--start-speed and --end-speed set others)",
                crate::report::number(start),
                crate::report::number(end)
            )
        })
    }

    /// The input's poses, in order.
    pub fn poses(&self) -> Vec<[f64; 3]> {
        self.states.iter().map(|(s, _)| s.pose.0).collect()
    }
}

/// The reference point's speeds at the ends of a trajectory's states: a split of a Choreo
/// trajectory (or a whole one) that starts or ends moving is retimed to join its neighbours.
pub fn end_speeds(states: &[(State, u64)]) -> (f64, f64) {
    let speed = |s: &State| s.vel[0].hypot(s.vel[1]);
    match (states.first(), states.last()) {
        (Some(a), Some(b)) => (speed(&a.0), speed(&b.0)),
        _ => (0.0, 0.0),
    }
}

impl Marks {
    /// A trajectory's own ends as its only waypoints.
    fn ends(states: usize) -> Marks {
        Marks {
            waypoints: vec![0, states.saturating_sub(1)],
            splits: vec![0],
        }
    }

    /// A Choreo trajectory's waypoints (those within the split read) and split starts, as
    /// indices of its states.
    fn of_trajectory(t: &planner::Timed) -> Marks {
        let times: Vec<f64> = t.states.iter().map(|(s, _)| s.t).collect();
        let (first, last) = (times[0], times[times.len() - 1]);
        let waypoints = t
            .trajectory
            .waypoints
            .iter()
            .filter(|&&w| w >= first - 1e-9 && w <= last + 1e-9)
            .map(|&w| {
                times
                    .partition_point(|&s| s < w - 1e-9)
                    .min(times.len() - 1)
            })
            .collect();
        let splits = match t.split {
            Some(_) => vec![0],
            None => t.trajectory.splits.clone(),
        };
        Marks { waypoints, splits }
    }
}

/// `states` converted for `robot` as `plot` draws them: the state, and the motors' and the
/// loads' columns where the robot has them.
pub fn convert_for_plot(robot: &Robot, states: &[(State, u64)]) -> omnidrive::Result<Vec<u8>> {
    let has_motors = robot.wheels().iter().all(|w| w.motor.is_some());
    let options = omnidrive::Options {
        emit: omnidrive::convert::Emit {
            state: true,
            electrical: has_motors && robot.body().is_some(),
            loads: robot.body().is_some(),
        },
        ..omnidrive::Options::default()
    };
    let mut csv = Vec::new();
    omnidrive::Converter::new(robot, options)?.run_states(states, &mut csv)?;
    Ok(csv)
}

/// A conversion's error at a state of a planner's trajectory: a row's problem is told at the
/// sample it comes from (`trajectory.samples[150]`), not at a line the file does not have.
pub fn at_sample(e: omnidrive::Error) -> anyhow::Error {
    match e {
        omnidrive::Error::Row { line, problem } => {
            crate::exit::BadInput(format!("trajectory.samples[{line}]: {problem}")).into()
        }
        e => e.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use omnidrive::error::{RowProblem, Suspect};

    /// A row's problem in a planner's states names the sample, every other error passes as
    /// it is.
    #[test]
    fn a_rows_problem_is_told_at_its_sample() {
        let row = omnidrive::Error::Row {
            line: 150,
            problem: RowProblem::NotFinite {
                column: "torque_fl".into(),
                value: f64::NAN,
                suspect: Suspect::Extremes,
            },
        };
        let shown = at_sample(row).to_string();
        assert!(shown.starts_with("trajectory.samples[150]: "), "{shown}");
        assert!(shown.contains("torque_fl"), "{shown}");
        let other = omnidrive::Error::Empty;
        assert_eq!(
            at_sample(other).to_string(),
            omnidrive::Error::Empty.to_string()
        );
    }
}
