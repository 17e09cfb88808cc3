//! What can be wrong with a Choreo `.traj` beyond its JSON shape, read or written.

use std::fmt;

/// A problem particular to a Choreo trajectory.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum ChoreoProblem {
    /// Fewer than two samples: no motion to follow.
    TooFewSamples {
        /// How many the file has.
        found: usize,
    },
    /// The samples are not of a swerve drive (`sampleType` Differential, or none).
    SampleType {
        /// The `sampleType` the file gives (`missing` where it gives none).
        found: String,
    },
    /// A sample's time is not after the one before.
    TimeNotIncreasing {
        /// Its time, s.
        t: f64,
        /// The previous sample's, s.
        previous: f64,
    },
    /// A split is not a sample index after the one before with a segment of two samples.
    BadSplit {
        /// The split's sample index.
        index: usize,
        /// How many samples the trajectory has.
        samples: usize,
    },
    /// A split was asked for that the trajectory does not have.
    NoSplit {
        /// The 0-based split asked for.
        split: usize,
        /// How many splits there are.
        count: usize,
    },
    /// A sample's value is beyond what a robot on a field can have.
    OutOfRange {
        /// The value.
        value: f64,
        /// The largest magnitude read for it.
        most: f64,
    },
    /// A waypoint's time is before the one before it, or outside the samples' times.
    BadWaypoint {
        /// Its time, s.
        t: f64,
        /// The samples' first and last times, s.
        span: (f64, f64),
    },
    /// A value to write is NaN or infinite (JSON has no such numbers).
    NotFinite {
        /// The value.
        value: f64,
    },
    /// A sample to write has module forces of a length other than 4.
    ModuleForces {
        /// The length given.
        found: usize,
    },
}

impl fmt::Display for ChoreoProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ChoreoProblem::TooFewSamples { found } => write!(
                f,
                "the trajectory has {found} sample{}; at least 2 are needed",
                if *found == 1 { "" } else { "s" }
            ),
            ChoreoProblem::SampleType { found } => write!(
                f,
                "sampleType {found} is not read; only Swerve samples (x, y, heading, vx, vy, \
                 omega, ax, ay, alpha) are"
            ),
            ChoreoProblem::TimeNotIncreasing { t, previous } => write!(
                f,
                "t = {t} s does not come after the previous sample's {previous} s"
            ),
            ChoreoProblem::BadSplit { index, samples } => write!(
                f,
                "split at sample {index} is not after the previous split and before the last \
                 of the {samples} samples"
            ),
            ChoreoProblem::NoSplit { split, count } => write!(
                f,
                "there is no split {split}: the trajectory has {count} split{} (0 to {})",
                if *count == 1 { "" } else { "s" },
                count.saturating_sub(1)
            ),
            ChoreoProblem::OutOfRange { value, most } => write!(
                f,
                "{value} is beyond what a robot on a field can have (at most {most} in \
                 magnitude is read)"
            ),
            ChoreoProblem::BadWaypoint { t, span } => write!(
                f,
                "a waypoint at t = {t} s is before the waypoint before it, or outside the \
                 samples' times ({} to {} s)",
                span.0, span.1
            ),
            ChoreoProblem::NotFinite { value } => {
                write!(f, "{value} cannot be written: JSON numbers are finite")
            }
            ChoreoProblem::ModuleForces { found } => write!(
                f,
                "{found} module forces given; Choreo takes 4 (FL, FR, BL, BR)"
            ),
        }
    }
}
