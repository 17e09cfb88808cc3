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
                write!(
                    f,
                    "{value} is too large to plot (at most {max:e} in magnitude)"
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Error;
    use super::*;

    #[test]
    fn each_unusable_reason_reads_as_before() {
        let sv = [2.0, 1.0, 1e-20];
        for (reason, says) in [
            (
                UnusableReason::TooFewWheels { wheels: 2 },
                "needs at least 3 wheels, the file has 2",
            ),
            (
                UnusableReason::ParallelRollers { degrees: 90.0 },
                "the roller axes of all wheels are parallel (at 90.000° in the body frame), so no \
                 wheel can drive across them",
            ),
            (
                UnusableReason::Collinear,
                "all contact points lie on one straight line (document section 3 criterion)",
            ),
            (
                UnusableReason::Rank {
                    rank: 2,
                    singular_values: sv,
                },
                "J₀ has rank 2 < 3 (singular values 2.000e0, 1.000e0, 1.000e-20): the wheels' \
                 lines of action meet in one point or are parallel",
            ),
            (
                UnusableReason::TooSmall {
                    singular_values: sv,
                    scale: 1e-300,
                },
                "J₀ is numerically singular (singular values 2.000e0, 1.000e0, 1.000e-20): the \
                 contact points, 1.000e-300 m from the centre at most, are too close to it for \
                 the spin to be told from the wheels' speeds",
            ),
            (
                UnusableReason::NoDecomposition,
                "the singular value decomposition of J₀ does not converge (values too extreme)",
            ),
        ] {
            let e = Error::Unusable { reason };
            assert_eq!(e.to_string(), format!("unusable robot: {says}"));
        }
    }

    #[test]
    fn each_row_problem_reads_as_before() {
        for (problem, says) in [
            (
                RowProblem::Fields {
                    fields: 3,
                    header: 4,
                },
                "line 9: 3 fields, but the header has 4",
            ),
            (
                RowProblem::TooLong { mib: 16 },
                "line 9: longer than 16 MiB; not a CSV row (is this a trajectory file?)",
            ),
            (
                RowProblem::NotIncreasing {
                    t: 0.5,
                    previous_line: 8,
                    previous_t: 0.5,
                },
                "line 9: t = 0.5 does not increase (previous sample, line 8, has t = 0.5)",
            ),
            (
                RowProblem::NotFinite {
                    column: "torque_1".into(),
                    value: f64::NAN,
                    suspect: Suspect::Extremes,
                },
                "line 9: column 'torque_1' comes out as NaN (a time step too small, or a radius \
                 or mass too extreme?)",
            ),
            (
                RowProblem::NotFinite {
                    column: "x".into(),
                    value: f64::INFINITY,
                    suspect: Suspect::Nothing,
                },
                "line 9: column 'x' comes out as inf",
            ),
        ] {
            assert_eq!(Error::Row { line: 9, problem }.to_string(), says);
        }
    }

    #[test]
    fn each_cell_problem_reads_as_before() {
        for (problem, value, says) in [
            (
                CellProblem::NotUtf8,
                "a\u{fffd}",
                "a\u{fffd} is not UTF-8 text",
            ),
            (CellProblem::Empty, "", "empty, expected a number"),
            (
                CellProblem::NotFinite,
                "inf",
                "\"inf\" is not a finite number",
            ),
            (
                CellProblem::NotANumber,
                "1.2.3",
                "\"1.2.3\" is not a number",
            ),
            (
                CellProblem::TooLarge { max: 1e300 },
                "1e301",
                "1e301 is too large to plot (at most 1e300 in magnitude)",
            ),
        ] {
            let e = Error::Cell {
                line: 43,
                column: "x".into(),
                value: value.into(),
                problem,
            };
            assert_eq!(e.to_string(), format!("line 43, column 'x': {says}"));
        }
    }
}
