//! Why a path cannot be retimed, typed: the library's message names its fields, the binary
//! renders the same problem with its flags ([`RetimeProblem::named`]).

use std::fmt;

use super::Field;

/// Where on the input path a problem is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputSample {
    /// 1-based index of the input's sample.
    pub number: usize,
    /// Its time in the input, s; `None` for an input without timing (a planner's path).
    pub t: Option<f64>,
}

impl fmt::Display for InputSample {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.t {
            Some(t) => write!(
                f,
                "the path's sample {} (t = {t} in the input)",
                self.number
            ),
            None => write!(f, "the path's point {}", self.number),
        }
    }
}

impl RetimeProblem {
    /// The same problem at input samples without times (an input whose times carry no
    /// timing).
    pub(crate) fn untimed(mut self) -> RetimeProblem {
        match &mut self {
            RetimeProblem::Unbounded { at } | RetimeProblem::Infeasible { at, .. } => at.t = None,
            _ => {}
        }
        self
    }
}

/// One end of the path.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathEnd {
    /// Its first pose ([`Field::StartSpeed`]).
    Start,
    /// Its last pose ([`Field::EndSpeed`]).
    End,
}

impl PathEnd {
    /// `start` or `end`.
    pub fn name(self) -> &'static str {
        match self {
            PathEnd::Start => "start",
            PathEnd::End => "end",
        }
    }

    /// The option that sets the speed there.
    pub fn field(self) -> Field {
        match self {
            PathEnd::Start => Field::StartSpeed,
            PathEnd::End => Field::EndSpeed,
        }
    }
}

/// Why the path cannot be retimed.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum RetimeProblem {
    /// The robot file gives no limit to time by.
    NoLimits,
    /// Every pose is the same.
    NoPath,
    /// No limit binds the motion near a sample.
    Unbounded {
        /// Where.
        at: InputSample,
    },
    /// No timing keeps the limits at a sample (the solver found none).
    Infeasible {
        /// Where.
        at: InputSample,
        /// Rounds of repair before (0: the first solution failed).
        repairs: usize,
        /// The path was resampled at [`Field::RetimeRate`] (a higher one may help).
        resampled: bool,
        /// Without the margin, a timing of this duration (s) keeps every limit.
        without_margin: Option<(f64, f64)>,
    },
    /// The timing still breaks a limit after the rounds of repair.
    StillBroken {
        /// Rounds of repair done.
        rounds: usize,
        /// Time of the first broken row, s.
        t: f64,
    },
    /// No timing keeps the limits (the solver benchmark's first solution).
    NoTiming,
    /// A speed at an end of the path where it only turns in place (no reference point speed
    /// to give).
    SpinAtEnd {
        /// Which end.
        end: PathEnd,
        /// The speed asked for, m/s.
        speed: f64,
    },
    /// A speed at an end of the path that the limits there do not allow.
    EndTooFast {
        /// Which end.
        end: PathEnd,
        /// The speed asked for, m/s.
        speed: f64,
        /// The highest speed the limits allow there, m/s (0: none).
        most: f64,
    },
    /// No timing from the start speed keeps the limits (it cannot slow down in time, or the
    /// limits break at that speed at the start).
    StartUnkept {
        /// The start speed asked for, m/s.
        speed: f64,
    },
    /// The limits do not let the path reach its end speed by its end.
    EndUnreached {
        /// The end speed asked for, m/s.
        speed: f64,
        /// The highest speed the path can end at, m/s.
        reached: f64,
    },
    /// A limit zone outside the path, or ending before it starts.
    BadZone {
        /// The zone's index in the options' list (0-based).
        zone: usize,
        /// Its first and last input sample (0-based).
        from: usize,
        /// See `from`.
        to: usize,
        /// The input's samples.
        samples: usize,
    },
}

impl RetimeProblem {
    /// The message, naming fields with `name` (the library's names are [`Field`]'s
    /// `Display`; the binary passes its flags).
    pub fn named<'a, F>(&'a self, name: &'a F) -> impl fmt::Display + 'a
    where
        F: Fn(Field) -> String,
    {
        Named(self, name)
    }
}

impl fmt::Display for RetimeProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        Named(self, &|field: Field| field.to_string()).fmt(f)
    }
}

/// A problem rendered with a naming of fields.
struct Named<'a, F>(&'a RetimeProblem, &'a F);

impl<F: Fn(Field) -> String> fmt::Display for Named<'_, F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            RetimeProblem::NoLimits => write!(
                f,
                "nothing bounds the speed: the robot file gives no max_speed, max_torque, \
                 motor or wheel_friction (and no mass for the motor and traction limits)"
            ),
            RetimeProblem::NoPath => write!(f, "every pose is the same: there is no path to time"),
            RetimeProblem::Unbounded { at } => write!(
                f,
                "nothing bounds the speed near {at}: none of the limits the robot file gives \
                 binds this motion"
            ),
            RetimeProblem::Infeasible {
                at,
                repairs: 0,
                without_margin,
                ..
            } => {
                write!(
                    f,
                    "no timing keeps the limits at {at}: a limit is broken even at rest there, \
                     or no acceleration that starts or stops the robot there keeps them all"
                )?;
                if let Some((margin, duration)) = without_margin {
                    write!(
                        f,
                        "; it is the margin ({margin}) that cannot be met there: without it a \
                         timing of {duration:.3} s keeps every limit"
                    )?;
                }
                Ok(())
            }
            RetimeProblem::Infeasible {
                at,
                repairs,
                resampled,
                ..
            } => {
                write!(
                    f,
                    "after {repairs} rounds of aiming lower where check found a limit broken, \
                     no timing keeps the limits at {at}"
                )?;
                if *resampled {
                    write!(
                        f,
                        "; a higher {} samples the motion closely enough for check",
                        (self.1)(Field::RetimeRate)
                    )?;
                }
                Ok(())
            }
            RetimeProblem::StillBroken { rounds, t } => write!(
                f,
                "the timing still breaks a limit after {rounds} rounds of repair (first at t = {t})"
            ),
            RetimeProblem::NoTiming => write!(f, "no timing keeps the limits"),
            planner @ (RetimeProblem::SpinAtEnd { .. }
            | RetimeProblem::EndTooFast { .. }
            | RetimeProblem::StartUnkept { .. }
            | RetimeProblem::EndUnreached { .. }
            | RetimeProblem::BadZone { .. }) => self.planner(planner, f),
        }
    }
}

/// A speed with at most six decimals, as a person writes it (a path's own 3.05857973409228
/// m/s reads 3.05858).
fn short(v: f64) -> String {
    let text = format!("{v:.6}");
    text.trim_end_matches('0').trim_end_matches('.').to_string()
}

impl<F: Fn(Field) -> String> Named<'_, F> {
    /// The problems of the planner's limits and the path's end speeds.
    fn planner(&self, problem: &RetimeProblem, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match problem {
            RetimeProblem::SpinAtEnd { end, speed } => write!(
                f,
                "{} {} m/s: the path only turns in place at its {}, where it has no speed \
                 along the path to give",
                (self.1)(end.field()),
                short(*speed),
                end.name()
            ),
            RetimeProblem::EndTooFast { end, speed, most } => write!(
                f,
                "{} {} m/s is more than the limits allow at the path's {} ({most:.4} m/s \
                 at most)",
                (self.1)(end.field()),
                short(*speed),
                end.name()
            ),
            RetimeProblem::StartUnkept { speed } => write!(
                f,
                "{} {} m/s: no timing from that speed keeps the limits (the path cannot \
                 slow down from it in time, or a limit is broken at it at the start)",
                (self.1)(Field::StartSpeed),
                short(*speed)
            ),
            RetimeProblem::EndUnreached { speed, reached } => write!(
                f,
                "{} {} m/s cannot be reached: the limits let the path end at {reached:.4} \
                 m/s at most",
                (self.1)(Field::EndSpeed),
                short(*speed)
            ),
            RetimeProblem::BadZone {
                zone,
                from,
                to,
                samples,
            } => write!(
                f,
                "limit zone {zone} (samples {from} to {to}) is not a stretch of the path's \
                 {samples} samples (0-based, from ≤ to)"
            ),
            // Only the problems above are passed here.
            other => write!(f, "{other:?}"),
        }
    }
}
