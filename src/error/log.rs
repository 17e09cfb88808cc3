//! Why a log's signals cannot be put on one clock ([`crate::log::align`]).

use std::fmt;

/// What is wrong with the signals read from a log.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum LogProblem {
    /// `--clock` names a signal that is not mapped.
    NoClock {
        /// What `--clock` said.
        clock: String,
        /// What is mapped.
        mapped: Vec<String>,
    },
    /// A signal has no samples at all.
    NoSamples {
        /// The signal.
        signal: String,
    },
    /// Two samples of one signal share a time.
    RepeatedTime {
        /// The signal.
        signal: String,
        /// The time, ns.
        t: i64,
    },
    /// A signal's value is not a finite number.
    NotFinite {
        /// The signal.
        signal: String,
        /// The time, ns.
        t: i64,
        /// The value.
        value: f64,
    },
    /// No row of the clock lies inside every signal's time span.
    NoOverlap {
        /// The clock.
        clock: String,
        /// The signal whose samples start last.
        late: String,
        /// The signal whose samples end first (the same as `late` when its span alone misses
        /// the clock's rows).
        early: String,
    },
}

impl fmt::Display for LogProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LogProblem::NoClock { clock, mapped } => write!(
                f,
                "--clock {clock}: not a mapped signal (mapped: {})",
                mapped.join(", ")
            ),
            LogProblem::NoSamples { signal } => write!(f, "'{signal}' has no samples"),
            LogProblem::RepeatedTime { signal, t } => write!(
                f,
                "'{signal}' has two samples at the same time, {} s",
                super::num(*t as f64 / 1e9)
            ),
            LogProblem::NotFinite { signal, t, value } => write!(
                f,
                "'{signal}' at {} s: {value} is not a finite number",
                super::num(*t as f64 / 1e9)
            ),
            LogProblem::NoOverlap { clock, late, early } if late == early => write!(
                f,
                "no time of the clock '{clock}' lies within the samples of '{late}'"
            ),
            LogProblem::NoOverlap { clock, late, early } => write!(
                f,
                "no time of the clock '{clock}' lies within the samples of both '{early}' and \
                 '{late}' ('{late}' starts after the last row that '{early}' covers)"
            ),
        }
    }
}
