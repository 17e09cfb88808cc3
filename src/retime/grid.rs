//! The path as a grid in its parameter s over (x, y, ρ·φ), ρ = max_i R_i, so that a spin in
//! place has a length too: s is the chord length between the poses, repeated poses dropped,
//! split into rest-to-rest segments at every reversal (a cusp, where the direction of travel
//! turns by more than 90°). Each segment's geometry is one C2 spline through its poses
//! ([`Spline`]), and the grid the passes solve on refines it to about [`POINTS`] points over
//! the whole path however many poses the input has (the poses are grid points too), with
//! q′(s) and q″(s) from the spline.

use super::spline::Spline;

/// The grid's points over the whole path, at least (besides the poses themselves).
pub const POINTS: usize = 4000;
/// The path turns at most this much (rad) over a grid interval, where the step allows
/// (refined 16 times at most): on the README's figure eight (curvature up to 2 /m, steps of
/// 2.5 mm) the grid is uniform; at a sharp corner the limits change fast along the path, and
/// a coarse grid there cost 2.5 % in time (a Bézier corner of the retime property test).
const TURN: f64 = 0.01;
/// Within this many grid steps of a segment's ends every pose is a grid point.
const END_ZONE: f64 = 8.0;
/// And at least this many in every segment.
const SEGMENT_POINTS: usize = 200;
/// Two poses closer than this many units in the last place of their size are the same pose.
const SAME_POSE: f64 = 4.0 * f64::EPSILON;

/// One rest-to-rest piece of the path.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Indices into the grid's poses, in order.
    pub points: Vec<usize>,
    /// The parameter of each point from the segment's start.
    pub s: Vec<f64>,
    /// q'(s) at each point.
    pub q1: Vec<[f64; 3]>,
    /// q''(s) at each point.
    pub q2: Vec<[f64; 3]>,
    /// The segment's geometry, through its poses.
    pub spline: Spline,
    /// Per point, the spline's knot interval holding it.
    pub knot: Vec<usize>,
    /// The spline's knots as indices into the grid's poses (the segment's poses, in order;
    /// where poses are denser than the grid, not all of them are grid points).
    pub knots: Vec<usize>,
}

impl Segment {
    /// Spacings Δs between consecutive points.
    pub fn ds(&self) -> Vec<f64> {
        self.s.windows(2).map(|w| w[1] - w[0]).collect()
    }

    /// The pose at parameter `s` of grid interval `k` (between points k and k + 1).
    pub fn pose_at(&self, k: usize, s: f64) -> [f64; 3] {
        self.at(k, s)[0]
    }

    /// The pose q, q′ and q″ at parameter `s` of grid interval `k`.
    pub fn at(&self, k: usize, s: f64) -> [[f64; 3]; 3] {
        let j = self.knot[k];
        // The knot interval of point k, or the next one where s has passed its end.
        let j = if j + 2 < self.spline.knots().len() && s > self.spline.knots()[j + 1] {
            self.spline.interval(s)
        } else {
            j
        };
        self.spline.eval(j, s)
    }
}

/// The path's poses (repeats dropped) and its segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Kept poses, then the points added between them.
    pub poses: Vec<[f64; 3]>,
    /// The input index of each kept pose (for a point added between poses, that of the pose
    /// before it).
    pub input: Vec<usize>,
    /// Whether each pose is one of the input's (written) or added between them (not written).
    pub shown: Vec<bool>,
    /// Rest-to-rest segments; consecutive segments share their cusp pose.
    pub segments: Vec<Segment>,
    /// Input poses dropped as repeats of the pose before them.
    pub dropped: usize,
}

fn chord(a: [f64; 3], b: [f64; 3], rho: f64) -> [f64; 3] {
    [b[0] - a[0], b[1] - a[1], rho * (b[2] - a[2])]
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Whether `b` repeats `a`: closer than a few units in the last place of their coordinates.
fn repeats(a: [f64; 3], b: [f64; 3], rho: f64) -> bool {
    let size = |p: [f64; 3]| p[0].abs() + p[1].abs() + rho * p[2].abs();
    norm(chord(a, b, rho)) <= SAME_POSE * size(a).max(size(b))
}

impl Grid {
    /// The grid of `poses` with length scale `rho` (m per rad); `None` when every pose is
    /// the same (nothing to time).
    pub fn new(poses: &[[f64; 3]], rho: f64) -> Option<Grid> {
        let mut kept: Vec<[f64; 3]> = Vec::with_capacity(poses.len());
        let mut input = Vec::with_capacity(poses.len());
        for (i, p) in poses.iter().enumerate() {
            if kept.last().is_some_and(|&q| repeats(q, *p, rho)) {
                continue;
            }
            kept.push(*p);
            input.push(i);
        }
        let dropped = poses.len() - kept.len();
        if kept.len() < 2 {
            return None;
        }
        let bounds = cusps(&kept, rho);
        // Two distinct poses give one segment; its middle point is written too, so that the
        // result has the three samples a reader needs.
        let show_middle = kept.len() < 3;
        let length: f64 = kept.windows(2).map(|w| norm(chord(w[0], w[1], rho))).sum();
        let mut grid = Grid {
            shown: vec![true; kept.len()],
            poses: kept,
            input,
            segments: Vec::with_capacity(bounds.len()),
            dropped,
        };
        for (first, last) in bounds {
            let mut points: Vec<usize> = (first..=last).collect();
            if points.len() == 2 {
                // From rest to rest needs a point between: the middle of the chord.
                let (a, b) = (grid.poses[first], grid.poses[last]);
                let middle = std::array::from_fn(|c| 0.5 * (a[c] + b[c]));
                let at = grid.add(middle, first);
                grid.shown[at] = show_middle;
                points.insert(1, at);
            }
            let segment = grid.segment(points, rho, length / POINTS as f64);
            grid.segments.push(segment);
        }
        Some(grid)
    }

    /// Adds a grid pose after the kept ones, under the input index of kept pose `of`, not
    /// shown in the output (only kept poses are); its index.
    fn add(&mut self, pose: [f64; 3], of: usize) -> usize {
        self.poses.push(pose);
        self.input.push(self.input[of]);
        self.shown.push(false);
        self.poses.len() - 1
    }

    /// The segment through the poses `points` (indices into the poses, at least 3): its
    /// spline, and its grid at steps of about `spacing` (at least [`SEGMENT_POINTS`] points),
    /// the points between poses added to the grid's poses.
    fn segment(&mut self, points: Vec<usize>, rho: f64, spacing: f64) -> Segment {
        let mut knots = vec![0.0];
        for w in points.windows(2) {
            let step = norm(chord(self.poses[w[0]], self.poses[w[1]], rho));
            knots.push(knots[knots.len() - 1] + step);
        }
        let spline = Spline::new(
            knots.clone(),
            points.iter().map(|&k| self.poses[k]).collect(),
        );
        let total = knots[knots.len() - 1];
        let step = spacing.min(total / SEGMENT_POINTS as f64);
        let mut seg = Segment {
            points: Vec::new(),
            s: Vec::new(),
            q1: Vec::new(),
            q2: Vec::new(),
            spline,
            knot: Vec::new(),
            knots: points.clone(),
        };
        // A pose is a grid point where it is at least half a step from the last one: the
        // grid's spacing does not follow poses denser than it, but near the segment's ends,
        // where the robot starts and stops, every pose is one (the time lost to braking on a
        // grid interval at rest grows as the square root of its length).
        let mut last = f64::NEG_INFINITY;
        let near_end = |s: f64| s <= END_ZONE * step || total - s <= END_ZONE * step;
        for j in 0..points.len() - 1 {
            let h = knots[j + 1] - knots[j];
            if knots[j] - last >= 0.5 * step || near_end(knots[j]) {
                let [_, q1, q2] = seg.spline.at_knot(j);
                seg.push(points[j], knots[j], q1, q2, j);
                last = knots[j];
            }
            // Finer where the path turns fast (a corner it must nearly stop at): at most
            // TURN rad of turning a grid interval, down to a 16th of the step.
            let local = step.min((TURN / seg.spline.curvature(j, rho)).max(step / 16.0));
            let split = if local > 0.0 {
                (h / local).ceil().clamp(1.0, 1e6) as usize
            } else {
                1
            };
            for m in 1..split {
                let s = knots[j] + h * m as f64 / split as f64;
                let [q, q1, q2] = seg.spline.eval(j, s);
                let at = self.add(q, points[j]);
                seg.push(at, s, q1, q2, j);
                last = s;
            }
        }
        let n = points.len() - 1;
        let [_, q1, q2] = seg.spline.at_knot(n);
        seg.push(points[n], knots[n], q1, q2, n - 1);
        seg
    }
}

/// The rest-to-rest stretches (first, last pose) of `poses`: split at every reversal, where
/// consecutive chords point more than 90° apart.
fn cusps(poses: &[[f64; 3]], rho: f64) -> Vec<(usize, usize)> {
    let mut bounds = Vec::new();
    let mut start = 0;
    for k in 1..poses.len() - 1 {
        let (a, b) = (
            chord(poses[k - 1], poses[k], rho),
            chord(poses[k], poses[k + 1], rho),
        );
        if a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < 0.0 {
            bounds.push((start, k));
            start = k;
        }
    }
    bounds.push((start, poses.len() - 1));
    bounds
}

impl Segment {
    fn push(&mut self, point: usize, s: f64, q1: [f64; 3], q2: [f64; 3], knot: usize) {
        self.points.push(point);
        self.s.push(s);
        self.q1.push(q1);
        self.q2.push(q2);
        self.knot.push(knot);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn there_and_back_splits_at_the_cusp_and_repeats_are_dropped() {
        let poses: Vec<[f64; 3]> = [0.0, 0.5, 1.0, 1.0, 0.5, 0.0]
            .iter()
            .map(|&x| [x, 0.0, 0.0])
            .collect();
        let g = Grid::new(&poses, 0.3).unwrap();
        assert_eq!(g.input[..5], [0, 1, 2, 4, 5]);
        assert_eq!(g.segments.len(), 2);
        assert_eq!(g.segments[0].points[0], 0);
        assert_eq!(*g.segments[0].points.last().unwrap(), 2);
        assert_eq!(g.segments[1].points[0], 2);
        assert!(g.segments[0].points.len() >= SEGMENT_POINTS, "refined");
        assert_eq!(g.shown.iter().filter(|&&v| v).count(), 5);
        assert!((g.segments[1].q1[0][0] + 1.0).abs() < 1e-12 && g.segments[1].q1[0][1] == 0.0);
        // A spin in place has length ρ·Δφ.
        let spin = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 2.0]];
        let g = Grid::new(&spin, 0.3).unwrap();
        let seg = &g.segments[0];
        assert!((seg.s[seg.s.len() - 1] - 0.6).abs() < 1e-12);
        assert!((seg.q1[1][2] - 1.0 / 0.3).abs() < 1e-9);
        // Two poses only: a middle point is added so the robot can start and stop.
        let g = Grid::new(&[[0.0; 3], [1.0, 0.0, 0.0]], 0.3).unwrap();
        assert_eq!(g.poses[2], [0.5, 0.0, 0.0]);
        assert_eq!(g.shown[..3], [true, true, true]);
    }
}
