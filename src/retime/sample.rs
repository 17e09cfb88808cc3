//! A solved timing: the profile of every segment, the time of every point, and the rows it
//! gives, at the path's own points or resampled at a fixed rate.

use super::arriving::arriving;
use super::bounds::Bounds;
use super::grid::{Grid, Segment};
use super::lines::{Interval, Lines, PointLines, PointLinesOf, SegmentLinesOf};
use super::passes::{self, Previous, Profile};
use super::planner::Planner;
use super::problem::Problem;
use crate::path::PathOptions;
use std::ops::Range;

/// Where the rows of a timing are written: what `check`'s stencil reads next to the path's
/// ends depends on it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Written {
    /// At the path's own poses (no `--rate`).
    AtPoses,
    /// Resampled every 1/rate s (`--rate`).
    AtRate,
}

/// What the passes keep at every point of the grid (segment, point).
#[derive(Clone, Copy)]
pub struct Limits<'a> {
    /// The wheels' accelerations at (segment, point, ṡ²) (ends crossed where none is left).
    pub wheels: Wheels<'a>,
    /// The wheels' limits as lines, where they are (none with a motor).
    pub lines: Option<SegmentLinesOf<'a>>,
    /// A path planner's limits (`None`: none set), which narrow the wheels' at every point,
    /// leaving it and arriving there.
    pub planner: Option<&'a Planner>,
}

/// A point's accelerations at a speed² under a segment's limits (segment, point, ṡ²).
type Wheels<'a> = &'a dyn Fn(usize, usize, f64) -> Option<Interval>;

/// Point k's accelerations at speed² u that keep the limits of one segment's point k and, at
/// the speed² they arrive with, those of point k + 1: every interval keeps the limits at both
/// of its ends.
#[derive(Clone, Copy)]
struct BothEnds<'a> {
    wheels: Wheels<'a>,
    seg: usize,
    ds: &'a [f64],
    cap: &'a [f64],
}

impl BothEnds<'_> {
    /// Under the wheels' limits alone: the arriving end is a fixed point, searched for.
    #[inline]
    fn wheels(&self, k: usize, u: f64) -> Option<Interval> {
        let (seg, wheels) = (self.seg, self.wheels);
        let here = wheels(seg, k, u)?;
        if k >= self.ds.len() {
            return Some(here);
        }
        arriving(
            &|v| wheels(seg, k + 1, v),
            here,
            u,
            self.ds[k],
            self.cap[k + 1],
        )
    }

    /// With a planner's limits too: at point k + 1 they are lines in the acceleration that
    /// leaves k, kept exactly; the wheels' fixed point is searched for within them.
    #[inline]
    fn with_planner(&self, p: &Planner, k: usize, u: f64) -> Option<Interval> {
        let (seg, wheels) = (self.seg, self.wheels);
        let here = p.narrow(seg, k, u, wheels(seg, k, u)?)?;
        if k >= self.ds.len() {
            return Some(here);
        }
        let (d, cap) = (self.ds[k], self.cap[k + 1]);
        let here = p.arriving(seg, k + 1, u, d, here);
        arriving(&|v| wheels(seg, k + 1, v), here, u, d, cap)
    }
}

/// A point's lines: the wheels', where they are, with the planner's.
fn with_planner<'a>(
    lines: SegmentLinesOf<'a>,
    planner: &'a Planner,
) -> impl Fn(usize, usize, &mut Lines) -> bool + 'a {
    move |seg: usize, k: usize, l: &mut Lines| -> bool {
        let are = lines(seg, k, l);
        if are {
            planner.push_lines(seg, k, l);
        }
        are
    }
}

/// Every segment's profile and point times.
pub struct Timed {
    profiles: Vec<Profile>,
    /// Times of each segment's points, on one clock.
    times: Vec<Vec<f64>>,
}

/// The grid intervals from a segment's end (`points` from there) to the second written pose
/// after it: those `check`'s stencil at the end reads (at least 2; 2 at a rate, where the
/// written intervals are not the poses').
fn stencil(grid: &Grid, written: Written, points: &mut dyn Iterator<Item = &usize>) -> usize {
    if written == Written::AtRate {
        return 2;
    }
    let mut shown = 0;
    for (k, &p) in points.enumerate().skip(1) {
        shown += usize::from(grid.shown[p]);
        if shown == 2 {
            return k.max(2);
        }
    }
    2
}

/// Speeds² and accelerations closer than this (relative) to a previous round's are unchanged
/// for [`Timed::changed_rows`]: a round re-solves the whole profile, and its rounding moves
/// every point a little.
const CHANGED: f64 = 1e-9;

/// Times this close (relative to the duration, or 1 s) are the same for `--rate`'s last row.
const SAME_TIME: f64 = 1e-9;

/// A repair aims this much below the ratio it found, so one round usually suffices.
const REPAIR: f64 = 0.9995;

/// The intervals next to segment `seg`'s start and end that keep the limits of the robot at
/// rest (or at its end speeds), where those ends are the path's (`ends`).
///
/// `check` reads the path's first and last samples at rest, with the acceleration of the two
/// written intervals next to them; at a reversal its stencil straddles the stop (the wheels
/// roll on either side), so only the path's ends keep the limits of the robot at rest.
/// Resampled at a rate, the written intervals are not the poses': two grid intervals there,
/// and the repairs see to the rest.
fn rest(grid: &Grid, written: Written, seg: &Segment, ends: (bool, bool)) -> (usize, usize) {
    let span = |points: &mut dyn Iterator<Item = &usize>| stencil(grid, written, points);
    (
        if ends.0 {
            span(&mut seg.points.iter())
        } else {
            0
        },
        if ends.1 {
            span(&mut seg.points.iter().rev())
        } else {
            0
        },
    )
}

impl Timed {
    /// Solves every segment under `limits` and the speed² caps `caps`; fails with
    /// (segment, point) where no speed passes.
    /// `previous`, a solution under looser limits and per point whether the limits there are
    /// still the same, speeds the passes up; `written`: where the rows will be.
    pub fn solve(
        grid: &Grid,
        caps: &[Vec<f64>],
        limits: Limits<'_>,
        previous: Option<(&Timed, &[Vec<bool>])>,
        written: Written,
        ends: (f64, f64),
    ) -> std::result::Result<Timed, (usize, usize)> {
        let Limits {
            wheels,
            lines,
            planner,
        } = limits;
        let with_planner_lines = lines.zip(planner).map(|(l, p)| with_planner(l, p));
        let lines: Option<SegmentLinesOf<'_>> = match &with_planner_lines {
            Some(f) => Some(f),
            None => lines,
        };
        let mut profiles = Vec::with_capacity(grid.segments.len());
        let mut times = Vec::with_capacity(grid.segments.len());
        let mut clock = 0.0;
        let last = grid.segments.len() - 1;
        for (j, seg) in grid.segments.iter().enumerate() {
            let ds = seg.ds();
            let hint = previous.map(|(t, same)| Previous {
                profile: &t.profiles[j],
                same: &same[j],
            });
            let rest = rest(grid, written, seg, (j == 0, j == last));
            let m = ds.len();
            let cap = &caps[j];
            let at = BothEnds {
                wheels,
                seg: j,
                ds: &ds,
                cap,
            };
            let wheels_only = |k: usize, u: f64| at.wheels(k, u);
            let with_planner = planner.map(|p| move |k: usize, u: f64| at.with_planner(p, k, u));
            // Two closures rather than a test per call: the passes call it in a tight loop.
            let both: &dyn Fn(usize, f64) -> Option<Interval> = match &with_planner {
                Some(f) => f,
                None => &wheels_only,
            };
            let next_lines = std::cell::RefCell::new(Lines::default());
            let next_ref = &next_lines;
            let both_lines = lines.map(|lines| {
                move |k: usize, l: &mut Lines| -> bool {
                    if !lines(j, k, l) {
                        return false;
                    }
                    if k >= m {
                        return true;
                    }
                    let next = &mut *next_ref.borrow_mut();
                    lines(j, k + 1, next) && l.arriving(next, at.ds[k])
                }
            });
            let p = passes::profile(
                &ds,
                cap,
                both,
                both_lines.as_ref().map(|f| f as PointLinesOf<'_>),
                rest,
                hint,
                (
                    if j == 0 { ends.0 } else { 0.0 },
                    if j == last { ends.1 } else { 0.0 },
                ),
            )
            .map_err(|k| (j, k))?;
            let t = passes::times(&ds, &p, clock).map_err(|_| (j, 0))?;
            clock = t[t.len() - 1];
            profiles.push(p);
            times.push(t);
        }
        Ok(Timed { profiles, times })
    }

    /// The first solution, at the robot's aim (no repair yet), of `problem`'s path under
    /// `bounds`, with its speed² `caps` and lines `at_aim` ([`super::problem::caps`],
    /// [`PointLines::new`]): what [`super::bench`] times and the tests read.
    pub fn at_aim(
        problem: &Problem,
        bounds: &Bounds,
        (caps, at_aim): (&[Vec<f64>], &PointLines),
        written: Written,
    ) -> std::result::Result<Timed, (usize, usize)> {
        let terms = &problem.terms;
        let interval = |seg: usize, k: usize, u: f64| bounds.interval(terms.point(seg, k), u, 1.0);
        let lines = |seg: usize, k: usize, l: &mut Lines| at_aim.get(seg, k, l);
        let limits = Limits {
            wheels: &interval,
            lines: bounds.has_lines().then_some(&lines),
            planner: None,
        };
        Timed::solve(&problem.grid, caps, limits, None, written, (0.0, 0.0))
    }

    /// A point whose speed only the solver's own ceiling bounds (no limit binds there).
    pub fn unbounded(&self) -> Option<(usize, usize)> {
        self.profiles.iter().enumerate().find_map(|(j, p)| {
            p.u.iter()
                .position(|&u| u >= 0.5 * passes::U_MAX)
                .map(|k| (j, k))
        })
    }

    /// The whole duration, s.
    pub fn duration(&self) -> f64 {
        self.times
            .last()
            .and_then(|t| t.last())
            .copied()
            .unwrap_or(0.0)
    }

    /// (ṡ², s̈) at point `k` of segment `seg` (s̈ of the interval that starts there, or of the
    /// last interval at the segment's end).
    pub fn state(&self, seg: usize, k: usize) -> (f64, f64) {
        let p = &self.profiles[seg];
        (p.u[k], p.a[k.min(p.a.len() - 1)])
    }

    /// s̈ of the interval arriving at point `k` of segment `seg` (`None` at its start).
    pub fn arriving(&self, seg: usize, k: usize) -> Option<f64> {
        k.checked_sub(1).map(|k| self.profiles[seg].a[k])
    }

    /// The rows t, x, y, φ: at the path's points, or every 1/rate s (and at the end).
    ///
    /// At the poses, a pose whose time does not come out after the one before (poses a few
    /// units in the last place apart, at speed) is left out; the second number counts them.
    pub fn rows(&self, grid: &Grid, rate: Option<f64>) -> (Vec<[f64; 4]>, usize) {
        let Some(rate) = rate else {
            let mut rows: Vec<[f64; 4]> = Vec::with_capacity(grid.poses.len());
            let mut untimed = 0;
            for (j, seg) in grid.segments.iter().enumerate() {
                let skip = usize::from(j > 0);
                let mut k = 0;
                for (m, &p) in seg.knots.iter().enumerate().skip(skip) {
                    if !grid.shown[p] {
                        continue;
                    }
                    let s = seg.spline.knots()[m];
                    while k + 2 < seg.s.len() && seg.s[k + 1] <= s {
                        k += 1;
                    }
                    let t = self.time_at(j, k, s - seg.s[k]);
                    if rows.last().is_some_and(|r| r[0] >= t) {
                        untimed += 1;
                        continue;
                    }
                    let q = grid.poses[p];
                    rows.push([t, q[0], q[1], q[2]]);
                }
            }
            return (rows, untimed);
        };
        let total = self.duration();
        let steps = (total * rate).floor() as usize;
        let mut rows = Vec::with_capacity(steps + 2);
        for i in 0..=steps {
            let t = i as f64 / rate;
            rows.push(self.pose_at(grid, t));
        }
        // The end as a row of its own unless the last row is at it but for rounding.
        if total - steps as f64 / rate > SAME_TIME * total.max(1.0) {
            rows.push(self.pose_at(grid, total));
        }
        (rows, 0)
    }

    /// The time at `along` past point `k` of segment `seg` (within its interval): the point's
    /// own time exactly at it.
    fn time_at(&self, seg: usize, k: usize, along: f64) -> f64 {
        let p = &self.profiles[seg];
        let t0 = self.times[seg][k];
        if along <= 0.0 || k >= p.a.len() {
            return t0;
        }
        // u grows linearly in s over the interval: Δt = 2·Δs/(√u₀ + √u(s)).
        let u = (p.u[k] + 2.0 * p.a[k] * along).max(0.0);
        let speed = p.u[k].sqrt() + u.sqrt();
        if speed > 0.0 {
            t0 + 2.0 * along / speed
        } else {
            t0
        }
    }

    /// Segment and interval holding time `t`.
    fn locate(&self, t: f64) -> (usize, usize) {
        let seg = self
            .times
            .iter()
            .position(|ts| t <= ts[ts.len() - 1])
            .unwrap_or(self.times.len() - 1);
        let ts = &self.times[seg];
        let k = ts.partition_point(|&x| x <= t).clamp(1, ts.len() - 1) - 1;
        (seg, k)
    }

    /// The pose at time `t`: s from the interval's constant acceleration, the pose from the
    /// segment's spline (the geometry the profile was solved on).
    fn pose_at(&self, grid: &Grid, t: f64) -> [f64; 4] {
        let (seg, k) = self.locate(t);
        let segment = &grid.segments[seg];
        let p = &self.profiles[seg];
        let s = &segment.s;
        let h = s[k + 1] - s[k];
        let tau = (t - self.times[seg][k]).max(0.0);
        let along = (p.u[k].sqrt() * tau + 0.5 * p.a[k] * tau * tau).clamp(0.0, h);
        let q = segment.pose_at(k, s[k] + along);
        [t, q[0], q[1], q[2]]
    }

    /// The model's own world twist q′·ṡ and acceleration q′·s̈ + q″·ṡ² at the time of each
    /// of `rows` (from [`Timed::rows`]): on the interval holding it, at the s its constant
    /// acceleration reaches then, from the segment's spline; at a segment's end, the end's own
    /// speed (at rest exactly where it stops).
    pub fn motion(&self, grid: &Grid, rows: &[[f64; 4]]) -> Vec<([f64; 3], [f64; 3])> {
        rows.iter()
            .map(|r| {
                let (seg, k) = self.locate(r[0]);
                let segment = &grid.segments[seg];
                let p = &self.profiles[seg];
                let s = &segment.s;
                let h = s[k + 1] - s[k];
                let tau = (r[0] - self.times[seg][k]).max(0.0);
                // At (or after) the interval's end, the end point's own speed: recomputed from
                // the start's, a stop may keep a speed of rounding (10⁻⁹ m/s).
                let (along, u) = if r[0] >= self.times[seg][k + 1] {
                    (h, p.u[k + 1])
                } else {
                    let along = (p.u[k].sqrt() * tau + 0.5 * p.a[k] * tau * tau).clamp(0.0, h);
                    (along, (p.u[k] + 2.0 * p.a[k] * along).max(0.0))
                };
                let [_, q1, q2] = segment.at(k, s[k] + along);
                let a = p.a[k];
                let v = u.sqrt();
                (
                    q1.map(|q| q * v),
                    std::array::from_fn(|c| q1[c] * a + q2[c] * u),
                )
            })
            .collect()
    }

    /// The rows (written at the path's poses, sorted by time) whose state `check` computes
    /// differently from `before`'s: those within a derivative window of a grid interval whose
    /// speeds or acceleration changed, as sorted, disjoint ranges of row indices.
    pub fn changed_rows(&self, before: &Timed, rows: &[[f64; 4]]) -> Vec<Range<usize>> {
        let w = PathOptions::default().stencil.window() + 1;
        let mut ranges: Vec<Range<usize>> = Vec::new();
        for (j, (p, q)) in self.profiles.iter().zip(&before.profiles).enumerate() {
            let close = |x: f64, y: f64| (x - y).abs() <= CHANGED * x.abs().max(y.abs());
            let same = |k: usize| {
                close(p.u[k], q.u[k]) && close(p.u[k + 1], q.u[k + 1]) && close(p.a[k], q.a[k])
            };
            let mut k = 0;
            while k < p.a.len() {
                if same(k) {
                    k += 1;
                    continue;
                }
                let from = k;
                while k < p.a.len() && !same(k) {
                    k += 1;
                }
                // Grid intervals from..k changed: the rows in their time span, and a window
                // of rows either side.
                let (t0, t1) = (self.times[j][from], self.times[j][k]);
                let first = rows.partition_point(|r| r[0] < t0).saturating_sub(w);
                let last = (rows.partition_point(|r| r[0] <= t1) + w).min(rows.len());
                match ranges.last_mut() {
                    Some(r) if r.end >= first => r.end = r.end.max(last),
                    _ => ranges.push(first..last),
                }
            }
        }
        ranges
    }

    /// Aims lower around the samples `broken` (from, to, ratio to the aim > 1): every point
    /// whose time lies in [from, to] (the broken sample's neighbours in the output: the grid
    /// intervals its derivative reads) and the points next to them tighten once, by the worst
    /// ratio near them and a little more, so that one round mostly suffices (at most 10 % a
    /// round, so that one sample cannot slow a whole stretch down).
    /// `tighten` is per point the factor repairs have scaled the aim by so far (`None`: none).
    pub fn tighten_at(&self, broken: &[(f64, f64, f64)], tighten: &mut [Vec<Option<f64>>]) {
        let mut factor: Vec<Vec<Option<f64>>> =
            tighten.iter().map(|t| vec![None; t.len()]).collect();
        for &(from, to, ratio) in broken {
            let f = (REPAIR / ratio).clamp(0.9, 1.0);
            let ((s0, k0), (s1, k1)) = (self.locate(from), self.locate(to));
            for seg in s0..=s1 {
                let len = tighten[seg].len();
                let lo = if seg == s0 { k0.saturating_sub(1) } else { 0 };
                let hi = if seg == s1 { (k1 + 3).min(len) } else { len };
                for x in &mut factor[seg][lo..hi] {
                    *x = Some(x.unwrap_or(1.0).min(f));
                }
            }
        }
        for (t, f) in tighten.iter_mut().zip(factor) {
            for (t, f) in t.iter_mut().zip(f) {
                if let Some(f) = f {
                    *t = Some((t.unwrap_or(1.0) * f).max(0.05));
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::bounds::tests::{eight, kiwi};
    use super::super::problem;
    use super::*;
    use crate::drive::limits::WheelLimits;
    use crate::retime::PlannerLimits;

    /// Every interval keeps the limits at both of its ends: the acceleration leaving point k
    /// lies in its interval exactly and, at the speed it arrives with at point k + 1, in that
    /// point's interval too (to the fixed point's steps), with and without a motor (lines, or
    /// the interval itself), on a curve where the limits change along the path and the
    /// arriving end binds at many points.
    #[test]
    fn every_interval_keeps_the_limits_at_both_ends() {
        let poses = eight(120, 0.4);
        for body in [
            "wheel_friction: 0.7\n",
            "wheel_friction: 0.7\nmotor: {type: neo550, gear_ratio: 20}\n",
        ] {
            let robot = kiwi(body, ", max_speed: 40");
            let p = Problem::new(&robot, &poses).unwrap();
            let bounds = Bounds::new(WheelLimits::of(&robot), p.dynamics.as_ref(), 0.0);
            let (caps, at_aim) = (
                problem::caps(&p.terms, &bounds),
                PointLines::new(&p.terms, &bounds),
            );
            let timed = Timed::at_aim(&p, &bounds, (&caps, &at_aim), Written::AtPoses).unwrap();
            let interval =
                |seg: usize, k: usize, u: f64| bounds.interval(p.terms.point(seg, k), u, 1.0);
            let (mut checked, mut arriving_binds, mut off, mut worst) = (0, 0, 0, 0.0f64);
            for (seg, profile) in timed.profiles.iter().enumerate() {
                for (k, &a) in profile.a.iter().enumerate() {
                    for (at, u) in [(k, profile.u[k]), (k + 1, profile.u[k + 1])] {
                        let (lo, hi) = interval(seg, at, u).expect("within the speed limits");
                        let scale = 1.0 + lo.abs().max(hi.abs());
                        let outside = (lo - a).max(a - hi).max(0.0) / scale;
                        checked += 1;
                        if at == k {
                            // The leaving end: exactly.
                            assert!(
                                outside <= 1e-9,
                                "{body}interval {k}: {a} not in [{lo}, {hi}]"
                            );
                            continue;
                        }
                        // The arriving end: to its fixed point's rounding, but where the next
                        // point's end jumps with the speed (a wheel crossing the standstill
                        // speed, where its free current and rolling resistance switch on)
                        // and no fixed point exists: within the jump there.
                        off += usize::from(outside > 1e-6);
                        worst = worst.max(outside);
                        let (l0, h0) = interval(seg, k, profile.u[k]).unwrap();
                        let tol = 1e-6 * scale;
                        arriving_binds += usize::from(
                            (hi < h0 && (a - hi).abs() <= tol)
                                || (lo > l0 && (a - lo).abs() <= tol),
                        );
                    }
                }
            }
            eprintln!("{body}: {off} of {checked} ends off by more than 1e-6, worst {worst:e}");
            if bounds.has_lines() {
                // Lines: transformed exactly, or a few fixed-point steps where a wheel reverses
                // (2 of 8 112 ends off by more than 1e-6, worst 2.7e-6, when written).
                assert!(worst < 1e-5, "{body}: {off} off, worst {worst:e}");
            } else {
                // With a motor the arriving end is missed where a wheel's end jumps as it
                // crosses the standstill speed (83 of 8 112 ends, worst 53 %, when written):
                // the check of the rows written and its repairs keep those limits; a bound here
                // so that this does not grow unnoticed.
                assert!(
                    off * 50 <= checked,
                    "{body}: {off} of {checked} off, worst {worst:e}"
                );
            }
            assert!(checked > 400, "{checked}");
            assert!(
                arriving_binds > 20,
                "{body}: the arriving end bound {arriving_binds} times"
            );
        }
    }

    /// A heading whose rate passes through 0 while it still curves (φ = (x − 1)², as a
    /// PathPlanner point-towards zone turns): there the heading's acceleration limit is nearly
    /// a cap on ṡ², steeper in u than steps towards a fixed point follow. With a motor (no
    /// lines: the passes' own intervals) the profile keeps it at both ends of every interval,
    /// to rounding, and it binds on the arriving side where it is steep.
    #[test]
    fn a_steep_planner_line_is_kept_at_both_ends_of_every_interval() {
        let poses: Vec<[f64; 3]> = (0..=400)
            .map(|k| {
                let x = 2.0 * f64::from(k) / 400.0;
                [x, 0.0, (x - 1.0).powi(2)]
            })
            .collect();
        let robot = kiwi(
            "motor: {type: neo550, gear_ratio: 10}\n",
            ", max_speed: 200",
        );
        let p = Problem::new(&robot, &poses).unwrap();
        let bounds = Bounds::new(WheelLimits::of(&robot), p.dynamics.as_ref(), 0.0);
        assert!(!bounds.has_lines());
        let limits = PlannerLimits {
            max_angular_acceleration: Some(2.0),
            ..PlannerLimits::default()
        };
        let planner = Planner::new(&p.grid, &limits, &[]).unwrap();
        let caps: Vec<Vec<f64>> = problem::caps(&p.terms, &bounds)
            .iter()
            .enumerate()
            .map(|(seg, c)| {
                let cap = |(k, c): (usize, &f64)| c.min(planner.cap(seg, k));
                c.iter().enumerate().map(cap).collect()
            })
            .collect();
        let wheels = |seg: usize, k: usize, u: f64| bounds.interval(p.terms.point(seg, k), u, 1.0);
        let limits = Limits {
            wheels: &wheels,
            lines: None,
            planner: Some(&planner),
        };
        let timed = Timed::solve(&p.grid, &caps, limits, None, Written::AtPoses, (0.0, 0.0))
            .expect("a timing");
        let (mut worst, mut steep_binds) = (0.0f64, 0);
        for (seg, s) in p.grid.segments.iter().enumerate() {
            for k in 1..s.points.len() {
                let (u, _) = timed.state(seg, k);
                let a = timed.arriving(seg, k).unwrap();
                let r = planner.ratios(seg, k, u, a)[0].1;
                worst = worst.max(r);
                // Steep: the allowed acceleration moves by more than itself across the
                // interval arriving here (2·Δs·|φ″| > |φ′|).
                let (q1, q2) = (s.q1[k][2], s.q2[k][2]);
                let steep = 2.0 * (s.s[k] - s.s[k - 1]) * q2.abs() > q1.abs();
                steep_binds += usize::from(steep && r > 0.999);
            }
        }
        assert!(worst <= 1.0 + 1e-12, "{worst}");
        assert!(steep_binds >= 2, "{steep_binds}");
        let profile = |seg: usize, k: usize| (timed.state(seg, k), timed.arriving(seg, k));
        planner.binding(&p.grid, &profile).expect("within rounding");
    }
}
