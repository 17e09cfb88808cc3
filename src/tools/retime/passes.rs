//! The time-optimal speed profile on a grid of path points, by reachability (TOPP-RA, Pham &
//! Pham 2018) in its simplest form: the path acceleration is constant between grid points, so
//! u = ṡ² changes by 2·a·Δs over each interval.
//!
//! A backward pass finds at every point the largest u from which the robot can still brake to
//! rest at the end (the controllable set [0, c_k]); a forward pass then accelerates as hard as
//! the limits and c allow. Both passes are linear in the number of points; each point solves
//! its own bound by bisection on u, with the limits as intervals of a for a given u.

use super::bounds::Interval;
use crate::error::{Error, Result};

/// Bisection steps for a point's largest u at most (it stops at 1e-6 relative).
const STEPS: usize = 64;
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
/// gives the feasible accelerations at point k for speed² u, and `cap[k]` bounds u there.
/// Fails with the index of a point that no speed can pass. `previous`, the c of a solution
/// under looser limits, is an upper bound that is tried first: where it still holds, it is the
/// answer, so a round of local repair costs one test per unaffected point.
pub fn profile(
    ds: &[f64],
    cap: &[f64],
    interval: &dyn Fn(usize, f64) -> Option<Interval>,
    previous: Option<&[f64]>,
) -> Result<Profile, usize> {
    let m = ds.len();
    // At a rest point `check` reads the acceleration off the two intervals next to it (its
    // three-point stencil), with the robot at rest there (no rolling resistance to lean on):
    // those intervals keep the limits of the rest point too.
    let start = interval(0, 0.0).ok_or(0usize)?;
    let end = interval(m, 0.0).ok_or(m)?;
    let interval = |k: usize, u: f64| -> Option<Interval> {
        let mut r = interval(k, u)?;
        for (near, rest) in [(k < 2, start), (k + 2 >= m, end)] {
            if near {
                r = (r.0.max(rest.0), r.1.min(rest.1));
            }
        }
        (r.0 <= r.1).then_some(r)
    };
    // Backward: c_k, the largest u at k that can still reach [0, c_{k+1}].
    let mut c = vec![0.0; m + 1];
    for k in (0..m).rev() {
        let (d, next) = (ds[k], c[k + 1]);
        let ok = |u: f64| {
            interval(k, u).is_some_and(|(lo, hi)| {
                if k + 1 == m {
                    // The last interval brakes exactly to rest.
                    let a = -u / (2.0 * d);
                    return lo <= a && a <= hi;
                }
                u + 2.0 * d * lo <= next && u + 2.0 * d * hi >= 0.0
            })
        };
        let top = cap[k].min(U_MAX);
        let hint = previous.map_or(f64::INFINITY, |p| p[k]);
        c[k] = if hint <= top && ok(hint) {
            hint
        } else if ok(top) {
            top
        } else {
            // A bracket [good, bad] from c_{k+1}: braking at the deceleration possible there
            // covers about 2·Δs·|a| of u, so twice that is a first guess; then doubling,
            // then bisection to a hundredth of that guess (or 1e-6 of u).
            let mut good = 0.0;
            let mut bad = top;
            let guess = interval(k, next).map_or(0.0, |(lo, _)| -4.0 * d * lo);
            let width = if guess.is_finite() && guess > 0.0 {
                guess
            } else {
                next.max(1e-12)
            };
            let mut probe = next.max(1e-12);
            let mut step = width;
            while probe < top {
                if ok(probe) {
                    good = probe;
                    probe += step;
                    step *= 2.0;
                } else {
                    bad = probe;
                    break;
                }
            }
            let tol = (1e-2 * width).min(1e-6 * bad);
            for _ in 0..STEPS {
                let mid = 0.5 * (good + bad);
                if mid <= good || mid >= bad || bad - good <= tol {
                    break;
                }
                if ok(mid) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
            if good == 0.0 && !ok(0.0) {
                return Err(k);
            }
            good
        };
    }
    // Forward: from rest, as fast as the limits and the controllable set allow.
    let mut u = vec![0.0; m + 1];
    let mut a = vec![0.0; m];
    for k in 0..m {
        let (lo, hi) = interval(k, u[k]).ok_or(k)?;
        let d = ds[k];
        let mut acc = hi.min((c[k + 1] - u[k]) / (2.0 * d)).max(lo);
        let mut next = u[k] + 2.0 * d * acc;
        if next < 0.0 {
            next = 0.0;
            acc = -u[k] / (2.0 * d);
        }
        if next > c[k + 1] {
            next = c[k + 1];
            acc = (next - u[k]) / (2.0 * d);
        }
        if next == 0.0 && u[k] == 0.0 && k + 1 < m {
            return Err(k + 1);
        }
        u[k + 1] = next;
        a[k] = acc;
    }
    Ok(Profile { u, a, c })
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
        let p = profile(&ds, &cap, &|_, u| (u <= 1.0).then_some((-2.0, 2.0)), None).unwrap();
        let t = times(&ds, &p, 0.0).unwrap();
        assert!((t[n] - 10.5).abs() < 1e-3, "{}", t[n]);
        assert_eq!((p.u[0], p.u[n]), (0.0, 0.0));
    }

    #[test]
    fn a_point_no_speed_passes_is_named() {
        let ds = vec![1.0; 4];
        let cap = vec![f64::INFINITY; 5];
        let e = profile(&ds, &cap, &|k, _| (k != 2).then_some((-1.0, 1.0)), None).unwrap_err();
        assert_eq!(e, 2);
    }
}
