//! PathPlanner paths (`.path`, version 2025): the geometry, the heading and the constraints,
//! computed the way PathPlannerLib computes them, so that a path read here has the points a
//! robot running PathPlannerLib would follow.
//!
//! What is read, and how (the reference is PathPlannerLib 2026.1, `path.py` and
//! `trajectory.py`; the test fixtures under `tests/data/pathplanner/` are its numbers):
//! - **Geometry**: each pair of neighbouring waypoints is a cubic Bézier (anchor, nextControl,
//!   the next waypoint's prevControl, its anchor). The points are PathPlannerLib's
//!   `getAllPathPoints()`: the same waypoint-relative steps (0.05, corrected towards a 0.2 m
//!   spacing), the points it inserts at rotation targets and on tight curves, the same count
//!   ([`sample`]).
//! - **Heading**: the robot's rotation. PathPlannerLib blends, by distance along the path and
//!   with a cosine, from one rotation target to the next, the shorter way round; the first
//!   target is `idealStartingState.rotation` at the first point, the last
//!   `goalEndState.rotation` at the last; every point inside a point-towards zone is a target
//!   (the direction to the zone's field point plus its `rotationOffset`). Here the result is
//!   unwrapped so that it is continuous ([`heading`]).
//! - **Constraints**: at each point the first constraint zone (in file order) whose
//!   waypoint-relative span holds the point, else the global ones; `unlimited` global
//!   constraints are infinite (a zone's `unlimited` flag is kept but its numbers are used, as
//!   PathPlannerLib does).
//! - **Ignored**: `eventMarkers` (commands, no geometry), `folder`, `isLocked`, `linkedName`,
//!   `useDefaultConstraints` (PathPlannerLib reads `globalConstraints` whatever it says) and
//!   `reversed` (it turns only a differential drive's pose; a holonomic robot's heading is the
//!   one above). PathPlannerLib's alliance flipping and mirroring make new paths from a read
//!   one and are not applied.

mod heading;
mod sample;
mod spec;
#[cfg(test)]
mod tests;

use crate::error::{Error, JsonAt, PathPlannerProblem, PlannerFile, PlannerProblem, Result};

use sample::Dialect;
use spec::{ConstraintsSpec, PathFile, PointSpec, Versioned};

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
    /// The robot's rotation, rad, continuous (unwrapped) along the path.
    pub heading: f64,
    /// Distance along the path from the start, m: the summed distances between the points.
    pub distance: f64,
    /// Position in waypoint units (0 at the first waypoint, 1 at the second…).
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

/// A rotation target at a waypoint-relative position, rad.
#[derive(Debug, Clone, Copy)]
struct Target {
    pos: f64,
    rotation: f64,
}

/// A point-towards zone: face `field` plus `offset` (rad) from `from` to `to`.
#[derive(Debug, Clone, Copy)]
struct PointTowards {
    field: [f64; 2],
    offset: f64,
    from: f64,
    to: f64,
}

/// The validated file: what the sampler and the heading need, SI and radians.
#[derive(Debug, Clone)]
struct Curve {
    /// Per segment k: anchor k, its nextControl, anchor k+1's prevControl, anchor k+1.
    segments: Vec<[[f64; 2]; 4]>,
    /// Sorted by position (a stable sort, as PathPlannerLib's).
    targets: Vec<Target>,
    towards: Vec<PointTowards>,
    global: Constraints,
    zones: Vec<ConstraintZone>,
    start_rotation: f64,
    end_rotation: f64,
    start_speed: f64,
    end_speed: f64,
}

impl Curve {
    /// Validates `file` (every number finite, at least two waypoints, the control points each
    /// segment needs, positive constraints, positions on the path) into a curve.
    fn try_from_file(file: &PathFile) -> Result<Curve> {
        let n = file.waypoints.len();
        if n < 2 {
            return Err(bad(
                "waypoints",
                PathPlannerProblem::TooFewWaypoints { found: n },
            ));
        }
        let last = n - 1;
        let mut segments = Vec::with_capacity(last);
        for k in 0..last {
            let (a, b) = (&file.waypoints[k], &file.waypoints[k + 1]);
            segments.push([
                waypoint_point(&a.anchor, &format!("waypoints[{k}].anchor"))?,
                control(a.next_control, &format!("waypoints[{k}].nextControl"))?,
                control(b.prev_control, &format!("waypoints[{}].prevControl", k + 1))?,
                waypoint_point(&b.anchor, &format!("waypoints[{}].anchor", k + 1))?,
            ]);
        }
        let mut targets = Vec::with_capacity(file.rotation_targets.len());
        for (i, t) in file.rotation_targets.iter().enumerate() {
            let at = format!("rotationTargets[{i}]");
            targets.push(Target {
                pos: on_path(
                    t.waypoint_relative_pos,
                    last,
                    &format!("{at}.waypointRelativePos"),
                )?,
                rotation: finite(t.rotation_degrees, &format!("{at}.rotationDegrees"))?
                    .to_radians(),
            });
        }
        targets.sort_by(|a, b| a.pos.total_cmp(&b.pos));
        let mut towards = Vec::with_capacity(file.point_towards_zones.len());
        for (i, z) in file.point_towards_zones.iter().enumerate() {
            let at = format!("pointTowardsZones[{i}]");
            let (from, to) = span(
                z.min_waypoint_relative_pos,
                z.max_waypoint_relative_pos,
                last,
                &at,
            )?;
            towards.push(PointTowards {
                field: point(&z.field_position, &format!("{at}.fieldPosition"))?,
                offset: finite(z.rotation_offset, &format!("{at}.rotationOffset"))?.to_radians(),
                from,
                to,
            });
        }
        let mut global = constraints(&file.global_constraints, "globalConstraints")?;
        if global.unlimited {
            // PathPlannerLib's PathConstraints.unlimitedConstraints(nominalVoltage).
            global = Constraints {
                max_velocity: f64::INFINITY,
                max_acceleration: f64::INFINITY,
                max_angular_velocity: f64::INFINITY,
                max_angular_acceleration: f64::INFINITY,
                ..global
            };
        }
        let mut zones = Vec::with_capacity(file.constraint_zones.len());
        for (i, z) in file.constraint_zones.iter().enumerate() {
            let at = format!("constraintZones[{i}]");
            let (from, to) = span(
                z.min_waypoint_relative_pos,
                z.max_waypoint_relative_pos,
                last,
                &at,
            )?;
            zones.push(ConstraintZone {
                from,
                to,
                constraints: constraints(&z.constraints, &format!("{at}.constraints"))?,
            });
        }
        let start = &file.ideal_starting_state;
        let goal = &file.goal_end_state;
        Ok(Curve {
            segments,
            targets,
            towards,
            global,
            zones,
            start_rotation: finite(start.rotation, "idealStartingState.rotation")?.to_radians(),
            end_rotation: finite(goal.rotation, "goalEndState.rotation")?.to_radians(),
            start_speed: speed(start.velocity, "idealStartingState.velocity")?,
            end_speed: speed(goal.velocity, "goalEndState.velocity")?,
        })
    }

    /// The waypoints' anchors.
    fn segments_anchors(&self) -> Vec<[f64; 2]> {
        let mut anchors: Vec<[f64; 2]> = self.segments.iter().map(|s| s[0]).collect();
        anchors.extend(self.segments.last().map(|s| s[3]));
        anchors
    }

    /// The constraints at waypoint-relative position `pos`: the first zone holding it, else
    /// the global ones.
    fn constraints_at(&self, pos: f64) -> Constraints {
        self.zones
            .iter()
            .find(|z| z.from <= pos && pos <= z.to)
            .map_or(self.global, |z| z.constraints)
    }
}

/// `v` at `at`, refused unless finite.
fn finite(v: f64, at: &str) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(at, PathPlannerProblem::NotFinite { value: v }))
    }
}

/// A field point at `at`, both coordinates finite.
fn point(p: &PointSpec, at: &str) -> Result<[f64; 2]> {
    Ok([
        finite(p.x, &format!("{at}.x"))?,
        finite(p.y, &format!("{at}.y"))?,
    ])
}

/// A waypoint's point at `at`: finite, and within [`MAX_COORDINATE`] of the origin.
fn waypoint_point(p: &PointSpec, at: &str) -> Result<[f64; 2]> {
    let xy = point(p, at)?;
    for (v, axis) in xy.iter().zip(["x", "y"]) {
        if v.abs() > MAX_COORDINATE {
            return Err(bad(
                format!("{at}.{axis}"),
                PathPlannerProblem::TooFar {
                    value: *v,
                    limit: MAX_COORDINATE,
                },
            ));
        }
    }
    Ok(xy)
}

/// A control point a segment needs, at `at`.
fn control(p: Option<PointSpec>, at: &str) -> Result<[f64; 2]> {
    match p {
        Some(p) => waypoint_point(&p, at),
        None => Err(bad(at, PathPlannerProblem::MissingControl)),
    }
}

/// A speed at `at`, finite and not negative.
fn speed(v: f64, at: &str) -> Result<f64> {
    let v = finite(v, at)?;
    if v < 0.0 {
        Err(bad(at, PathPlannerProblem::Negative { value: v }))
    } else {
        Ok(v)
    }
}

/// A limit at `at`, finite and positive.
fn positive(v: f64, at: &str) -> Result<f64> {
    let v = finite(v, at)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(bad(at, PathPlannerProblem::NotPositive { value: v }))
    }
}

/// A waypoint-relative position at `at`, between 0 and `last`.
fn on_path(v: f64, last: usize, at: &str) -> Result<f64> {
    let v = finite(v, at)?;
    if (0.0..=last as f64).contains(&v) {
        Ok(v)
    } else {
        Err(bad(at, PathPlannerProblem::OutsidePath { value: v, last }))
    }
}

/// A zone's `minWaypointRelativePos` and `maxWaypointRelativePos` at `at`, on the path and in
/// order.
fn span(from: f64, to: f64, last: usize, at: &str) -> Result<(f64, f64)> {
    let from = on_path(from, last, &format!("{at}.minWaypointRelativePos"))?;
    let to = on_path(to, last, &format!("{at}.maxWaypointRelativePos"))?;
    if to < from {
        return Err(bad(at, PathPlannerProblem::ZoneBackwards { from, to }));
    }
    Ok((from, to))
}

/// Constraints at `at`, SI: positive limits, and a positive voltage. With `unlimited` the
/// limits are not used and any finite number is taken.
fn constraints(c: &ConstraintsSpec, at: &str) -> Result<Constraints> {
    let limit = |v: f64, name: &str| {
        let at = format!("{at}.{name}");
        if c.unlimited {
            finite(v, &at)
        } else {
            positive(v, &at)
        }
    };
    Ok(Constraints {
        max_velocity: limit(c.max_velocity, "maxVelocity")?,
        max_acceleration: limit(c.max_acceleration, "maxAcceleration")?,
        max_angular_velocity: limit(c.max_angular_velocity, "maxAngularVelocity")?.to_radians(),
        max_angular_acceleration: limit(c.max_angular_acceleration, "maxAngularAcceleration")?
            .to_radians(),
        nominal_voltage: positive(c.nominal_voltage, &format!("{at}.nominalVoltage"))?,
        unlimited: c.unlimited,
    })
}
