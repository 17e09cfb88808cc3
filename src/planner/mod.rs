//! The planners' files: Choreo trajectories (`.traj`, [`choreo`]) and PathPlanner paths
//! (`.path`, [`pathplanner`]), read into the crate's own states and poses, and a Choreo
//! trajectory written from a retimed path.
//!
//! Both are JSON. A file is read whole, up to [`MAX_BYTES`]; a problem is reported by where in
//! the JSON it is ([`JsonAt`]: `trajectory.samples[12].vx`, with the line and column when the
//! parser knows them).

pub mod choreo;
pub mod pathplanner;
mod planned;
mod retimed;

pub use planned::{Planned, Timed, read};
pub use retimed::{Marks, choreo_of};

use std::io::Read;
use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{Error, JsonAt, PlannerFile, PlannerProblem, Result};

/// The largest planner's file read, bytes (256 MiB).
pub const MAX_BYTES: u64 = 256 * 1024 * 1024;

/// The form a trajectory file comes in.
#[non_exhaustive]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// CSV (SPEC 4.2).
    #[default]
    Csv,
    /// A Choreo trajectory, `.traj`.
    Choreo,
    /// A PathPlanner path, `.path`.
    PathPlanner,
    /// A WPILib data log, `.wpilog` ([`crate::log::wpilog`]).
    Wpilog,
    /// A ROS 2 bag: an `.mcap` file or a rosbag2 folder ([`crate::log::bag`]).
    Bag,
}

impl Format {
    /// The format a file's name says: `.traj` is Choreo's, `.path` PathPlanner's, `.wpilog`
    /// a data log, `.mcap` a bag, anything else (and no name) CSV. (A rosbag2 folder is told
    /// by its `metadata.yaml`, not by its name: [`Format::of_path`].)
    pub fn of_name(path: &Path) -> Format {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("traj") => Format::Choreo,
            Some(e) if e.eq_ignore_ascii_case("path") => Format::PathPlanner,
            Some(e) if e.eq_ignore_ascii_case("wpilog") => Format::Wpilog,
            Some(e) if e.eq_ignore_ascii_case("mcap") => Format::Bag,
            _ => Format::Csv,
        }
    }

    /// [`Format::of_name`]; a folder holding a `metadata.yaml` is a rosbag2 bag, and a file
    /// whose name says nothing else is a log when it starts as one (`WPILOG`, MCAP's magic):
    /// a renamed log is not read as CSV.
    pub fn of_path(path: &Path) -> Format {
        if path.is_dir() && path.join("metadata.yaml").is_file() {
            return Format::Bag;
        }
        let by_name = Format::of_name(path);
        if by_name != Format::Csv || !path.is_file() {
            return by_name;
        }
        let mut head = [0u8; 8];
        let read = std::fs::File::open(path).and_then(|mut f| {
            use std::io::Read;
            f.read(&mut head)
        });
        match read {
            Ok(n) if head[..n].starts_with(b"WPILOG") => Format::Wpilog,
            Ok(8) if head == *b"\x89MCAP0\r\n" => Format::Bag,
            _ => Format::Csv,
        }
    }

    /// True for a robot's log (a data log or a bag), read into a table of signals.
    pub fn is_log(self) -> bool {
        matches!(self, Format::Wpilog | Format::Bag)
    }

    /// The planner whose file this is (`None` for CSV and logs).
    pub fn planner(self) -> Option<PlannerFile> {
        match self {
            Format::Csv | Format::Wpilog | Format::Bag => None,
            Format::Choreo => Some(PlannerFile::Choreo),
            Format::PathPlanner => Some(PlannerFile::PathPlanner),
        }
    }
}

/// How a planner's file is read.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReadOptions {
    /// Only this split (0-based) of a Choreo trajectory: the samples between two of its
    /// split points.
    pub split: Option<usize>,
    /// Differentiate a Choreo trajectory's poses instead of taking its velocities and
    /// accelerations as given.
    pub differentiate: bool,
}

/// Reads all of `input`, refusing more than [`MAX_BYTES`] without holding more than that.
pub fn read_limited<R: Read>(input: R, file: PlannerFile) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    input.take(MAX_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(too_large(file, bytes.len() as u64));
    }
    Ok(bytes)
}

/// The error for a file of `bytes` bytes, over [`MAX_BYTES`].
pub fn too_large(file: PlannerFile, bytes: u64) -> Error {
    Error::planner(
        file,
        JsonAt::default(),
        PlannerProblem::TooLarge {
            bytes,
            limit: MAX_BYTES,
        },
    )
}

/// Parses `bytes` as JSON into `T`; a syntax error names its line and column, a missing or
/// mistyped field its path in the document as well.
pub(crate) fn parse<T: DeserializeOwned>(bytes: &[u8], file: PlannerFile) -> Result<T> {
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        // serde_path_to_error ends the path with `?` where the parser failed before knowing
        // the key; the line and column say where, so the known part is kept alone.
        let path = e.path().to_string();
        let path = path.strip_suffix('?').unwrap_or(&path);
        let path = path.strip_suffix('.').unwrap_or(path).to_string();
        json_error(file, path, e.into_inner())
    })?;
    de.end().map_err(|e| json_error(file, String::new(), e))?;
    Ok(value)
}

/// serde_json's error `e` at the value `path`, as the crate's.
fn json_error(file: PlannerFile, path: String, e: serde_json::Error) -> Error {
    let at = JsonAt {
        path,
        line: (e.line() > 0).then_some(e.line()),
        column: (e.column() > 0).then_some(e.column()),
    };
    let message = without_location(&e.to_string());
    let problem = if e.is_syntax() || e.is_eof() {
        PlannerProblem::Syntax(message)
    } else {
        PlannerProblem::Shape(message)
    };
    Error::planner(file, at, problem)
}

/// serde_json's message without the " at line L column C" it ends with.
fn without_location(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(i) => message[..i].to_string(),
        None => message.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Doc {
        trajectory: Inner,
    }

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Inner {
        samples: Vec<Sample>,
    }

    #[derive(Debug, serde::Deserialize)]
    #[allow(dead_code)]
    struct Sample {
        vx: f64,
    }

    fn message(text: &str) -> String {
        parse::<Doc>(text.as_bytes(), PlannerFile::Choreo)
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn a_mistyped_field_is_named_by_its_json_path_and_line() {
        let text = "{\"trajectory\": {\"samples\": [{\"vx\": 1},\n {\"vx\": \"fast\"}]}}";
        assert_eq!(
            message(text),
            "Choreo trajectory: trajectory.samples[1].vx (line 2, column 14): invalid type: \
             string \"fast\", expected f64"
        );
    }

    #[test]
    fn a_missing_field_and_bad_syntax_are_located() {
        assert_eq!(
            message("{\"trajectory\": {\"samples\": [{}]}}"),
            "Choreo trajectory: trajectory.samples[0] (line 1, column 30): missing field `vx`"
        );
        assert_eq!(
            message("{\"trajectory\": \n {\"samples\": [,]}}"),
            "Choreo trajectory: trajectory.samples[0] (line 2, column 15): not valid JSON: \
             expected value"
        );
        assert_eq!(
            message("{\"trajectory\": {\"samples\": []}} x"),
            "Choreo trajectory: line 1, column 33: not valid JSON: trailing characters"
        );
    }

    #[test]
    fn more_than_the_limit_is_refused() {
        let big = std::io::repeat(b' ').take(MAX_BYTES + 10);
        let e = read_limited(big, PlannerFile::PathPlanner).unwrap_err();
        assert!(matches!(
            e,
            Error::Planner {
                problem: PlannerProblem::TooLarge { .. },
                ..
            }
        ));
        assert_eq!(
            read_limited(&b"{}"[..], PlannerFile::Choreo).unwrap(),
            b"{}"
        );
    }
}
