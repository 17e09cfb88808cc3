//! `omnidrive diff`: two CSV files compared cell by cell as numbers, for golden-file tests.
//!
//! A golden file written by one build and read back by another must match to a tolerance,
//! not byte for byte: |a − e| ≤ atol + rtol·|e| in every numeric cell; cells that are not
//! numbers in both files are compared as text.

use std::io::Read;

use crate::io::Record;

use crate::error::Result;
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

/// A compared column: its name and its index in the expected and in the actual file.
type Pair = (String, usize, usize);

/// Compares `expected` with `actual`, on all columns or on `columns` only.
pub fn compare<A: Read, B: Read>(
    expected: A,
    actual: B,
    tolerance: Tolerance,
    columns: Option<&[String]>,
    delimiter: u8,
) -> Result<DiffReport> {
    let mut re = CsvIn::new(expected, delimiter).map_err(|e| in_file("expected", e))?;
    let mut ra = CsvIn::new(actual, delimiter).map_err(|e| in_file("actual", e))?;
    let mut report = DiffReport::default();
    let pairs = match pairs(re.names(), ra.names(), columns)? {
        Ok(pairs) => pairs,
        Err(mismatch) => {
            report.header_mismatch = Some(mismatch);
            return Ok(report);
        }
    };
    report.worst = pairs
        .iter()
        .map(|(c, _, _)| ColumnWorst {
            column: c.clone(),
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
        report.row(&pairs, line, (&a, &b), tolerance);
    }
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
/// `columns`; the inner `Err` says how the headers do not match. A chosen column neither
/// file has is an error of the option.
fn pairs(
    he: &[String],
    ha: &[String],
    columns: Option<&[String]>,
) -> Result<std::result::Result<Vec<Pair>, String>> {
    let Some(cols) = columns else {
        if he != ha {
            return Ok(Err(format!(
                "headers differ: expected [{}], actual [{}]",
                he.join(","),
                ha.join(",")
            )));
        }
        return Ok(Ok(he
            .iter()
            .enumerate()
            .map(|(i, c)| (c.clone(), i, i))
            .collect()));
    };
    let mut pairs = Vec::new();
    for c in cols {
        match (
            he.iter().position(|h| h == c),
            ha.iter().position(|h| h == c),
        ) {
            (Some(i), Some(j)) => pairs.push((c.clone(), i, j)),
            (None, None) => {
                return Err(crate::Error::option(
                    crate::error::Field::DiffColumns,
                    crate::error::OptionProblem::NoSuchColumn { column: c.clone() },
                ));
            }
            (e, _) => {
                return Ok(Err(format!(
                    "column '{c}' is missing from the {} file",
                    if e.is_none() { "expected" } else { "actual" }
                )));
            }
        }
    }
    Ok(Ok(pairs))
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
    fn row(&mut self, pairs: &[Pair], line: u64, (a, b): (&Record, &Record), tolerance: Tolerance) {
        for (k, (name, i, j)) in pairs.iter().enumerate() {
            let (te, ta) = (a[*i].trim_ascii(), b[*j].trim_ascii());
            self.cells += 1;
            let (same, error) = tolerance.judge(te, ta);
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
                        column: name.clone(),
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
        compare(a.as_bytes(), b.as_bytes(), Tolerance::default(), None, b',').unwrap()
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
        let cols = ["nope".to_string()];
        let e = compare(
            &b"t,x\n0,1\n"[..],
            &b"t,x\n0,1\n"[..],
            Tolerance::default(),
            Some(&cols),
            b',',
        )
        .unwrap_err();
        assert!(
            e.to_string().starts_with("diff::columns names 'nope'"),
            "{e}"
        );
        let cols = ["x".to_string()];
        let r = compare(
            &b"t,x\n0,1\n"[..],
            &b"t,y\n0,1\n"[..],
            Tolerance::default(),
            Some(&cols),
            b',',
        )
        .unwrap();
        assert!(r.header_mismatch.is_some());
    }

    #[test]
    fn header_and_row_count_mismatches() {
        assert!(run("t,x\n0,1\n", "t,y\n0,1\n").header_mismatch.is_some());
        let r = run("t,x\n0,1\n1,2\n", "t,x\n0,1\n");
        assert_eq!(r.rows, (2, 1));
        assert!(!r.equal());
    }
}
