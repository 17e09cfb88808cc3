//! PathPlanner paths (`.path`, version 2025): the geometry, the heading and the constraints,
//! computed the way PathPlannerLib computes them, so that a path read here has the points a
//! robot running PathPlannerLib would follow.
//!
//! What is read, and how (the reference is PathPlannerLib 2026.1: its Java and C++, which
//! robots run, and its Python port robotpy-pathplannerlib 2026.1.2, whose numbers are the test
//! fixtures under `tests/data/pathplanner/`, made by `scripts/pathplanner_fixture.py`):
//! - **Geometry**: each pair of neighbouring waypoints is a cubic Bézier (anchor, nextControl,
//!   the next waypoint's prevControl, its anchor). The points are PathPlannerLib's
//!   `getAllPathPoints()`: the same waypoint-relative steps (0.05, corrected towards a 0.2 m
//!   spacing), the points it inserts at rotation targets and on tight curves, the same count,
//!   the same arithmetic (module `sample`). Where the Python port differs from Java and C++ (a long
//!   last step, points added on tight curves) the reader follows Java and C++; the Python
//!   port's path can stop short of its last waypoint (by 0.59 m on the `long_line` fixture).
//!   As in PathPlannerLib, the last point is the last anchor or within 1 cm of it (an end point
//!   that close to the one before is dropped), and its `waypoint_pos` can pass the last
//!   waypoint's index by a fraction of a step (the curve is clamped there).
//! - **A control point on its anchor** is no error: the points are positions on the curve and
//!   no derivative is taken, so the curve's direction there is its limit (towards the
//!   segment's next distinct control point), as in PathPlannerLib.
//! - **Heading**: the robot's rotation. PathPlannerLib blends, by distance along the path and
//!   with a cosine, from one rotation target to the next, the shorter way round; the first
//!   target is `idealStartingState.rotation` at the first point, the last
//!   `goalEndState.rotation` at the last; every point inside a point-towards zone is a target
//!   (the direction to the zone's field point plus its `rotationOffset`). Here the result is
//!   unwrapped so that it is continuous (module `heading`). Where PathPlannerLib divides zero by
//!   zero (a rotation target within 0.001 of the start) the point takes the target's rotation.
//! - **Constraints**: at each point the first constraint zone (in file order) whose
//!   waypoint-relative span holds the point, else the global ones; `unlimited` global
//!   constraints are infinite (a zone's `unlimited` flag is kept but its numbers are used, as
//!   PathPlannerLib does). Angular limits are read in degrees and given in radians.
//! - **Ignored**: `eventMarkers` (commands, no geometry), `folder`, `isLocked`, `linkedName`,
//!   `useDefaultConstraints` (PathPlannerLib reads `globalConstraints` whatever it says) and
//!   `reversed` (it turns only a differential drive's pose; a holonomic robot's heading is the
//!   one above). PathPlannerLib's alliance flipping and mirroring make new paths from a read
//!   one and are not applied.
//!
//! Refused, each with its place in the file: another version than 2025.x, fewer than two
//! waypoints, a null control point a segment needs, a coordinate beyond [`MAX_COORDINATE`], a
//! limit or voltage not positive (limits may be anything finite when `unlimited`), a negative
//! speed, a rotation target or zone off the path or ending before it starts.

mod curve;
mod heading;
mod sample;
mod spec;
#[cfg(test)]
mod tests;

use crate::error::{Error, JsonAt, PathPlannerProblem, PlannerFile, PlannerProblem, Result};

use curve::Curve;
use sample::Dialect;
use spec::{PathFile, Versioned};

/// The major version read (PathPlannerLib takes any `2025.x`).
const VERSION_MAJOR: &str = "2025";

/// The farthest a waypoint's anchor or control point may lie from the origin, m: 10 km, far
/// beyond any field, near enough that the sampler's steps (0.2 m over a segment's length in
/// waypoint units) stay far above a double's resolution and a path has at most some 10⁵
/// points per segment.
pub const MAX_COORDINATE: f64 = 1.0e4;

/// A PathPlanner path as a robot following it sees it: points along the curve with the heading
/// and the constraints at each, and the speeds at its ends.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct Path {
    /// PathPlannerLib's points, from the first anchor to the last (at least two).
    pub points: Vec<PathPoint>,
    /// `globalConstraints` (infinite when `unlimited`).
    pub global: Constraints,
    /// `constraintZones`, in file order (the first that holds a point applies there).
    pub zones: Vec<ConstraintZone>,
    /// idealStartingState.velocity, m/s.
    pub start_speed: f64,
    /// goalEndState.velocity, m/s.
    pub end_speed: f64,
    /// The waypoints' anchors, m (`waypoint_pos` k is anchor k).
    pub waypoints: Vec<[f64; 2]>,
}

/// One point of a path.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub struct PathPoint {
    /// Field position, m.
    pub x: f64,
    /// Field position, m.
    pub y: f64,
    /// The robot's rotation, rad, continuous (unwrapped) along the path; it starts at
    /// `idealStartingState.rotation` as the file gives it (270° is 4.71 rad, not −1.57).
    pub heading: f64,
    /// Distance along the path from the start, m: the summed distances between the points.
    pub distance: f64,
    /// Position in waypoint units (0 at the first waypoint, 1 at the second…; the segment a
    /// point is on is its floor). The last point's may pass the last waypoint's index by a
    /// fraction of a step, as in PathPlannerLib.
    pub waypoint_pos: f64,
    /// The constraints in force here (a zone's, or the global ones).
    pub constraints: Constraints,
}

/// Kinematic limits, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraints {
    /// Speed of the robot's centre, m/s.
    pub max_velocity: f64,
    /// Acceleration of the robot's centre, m/s².
    pub max_acceleration: f64,
    /// rad/s (the file's deg/s converted).
    pub max_angular_velocity: f64,
    /// rad/s² (the file's deg/s² converted).
    pub max_angular_acceleration: f64,
    /// The battery voltage PathPlannerLib assumes, V.
    pub nominal_voltage: f64,
    /// The file's `unlimited`: the limits are not to be applied.
    pub unlimited: bool,
}

/// Constraints that hold between two waypoint-relative positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstraintZone {
    /// Where the zone starts, in waypoint units.
    pub from: f64,
    /// Where it ends, in waypoint units (inclusive).
    pub to: f64,
    /// The zone's constraints.
    pub constraints: Constraints,
}

/// Reads a `.path` file's bytes: checks the version and every number, then samples the curve
/// and its heading as PathPlannerLib does.
pub fn read(bytes: &[u8]) -> Result<Path> {
    read_as(bytes, Dialect::Upstream)
}

/// [`read`], sampling as `dialect`'s PathPlannerLib does.
fn read_as(bytes: &[u8], dialect: Dialect) -> Result<Path> {
    let Versioned { version } = crate::planner::parse(bytes, PlannerFile::PathPlanner)?;
    check_version(&version)?;
    let file: PathFile = crate::planner::parse(bytes, PlannerFile::PathPlanner)?;
    let curve = Curve::try_from_file(&file)?;
    let points = sample::points(&curve, dialect);
    let headings = heading::headings(&points, curve.start_rotation);
    let points = points
        .iter()
        .zip(headings)
        .map(|(p, heading)| PathPoint {
            x: p.position[0],
            y: p.position[1],
            heading,
            distance: p.distance,
            waypoint_pos: p.waypoint_pos,
            constraints: p.constraints,
        })
        .collect();
    Ok(Path {
        points,
        global: curve.global,
        zones: curve.zones.clone(),
        start_speed: curve.start_speed,
        end_speed: curve.end_speed,
        waypoints: curve.segments_anchors(),
    })
}

/// Refuses a version other than 2025.x (a string, as PathPlanner writes it; older files wrote
/// a number).
fn check_version(version: &serde_json::Value) -> Result<()> {
    let found = match version {
        serde_json::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    if found.split('.').next() == Some(VERSION_MAJOR) {
        Ok(())
    } else {
        Err(Error::planner(
            PlannerFile::PathPlanner,
            JsonAt::path("version"),
            PlannerProblem::Version {
                found,
                expected: "2025.x",
            },
        ))
    }
}

/// The error `problem` at `path` in the file.
fn bad(path: impl Into<String>, problem: PathPlannerProblem) -> Error {
    Error::planner(
        PlannerFile::PathPlanner,
        JsonAt::path(path),
        PlannerProblem::PathPlanner(problem),
    )
}
