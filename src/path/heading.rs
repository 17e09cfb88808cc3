//! How far and how fast a path's heading turns: the sign that a heading in degrees was read
//! as radians, which every command that reads a trajectory warns about the same way.

use super::State;

/// The range and the peak rate of the heading over a path's states.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingSpan {
    lo: f64,
    hi: f64,
    peak_rate: f64,
}

impl Default for HeadingSpan {
    fn default() -> Self {
        HeadingSpan {
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
            peak_rate: 0.0,
        }
    }
}

impl HeadingSpan {
    /// One more state.
    pub fn push(&mut self, s: &State) {
        self.lo = self.lo.min(s.pose[2]);
        self.hi = self.hi.max(s.pose[2]);
        self.peak_rate = self.peak_rate.max(s.vel[2].abs());
    }

    /// Smallest and largest heading φ (rad, unwrapped or integrated); (∞, −∞) before any state.
    pub fn range(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    /// Largest |φ̇|, rad/s.
    pub fn peak_rate(&self) -> f64 {
        self.peak_rate
    }

    /// A heading that spans more than a turn at more than 20 rad/s (three turns a second) is
    /// most likely in degrees but read as radians: a planner's yaw in degrees gives wheel
    /// speeds in the hundreds of rad/s without a word otherwise.
    pub fn looks_like_degrees(&self) -> bool {
        self.hi - self.lo > std::f64::consts::TAU && self.peak_rate > 20.0
    }

    /// What a heading that [looks like degrees](Self::looks_like_degrees) shows, as a
    /// question (each front end adds how to say degrees): "the heading spans 90 rad and turns
    /// up to 34 rad/s: is it in degrees?".
    pub fn degrees_question(&self) -> Option<String> {
        self.looks_like_degrees().then(|| {
            format!(
                "the heading spans {:.0} rad and turns up to {:.0} rad/s: is it in degrees?",
                self.hi - self.lo,
                self.peak_rate
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{Pose, WorldAccel, WorldTwist};

    fn state(phi: f64, rate: f64) -> State {
        State {
            t: 0.0,
            pose: Pose([0.0, 0.0, phi]),
            vel: WorldTwist([0.0, 0.0, rate]),
            acc: WorldAccel([0.0; 3]),
        }
    }

    #[test]
    fn degrees_read_as_radians_look_like_degrees() {
        let mut span = HeadingSpan::default();
        assert!(!span.looks_like_degrees());
        span.push(&state(0.0, 0.0));
        span.push(&state(90.0, 45.0));
        assert!(span.looks_like_degrees());
        assert_eq!((span.range(), span.peak_rate()), ((0.0, 90.0), 45.0));
        assert_eq!(
            span.degrees_question().as_deref(),
            Some("the heading spans 90 rad and turns up to 45 rad/s: is it in degrees?")
        );
        // Two turns at 3 rad/s, or 90 rad/s over half a turn: radians.
        let mut slow = HeadingSpan::default();
        slow.push(&state(0.0, 3.0));
        slow.push(&state(12.6, 3.0));
        assert!(!slow.looks_like_degrees());
        assert_eq!(slow.degrees_question(), None);
        let mut short = HeadingSpan::default();
        short.push(&state(0.0, 90.0));
        short.push(&state(3.0, 90.0));
        assert!(!short.looks_like_degrees());
    }
}
