//! A path planner's limits (PathPlanner's global constraints and constraint zones, Choreo's
//! caps) along the path: like the wheel limits of SPEC 10, each is a constraint on
//! (s̈, ṡ²) at a point, here on the path's reference point (x, y) and its heading φ.
//!
//! With q(s) = (p(s), φ(s)) the path and ′ its derivative in s, the reference point moves at
//! v = p′·ṡ: its speed |p′|·ṡ, its tangential acceleration (the rate of change of that speed)
//! |p′|·s̈ + (p′·p″/|p′|)·ṡ², its heading turns at φ′·ṡ and accelerates by φ′·s̈ + φ″·ṡ².
//! The speeds are caps on ṡ²; the accelerations are lines in (s̈, ṡ²), two per limit.

use super::grid::Grid;
use super::lines::{Interval, Lines};
use crate::error::{Error, Field, OptionProblem, Range, Result, Unit};

/// The limits a path planner puts on the path's reference point, kept exactly (the retime
/// margin, which is room for `check`'s numeric derivatives on the wheel limits, does not
/// apply to them). `None`: no such limit.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlannerLimits {
    /// The reference point's speed |(ẋ, ẏ)|, m/s.
    pub max_velocity: Option<f64>,
    /// The reference point's tangential acceleration d|v|/dt = |p′|·s̈ + (p′·p″/|p′|)·ṡ², in
    /// m/s² either way (speeding up and braking): the acceleration along the direction of
    /// travel, as PathPlannerLib's `maxAccelerationMpsSq` (its passes clamp the chassis'
    /// acceleration from the modules' pushes along their direction of travel and advance the
    /// speed by v² = v₀² + 2·a·d along the path; the centripetal part is left to friction,
    /// here the wheel limits).
    pub max_acceleration: Option<f64>,
    /// The heading's rate |φ̇|, rad/s.
    pub max_angular_velocity: Option<f64>,
    /// The heading's acceleration |φ̈| = |φ′·s̈ + φ″·ṡ²|, rad/s².
    pub max_angular_acceleration: Option<f64>,
}

/// Planner limits that replace the global ones ([`super::RetimeOptions::planner`]) over a
/// stretch of the path (a PathPlanner constraint zone).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitZone {
    /// The first input sample of the stretch (0-based index into the input's samples).
    pub from: usize,
    /// The last input sample of the stretch (inclusive, ≥ `from`).
    pub to: usize,
    /// The limits there (in place of the global ones; where zones overlap, the first listed).
    pub limits: PlannerLimits,
}

/// One of the planner's limits, as the summary names it.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PlannerLimit {
    /// [`PlannerLimits::max_velocity`].
    Velocity,
    /// [`PlannerLimits::max_acceleration`].
    Acceleration,
    /// [`PlannerLimits::max_angular_velocity`].
    AngularVelocity,
    /// [`PlannerLimits::max_angular_acceleration`].
    AngularAcceleration,
}

impl PlannerLimit {
    /// Every kind, in the summary's order.
    pub const ALL: [PlannerLimit; 4] = [
        PlannerLimit::Velocity,
        PlannerLimit::Acceleration,
        PlannerLimit::AngularVelocity,
        PlannerLimit::AngularAcceleration,
    ];

    /// The name in messages: `max velocity`.
    pub fn name(self) -> &'static str {
        match self {
            PlannerLimit::Velocity => "max velocity",
            PlannerLimit::Acceleration => "max acceleration",
            PlannerLimit::AngularVelocity => "max angular velocity",
            PlannerLimit::AngularAcceleration => "max angular acceleration",
        }
    }

    /// The option field that sets it.
    pub fn field(self) -> Field {
        match self {
            PlannerLimit::Velocity => Field::MaxVelocity,
            PlannerLimit::Acceleration => Field::MaxAcceleration,
            PlannerLimit::AngularVelocity => Field::MaxAngularVelocity,
            PlannerLimit::AngularAcceleration => Field::MaxAngularAcceleration,
        }
    }
}

impl PlannerLimits {
    /// Whether no limit is set.
    pub fn is_empty(&self) -> bool {
        self.all().iter().all(|(_, v)| v.is_none())
    }

    /// Each limit with its kind.
    fn all(&self) -> [(PlannerLimit, Option<f64>); 4] {
        [
            (PlannerLimit::Velocity, self.max_velocity),
            (PlannerLimit::Acceleration, self.max_acceleration),
            (PlannerLimit::AngularVelocity, self.max_angular_velocity),
            (
                PlannerLimit::AngularAcceleration,
                self.max_angular_acceleration,
            ),
        ]
    }

    /// Fails unless every limit set is a finite number > 0.
    pub fn check(&self) -> Result<()> {
        for (kind, v) in self.all() {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                let unit = match kind {
                    PlannerLimit::Velocity => Unit::MetresPerSecond,
                    _ => Unit::None,
                };
                let problem = OptionProblem::out_of_range(v, Range::Positive, unit);
                return Err(Error::option(kind.field(), problem));
            }
        }
        Ok(())
    }
}

/// A planner limit the model's own profile exceeds by more than this (relative) is an
/// internal error: the passes keep them exactly, but for rounding.
pub(super) const PLANNER_ROUNDING: f64 = 1e-9;

/// A limit binds at a point (for the summary) from this share of it, as the wheels' do.
const BINDS: f64 = 0.99;

/// An acceleration limit at a point: |ca·s̈ + cu·ṡ²| ≤ most, with ca ≠ 0.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Line {
    ca: f64,
    cu: f64,
    most: f64,
    kind: PlannerLimit,
}

/// The planner's limits at one point.
#[derive(Debug, Clone, PartialEq, Default)]
struct PointLimits {
    /// The largest ṡ² (∞ without).
    cap: f64,
    /// The speed limits c·ṡ ≤ most: (kind, c, most).
    speeds: Vec<(PlannerLimit, f64, f64)>,
    /// The acceleration limits (those with ca = 0 are in the cap too).
    lines: Vec<Line>,
}

/// A timing's profile at point `k` of segment `seg`, (seg, k): (ṡ², s̈ leaving) and the s̈
/// arriving (`None` at a segment's start).
pub type Profile<'a> = dyn Fn(usize, usize) -> ((f64, f64), Option<f64>) + 'a;

/// Every point's planner limits, per segment of the grid.
pub struct Planner {
    segments: Vec<Vec<PointLimits>>,
}

impl Planner {
    /// The limits at every point of `grid`: `global`, or a zone's where one holds the point
    /// (by its input sample: a grid point added between samples i and i + 1 is in a zone that
    /// holds both). `None` when no limit is set anywhere.
    pub fn new(grid: &Grid, global: &PlannerLimits, zones: &[LimitZone]) -> Option<Planner> {
        if global.is_empty() && zones.iter().all(|z| z.limits.is_empty()) {
            return None;
        }
        let segments = grid
            .segments
            .iter()
            .map(|seg| {
                (0..seg.points.len())
                    .map(|k| {
                        let p = seg.points[k];
                        let (i, shown) = (grid.input[p], grid.shown[p]);
                        let limits = zones
                            .iter()
                            .find(|z| z.from <= i && (i < z.to || (shown && i == z.to)))
                            .map_or(global, |z| &z.limits);
                        point_limits(limits, seg.q1[k], seg.q2[k])
                    })
                    .collect()
            })
            .collect();
        Some(Planner { segments })
    }

    /// The largest ṡ² at point `k` of segment `seg`.
    pub fn cap(&self, seg: usize, k: usize) -> f64 {
        self.segments[seg][k].cap
    }

    /// `r`, an interval of s̈ at point `k` of segment `seg` for ṡ² = `u`, narrowed to the
    /// planner's limits there (ends crossed where they leave none); `None` above the cap.
    #[inline]
    pub fn narrow(&self, seg: usize, k: usize, u: f64, r: Interval) -> Option<Interval> {
        let p = &self.segments[seg][k];
        if u > p.cap {
            return None;
        }
        let mut r = r;
        for l in p.lines.iter().filter(|l| l.ca != 0.0) {
            r = within(l.ca, l.cu, l.most, u, r);
        }
        Some(r)
    }

    /// `r`, the accelerations that leave a point at speed² `u` over `d` towards point `k` of
    /// segment `seg`, narrowed to those that keep the planner's limits at point k with the
    /// speed² they arrive with, v = u + 2·a·d (ends crossed where they leave none).
    ///
    /// Each limit there, |ca·a + cu·v| ≤ most, is |(ca + 2·d·cu)·a + cu·u| ≤ most here: a
    /// line in a again, so it is kept exactly, as [`Lines::arriving`] keeps the lines. The
    /// wheels' arriving ends are fixed points found by steps ([`super::arriving`]), whose
    /// residual `check` catches in the rows and the repairs mend; nothing repairs a planner
    /// limit, and where the line is steep in u (2·d·|cu| above |ca|: a heading's acceleration
    /// whose φ′ passes through 0 while φ″ does not) the steps swing wider instead of settling.
    /// The speed caps (and the lines with ca = 0, which are in them) the passes keep
    /// themselves: the next point's speed² is at most its bound.
    #[inline]
    pub fn arriving(&self, seg: usize, k: usize, u: f64, d: f64, r: Interval) -> Interval {
        let mut r = r;
        for l in self.segments[seg][k].lines.iter().filter(|l| l.ca != 0.0) {
            let ca = l.ca + 2.0 * d * l.cu;
            if ca != 0.0 {
                r = within(ca, l.cu, l.most, u, r);
            } else if (l.cu * u).abs() > l.most {
                // No acceleration moves it: this u breaks the limit there whatever a is.
                return (f64::INFINITY, f64::NEG_INFINITY);
            }
        }
        r
    }

    /// Adds the planner's limits at point `k` of segment `seg` to `lines`.
    pub fn push_lines(&self, seg: usize, k: usize, lines: &mut Lines) {
        let p = &self.segments[seg][k];
        lines.to = lines.to.min(p.cap);
        for l in p.lines.iter().filter(|l| l.ca != 0.0) {
            // ca·a ≤ most − cu·u and −ca·a ≤ most + cu·u; ca ≠ 0, so both are lines.
            lines.push(l.ca, (l.most, -l.cu));
            lines.push(-l.ca, (l.most, l.cu));
        }
    }

    /// The planner's limits at point `k` of segment `seg` for (ṡ², s̈) = (u, a): each kind
    /// with its ratio to its limit.
    pub fn ratios(&self, seg: usize, k: usize, u: f64, a: f64) -> Vec<(PlannerLimit, f64)> {
        let p = &self.segments[seg][k];
        let mut out: Vec<(PlannerLimit, f64)> = Vec::with_capacity(4);
        for &(kind, c, most) in &p.speeds {
            out.push((kind, c * u.max(0.0).sqrt() / most));
        }
        for l in &p.lines {
            out.push((l.kind, (l.ca * a + l.cu * u).abs() / l.most));
        }
        out
    }
}

impl Planner {
    /// Per planner limit, the share of points where the model's own profile is within 1 % of
    /// it (with the acceleration leaving or arriving at the point); fails where it is above
    /// it, but for rounding. `profile(seg, k)`: (ṡ², s̈) at point `k` of segment `seg` and
    /// the s̈ arriving there (a timing's `state` and `arriving`).
    pub fn binding(&self, grid: &Grid, profile: &Profile<'_>) -> Result<Vec<(PlannerLimit, f64)>> {
        let mut count = [0usize; 4];
        let mut points = 0;
        for (seg, s) in grid.segments.iter().enumerate() {
            for k in 0..s.points.len() {
                points += 1;
                let ((u, a), arriving) = profile(seg, k);
                let mut binds = [false; 4];
                for a in [Some(a), arriving].into_iter().flatten() {
                    for (kind, r) in self.ratios(seg, k, u, a) {
                        if r > 1.0 + PLANNER_ROUNDING {
                            return Err(Error::Internal {
                                what: "retime",
                                problem: format!(
                                    "the profile is at {r} of the {} at a path point",
                                    kind.name()
                                ),
                            });
                        }
                        let j = PlannerLimit::ALL
                            .iter()
                            .position(|&x| x == kind)
                            .unwrap_or(0);
                        binds[j] |= r >= BINDS;
                    }
                }
                for (c, b) in count.iter_mut().zip(binds) {
                    *c += usize::from(b);
                }
            }
        }
        Ok(PlannerLimit::ALL
            .iter()
            .zip(count)
            .filter(|(_, c)| *c > 0)
            .map(|(&k, c)| (k, c as f64 / points.max(1) as f64))
            .collect())
    }
}

/// `(lo, hi)` narrowed to the accelerations a with |ca·a + cu·u| ≤ most (ca ≠ 0).
#[inline]
fn within(ca: f64, cu: f64, most: f64, u: f64, (lo, hi): Interval) -> Interval {
    let (a, b) = ((-most - cu * u) / ca, (most - cu * u) / ca);
    let (a, b) = if ca > 0.0 { (a, b) } else { (b, a) };
    (if a > lo { a } else { lo }, if b < hi { b } else { hi })
}

/// The limits at a point with path derivatives q′ = `q1`, q″ = `q2` (x, y, φ per unit s).
fn point_limits(limits: &PlannerLimits, q1: [f64; 3], q2: [f64; 3]) -> PointLimits {
    let speed = q1[0].hypot(q1[1]);
    let mut p = PointLimits {
        cap: f64::INFINITY,
        speeds: Vec::new(),
        lines: Vec::new(),
    };
    if let Some(v) = limits.max_velocity
        && speed > 0.0
    {
        p.speed(speed, v, PlannerLimit::Velocity);
    }
    if let Some(w) = limits.max_angular_velocity
        && q1[2] != 0.0
    {
        p.speed(q1[2].abs(), w, PlannerLimit::AngularVelocity);
    }
    if let Some(acc) = limits.max_acceleration
        && speed > 0.0
    {
        let along = (q1[0] * q2[0] + q1[1] * q2[1]) / speed;
        p.line(speed, along, acc, PlannerLimit::Acceleration);
    }
    if let Some(alpha) = limits.max_angular_acceleration {
        p.line(q1[2], q2[2], alpha, PlannerLimit::AngularAcceleration);
    }
    p
}

impl PointLimits {
    /// The speed limit c·ṡ ≤ most (c > 0).
    fn speed(&mut self, c: f64, most: f64, kind: PlannerLimit) {
        self.cap = self.cap.min((most / c).powi(2));
        self.speeds.push((kind, c, most));
    }

    /// The limit |ca·s̈ + cu·ṡ²| ≤ most.
    fn line(&mut self, ca: f64, cu: f64, most: f64, kind: PlannerLimit) {
        if ca == 0.0 && cu != 0.0 {
            // No s̈ turns it here: |cu·ṡ²| ≤ most bounds the speed alone.
            self.cap = self.cap.min(most / cu.abs());
        }
        self.lines.push(Line { ca, cu, most, kind });
    }
}

#[cfg(test)]
mod tests {
    use super::super::lines::ends;
    use super::*;

    /// Every limit, at a point of a curve that turns as it goes.
    fn all() -> PlannerLimits {
        PlannerLimits {
            max_velocity: Some(1.5),
            max_acceleration: Some(2.0),
            max_angular_velocity: Some(3.0),
            max_angular_acceleration: Some(4.0),
        }
    }

    /// The tangential acceleration and the heading's, from the motion itself: v = p′·ṡ,
    /// acc = p′·s̈ + p″·ṡ², d|v|/dt = v·acc/|v|.
    fn from_motion(q1: [f64; 3], q2: [f64; 3], u: f64, a: f64) -> [f64; 4] {
        let v: Vec<f64> = q1.iter().map(|q| q * u.sqrt()).collect();
        let acc: Vec<f64> = (0..3).map(|c| q1[c] * a + q2[c] * u).collect();
        let speed = v[0].hypot(v[1]);
        let tangential = (v[0] * acc[0] + v[1] * acc[1]) / speed;
        [speed, tangential, v[2], acc[2]]
    }

    /// The interval's ends are where an acceleration limit, judged on the motion itself,
    /// is met exactly, inside it both are below; the lines give the same ends; the cap is
    /// where a speed is met.
    #[test]
    fn the_ends_are_where_the_motion_meets_a_limit_and_the_lines_agree() {
        let (q1, q2) = ([0.6, -0.5, 0.9], [0.7, 1.1, -2.0]);
        let p = point_limits(&all(), q1, q2);
        let planner = Planner {
            segments: vec![vec![p.clone()]],
        };
        let most = [1.5, 2.0, 3.0, 4.0];
        let worst = |u: f64, a: f64| {
            let m = from_motion(q1, q2, u, a);
            [m[1].abs() / most[1], m[3].abs() / most[3]]
        };
        // (At rest the tangent of the motion is not defined; the lines are the same there.)
        for u in [1e-6, 0.3, 1.2, 2.0] {
            let (lo, hi) = planner
                .narrow(0, 0, u, (f64::NEG_INFINITY, f64::INFINITY))
                .unwrap();
            assert!(lo < hi, "{u}: {lo} {hi}");
            for a in [lo, hi] {
                let w = worst(u, a);
                assert!((w[0].max(w[1]) - 1.0).abs() < 1e-12, "{u} {a}: {w:?}");
            }
            let w = worst(u, 0.5 * (lo + hi));
            assert!(w[0] < 1.0 && w[1] < 1.0, "{w:?}");
            // The ratios the summary reads are those of the motion.
            let m = from_motion(q1, q2, u, hi);
            for (kind, r) in planner.ratios(0, 0, u, hi) {
                let j = PlannerLimit::ALL.iter().position(|&k| k == kind).unwrap();
                assert!((r - m[j].abs() / most[j]).abs() < 1e-12, "{kind:?}");
            }
            let mut l = Lines {
                to: f64::INFINITY,
                ..Lines::default()
            };
            planner.push_lines(0, 0, &mut l);
            let (a, b) = ends(&l, u);
            assert!((a - lo).abs() < 1e-12 && (b - hi).abs() < 1e-12, "{u}");
            assert_eq!(l.to, p.cap);
        }
        // At the cap one speed limit is met, and above it the point is refused.
        let m = from_motion(q1, q2, p.cap, 0.0);
        let r = (m[0] / most[0]).max(m[2].abs() / most[2]);
        assert!((r - 1.0).abs() < 1e-12, "{r}");
        assert!(
            planner
                .narrow(0, 0, p.cap * (1.0 + 1e-12), (-1.0, 1.0))
                .is_none()
        );
    }

    /// One point holding the line |ca·s̈ + cu·ṡ²| ≤ most alone.
    fn one_line(ca: f64, cu: f64, most: f64) -> Planner {
        let line = Line {
            ca,
            cu,
            most,
            kind: PlannerLimit::AngularAcceleration,
        };
        Planner {
            segments: vec![vec![PointLimits {
                cap: f64::INFINITY,
                speeds: Vec::new(),
                lines: vec![line],
            }]],
        }
    }

    /// The ratio to the line of the acceleration a leaving speed² u over d, at the speed² it
    /// arrives with.
    fn arrives_at(ca: f64, cu: f64, most: f64, (u, d, a): (f64, f64, f64)) -> f64 {
        (ca * a + cu * (u + 2.0 * d * a)).abs() / most
    }

    /// The traced point of point_towards.path on the FRC mecanum robot (seg 0, k 3175 of
    /// 4 098): φ′ near 0 while φ″ is not, so the heading's acceleration is nearly a cap on ṡ²
    /// and the accelerations allowed move by cu/ca ≈ −239 per unit of u; across the interval
    /// (Δs = 2.07 mm) that is a step 2·Δs·239 ≈ 1 times its own size, where steps towards a
    /// fixed point do not settle. The arriving ends meet the line exactly, as the next point
    /// judges it, and what lies inside keeps it.
    #[test]
    fn the_arriving_ends_of_a_steep_line_meet_it_at_the_next_point() {
        let (ca, cu, most) = (0.01578, -3.768, 12.566370614359172);
        let planner = one_line(ca, cu, most);
        let d = 2.073e-3;
        assert!(2.0 * d * cu.abs() / ca > 0.98, "steep");
        for u in [3.2, 3.32, 3.329, 3.3335] {
            let (lo, hi) = planner.arriving(0, 0, u, d, (-5.0, 5.0));
            assert!(lo < hi, "{u}: {lo} {hi}");
            for a in [lo, hi] {
                let r = arrives_at(ca, cu, most, (u, d, a));
                // At an end the line, unless the end is the interval's own.
                assert!(r <= 1.0 + 1e-14, "{u} {a}: {r}");
                assert!(a.abs() == 5.0 || r >= 1.0 - 1e-12, "{u} {a}: {r}");
            }
            for t in [0.1, 0.5, 0.9] {
                let a = lo + t * (hi - lo);
                assert!(arrives_at(ca, cu, most, (u, d, a)) <= 1.0, "{u} {a}");
            }
            // Just past an end that is the line's, the next point breaks it.
            for (end, past) in [(lo, lo - 1e-6), (hi, hi + 1e-6)] {
                if end.abs() < 5.0 {
                    assert!(arrives_at(ca, cu, most, (u, d, past)) > 1.0, "{u} {past}");
                }
            }
        }
    }

    proptest::proptest! {
        /// Any line, gentle or steep (2·Δs·|cu| above |ca|, where the side it bounds flips),
        /// any speed: the accelerations the arriving step leaves keep the line at the next
        /// point to rounding, and those it takes away break it.
        #[test]
        fn the_arriving_step_keeps_a_line_exactly(
            ca in -2.0f64..2.0,
            cu in -8.0f64..8.0,
            most in 0.5f64..20.0,
            u in 0.0f64..6.0,
            d in 1e-4f64..0.05,
            t in 0.0f64..1.0,
        ) {
            proptest::prop_assume!(ca != 0.0);
            let planner = one_line(ca, cu, most);
            let (lo, hi) = planner.arriving(0, 0, u, d, (-1e3, 1e3));
            // The line in a at this point: |A·a + cu·u| ≤ most, A = ca + 2·d·cu.
            let scale = 1.0 + (cu * u).abs() / most;
            if lo <= hi {
                for a in [lo, hi, lo + t * (hi - lo)] {
                    let r = arrives_at(ca, cu, most, (u, d, a));
                    proptest::prop_assert!(r <= 1.0 + 1e-14 * scale, "{} {}: {}", lo, hi, r);
                }
            } else {
                // Nothing left: the interval's own accelerations all break it.
                for a in [-1e3, 1e3, -1e3 + t * 2e3] {
                    let r = arrives_at(ca, cu, most, (u, d, a));
                    proptest::prop_assert!(r >= 1.0 - 1e-12 * scale, "{}", r);
                }
            }
            for past in [lo - 1e-6 * (1.0 + lo.abs()), hi + 1e-6 * (1.0 + hi.abs())] {
                if lo <= hi && past.abs() < 1e3 && (past < lo || past > hi) {
                    let r = arrives_at(ca, cu, most, (u, d, past));
                    proptest::prop_assert!(r > 1.0 - 1e-12 * scale, "{}: {}", past, r);
                }
            }
        }
    }

    /// Where 2·d·cu = −ca the arriving speed cancels the acceleration's part: the line is a
    /// bound on this point's speed² alone, all or nothing.
    #[test]
    fn a_line_that_the_arriving_speed_cancels_bounds_the_speed_alone() {
        let planner = one_line(1.0, -2.0, 3.0);
        // ca + 2·d·cu = 1 − 2·0.25·2 = 0: |−2·u| ≤ 3.
        assert_eq!(planner.arriving(0, 0, 1.0, 0.25, (-1.0, 2.0)), (-1.0, 2.0));
        let (lo, hi) = planner.arriving(0, 0, 2.0, 0.25, (-1.0, 2.0));
        assert!(lo > hi, "{lo} {hi}");
    }

    /// Where the path only turns (p′ = 0) the reference point's limits say nothing; where
    /// the heading's rate is 0 but it curves, its acceleration caps the speed alone.
    #[test]
    fn a_spin_has_no_linear_limits_and_a_heading_at_rest_caps_the_speed() {
        let spin = point_limits(&all(), [0.0, 0.0, 2.0], [0.0, 0.0, 0.0]);
        assert_eq!(spin.cap, (3.0f64 / 2.0).powi(2));
        assert_eq!(spin.lines.len(), 1);
        let turning = point_limits(&all(), [1.0, 0.0, 0.0], [0.0, 0.0, 8.0]);
        // |φ″·ṡ²| ≤ 4: ṡ² ≤ 0.5, below the velocity's 2.25.
        assert_eq!(turning.cap, 0.5);
        assert!(PlannerLimits::default().is_empty() && !all().is_empty());
        let bad = PlannerLimits {
            max_angular_acceleration: Some(f64::NAN),
            ..all()
        };
        assert!(
            bad.check()
                .unwrap_err()
                .to_string()
                .contains("max_angular_acceleration")
        );
    }
}
