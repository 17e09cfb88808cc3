//! Why a planner's file (Choreo `.traj`, PathPlanner `.path`) cannot be read or used, typed:
//! where in the JSON ([`JsonAt`]) and what ([`PlannerProblem`]).

use std::fmt;

pub use super::choreo::ChoreoProblem;
pub use super::pathplanner::PathPlannerProblem;

/// Which planner's file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlannerFile {
    /// A Choreo trajectory (`.traj`, schema version 3).
    Choreo,
    /// A PathPlanner path (`.path`, version 2025.0).
    PathPlanner,
}

impl fmt::Display for PlannerFile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PlannerFile::Choreo => "Choreo trajectory",
            PlannerFile::PathPlanner => "PathPlanner path",
        })
    }
}

/// Where in a JSON file: the path of the value (`trajectory.samples[12].vx`; empty for the
/// document itself) and, when the parser knows it, the 1-based line and column.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct JsonAt {
    /// The value's path, as `a.b[3].c`; empty for the whole document.
    pub path: String,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
}

impl JsonAt {
    /// The value at `path`, without a line.
    pub fn path(path: impl Into<String>) -> JsonAt {
        JsonAt {
            path: path.into(),
            line: None,
            column: None,
        }
    }
}

impl JsonAt {
    /// The place followed by `: `, or nothing for the whole file.
    pub(crate) fn lead(&self) -> String {
        if self.path.is_empty() && self.line.is_none() {
            String::new()
        } else {
            format!("{self}: ")
        }
    }
}

impl fmt::Display for JsonAt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let place = match (self.line, self.column) {
            (Some(l), Some(c)) => Some(format!("line {l}, column {c}")),
            (Some(l), None) => Some(format!("line {l}")),
            _ => None,
        };
        match (self.path.is_empty(), place) {
            (true, Some(place)) => f.write_str(&place),
            (true, None) => f.write_str("the file"),
            (false, Some(place)) => write!(f, "{} ({place})", self.path),
            (false, None) => f.write_str(&self.path),
        }
    }
}

/// What is wrong with a planner's file.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum PlannerProblem {
    /// Not JSON: the parser's message, without its location.
    Syntax(String),
    /// A field is missing or has the wrong type: the parser's message, without its location.
    Shape(String),
    /// The file is larger than the readers take.
    TooLarge {
        /// Its size, bytes (at least this many).
        bytes: u64,
        /// The most a planner's file may have, bytes.
        limit: u64,
    },
    /// A version this reader does not know.
    Version {
        /// The version the file gives.
        found: String,
        /// The version read.
        expected: &'static str,
    },
    /// A path without timing (PathPlanner's) where a timed trajectory is needed.
    Untimed,
    /// A CSV file where a planner's file was to be read.
    NotAPlannersFile,
    /// A problem particular to Choreo's files.
    Choreo(ChoreoProblem),
    /// A problem particular to PathPlanner's files.
    PathPlanner(PathPlannerProblem),
}

impl fmt::Display for PlannerProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlannerProblem::Syntax(m) => write!(f, "not valid JSON: {m}"),
            PlannerProblem::Shape(m) => f.write_str(m),
            PlannerProblem::TooLarge { bytes, limit } => write!(
                f,
                "the file has {bytes} bytes or more; a planner's file may have at most {limit} \
                 ({} MiB)",
                limit / (1024 * 1024)
            ),
            PlannerProblem::Version { found, expected } => {
                write!(
                    f,
                    "version {found} is not known; this reader reads {expected}"
                )
            }
            PlannerProblem::Untimed => f.write_str(
                "it has no timing: retime it (under its own constraints and the robot's \
                 limits), then convert or check the result",
            ),
            PlannerProblem::NotAPlannersFile => f.write_str("a CSV file, not a planner's file"),
            PlannerProblem::Choreo(p) => write!(f, "{p}"),
            PlannerProblem::PathPlanner(p) => write!(f, "{p}"),
        }
    }
}
