//! `omnidrive diff`: two CSV files compared cell by cell as numbers, for golden-file tests.
//!
//! A golden file written by one build and read back by another must match to a tolerance,
//! not byte for byte: |a − e| ≤ atol + rtol·|e| in every numeric cell; cells that are not
//! numbers in both files are compared as text. [`folder`] pairs the files of two folders.

pub mod folder;

use std::io::Read;

use crate::io::Record;

use crate::error::{Field, OptionProblem, Result};
use crate::io::{CsvIn, parse_number};

/// How close two numbers must be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

impl Tolerance {
    /// The default tolerances, which `omnidrive diff` shows as its defaults.
    pub const DEFAULT: Tolerance = Tolerance {
        rtol: 1e-9,
        atol: 1e-12,
    };
}

impl Default for Tolerance {
    fn default() -> Self {
        Tolerance::DEFAULT
    }
}

/// The time column, which `--columns` keeps unless told otherwise.
pub const TIME: &str = "t";

/// Whether the time column is compared.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TimeColumn {
    /// Compared whenever either file has it, even when [`DiffOptions::columns`] leaves it
    /// out: a golden file whose rows moved in time is not equal.
    #[default]
    Compared,
    /// Never compared.
    Skipped,
}

/// What to do with a name in [`DiffOptions::columns`] or [`DiffOptions::column_tolerances`]
/// that neither file has.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UnknownNames {
    /// An error of the option (one pair of files).
    #[default]
    Refuse,
    /// Listed in [`DiffReport::absent`] (the files of a folder, where a name may belong to
    /// some of them only).
    List,
}

/// How two files are compared.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DiffOptions {
    /// The tolerance of every column without its own.
    pub tolerance: Tolerance,
    /// Columns with their own tolerance.
    pub column_tolerances: Vec<(String, Tolerance)>,
    /// Compare only these columns (and the time column, see [`TimeColumn`]); `None`: all,
    /// and the headers must be the same.
    pub columns: Option<Vec<String>>,
    /// Whether the time column is compared.
    pub time: TimeColumn,
    /// What a name neither file has means.
    pub unknown_names: UnknownNames,
    /// The field delimiter.
    pub delimiter: u8,
}

impl DiffOptions {
    /// The default tolerances on every column, fields delimited by `delimiter`.
    pub fn new(delimiter: u8) -> Self {
        DiffOptions {
            delimiter,
            ..DiffOptions::default()
        }
    }

    /// The tolerance of `column`: its own, or the default one.
    pub fn tolerance_of(&self, column: &str) -> Tolerance {
        self.column_tolerances
            .iter()
            .find(|(c, _)| c == column)
            .map_or(self.tolerance, |(_, t)| *t)
    }

    /// The names the options give (columns, then columns with a tolerance), each once.
    fn names(&self) -> impl Iterator<Item = (Field, &str)> {
        let chosen = self
            .columns
            .iter()
            .flatten()
            .map(|c| (Field::DiffColumns, c));
        let tolerances = self
            .column_tolerances
            .iter()
            .map(|(c, _)| (Field::DiffTolerances, c));
        chosen.chain(tolerances).map(|(f, c)| (f, c.as_str()))
    }
}

/// One cell that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct CellDiff {
    /// 1-based line (header = line 1).
    pub line: u64,
    /// Column name.
    pub column: String,
    /// Expected text.
    pub expected: String,
    /// Actual text.
    pub actual: String,
    /// |a − e| for numbers, `None` for text.
    pub error: Option<f64>,
}

/// The worst numeric difference seen in one column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnWorst {
    /// Column name.
    pub column: String,
    /// Largest |a − e|.
    pub error: f64,
    /// Line where it occurs.
    pub line: u64,
    /// Cells of this column out of tolerance.
    pub differing: u64,
}

/// What `diff` found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DiffReport {
    /// Set when the headers (or the chosen columns) do not match; nothing else is compared.
    pub header_mismatch: Option<String>,
    /// Data rows in the expected and the actual file.
    pub rows: (u64, u64),
    /// Cells compared.
    pub cells: u64,
    /// Cells out of tolerance.
    pub differing: u64,
    /// The first differing cells (at most [`FIRST`]).
    pub first: Vec<CellDiff>,
    /// Per compared column, the worst numeric difference.
    pub worst: Vec<ColumnWorst>,
    /// The names of the options that neither file has, with [`UnknownNames::List`].
    pub absent: Vec<String>,
}

/// Names the file an error of reading it came from: `expected file: line 3: …`.
fn in_file(which: &'static str, e: crate::Error) -> crate::Error {
    match e {
        crate::Error::Io(_) => e,
        other => crate::Error::InFile {
            which,
            source: Box::new(other),
        },
    }
}

/// How many differing cells a report lists.
pub const FIRST: usize = 10;

impl DiffReport {
    /// True when the files agree within tolerance.
    pub fn equal(&self) -> bool {
        self.header_mismatch.is_none() && self.rows.0 == self.rows.1 && self.differing == 0
    }
}

/// A compared column: its name, its index in the expected and in the actual file, and its
/// tolerance.
#[derive(Debug)]
struct Pair {
    name: String,
    expected: usize,
    actual: usize,
    tolerance: Tolerance,
}

/// Compares `expected` with `actual` as `options` say.
pub fn compare<A: Read, B: Read>(
    expected: A,
    actual: B,
    options: &DiffOptions,
) -> Result<DiffReport> {
    let mut re = CsvIn::new(expected, options.delimiter).map_err(|e| in_file("expected", e))?;
    let mut ra = CsvIn::new(actual, options.delimiter).map_err(|e| in_file("actual", e))?;
    let mut report = DiffReport {
        absent: absent(re.names(), ra.names(), options)?,
        ..DiffReport::default()
    };
    let pairs = match pairs(re.names(), ra.names(), options) {
        Ok(pairs) => pairs,
        Err(mismatch) => {
            report.header_mismatch = Some(mismatch);
            return Ok(report);
        }
    };
    report.worst = pairs
        .iter()
        .map(|p| ColumnWorst {
            column: p.name.clone(),
            error: 0.0,
            line: 0,
            differing: 0,
        })
        .collect();
    let (mut a, mut b) = (Record::default(), Record::default());
    loop {
        let line_e = next(&mut re, &mut a, "expected")?;
        let line_a = next(&mut ra, &mut b, "actual")?;
        report.rows.0 += u64::from(line_e.is_some());
        report.rows.1 += u64::from(line_a.is_some());
        let Some((line, _)) = line_e.zip(line_a) else {
            // Count the rest of the longer file.
            report.rows.0 += rest(&mut re, &mut a, "expected")?;
            report.rows.1 += rest(&mut ra, &mut b, "actual")?;
            return Ok(report);
        };
        report.row(&pairs, line, (&a, &b));
    }
}

/// The names of the options that neither header has: an error of the option with
/// [`UnknownNames::Refuse`], the list of them with [`UnknownNames::List`].
fn absent(he: &[String], ha: &[String], options: &DiffOptions) -> Result<Vec<String>> {
    let mut absent: Vec<String> = Vec::new();
    for (field, name) in options.names() {
        if he.iter().chain(ha).any(|h| h == name) || absent.iter().any(|a| a == name) {
            continue;
        }
        match options.unknown_names {
            UnknownNames::Refuse => {
                return Err(crate::Error::option(
                    field,
                    OptionProblem::NoSuchColumn {
                        column: name.to_string(),
                    },
                ));
            }
            UnknownNames::List => absent.push(name.to_string()),
        }
    }
    Ok(absent)
}

/// The next record of one file, its errors naming the file.
fn next<R: Read>(
    reader: &mut CsvIn<R>,
    record: &mut Record,
    which: &'static str,
) -> Result<Option<u64>> {
    reader.next_record(record).map_err(|e| in_file(which, e))
}

/// The records left in one file.
fn rest<R: Read>(reader: &mut CsvIn<R>, record: &mut Record, which: &'static str) -> Result<u64> {
    let mut rows = 0;
    while next(reader, record, which)?.is_some() {
        rows += 1;
    }
    Ok(rows)
}

/// The columns compared, from the two headers: all of them when they are the same, or
/// the chosen ones with the time column first; the `Err` says how the headers do not match.
/// A chosen column neither file has is left out (see [`absent`]).
fn pairs(
    he: &[String],
    ha: &[String],
    options: &DiffOptions,
) -> std::result::Result<Vec<Pair>, String> {
    let time = options.time == TimeColumn::Compared;
    let names: Vec<&str> = match &options.columns {
        None if he != ha => {
            return Err(format!(
                "headers differ: expected [{}], actual [{}]",
                he.join(","),
                ha.join(",")
            ));
        }
        None => he.iter().map(String::as_str).collect(),
        Some(cols) => {
            let with_time = time && !cols.iter().any(|c| c == TIME);
            let mut names: Vec<&str> = with_time.then_some(TIME).into_iter().collect();
            for c in cols {
                if !names.contains(&c.as_str()) {
                    names.push(c);
                }
            }
            names
        }
    };
    let mut pairs = Vec::new();
    for c in names.into_iter().filter(|&c| time || c != TIME) {
        let pair = (
            he.iter().position(|h| h == c),
            ha.iter().position(|h| h == c),
        );
        match pair {
            (Some(expected), Some(actual)) => pairs.push(Pair {
                name: c.to_string(),
                expected,
                actual,
                tolerance: options.tolerance_of(c),
            }),
            (None, None) => {}
            (e, _) => {
                return Err(format!(
                    "column '{c}' is missing from the {} file",
                    if e.is_none() { "expected" } else { "actual" }
                ));
            }
        }
    }
    Ok(pairs)
}

impl Tolerance {
    /// Whether two cells agree, and |a − e| when both are numbers (infinite for NaN against
    /// a number); text cells agree when they are the same text.
    fn judge(&self, te: &[u8], ta: &[u8]) -> (bool, Option<f64>) {
        match (parse_number(te), parse_number(ta)) {
            (Some(e), Some(x)) => {
                // Identical cells are equal, infinities and NaN included: no error at all.
                let identical = e == x || (e.is_nan() && x.is_nan());
                let err = if identical { 0.0 } else { (x - e).abs() };
                // An infinite error is never within tolerance, even of an infinite cell.
                let same = identical || (err.is_finite() && err <= self.atol + self.rtol * e.abs());
                (same, Some(if err.is_nan() { f64::INFINITY } else { err }))
            }
            _ => (te == ta, None),
        }
    }
}

impl DiffReport {
    /// One row of each file at `line`: every compared cell judged and counted.
    fn row(&mut self, pairs: &[Pair], line: u64, (a, b): (&Record, &Record)) {
        for (k, pair) in pairs.iter().enumerate() {
            let te = a[pair.expected].trim_ascii();
            let ta = b[pair.actual].trim_ascii();
            self.cells += 1;
            let (same, error) = pair.tolerance.judge(te, ta);
            let worst = &mut self.worst[k];
            if let Some(err) = error.filter(|&e| e > worst.error) {
                worst.error = err;
                worst.line = line;
            }
            if !same {
                worst.differing += 1;
                self.differing += 1;
                if self.first.len() < FIRST {
                    self.first.push(CellDiff {
                        line,
                        column: pair.name.clone(),
                        expected: String::from_utf8_lossy(te).into_owned(),
                        actual: String::from_utf8_lossy(ta).into_owned(),
                        error,
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(a: &str, b: &str) -> DiffReport {
        compare(a.as_bytes(), b.as_bytes(), &DiffOptions::new(b',')).unwrap()
    }

    #[test]
    fn equal_within_tolerance_and_text_cells() {
        let r = run(
            "t,x,n\n0,1.0,a\n1,2.0,b\n",
            "t,x,n\n0.0,1.0000000000001,a\n1,2,b\n",
        );
        assert!(r.equal(), "{r:?}");
        assert_eq!(r.cells, 6);
    }

    #[test]
    fn one_perturbed_cell_is_named() {
        let r = run("t,x\n0,1\n1,2\n", "t,x\n0,1\n1,2.001\n");
        assert!(!r.equal());
        assert_eq!(r.differing, 1);
        assert_eq!((r.first[0].line, r.first[0].column.as_str()), (3, "x"));
        assert!((r.worst[1].error - 0.001).abs() < 1e-12);
    }

    #[test]
    fn identical_infinities_and_nan_have_no_error() {
        let r = run(
            "t,x,y\n0,inf,nan\n1,-inf,1\n",
            "t,x,y\n0,inf,nan\n1,-inf,1\n",
        );
        assert!(r.equal(), "{r:?}");
        assert!(r.worst.iter().all(|w| w.error == 0.0), "{r:?}");
        let r = run("t,x\n0,inf\n", "t,x\n0,-inf\n");
        assert!(!r.equal());
        assert_eq!(r.worst[1].error, f64::INFINITY);
    }

    #[test]
    fn a_column_neither_file_has_is_a_usage_error() {
        let mut options = DiffOptions::new(b',');
        options.columns = Some(vec!["nope".to_string()]);
        let e = compare(&b"t,x\n0,1\n"[..], &b"t,x\n0,1\n"[..], &options).unwrap_err();
        assert!(
            e.to_string().starts_with("diff::columns names 'nope'"),
            "{e}"
        );
        options.columns = Some(vec!["x".to_string()]);
        let r = compare(&b"t,x\n0,1\n"[..], &b"t,y\n0,1\n"[..], &options).unwrap();
        assert!(r.header_mismatch.is_some());
        // In a folder, the name is listed instead: another file may have it.
        options.columns = Some(vec!["nope".to_string(), "x".to_string()]);
        options.unknown_names = UnknownNames::List;
        let r = compare(&b"t,x\n0,1\n"[..], &b"t,x\n0,1\n"[..], &options).unwrap();
        assert!(r.equal(), "{r:?}");
        assert_eq!(r.absent, ["nope"]);
    }

    /// Guards the rule that `--columns` does not silently stop comparing time.
    #[test]
    fn chosen_columns_keep_the_time_column_unless_it_is_skipped() {
        let (e, a) = ("t,x,y\n0,1,5\n1,2,6\n", "t,x,y\n0,1,5\n1.5,2,7\n");
        let mut options = DiffOptions::new(b',');
        options.columns = Some(vec!["x".to_string()]);
        let r = compare(e.as_bytes(), a.as_bytes(), &options).unwrap();
        let compared: Vec<&str> = r.worst.iter().map(|w| w.column.as_str()).collect();
        assert_eq!(compared, ["t", "x"]);
        assert_eq!((r.differing, r.first[0].column.as_str()), (1, "t"));
        options.time = TimeColumn::Skipped;
        let r = compare(e.as_bytes(), a.as_bytes(), &options).unwrap();
        assert!(r.equal(), "{r:?}");
        assert_eq!(r.cells, 2);
        // Skipped without chosen columns: every column but time.
        options.columns = None;
        let r = compare(e.as_bytes(), a.as_bytes(), &options).unwrap();
        assert_eq!(
            (r.cells, r.differing, r.first[0].column.as_str()),
            (4, 1, "y")
        );
        // Time missing from one file is a mismatch, not a column silently left out.
        options.time = TimeColumn::Compared;
        options.columns = Some(vec!["x".to_string()]);
        let r = compare(e.as_bytes(), &b"x,y\n1,5\n2,6\n"[..], &options).unwrap();
        assert_eq!(
            r.header_mismatch.as_deref(),
            Some("column 't' is missing from the actual file")
        );
    }

    #[test]
    fn a_column_tolerance_applies_to_its_column_only() {
        let (e, a) = ("t,x,y\n0,1,1\n", "t,x,y\n0,1.01,1.01\n");
        let mut options = DiffOptions::new(b',');
        options.column_tolerances = vec![(
            "x".to_string(),
            Tolerance {
                rtol: 0.02,
                atol: 0.0,
            },
        )];
        let r = compare(e.as_bytes(), a.as_bytes(), &options).unwrap();
        assert_eq!((r.differing, r.first[0].column.as_str()), (1, "y"));
        assert_eq!(options.tolerance_of("y"), Tolerance::DEFAULT);
        options.column_tolerances[0].0 = "z".to_string();
        let e = compare(e.as_bytes(), a.as_bytes(), &options).unwrap_err();
        assert_eq!(
            e.to_string(),
            "diff::column_tolerances names 'z', a column neither file has"
        );
    }

    #[test]
    fn header_and_row_count_mismatches() {
        assert!(run("t,x\n0,1\n", "t,y\n0,1\n").header_mismatch.is_some());
        let r = run("t,x\n0,1\n1,2\n", "t,x\n0,1\n");
        assert_eq!(r.rows, (2, 1));
        assert!(!r.equal());
    }
}
