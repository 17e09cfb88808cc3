//! The path as a grid in its arc length s over (x, y, ρ·φ), ρ = max_i R_i, so that a spin in
//! place has a length too: repeated poses dropped, split into rest-to-rest segments at every
//! reversal (a cusp, where the direction of travel turns by more than 90°), with q'(s) and
//! q''(s) at every point from the quadratic through its neighbours (SPEC 3's rule in s).

use crate::path::Stencil;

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
    /// The input index of each kept pose.
    pub input: Vec<usize>,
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
        let mut segments = Vec::new();
        let mut start = 0;
        for k in 1..kept.len() - 1 {
            let (a, b) = (
                chord(kept[k - 1], kept[k], rho),
                chord(kept[k], kept[k + 1], rho),
            );
            if a[0] * b[0] + a[1] * b[1] + a[2] * b[2] < 0.0 {
                segments.push(segment(&kept, start, k, rho));
                start = k;
            }
        }
        segments.push(segment(&kept, start, kept.len() - 1, rho));
        Some(Grid {
            poses: kept,
            input,
            segments,
        })
    }
}

/// The segment of points `first..=last`.
fn segment(poses: &[[f64; 3]], first: usize, last: usize, rho: f64) -> Segment {
    let points: Vec<usize> = (first..=last).collect();
    let mut s = vec![0.0];
    for k in first..last {
        let step = norm(chord(poses[k], poses[k + 1], rho));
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
        assert_eq!(g.input, [0, 1, 2, 4, 5]);
        assert_eq!(g.segments.len(), 2);
        assert_eq!(g.segments[0].points, [0, 1, 2]);
        assert_eq!(g.segments[1].points, [2, 3, 4]);
        assert_eq!(g.segments[1].q1[0], [-1.0, 0.0, 0.0]);
        // A spin in place has length ρ·Δφ.
        let spin = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 2.0]];
        let g = Grid::new(&spin, 0.3).unwrap();
        assert!((g.segments[0].s[2] - 0.6).abs() < 1e-15);
        assert!((g.segments[0].q1[1][2] - 1.0 / 0.3).abs() < 1e-12);
    }
}
