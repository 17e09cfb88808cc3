//! The planners' files on the command line: opening a trajectory in any format, a
//! PathPlanner path's constraints as retime's options, and a retimed path written as a
//! Choreo trajectory.

use std::io::{Read, Write};

use anyhow::{Context, Result};
use omnidrive::Robot;
use omnidrive::path::{PathOptions, State};
use omnidrive::planner::pathplanner::{Constraints, Path as PlannerPath};
use omnidrive::planner::{self, Format, Planned, choreo};
use omnidrive::retime::{LimitZone, PlannerLimits, RetimeOptions, TimedRow};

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
    let planned = planner::read(&bytes, source.format, source.planner, path).with_context(|| name)?;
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

/// The planner limits of a PathPlanner path's constraints (none where `unlimited`).
fn limits(c: &Constraints) -> PlannerLimits {
    if c.unlimited {
        return PlannerLimits::default();
    }
    PlannerLimits {
        max_velocity: Some(c.max_velocity),
        max_acceleration: Some(c.max_acceleration),
        max_angular_velocity: Some(c.max_angular_velocity),
        max_angular_acceleration: Some(c.max_angular_acceleration),
    }
}

/// `options` with a PathPlanner path's own constraints: the global ones where the command
/// line gives none, its constraint zones as runs of points, its start and goal speeds unless
/// the command line gives them.
pub fn path_options(path: &PlannerPath, mut options: RetimeOptions, given: &Given) -> RetimeOptions {
    let global = limits(&path.global);
    let flags = options.planner;
    options.planner = PlannerLimits {
        max_velocity: flags.max_velocity.or(global.max_velocity),
        max_acceleration: flags.max_acceleration.or(global.max_acceleration),
        max_angular_velocity: flags.max_angular_velocity.or(global.max_angular_velocity),
        max_angular_acceleration: flags
            .max_angular_acceleration
            .or(global.max_angular_acceleration),
    };
    // Runs of points whose constraints are not the global ones: PathPlanner's zones, as
    // the points resolved them.
    let mut zones: Vec<LimitZone> = Vec::new();
    for (i, p) in path.points.iter().enumerate() {
        if p.constraints == path.global {
            continue;
        }
        let here = limits(&p.constraints);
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

/// The cumulative length of a sequence of poses, turning counted at the robot's size
/// `rho` (so a spin in place has a length): how a waypoint of the input is found again in
/// the retimed rows.
fn lengths(poses: impl Iterator<Item = [f64; 3]>, rho: f64) -> Vec<f64> {
    let mut d = 0.0;
    let mut last: Option<[f64; 3]> = None;
    poses
        .map(|p| {
            if let Some(q) = last {
                d += (p[0] - q[0]).hypot(p[1] - q[1]) + rho * (p[2] - q[2]).abs();
            }
            last = Some(p);
            d
        })
        .collect()
}

/// Where the input's marks (waypoints, split starts: indices of input states) fall in the
/// retimed rows: the row index at the same length along the path.
fn marks_in_rows(input: &[[f64; 3]], marks: &[usize], rows: &[TimedRow], rho: f64) -> Vec<usize> {
    let a = lengths(input.iter().copied(), rho);
    let b = lengths(rows.iter().map(|r| r.pose.0), rho);
    marks
        .iter()
        .map(|&m| {
            let target = a[m.min(a.len() - 1)];
            let j = b.partition_point(|&d| d < target - 1e-9 * (1.0 + target));
            j.min(rows.len() - 1)
        })
        .collect()
}

/// What a retimed Choreo trajectory keeps of its input: its name, and its waypoints and
/// split starts as indices of the input's states.
pub struct Marks {
    pub name: String,
    pub waypoints: Vec<usize>,
    pub splits: Vec<usize>,
}

/// Writes `rows` (retimed from the input poses `input`) as a Choreo trajectory for `robot`,
/// its waypoints and splits where the input had them; returns a note for the user when the
/// module forces could not be given.
pub fn write_traj(
    out: &mut dyn Write,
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
    let (samples, note) = choreo::samples_of(robot, rows);
    let written = choreo::Written {
        name: marks.name.clone(),
        samples,
        waypoints,
        splits,
        config: choreo::Config::of(robot),
    };
    choreo::write(out, &written)?;
    Ok(note)
}

/// Whether `stream` is to be written as a Choreo trajectory (a `.traj` file).
pub fn writes_traj(stream: &Stream) -> bool {
    matches!(stream, Stream::File(p) if Format::of_name(p) == Format::Choreo)
}
