//! The robot's rotation along a path, as PathPlannerLib's trajectory generator sets it
//! (`_generateStates` in `trajectory.py`): between one rotation target and the next, the
//! rotation turns the shorter way from the first to the second, by the fraction
//! `(1 − cos(π·t))/2` where `t` is the distance travelled from the first target's point over
//! the distance between the two points. The first target is the starting rotation at the
//! first point; the last point's target is the goal rotation.
//!
//! PathPlannerLib works in wrapped angles (`Rotation2d`); the same angles are unwrapped here,
//! each taken within π of the one before, so the heading is continuous.

use std::f64::consts::{PI, TAU};

use super::sample::Sampled;

/// `a` wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI { w - TAU } else { w }
}

/// The turn from `from` to `to` in (−π, π], computed as wpimath's `to - from` is (a rotation
/// by cosines and sines, then `atan2`), so that a half turn goes the same way as there: the
/// sign of a sine rounded near zero decides it.
fn turn(from: f64, to: f64) -> f64 {
    let (sf, cf) = from.sin_cos();
    let (st, ct) = to.sin_cos();
    (ct * -sf + st * cf).atan2(ct * cf - st * -sf)
}

/// The index of the first point from `from` on with a rotation target, before the last point;
/// the last point otherwise (PathPlannerLib's `_getNextRotationTargetIdx`).
fn next_target(points: &[Sampled], from: usize) -> usize {
    let last = points.len() - 1;
    (from..last)
        .find(|&i| points[i].target.is_some())
        .unwrap_or(last)
}

/// The heading at each of `points` (which end with the goal's target), rad, continuous,
/// starting from `start` (rad).
///
/// Where PathPlannerLib divides zero by zero (a target at the first point, or two targets at
/// points the same distance along) the point takes the next target's rotation: the target is
/// at that point.
pub(super) fn headings(points: &[Sampled], start: f64) -> Vec<f64> {
    let target = |i: usize| points[i].target.unwrap_or(start);
    let mut prev = (0, start);
    let mut next_idx = next_target(points, 0);
    let mut next = (next_idx, target(next_idx));
    let mut out: Vec<f64> = Vec::with_capacity(points.len());
    for i in 0..points.len() {
        if i > next.0 {
            prev = next;
            next_idx = next_target(points, i);
            next = (next_idx, target(next_idx));
        }
        let span = points[next.0].distance - points[prev.0].distance;
        let t = if span == 0.0 {
            1.0
        } else {
            (points[i].distance - points[prev.0].distance) / span
        };
        let blend = (1.0 - (t * PI).cos()) / 2.0;
        let rotation = prev.1 + turn(prev.1, next.1) * blend;
        let heading = match out.last() {
            Some(&before) => before + wrap(rotation - before),
            None => rotation,
        };
        out.push(heading);
    }
    out
}
