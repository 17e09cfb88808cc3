//! What a function reads: numpy columns (a [`Table`]) or a file in any form the CLI reads by
//! its name (CSV streamed, a Choreo or PathPlanner file read whole), and CSV text turned
//! back into columns where a command's output is text.

use std::fs::File;
use std::io::BufReader;
use std::path::Path;

use numpy::{PyArray1, PyReadonlyArray1};
use omnidrive::Result;
use omnidrive::io::{Columns, CsvIn, Record, Table};
use omnidrive::path::PathOptions;
use omnidrive::planner::{self, Format, Planned, ReadOptions};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A command's input.
pub enum Input {
    /// Columns of numbers (from numpy), read as a CSV file's.
    Table(Table),
    /// A CSV file, streamed.
    Csv(BufReader<File>),
    /// A planner's file, read whole.
    Planned(Planned),
}

/// A file or columns, as Python hands them: a path, or names and float64 arrays.
#[derive(FromPyObject)]
pub enum Given<'py> {
    /// A path.
    Path(std::path::PathBuf),
    /// Names and their columns.
    Columns(Vec<String>, Vec<PyReadonlyArray1<'py, f64>>),
}

impl Given<'_> {
    /// The file's name for messages, when the input is a file.
    pub fn file(&self) -> Option<String> {
        match self {
            Given::Path(p) => Some(p.display().to_string()),
            Given::Columns(..) => None,
        }
    }

    /// What to open, borrowed from Python's objects so that the copy and the reading run
    /// without the GIL ([`Pending::open`]).
    pub fn pending(&self) -> PyResult<Pending<'_>> {
        match self {
            Given::Columns(names, arrays) => {
                let slices = arrays
                    .iter()
                    .map(|a| a.as_slice())
                    .collect::<Result<_, _>>();
                Ok(Pending::Columns(names, slices?))
            }
            Given::Path(p) => Ok(Pending::Path(p)),
        }
    }
}

/// An input ready to be opened without the GIL: contiguous float64 slices, or a path.
pub enum Pending<'a> {
    /// Names and their numbers.
    Columns(&'a [String], Vec<&'a [f64]>),
    /// A file.
    Path(&'a Path),
}

impl Pending<'_> {
    /// Opens the input: a copy of the columns (the library's table owns its numbers), or the
    /// file in the form its name says; with what the file's reading warns about, in `said`.
    pub fn open(self, path: PathOptions, log: &LogRead, said: &mut Said) -> Result<Input> {
        match self {
            Pending::Columns(names, slices) => {
                let columns = slices.iter().map(|s| s.to_vec()).collect();
                Ok(Input::Table(Table::new(names.to_vec(), columns)))
            }
            Pending::Path(p) => open_file(p, path, log, said),
        }
    }
}

/// How a file is read: a log's map of (our name, signal) pairs and its keywords, and a CSV
/// file's delimiter and columns (for the epoch warning before it is read).
#[derive(Default, Clone)]
pub struct LogRead {
    pub map: Vec<(String, String)>,
    pub kw: crate::logs::LogKw,
    pub delimiter: u8,
    pub columns: Columns,
}

/// The warnings of a call, in the CLI's words: the Python layer hands them to `warnings.warn`
/// once Rust is done (OmnidriveWarning; made errors by a warnings filter, as `--strict`).
pub type Said = Vec<String>;

/// Opens a file as the CLI does: by its name's format.
fn open_file(p: &Path, path: PathOptions, log: &LogRead, said: &mut Said) -> Result<Input> {
    let format = Format::of_path(p);
    if format.is_log() {
        let turn = match path.heading_unit {
            omnidrive::path::HeadingUnit::Degrees => 360.0,
            _ => std::f64::consts::TAU,
        };
        return crate::logs::read(p, format, &log.map, &log.kw, turn, said).map(Input::Table);
    }
    let file = File::open(p)?;
    let Some(kind) = format.planner() else {
        if let Ok(Some(t)) = omnidrive::io::epoch_start(File::open(p)?, log.delimiter, &log.columns)
        {
            said.push(format!(
                "{}: {}: pass time_origin=\"first\" to count from the first row, exactly",
                p.display(),
                omnidrive::io::epoch_words(t)
            ));
        }
        return Ok(Input::Csv(BufReader::with_capacity(1 << 16, file)));
    };
    if file.metadata()?.len() > planner::MAX_BYTES {
        return Err(planner::too_large(kind, file.metadata()?.len()));
    }
    let bytes = planner::read_limited(file, kind)?;
    planner::read(&bytes, format, ReadOptions::default(), path).map(Input::Planned)
}

/// A Python dict of column name → numpy array, moving each column's numbers (no copy).
pub fn to_dict<'py>(py: Python<'py>, table: Table) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    let (names, columns) = table.into_parts();
    for (name, column) in names.into_iter().zip(columns) {
        dict.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(dict)
}

/// Every column of a CSV text as numbers, named as the column map renames them, times in
/// seconds (a cell that is not a finite number is an error at its line and column).
pub fn read_csv<R: std::io::Read>(input: R, delimiter: u8, columns: &Columns) -> Result<Table> {
    let mut reader = CsvIn::open(input, delimiter, columns)?;
    let names = reader.names().to_vec();
    let labels = reader.labels().to_vec();
    let time = reader.find("t");
    let unit = reader.time_unit();
    let mut data = vec![Vec::new(); names.len()];
    let mut record = Record::default();
    while let Some(line) = reader.next_record(&mut record)? {
        for (k, column) in data.iter_mut().enumerate() {
            let v = record.number(k, line, &labels[k])?;
            column.push(if Some(k) == time { unit.seconds(v) } else { v });
        }
    }
    Ok(Table::new(names, data))
}
