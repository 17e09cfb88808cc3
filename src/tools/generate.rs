//! Sample paths for trying the tool and for tests (`omnidrive gen`): a line, a circle, a
//! figure eight and a spin in place, in pose form, starting and ending at rest.
//!
//! Every shape is traversed with the quintic time scaling s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/T,
//! whose first and second derivatives vanish at both ends, so the cart starts and stops at
//! rest with zero acceleration.

use std::f64::consts::TAU;

use crate::error::{Error, Field, OptionProblem, Overflow, Range, Result, Unit};
use crate::path::integrate::Unwrapper;

/// The shapes `gen` knows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// Straight along +x, `length` metres.
    Line { length: f64 },
    /// Once round a circle of `radius` counter-clockwise, starting at the origin along +x.
    Circle { radius: f64 },
    /// A lemniscate of Gerono, x = a·sin 2πs, y = (a/2)·sin 4πs, through the origin.
    Lemniscate { radius: f64 },
    /// `turns` counter-clockwise turns in place.
    Spin { turns: f64 },
}

/// Which way the cart faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Heading {
    /// Always φ = 0 (an omnidirectional cart can translate without turning).
    #[default]
    Fixed,
    /// Along the path's tangent, unwrapped (undefined for a spin, which turns anyway).
    Tangent,
}

/// A path to generate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSpec {
    /// Shape and size.
    pub shape: Shape,
    /// Heading rule.
    pub heading: Heading,
    /// Duration T, s.
    pub duration: f64,
    /// Samples per second; duration·rate + 1 samples, both ends included.
    pub rate: f64,
}

/// Quintic time scaling: position along the path, 0 → 1.
pub fn quintic(tau: f64) -> f64 {
    tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
}

impl PathSpec {
    /// Checks the numbers and returns the number of samples.
    pub fn samples(&self) -> Result<u64> {
        let bad = |field, problem| Err(Error::option(field, problem));
        let range = OptionProblem::out_of_range;
        if !(self.duration.is_finite() && self.duration > 0.0) {
            let problem = range(self.duration, Range::Positive, Unit::Seconds);
            return bad(Field::Duration, problem);
        }
        if !(self.rate.is_finite() && self.rate > 0.0) {
            let problem = range(self.rate, Range::Positive, Unit::SamplesPerSecond);
            return bad(Field::GenRate, problem);
        }
        let size = match self.shape {
            Shape::Line { length } => length,
            Shape::Circle { radius } | Shape::Lemniscate { radius } => radius,
            Shape::Spin { turns } => turns,
        };
        if !size.is_finite() {
            let field = match self.shape {
                Shape::Line { .. } => Field::Length,
                Shape::Circle { .. } | Shape::Lemniscate { .. } => Field::Radius,
                Shape::Spin { .. } => Field::Turns,
            };
            return bad(field, range(size, Range::Finite, Unit::None));
        }
        // The largest coordinate or heading the shape reaches must be a number too.
        let extent = match self.shape {
            Shape::Line { length } => length,
            Shape::Circle { radius } => 2.0 * radius,
            Shape::Lemniscate { radius } => radius,
            Shape::Spin { turns } => TAU * turns,
        };
        if !extent.is_finite() {
            return match self.shape {
                Shape::Circle { .. } | Shape::Lemniscate { .. } => bad(
                    Field::Radius,
                    OptionProblem::Overflows {
                        what: Overflow::Coordinates,
                    },
                ),
                _ => bad(
                    Field::Turns,
                    OptionProblem::Overflows {
                        what: Overflow::Heading,
                    },
                ),
            };
        }
        let steps = self.duration * self.rate;
        let intervals = steps.round();
        if (steps - intervals).abs() > 1e-9 * intervals.max(1.0) {
            return bad(
                Field::GenRate,
                OptionProblem::NotWholeSteps {
                    rate: self.rate,
                    other: Field::Duration,
                    duration: self.duration,
                    steps,
                    suggestion: intervals.max(1.0) / self.duration,
                },
            );
        }
        if !(2.0..=1e9).contains(&intervals) {
            return bad(
                Field::GenRate,
                OptionProblem::SampleCount {
                    other: Field::Duration,
                    min: 3,
                    max: 1_000_000_001,
                },
            );
        }
        Ok(intervals as u64 + 1)
    }

    /// Every sample (t, [x, y, φ]) in order, the tangent heading unwrapped.
    pub fn rows(&self) -> Result<impl Iterator<Item = (f64, [f64; 3])> + '_> {
        let n = self.samples()?;
        let mut unwrap = Unwrapper::default();
        Ok((0..n).map(move |k| {
            let (t, [x, y, phi]) = self.pose(k, n);
            (t, [x, y, unwrap.next(phi)])
        }))
    }

    /// The pose (x, y, φ) at sample `k` of `n` (φ in (−π, π] for the tangent heading).
    pub fn pose(&self, k: u64, n: u64) -> (f64, [f64; 3]) {
        let tau = k as f64 / (n - 1) as f64;
        let t = tau * self.duration;
        let s = quintic(tau);
        // Point and tangent direction (derivative with respect to s) of the shape.
        let (x, y, dx, dy) = match self.shape {
            Shape::Line { length } => (length * s, 0.0, length, 0.0),
            Shape::Circle { radius } => {
                let (sn, cs) = (TAU * s).sin_cos();
                (radius * sn, radius * (1.0 - cs), cs, sn)
            }
            Shape::Lemniscate { radius } => {
                let (s2, c2) = (TAU * s).sin_cos();
                let (s4, c4) = (2.0 * TAU * s).sin_cos();
                (radius * s2, 0.5 * radius * s4, c2, c4)
            }
            Shape::Spin { turns } => return (t, [0.0, 0.0, TAU * turns * s]),
        };
        let phi = match (self.heading, self.shape) {
            (Heading::Fixed, _) => 0.0,
            // The circle's tangent turns uniformly: 2π·s, continuous.
            (Heading::Tangent, Shape::Circle { radius }) => TAU * s * radius.signum(),
            (Heading::Tangent, _) => dy.atan2(dx),
        };
        (t, [x, y, phi])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quintic_rests_at_both_ends() {
        assert_eq!((quintic(0.0), quintic(1.0)), (0.0, 1.0));
        // Rest at the ends: the mean speed over a step of h is O(h²), i.e. 10h², not O(1).
        let h = 1e-3;
        assert!(quintic(h) / h < 1.1e-5);
        assert!((1.0 - quintic(1.0 - h)) / h < 1.1e-5);
    }
}
