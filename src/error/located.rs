//! What is wrong with a robot as a whole, a row or a cell of a CSV file: small closed sets,
//! typed, so that a caller can tell them apart without reading the message.

use std::fmt;

use super::num;

/// Why a robot cannot follow an arbitrary path (document section 3).
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum UnusableReason {
    /// Fewer than 3 wheels.
    TooFewWheels {
        /// Wheels the file has.
        wheels: usize,
    },
    /// Every roller axis is parallel.
    ParallelRollers {
        /// Their angle in the body frame, degrees in [0, 180).
        degrees: f64,
    },
    /// All contact points lie on one straight line.
    Collinear,
    /// J₀ has rank below 3.
    Rank {
        /// Its rank.
        rank: usize,
        /// Its singular values, largest first.
        singular_values: [f64; 3],
    },
    /// J₀ is numerically singular in metres: the contact points are too close to the centre.
    TooSmall {
        /// Its singular values, largest first.
        singular_values: [f64; 3],
        /// The farthest contact point from the centre, m.
        scale: f64,
    },
    /// The singular value decomposition of J₀ does not converge.
    NoDecomposition,
}

impl fmt::Display for UnusableReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            UnusableReason::TooFewWheels { wheels } => {
                write!(f, "needs at least 3 wheels, the file has {wheels}")
            }
            UnusableReason::ParallelRollers { degrees } => write!(
                f,
                "the roller axes of all wheels are parallel (at {degrees:.3}° in the body frame), \
                 so no wheel can drive across them"
            ),
            UnusableReason::Collinear => write!(
                f,
                "all contact points lie on one straight line (document section 3 criterion)"
            ),
            UnusableReason::Rank {
                rank,
                singular_values: [a, b, c],
            } => write!(
                f,
                "J₀ has rank {rank} < 3 (singular values {a:.3e}, {b:.3e}, {c:.3e}): the wheels' \
                 lines of action meet in one point or are parallel"
            ),
            UnusableReason::TooSmall {
                singular_values: [a, b, c],
                scale,
            } => write!(
                f,
                "J₀ is numerically singular (singular values {a:.3e}, {b:.3e}, {c:.3e}): the \
                 contact points, {scale:.3e} m from the centre at most, are too close to it for \
                 the spin to be told from the wheels' speeds"
            ),
            UnusableReason::NoDecomposition => write!(
                f,
                "the singular value decomposition of J₀ does not converge (values too extreme)"
            ),
        }
    }
}

/// What a computed value that is not finite suggests.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Suspect {
    /// Nothing to suggest.
    Nothing,
    /// A conversion's: a time step too small, or a radius or mass too extreme.
    Extremes,
}

/// What is wrong with a whole row.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq)]
pub enum RowProblem {
    /// The row has another number of fields than the header.
    Fields {
        /// Fields of the row.
        fields: usize,
        /// Fields of the header.
        header: usize,
    },
    /// The line is longer than the reader's limit: not a CSV row.
    TooLong {
        /// The limit, MiB.
        mib: u64,
    },
    /// The time does not increase.
    NotIncreasing {
        /// This sample's time, s.
        t: f64,
        /// The previous sample's line.
        previous_line: u64,
        /// Its time, s.
        previous_t: f64,
    },
    /// A value computed from the row is not finite.
    NotFinite {
        /// The output column.
        column: String,
        /// The value.
        value: f64,
        /// What it suggests.
        suspect: Suspect,
    },
}

impl fmt::Display for RowProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RowProblem::Fields { fields, header } => {
                write!(f, "{fields} fields, but the header has {header}")
            }
            RowProblem::TooLong { mib } => write!(
                f,
                "longer than {mib} MiB; not a CSV row (is this a trajectory file?)"
            ),
            RowProblem::NotIncreasing {
                t,
                previous_line,
                previous_t,
            } => write!(
                f,
                "t = {} does not increase (previous sample, line {previous_line}, has t = {})",
                num(*t),
                num(*previous_t)
            ),
            RowProblem::NotFinite {
                column,
                value,
                suspect,
            } => {
                write!(f, "column '{column}' comes out as {value}")?;
                match suspect {
                    Suspect::Nothing => Ok(()),
                    Suspect::Extremes => write!(
                        f,
                        " (a time step too small, or a radius or mass too extreme?)"
                    ),
                }
            }
        }
    }
}

/// What is wrong with one cell (whose text the error holds as `value`).
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CellProblem {
    /// Not UTF-8 text.
    NotUtf8,
    /// Empty.
    Empty,
    /// A number, but infinite or NaN.
    NotFinite,
    /// Not a number.
    NotANumber,
    /// A number too large to plot.
    TooLarge {
        /// The largest magnitude plotted.
        max: f64,
    },
}

impl CellProblem {
    /// The message for the cell `value`.
    pub fn describe<'a>(&'a self, value: &'a str) -> impl fmt::Display + 'a {
        Described(*self, value)
    }
}

/// A cell problem with the cell's text.
struct Described<'a>(CellProblem, &'a str);

impl fmt::Display for Described<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let value = self.1;
        match self.0 {
            CellProblem::NotUtf8 => write!(f, "{value} is not UTF-8 text"),
            CellProblem::Empty => write!(f, "empty, expected a number"),
            CellProblem::NotFinite => write!(f, "\"{value}\" is not a finite number"),
            CellProblem::NotANumber => write!(f, "\"{value}\" is not a number"),
            CellProblem::TooLarge { max } => {
                write!(f, "{value} is too large to plot (at most {max:e} in magnitude)")
            }
        }
    }
}
