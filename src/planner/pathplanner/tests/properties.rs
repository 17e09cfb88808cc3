//! The geometry the reader claims, on random paths: the points lie on the Bézier curve at
//! their waypoint positions, the path runs from the first anchor to the last, the distance is
//! the summed chords and no longer than the curve (ending within 1 cm of the last anchor), the heading starts at the starting rotation,
//! ends at the goal's, and is continuous; a control point on its anchor keeps the tangent.

use proptest::prelude::*;

use super::*;

/// The cubic Bézier in Bernstein form (not de Casteljau's, as the reader computes it).
fn bernstein(p: &[[f64; 2]; 4], t: f64) -> [f64; 2] {
    let u = 1.0 - t;
    let w = [u * u * u, 3.0 * u * u * t, 3.0 * u * t * t, t * t * t];
    let c = |k: usize| w[0] * p[0][k] + w[1] * p[1][k] + w[2] * p[2][k] + w[3] * p[3][k];
    [c(0), c(1)]
}

/// 2 to 5 waypoints on a 16.5 m × 8.1 m field, with control points up to 2 m from their
/// anchors, some exactly on them.
fn waypoints() -> impl Strategy<Value = Vec<Waypoint>> {
    let coordinate = (0.0..16.5f64, 0.0..8.1f64);
    let offset = prop_oneof![
        1 => Just((0.0, 0.0)),
        4 => (-2.0..2.0f64, -2.0..2.0f64),
    ];
    prop::collection::vec((coordinate, offset.clone(), offset), 2..=5).prop_map(|v| {
        let n = v.len();
        v.into_iter()
            .enumerate()
            .map(|(i, ((x, y), (px, py), (nx, ny)))| {
                let anchor = [x, y];
                let prev = (i > 0).then_some([x + px, y + py]);
                let next = (i + 1 < n).then_some([x + nx, y + ny]);
                (prev, anchor, next)
            })
            .collect()
    })
}

/// Segment `k`'s four points.
fn segment(w: &Waypoints, k: usize) -> [[f64; 2]; 4] {
    [w[k].1, w[k].2.unwrap(), w[k + 1].0.unwrap(), w[k + 1].1]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn the_points_lie_on_the_curve_from_the_first_anchor_to_the_last(
        w in waypoints(),
        start in -360.0..360.0f64,
        goal in -360.0..360.0f64,
        targets in prop::collection::vec((0.0..1.0f64, -360.0..360.0f64), 0..3),
    ) {
        let last = w.len() - 1;
        // Targets after the first point: one there would override the starting rotation.
        let targets: Vec<(f64, f64)> =
            targets.iter().map(|&(f, d)| (0.002 + f * (last as f64 - 0.002), d)).collect();
        let path = read_doc(&doc(&w, start, goal, &targets)).unwrap();
        let points = &path.points;
        prop_assert!(points.len() >= 2);
        let (first, end) = (&points[0], &points[points.len() - 1]);
        prop_assert_eq!([first.x, first.y], w[0].1);
        // PathPlannerLib drops an end point within 1 cm of the point before it.
        let short = (end.x - w[last].1[0]).hypot(end.y - w[last].1[1]);
        prop_assert!(short <= 0.01, "ends {} m from {:?}", short, w[last].1);
        let mut summed = 0.0;
        for (i, p) in points.iter().enumerate() {
            prop_assert!(p.x.is_finite() && p.y.is_finite() && p.heading.is_finite());
            // On the curve at its waypoint position (which may pass the last waypoint by a
            // rounding step: the curve is clamped there, as in PathPlannerLib).
            let pos = p.waypoint_pos.clamp(0.0, last as f64);
            let k = (pos as usize).min(last - 1);
            let on = bernstein(&segment(&w, k), pos - k as f64);
            prop_assert!((on[0] - p.x).abs() < 1e-9 && (on[1] - p.y).abs() < 1e-9,
                "point {} at {} is ({}, {}), the curve ({}, {})", i, pos, p.x, p.y, on[0], on[1]);
            if i > 0 {
                let q = &points[i - 1];
                summed += (p.x - q.x).hypot(p.y - q.y);
                prop_assert!(p.distance >= q.distance);
                // Continuous: never more than a half turn between neighbours.
                prop_assert!((p.heading - q.heading).abs() <= std::f64::consts::PI);
            }
            prop_assert!((p.distance - summed).abs() <= 1e-12 * (1.0 + summed));
        }
        // Chords are no longer than the curve (its length by 2000 chords a segment).
        let mut arc = 0.0;
        for k in 0..last {
            let s = segment(&w, k);
            let mut before = s[0];
            for j in 1..=2000 {
                let here = bernstein(&s, j as f64 / 2000.0);
                arc += (here[0] - before[0]).hypot(here[1] - before[1]);
                before = here;
            }
        }
        prop_assert!(end.distance <= arc * (1.0 + 1e-9) + 1e-9, "{} > {}", end.distance, arc);

        prop_assert!(wrap(first.heading - start.to_radians()).abs() < 1e-12);
        prop_assert!(wrap(end.heading - goal.to_radians()).abs() < 1e-9,
            "ends at {} rad, goal {} rad", end.heading, goal.to_radians());
    }
}

/// The chord directions of `path`, rad.
fn chord_angles(path: &Path) -> Vec<f64> {
    path.points
        .windows(2)
        .map(|p| (p[1].y - p[0].y).atan2(p[1].x - p[0].x))
        .collect()
}

#[test]
fn a_control_point_on_its_anchor_keeps_the_tangent() {
    // A smooth S whose first nextControl, last prevControl and a middle prevControl are
    // their anchors. The curve's derivative vanishes there, but its direction has a limit
    // (towards the segment's other control point) and the points follow it.
    let w = [
        (None, [1.0, 1.0], Some([1.0, 1.0])),
        (Some([3.0, 2.0]), [3.0, 2.0], Some([4.0, 2.5])),
        (Some([6.0, 3.0]), [6.0, 3.0], None),
    ];
    let path = read_doc(&doc(&w, 0.0, 45.0, &[])).unwrap();
    for p in &path.points {
        assert!(p.x.is_finite() && p.y.is_finite() && p.heading.is_finite());
    }
    let angles = chord_angles(&path);
    // Leaving (1, 1) towards segment 0's second control point (3, 2), within the curve's own
    // turn over one 0.2 m chord.
    let tangent = (2.0f64 - 1.0).atan2(3.0 - 1.0);
    assert!(
        (angles[0] - tangent).abs() < 0.05,
        "{} vs {tangent}",
        angles[0]
    );
    // Through (3, 2): in along (3, 2) - (1, 1)'s direction… and out towards (4, 2.5): the
    // same direction, so no corner anywhere.
    let worst = angles
        .windows(2)
        .map(|a| wrap(a[1] - a[0]).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.2, "the direction jumps by {worst} rad");
    // Arriving at (6, 3) along (6, 3) - (4, 2.5), from segment 1's first control point.
    let arrive = (3.0f64 - 2.5).atan2(6.0 - 4.0);
    let last = angles[angles.len() - 1];
    assert!((last - arrive).abs() < 0.05, "{last} vs {arrive}");
}

#[test]
fn a_target_at_the_start_takes_the_first_point() {
    // PathPlannerLib divides zero by zero here (Java: a NaN rotation; Python: an exception);
    // the reader gives the first point the target's rotation.
    let w = [
        (None, [1.0, 1.0], Some([2.0, 1.0])),
        (Some([3.0, 1.0]), [4.0, 1.0], None),
    ];
    let path = read_doc(&doc(&w, 0.0, 0.0, &[(0.0, 90.0)])).unwrap();
    assert!(path.points.iter().all(|p| p.heading.is_finite()));
    assert!((path.points[0].heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    assert!(path.points[path.points.len() - 1].heading.abs() < 1e-12);
}
