//! Errors about the options a caller passes, named by the field of the library's options
//! struct that holds each one, never by a command-line flag: the binary maps a [`Field`] to
//! its flag, a Python binding would map it to its keyword argument, and both render the same
//! typed [`OptionProblem`] with [`OptionProblem::named`], naming any other field the problem
//! refers to in their own terms.

use std::fmt;

use super::columns::MapProblem;
use super::field::Field;
use super::num;

/// A range a number must lie in.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// A finite number ≥ `min`.
    AtLeast(f64),
    /// At most `max`.
    AtMost(f64),
    /// A finite number > 0.
    Positive,
    /// Any finite number.
    Finite,
    /// [`min`, `max`): `min` included, `max` not.
    HalfOpen(f64, f64),
}

/// What a number counts, for the message.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// A plain number.
    None,
    /// A speed, m/s.
    MetresPerSecond,
    /// A time, s.
    Seconds,
    /// A sampling rate, samples per second.
    SamplesPerSecond,
    /// A fraction of a limit.
    Fraction,
}

/// Why a range is what it is, when the message should say.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Why {
    /// No reason given.
    None,
    /// Accelerations need a second derivative (the least degree of the fit).
    SecondDerivative,
    /// A polynomial of higher degree cannot be fitted reliably in double precision.
    DoublePrecision,
}

/// What a field's value overflows.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Overflow {
    /// The path's coordinates (at most about 1e308 m across).
    Coordinates,
    /// The heading 2π·turns (at most about 2.8e307 turns).
    Heading,
}

/// What the robot lacks for an output the options ask for.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Lacks {
    /// The robot file gives no `mass`.
    Mass,
    /// These wheels have no `motor` (the robot has a mass).
    Motors(Vec<String>),
}

/// What is wrong with a waypoint of `gen waypoints`.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum WaypointProblem {
    /// Fewer than two points.
    TooFew {
        /// Points given.
        given: usize,
    },
    /// A coordinate or heading that is not a finite number.
    NotFinite,
    /// The same pose as the point before: no chord to time it by.
    Repeated,
}

impl fmt::Display for WaypointProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WaypointProblem::TooFew { given } => write!(
                f,
                "has {given} point{}; a path needs at least 2",
                if *given == 1 { "" } else { "s" }
            ),
            WaypointProblem::NotFinite => write!(f, "X, Y and PHI must be finite numbers"),
            WaypointProblem::Repeated => {
                write!(f, "is the pose before it again (a path needs to move)")
            }
        }
    }
}

/// What is wrong with an option's value.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum OptionProblem {
    /// A number outside its range.
    OutOfRange {
        /// The value given.
        value: f64,
        /// The range it must lie in.
        range: Range,
        /// What it counts.
        unit: Unit,
        /// Why the range is what it is.
        why: Why,
    },
    /// An even window: a centred window has an odd number of samples.
    Even {
        /// The value given.
        value: usize,
    },
    /// Must be less than another option.
    NotBelow {
        /// The value given.
        value: usize,
        /// The other option.
        other: Field,
        /// Its value.
        limit: usize,
    },
    /// So large that what it sizes overflows.
    Overflows {
        /// What overflows.
        what: Overflow,
    },
    /// Text that is none of the accepted values.
    Unknown {
        /// The text given.
        text: String,
        /// The values accepted.
        expected: &'static [&'static str],
    },
    /// The output asked for needs the robot's `mass` (and, with `motors`, a `motor` on every
    /// wheel), which the robot lacks.
    Needs {
        /// A motor on every wheel is needed too.
        motors: bool,
        /// What the robot lacks.
        lacks: Lacks,
    },
    /// A waypoint that cannot be used (`point` counts from 1), or too few of them.
    Waypoint {
        /// The point, from 1 (0: the list as a whole).
        point: usize,
        /// What is wrong with it.
        problem: WaypointProblem,
    },
    /// A rate that does not divide the duration (`other`) into whole steps.
    NotWholeSteps {
        /// The rate, Hz.
        rate: f64,
        /// The duration's field.
        other: Field,
        /// The duration, s.
        duration: f64,
        /// duration · rate.
        steps: f64,
        /// Rates that do: whole numbers of Hz near `rate` where there are, below and above.
        suggestions: Vec<f64>,
    },
    /// A rate that, times the duration (`other`), gives too few or too many samples.
    SampleCount {
        /// The duration's field.
        other: Field,
        /// Least samples.
        min: u64,
        /// Most samples.
        max: u64,
    },
    /// A rate that asks for more rows than can be written.
    TooManyRows {
        /// The rate, Hz.
        rate: f64,
        /// The rows it asks for.
        rows: f64,
        /// The duration of the timing, s.
        duration: f64,
        /// Most rows.
        max: f64,
    },
    /// A rate that gives fewer rows than a reader needs.
    TooFewRows {
        /// The rows it gives.
        rows: usize,
        /// The duration of the timing, s.
        duration: f64,
        /// Least rows.
        min: usize,
    },
    /// A rate so low that the heading turns more than π between two rows.
    HeadingJump {
        /// The turn, rad.
        turn: f64,
        /// Time of the first row, s.
        from: f64,
        /// Time of the second row, s.
        to: f64,
    },
    /// One entry of a column map is bad.
    Map {
        /// The entry, `NAME=COLUMN` as given.
        entry: String,
        /// What is wrong with it.
        problem: MapProblem,
    },
    /// A column name that neither file has.
    NoSuchColumn {
        /// The name.
        column: String,
    },
}

impl OptionProblem {
    /// A number `value` outside `range`, for no reason the message need give.
    pub fn out_of_range(value: f64, range: Range, unit: Unit) -> Self {
        OptionProblem::OutOfRange {
            value,
            range,
            unit,
            why: Why::None,
        }
    }

    /// The message, naming any other field with `name` (the library's own names are
    /// [`Field`]'s `Display`; the binary passes its flags). It follows the name of the field
    /// itself: `<field> <message>`.
    pub fn named<'a, F>(&'a self, name: &'a F) -> impl fmt::Display + 'a
    where
        F: Fn(Field) -> String,
    {
        Named(self, name)
    }
}

impl fmt::Display for OptionProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        Named(self, &|field: Field| field.to_string()).fmt(f)
    }
}

/// [`OptionProblem::NotWholeSteps`], the duration's field named `other`.
fn not_whole_steps(f: &mut fmt::Formatter<'_>, p: &OptionProblem, other: String) -> fmt::Result {
    let OptionProblem::NotWholeSteps {
        rate,
        duration,
        steps,
        suggestions,
        ..
    } = p
    else {
        return Ok(());
    };
    let list: Vec<String> = suggestions.iter().map(|r| r.to_string()).collect();
    write!(
        f,
        "({rate} Hz) does not divide {other} ({duration} s) into whole steps ({steps} of \
         them); choose a rate that does, such as {} Hz",
        list.join(" or ")
    )
}

/// A problem rendered with a naming of fields.
struct Named<'a, F>(&'a OptionProblem, &'a F);

impl<F: Fn(Field) -> String> fmt::Display for Named<'_, F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = self.1;
        match self.0 {
            OptionProblem::OutOfRange {
                value,
                range,
                unit,
                why,
            } => {
                range_text(f, *range, *unit)?;
                write!(f, "{why}, got {value}")
            }
            OptionProblem::Even { value } => write!(f, "must be odd, got {value}"),
            OptionProblem::NotBelow {
                value,
                other,
                limit,
            } => write!(f, "({value}) must be less than {} ({limit})", name(*other)),
            OptionProblem::Overflows { what } => write!(f, "is too large: {what}"),
            OptionProblem::Unknown { text, expected } => {
                let (last, rest) = expected.split_last().unwrap_or((&"", &[]));
                write!(f, "expected ")?;
                if !rest.is_empty() {
                    write!(f, "{} or ", rest.join(", "))?;
                }
                write!(f, "{last}, got \"{text}\"")
            }
            OptionProblem::Needs {
                motors: true,
                lacks,
            } => write!(f, "needs `mass` and a `motor` on every wheel; {lacks}"),
            OptionProblem::Needs { motors: false, .. } => {
                write!(f, "needs `mass` in the robot file")
            }
            OptionProblem::NotWholeSteps { other, .. } => not_whole_steps(f, self.0, name(*other)),
            OptionProblem::Waypoint { point: 0, problem } => write!(f, "{problem}"),
            OptionProblem::Waypoint { point, problem } => write!(f, "point {point}: {problem}"),
            OptionProblem::SampleCount { other, min, max } => write!(
                f,
                "times {} must give between {min} and {} samples",
                name(*other),
                count(*max)
            ),
            OptionProblem::TooManyRows {
                rate,
                rows,
                duration,
                max,
            } => write!(
                f,
                "({rate} Hz) asks for {rows:.3e} rows over {duration:.3} s; at most {max:e}"
            ),
            OptionProblem::TooFewRows {
                rows,
                duration,
                min,
            } => write!(
                f,
                "gives {rows} samples over {duration:.3} s; a reader needs at least {min}"
            ),
            OptionProblem::HeadingJump { turn, from, to } => write!(
                f,
                "is too low: the heading turns {turn:.3} rad between the samples at t = {from:.4} s \
                 and {to:.4} s, which a reader would unwrap into a different motion (more than π)"
            ),
            OptionProblem::Map { entry, problem } => write!(f, "{entry}: {problem}"),
            OptionProblem::NoSuchColumn { column } => {
                write!(f, "names '{column}', a column neither file has")
            }
        }
    }
}

impl fmt::Display for Why {
    /// The reason in parentheses after a space, or nothing.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Why::None => Ok(()),
            Why::SecondDerivative => write!(f, " (accelerations need a second derivative)"),
            Why::DoublePrecision => write!(
                f,
                " (a polynomial of higher degree cannot be fitted reliably in double precision)"
            ),
        }
    }
}

impl fmt::Display for Overflow {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Overflow::Coordinates => write!(
                f,
                "the path's coordinates overflow (at most about 1e308 m across)"
            ),
            Overflow::Heading => {
                write!(f, "the heading 2π·turns overflows (at most about 2.8e307)")
            }
        }
    }
}

impl fmt::Display for Lacks {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Lacks::Mass => write!(f, "the robot file has no mass"),
            Lacks::Motors(wheels) => write!(f, "no motor on wheel {}", wheels.join(", ")),
        }
    }
}

/// A sample count as the message shows it: `10⁹ + 1` rather than 1000000001.
fn count(n: u64) -> String {
    if n == 1_000_000_001 {
        "10⁹ + 1".into()
    } else {
        n.to_string()
    }
}

/// "must be …" for `range` of numbers counting `unit`.
fn range_text(f: &mut fmt::Formatter<'_>, range: Range, unit: Unit) -> fmt::Result {
    let words = match unit {
        Unit::None | Unit::Fraction => "",
        Unit::MetresPerSecond => " (m/s)",
        Unit::Seconds => " of seconds",
        Unit::SamplesPerSecond => " of samples per second",
    };
    match (range, unit) {
        (Range::Positive, Unit::MetresPerSecond) => write!(f, "must be a speed > 0 (m/s)"),
        (Range::Positive, _) => write!(f, "must be a positive number{words}"),
        (Range::Finite, _) => write!(f, "must be a finite number"),
        (Range::AtLeast(min), Unit::MetresPerSecond) => {
            write!(f, "must be a speed ≥ {} (m/s)", num(min))
        }
        (Range::AtLeast(min), _) => write!(f, "must be at least {}", num(min)),
        (Range::AtMost(max), _) => write!(f, "must be at most {}", num(max)),
        (Range::HalfOpen(min, max), Unit::Fraction) => {
            write!(f, "must be a fraction in [{}, {})", num(min), num(max))
        }
        (Range::HalfOpen(min, max), _) => write!(f, "must be in [{}, {})", num(min), num(max)),
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Error, HeaderHint, InputSample, MapSuggestion, RetimeProblem};
    use super::*;

    /// One of each problem, with the message the library gives it after `field`.
    fn every_problem() -> Vec<(Field, OptionProblem, &'static str)> {
        let entry = |problem| OptionProblem::Map {
            entry: "x=X".into(),
            problem,
        };
        let names = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let out_of_range = |value, range, unit, why| OptionProblem::OutOfRange {
            value,
            range,
            unit,
            why,
        };
        let list = vec![
            (
                Field::Standstill,
                out_of_range(-1.0, Range::AtLeast(0.0), Unit::MetresPerSecond, Why::None),
                "Options::standstill must be a speed ≥ 0 (m/s), got -1",
            ),
            (
                Field::Standstill,
                out_of_range(0.0, Range::Positive, Unit::MetresPerSecond, Why::None),
                "Options::standstill must be a speed > 0 (m/s), got 0",
            ),
            (
                Field::Order,
                out_of_range(1.0, Range::AtLeast(2.0), Unit::None, Why::SecondDerivative),
                "Stencil::order must be at least 2 (accelerations need a second derivative), got 1",
            ),
            (
                Field::Order,
                out_of_range(31.0, Range::AtMost(30.0), Unit::None, Why::DoublePrecision),
                "Stencil::order must be at most 30 (a polynomial of higher degree cannot be \
                 fitted reliably in double precision), got 31",
            ),
            (
                Field::Duration,
                out_of_range(0.0, Range::Positive, Unit::Seconds, Why::None),
                "PathSpec::duration must be a positive number of seconds, got 0",
            ),
            (
                Field::RetimeRate,
                out_of_range(-2.0, Range::Positive, Unit::SamplesPerSecond, Why::None),
                "RetimeOptions::rate must be a positive number of samples per second, got -2",
            ),
            (
                Field::Radius,
                out_of_range(f64::INFINITY, Range::Finite, Unit::None, Why::None),
                "Shape::radius must be a finite number, got inf",
            ),
            (
                Field::Margin,
                out_of_range(0.5, Range::HalfOpen(0.0, 0.5), Unit::Fraction, Why::None),
                "RetimeOptions::margin must be a fraction in [0, 0.5), got 0.5",
            ),
            (
                Field::Margin,
                out_of_range(0.5, Range::HalfOpen(0.0, 0.5), Unit::None, Why::None),
                "RetimeOptions::margin must be in [0, 0.5), got 0.5",
            ),
            (
                Field::Window,
                OptionProblem::Even { value: 4 },
                "Stencil::window must be odd, got 4",
            ),
            (
                Field::Order,
                OptionProblem::NotBelow {
                    value: 5,
                    other: Field::Window,
                    limit: 5,
                },
                "Stencil::order (5) must be less than Stencil::window (5)",
            ),
            (
                Field::Radius,
                OptionProblem::Overflows {
                    what: Overflow::Coordinates,
                },
                "Shape::radius is too large: the path's coordinates overflow (at most about \
                 1e308 m across)",
            ),
            (
                Field::Turns,
                OptionProblem::Overflows {
                    what: Overflow::Heading,
                },
                "Shape::turns is too large: the heading 2π·turns overflows (at most about 2.8e307)",
            ),
            (
                Field::TimeUnit,
                OptionProblem::Unknown {
                    text: "h".into(),
                    expected: &["s", "ms", "us", "ns"],
                },
                "Columns::time_unit expected s, ms, us or ns, got \"h\"",
            ),
            (
                Field::EmitElectrical,
                OptionProblem::Needs {
                    motors: true,
                    lacks: Lacks::Motors(names(&["fl", "fr"])),
                },
                "Emit::electrical needs `mass` and a `motor` on every wheel; no motor on wheel fl, fr",
            ),
            (
                Field::EmitElectrical,
                OptionProblem::Needs {
                    motors: true,
                    lacks: Lacks::Mass,
                },
                "Emit::electrical needs `mass` and a `motor` on every wheel; the robot file has no mass",
            ),
            (
                Field::EmitLoads,
                OptionProblem::Needs {
                    motors: false,
                    lacks: Lacks::Mass,
                },
                "Emit::loads needs `mass` in the robot file",
            ),
            (
                Field::GenRate,
                OptionProblem::NotWholeSteps {
                    rate: 10.0,
                    other: Field::Duration,
                    duration: 1.05,
                    steps: 10.5,
                    suggestions: vec![20.0],
                },
                "PathSpec::rate (10 Hz) does not divide PathSpec::duration (1.05 s) into whole \
                 steps (10.5 of them); choose a rate that does, such as 20 Hz",
            ),
            (
                Field::Points,
                OptionProblem::Waypoint {
                    point: 2,
                    problem: WaypointProblem::Repeated,
                },
                "Waypoints::points point 2: is the pose before it again (a path needs to move)",
            ),
            (
                Field::Points,
                OptionProblem::Waypoint {
                    point: 0,
                    problem: WaypointProblem::TooFew { given: 1 },
                },
                "Waypoints::points has 1 point; a path needs at least 2",
            ),
            (
                Field::GenRate,
                OptionProblem::SampleCount {
                    other: Field::Duration,
                    min: 3,
                    max: 1_000_000_001,
                },
                "PathSpec::rate times PathSpec::duration must give between 3 and 10⁹ + 1 samples",
            ),
            (
                Field::RetimeRate,
                OptionProblem::TooManyRows {
                    rate: 1e9,
                    rows: 2e9,
                    duration: 2.0,
                    max: 1e8,
                },
                "RetimeOptions::rate (1000000000 Hz) asks for 2.000e9 rows over 2.000 s; at most 1e8",
            ),
            (
                Field::RetimeRate,
                OptionProblem::TooFewRows {
                    rows: 2,
                    duration: 1.0,
                    min: 3,
                },
                "RetimeOptions::rate gives 2 samples over 1.000 s; a reader needs at least 3",
            ),
            (
                Field::RetimeRate,
                OptionProblem::HeadingJump {
                    turn: 3.5,
                    from: 1.0,
                    to: 2.0,
                },
                "RetimeOptions::rate is too low: the heading turns 3.500 rad between the samples \
                 at t = 1.0000 s and 2.0000 s, which a reader would unwrap into a different motion \
                 (more than π)",
            ),
            (
                Field::DiffColumns,
                OptionProblem::NoSuchColumn {
                    column: "nope".into(),
                },
                "diff::columns names 'nope', a column neither file has",
            ),
            (
                Field::Map,
                entry(MapProblem::NotAPair),
                "Columns::map x=X: expected NAME=COLUMN",
            ),
            (
                Field::Map,
                entry(MapProblem::EmptyColumn),
                "Columns::map x=X: the file's column name is empty",
            ),
            (
                Field::Map,
                entry(MapProblem::NotOurs { name: "q".into() }),
                "Columns::map x=X: 'q' is not a column omnidrive reads (one of t, x, y, phi, \
                 psi, theta, yaw, heading, vx, vy, omega, vx_body, vy_body, gyro, slip, or \
                 omega_<wheel>, pos_<wheel>, torque_<wheel>, current_<wheel>, voltage_<wheel>, \
                 load_<wheel>, traction_<wheel>)",
            ),
            (
                Field::Map,
                entry(MapProblem::MappedTwice { name: "x".into() }),
                "Columns::map x=X: 'x' is mapped twice",
            ),
            (
                Field::Map,
                entry(MapProblem::ColumnTaken {
                    column: "X".into(),
                    by: "y".into(),
                }),
                "Columns::map x=X: column 'X' is already mapped to 'y'",
            ),
            (
                Field::Map,
                entry(MapProblem::NotRead {
                    name: "x".into(),
                    reads: "t, gyro".into(),
                }),
                "Columns::map x=X: this command does not read 'x' (it reads t, gyro)",
            ),
            (
                Field::Map,
                entry(MapProblem::NotReadHere {
                    name: "x".into(),
                    reads: "t, vx".into(),
                }),
                "Columns::map x=X: this command does not read 'x' here (it reads t, vx)",
            ),
            (
                Field::Map,
                entry(MapProblem::NoColumn {
                    column: "X".into(),
                    header: names(&["t", "a"]),
                }),
                "Columns::map x=X: the file has no column 'X' (its columns: t, a)",
            ),
            (
                Field::Map,
                entry(MapProblem::NoWheel {
                    wheel: "9".into(),
                    wheels: names(&["1", "2", "3"]),
                }),
                "Columns::map x=X: the robot has no wheel '9' (its wheels: 1, 2, 3)",
            ),
        ];
        // Every variant is listed: a new one fails to compile here until it is.
        for (_, p, _) in &list {
            match p {
                OptionProblem::OutOfRange { .. }
                | OptionProblem::Even { .. }
                | OptionProblem::NotBelow { .. }
                | OptionProblem::Overflows { .. }
                | OptionProblem::Unknown { .. }
                | OptionProblem::Needs { .. }
                | OptionProblem::NotWholeSteps { .. }
                | OptionProblem::Waypoint { .. }
                | OptionProblem::SampleCount { .. }
                | OptionProblem::TooManyRows { .. }
                | OptionProblem::TooFewRows { .. }
                | OptionProblem::HeadingJump { .. }
                | OptionProblem::Map { .. }
                | OptionProblem::NoSuchColumn { .. } => {}
            }
        }
        list
    }

    #[test]
    fn each_option_problem_reads_as_the_library_words_it() {
        for (field, problem, says) in every_problem() {
            assert_eq!(Error::Option { field, problem }.to_string(), says);
        }
    }

    /// A caller's own names replace the library's, for the field the problem refers to too.
    #[test]
    fn a_caller_names_the_other_field_in_its_terms() {
        let problem = OptionProblem::NotBelow {
            value: 5,
            other: Field::Window,
            limit: 5,
        };
        let kwarg = |f: Field| f.name().to_string();
        assert_eq!(
            problem.named(&kwarg).to_string(),
            "(5) must be less than window (5)"
        );
    }

    fn every_retime_problem() -> Vec<(RetimeProblem, &'static str)> {
        let at = InputSample {
            number: 7,
            t: Some(0.6),
        };
        vec![
            (
                RetimeProblem::NoLimits,
                "nothing bounds the speed: the robot file gives no max_speed, max_torque, motor \
                 or wheel_friction (and no mass for the motor and traction limits)",
            ),
            (
                RetimeProblem::NoPath,
                "every pose is the same: there is no path to time",
            ),
            (
                RetimeProblem::Unbounded { at },
                "nothing bounds the speed near the path's sample 7 (t = 0.6 in the input): none \
                 of the limits the robot file gives binds this motion",
            ),
            (
                RetimeProblem::Infeasible {
                    at,
                    repairs: 0,
                    resampled: true,
                    without_margin: None,
                },
                "no timing keeps the limits at the path's sample 7 (t = 0.6 in the input): a \
                 limit is broken even at rest there, or no acceleration that starts or stops the \
                 robot there keeps them all",
            ),
            (
                RetimeProblem::Infeasible {
                    at,
                    repairs: 0,
                    resampled: false,
                    without_margin: Some((0.1, 2.5)),
                },
                "no timing keeps the limits at the path's sample 7 (t = 0.6 in the input): a \
                 limit is broken even at rest there, or no acceleration that starts or stops the \
                 robot there keeps them all; it is the margin (0.1) that cannot be met there: \
                 without it a timing of 2.500 s keeps every limit",
            ),
            (
                RetimeProblem::Infeasible {
                    at,
                    repairs: 3,
                    resampled: true,
                    without_margin: None,
                },
                "after 3 rounds of aiming lower where check found a limit broken, no timing \
                 keeps the limits at the path's sample 7 (t = 0.6 in the input); a higher \
                 RetimeOptions::rate samples the motion closely enough for check",
            ),
            (
                RetimeProblem::Infeasible {
                    at,
                    repairs: 3,
                    resampled: false,
                    without_margin: None,
                },
                "after 3 rounds of aiming lower where check found a limit broken, no timing \
                 keeps the limits at the path's sample 7 (t = 0.6 in the input)",
            ),
            (
                RetimeProblem::StillBroken { rounds: 40, t: 1.5 },
                "the timing still breaks a limit after 40 rounds of repair (first at t = 1.5)",
            ),
            (RetimeProblem::NoTiming, "no timing keeps the limits"),
        ]
    }

    #[test]
    fn each_retime_problem_reads_as_the_library_words_it() {
        for (problem, says) in every_retime_problem() {
            assert_eq!(Error::Retime { problem }.to_string(), says);
        }
    }

    fn every_hint() -> Vec<(HeaderHint, &'static str)> {
        vec![
            (
                HeaderHint::Delimiter(b'\t'),
                "the header is one column holding '\\t': set Options::delimiter to tab",
            ),
            (
                HeaderHint::Delimiter(b';'),
                "the header is one column holding ';': set Options::delimiter to ;",
            ),
            (
                HeaderHint::Map(MapSuggestion {
                    pairs: vec![("t".into(), "time_ns".into()), ("phi".into(), "yaw".into())],
                    time_unit: Some("ns"),
                    degrees: true,
                    unfound: vec!["x".into(), "y".into()],
                }),
                "the file has 'time_ns', 'yaw': set Columns::map t=time_ns,phi=yaw, \
                 Columns::time_unit ns, PathOptions::heading_unit Degrees, and map 'x', \
                 'y' too (no column looks like them)",
            ),
        ]
    }

    #[test]
    fn each_header_hint_reads_as_the_library_words_it() {
        for (hint, says) in every_hint() {
            assert_eq!(hint.to_string(), says);
            let e = Error::Header {
                problem: "missing column 'x'".into(),
                hints: vec![hint],
            };
            assert_eq!(
                e.to_string(),
                format!("line 1 (header): missing column 'x'; {says}")
            );
        }
    }

    /// The library names fields, never the command line's flags (a Python caller passing
    /// `standstill=-1` reads about `standstill`), in every problem on every field.
    #[test]
    fn no_library_message_names_a_flag() {
        let mut messages: Vec<String> = Vec::new();
        for (_, problem, _) in every_problem() {
            for &field in Field::ALL {
                messages.push(
                    Error::Option {
                        field,
                        problem: problem.clone(),
                    }
                    .to_string(),
                );
            }
        }
        messages.extend(
            every_retime_problem()
                .into_iter()
                .map(|(p, _)| p.to_string()),
        );
        messages.extend(every_hint().into_iter().map(|(h, _)| h.to_string()));
        for m in &messages {
            assert!(!m.contains("--"), "{m}");
        }
        assert!(messages.len() > Field::ALL.len() * 20);
    }
}
