//! A planner's file read into what the commands take: a Choreo trajectory's states (as given,
//! or differentiated from its poses), a PathPlanner path's poses and constraints.

use super::{Format, ReadOptions, choreo, pathplanner};
use crate::error::{Error, JsonAt, PlannerFile, PlannerProblem, Result};
use crate::path::{Form, HeadingUnit, PathOptions, Sample, State, StateBuilder};

/// A planner's file, read.
#[derive(Debug, Clone)]
pub enum Planned {
    /// A timed trajectory (Choreo's): states for convert, check and retime.
    Timed(Timed),
    /// A path without timing (PathPlanner's): its poses and constraints, for retime.
    Untimed(pathplanner::Path),
}

/// A timed trajectory, read.
#[derive(Debug, Clone)]
pub struct Timed {
    /// Every sample's state (of the split read, if one was), with its 0-based index in the
    /// file's samples.
    pub states: Vec<(State, u64)>,
    /// The trajectory as the file gives it (waypoints, splits, every sample).
    pub trajectory: choreo::Trajectory,
    /// The split read, if one was.
    pub split: Option<usize>,
}

impl Planned {
    /// The timed trajectory; a path without timing is an error that says so.
    pub fn timed(self) -> Result<Timed> {
        match self {
            Planned::Timed(t) => Ok(t),
            Planned::Untimed(_) => Err(Error::planner(
                PlannerFile::PathPlanner,
                JsonAt::default(),
                PlannerProblem::Untimed,
            )),
        }
    }
}

/// Reads a planner's file of `format` (not [`Format::Csv`]) from `bytes`: a Choreo
/// trajectory's states as given, or with `options.differentiate` differentiated from its
/// poses by `path.stencil`; a PathPlanner path as it is.
pub fn read(
    bytes: &[u8],
    format: Format,
    options: ReadOptions,
    path: PathOptions,
) -> Result<Planned> {
    match format {
        Format::Choreo => {
            let trajectory = choreo::read(bytes)?;
            let states = if options.differentiate {
                let first = trajectory.first_index(options.split);
                differentiated(&trajectory.poses(options.split)?, first, path)?
            } else {
                trajectory.states(options.split)?
            };
            Ok(Planned::Timed(Timed {
                states,
                trajectory,
                split: options.split,
            }))
        }
        Format::PathPlanner => Ok(Planned::Untimed(pathplanner::read(bytes)?)),
        Format::Csv | Format::Wpilog | Format::Bag => Err(Error::planner(
            PlannerFile::Choreo,
            JsonAt::default(),
            PlannerProblem::NotAPlannersFile,
        )),
    }
}

/// The states of `poses` (t and a continuous pose, radians) by `path.stencil`, each with
/// its 0-based index in the file's samples (the first is `first`).
fn differentiated(
    poses: &[(f64, [f64; 3])],
    first: u64,
    path: PathOptions,
) -> Result<Vec<(State, u64)>> {
    let options = PathOptions {
        heading_unit: HeadingUnit::Radians,
        ..path
    };
    let mut builder = StateBuilder::new(Form::Pose, options);
    let mut states = Vec::with_capacity(poses.len());
    for (i, &(t, values)) in poses.iter().enumerate() {
        states.extend_from_slice(builder.push(Sample { t, values }, first + i as u64)?);
    }
    states.extend_from_slice(builder.finish()?);
    Ok(states)
}
