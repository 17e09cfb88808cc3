//! The path as a grid in its arc length s over (x, y, ρ·φ), ρ = max_i R_i, so that a spin in
//! place has a length too: repeated poses dropped, split into rest-to-rest segments at every
//! reversal (a cusp, where the direction of travel turns by more than 90°), with q'(s) and
//! q''(s) at every point from the quadratic through its neighbours (SPEC 3's rule in s).

use crate::path::Stencil;

/// A segment with fewer points than this is timed on a finer grid between its poses.
const MIN_POINTS: usize = 400;

/// One rest-to-rest piece of the path.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// Indices into the grid's poses, in order.
    pub points: Vec<usize>,
    /// Arc length of each point from the segment's start.
    pub s: Vec<f64>,
    /// q'(s) at each point.
    pub q1: Vec<[f64; 3]>,
    /// q''(s) at each point.
    pub q2: Vec<[f64; 3]>,
}

impl Segment {
    /// Spacings Δs between consecutive points.
    pub fn ds(&self) -> Vec<f64> {
        self.s.windows(2).map(|w| w[1] - w[0]).collect()
    }
}

/// The path's poses (repeats dropped) and its segments.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Kept poses, in order.
    pub poses: Vec<[f64; 3]>,
    /// The input index of each kept pose (for a point added in the middle of a two-pose
    /// segment, that of the pose before it).
    pub input: Vec<usize>,
    /// Whether each pose is one of the input's (written) or added between them (not written).
    pub shown: Vec<bool>,
    /// Rest-to-rest segments; consecutive segments share their cusp pose.
    pub segments: Vec<Segment>,
}

fn chord(a: [f64; 3], b: [f64; 3], rho: f64) -> [f64; 3] {
    [b[0] - a[0], b[1] - a[1], rho * (b[2] - a[2])]
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

impl Grid {
    /// The grid of `poses` with length scale `rho` (m per rad); `None` when every pose is
    /// the same (nothing to time).
    pub fn new(poses: &[[f64; 3]], rho: f64) -> Option<Grid> {
        let scale = poses
            .iter()
            .map(|p| p[0].abs() + p[1].abs() + rho * p[2].abs())
            .fold(1.0, f64::max);
        let mut kept: Vec<[f64; 3]> = Vec::with_capacity(poses.len());
        let mut input = Vec::with_capacity(poses.len());
        for (i, p) in poses.iter().enumerate() {
            if kept
                .last()
                .is_some_and(|&q| norm(chord(q, *p, rho)) <= 1e-12 * scale)
            {
                continue;
            }
            kept.push(*p);
            input.push(i);
        }
        if kept.len() < 2 {
            return None;
        }
        let mut bounds = Vec::new();
        let mut start = 0;
        for k in 1..kept.len() - 1 {
            let (a, b) = (
                chord(kept[k - 1], kept[k], rho),
                chord(kept[k], kept[k + 1], rho),
            );
            if a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < 0.0 {
                bounds.push((start, k));
                start = k;
            }
        }
        bounds.push((start, kept.len() - 1));
        let mut shown = vec![true; kept.len()];
        // Two distinct poses give one segment; its middle point is written too, so that the
        // result has the three samples a reader needs.
        let show_middle = kept.len() < 3;
        let mut segments = Vec::with_capacity(bounds.len());
        for (first, last) in bounds {
            let mut points: Vec<usize> = (first..=last).collect();
            if points.len() == 2 {
                // From rest to rest needs a point between: the middle of the chord.
                let (a, b) = (kept[first], kept[last]);
                kept.push(std::array::from_fn(|c| 0.5 * (a[c] + b[c])));
                input.push(input[first]);
                shown.push(show_middle);
                points.insert(1, kept.len() - 1);
            }
            let coarse = segment(&kept, points, rho);
            // A sparse path is timed on a finer grid (cubic Hermite in s between its poses,
            // with q' from the poses): the optimum of a 3-pose line is the trapezoid, not the
            // two-interval bang-bang of its poses. Only the input's poses are written.
            let n = coarse.points.len();
            let split = (MIN_POINTS - 1).div_ceil(n - 1).max(1);
            if split == 1 {
                segments.push(coarse);
                continue;
            }
            let mut points = Vec::with_capacity((n - 1) * split + 1);
            for j in 0..n - 1 {
                points.push(coarse.points[j]);
                let (a, b) = (kept[coarse.points[j]], kept[coarse.points[j + 1]]);
                let h = coarse.s[j + 1] - coarse.s[j];
                let (da, db) = (coarse.q1[j], coarse.q1[j + 1]);
                for m in 1..split {
                    kept.push(hermite((a, da), (b, db), h, m as f64 / split as f64));
                    input.push(input[coarse.points[j]]);
                    shown.push(false);
                    points.push(kept.len() - 1);
                }
            }
            points.push(coarse.points[n - 1]);
            segments.push(segment(&kept, points, rho));
        }
        Some(Grid {
            poses: kept,
            input,
            shown,
            segments,
        })
    }
}

/// The cubic Hermite pose at fraction `x` of an interval of length `h` in s between the
/// poses `a` and `b` with derivatives `da`, `db` = q'(s) there.
pub fn hermite(
    (a, da): ([f64; 3], [f64; 3]),
    (b, db): ([f64; 3], [f64; 3]),
    h: f64,
    x: f64,
) -> [f64; 3] {
    let (h00, h10) = (
        (1.0 + 2.0 * x) * (1.0 - x) * (1.0 - x),
        x * (1.0 - x) * (1.0 - x),
    );
    let (h01, h11) = (x * x * (3.0 - 2.0 * x), x * x * (x - 1.0));
    std::array::from_fn(|c| h00 * a[c] + h10 * h * da[c] + h01 * b[c] + h11 * h * db[c])
}

/// The segment of `points` (indices into `poses`, at least 3).
fn segment(poses: &[[f64; 3]], points: Vec<usize>, rho: f64) -> Segment {
    let mut s = vec![0.0];
    for w in points.windows(2) {
        let step = norm(chord(poses[w[0]], poses[w[1]], rho));
        s.push(s[s.len() - 1] + step);
    }
    // q in the path's own units; the third coordinate is φ itself.
    let q: Vec<[f64; 3]> = points.iter().map(|&k| poses[k]).collect();
    let n = q.len();
    let (mut q1, mut q2) = (vec![[0.0; 3]; n], vec![[0.0; 3]; n]);
    if n == 2 {
        let d = s[1];
        let v = std::array::from_fn(|c| (q[1][c] - q[0][c]) / d);
        q1 = vec![v, v];
    } else {
        for j in 0..n {
            let c = j.clamp(1, n - 2);
            let (t0, t1, t2) = (s[c - 1], s[c], s[c + 1]);
            let at = j + 1 - c; // 0, 1 or 2 within the stencil
            let (mut w1, mut w2) = ([0.0; 3], [0.0; 3]);
            // The three-point rule of SPEC 3, with s in place of t: it never fails.
            let _ = Stencil::default().weights(&[t0, t1, t2], at, &mut w1, &mut w2);
            for comp in 0..3 {
                let f = [q[c - 1][comp], q[c][comp], q[c + 1][comp]];
                q1[j][comp] = w1[0] * f[0] + w1[1] * f[1] + w1[2] * f[2];
                q2[j][comp] = w2[0] * f[0] + w2[1] * f[1] + w2[2] * f[2];
            }
        }
    }
    Segment { points, s, q1, q2 }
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
        assert!(g.segments[0].points.len() >= 400, "refined");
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
