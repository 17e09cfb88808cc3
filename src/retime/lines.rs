//! A point's limits as lines in u = ṡ², where every limit is affine in (s̈, ṡ²) once the
//! wheels roll (torque, traction, lift: a robot without motors). Each end of the interval of
//! path accelerations is then the largest (lower) or least (upper) of a few lines, and the
//! largest u a point can pass is the top of a linear programme in one variable, found in
//! closed form: the passes' root finding is for the limits that are no lines (a motor's
//! voltage, with its term in √u).
//!
//! [`PointLines`] takes every point's lines once, before the passes, as toppra takes its
//! constraint coefficients.

/// A closed interval of path accelerations.
pub type Interval = (f64, f64);

/// Point k's lines into the buffer (false where its limits are not lines).
pub type PointLinesOf<'a> = &'a dyn Fn(usize, &mut Lines) -> bool;
/// The same for point k of segment `seg`: (seg, k, buffer).
pub type SegmentLinesOf<'a> = &'a dyn Fn(usize, usize, &mut Lines) -> bool;

/// A point's limits as lines in u = ṡ², each (value at u = 0, slope): the feasible path
/// accelerations are [max of `lower`, min of `upper`] for every u from `from` (where every
/// wheel the path turns rolls) to `to` (the speed limits, which are no lines).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Lines {
    /// The least u where the lines hold.
    pub from: f64,
    /// The largest u the speed limits allow (∞ without).
    pub to: f64,
    /// Lower ends of the accelerations.
    pub lower: Vec<(f64, f64)>,
    /// Upper ends.
    pub upper: Vec<(f64, f64)>,
}

impl Lines {
    /// The limit a·c ≤ d0 + d1·u as a line; where c = 0 it bounds u alone, and narrows the
    /// range [`Lines::from`, `Lines::to`] where the lines hold (below it, or above, the
    /// interval itself decides). False where it holds for no u at all.
    #[inline]
    pub fn push(&mut self, c: f64, (d0, d1): (f64, f64)) -> bool {
        let inv = 1.0 / c;
        if c > 0.0 {
            self.upper.push((d0 * inv, d1 * inv));
        } else if c < 0.0 {
            self.lower.push((d0 * inv, d1 * inv));
        } else if d1 < 0.0 {
            self.to = self.to.min(-d0 / d1);
        } else if d1 > 0.0 {
            self.from = self.from.max(-d0 / d1);
        } else {
            return d0 >= 0.0;
        }
        true
    }
}

impl Lines {
    /// Adds the lines of the next point, `next`, over an interval of length `d`: the
    /// acceleration a that leaves this point at u arrives there at v = u + 2·a·d, and each
    /// of its limits a ≤ h₀ + h₁·v (or ≥) is a ≤ (h₀ + h₁·u)/(1 − 2·d·h₁) here (the side
    /// flips where 1 − 2·d·h₁ < 0). False where one bounds u alone. The lines then hold
    /// where both points' do.
    pub fn arriving(&mut self, next: &Lines, d: f64) -> bool {
        for &(h0, h1) in &next.upper {
            if !self.push(1.0 - 2.0 * d * h1, (h0, h1)) {
                return false;
            }
        }
        for &(l0, l1) in &next.lower {
            if !self.push(2.0 * d * l1 - 1.0, (-l0, -l1)) {
                return false;
            }
        }
        self.from = self.from.max(next.from);
        true
    }
}

/// Every point's limits as [`Lines`] at the robot's aim (before any repair), taken once like
/// toppra's constraint coefficients; nothing for a robot whose limits are not all lines (a
/// motor).
pub struct PointLines {
    segments: Vec<SegmentLines>,
}

/// The lines of one segment's points, side by side.
struct SegmentLines {
    /// Every point's least u (NaN where its limits are not lines) and largest.
    from: Vec<f64>,
    to: Vec<f64>,
    /// Point k's lower lines are `all[ends[2k]..ends[2k + 1]]`, its upper ones
    /// `all[ends[2k + 1]..ends[2k + 2]]`.
    ends: Vec<u32>,
    all: Vec<(f64, f64)>,
}

impl PointLines {
    /// No lines at all: the robot's limits are not lines.
    pub fn none() -> PointLines {
        PointLines {
            segments: Vec::new(),
        }
    }

    /// Begins the next segment, of `points` points.
    pub fn start_segment(&mut self, points: usize) {
        let mut ends = Vec::with_capacity(2 * points + 1);
        ends.push(0u32);
        self.segments.push(SegmentLines {
            from: Vec::with_capacity(points),
            to: Vec::with_capacity(points),
            ends,
            all: Vec::new(),
        });
    }

    /// The current segment's next point: its lines where `are_lines` (its limits are lines),
    /// else only its largest u, `l.to`.
    pub fn push(&mut self, l: &Lines, are_lines: bool) {
        let Some(seg) = self.segments.last_mut() else {
            return;
        };
        // Every point has as many lines as the first, mostly.
        if are_lines && seg.all.capacity() == 0 {
            let points = seg.from.capacity();
            seg.all
                .reserve_exact(points * (l.lower.len() + l.upper.len()));
        }
        seg.from.push(if are_lines { l.from } else { f64::NAN });
        seg.to.push(l.to);
        for side in [&l.lower, &l.upper] {
            if are_lines {
                seg.all.extend_from_slice(side);
            }
            seg.ends
                .push(u32::try_from(seg.all.len()).unwrap_or(u32::MAX));
        }
    }

    /// Point `k` of segment `seg` into `l`; false when its limits are not lines.
    pub fn get(&self, seg: usize, k: usize, l: &mut Lines) -> bool {
        let Some(SegmentLines {
            from,
            to,
            ends,
            all,
        }) = self.segments.get(seg)
        else {
            return false;
        };
        if from[k].is_nan() {
            return false;
        }
        let [a, b, c] = [ends[2 * k], ends[2 * k + 1], ends[2 * k + 2]].map(|e| e as usize);
        (l.from, l.to) = (from[k], to[k]);
        l.lower.clear();
        l.lower.extend_from_slice(&all[a..b]);
        l.upper.clear();
        l.upper.extend_from_slice(&all[b..c]);
        true
    }
}

/// The lines' interval at `u`: the largest lower end and the least upper end.
pub fn ends(lines: &Lines, u: f64) -> Interval {
    let lo = lines
        .lower
        .iter()
        .fold(f64::NEG_INFINITY, |lo, &(v, s)| lo.max(v + s * u));
    let hi = lines
        .upper
        .iter()
        .fold(f64::INFINITY, |hi, &(v, s)| hi.min(v + s * u));
    (lo, hi)
}

/// The largest u in [`lines.from`, `top`] where every lower end is at most every upper end;
/// `None` when there is none (the bound is lower, where the lines do not hold).
///
/// g(u) = max lower(u) − min upper(u) is convex and piecewise linear, so Newton's steps from
/// `top` never pass its largest root and land on it after as many steps as pieces they cross
/// (mostly one or two).
pub fn highest(lines: &Lines, top: f64) -> Option<f64> {
    let at = |u: f64| {
        let (mut lo, mut lo_slope) = (f64::NEG_INFINITY, 0.0);
        for &(v, s) in &lines.lower {
            let x = v + s * u;
            if x > lo {
                (lo, lo_slope) = (x, s);
            }
        }
        let (mut hi, mut hi_slope) = (f64::INFINITY, 0.0);
        for &(v, s) in &lines.upper {
            let x = v + s * u;
            if x < hi {
                (hi, hi_slope) = (x, s);
            }
        }
        (lo - hi, lo_slope - hi_slope)
    };
    let mut u = top;
    for _ in 0..16 {
        let (g, slope) = at(u);
        if g <= 0.0 {
            break;
        }
        if slope.is_nan() || slope <= 0.0 {
            return None;
        }
        let next = u - g / slope;
        if next.is_nan() || next >= u {
            break;
        }
        u = next;
        if u < lines.from {
            return None;
        }
    }
    (u >= lines.from).then_some(u)
}

#[cfg(test)]
mod tests {
    use super::super::bounds::Bounds;
    use super::super::bounds::tests::{eight, kiwi};
    use super::*;
    use crate::drive::limits::WheelLimits;
    use crate::drive::{Dynamics, Kinematics, PathTerms, STANDSTILL};
    use crate::model::Convention;

    /// Where they hold, the lines give the interval's ends (torque with rolling resistance on
    /// the load, traction, lift; a tightened point too), and `highest` is the largest u with
    /// room for an acceleration that reaches the next bound: a finer scan finds none above.
    #[test]
    fn lines_are_the_interval_and_highest_is_its_top() {
        let robot = kiwi(
            "rolling_resistance: 0.02\ncom_height: 0.08\nwheel_friction: 0.7\n",
            ", max_speed: 40",
        );
        let kinematics = Kinematics::new(&robot, Convention::Corrected);
        let dynamics = Dynamics::new(&robot, Convention::Corrected, STANDSTILL).unwrap();
        let bounds = Bounds::new(WheelLimits::of(&robot), Some(&dynamics), 0.01);
        let mut terms = vec![PathTerms::default(); 3];
        let mut l = Lines::default();
        let (mut checked, mut below_cap) = (0, 0);
        // At j = 0 the path accelerates along x alone, which moves no load onto the wheel on
        // the y axis (exactly 0 since the pseudo-inverses are QR's): a lift bound on u alone,
        // which narrows the lines' range instead of being one.
        for j in 0..40 {
            let x = f64::from(j);
            let (pose, q1, q2) = (
                [0.1 * x, 0.0, 0.3 * x],
                [(0.7 * x).cos(), (0.7 * x).sin(), 1.5 * (0.3 * x).sin()],
                [
                    -0.8 * (0.5 * x).sin(),
                    1.1 * (0.9 * x).cos(),
                    2.0 * (0.4 * x).cos(),
                ],
            );
            dynamics.path_terms(&kinematics, pose, (q1, q2), &mut terms);
            for tighten in [1.0, 0.93] {
                assert!(bounds.lines(&terms, tighten, &mut l));
                for f in [1.0, 1.5, 3.0, 10.0, 100.0] {
                    let u = l.from * f;
                    if u >= l.to {
                        continue;
                    }
                    let Some(exact) = bounds.interval(&terms, u, tighten) else {
                        continue;
                    };
                    let (lo, hi) = ends(&l, u);
                    let scale = 1.0 + exact.0.abs().max(exact.1.abs());
                    assert!((lo - exact.0).abs() <= 1e-12 * scale, "{lo} {exact:?}");
                    assert!((hi - exact.1).abs() <= 1e-12 * scale, "{hi} {exact:?}");
                    checked += 1;
                }
                // The top for braking over 0.01 to a next bound of half the speed cap.
                let (d, next) = (0.01, 0.5 * l.to);
                let mut lp = l.clone();
                lp.lower.push((0.0, -1.0 / (2.0 * d)));
                lp.upper.push((next / (2.0 * d), -1.0 / (2.0 * d)));
                let room = |u: f64| {
                    let (lo, hi) = ends(&lp, u);
                    hi - lo
                };
                if let Some(top) = highest(&lp, l.to) {
                    assert!(room(top) >= -1e-9 * (1.0 + top));
                    if top < l.to {
                        below_cap += 1;
                        assert!((1..=100).all(|i| room(top * (1.0 + 1e-6 * f64::from(i))) < 0.0));
                    }
                    checked += 1;
                }
            }
        }
        assert!(checked > 300 && below_cap > 20, "{checked} {below_cap}");
    }

    /// The lines taken once for every point are each point's own (`Bounds::lines` at the
    /// aim); a robot with a motor has none.
    #[test]
    fn every_point_keeps_its_own_lines_and_a_motor_has_none() {
        use super::super::problem::Problem;
        let poses = eight(60, 0.3);
        let robot = kiwi("wheel_friction: 0.7\n", ", max_speed: 40");
        let p = Problem::new(&robot, &poses).unwrap();
        let bounds = Bounds::new(WheelLimits::of(&robot), p.dynamics.as_ref(), 0.01);
        let all = PointLines::new(&p.terms, &bounds);
        let (mut got, mut want) = (Lines::default(), Lines::default());
        let mut points = 0;
        for seg in 0..p.terms.segments() {
            for k in 0..p.terms.points(seg).len() {
                assert!(bounds.lines(p.terms.point(seg, k), 1.0, &mut want));
                assert!(all.get(seg, k, &mut got), "point {k} of segment {seg}");
                assert_eq!(got, want);
                points += 1;
            }
        }
        assert!(points > 60, "{points}");
        let robot = kiwi(
            "wheel_friction: 0.7\nmotor: {type: neo550, gear_ratio: 20}\n",
            ", max_speed: 40",
        );
        let p = Problem::new(&robot, &poses).unwrap();
        let bounds = Bounds::new(WheelLimits::of(&robot), p.dynamics.as_ref(), 0.01);
        assert!(!PointLines::new(&p.terms, &bounds).get(0, 0, &mut got));
    }
}
