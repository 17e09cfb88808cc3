//! The library's one error type.
//!
//! Every variant carries what its message needs to say *where* and *what*: the key path of a
//! robot file, or the line and column of a trajectory. The file name itself is added by the
//! caller (the binary wraps these errors in a context naming the file), so a message reads
//! `trajectory.csv: line 43, column 'x': "1.2.3" is not a number`.

use std::io;

/// Result alias used throughout the library.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What went wrong, and where.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The robot file is not valid YAML, or does not have the expected shape (unknown,
    /// missing or mistyped keys). The message is serde_yaml's, which names the key path and
    /// the line.
    #[error("{0}")]
    Yaml(String),

    /// A key of the robot file has a bad value, or does not belong to the chosen model.
    #[error("{key}: {problem}")]
    Key {
        /// Key path, e.g. `wheels[2] ('rear').radius`.
        key: String,
        /// What is wrong with it.
        problem: String,
    },

    /// The robot loads but cannot follow an arbitrary path (document section 3).
    #[error("unusable robot: {0}")]
    Unusable(String),

    /// The trajectory has no header row at all.
    #[error("empty file: expected a header row")]
    Empty,

    /// The header row does not describe a known trajectory form.
    #[error("line 1 (header): {0}")]
    Header(String),

    /// One cell of the trajectory is bad.
    #[error("line {line}, column '{column}': {problem}")]
    Cell {
        /// 1-based line, the header being line 1.
        line: u64,
        /// Column name from the header.
        column: String,
        /// What is wrong, with the offending value quoted.
        problem: String,
    },

    /// A whole row of the trajectory is bad, or a value computed from it is not finite.
    #[error("line {line}: {problem}")]
    Row {
        /// 1-based line, the header being line 1.
        line: u64,
        /// What is wrong.
        problem: String,
    },

    /// The trajectory is too short for the derivative stencil.
    #[error("{samples} samples, but at least {needed} are needed (the derivative window)")]
    TooShort {
        /// Samples read.
        samples: u64,
        /// Samples needed.
        needed: usize,
    },

    /// Options that contradict each other or are out of range.
    #[error("{0}")]
    Options(String),

    /// Reading or writing failed.
    #[error(transparent)]
    Io(#[from] io::Error),
}

impl Error {
    /// True when the error is the user's input (exit status 2), false for failures of the
    /// system such as I/O (exit status 1).
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, Error::Io(_))
    }

    /// The I/O error inside, if this is one.
    pub fn io_error(&self) -> Option<&io::Error> {
        match self {
            Error::Io(e) => Some(e),
            _ => None,
        }
    }

    pub(crate) fn key(key: impl Into<String>, problem: impl Into<String>) -> Self {
        Error::Key {
            key: key.into(),
            problem: problem.into(),
        }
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
