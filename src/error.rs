//! The library's one error type.
//!
//! Every variant carries what its message needs to say *where* and *what*: the wheel and key
//! of a robot file, or the line and column of a CSV file. The file name itself is added by the
//! caller (the binary wraps these errors in a context naming the file), so a message reads
//! `trajectory.csv: line 43, column 'x': "1.2.3" is not a number`.
//!
//! [`Error::is_bad_input`] sorts every variant into the user's input (exit status 2) or a
//! failure of the system (exit status 1); the binary maps exit statuses from that alone.

use std::fmt;
use std::io;

mod bag;
mod choreo;
mod columns;
mod field;
mod located;
mod log;
mod option;
mod pathplanner;
mod planner;
mod retime;
mod wpilog;

pub use bag::{BagError, BagProblem, MissingField, READ_TYPES};
pub use columns::{HeaderHint, MapProblem, MapSuggestion};
pub use field::Field;
pub use located::{CellProblem, RowProblem, Suspect, UnusableReason};
pub use log::LogProblem;
pub use option::{Lacks, OptionProblem, Overflow, Range, Unit, WaypointProblem, Why};
pub use planner::{ChoreoProblem, JsonAt, PathPlannerProblem, PlannerFile, PlannerProblem};
pub use retime::{InputSample, PathEnd, RetimeProblem};
pub use wpilog::{WpilogError, WpilogProblem};

/// Result alias used throughout the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A wheel of a robot file: its 0-based index and its name, as a key path shows them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WheelRef {
    /// 0-based index in `wheels`.
    pub index: usize,
    /// The wheel's name (given, or the default "1".."N"); `None` where the name itself is bad.
    pub name: Option<String>,
}

/// A key of a robot file: top-level, or of one wheel (`wheels[2] ('rear').radius`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct KeyPath {
    /// The wheel the key belongs to, if any.
    pub wheel: Option<WheelRef>,
    /// The key, possibly dotted (`motor.gear_ratio`).
    pub key: String,
}

impl KeyPath {
    /// A top-level key.
    pub fn top(key: impl Into<String>) -> Self {
        KeyPath {
            wheel: None,
            key: key.into(),
        }
    }

    /// A key of wheel `index` whose name is not known (or is the problem).
    pub fn unnamed_wheel(index: usize, key: impl Into<String>) -> Self {
        KeyPath {
            wheel: Some(WheelRef { index, name: None }),
            key: key.into(),
        }
    }

    /// A key of wheel `index` named `name`.
    pub fn wheel(index: usize, name: &str, key: impl Into<String>) -> Self {
        KeyPath {
            wheel: Some(WheelRef {
                index,
                name: Some(name.to_string()),
            }),
            key: key.into(),
        }
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.wheel {
            None => write!(f, "{}", self.key),
            Some(WheelRef {
                index,
                name: Some(name),
            }) => write!(f, "wheels[{index}] ('{name}').{}", self.key),
            Some(WheelRef { index, name: None }) => write!(f, "wheels[{index}].{}", self.key),
        }
    }
}

/// What went wrong, and where.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The robot file is not valid YAML, or does not have the expected shape (unknown,
    /// missing or mistyped keys). The message is serde_yaml's, which names the key path.
    #[error("{message}")]
    Yaml {
        /// serde_yaml's message (it includes the location when it has one).
        message: String,
        /// 1-based line of the problem, when known.
        line: Option<usize>,
        /// 1-based column of the problem, when known.
        column: Option<usize>,
    },

    /// A key of the robot file has a bad value, is missing, or does not belong to the model.
    #[error("{key}: {problem}")]
    Key {
        /// Where: the wheel, if any, and the key.
        key: KeyPath,
        /// What is wrong with it (free text: some fifty rules of the robot file, each with
        /// the value and the bound it breaks; the key path is the typed part).
        problem: String,
    },

    /// The robot loads but cannot follow an arbitrary path (document section 3).
    #[error("unusable robot: {reason}")]
    Unusable {
        /// Which condition of the criterion fails.
        reason: UnusableReason,
    },

    /// A CSV file has no header row at all.
    #[error("empty file: expected a header row")]
    Empty,

    /// The header row does not have the columns a command needs.
    #[error("line 1 (header): {problem}{}", hints.iter().map(|h| format!("; {h}")).collect::<String>())]
    Header {
        /// What is missing or repeated (free text: the names a header lacks or repeats).
        problem: String,
        /// Options that would likely read it, in the order the message gives them.
        hints: Vec<HeaderHint>,
    },

    /// One cell of a CSV file is bad.
    #[error("line {line}, column '{column}': {}", problem.describe(value))]
    Cell {
        /// Physical 1-based line, the header being line 1.
        line: u64,
        /// Column name from the header.
        column: String,
        /// The cell as written (lossy UTF-8, trimmed).
        value: String,
        /// What is wrong with it.
        problem: CellProblem,
    },

    /// A whole row is bad, or a value computed from it is not finite.
    #[error("line {line}: {problem}")]
    Row {
        /// Physical 1-based line, the header being line 1.
        line: u64,
        /// What is wrong.
        problem: RowProblem,
    },

    /// The least-squares derivative fit over the window around a sample is singular.
    #[error(
        "line {line}: the derivative window of {window} samples around this sample cannot be fitted (times too close together?)"
    )]
    Derivative {
        /// Line of the sample.
        line: u64,
        /// Window size W.
        window: usize,
    },

    /// The trajectory is too short for the derivative stencil.
    #[error("{samples} samples, but at least {needed} are needed ({reason})")]
    TooShort {
        /// Samples read.
        samples: u64,
        /// Samples needed.
        needed: u64,
        /// What needs them: "the derivative window", "to draw a line".
        reason: &'static str,
    },

    /// An option (of the library's options structs) is out of range or contradicts another.
    /// The message names the field (`RetimeOptions::margin must be …`); a caller with names
    /// of its own renders `problem` with [`OptionProblem::named`].
    #[error("{field} {problem}")]
    Option {
        /// The field of the options struct that holds the option.
        field: Field,
        /// What is wrong with its value.
        problem: OptionProblem,
    },

    /// The path cannot be retimed: no limits to time it by, or none that any timing keeps.
    #[error("{problem}")]
    Retime {
        /// Why.
        problem: RetimeProblem,
    },

    /// A planner's file (Choreo `.traj`, PathPlanner `.path`) cannot be read or used.
    #[error("{file}: {}{problem}", at.lead())]
    Planner {
        /// Whose file.
        file: PlannerFile,
        /// Where in it.
        at: JsonAt,
        /// What is wrong.
        problem: PlannerProblem,
    },

    /// A WPILib data log cannot be read or used.
    #[error("{0}")]
    Wpilog(Box<WpilogError>),

    /// A ROS 2 bag cannot be read, used or written.
    #[error("{0}")]
    Bag(Box<BagError>),

    /// The signals read from a log cannot be put on one clock.
    #[error("{0}")]
    Log(LogProblem),

    /// A computation that is not the user's input failed (drawing a plot).
    #[error("{what}: {problem}")]
    Internal {
        /// What was being done.
        what: &'static str,
        /// What went wrong (free text: the plotting library's message).
        problem: String,
    },

    /// An error in one of two files read side by side (`diff`).
    #[error("{which} file: {source}")]
    InFile {
        /// Which of the two: `expected` or `actual`.
        which: &'static str,
        /// The error in it.
        source: Box<Error>,
    },

    /// Reading or writing failed.
    #[error(transparent)]
    Io(#[from] io::Error),
}

// Boxed: a located log error is large, and every Result of the crate carries an Error.
impl From<WpilogError> for Error {
    fn from(e: WpilogError) -> Self {
        Error::Wpilog(Box::new(e))
    }
}

impl From<BagError> for Error {
    fn from(e: BagError) -> Self {
        Error::Bag(Box::new(e))
    }
}

impl Error {
    /// True when the error is the user's input (exit status 2), false for failures of the
    /// system such as I/O (exit status 1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Io(_) | Error::Internal { .. } => false,
            Error::InFile { source, .. } => source.is_bad_input(),
            _ => true,
        }
    }

    /// The I/O error inside, if this is one.
    pub fn io_error(&self) -> Option<&io::Error> {
        match self {
            Error::Io(e) => Some(e),
            Error::InFile { source, .. } => source.io_error(),
            _ => None,
        }
    }

    pub(crate) fn key(key: KeyPath, problem: impl Into<String>) -> Self {
        Error::Key {
            key,
            problem: problem.into(),
        }
    }

    pub(crate) fn header(problem: impl Into<String>) -> Self {
        Error::Header {
            problem: problem.into(),
            hints: Vec::new(),
        }
    }

    pub(crate) fn option(field: Field, problem: OptionProblem) -> Self {
        Error::Option { field, problem }
    }

    /// A bad entry `entry` (`NAME=COLUMN`) of the column map.
    pub(crate) fn map_entry(entry: impl Into<String>, problem: MapProblem) -> Self {
        Error::option(
            Field::Map,
            OptionProblem::Map {
                entry: entry.into(),
                problem,
            },
        )
    }

    pub(crate) fn planner(file: PlannerFile, at: JsonAt, problem: PlannerProblem) -> Self {
        Error::Planner { file, at, problem }
    }

    pub(crate) fn retime(problem: RetimeProblem) -> Self {
        Error::Retime { problem }
    }
}

/// A number as a message shows it: plain where that is short, in exponent form otherwise.
pub(crate) fn num(v: f64) -> String {
    if v == 0.0 || (1e-5..1e16).contains(&v.abs()) || !v.is_finite() {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}
