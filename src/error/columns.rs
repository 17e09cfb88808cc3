//! What is wrong with a file's columns: one entry of a column map ([`MapProblem`]), and the
//! hints a header error gives ([`HeaderHint`], [`MapSuggestion`]), in the library's terms.

use std::fmt;

use super::field::Field;

/// What is wrong with one entry of a column map.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MapProblem {
    /// Not of the form `NAME=COLUMN`.
    NotAPair,
    /// The file's column name is empty.
    EmptyColumn,
    /// NAME is not a column omnidrive reads.
    NotOurs {
        /// The name.
        name: String,
    },
    /// NAME is mapped twice.
    MappedTwice {
        /// The name.
        name: String,
    },
    /// The file's column is already mapped to another name.
    ColumnTaken {
        /// The file's column.
        column: String,
        /// The name it is mapped to.
        by: String,
    },
    /// The command never reads NAME.
    NotRead {
        /// The name.
        name: String,
        /// What the command reads (our names).
        reads: String,
    },
    /// The command does not read NAME from this file (the form it found reads others).
    NotReadHere {
        /// The name.
        name: String,
        /// What it reads from this file (our names).
        reads: String,
    },
    /// The file has no such column.
    NoColumn {
        /// The file's column asked for.
        column: String,
        /// The columns the file has.
        header: Vec<String>,
    },
    /// NAME names a wheel the robot does not have.
    NoWheel {
        /// The wheel named.
        wheel: String,
        /// The robot's wheels.
        wheels: Vec<String>,
    },
}

impl fmt::Display for MapProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MapProblem::NotAPair => write!(f, "expected NAME=COLUMN"),
            MapProblem::EmptyColumn => write!(f, "the file's column name is empty"),
            MapProblem::NotOurs { name } => {
                use crate::io::schema::{MAPPABLE as names, WHEEL_PREFIXES as prefixes};
                write!(
                    f,
                    "'{name}' is not a column omnidrive reads (one of {}, or {}<wheel>)",
                    names.join(", "),
                    prefixes.join("<wheel>, ")
                )
            }
            MapProblem::MappedTwice { name } => write!(f, "'{name}' is mapped twice"),
            MapProblem::ColumnTaken { column, by } => {
                write!(f, "column '{column}' is already mapped to '{by}'")
            }
            MapProblem::NotRead { name, reads } => {
                write!(f, "this command does not read '{name}' (it reads {reads})")
            }
            MapProblem::NotReadHere { name, reads } => write!(
                f,
                "this command does not read '{name}' here (it reads {reads})"
            ),
            MapProblem::NoColumn { column, header } => write!(
                f,
                "the file has no column '{column}' (its columns: {})",
                header.join(", ")
            ),
            MapProblem::NoWheel { wheel, wheels } => write!(
                f,
                "the robot has no wheel '{wheel}' (its wheels: {})",
                wheels.join(", ")
            ),
        }
    }
}

/// A hint at an option that would read a header the command could not: typed, so that the
/// binary names its flags and the library its fields.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum HeaderHint {
    /// The header is one column holding this delimiter: set [`Field::Delimiter`] to it.
    Delimiter(u8),
    /// Columns that look like the missing ones.
    Map(MapSuggestion),
}

/// The column map (and time unit and heading unit) that would read a file's likely columns.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MapSuggestion {
    /// (our name, the file's column) for [`Field::Map`].
    pub pairs: Vec<(String, String)>,
    /// The time unit the time column's name says, for [`Field::TimeUnit`], as
    /// `TimeUnit::parse` reads it (`ms`): a name, so that errors do not depend on the readers.
    pub time_unit: Option<&'static str>,
    /// A column's name says degrees: [`Field::HeadingUnit`] should be `HeadingUnit::Degrees`.
    pub degrees: bool,
    /// Names still missing that no column looks like.
    pub unfound: Vec<String>,
}

impl HeaderHint {
    /// The name a delimiter has in messages: `tab`, or the character itself.
    pub fn delimiter_name(d: u8) -> String {
        match d {
            b'\t' => "tab".into(),
            d => (d as char).to_string(),
        }
    }
}

impl fmt::Display for HeaderHint {
    /// The hint in the library's terms (the binary renders its own, with flags).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HeaderHint::Delimiter(d) => write!(
                f,
                "the header is one column holding '{}': set {} to {}",
                (*d as char).escape_default(),
                Field::Delimiter,
                HeaderHint::delimiter_name(*d)
            ),
            HeaderHint::Map(s) => {
                let map: Vec<String> = s.pairs.iter().map(|(o, t)| format!("{o}={t}")).collect();
                write!(f, "{}: set {} {}", s.files(), Field::Map, map.join(","))?;
                if let Some(u) = s.time_unit {
                    write!(f, ", {} {u}", Field::TimeUnit)?;
                }
                if s.degrees {
                    write!(f, ", {} Degrees", Field::HeadingUnit)?;
                }
                write!(f, "{}", s.unfound_text())
            }
        }
    }
}

impl MapSuggestion {
    /// "the file has 'time_ms', 'X'".
    pub fn files(&self) -> String {
        let files: Vec<String> = self.pairs.iter().map(|(_, t)| format!("'{t}'")).collect();
        format!("the file has {}", files.join(", "))
    }

    /// ", and map 't' too (no column looks like it)", or nothing.
    pub fn unfound_text(&self) -> String {
        if self.unfound.is_empty() {
            return String::new();
        }
        let names: Vec<String> = self.unfound.iter().map(|n| format!("'{n}'")).collect();
        format!(
            ", and map {} too (no column looks like {})",
            names.join(", "),
            if self.unfound.len() == 1 {
                "it"
            } else {
                "them"
            }
        )
    }
}
