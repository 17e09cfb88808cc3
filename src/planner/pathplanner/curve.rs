//! A `.path` file validated into what the sampler and the heading need, SI and radians: every
//! number finite, at least two waypoints, the control points each segment needs, positive
//! constraints, positions on the path. Each refusal names its place in the file.

use crate::error::{PathPlannerProblem, Result};

use super::spec::{ConstraintsSpec, PathFile, PointSpec};
use super::{ConstraintZone, Constraints, MAX_COORDINATE, bad};

/// A rotation target at a waypoint-relative position, rad.
#[derive(Debug, Clone, Copy)]
pub(super) struct Target {
    pub(super) pos: f64,
    pub(super) rotation: f64,
}

/// A point-towards zone: face `field` plus `offset` (rad) from `from` to `to`.
#[derive(Debug, Clone, Copy)]
pub(super) struct PointTowards {
    pub(super) field: [f64; 2],
    pub(super) offset: f64,
    pub(super) from: f64,
    pub(super) to: f64,
}

/// The validated file: what the sampler and the heading need, SI and radians.
#[derive(Debug, Clone)]
pub(super) struct Curve {
    /// Per segment k: anchor k, its nextControl, anchor k+1's prevControl, anchor k+1.
    pub(super) segments: Vec<[[f64; 2]; 4]>,
    /// Sorted by position (a stable sort, as PathPlannerLib's).
    pub(super) targets: Vec<Target>,
    pub(super) towards: Vec<PointTowards>,
    pub(super) global: Constraints,
    pub(super) zones: Vec<ConstraintZone>,
    pub(super) start_rotation: f64,
    pub(super) end_rotation: f64,
    pub(super) start_speed: f64,
    pub(super) end_speed: f64,
}

impl Curve {
    /// Validates `file` (every number finite, at least two waypoints, the control points each
    /// segment needs, positive constraints, positions on the path) into a curve.
    pub(super) fn try_from_file(file: &PathFile) -> Result<Curve> {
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
        let targets = targets(file, last)?;
        let towards = towards(file, last)?;
        let global = global(file)?;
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
                constraints: constraints(&z.constraints, &format!("{at}.constraints"), true)?,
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
    pub(super) fn segments_anchors(&self) -> Vec<[f64; 2]> {
        let mut anchors: Vec<[f64; 2]> = self.segments.iter().map(|s| s[0]).collect();
        anchors.extend(self.segments.last().map(|s| s[3]));
        anchors
    }

    /// The constraints at waypoint-relative position `pos`: the first zone holding it, else
    /// the global ones.
    pub(super) fn constraints_at(&self, pos: f64) -> Constraints {
        self.zones
            .iter()
            .find(|z| z.from <= pos && pos <= z.to)
            .map_or(self.global, |z| z.constraints)
    }
}

/// The rotation targets, rad, sorted by position (a stable sort, as PathPlannerLib's).
fn targets(file: &PathFile, last: usize) -> Result<Vec<Target>> {
    let mut targets = Vec::with_capacity(file.rotation_targets.len());
    for (i, t) in file.rotation_targets.iter().enumerate() {
        let at = format!("rotationTargets[{i}]");
        targets.push(Target {
            pos: on_path(
                t.waypoint_relative_pos,
                last,
                &format!("{at}.waypointRelativePos"),
            )?,
            rotation: finite(t.rotation_degrees, &format!("{at}.rotationDegrees"))?.to_radians(),
        });
    }
    targets.sort_by(|a, b| a.pos.total_cmp(&b.pos));
    Ok(targets)
}

/// The point-towards zones, rad.
fn towards(file: &PathFile, last: usize) -> Result<Vec<PointTowards>> {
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
    Ok(towards)
}

/// The global constraints; infinite limits when `unlimited` (PathPlannerLib's
/// `PathConstraints.unlimitedConstraints(nominalVoltage)`).
fn global(file: &PathFile) -> Result<Constraints> {
    let global = constraints(&file.global_constraints, "globalConstraints", false)?;
    Ok(if global.unlimited {
        Constraints {
            max_velocity: f64::INFINITY,
            max_acceleration: f64::INFINITY,
            max_angular_velocity: f64::INFINITY,
            max_angular_acceleration: f64::INFINITY,
            ..global
        }
    } else {
        global
    })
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

/// Constraints at `at`, SI: positive limits, and a positive voltage. With `unlimited`
/// global constraints the limits are not used and any finite number is taken; a zone's are
/// used whatever its flag (as PathPlannerLib does), so they must be positive (`zone`).
fn constraints(c: &ConstraintsSpec, at: &str, zone: bool) -> Result<Constraints> {
    let limit = |v: f64, name: &str| {
        let at = format!("{at}.{name}");
        if c.unlimited && !zone {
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
