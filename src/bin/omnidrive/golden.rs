//! `omnidrive diff`: two files, or two folders of golden files paired by relative path, and
//! `--bless`, which writes the actual files over the expected ones that differ.

use std::fmt;
use std::io;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use omnidrive::tools::diff::folder::{self, Kind, Sides};
use omnidrive::tools::diff::{self, DiffReport, UnknownNames};

use crate::config::{DiffConfig, Stream};
use crate::exit::{self, BadInput, Exit, Usage};
use crate::files::{open, reader, with_output};
use crate::report::{DiffText, number};

/// Runs `omnidrive diff` on two files or on two folders.
pub fn diff(config: &DiffConfig) -> Result<Exit> {
    match (folder(&config.expected), folder(&config.actual)) {
        (Some(e), Some(a)) => folders(config, e, a),
        (None, None) => files(config),
        (Some(dir), None) | (None, Some(dir)) => {
            let other = if Some(dir) == config.expected.path() {
                &config.actual
            } else {
                &config.expected
            };
            Err(BadInput(format!(
                "{}: is a folder, and {} is not: give two files or two folders",
                dir.display(),
                other.name()
            ))
            .into())
        }
    }
}

/// The folder `stream` names, if it names one.
fn folder(stream: &Stream) -> Option<&Path> {
    stream.path().filter(|p| p.is_dir())
}

/// Two files: the report of differing cells.
fn files(config: &DiffConfig) -> Result<Exit> {
    let report = diff::compare(
        reader(&config.expected)?,
        reader(&config.actual)?,
        &config.options,
    )
    .with_context(|| format!("{} vs {}", config.expected.name(), config.actual.name()))?;
    let mut verdict = if report.equal() {
        Exit::Ok
    } else {
        Exit::DIFFERENT
    };
    if let (Some(e), Some(a), false, true) = (
        config.expected.path(),
        config.actual.path(),
        report.equal(),
        config.bless,
    ) {
        bless(a, e)?;
        verdict = Exit::Ok;
    }
    if config.quiet {
        return Ok(verdict);
    }
    exit::print_verdict(verdict, |out| write!(out, "{}", DiffText(&report)))
}

/// What one relative path of the two folders gave.
enum Outcome {
    /// Two tables compared cell by cell.
    Table(DiffReport),
    /// Two other files compared byte for byte: whether they are the same.
    Bytes(bool),
    /// A file one folder lacks.
    Only(Sides),
}

impl Outcome {
    fn equal(&self) -> bool {
        match self {
            Outcome::Table(r) => r.equal(),
            Outcome::Bytes(same) => *same,
            Outcome::Only(_) => false,
        }
    }
}

/// Two folders: one line per file and a total.
fn folders(config: &DiffConfig, expected: &Path, actual: &Path) -> Result<Exit> {
    let entries = folder::pair(expected, actual).map_err(|e| BadInput(e.to_string()))?;
    let mut outcomes = Vec::with_capacity(entries.len());
    // The names of --columns and --tol that no table so far lacked: none, before any table.
    let mut absent: Option<Vec<String>> = None;
    for entry in entries {
        let (e, a) = (expected.join(&entry.path), actual.join(&entry.path));
        let outcome = match (entry.sides, Kind::of(&entry.path)) {
            (Sides::Both, Kind::Table(delimiter)) => {
                let mut options = config.options.clone();
                options.delimiter = config.explicit_delimiter.unwrap_or(delimiter);
                options.unknown_names = UnknownNames::List;
                let report = diff::compare(open(&e)?, open(&a)?, &options)
                    .with_context(|| format!("{} vs {}", e.display(), a.display()))?;
                absent = Some(match absent {
                    None => report.absent.clone(),
                    Some(names) => names
                        .into_iter()
                        .filter(|n| report.absent.contains(n))
                        .collect(),
                });
                Outcome::Table(report)
            }
            (Sides::Both, _) => Outcome::Bytes(
                folder::same_bytes(open(&e)?, open(&a)?)
                    .with_context(|| format!("{} vs {}", e.display(), a.display()))?,
            ),
            (sides, _) => Outcome::Only(sides),
        };
        outcomes.push((entry.path, outcome));
    }
    refuse_absent(config, absent)?;
    let differ = outcomes.iter().filter(|(_, o)| !o.equal()).count();
    let mut verdict = if differ == 0 {
        Exit::Ok
    } else {
        Exit::DIFFERENT
    };
    if config.bless && differ > 0 {
        let left = bless_folder(expected, actual, &outcomes)?;
        verdict = if left == 0 { Exit::Ok } else { Exit::DIFFERENT };
    }
    if config.quiet {
        return Ok(verdict);
    }
    exit::print_verdict(verdict, |out| {
        write!(out, "{}", FolderText(&outcomes))?;
        writeln!(out, "{differ} of {} files differ", outcomes.len())
    })
}

/// Refuses a name of --columns or --tol that no table of either folder has (`absent` is
/// `None` when there was no table at all: then every name is absent).
fn refuse_absent(config: &DiffConfig, absent: Option<Vec<String>>) -> Result<()> {
    let options = &config.options;
    let listed = options.columns.iter().flatten();
    let tolerances = options.column_tolerances.iter().map(|(c, _)| c);
    let names: Vec<(&str, &String)> = listed
        .map(|c| ("--columns", c))
        .chain(tolerances.map(|c| ("--tol", c)))
        .collect();
    for (flag, name) in names {
        if absent.as_ref().is_none_or(|a| a.contains(name)) {
            return Err(Usage::new(format!(
                "{flag} names '{name}', a column no table of either folder has"
            ))
            .into());
        }
    }
    Ok(())
}

/// Writes every actual file that differs over its expected file, and copies in those the
/// expected folder lacks; the differences left (files the actual folder lacks).
fn bless_folder(expected: &Path, actual: &Path, outcomes: &[(PathBuf, Outcome)]) -> Result<usize> {
    let mut left = 0;
    for (path, outcome) in outcomes.iter().filter(|(_, o)| !o.equal()) {
        if matches!(outcome, Outcome::Only(Sides::ExpectedOnly)) {
            left += 1;
            continue;
        }
        let dest = expected.join(path);
        if let Some(dir) = dest.parent() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("{}: cannot create the folder", dir.display()))?;
        }
        bless(&actual.join(path), &dest)?;
    }
    Ok(left)
}

/// Writes `actual` over `expected` through a temporary file renamed into place, and names it
/// on standard error.
fn bless(actual: &Path, expected: &Path) -> Result<()> {
    let mut from = open(actual)?;
    with_output(&Stream::File(expected.to_path_buf()), |out| {
        io::copy(&mut from, out)
            .with_context(|| format!("{} to {}", actual.display(), expected.display()))?;
        Ok(())
    })?;
    crate::exit::say(format_args!(
        "blessed {} (from {})",
        expected.display(),
        actual.display()
    ));
    Ok(())
}

/// The lines of a folder diff, one per file.
struct FolderText<'a>(&'a [(PathBuf, Outcome)]);

impl fmt::Display for FolderText<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (path, outcome) in self.0 {
            write!(f, "{}: ", path.display())?;
            match outcome {
                Outcome::Table(r) => table_line(f, r)?,
                Outcome::Bytes(true) => writeln!(f, "equal (bytes)")?,
                Outcome::Bytes(false) => writeln!(f, "bytes differ")?,
                Outcome::Only(Sides::ExpectedOnly) => writeln!(f, "only in the expected folder")?,
                Outcome::Only(_) => writeln!(f, "only in the actual folder")?,
            }
        }
        Ok(())
    }
}

/// A table's line: equal, or how it differs and where first.
fn table_line(f: &mut fmt::Formatter<'_>, r: &DiffReport) -> fmt::Result {
    if let Some(h) = &r.header_mismatch {
        return writeln!(f, "{h}");
    }
    if r.equal() {
        return writeln!(f, "equal ({} cells)", r.cells);
    }
    let mut parts = Vec::new();
    if let Some(d) = r.first.first() {
        let error = d
            .error
            .map_or("text".into(), |e| format!("|a - e| = {}", number(e)));
        parts.push(format!(
            "{} of {} cells differ, the first at line {}, column '{}' ({error})",
            r.differing, r.cells, d.line, d.column
        ));
    }
    if r.rows.0 != r.rows.1 {
        parts.push(format!(
            "row count differs: expected {} rows, actual {}",
            r.rows.0, r.rows.1
        ));
    }
    writeln!(f, "{}", parts.join("; "))
}
