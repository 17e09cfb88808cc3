//! Sample paths for trying the tool and for tests (`omnidrive gen`): a line, a circle, a
//! figure eight, a spin in place and a path through waypoints, in pose form, starting and
//! ending at rest.
//!
//! Every shape is traversed with the quintic time scaling s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/T,
//! whose first and second derivatives vanish at both ends, so the cart starts and stops at
//! rest with zero acceleration.

mod waypoints;

use std::f64::consts::TAU;

pub use waypoints::Waypoints;

use crate::error::{Error, Field, OptionProblem, Overflow, Range, Result, Unit};
use crate::path::integrate::Unwrapper;

/// The shapes `gen` knows.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Straight, `length` metres at `angle` (radians) from +x.
    Line { length: f64, angle: f64 },
    /// Once round a circle of `radius` counter-clockwise, starting at the origin along +x.
    Circle { radius: f64 },
    /// A lemniscate of Gerono, x = a·sin 2πs, y = (a/2)·sin 4πs, through the origin.
    Lemniscate { radius: f64 },
    /// `turns` counter-clockwise turns in place.
    Spin { turns: f64 },
    /// Through every waypoint in order (a C2 spline; the heading its own, see [`Waypoints`]).
    Waypoints(Waypoints),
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
#[derive(Debug, Clone, PartialEq)]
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

/// Rates that divide `duration` into whole steps, for a `rate` that does not: the nearest
/// whole number of Hz below and the nearest above that do (searched a thousand each way),
/// else the exact rate of the nearest whole number of steps.
fn round_rates(rate: f64, duration: f64) -> Vec<f64> {
    let whole = |r: f64| {
        let steps = r * duration;
        r > 0.0 && steps >= 2.0 && (steps - steps.round()).abs() <= 1e-9 * steps
    };
    let below = (0..1000)
        .map(|k| rate.ceil() - 1.0 - k as f64)
        .take_while(|&r| r >= 1.0)
        .find(|&r| whole(r));
    let above = (0..1000)
        .map(|k| rate.floor() + 1.0 + k as f64)
        .find(|&r| whole(r));
    let found: Vec<f64> = below.into_iter().chain(above).collect();
    if found.is_empty() {
        vec![(rate * duration).round().max(2.0) / duration]
    } else {
        found
    }
}

/// Quintic time scaling: position along the path, 0 → 1.
pub fn quintic(tau: f64) -> f64 {
    tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
}

impl Shape {
    /// Refuses a size that is not a number, or whose coordinates or heading overflow.
    fn check(&self) -> Result<()> {
        let bad = |field, problem| Err(Error::option(field, problem));
        let range = OptionProblem::out_of_range;
        let size = match *self {
            Shape::Line { length, .. } => length,
            Shape::Circle { radius } | Shape::Lemniscate { radius } => radius,
            Shape::Spin { turns } => turns,
            // Checked when they were made.
            Shape::Waypoints(_) => 0.0,
        };
        if let Shape::Line { angle, .. } = *self
            && !angle.is_finite()
        {
            return bad(Field::Angle, range(angle, Range::Finite, Unit::None));
        }
        if !size.is_finite() {
            let field = match *self {
                Shape::Line { .. } => Field::Length,
                Shape::Circle { .. } | Shape::Lemniscate { .. } => Field::Radius,
                Shape::Spin { .. } | Shape::Waypoints(_) => Field::Turns,
            };
            return bad(field, range(size, Range::Finite, Unit::None));
        }
        // The largest coordinate or heading the shape reaches must be a number too.
        let extent = match *self {
            Shape::Line { length, .. } => length,
            Shape::Circle { radius } => 2.0 * radius,
            Shape::Lemniscate { radius } => radius,
            Shape::Spin { turns } => TAU * turns,
            Shape::Waypoints(_) => 0.0,
        };
        if !extent.is_finite() {
            return match self {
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
        Ok(())
    }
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
        self.shape.check()?;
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
                    suggestions: round_rates(self.rate, self.duration),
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
        let (x, y, dx, dy) = match &self.shape {
            // Along +x exactly as before angles: y is +0, never −0, on a backward line.
            Shape::Line { length, angle } if *angle == 0.0 => (length * s, 0.0, *length, 0.0),
            Shape::Line { length, angle } => {
                let (sn, cs) = angle.sin_cos();
                (length * s * cs, length * s * sn, length * cs, length * sn)
            }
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
            Shape::Waypoints(w) => return (t, w.at(s)),
        };
        let phi = match (self.heading, &self.shape) {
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
    fn suggested_rates_are_whole_numbers_of_hz_either_side() {
        assert_eq!(round_rates(7.0, 1.5), [6.0, 8.0]);
        assert_eq!(round_rates(7.5, 3.0), [7.0, 8.0]);
        assert_eq!(round_rates(10.0, 1.05), [20.0]);
        assert_eq!(round_rates(0.5, 1.5), [2.0]);
        let spec = PathSpec {
            shape: Shape::Line {
                length: 1.0,
                angle: 0.0,
            },
            heading: Heading::Fixed,
            duration: 1.5,
            rate: 7.0,
        };
        let e = spec.samples().unwrap_err().to_string();
        assert!(e.ends_with("such as 6 or 8 Hz"), "{e}");
    }

    #[test]
    fn a_line_at_an_angle_runs_along_it() {
        let spec = PathSpec {
            shape: Shape::Line {
                length: 2.0,
                angle: std::f64::consts::FRAC_PI_6,
            },
            heading: Heading::Tangent,
            duration: 1.0,
            rate: 10.0,
        };
        let rows: Vec<_> = spec.rows().unwrap().collect();
        let [x, y, phi] = rows.last().unwrap().1;
        assert!(
            (x - 3f64.sqrt()).abs() < 1e-12 && (y - 1.0).abs() < 1e-12,
            "{x} {y}"
        );
        assert!((phi - std::f64::consts::FRAC_PI_6).abs() < 1e-12);
    }

    #[test]
    fn quintic_rests_at_both_ends() {
        assert_eq!((quintic(0.0), quintic(1.0)), (0.0, 1.0));
        // Rest at the ends: the mean speed over a step of h is O(h²), i.e. 10h², not O(1).
        let h = 1e-3;
        assert!(quintic(h) / h < 1.1e-5);
        assert!((1.0 - quintic(1.0 - h)) / h < 1.1e-5);
    }
}
