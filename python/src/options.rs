//! The keyword arguments of the Python functions as the library's options structs: the same
//! defaults and the same validation as the CLI's flags (the library validates; only the
//! spelling of a few values is parsed here).

use omnidrive::convert::Emit;
use omnidrive::frame::Pose;
use omnidrive::io::{Columns, TimeOrigin, TimeUnit};
use omnidrive::path::HeadingUnit;
use omnidrive::{Convention, Options, PathOptions, Stencil};
use pyo3::prelude::*;

use crate::errors::{InputError, to_py};

/// How a path is read and differentiated: the keywords every command shares.
#[derive(FromPyObject, Default)]
#[pyo3(from_item_all)]
pub struct PathKw {
    pub window: Option<usize>,
    pub order: Option<usize>,
    pub start: Option<(f64, f64, f64)>,
    pub heading_unit: Option<String>,
    pub unwrap: Option<bool>,
    pub map: Option<Vec<(String, String)>>,
    pub time_unit: Option<String>,
    pub time_origin: Option<String>,
    pub delimiter: Option<String>,
    pub clock: Option<String>,
    pub hold: Option<bool>,
    pub topic: Option<String>,
    pub log_time: Option<bool>,
}

/// What a conversion adds to the path's keywords.
#[derive(FromPyObject, Default)]
#[pyo3(from_item_all)]
pub struct ConvertKw {
    pub emit: Option<Vec<String>>,
    pub as_printed: Option<bool>,
    pub standstill: Option<f64>,
}

fn bad(text: String) -> PyErr {
    InputError::new_err(text)
}

impl PathKw {
    /// How a file is read: a log's signals and keywords, a CSV file's delimiter and columns.
    pub fn log(&self) -> PyResult<crate::input::LogRead> {
        Ok(crate::input::LogRead {
            map: self.map.clone().unwrap_or_default(),
            kw: crate::logs::LogKw {
                clock: self.clock.clone(),
                hold: self.hold,
                topic: self.topic.clone(),
                log_time: self.log_time,
            },
            delimiter: self.delimiter()?,
            columns: self.columns()?,
        })
    }

    /// The heading unit (`"rad"` or `"deg"`).
    pub fn heading_unit(&self) -> PyResult<HeadingUnit> {
        match self.heading_unit.as_deref() {
            None | Some("rad") => Ok(HeadingUnit::Radians),
            Some("deg") => Ok(HeadingUnit::Degrees),
            Some(other) => Err(bad(format!(
                "heading_unit: expected \"rad\" or \"deg\", got {other:?}"
            ))),
        }
    }

    /// The start pose, its heading in the heading unit.
    pub fn start(&self) -> PyResult<Pose> {
        let Some((x, y, phi)) = self.start else {
            return Ok(Pose::default());
        };
        if ![x, y, phi].iter().all(|v| v.is_finite()) {
            return Err(bad(format!(
                "start: expected three finite numbers (x, y, phi), got ({x}, {y}, {phi})"
            )));
        }
        let phi = match self.heading_unit()? {
            HeadingUnit::Degrees => phi.to_radians(),
            _ => phi,
        };
        Ok(Pose([x, y, phi]))
    }

    /// The path options.
    pub fn path(&self) -> PyResult<PathOptions> {
        let default = Stencil::default();
        let stencil = Stencil::new(
            self.window.unwrap_or(default.window()),
            self.order.unwrap_or(default.order()),
        )
        .map_err(|e| to_py(e, None))?;
        Ok(PathOptions {
            stencil,
            start: self.start()?,
            heading_unit: self.heading_unit()?,
            unwrap: self.unwrap.unwrap_or(true),
        })
    }

    /// The column map, the time unit and the time origin of the input.
    pub fn columns(&self) -> PyResult<Columns> {
        let mut columns = Columns::default();
        if let Some(unit) = &self.time_unit {
            columns.time_unit = TimeUnit::parse(unit).map_err(|e| to_py(e, None))?;
        }
        columns.time_origin = match self.time_origin.as_deref() {
            None | Some("file") => TimeOrigin::File,
            Some("first") => TimeOrigin::First,
            Some(other) => {
                return Err(bad(format!(
                    "time_origin: expected \"file\" or \"first\", got {other:?}"
                )));
            }
        };
        for (ours, theirs) in self.map.iter().flatten() {
            columns = columns
                .with_map(&format!("{ours}={theirs}"))
                .map_err(|e| to_py(e, None))?;
        }
        Ok(columns)
    }

    /// The field delimiter of a CSV file (`","` by default, `"tab"` for tabs).
    pub fn delimiter(&self) -> PyResult<u8> {
        match self.delimiter.as_deref() {
            None => Ok(b','),
            Some("tab" | "\t") => Ok(b'\t'),
            Some(d) if d.len() == 1 && d.is_ascii() => Ok(d.as_bytes()[0]),
            Some(d) => Err(bad(format!(
                "delimiter: expected one ASCII character or \"tab\", got {d:?}"
            ))),
        }
    }
}

impl ConvertKw {
    /// The column groups to emit (`state`, `electrical`, `loads`).
    pub fn emit(&self) -> PyResult<Emit> {
        let mut emit = Emit::default();
        for group in self.emit.iter().flatten() {
            match group.as_str() {
                "state" => emit.state = true,
                "electrical" => emit.electrical = true,
                "loads" => emit.loads = true,
                other => {
                    return Err(bad(format!(
                        "emit: expected state, electrical or loads, got {other:?}"
                    )));
                }
            }
        }
        Ok(emit)
    }

    /// The conversion options, with `path`'s.
    pub fn options(&self, path: &PathKw) -> PyResult<Options> {
        let default = Options::default();
        Ok(Options {
            path: path.path()?,
            convention: if self.as_printed.unwrap_or(false) {
                Convention::AsPrinted
            } else {
                Convention::Corrected
            },
            emit: self.emit()?,
            standstill: self.standstill.unwrap_or(default.standstill),
            delimiter: path.delimiter()?,
            columns: path.columns()?,
            ..default
        })
    }
}
