//! One cell's text as a number: the one cell parser of the crate (fast-float2 on bytes, the
//! grammar of `str::parse::<f64>`), with the reason a cell is not a usable number.

use crate::error::{CellProblem, Error, Result};

/// Parses one cell as any number, infinities and NaN included (for comparing files).
pub fn parse_number(raw: &[u8]) -> Option<f64> {
    fast_float2::parse::<f64, _>(raw.trim_ascii()).ok()
}

/// Parses one cell as a finite number; `line` and `column` locate it for the message.
pub fn parse_cell(raw: &[u8], line: u64, column: &str) -> Result<f64> {
    let bytes = raw.trim_ascii();
    match fast_float2::parse::<f64, _>(bytes) {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(Error::Cell {
            line,
            column: column.to_string(),
            value: String::from_utf8_lossy(bytes).into_owned(),
            problem: describe_bad_number(bytes),
        }),
    }
}

/// Why a cell is not a usable number (the slow path, for the message).
fn describe_bad_number(bytes: &[u8]) -> CellProblem {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return CellProblem::NotUtf8;
    };
    match text.parse::<f64>() {
        _ if text.is_empty() => CellProblem::Empty,
        Ok(_) => CellProblem::NotFinite,
        Err(_) => CellProblem::NotANumber,
    }
}
