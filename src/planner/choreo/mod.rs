//! Choreo trajectories (`.traj`, schema version 3): read ([`read`]) into the crate's states,
//! and written ([`write()`]) from a retimed path for ChoreoLib and PathPlannerLib to follow.
//!
//! A v3 file is `{name, version: 3, snapshot, params, trajectory: {config, sampleType,
//! waypoints, samples, splits}, events}` (Choreo's `src-core/src/spec/trajectory.rs`). Only
//! `name`, `version` and `trajectory`'s `sampleType`, `waypoints`, `samples` and `splits` are
//! read; the `config` block is Choreo's own swerve model, not the robot, and is ignored with
//! every other field Choreo may add. Samples are in the field frame, SI, rounded by Choreo to
//! 1e-5.

mod modules;
mod write;

pub use modules::{ModuleMap, NoForces};
pub use write::{Bumper, Config, Module, Written, write};

use serde::Deserialize;

use crate::error::{ChoreoProblem, Error, JsonAt, PlannerFile, PlannerProblem, Result};
use crate::frame::{Pose, WorldAccel, WorldTwist};
use crate::path::State;
use crate::path::integrate::Unwrapper;
use crate::planner::pathplanner::MAX_COORDINATE;

/// The schema version read and written.
pub const VERSION: u32 = 3;

/// A Choreo swerve trajectory as read.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Trajectory {
    /// The trajectory's name (Choreo keeps it equal to the file's stem).
    pub name: String,
    /// The samples, in time order, heading unwrapped into a continuous angle.
    pub samples: Vec<Sample>,
    /// Times of the waypoints, s.
    pub waypoints: Vec<f64>,
    /// Index of the first sample of each split (segment), increasing, starting at 0; `[0]`
    /// when the file has none.
    pub splits: Vec<usize>,
}

/// One swerve sample: field frame, SI.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Position x, m.
    pub x: f64,
    /// Position y, m.
    pub y: f64,
    /// Heading, rad (unwrapped once read).
    pub heading: f64,
    /// Velocity x, m/s.
    pub vx: f64,
    /// Velocity y, m/s.
    pub vy: f64,
    /// Angular velocity, rad/s.
    pub omega: f64,
    /// Acceleration x, m/s².
    pub ax: f64,
    /// Acceleration y, m/s².
    pub ay: f64,
    /// Angular acceleration, rad/s².
    pub alpha: f64,
    /// Module forces x, N, field frame, in Choreo's order FL, FR, BL, BR (4 when written).
    #[serde(default)]
    pub fx: Vec<f64>,
    /// Module forces y, N, field frame, same order.
    #[serde(default)]
    pub fy: Vec<f64>,
}

impl Sample {
    /// The sample of the world-frame state `s` with module forces (fx, fy) in Choreo's order
    /// FL, FR, BL, BR (e.g. [`ModuleMap::forces`]).
    pub fn of(s: &State, (fx, fy): ([f64; 4], [f64; 4])) -> Sample {
        let ([x, y, heading], [vx, vy, omega], [ax, ay, alpha]) = (s.pose.0, s.vel.0, s.acc.0);
        Sample {
            t: s.t,
            x,
            y,
            heading,
            vx,
            vy,
            omega,
            ax,
            ay,
            alpha,
            fx: fx.to_vec(),
            fy: fy.to_vec(),
        }
    }
}

/// Reads a Choreo v3 swerve trajectory from the whole file `bytes`.
///
/// Refused: invalid JSON (line and column), a missing or mistyped field (its JSON path), a
/// version other than 3, a `sampleType` other than `Swerve`, fewer than 2 samples, a time not
/// after the one before, splits that are not increasing sample indices with at least two
/// samples in each segment.
pub fn read(bytes: &[u8]) -> Result<Trajectory> {
    // The version and sample type first: another version's or a differential file's
    // samples would otherwise be refused for a field they never had.
    // serde reads a struct from an array too: a document that is no object is refused first.
    if bytes
        .iter()
        .find(|b| !b.is_ascii_whitespace())
        .is_some_and(|&b| b != b'{')
    {
        return Err(problem(
            "",
            PlannerProblem::Shape("a Choreo trajectory is a JSON object".into()),
        ));
    }
    let head: Head = crate::planner::parse(bytes, PlannerFile::Choreo)?;
    if head.version != VERSION {
        return Err(problem(
            "version",
            PlannerProblem::Version {
                found: head.version.to_string(),
                expected: "3",
            },
        ));
    }
    let kind = match head.trajectory.sample_type {
        Some(serde_json::Value::String(kind)) if kind == "Swerve" => None,
        Some(serde_json::Value::String(kind)) => Some(kind),
        Some(other) => Some(other.to_string()),
        None => Some("missing".into()),
    };
    if let Some(found) = kind {
        return Err(choreo(
            "trajectory.sampleType",
            ChoreoProblem::SampleType { found },
        ));
    }
    let doc: Document = crate::planner::parse(bytes, PlannerFile::Choreo)?;
    let mut samples = doc.trajectory.samples;
    check_samples(&samples)?;
    check_waypoints(&doc.trajectory.waypoints, &samples)?;
    let splits = check_splits(doc.trajectory.splits, samples.len())?;
    let mut unwrap = Unwrapper::default();
    for s in &mut samples {
        s.heading = unwrap.next(s.heading);
    }
    Ok(Trajectory {
        name: doc.name,
        samples,
        waypoints: doc.trajectory.waypoints,
        splits,
    })
}

impl Trajectory {
    /// The samples of `split`: all of them for `None`; for `Some(k)` the 0-based segment k,
    /// from its first sample to the next segment's first inclusive (ChoreoLib's `getSplit`:
    /// the split waypoint ends one segment and starts the next). Times stay as in the file.
    pub fn segment(&self, split: Option<usize>) -> Result<&[Sample]> {
        let Some(k) = split else {
            return Ok(&self.samples);
        };
        let Some(&start) = self.splits.get(k) else {
            return Err(choreo(
                "trajectory.splits",
                ChoreoProblem::NoSplit {
                    split: k,
                    count: self.splits.len(),
                },
            ));
        };
        let end = self
            .splits
            .get(k + 1)
            .map_or(self.samples.len(), |&next| next + 1);
        Ok(&self.samples[start..end])
    }

    /// World-frame states as given (pose = x, y, heading unwrapped; vel = vx, vy, omega;
    /// acc = ax, ay, alpha), each with its 0-based sample index in the whole trajectory.
    pub fn states(&self, split: Option<usize>) -> Result<Vec<(State, u64)>> {
        let first = self.first_index(split);
        Ok(self
            .segment(split)?
            .iter()
            .zip(first..)
            .map(|(s, i)| {
                let state = State {
                    t: s.t,
                    pose: Pose([s.x, s.y, s.heading]),
                    vel: WorldTwist([s.vx, s.vy, s.omega]),
                    acc: WorldAccel([s.ax, s.ay, s.alpha]),
                };
                (state, i)
            })
            .collect())
    }

    /// Only the poses (t, [x, y, heading unwrapped]), for differentiating them instead.
    pub fn poses(&self, split: Option<usize>) -> Result<Vec<(f64, [f64; 3])>> {
        Ok(self
            .segment(split)?
            .iter()
            .map(|s| (s.t, [s.x, s.y, s.heading]))
            .collect())
    }

    /// The index of `split`'s first sample (0 for the whole trajectory or no such split).
    pub(crate) fn first_index(&self, split: Option<usize>) -> u64 {
        split
            .and_then(|k| self.splits.get(k))
            .map_or(0, |&i| i as u64)
    }
}

/// What is read before the rest: the version and the sample type.
#[derive(Deserialize)]
struct Head {
    version: serde_json::Value,
    trajectory: HeadTrajectory,
}

#[derive(Deserialize)]
struct HeadTrajectory {
    /// `None` when missing (a JSON `null` is `Some(Null)`).
    #[serde(rename = "sampleType", default, deserialize_with = "present")]
    sample_type: Option<serde_json::Value>,
}

/// A field's value, `null` included, as present (`#[serde(default)]` makes a missing one
/// `None`).
fn present<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<serde_json::Value>, D::Error> {
    serde_json::Value::deserialize(d).map(Some)
}

/// The fields read of a v3 document; serde skips the others.
#[derive(Deserialize)]
struct Document {
    name: String,
    trajectory: DocTrajectory,
}

#[derive(Deserialize)]
struct DocTrajectory {
    waypoints: Vec<f64>,
    samples: Vec<Sample>,
    #[serde(default)]
    splits: Vec<usize>,
}

/// At least two samples, each later than the one before, every value within [`MOST`].
fn check_samples(samples: &[Sample]) -> Result<()> {
    if samples.len() < 2 {
        return Err(choreo(
            "trajectory.samples",
            ChoreoProblem::TooFewSamples {
                found: samples.len(),
            },
        ));
    }
    check_ranges(samples)?;
    for (i, pair) in samples.windows(2).enumerate() {
        if pair[1].t <= pair[0].t {
            return Err(choreo(
                format!("trajectory.samples[{}].t", i + 1),
                ChoreoProblem::TimeNotIncreasing {
                    t: pair[1].t,
                    previous: pair[0].t,
                },
            ));
        }
    }
    Ok(())
}

/// The largest magnitude read of a sample's other values (s, rad, m/s, rad/s, m/s², rad/s²,
/// N; its position has PathPlanner's [`MAX_COORDINATE`]): far beyond any robot on a field,
/// near enough that no product of them overflows.
pub const MAX_VALUE: f64 = 1e6;

/// Every value of every sample within its bound (the value's name is spelled out only for
/// the error: a file may hold millions of samples).
fn check_ranges(samples: &[Sample]) -> Result<()> {
    const NAMES: [&str; 10] = [
        "x", "y", "t", "heading", "vx", "vy", "omega", "ax", "ay", "alpha",
    ];
    for (i, s) in samples.iter().enumerate() {
        let values = [
            s.x, s.y, s.t, s.heading, s.vx, s.vy, s.omega, s.ax, s.ay, s.alpha,
        ];
        let named = values.iter().enumerate().map(|(k, &v)| {
            let most = if k < 2 { MAX_COORDINATE } else { MAX_VALUE };
            (v, most, NAMES[k], None)
        });
        let forces = [("fx", &s.fx), ("fy", &s.fy)]
            .into_iter()
            .flat_map(|(name, f)| {
                f.iter()
                    .enumerate()
                    .map(move |(k, &v)| (v, MAX_VALUE, name, Some(k)))
            });
        if let Some((value, most, name, k)) =
            named.chain(forces).find(|&(v, most, ..)| v.abs() > most)
        {
            let index = k.map_or(String::new(), |k| format!("[{k}]"));
            return Err(choreo(
                format!("trajectory.samples[{i}].{name}{index}"),
                ChoreoProblem::OutOfRange { value, most },
            ));
        }
    }
    Ok(())
}

/// The waypoints' times in order, within the samples' (to Choreo's rounding, 1e-5 s).
fn check_waypoints(waypoints: &[f64], samples: &[Sample]) -> Result<()> {
    let span = (samples[0].t, samples[samples.len() - 1].t);
    let mut previous = f64::NEG_INFINITY;
    for (i, &t) in waypoints.iter().enumerate() {
        if t < previous || t < span.0 - 1e-5 || t > span.1 + 1e-5 {
            return Err(choreo(
                format!("trajectory.waypoints[{i}]"),
                ChoreoProblem::BadWaypoint { t, span },
            ));
        }
        previous = t;
    }
    Ok(())
}

/// The splits with 0 first (ChoreoLib adds it when missing), increasing, each segment
/// holding at least two samples of `count`.
fn check_splits(mut splits: Vec<usize>, count: usize) -> Result<Vec<usize>> {
    let added = splits.first() != Some(&0);
    if added {
        splits.insert(0, 0);
    }
    for (k, pair) in splits.windows(2).enumerate() {
        let (start, next) = (pair[0], pair[1]);
        if next <= start || next + 1 >= count {
            return Err(choreo(
                format!("trajectory.splits[{}]", k + 1 - usize::from(added)),
                ChoreoProblem::BadSplit {
                    index: next,
                    samples: count,
                },
            ));
        }
    }
    Ok(splits)
}

/// A problem at the JSON path `at` of a Choreo file.
fn problem(at: impl Into<String>, problem: PlannerProblem) -> Error {
    Error::planner(PlannerFile::Choreo, JsonAt::path(at), problem)
}

/// A Choreo-particular problem at the JSON path `at`.
fn choreo(at: impl Into<String>, p: ChoreoProblem) -> Error {
    problem(at, PlannerProblem::Choreo(p))
}

#[cfg(test)]
mod tests;
