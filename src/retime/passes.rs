//! The time-optimal speed profile on a grid of path points, by reachability (TOPP-RA, Pham &
//! Pham 2018) in its simplest form: the path acceleration is constant between grid points, so
//! u = ṡ² changes by 2·a·Δs over each interval.
//!
//! A backward pass finds at every point the largest u from which the robot can still brake to
//! rest at the end (the controllable set [0, c_k]); a forward pass then accelerates as hard as
//! the limits and c allow. Both passes are linear in the number of points. A point's bound is
//! the largest root of its slack (how much room the limits leave for an acceleration that
//! reaches the next point's set), found from both sides of a bracket: where every limit is
//! linear in (s̈, ṡ²) the slack is piecewise linear and concave in u, so a chord lands on the
//! feasible side and the line through two feasible points beyond the root, and a point costs a
//! handful of evaluations; bisection takes over where the voltage's √u term or the standstill
//! rule bends it the other way. Where the limits are lines in u (no motor, every wheel rolling:
//! [`super::lines`]) the bound is the top of a small linear programme instead, found in closed
//! form, and the forward pass reads the interval off the same lines. A round of repair re-uses
//! the previous solution wherever a point's limits and the bound after it are unchanged.

use super::lines::{Interval, Lines, PointLinesOf, ends, highest};
use crate::error::{Error, Result};
use crate::tolerance;

/// Root-finding steps for a point's largest u at most (bisection every third step).
const STEPS: usize = 200;
/// A point's largest u is found to this relative accuracy.
const TOLERANCE: f64 = tolerance::SOLVED;
/// A secant step this small (relative) has settled; its root is taken [`GUARD`] lower, so
/// that the step's own error and rounding leave it on the feasible side.
const SETTLED: f64 = tolerance::SECANT_SETTLED;
/// See [`SETTLED`]; the lines' top is taken as much lower, for their rounding.
const GUARD: f64 = tolerance::ROUNDING_GUARD;
/// The second point of the secant on the interval's width below a braking root that left no
/// room (relative): close, since the maximum velocity curve is mostly just below it.
const WIDTH_PROBE: f64 = 1e-6;
/// Below a guessed root that failed, the bracketed search starts this much lower (relative),
/// where it is mostly feasible.
const BELOW_GUESS: f64 = 1e-8;
/// The bracketed search's least first step in u, where the next point is at rest and its
/// braking gives no scale.
const LEAST_STEP: f64 = 1e-12;
/// The largest u considered: ṡ ≤ 10⁶ m/s.
pub const U_MAX: f64 = 1e12;

/// The profile: u = ṡ² at every point and the acceleration a on every interval.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// ṡ² at each point.
    pub u: Vec<f64>,
    /// s̈ on each interval (one fewer).
    pub a: Vec<f64>,
    /// The controllable set's bound c_k at each point (the backward pass).
    pub c: Vec<f64>,
}

/// The fastest rest-to-rest profile over points with spacings `ds`, where `interval(k, u)`
/// gives the feasible accelerations at point k for speed² u (ends crossed when there are none:
/// see [`super::bounds::Bounds::interval`]), and `cap[k]` bounds u there. `rest` (≥ 2) is the
/// number of intervals next to each end that keep the limits of the robot at rest there too.
/// Fails with the index of a point that no speed can pass. `previous`, a solution under looser
/// limits, gives upper bounds that are tried first: where one still holds, it is the answer,
/// and where the limits and the bound after a point are still the same, the point's bound and
/// step are the same without a test, so a round of local repair costs little outside what it
/// changed.
///
/// `lines(k, l)`, where it fills `l` and says so, gives point k's interval as lines in u
/// ([`Lines`]): the bound
/// there is then the solution of a small linear programme in closed form, which one
/// evaluation of the interval confirms.
pub fn profile(
    ds: &[f64],
    cap: &[f64],
    interval: &dyn Fn(usize, f64) -> Option<Interval>,
    lines: Option<PointLinesOf<'_>>,
    rest: (usize, usize),
    previous: Option<Previous<'_>>,
    ends: (f64, f64),
) -> Result<Profile, usize> {
    let passes = Passes::new(ds, cap, interval, lines, rest, ends)?;
    let mut backward = Backward {
        passes: &passes,
        previous,
        slope: 1.0,
        mvc: None,
        at_c: vec![None; ds.len() + 1],
        lines: Lines::default(),
    };
    let c = backward.run()?;
    let at_c = backward.at_c;
    passes.forward(&c, at_c, previous)
}

/// A point's interval at c_k when it was the last one evaluated there (the forward pass, where
/// it runs along c, reuses it).
type AtC = Vec<Option<Option<Interval>>>;

/// What both passes read: the spacings, the caps, and every point's limits with the rest
/// points' own where `check` reads them.
struct Passes<'a> {
    ds: &'a [f64],
    cap: &'a [f64],
    raw: &'a dyn Fn(usize, f64) -> Option<Interval>,
    raw_lines: Option<PointLinesOf<'a>>,
    rest: (usize, usize),
    /// The accelerations of the robot at the path's start and end, at its speeds there.
    start: Interval,
    end: Interval,
    /// u at the start and the end (0: at rest).
    ends: (f64, f64),
    /// The last interval evaluated (point, u and the interval): asked twice in a row for the
    /// same point and u, it answers from memory.
    last: std::cell::Cell<(usize, f64, Option<Interval>)>,
}

/// An interval with room in it.
fn nonempty(r: Option<Interval>) -> Option<Interval> {
    r.filter(|r| r.0 <= r.1)
}

impl<'a> Passes<'a> {
    /// At a rest point `check` reads the acceleration off the intervals next to it (its
    /// three-point stencil over the written samples), with the robot at rest there (no rolling
    /// resistance to lean on): those intervals keep the limits of the rest point too.
    fn new(
        ds: &'a [f64],
        cap: &'a [f64],
        raw: &'a dyn Fn(usize, f64) -> Option<Interval>,
        raw_lines: Option<PointLinesOf<'a>>,
        rest: (usize, usize),
        ends: (f64, f64),
    ) -> Result<Self, usize> {
        let m = ds.len();
        let start = nonempty(raw(0, ends.0)).ok_or(0usize)?;
        let end = nonempty(raw(m, ends.1)).ok_or(m)?;
        Ok(Passes {
            ds,
            cap,
            raw,
            raw_lines,
            rest,
            start,
            end,
            ends,
            last: std::cell::Cell::new((usize::MAX, f64::NAN, None)),
        })
    }

    /// Whether point k is next to the start, or the end, as `rest` counts.
    fn near(&self, k: usize) -> [(bool, Interval); 2] {
        let m = self.ds.len();
        [
            (k < self.rest.0, self.start),
            (k + self.rest.1 >= m, self.end),
        ]
    }

    /// Point k's feasible accelerations at speed² u.
    fn interval(&self, k: usize, u: f64) -> Option<Interval> {
        let (at, v, r) = self.last.get();
        if at == k && v.to_bits() == u.to_bits() {
            return r;
        }
        let r = (|| {
            let mut r = (self.raw)(k, u)?;
            for (near, at_rest) in self.near(k) {
                if near {
                    r = (r.0.max(at_rest.0), r.1.min(at_rest.1));
                }
            }
            Some(r)
        })();
        self.last.set((k, u, r));
        r
    }

    /// Point k's limits as lines into `l`, where they are.
    fn lines(&self, k: usize, l: &mut Lines) -> bool {
        if !self.raw_lines.is_some_and(|lines| lines(k, l)) {
            return false;
        }
        for (near, at_rest) in self.near(k) {
            if near {
                l.lower.push((at_rest.0, 0.0));
                l.upper.push((at_rest.1, 0.0));
            }
        }
        true
    }

    /// The interval last evaluated, if it was point k's at u.
    fn remembered(&self, k: usize, u: f64) -> Option<Option<Interval>> {
        let (at, v, r) = self.last.get();
        (at == k && v == u).then_some(r)
    }

    /// Forward: from rest, as fast as the limits and the controllable set `c` allow.
    fn forward(
        &self,
        c: &[f64],
        mut at_c: AtC,
        previous: Option<Previous<'_>>,
    ) -> Result<Profile, usize> {
        let m = self.ds.len();
        let mut u = vec![0.0f64; m + 1];
        let mut a = vec![0.0; m];
        // From the start speed, which the controllable set must hold.
        if self.ends.0 > c[0] {
            return Err(0);
        }
        u[0] = self.ends.0;
        if m > 1 {
            at_c[0] = self.remembered(0, c[0]);
        }
        let mut l = Lines::default();
        for k in 0..m {
            // A step from the same speed under the same limits towards the same bound is the
            // same step.
            if let Some(p) = previous
                && p.same[k]
                && u[k].to_bits() == p.profile.u[k].to_bits()
                && c[k + 1].to_bits() == p.profile.c[k + 1].to_bits()
            {
                (u[k + 1], a[k]) = (p.profile.u[k + 1], p.profile.a[k]);
                continue;
            }
            let here = match at_c[k] {
                Some(r) if u[k] == c[k] && u[k] > 0.0 => r,
                // Within the lines' range, below the cap, the lines; the interval where they
                // cross.
                _ if self.lines(k, &mut l) && u[k] >= l.from && u[k] <= l.to.min(self.cap[k]) => {
                    Some(ends(&l, u[k]))
                        .filter(|r| r.0 <= r.1)
                        .or_else(|| self.interval(k, u[k]))
                }
                _ => self.interval(k, u[k]),
            };
            let (lo, hi) = nonempty(here).ok_or(k)?;
            (u[k + 1], a[k]) = step(u[k], c[k + 1], self.ds[k], (lo, hi));
            if u[k + 1] == 0.0 && u[k] == 0.0 && k + 1 < m {
                return Err(k + 1);
            }
        }
        Ok(Profile {
            u,
            a,
            c: c.to_vec(),
        })
    }
}

/// The step from speed² `u` over `d` towards the bound `c` with the accelerations `(lo, hi)`:
/// the next speed² and the acceleration.
fn step(u: f64, c: f64, d: f64, (lo, hi): Interval) -> (f64, f64) {
    let mut acc = hi.min((c - u) / (2.0 * d)).max(lo);
    let mut next = u + 2.0 * d * acc;
    if next < 0.0 {
        next = 0.0;
        acc = -u / (2.0 * d);
    }
    if next > c {
        next = c;
        acc = (next - u) / (2.0 * d);
    }
    (next, acc)
}

/// The backward pass: c_k, the largest u at k that can still reach [0, c_{k+1}], with what
/// the search at one point learns for the next.
struct Backward<'p, 'a> {
    passes: &'p Passes<'a>,
    previous: Option<Previous<'p>>,
    /// The slope of the braking condition where the last point's secant settled: the next
    /// point's first step, which then mostly lands within the tolerance at once.
    slope: f64,
    /// The slope of the interval's width where the last point's bound was on the maximum
    /// velocity curve (`None` when it was not).
    mvc: Option<f64>,
    at_c: AtC,
    lines: Lines,
}

/// One point of the backward pass: point k, its spacing to the next and the next's bound.
#[derive(Clone, Copy)]
struct Point<'p, 'a> {
    passes: &'p Passes<'a>,
    k: usize,
    d: f64,
    next: f64,
}

impl Point<'_, '_> {
    /// The room left for an acceleration at (k, u) that reaches [0, c_{k+1}]: ≥ 0 when there
    /// is one; `None` when some limit is broken whatever the acceleration.
    fn slack(&self, u: f64) -> Option<f64> {
        let (lo, hi) = self.passes.interval(self.k, u)?;
        let brake = -u / (2.0 * self.d);
        Some(
            if self.k + 1 == self.passes.ds.len() && self.passes.ends.1 == 0.0 {
                // The last interval brakes exactly to rest.
                (hi - brake).min(brake - lo)
            } else {
                hi.min((self.next - u) / (2.0 * self.d)) - lo.max(brake)
            },
        )
    }

    /// Braking as hard as the limits allow from u: how far past c_{k+1} it lands.
    fn braking(&self, u: f64) -> Option<f64> {
        self.passes
            .interval(self.k, u)
            .map(|(lo, _)| u + 2.0 * self.d * lo - self.next)
    }

    /// The width of the interval at u (negative where the limits leave no acceleration).
    fn width(&self, u: f64) -> Option<f64> {
        self.passes.interval(self.k, u).map(|(lo, hi)| hi - lo)
    }
}

fn ok(g: Option<f64>) -> bool {
    g.is_some_and(|g| g >= 0.0)
}

impl Backward<'_, '_> {
    fn run(&mut self) -> Result<Vec<f64>, usize> {
        let m = self.passes.ds.len();
        let mut c = vec![0.0; m + 1];
        // At most the end speed at the end (the forward pass reaches it where it can).
        c[m] = self.passes.ends.1;
        for k in (0..m).rev() {
            if k + 1 < m {
                self.at_c[k + 1] = self.passes.remembered(k + 1, c[k + 1]);
            }
            c[k] = self.bound(k, c[k + 1])?;
        }
        // A start speed the searches' guards left just above c_0 (at a speed cap, where the
        // bound is taken a little lower for rounding) is the bound where it passes itself.
        let u0 = self.passes.ends.0;
        if u0 > c[0] {
            let p = Point {
                passes: self.passes,
                k: 0,
                d: self.passes.ds[0],
                next: c[1],
            };
            if ok(p.slack(u0)) {
                c[0] = u0;
            }
        }
        Ok(c)
    }

    /// c_k, given c_{k+1} = `next`.
    fn bound(&mut self, k: usize, next: f64) -> Result<f64, usize> {
        let p = Point {
            passes: self.passes,
            k,
            d: self.passes.ds[k],
            next,
        };
        let top = self.passes.cap[k].min(U_MAX);
        // Where the last solution met the same limits and the same bound after it, its bound
        // is this one: the search is a function of those alone.
        if let Some(prev) = self.previous {
            if prev.same[k] && next.to_bits() == prev.profile.c[k + 1].to_bits() {
                return Ok(prev.profile.c[k]);
            }
            let hint = prev.profile.c[k];
            if hint <= top && ok(p.slack(hint)) {
                return Ok(hint);
            }
        }
        if let Some(u) = self.on_lines(&p, top) {
            return Ok(u);
        }
        // The speed cap first: the feasible speeds need not be one interval (a motor brakes
        // harder the faster it turns), and the cap is the answer wherever it holds.
        let at_top = p.slack(top);
        if ok(at_top) {
            return Ok(top);
        }
        self.searched(&p, top, at_top)
    }

    /// Where the limits are lines in u the feasible speeds are one interval, and its top is
    /// where the first pair of a lower and an upper end meet.
    fn on_lines(&mut self, p: &Point<'_, '_>, top: f64) -> Option<f64> {
        let l = &mut self.lines;
        if !p.passes.lines(p.k, l) {
            return None;
        }
        // Braking to rest at most, and reaching c_{k+1} at least.
        l.lower.push((0.0, -1.0 / (2.0 * p.d)));
        l.upper.push((p.next / (2.0 * p.d), -1.0 / (2.0 * p.d)));
        // Below the speed cap the lines are the limits, and the guard keeps their rounding
        // on the feasible side; at the cap the interval itself decides.
        let top = top.min(l.to);
        match highest(l, top) {
            Some(u) if u < top => Some(u * (1.0 - GUARD)),
            // At the cap itself the lines still are the limits (the speed limit holds there
            // with equality; the guard below it keeps its rounding on the feasible side).
            Some(_)
                if top >= l.from && {
                    let (lo, hi) = ends(l, top);
                    lo <= hi
                } =>
            {
                Some(top * (1.0 - GUARD))
            }
            _ => None,
        }
    }

    /// Mostly the bound is where braking as hard as the limits allow just reaches c_{k+1}:
    /// u + 2·Δs·lo(u) = c_{k+1}, nearly linear in u (2·Δs·lo′ is small), so a few secant steps
    /// find it. Or it is where the limits leave no acceleration at all (the maximum velocity
    /// curve, hi(u) = lo(u), smooth between the limits' kinks), or the speed cap. The bracketed
    /// search confirms a guess that fails, or takes over.
    fn searched(&mut self, p: &Point<'_, '_>, top: f64, at_top: Option<f64>) -> Result<f64, usize> {
        let start = p.next.min(top);
        // Where the point before was bound by the maximum velocity curve, this one mostly is
        // too: its root first, by secant steps with the slope found there.
        if let Some(w_slope) = self.mvc.take()
            && let Some(w) = p.width(start).filter(|&w| w < 0.0)
            && let Some((root, s)) = secant_root(
                &|u| p.width(u),
                (start, w),
                start - w / w_slope,
                Crossing::Downwards,
            )
            && ok(p.slack(root * (1.0 - GUARD)))
        {
            self.mvc = Some(s);
            return Ok(root * (1.0 - GUARD));
        }
        let mut guess = p.braking(start).and_then(|f| {
            let (root, s) = secant_root(
                &|u| p.braking(u),
                (start, f),
                start - f / self.slope,
                Crossing::Upwards,
            )?;
            self.slope = s;
            Some(root)
        });
        // Mostly the braking root is the answer: tried first (a feasible slack there has
        // room for an acceleration, so the limits' interval there is not empty either).
        if let Some(u) = guess.map(|u| u * (1.0 - GUARD))
            && ok(p.slack(u))
        {
            return Ok(u);
        }
        if let Some(u) = guess
            && u < top
            && let Some(w) = p.width(u).filter(|&w| w < 0.0)
        {
            guess = secant_root(
                &|u| p.width(u),
                (u, w),
                u * (1.0 - WIDTH_PROBE),
                Crossing::Downwards,
            )
            .map(|(root, s)| {
                self.mvc = Some(s);
                root
            });
        }
        let guess = guess.map(|u| u * (1.0 - GUARD));
        let (from, bad) = match guess.map(|u| (u, p.slack(u))) {
            Some((u, g)) if ok(g) => return Ok(u),
            Some((u, g)) if u < top => ((u * (1.0 - BELOW_GUESS)).min(p.next), (u, g)),
            _ => (start, (top, at_top)),
        };
        // Braking at the deceleration possible at c_{k+1} covers about 2·Δs·|a| of u.
        let step = p
            .passes
            .interval(p.k, p.next)
            .map_or(0.0, |(lo, _)| -4.0 * p.d * lo);
        let step = if step.is_finite() && step > 0.0 {
            step
        } else {
            p.next.max(LEAST_STEP)
        };
        largest_root(&|u| p.slack(u), from, bad, step).ok_or(p.k)
    }
}

/// How a function crosses zero at the root [`secant_root`] looks for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Crossing {
    /// From below to above (braking: landing past c_{k+1} as u grows).
    Upwards,
    /// From above to below (the interval's width, closing as u grows).
    Downwards,
}

/// A root of `f` and the slope of the last step, by secant steps from `x0` (where `f` is `f0`)
/// and `x1` where `f` crosses zero as `crossing` says (`None` when they do not settle within a
/// few steps, leave u ≥ 0 or find a crossing the other way, which is no upper end of the
/// feasible speeds).
fn secant_root(
    f: &dyn Fn(f64) -> Option<f64>,
    (x0, f0): (f64, f64),
    x1: f64,
    crossing: Crossing,
) -> Option<(f64, f64)> {
    let (mut x0, mut f0, mut x1) = (x0, f0, x1);
    for _ in 0..8 {
        let f1 = f(x1)?;
        let slope = (f1 - f0) / (x1 - x0);
        let x2 = x1 - f1 / slope;
        if !(x2 >= 0.0 && x2.is_finite()) || (slope > 0.0) != (crossing == Crossing::Upwards) {
            return None;
        }
        if (x2 - x1).abs() <= SETTLED * x2 {
            return Some((x2, slope));
        }
        (x0, f0, x1) = (x1, f1, x2);
    }
    None
}

/// The largest u in [0, bad) with `slack(u)` ≥ 0, given the infeasible `bad` = (u, slack(u))
/// and a first feasible guess `from` (the next point's bound, usually feasible); `None` when
/// even u = 0 is infeasible. Where `bad` has no measure of its slack, steps of `step`,
/// doubling, from `from` find a closer one.
fn largest_root(
    slack: &dyn Fn(f64) -> Option<f64>,
    from: f64,
    bad: (f64, Option<f64>),
    step: f64,
) -> Option<f64> {
    let (mut bad, mut bad_slack) = bad;
    // The newest feasible point (u, slack) and the one before it.
    let mut good = (0.0, slack(0.0).filter(|&g| g >= 0.0)?);
    let mut older: Option<(f64, f64)> = None;
    if from > 0.0 {
        match slack(from) {
            Some(g) if g >= 0.0 => good = (from, g),
            g => (bad, bad_slack) = (from, g),
        }
    }
    let mut step = step;
    while bad_slack.is_none() && good.0 + step < bad {
        match slack(good.0 + step) {
            Some(g) if g >= 0.0 => {
                older = Some(good);
                good = (good.0 + step, g);
                step *= 2.0;
            }
            g => (bad, bad_slack) = (good.0 + step, g),
        }
    }
    let (mut moved_good, mut widths) = (false, [f64::INFINITY; 2]);
    for _ in 0..STEPS {
        let width = bad - good.0;
        let tol = TOLERANCE * if good.0 > 0.0 { good.0 } else { bad };
        if width <= tol {
            break;
        }
        let midpoint = 0.5 * (good.0 + bad);
        let probe = if width > 0.5 * widths[1] {
            // Two steps without halving the bracket: bisect.
            midpoint
        } else if let (true, Some((u0, g0))) = (moved_good, older) {
            // Past the root: the line through the two feasible points (below a concave slack),
            // a tolerance beyond the newest.
            let slope = (good.1 - g0) / (good.0 - u0);
            if slope < 0.0 {
                good.0 - good.1 / slope + tol
            } else {
                midpoint
            }
        } else if let Some(b) = bad_slack.filter(|&b| b < 0.0) {
            // Short of the root: the chord (above a concave slack).
            good.0 + width * good.1 / (good.1 - b)
        } else {
            midpoint
        };
        // At least a tolerance inside the bracket, so that a root at either end is confirmed
        // by the next probe.
        let probe = if width > 2.0 * tol {
            probe.clamp(good.0 + tol, bad - tol)
        } else {
            midpoint
        };
        widths = [width, widths[0]];
        match slack(probe) {
            Some(g) if g >= 0.0 => {
                older = Some(good);
                good = (probe, g);
                moved_good = true;
            }
            g => {
                (bad, bad_slack) = (probe, g);
                moved_good = false;
            }
        }
    }
    Some(good.0)
}

/// A solution under looser limits, and where the limits are still the same as then.
#[derive(Clone, Copy)]
pub struct Previous<'a> {
    /// Its profile.
    pub profile: &'a Profile,
    /// Per point: the limits there are those it was solved under.
    pub same: &'a [bool],
}

/// The times of the points of a profile over spacings `ds`, from 0.
pub fn times(ds: &[f64], profile: &Profile, start: f64) -> Result<Vec<f64>> {
    let mut t = Vec::with_capacity(ds.len() + 1);
    t.push(start);
    for (k, d) in ds.iter().enumerate() {
        let speed = profile.u[k].sqrt() + profile.u[k + 1].sqrt();
        let dt = 2.0 * d / speed;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::Internal {
                what: "retime",
                problem: format!("no time step between path points {k} and {}", k + 1),
            });
        }
        t.push(t[k] + dt);
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Under |a| ≤ 2 and ṡ ≤ 1 a straight unit-spaced path of length 10 takes the trapezoid
    /// L/v + v/a = 10 + 0.5 s.
    #[test]
    fn trapezoid_profile_of_a_box_limit() {
        let n = 10_000;
        let ds = vec![10.0 / n as f64; n];
        let cap = vec![1.0; n + 1];
        let p = profile(
            &ds,
            &cap,
            &|_, u| (u <= 1.0).then_some((-2.0, 2.0)),
            None,
            (2, 2),
            None,
            (0.0, 0.0),
        )
        .unwrap();
        let t = times(&ds, &p, 0.0).unwrap();
        assert!((t[n] - 10.5).abs() < 1e-3, "{}", t[n]);
        assert_eq!((p.u[0], p.u[n]), (0.0, 0.0));
    }

    /// Limits that allow no forward push from rest (a ≤ 0 everywhere): the forward pass cannot
    /// leave the first point and names the point where it stays at rest.
    #[test]
    fn a_path_that_cannot_start_is_refused_where_it_sticks() {
        let n = 10;
        let ds = vec![0.1; n];
        let cap = vec![1.0; n + 1];
        let stuck = profile(
            &ds,
            &cap,
            &|_, _| Some((-2.0, 0.0)),
            None,
            (0, 0),
            None,
            (0.0, 0.0),
        );
        assert_eq!(stuck.err(), Some(1));
    }

    /// A step's acceleration is the one that carries u to the next speed², u' = u + 2·d·a, in
    /// every branch: within the interval, clamped at rest (a braking bound beyond stopping)
    /// and clamped at the bound c; the dense poses' times are interpolated with it.
    #[test]
    fn a_step_acceleration_carries_u_to_the_next_speed() {
        let cases = [
            // (u, c, d, (lo, hi)): free, capped by c, stopped by a hard braking bound.
            (1.0, 4.0, 0.5, (-1.0, 1.0)),
            (1.0, 1.2, 0.5, (-1.0, 1.0)),
            (1.0, 4.0, 0.25, (-3.0, -2.5)),
            // u + 2·d·(c − u)/(2·d) rounds one ulp above c here: the clamp at c.
            (0.6767899420285044, 1.282522098058718, 0.3, (-1.0, 5.0)),
        ];
        for (u, c, d, r) in cases {
            let (next, a) = step(u, c, d, r);
            assert!((0.0..=c).contains(&next), "{u} {c} {d} {r:?}: {next}");
            assert!(
                (next - (u + 2.0 * d * a)).abs() <= 1e-15,
                "{u} {c} {d} {r:?}: {next} {a}"
            );
        }
        // Braking at −3 from u = 1 over 0.25 would reach −0.5: it stops, at a = −2.
        assert_eq!(step(1.0, 4.0, 0.25, (-3.0, -2.5)), (0.0, -2.0));
        // Towards c = 1.2 from 1 over 0.5 the acceleration is the one that reaches it.
        let (next, a) = step(1.0, 1.2, 0.5, (-1.0, 1.0));
        assert_eq!(next, 1.2);
        assert!((a - 0.2).abs() < 1e-15, "{a}");
        let (u, c) = (0.6767899420285044, 1.282522098058718);
        assert!(
            u + 2.0 * 0.3 * ((c - u) / (2.0 * 0.3)) > c,
            "the case rounds above c"
        );
        assert_eq!(step(u, c, 0.3, (-1.0, 5.0)).0, c);
    }

    /// The secant finds a root crossing the way it is asked for and refuses one crossing the
    /// other way (no upper end of the feasible speeds), a step to u < 0 or to infinity, and a
    /// function that fails on the way.
    #[test]
    fn secant_root_finds_only_the_crossing_asked_for() {
        let rising = |x: f64| Some(x - 2.0);
        let falling = |x: f64| Some(2.0 - x);
        let (up, down) = (Crossing::Upwards, Crossing::Downwards);
        assert_eq!(secant_root(&rising, (0.0, -2.0), 1.0, up), Some((2.0, 1.0)));
        assert_eq!(
            secant_root(&falling, (0.0, 2.0), 1.0, down),
            Some((2.0, -1.0))
        );
        assert_eq!(secant_root(&rising, (0.0, -2.0), 1.0, down), None);
        assert_eq!(secant_root(&falling, (0.0, 2.0), 1.0, up), None);
        // The root of x + 1 is at u = −1.
        assert_eq!(secant_root(&|x| Some(x + 1.0), (0.0, 1.0), 1.0, up), None);
        // A constant steps to +∞ (−1 below zero) or −∞ (+1 above it).
        assert_eq!(secant_root(&|_| Some(-1.0), (0.0, -1.0), 1.0, down), None);
        assert_eq!(secant_root(&|_| Some(1.0), (0.0, 1.0), 1.0, down), None);
        // A function undefined from 1.5 on, before the root at 2.
        let short = |x: f64| (x < 1.5).then_some(x - 2.0);
        assert_eq!(secant_root(&short, (0.0, -2.0), 1.0, up), None);
        // A curved rising function: settled within SETTLED of its root, √2.
        let (root, slope) = secant_root(&|x| Some(x * x - 2.0), (1.0, -1.0), 2.0, up).unwrap();
        assert!((root - 2f64.sqrt()).abs() < 1e-12 && (slope - 2.0 * root).abs() < 1e-3);
    }

    #[test]
    fn a_point_no_speed_passes_is_named() {
        let ds = vec![1.0; 4];
        let cap = vec![f64::INFINITY; 5];
        let e = profile(
            &ds,
            &cap,
            &|k, _| (k != 2).then_some((-1.0, 1.0)),
            None,
            (2, 2),
            None,
            (0.0, 0.0),
        )
        .unwrap_err();
        assert_eq!(e, 2);
    }
}
