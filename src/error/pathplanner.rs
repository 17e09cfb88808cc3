//! What can be wrong with a PathPlanner `.path` beyond its JSON shape.

use std::fmt;

/// A problem particular to a PathPlanner path.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum PathPlannerProblem {
    /// Fewer than two waypoints.
    TooFewWaypoints {
        /// Waypoints the file gives.
        found: usize,
    },
}

impl fmt::Display for PathPlannerProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathPlannerProblem::TooFewWaypoints { found } => write!(
                f,
                "a path needs at least two waypoints, this one has {found}"
            ),
        }
    }
}
