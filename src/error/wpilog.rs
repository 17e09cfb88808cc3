//! Why a WPILib data log cannot be read: where (the byte offset of the record, and the entry
//! when known) and what ([`WpilogProblem`]).

use std::fmt;

/// A data log that cannot be read or used.
#[derive(Debug, Clone, PartialEq)]
pub struct WpilogError {
    /// Byte offset of the record (or header) at fault.
    pub offset: u64,
    /// The entry it belongs to, when known.
    pub entry: Option<String>,
    /// What is wrong.
    pub problem: WpilogProblem,
}

impl WpilogError {
    /// `problem` at byte `offset`.
    pub fn at(offset: u64, problem: WpilogProblem) -> WpilogError {
        WpilogError {
            offset,
            entry: None,
            problem,
        }
    }
}

/// What is wrong with a data log.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum WpilogProblem {
    /// Anything not yet sorted into its own variant (free text).
    Unsupported(String),
}

impl fmt::Display for WpilogProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WpilogProblem::Unsupported(text) => f.write_str(text),
        }
    }
}

impl fmt::Display for WpilogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "WPILib data log: byte {}", self.offset)?;
        if let Some(entry) = &self.entry {
            write!(f, ", entry '{entry}'")?;
        }
        write!(f, ": {}", self.problem)
    }
}

impl std::error::Error for WpilogError {}
