//! Why a ROS 2 bag cannot be read or written: where (the file, the topic, the message) and
//! what ([`BagProblem`]).

use std::fmt;

/// A bag that cannot be read or used.
#[derive(Debug, Clone, PartialEq)]
pub struct BagError {
    /// The topic at fault, when known.
    pub topic: Option<String>,
    /// The message's index in its topic (0-based), when known.
    pub message: Option<u64>,
    /// What is wrong.
    pub problem: BagProblem,
}

impl BagError {
    /// `problem`, not yet located.
    pub fn new(problem: BagProblem) -> BagError {
        BagError {
            topic: None,
            message: None,
            problem,
        }
    }
}

/// What is wrong with a bag.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum BagProblem {
    /// Anything not yet sorted into its own variant (free text).
    Unsupported(String),
}

impl fmt::Display for BagProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BagProblem::Unsupported(text) => f.write_str(text),
        }
    }
}

impl fmt::Display for BagError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("ROS 2 bag")?;
        if let Some(topic) = &self.topic {
            write!(f, ", topic '{topic}'")?;
        }
        if let Some(k) = self.message {
            write!(f, ", message {k}")?;
        }
        write!(f, ": {}", self.problem)
    }
}

impl std::error::Error for BagError {}
