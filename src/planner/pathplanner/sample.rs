//! PathPlannerLib's points along a path (`PathPlannerPath.createPath` and `precalcValues`,
//! PathPlannerLib 2026.1), step for step: the same arithmetic in the same order, so that every
//! comparison it makes (a spacing over 0.25 m, a curve radius under 0.5 m) comes out the same
//! and the points are the same ones, not merely nearby.
//!
//! The walk steps the waypoint-relative position by 0.05 and corrects the step so the points
//! lie about 0.2 m apart; a rotation target gets a point of its own (or the nearest point
//! within 0.001); the end point is retried until it is not too far from the one before; then
//! points inside a point-towards zone get a target facing the zone's field point, and tight
//! curves get extra points.
//!
//! PathPlannerLib is three libraries. Java and C++ (the ones robots run, and the same code) are
//! followed ([`Dialect::Upstream`]). The Python port (robotpy-pathplannerlib, the one the
//! fixtures come from) differs in two places, kept here as [`Dialect::Python`] so the tests can
//! check every other line against it: its end loop stops after the first correction of a
//! too-far end point, so a path whose last step is long ends short of its last waypoint (0.59 m
//! on the `long_line` fixture), and steps by 0.05 instead of the last true step; and its loop
//! adding points on tight curves runs over the count before the insertions and revisits the
//! points it added (`i += 4` in a Python `for` does nothing), giving them their own zone's
//! constraints where upstream gives them the middle point's.

use super::Constraints;
use super::curve::{Curve, Target};

/// PathPlannerLib's `targetIncrement`: the step in waypoint units.
const INCREMENT: f64 = 0.05;
/// PathPlannerLib's `targetSpacing`: the distance aimed at between points, m.
const SPACING: f64 = 0.2;

/// Which PathPlannerLib's sampling to follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Dialect {
    /// Java and C++ (the same code): what robots run.
    Upstream,
    /// robotpy-pathplannerlib's Python port, where it differs (the fixtures' reference).
    #[cfg_attr(not(test), allow(dead_code))]
    Python,
}

/// A point as the sampler builds it.
#[derive(Debug, Clone)]
pub(super) struct Sampled {
    pub position: [f64; 2],
    /// A rotation target at this point, rad.
    pub target: Option<f64>,
    pub constraints: Constraints,
    pub waypoint_pos: f64,
    /// Distance from the first point along the points, m.
    pub distance: f64,
}

/// `a + (b - a)·t`, per coordinate (PathPlannerLib's `translationLerp`).
fn lerp(a: [f64; 2], b: [f64; 2], t: f64) -> [f64; 2] {
    [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t]
}

/// The cubic Bézier by de Casteljau's construction, as PathPlannerLib's `cubicLerp`.
fn cubic(p: &[[f64; 2]; 4], t: f64) -> [f64; 2] {
    let q0 = lerp(lerp(p[0], p[1], t), lerp(p[1], p[2], t), t);
    let q1 = lerp(lerp(p[1], p[2], t), lerp(p[2], p[3], t), t);
    lerp(q0, q1, t)
}

/// The distance between two points, m (wpimath's `Translation2d.distance`, a hypot).
pub(super) fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

/// PathPlannerLib's `calculateRadius`: the radius of the circle through three points (its sign
/// is always negative there; only its size is used), infinite when they are in line.
fn radius(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let (ab, bc, ac) = (dist(a, b), dist(b, c), dist(a, c));
    let p = (ab + bc + ac) / 2.0;
    let area = (p * (p - ab) * (p - bc) * (p - ac)).abs().sqrt();
    if area == 0.0 {
        return f64::INFINITY;
    }
    (ab * bc * ac) / (4.0 * area)
}

impl Curve {
    /// The point at waypoint-relative position `pos` (PathPlannerLib's `_samplePath`).
    fn at(&self, pos: f64) -> [f64; 2] {
        let n = self.segments.len();
        let pos = pos.clamp(0.0, n as f64);
        let mut i = pos as usize;
        if i == n {
            i -= 1;
        }
        cubic(&self.segments[i], pos - i as f64)
    }

    /// A point at `pos` with the constraints there.
    fn point(&self, pos: f64, target: Option<f64>) -> Sampled {
        Sampled {
            position: self.at(pos),
            target,
            constraints: self.constraints_at(pos),
            waypoint_pos: pos,
            distance: 0.0,
        }
    }
}

/// PathPlannerLib's points of `curve`, with their distances, the point-towards and goal
/// targets set.
pub(super) fn points(curve: &Curve, dialect: Dialect) -> Vec<Sampled> {
    let mut walk = Walk {
        curve,
        dialect,
        points: vec![curve.point(0.0, None)],
        unadded: curve.targets.iter().copied().collect(),
    };
    let pos = walk.middle();
    walk.end(pos);
    let mut points = walk.points;
    match dialect {
        Dialect::Upstream => refine(curve, &mut points),
        Dialect::Python => refine_python(curve, &mut points),
    }
    for i in 1..points.len() {
        points[i].distance =
            points[i - 1].distance + dist(points[i - 1].position, points[i].position);
    }
    if let Some(last) = points.last_mut() {
        last.target = Some(curve.end_rotation);
    }
    points
}

/// The walk along the curve: the points so far and the rotation targets not yet placed.
struct Walk<'a> {
    curve: &'a Curve,
    dialect: Dialect,
    points: Vec<Sampled>,
    unadded: std::collections::VecDeque<Target>,
}

impl Walk<'_> {
    fn last_position(&self) -> [f64; 2] {
        self.points[self.points.len() - 1].position
    }

    /// The points before the last waypoint (the first loop of `_createPath`); returns the
    /// position it stopped at.
    fn middle(&mut self) -> f64 {
        let segments = self.curve.segments.len() as f64;
        let mut pos = INCREMENT;
        while pos < segments {
            let mut position = self.curve.at(pos);
            let distance = dist(self.last_position(), position);
            if distance <= 0.01 {
                pos = (pos + INCREMENT).min(segments);
                continue;
            }
            let prev_pos = pos - INCREMENT;
            let delta = distance - SPACING;
            if delta > SPACING * 0.25 {
                // Too far apart: scale the step to the spacing.
                let correct = (SPACING * INCREMENT) / distance;
                pos = pos - INCREMENT + correct;
                position = self.curve.at(pos);
                if dist(self.last_position(), position) - SPACING > SPACING * 0.25 {
                    // Still too far (odd control points): halve the correction, as PPL does.
                    pos -= correct * 0.5;
                    position = self.curve.at(pos);
                }
            } else if delta < -SPACING * 0.25 {
                // Too close: scale the step up.
                let correct = (SPACING * INCREMENT) / distance;
                pos = pos - INCREMENT + correct;
                position = self.curve.at(pos);
                if dist(self.last_position(), position) - SPACING < -SPACING * 0.25 {
                    pos += correct * 0.5;
                    position = self.curve.at(pos);
                }
            }
            let target = self.place_targets(prev_pos, pos);
            let mut point = self.curve.point(pos, target);
            point.position = position;
            self.points.push(point);
            pos = (pos + INCREMENT).min(segments);
        }
        pos
    }

    /// The rotation targets between `prev_pos` and `pos`: one within 0.001 of the previous
    /// point is set on it, one within 0.001 of `pos` is returned for the new point, any other
    /// gets a point of its own.
    fn place_targets(&mut self, prev_pos: f64, pos: f64) -> Option<f64> {
        let mut target = None;
        while let Some(t) = self.unadded.front().copied() {
            if !(prev_pos <= t.pos && t.pos <= pos) {
                break;
            }
            self.unadded.pop_front();
            if (t.pos - prev_pos).abs() < 0.001 {
                let last = self.points.len() - 1;
                self.points[last].target = Some(t.rotation);
            } else if (t.pos - pos).abs() < 0.001 {
                target = Some(t.rotation);
            } else {
                self.points.push(self.curve.point(t.pos, Some(t.rotation)));
            }
        }
        target
    }

    /// The end point (the second loop of `_createPath`): tried at the last waypoint, and
    /// stepped back while it is too far from the point before. `pos` is where the first loop
    /// stopped.
    fn end(&mut self, pos: f64) {
        let segments = self.curve.segments.len() as f64;
        let mut true_increment = segments - (pos - INCREMENT);
        let mut pos = segments;
        loop {
            let mut position = self.curve.at(pos);
            let distance = dist(self.last_position(), position);
            if distance <= 0.01 {
                if self.points.len() < 2 {
                    self.points.push(self.curve.point(pos, None));
                }
                return;
            }
            let prev_pos = pos - true_increment;
            // Upstream stops once the end point is close enough, after adding it; the Python
            // port stops after a correction that needed no halving, before reaching the end.
            let mut again = self.dialect == Dialect::Python;
            if distance - SPACING > SPACING * 0.25 {
                let step = match self.dialect {
                    Dialect::Upstream => true_increment,
                    Dialect::Python => INCREMENT,
                };
                let correct = (SPACING * step) / distance;
                pos = pos - step + correct;
                true_increment = correct;
                position = self.curve.at(pos);
                if dist(self.last_position(), position) - SPACING > SPACING * 0.25 {
                    pos -= correct * 0.5;
                    true_increment = correct * 0.5;
                    position = self.curve.at(pos);
                } else if self.dialect == Dialect::Python {
                    again = false;
                }
                if self.dialect == Dialect::Upstream {
                    again = true;
                }
            }
            // A target left over goes on the point before, if nearer to it than to this one.
            if let Some(t) = self
                .unadded
                .front()
                .copied()
                .filter(|t| (t.pos - prev_pos).abs() <= (t.pos - pos).abs())
            {
                self.unadded.pop_front();
                let last = self.points.len() - 1;
                self.points[last].target = Some(t.rotation);
            }
            let mut point = self.curve.point(pos, None);
            point.position = position;
            self.points.push(point);
            pos = segments;
            if !again {
                return;
            }
        }
    }
}

/// `a + (b - a)·t` (PathPlannerLib's `floatLerp`, WPILib's `MathUtil.interpolate`).
fn float_lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

/// The last loop of `createPath`, upstream: a point inside a point-towards zone gets a target
/// facing the zone's field point, and where three points lie on a circle under 0.5 m (0.25 m)
/// of radius, two (four) points are added around the middle one, with its constraints; the
/// loop goes on after the points it added.
fn refine(curve: &Curve, points: &mut Vec<Sampled>) {
    let mut i = 1;
    while i + 1 < points.len() {
        face_zone(curve, &mut points[i]);
        let constraints = points[i].constraints;
        let added = densify(curve, points, i, |_| constraints);
        i += added + 1;
    }
}

/// The same loop in the Python port: over the indices the list had before it, so the points
/// it adds are visited (and may add more) and shift later ones past its end; an added point
/// gets its own position's constraints.
fn refine_python(curve: &Curve, points: &mut Vec<Sampled>) {
    let count = points.len();
    for i in 1..count.saturating_sub(1) {
        face_zone(curve, &mut points[i]);
        densify(curve, points, i, |pos| curve.constraints_at(pos));
    }
}

/// Sets `point`'s target to face the first point-towards zone holding it, if any.
fn face_zone(curve: &Curve, point: &mut Sampled) {
    let here = point.waypoint_pos;
    if let Some(zone) = curve
        .towards
        .iter()
        .find(|z| z.from <= here && here <= z.to)
    {
        let p = point.position;
        let facing = (zone.field[1] - p[1]).atan2(zone.field[0] - p[0]);
        point.target = Some(facing + zone.offset);
    }
}

/// Where `points[i - 1]`, `points[i]`, `points[i + 1]` lie on a circle under 0.5 m of radius,
/// adds a point halfway on each side of `points[i]` in waypoint units; under 0.25 m, two at a
/// third and two thirds. Returns how many it added; `constraints` gives theirs by position.
fn densify(
    curve: &Curve,
    points: &mut Vec<Sampled>,
    i: usize,
    constraints: impl Fn(f64) -> Constraints,
) -> usize {
    let r = radius(
        points[i - 1].position,
        points[i].position,
        points[i + 1].position,
    );
    if !r.is_finite() {
        return 0;
    }
    let (before, here, after) = (
        points[i - 1].waypoint_pos,
        points[i].waypoint_pos,
        points[i + 1].waypoint_pos,
    );
    let new = |pos: f64| Sampled {
        constraints: constraints(pos),
        ..curve.point(pos, None)
    };
    if r < 0.25 {
        let b = [
            new(float_lerp(before, here, 0.33)),
            new(float_lerp(before, here, 0.67)),
        ];
        let a = [
            new(float_lerp(here, after, 0.33)),
            new(float_lerp(here, after, 0.67)),
        ];
        points.splice(i..i, b);
        points.splice(i + 3..i + 3, a);
        4
    } else if r < 0.5 {
        let b = new(float_lerp(before, here, 0.5));
        let a = new(float_lerp(here, after, 0.5));
        points.insert(i, b);
        points.insert(i + 2, a);
        2
    } else {
        0
    }
}
