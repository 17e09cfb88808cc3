//! `omnidrive diff`'s arguments checked: the library's comparison options, and whether to
//! bless.

use omnidrive::tools::diff::{DiffOptions, TIME, TimeColumn, Tolerance};

use super::{Result, Stream, parse_delimiter};
use crate::cli::DiffArgs;
use crate::exit::Usage;

/// A checked `diff` invocation.
#[derive(Debug)]
pub struct DiffConfig {
    pub expected: Stream,
    pub actual: Stream,
    pub quiet: bool,
    /// The delimiter given, which every file of two folders is read with (else each file's
    /// own, from its name).
    pub explicit_delimiter: Option<u8>,
    /// The comparison; its delimiter follows the expected file's name unless given.
    pub options: DiffOptions,
    /// Write the actual files that differ over the expected ones.
    pub bless: bool,
}

impl DiffArgs {
    /// Checks the arguments; the delimiter follows the expected file's name unless given.
    pub fn config(&self) -> Result<DiffConfig> {
        let explicit = self.delimiter.as_deref().map(parse_delimiter).transpose()?;
        let expected = Stream::from_arg(Some(&self.expected));
        let actual = Stream::from_arg(Some(&self.actual));
        if expected == Stream::Std && actual == Stream::Std {
            return Err(Usage::new(
                "diff: only one of the two files can be standard input (`-`)",
            ));
        }
        if self.bless && (expected == Stream::Std || actual == Stream::Std) {
            return Err(Usage::new(
                "--bless writes the actual file over the expected one: give both as files, not `-`",
            ));
        }
        let named = if expected == Stream::Std {
            &actual
        } else {
            &expected
        };
        let tolerance = Tolerance {
            rtol: self.rtol.0,
            atol: self.atol.0,
        };
        let columns = self.columns.clone();
        if self.no_time && columns.iter().flatten().any(|c| c == TIME) {
            return Err(Usage::new(format!(
                "--no-time skips the time column '{TIME}', which --columns lists: give one"
            )));
        }
        let mut options = DiffOptions::new(named.delimiter(explicit, b','));
        options.column_tolerances = column_tolerances(&self.tol, tolerance)?;
        options.tolerance = tolerance;
        options.columns = columns;
        options.time = if self.no_time {
            TimeColumn::Skipped
        } else {
            TimeColumn::Compared
        };
        Ok(DiffConfig {
            expected,
            actual,
            quiet: self.quiet,
            explicit_delimiter: explicit,
            options,
            bless: self.bless,
        })
    }
}

/// Parses every `--tol COLUMN=RTOL[:ATOL]`, ATOL defaulting to `default`'s; a column given
/// twice is refused (which one was meant?).
fn column_tolerances(texts: &[String], default: Tolerance) -> Result<Vec<(String, Tolerance)>> {
    let mut out: Vec<(String, Tolerance)> = Vec::new();
    for text in texts {
        let (column, tolerance) = column_tolerance(text, default)?;
        if out.iter().any(|(c, _)| *c == column) {
            return Err(Usage::new(format!(
                "--tol {text}: column '{column}' already has a tolerance"
            )));
        }
        out.push((column, tolerance));
    }
    Ok(out)
}

/// One `--tol COLUMN=RTOL[:ATOL]`.
fn column_tolerance(text: &str, default: Tolerance) -> Result<(String, Tolerance)> {
    let bad = |why: &str| Usage::new(format!("--tol {text}: {why}"));
    let (column, values) = text
        .split_once('=')
        .ok_or_else(|| bad("expected COLUMN=RTOL or COLUMN=RTOL:ATOL"))?;
    let column = column.trim();
    if column.is_empty() {
        return Err(bad("the column name is empty"));
    }
    let (rtol, atol) = match values.split_once(':') {
        Some((r, a)) => (r, Some(a)),
        None => (values, None),
    };
    let number = |what: &str, v: &str| -> Result<f64> {
        match v.trim().parse::<f64>() {
            Ok(x) if x >= 0.0 => Ok(x),
            _ => Err(bad(&format!(
                "{what} \"{v}\" is not a number of at least 0"
            ))),
        }
    };
    let tolerance = Tolerance {
        rtol: number("RTOL", rtol)?,
        atol: atol.map_or(Ok(default.atol), |a| number("ATOL", a))?,
    };
    Ok((column.to_string(), tolerance))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_tolerances_read_with_and_without_atol() {
        let d = Tolerance::DEFAULT;
        let texts = ["phi=1e-6:1e-9".to_string(), " x = 0.5".to_string()];
        let got = column_tolerances(&texts, d).unwrap();
        assert_eq!(got[0].0, "phi");
        assert_eq!(
            got[0].1,
            Tolerance {
                rtol: 1e-6,
                atol: 1e-9
            }
        );
        assert_eq!(
            got[1],
            (
                "x".to_string(),
                Tolerance {
                    rtol: 0.5,
                    atol: d.atol
                }
            )
        );
        for (bad, says) in [
            ("phi", "expected COLUMN=RTOL"),
            ("=1", "the column name is empty"),
            ("phi=-1", "RTOL \"-1\" is not a number of at least 0"),
            ("phi=1:nan", "ATOL \"nan\" is not a number"),
            ("phi=x", "RTOL \"x\""),
        ] {
            let e = column_tolerances(&[bad.to_string()], d).unwrap_err();
            assert!(e.to_string().contains(says), "{bad}: {e}");
        }
        let twice = ["x=1".to_string(), "x=2".to_string()];
        let e = column_tolerances(&twice, d).unwrap_err();
        assert!(e.to_string().contains("already has a tolerance"), "{e}");
    }
}
