//! What can be wrong with a PathPlanner `.path` beyond its JSON shape. Where it is wrong is the
//! [`JsonAt`](super::JsonAt) beside the problem (`waypoints[2].nextControl`).

use std::fmt;

use super::num;

/// A problem particular to a PathPlanner path.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum PathPlannerProblem {
    /// Fewer than two waypoints.
    TooFewWaypoints {
        /// Waypoints the file gives.
        found: usize,
    },
    /// A waypoint lacks the control point its Bézier segment needs (`null` where a segment
    /// begins or ends).
    MissingControl,
    /// A number that must be finite is not.
    NotFinite {
        /// The value found.
        value: f64,
    },
    /// A coordinate farther from the field's origin than the reader takes (the sampler steps
    /// about 0.2 m at a time; a path kilometres long is a mistake, and one of 1e15 m would never
    /// end).
    TooFar {
        /// The value found, m.
        value: f64,
        /// The most taken, m.
        limit: f64,
    },
    /// A constraint that must be positive is zero or negative.
    NotPositive {
        /// The value found.
        value: f64,
    },
    /// A speed that must not be negative is.
    Negative {
        /// The value found.
        value: f64,
    },
    /// A waypoint-relative position outside the path (0 to the last waypoint's index).
    OutsidePath {
        /// The position found.
        value: f64,
        /// The last waypoint's index.
        last: usize,
    },
    /// A zone whose end comes before its start.
    ZoneBackwards {
        /// `minWaypointRelativePos`.
        from: f64,
        /// `maxWaypointRelativePos`.
        to: f64,
    },
}

impl fmt::Display for PathPlannerProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PathPlannerProblem::TooFewWaypoints { found } => write!(
                f,
                "a path needs at least two waypoints, this one has {found}"
            ),
            PathPlannerProblem::MissingControl => f.write_str(
                "is null, but a Bézier segment starts or ends here and needs its control point",
            ),
            PathPlannerProblem::NotFinite { value } => {
                write!(f, "is {}; it must be a finite number", num(*value))
            }
            PathPlannerProblem::TooFar { value, limit } => write!(
                f,
                "is {} m; a coordinate must lie within {} m of the origin",
                num(*value),
                num(*limit)
            ),
            PathPlannerProblem::NotPositive { value } => {
                write!(f, "is {}; it must be positive", num(*value))
            }
            PathPlannerProblem::Negative { value } => {
                write!(f, "is {}; a speed must not be negative", num(*value))
            }
            PathPlannerProblem::OutsidePath { value, last } => write!(
                f,
                "is {}; a waypoint-relative position must lie on the path, from 0 to {last}",
                num(*value)
            ),
            PathPlannerProblem::ZoneBackwards { from, to } => write!(
                f,
                "the zone ends (maxWaypointRelativePos {}) before it starts \
                 (minWaypointRelativePos {})",
                num(*to),
                num(*from)
            ),
        }
    }
}
