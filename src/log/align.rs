//! Many signals on one clock: the rows are the times of one signal, every other signal is
//! interpolated at those times (or held), and rows outside a signal's span are dropped at the
//! ends, never extrapolated.

use super::Series;
use crate::error::Result;
use crate::io::Table;

/// Whose times are the rows.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Clock {
    /// The first series.
    #[default]
    First,
    /// The series of this signal (as the user mapped it) or of this column of ours.
    Of(String),
}

/// Rows of the clock dropped because a signal has no sample around them.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Dropped {
    /// The signal.
    pub signal: String,
    /// Rows dropped before its first sample.
    pub start: usize,
    /// Rows dropped after its last sample.
    pub end: usize,
}

/// Signals on one clock.
#[derive(Debug, Clone, PartialEq)]
pub struct Aligned {
    /// `t` (seconds) and one column per series, named by our names.
    pub table: Table,
    /// The signal whose times are the rows.
    pub clock: String,
    /// The rows dropped at the ends, per signal that dropped any.
    pub dropped: Vec<Dropped>,
}

/// Puts `series` on the times of `clock`: see the module's documentation.
pub fn align(series: Vec<Series>, clock: &Clock, hold: bool) -> Result<Aligned> {
    let _ = (series, clock, hold);
    todo!("align")
}
