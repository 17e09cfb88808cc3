//! Integration along the path (SPEC 3): numpy.unwrap of a heading and the trapezoid rule of
//! document equation 4.8, one sample at a time; and the rule that time strictly increases.

use std::f64::consts::{PI, TAU};

use crate::error::{Error, Result, RowProblem};
use crate::frame::{Frame, Pose, WorldTwist, to_world};

/// Running state of numpy.unwrap, one sample at a time.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unwrapper {
    previous: Option<f64>,
    correction: f64,
}

impl Unwrapper {
    /// The unwrapped value of the next sample `p` (radians), numpy.unwrap semantics.
    pub fn next(&mut self, p: f64) -> f64 {
        if let Some(prev) = self.previous {
            let dd = p - prev;
            // numpy computes the correction everywhere and keeps it where |dd| ≥ π; computing
            // it only there gives the same numbers without a remainder per sample.
            if dd.abs() >= PI {
                let mut ddmod = (dd + PI).rem_euclid(TAU) - PI;
                if ddmod == -PI && dd > 0.0 {
                    ddmod = PI;
                }
                self.correction += ddmod - dd;
            }
        }
        self.previous = Some(p);
        p + self.correction
    }
}

/// Fails unless `t` (on `line`) comes strictly after the previous sample's `prev_t`.
pub fn check_increasing(t: f64, line: u64, prev_t: f64, prev_line: u64) -> Result<()> {
    if t > prev_t {
        return Ok(());
    }
    Err(Error::Row {
        line,
        problem: RowProblem::NotIncreasing {
            t,
            previous_line: prev_line,
            previous_t: prev_t,
        },
    })
}

/// Trapezoid integration of a twist into a pose (SPEC 3, document equation 4.8), one sample
/// at a time: first the heading, then the world velocity (rotated from the body frame at the
/// new heading when the twist is a body twist), then x and y.
#[derive(Debug, Clone, Copy)]
pub struct Integrator {
    start: Pose,
    /// Time, pose and world twist of the previous sample.
    previous: Option<(f64, [f64; 3], [f64; 3])>,
}

impl Integrator {
    /// Starts at pose `start` (x, y, φ in radians) at the first sample.
    pub fn new(start: Pose) -> Self {
        Integrator {
            start,
            previous: None,
        }
    }

    /// The pose and world twist at time `t`, given the velocity `v` (in `frame`) and heading
    /// rate `omega` there.
    pub fn next(&mut self, t: f64, v: [f64; 2], omega: f64, frame: Frame) -> (Pose, WorldTwist) {
        let phi = match self.previous {
            None => self.start[2],
            Some((t0, p, w)) => p[2] + 0.5 * (w[2] + omega) * (t - t0),
        };
        let [vx, vy] = match frame {
            Frame::Body => to_world(phi.sin_cos(), v),
            Frame::World => v,
        };
        let (x, y) = match self.previous {
            None => (self.start[0], self.start[1]),
            Some((t0, p, w)) => {
                let dt = t - t0;
                (p[0] + 0.5 * (w[0] + vx) * dt, p[1] + 0.5 * (w[1] + vy) * dt)
            }
        };
        let (pose, twist) = ([x, y, phi], [vx, vy, omega]);
        self.previous = Some((t, pose, twist));
        (Pose(pose), WorldTwist(twist))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwrap_follows_numpy() {
        // numpy.unwrap([0, 3, -3, 0.5, 7]) = [0, 3, 3.28318531, 0.5, 0.71681469]
        let mut u = Unwrapper::default();
        let got: Vec<f64> = [0.0, 3.0, -3.0, 0.5, 7.0]
            .iter()
            .map(|&p| u.next(p))
            .collect();
        let want = [0.0, 3.0, -3.0 + TAU, 0.5, 7.0 - TAU];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() < 1e-12, "{got:?}");
        }
    }
}
