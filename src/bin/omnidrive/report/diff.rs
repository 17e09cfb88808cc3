//! `omnidrive diff`: the report of differing cells.

use std::fmt;

use omnidrive::tools::diff::DiffReport;

use super::number;

/// A diff report as text.
pub struct DiffText<'a>(pub &'a DiffReport);

impl fmt::Display for DiffText<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(h) = &self.0.header_mismatch {
            return writeln!(f, "{h}");
        }
        for d in &self.0.first {
            write!(
                f,
                "line {}, column '{}': expected {}, actual {}",
                d.line, d.column, d.expected, d.actual
            )?;
            match d.error {
                Some(e) => writeln!(f, " (|a - e| = {})", number(e))?,
                None => writeln!(f, " (text)")?,
            }
        }
        if self.0.rows.0 != self.0.rows.1 {
            writeln!(
                f,
                "row count differs: expected {} rows, actual {}",
                self.0.rows.0, self.0.rows.1
            )?;
        }
        writeln!(
            f,
            "{} of {} cells differ (rows compared: {})",
            self.0.differing,
            self.0.cells,
            self.0.rows.0.min(self.0.rows.1)
        )?;
        for w in self
            .0
            .worst
            .iter()
            .filter(|w| w.error > 0.0 || w.differing > 0)
        {
            writeln!(
                f,
                "  {}: worst |a - e| = {} at line {}, {} cells out of tolerance",
                w.column,
                number(w.error),
                w.line,
                w.differing
            )?;
        }
        Ok(())
    }
}
