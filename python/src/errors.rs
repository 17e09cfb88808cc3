//! The library's errors as Python exceptions: bad input is `InputError` (a `ValueError`) with
//! the CLI's message, worded with this package's keyword names, and its file and line; I/O is
//! `OSError` (`FileNotFoundError` and its kin, by the error's kind); anything else is
//! `OmnidriveError`.

use omnidrive::Error;
use omnidrive::error::{Field, HeaderHint};
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    _omnidrive,
    OmnidriveError,
    PyException,
    "A computation that is not the caller's input failed."
);
pyo3::create_exception!(
    _omnidrive,
    InputError,
    PyValueError,
    "Bad input: a robot file, a path, a column or an option (`file`, `line`, `column` say where)."
);

/// The keyword (with its value, where the field is one value of a keyword) that sets `field`:
/// the library says `Stencil::window`, the caller wrote `window=`.
pub fn keyword(field: Field) -> String {
    let name = match field {
        Field::Window => "window",
        Field::Order => "order",
        Field::Standstill => "standstill",
        Field::EmitElectrical => "emit 'electrical'",
        Field::EmitLoads => "emit 'loads'",
        Field::Delimiter => "delimiter",
        Field::Map => "map",
        Field::TimeUnit => "time_unit",
        Field::HeadingUnit => "heading_unit",
        Field::Margin => "margin",
        Field::RetimeRate | Field::GenRate => "rate",
        Field::MaxVelocity => "max_velocity",
        Field::MaxAcceleration => "max_acceleration",
        Field::MaxAngularVelocity => "max_angular_velocity",
        Field::MaxAngularAcceleration => "max_angular_acceleration",
        Field::StartSpeed => "start_speed",
        Field::EndSpeed => "end_speed",
        // A field the library adds later (or one no function here takes): its own name.
        other => return other.to_string(),
    };
    name.to_string()
}

/// A library error worded with this package's keywords.
pub fn message(e: &Error) -> String {
    match e {
        Error::Option { field, problem } => {
            format!("{} {}", keyword(*field), problem.named(&keyword))
        }
        Error::Retime { problem } => problem.named(&keyword).to_string(),
        Error::Header { problem, hints } => {
            let hints: String = hints.iter().map(|h| format!("; {}", hint(h))).collect();
            format!("line 1 (header): {problem}{hints}")
        }
        e => e.to_string(),
    }
}

fn hint(h: &HeaderHint) -> String {
    match h {
        HeaderHint::Delimiter(d) => format!(
            "the header is one column holding '{}': pass delimiter={:?}",
            (*d as char).escape_default(),
            (*d as char).to_string()
        ),
        HeaderHint::Map(s) => {
            let pairs: Vec<String> = s.pairs.iter().map(|(o, t)| format!("{o}={t:?}")).collect();
            let mut text = format!("{}: pass {}", s.files(), pairs.join(", "));
            if let Some(u) = s.time_unit {
                text.push_str(&format!(", time_unit={:?}", u.to_string()));
            }
            if s.degrees {
                text.push_str(", heading_unit=\"deg\"");
            }
            text + &s.unfound_text()
        }
        other => other.to_string(),
    }
}

/// Where an error is: the line and column of a file (or of a table's rows, counted as a
/// file's, the names being line 1).
fn located(e: &Error) -> (Option<u64>, Option<String>) {
    match e {
        Error::Cell { line, column, .. } => (Some(*line), Some(column.clone())),
        Error::Row { line, .. } | Error::Derivative { line, .. } => (Some(*line), None),
        Error::Header { .. } => (Some(1), None),
        Error::Yaml { line, .. } => (line.map(|l| l as u64), None),
        Error::InFile { source, .. } => located(source),
        _ => (None, None),
    }
}

/// `e` as a Python exception; `file` (when the input was a file) leads its message, as the
/// CLI's does.
pub fn to_py(e: Error, file: Option<&str>) -> PyErr {
    // An option is the caller's, not the file's: the CLI names no file for it either.
    let file = file.filter(|_| !matches!(e, Error::Option { .. }));
    let text = match file {
        Some(f) => format!("{f}: {}", message(&e)),
        None => message(&e),
    };
    if let Some(io) = e.io_error() {
        let kind = io.kind();
        return PyErr::from(std::io::Error::new(kind, text));
    }
    if !e.is_bad_input() {
        return OmnidriveError::new_err(text);
    }
    let (line, column) = located(&e);
    Python::attach(|py| {
        let err = InputError::new_err(text);
        let value = err.value(py);
        // Setting attributes on a fresh exception instance cannot fail but for memory.
        let _ = value.setattr("file", file);
        let _ = value.setattr("line", line);
        let _ = value.setattr("column", column);
        err
    })
}
