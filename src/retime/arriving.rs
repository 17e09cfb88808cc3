//! The accelerations that leave a point and keep the limits of the next one too, at the speed
//! they arrive there with (the both-ends constraint of the passes' intervals, where the limits
//! are no lines).

use super::lines::Interval;
use crate::tolerance::SOLVED;

/// The arriving speed² is kept this much (relative) below the next point's cap, so that the
/// rounding of ω = q′·√v does not break the speed limit that made the cap (a few ε).
const BELOW_CAP: f64 = 1e-12;

/// Evaluations at most of the next point's interval for each end of the accelerations that
/// arrive there: a fixed-point step moves the end by 2·Δs·(slope of the next point's end in u)
/// of the last move, mostly a part in 10³ on a grid of thousands of points, so one or two
/// settle it; more where a limit bounds the arriving speed more than the acceleration (traction
/// at a curve, a motor braking on its back-EMF): `every_interval_keeps_the_limits_at_both_ends`
/// measures what is left.
const ARRIVING_STEPS: usize = 4;

/// The accelerations `here` (those of a point at speed² `u`) that also keep the limits of the
/// next point, `next(v)`, at the speed² v = u + 2·a·Δs they arrive with (`d` = Δs, `cap` the
/// next point's speed² cap): each end is the fixed point a = end(v(a)), from `here`'s own
/// end. Crossed ends where none is left; `None` where the next point breaks a limit whatever
/// the acceleration.
///
/// Where the next point's end moves faster than the acceleration that reaches it
/// (|2·Δs·end′| > 1: at a corner nearly stopped at, where ṡ² weighs heavily on the torque),
/// the steps swing wider and wider around the fixed point instead of settling, and the last
/// step's end is no bound at all: too tight, it emptied the interval at a speed the backward
/// pass had found controllable, and the forward pass stopped there. Where it leaves no
/// acceleration, the steps tried bracket the fixed point (one keeps the end, one past it does
/// not) and bisection finds it. Only there: elsewhere the steps' end stands as it was (one
/// too loose is caught by `check` and repaired, one too tight but not empty only slows the
/// timing), and so do the timings it gave. A planner's limits, which nothing repairs, are no
/// part of `next`: they are lines in the acceleration, kept exactly before
/// (`Planner::arriving`).
pub fn arriving(
    next: &dyn Fn(f64) -> Option<Interval>,
    here: Interval,
    u: f64,
    d: f64,
    cap: f64,
) -> Option<Interval> {
    // The arriving speed² stays within [0, cap]: the passes keep it there themselves.
    let top = cap * (1.0 - BELOW_CAP);
    // max/min rather than clamp, which panics on a NaN bound.
    let v = |a: f64| (u + 2.0 * d * a).max(0.0).min(top);
    let brake = -u / (2.0 * d);
    let reach = if top.is_finite() {
        (top - u) / (2.0 * d)
    } else {
        f64::INFINITY
    };
    let start = |a: f64| if a.is_finite() { a } else { 0.0 };
    let clamp = |a: f64| a.max(brake).min(reach);
    let upper = |a: f64| Some(next(v(a))?.1);
    let lower = |a: f64| Some(next(v(a))?.0);
    let hi = fixed_point(&upper, start(here.1.min(reach)), &clamp, End::Upper)?;
    let lo = fixed_point(&lower, start(here.0.max(brake)), &clamp, End::Lower)?;
    let crossed = here.0.max(lo.end) > here.1.min(hi.end);
    let hi = match hi.bracket {
        Some(b) if crossed => bisected(&upper, b, End::Upper)?,
        _ => hi.end,
    };
    let lo = match lo.bracket {
        Some(b) if crossed => bisected(&lower, b, End::Lower)?,
        _ => lo.end,
    };
    Some((here.0.max(lo), here.1.min(hi)))
}

/// Bisection steps at most: halving the widest finite bracket (< 2¹⁰²⁴) down to [`SOLVED`]
/// (at least 10⁻¹⁰ wide) takes fewer than 1 060; a bracket of accelerations mostly takes 40.
const BISECTIONS: usize = 1100;

/// Which end of the accelerations a fixed point is: an acceleration y keeps the next point's
/// upper end where y ≤ end(y), its lower end where y ≥ end(y).
#[derive(Clone, Copy, PartialEq, Eq)]
enum End {
    Upper,
    Lower,
}

impl End {
    /// Whether y keeps this end, `x` = end(y).
    fn keeps(self, y: f64, x: f64) -> bool {
        match self {
            End::Upper => y <= x,
            End::Lower => y >= x,
        }
    }
}

/// What the steps towards a fixed point found.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Steps {
    /// The end at the last step.
    end: f64,
    /// Where the steps swung wider instead of settling: an acceleration tried that keeps the
    /// end and one beyond it that does not (see [`bracket`]).
    bracket: Option<(f64, f64)>,
}

/// The fixed point of `end` (the next point's end at the speed an acceleration arrives with)
/// from `y0`, by plain steps until they settle or [`ARRIVING_STEPS`] are taken; `clamp` keeps
/// the points tried within the accelerations the passes allow. (A secant step on the gap
/// end(y) − y was tried: kinks in `end`, where a wheel stops or its motor's free current
/// turns, sent it astray on jittered paths.)
fn fixed_point(
    end: &dyn Fn(f64) -> Option<f64>,
    y0: f64,
    clamp: &dyn Fn(f64) -> f64,
    side: End,
) -> Option<Steps> {
    // Settled, or clamped where it was (at the speed cap, or braking to rest): nothing moves.
    let done = |y: f64, x: f64| {
        !x.is_finite()
            || (x - y).abs() <= SOLVED * (1.0 + x.abs())
            || clamp(x).to_bits() == y.to_bits()
    };
    let mut tried = [(f64::NAN, f64::NAN); ARRIVING_STEPS];
    let (mut y, mut x) = (y0, end(y0)?);
    tried[0] = (y, x);
    for slot in tried.iter_mut().skip(1) {
        if done(y, x) {
            return Some(Steps {
                end: x,
                bracket: None,
            });
        }
        y = clamp(x);
        x = end(y)?;
        *slot = (y, x);
    }
    if done(y, x) {
        return Some(Steps {
            end: x,
            bracket: None,
        });
    }
    // Settling, if slowly, the last step's end is near the fixed point; swinging wider, it
    // is no bound.
    let gap = |(y, x): (f64, f64)| (x - y).abs();
    let wider = gap(tried[ARRIVING_STEPS - 1]) > gap(tried[ARRIVING_STEPS - 2]);
    Some(Steps {
        end: x,
        bracket: wider.then(|| bracket(&tried, side)).flatten(),
    })
}

/// Among the accelerations `tried` (each y with end(y)), the one nearest the fixed point that
/// keeps the end (the largest for the upper end, the least for the lower) and the nearest
/// beyond it that does not; `None` without such a pair.
fn bracket(tried: &[(f64, f64)], side: End) -> Option<(f64, f64)> {
    // Along `beyond`, from keeping the end to breaking it.
    let beyond = |a: f64, b: f64| match side {
        End::Upper => a < b,
        End::Lower => a > b,
    };
    let kept = tried
        .iter()
        .filter(|&&(y, x)| y.is_finite() && side.keeps(y, x))
        .map(|&(y, _)| y)
        .reduce(|a, b| if beyond(a, b) { b } else { a })?;
    let broken = tried
        .iter()
        .filter(|&&(y, x)| y.is_finite() && !side.keeps(y, x) && beyond(kept, y))
        .map(|&(y, _)| y)
        .reduce(|a, b| if beyond(a, b) { a } else { b })?;
    Some((kept, broken))
}

/// The fixed point of `end` between `kept` (an acceleration that keeps the end) and `broken`
/// (one that does not), by bisection to [`SOLVED`]: the side that keeps it.
fn bisected(
    end: &dyn Fn(f64) -> Option<f64>,
    (kept, broken): (f64, f64),
    side: End,
) -> Option<f64> {
    let (mut kept, mut broken) = (kept, broken);
    for _ in 0..BISECTIONS {
        if (broken - kept).abs() <= SOLVED * (1.0 + kept.abs()) {
            break;
        }
        let mid = 0.5 * (kept + broken);
        if side.keeps(mid, end(mid)?) {
            kept = mid;
        } else {
            broken = mid;
        }
    }
    Some(kept)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The next point's end in v = u + 2·a·Δs, steeper than the step can follow
    /// (2·Δs·K = 3 with Δs = 10⁻⁴, u = 10⁻³): the upper end 1 − K·(v − 1.1·10⁻³) has its fixed
    /// point at a = 0.625, the lower end −1 − K·(v − 1.1·10⁻³) at a = 0.125.
    const K: f64 = 1.5e4;
    const AT: f64 = 1.1e-3;
    const U: f64 = 1e-3;
    const D: f64 = 1e-4;

    /// Steps that swing wider around the fixed point, their last end below the lower one
    /// (the sharp corner of the property test, at the speed the backward pass found
    /// controllable): the interval is the point's own, up to the fixed point, not empty.
    #[test]
    fn steps_that_swing_wider_are_bisected_where_they_leave_no_acceleration() {
        let upper_steep = |v: f64| Some((-10.0, 1.0 - K * (v - AT)));
        // Plain steps from 0.6 end at 0.625 − 0.025·3⁴ = −1.4, below the lower end −1.
        let clamp = |a: f64| a.max(-U / (2.0 * D));
        let upper = |a: f64| Some(upper_steep(U + 2.0 * D * a)?.1);
        let steps = fixed_point(&upper, 0.6, &clamp, End::Upper).unwrap();
        assert!((steps.end + 1.4).abs() < 1e-9, "{steps:?}");
        let (kept, broken) = steps.bracket.unwrap();
        assert!((kept - 0.6).abs() < 1e-12 && (broken - 0.7).abs() < 1e-12);
        let root = bisected(&upper, (kept, broken), End::Upper).unwrap();
        assert!(
            root <= 0.625 + 1e-15 && 0.625 - root <= 2.0 * SOLVED,
            "{root}"
        );
        assert_eq!(
            arriving(&upper_steep, (-1.0, 0.6), U, D, f64::INFINITY),
            Some((-1.0, 0.6))
        );
        // The lower end: from 0.15 the steps end at 0.125 + 0.025·3⁴ = 2.15, above the
        // upper end 1.
        let lower_steep = |v: f64| Some((-1.0 - K * (v - AT), 10.0));
        let lower = |a: f64| Some(lower_steep(U + 2.0 * D * a)?.0);
        let steps = fixed_point(&lower, 0.15, &clamp, End::Lower).unwrap();
        assert!((steps.end - 2.15).abs() < 1e-9, "{steps:?}");
        let (kept, broken) = steps.bracket.unwrap();
        assert!((kept - 0.15).abs() < 1e-12 && (broken - 0.05).abs() < 1e-12);
        let root = bisected(&lower, (kept, broken), End::Lower).unwrap();
        assert!(
            root >= 0.125 - 1e-15 && root - 0.125 <= 2.0 * SOLVED,
            "{root}"
        );
        assert_eq!(
            arriving(&lower_steep, (0.15, 1.0), U, D, f64::INFINITY),
            Some((0.15, 1.0))
        );
    }

    /// Steps that settle, or swing wider without leaving the interval empty, keep their end
    /// as it was (the timings they gave stay the same); steps that swing narrower, too.
    #[test]
    fn steps_that_settle_or_leave_room_keep_their_end() {
        // A gentle end (2·Δs·k = 0.02): settled, no bracket.
        let gentle = |v: f64| Some((-10.0, 1.0 - 100.0 * (v - AT)));
        let upper = |a: f64| Some(gentle(U + 2.0 * D * a)?.1);
        let steps = fixed_point(&upper, 0.9, &|a| a, End::Upper).unwrap();
        assert_eq!(steps.bracket, None);
        // From above the fixed point the steep end swings to 6.7, the point's own end stands.
        let steep = |v: f64| Some((-10.0, 1.0 - K * (v - AT)));
        let (lo, hi) = arriving(&steep, (-1.0, 0.7), U, D, f64::INFINITY).unwrap();
        assert_eq!((lo, hi), (-1.0, 0.7));
        // Narrower swings (2·Δs·k = 0.9): no bracket, the last step's end.
        let narrowing = |v: f64| Some((-10.0, 1.0 - 4.5e3 * (v - AT)));
        let upper = |a: f64| Some(narrowing(U + 2.0 * D * a)?.1);
        let steps = fixed_point(&upper, 0.9, &|a| a, End::Upper).unwrap();
        assert_eq!(steps.bracket, None);
    }
}
