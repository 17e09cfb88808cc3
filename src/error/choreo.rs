//! What can be wrong with a Choreo `.traj` beyond its JSON shape.

use std::fmt;

/// A problem particular to a Choreo trajectory.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum ChoreoProblem {
    /// The trajectory has no samples.
    NoSamples,
}

impl fmt::Display for ChoreoProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChoreoProblem::NoSamples => f.write_str("the trajectory has no samples"),
        }
    }
}
