//! Errors about the options a caller passes, named by the field of the library's options
//! struct that holds each one, never by a command-line flag: the binary maps a [`Field`] to
//! its flag, a Python binding would map it to its keyword argument, and both render the same
//! typed [`OptionProblem`] with [`OptionProblem::named`], naming any other field the problem
//! refers to in their own terms.

use std::fmt;

use super::num;
use crate::io::TimeUnit;

/// An option, as the field of the library's options struct (or the argument of its
/// validating constructor) that holds it.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    /// `window` of [`crate::Stencil::new`]: samples in the derivative window.
    Window,
    /// `order` of [`crate::Stencil::new`]: degree of the fitted polynomial.
    Order,
    /// [`crate::Options::standstill`].
    Standstill,
    /// [`crate::convert::Emit::electrical`].
    EmitElectrical,
    /// [`crate::convert::Emit::loads`].
    EmitLoads,
    /// The field delimiter of an input (`delimiter` of every options struct).
    Delimiter,
    /// The column map of [`crate::io::Columns::with_map`].
    Map,
    /// [`crate::io::Columns::time_unit`] (as [`TimeUnit::parse`] reads it).
    TimeUnit,
    /// [`crate::PathOptions::heading_scale`]: the unit of a file's heading.
    HeadingScale,
    /// [`crate::tools::retime::RetimeOptions::margin`].
    Margin,
    /// [`crate::tools::retime::RetimeOptions::rate`].
    RetimeRate,
    /// [`crate::tools::generate::PathSpec::duration`].
    Duration,
    /// [`crate::tools::generate::PathSpec::rate`].
    GenRate,
    /// `length` of [`crate::tools::generate::Shape::Line`].
    Length,
    /// `radius` of a circle or lemniscate [`crate::tools::generate::Shape`].
    Radius,
    /// `turns` of [`crate::tools::generate::Shape::Spin`].
    Turns,
    /// The `columns` that [`crate::tools::diff::diff`] compares.
    DiffColumns,
}

impl Field {
    /// Every field, for callers that map each one (and for tests that they do).
    pub const ALL: [Field; 17] = [
        Field::Window,
        Field::Order,
        Field::Standstill,
        Field::EmitElectrical,
        Field::EmitLoads,
        Field::Delimiter,
        Field::Map,
        Field::TimeUnit,
        Field::HeadingScale,
        Field::Margin,
        Field::RetimeRate,
        Field::Duration,
        Field::GenRate,
        Field::Length,
        Field::Radius,
        Field::Turns,
        Field::DiffColumns,
    ];

    /// The struct (or function) the field belongs to: `RetimeOptions`.
    pub fn owner(self) -> &'static str {
        match self {
            Field::Window | Field::Order => "Stencil",
            Field::Standstill | Field::Delimiter => "Options",
            Field::EmitElectrical | Field::EmitLoads => "Emit",
            Field::Map | Field::TimeUnit => "Columns",
            Field::HeadingScale => "PathOptions",
            Field::Margin | Field::RetimeRate => "RetimeOptions",
            Field::Duration | Field::GenRate => "PathSpec",
            Field::Length | Field::Radius | Field::Turns => "Shape",
            Field::DiffColumns => "diff",
        }
    }

    /// The field's own name: `margin`.
    pub fn name(self) -> &'static str {
        match self {
            Field::Window => "window",
            Field::Order => "order",
            Field::Standstill => "standstill",
            Field::EmitElectrical => "electrical",
            Field::EmitLoads => "loads",
            Field::Delimiter => "delimiter",
            Field::Map => "map",
            Field::TimeUnit => "time_unit",
            Field::HeadingScale => "heading_scale",
            Field::Margin => "margin",
            Field::RetimeRate | Field::GenRate => "rate",
            Field::Duration => "duration",
            Field::Length => "length",
            Field::Radius => "radius",
            Field::Turns => "turns",
            Field::DiffColumns => "columns",
        }
    }
}

impl fmt::Display for Field {
    /// `RetimeOptions::margin`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}::{}", self.owner(), self.name())
    }
}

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

/// What is wrong with one entry of a column map.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MapProblem {
    /// Not of the form `NAME=COLUMN`.
    NotAPair,
    /// The file's column name is empty.
    EmptyColumn,
    /// NAME is not a column omnidrive reads.
    NotOurs {
        /// The name.
        name: String,
    },
    /// NAME is mapped twice.
    MappedTwice {
        /// The name.
        name: String,
    },
    /// The file's column is already mapped to another name.
    ColumnTaken {
        /// The file's column.
        column: String,
        /// The name it is mapped to.
        by: String,
    },
    /// The command never reads NAME.
    NotRead {
        /// The name.
        name: String,
        /// What the command reads (our names).
        reads: String,
    },
    /// The command does not read NAME from this file (the form it found reads others).
    NotReadHere {
        /// The name.
        name: String,
        /// What it reads from this file (our names).
        reads: String,
    },
    /// The file has no such column.
    NoColumn {
        /// The file's column asked for.
        column: String,
        /// The columns the file has.
        header: Vec<String>,
    },
    /// NAME names a wheel the robot does not have.
    NoWheel {
        /// The wheel named.
        wheel: String,
        /// The robot's wheels.
        wheels: Vec<String>,
    },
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
        /// A rate that does.
        suggestion: f64,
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
                match why {
                    Why::None => {}
                    Why::SecondDerivative => {
                        write!(f, " (accelerations need a second derivative)")?
                    }
                    Why::DoublePrecision => write!(
                        f,
                        " (a polynomial of higher degree cannot be fitted reliably in double precision)"
                    )?,
                }
                write!(f, ", got {value}")
            }
            OptionProblem::Even { value } => write!(f, "must be odd, got {value}"),
            OptionProblem::NotBelow {
                value,
                other,
                limit,
            } => write!(f, "({value}) must be less than {} ({limit})", name(*other)),
            OptionProblem::Overflows { what } => match what {
                Overflow::Coordinates => write!(
                    f,
                    "is too large: the path's coordinates overflow (at most about 1e308 m across)"
                ),
                Overflow::Heading => write!(
                    f,
                    "is too large: the heading 2π·turns overflows (at most about 2.8e307)"
                ),
            },
            OptionProblem::Unknown { text, expected } => {
                let (last, rest) = expected.split_last().unwrap_or((&"", &[]));
                write!(f, "expected ")?;
                if !rest.is_empty() {
                    write!(f, "{} or ", rest.join(", "))?;
                }
                write!(f, "{last}, got \"{text}\"")
            }
            OptionProblem::Needs { motors, lacks } => {
                if *motors {
                    write!(f, "needs `mass` and a `motor` on every wheel; ")?;
                    match lacks {
                        Lacks::Mass => write!(f, "the robot file has no mass"),
                        Lacks::Motors(wheels) => {
                            write!(f, "no motor on wheel {}", wheels.join(", "))
                        }
                    }
                } else {
                    write!(f, "needs `mass` in the robot file")
                }
            }
            OptionProblem::NotWholeSteps {
                rate,
                other,
                duration,
                steps,
                suggestion,
            } => write!(
                f,
                "({rate} Hz) does not divide {} ({duration} s) into whole steps ({steps} of them); \
                 choose a rate that does, such as {suggestion} Hz",
                name(*other)
            ),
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

impl fmt::Display for MapProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MapProblem::NotAPair => write!(f, "expected NAME=COLUMN"),
            MapProblem::EmptyColumn => write!(f, "the file's column name is empty"),
            MapProblem::NotOurs { name } => {
                let (names, prefixes) = crate::io::columns::mappable();
                write!(
                    f,
                    "'{name}' is not a column omnidrive reads (one of {}, or {}<wheel>)",
                    names.join(", "),
                    prefixes.join("<wheel>, ")
                )
            }
            MapProblem::MappedTwice { name } => write!(f, "'{name}' is mapped twice"),
            MapProblem::ColumnTaken { column, by } => {
                write!(f, "column '{column}' is already mapped to '{by}'")
            }
            MapProblem::NotRead { name, reads } => {
                write!(f, "this command does not read '{name}' (it reads {reads})")
            }
            MapProblem::NotReadHere { name, reads } => write!(
                f,
                "this command does not read '{name}' here (it reads {reads})"
            ),
            MapProblem::NoColumn { column, header } => write!(
                f,
                "the file has no column '{column}' (its columns: {})",
                header.join(", ")
            ),
            MapProblem::NoWheel { wheel, wheels } => write!(
                f,
                "the robot has no wheel '{wheel}' (its wheels: {})",
                wheels.join(", ")
            ),
        }
    }
}

/// A hint at an option that would read a header the command could not: typed, so that the
/// binary names its flags and the library its fields.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HeaderHint {
    /// The header is one column holding this delimiter: set [`Field::Delimiter`] to it.
    Delimiter(u8),
    /// Columns that look like the missing ones.
    Map(MapSuggestion),
}

/// The column map (and time unit and heading unit) that would read a file's likely columns.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapSuggestion {
    /// (our name, the file's column) for [`Field::Map`].
    pub pairs: Vec<(String, String)>,
    /// The time unit the time column's name says, for [`Field::TimeUnit`].
    pub time_unit: Option<TimeUnit>,
    /// A column's name says degrees: [`Field::HeadingScale`] should be π/180.
    pub degrees: bool,
    /// Names still missing that no column looks like.
    pub unfound: Vec<String>,
}

impl HeaderHint {
    /// The name a delimiter has in messages: `tab`, or the character itself.
    pub fn delimiter_name(d: u8) -> String {
        match d {
            b'\t' => "tab".into(),
            d => (d as char).to_string(),
        }
    }
}

impl fmt::Display for HeaderHint {
    /// The hint in the library's terms (the binary renders its own, with flags).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HeaderHint::Delimiter(d) => write!(
                f,
                "the header is one column holding '{}': set {} to {}",
                (*d as char).escape_default(),
                Field::Delimiter,
                HeaderHint::delimiter_name(*d)
            ),
            HeaderHint::Map(s) => {
                let map: Vec<String> = s.pairs.iter().map(|(o, t)| format!("{o}={t}")).collect();
                write!(f, "{}: set {} {}", s.files(), Field::Map, map.join(","))?;
                if let Some(u) = s.time_unit {
                    write!(f, ", {} {}", Field::TimeUnit, u.name())?;
                }
                if s.degrees {
                    write!(f, ", {} for degrees", Field::HeadingScale)?;
                }
                write!(f, "{}", s.unfound_text())
            }
        }
    }
}

impl MapSuggestion {
    /// "the file has 'time_ms', 'X'".
    pub fn files(&self) -> String {
        let files: Vec<String> = self.pairs.iter().map(|(_, t)| format!("'{t}'")).collect();
        format!("the file has {}", files.join(", "))
    }

    /// ", and map 't' too (no column looks like it)", or nothing.
    pub fn unfound_text(&self) -> String {
        if self.unfound.is_empty() {
            return String::new();
        }
        let names: Vec<String> = self.unfound.iter().map(|n| format!("'{n}'")).collect();
        format!(
            ", and map {} too (no column looks like {})",
            names.join(", "),
            if self.unfound.len() == 1 { "it" } else { "them" }
        )
    }
}
