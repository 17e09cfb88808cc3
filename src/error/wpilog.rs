//! Why a WPILib data log cannot be read: where (the byte offset of the record, and the entry
//! when known) and what ([`WpilogProblem`]).

use std::fmt;

/// A data log that cannot be read or used.
#[derive(Debug, Clone, PartialEq)]
pub struct WpilogError {
    /// Byte offset of the record (or header) at fault.
    pub offset: u64,
    /// The entry it belongs to, when known.
    pub entry: Option<String>,
    /// What is wrong.
    pub problem: WpilogProblem,
}

impl WpilogError {
    /// `problem` at byte `offset`.
    pub fn at(offset: u64, problem: WpilogProblem) -> WpilogError {
        WpilogError {
            offset,
            entry: None,
            problem,
        }
    }

    /// The same error, naming the entry it belongs to.
    pub fn in_entry(mut self, entry: impl Into<String>) -> WpilogError {
        self.entry = Some(entry.into());
        self
    }
}

/// How many names a message lists before it says how many more there are.
const LISTED: usize = 20;

/// `names`, comma-separated, at most [`LISTED`] of them and then how many more.
fn list(f: &mut fmt::Formatter<'_>, names: &[String]) -> fmt::Result {
    if names.is_empty() {
        return f.write_str("none");
    }
    for (k, name) in names.iter().take(LISTED).enumerate() {
        if k > 0 {
            f.write_str(", ")?;
        }
        write!(f, "'{name}'")?;
    }
    if names.len() > LISTED {
        write!(f, " … ({} more)", names.len() - LISTED)?;
    }
    Ok(())
}

/// What is wrong with a data log.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum WpilogProblem {
    /// The file does not start with `WPILOG`.
    BadMagic,
    /// A format version other than 1.0.
    UnsupportedVersion {
        /// The version the header gives (major in the high byte).
        version: u16,
    },
    /// The file ends inside the header or a record: the records before it are whole.
    Truncated {
        /// Bytes the header or record needs.
        needed: u64,
        /// Bytes the file has left from its start.
        available: u64,
    },
    /// A control record (Start, Finish, Set Metadata) that is malformed.
    BadControl {
        /// What is wrong with it.
        why: String,
    },
    /// A data record for an entry id that no Start record has started (or that was finished).
    NotStarted {
        /// The entry id.
        id: u32,
    },
    /// A record whose payload has the wrong size for its entry's type.
    PayloadSize {
        /// The entry's type.
        kind: String,
        /// The payload's size, bytes.
        size: usize,
        /// The size the type needs (a multiple of it for arrays).
        expected: usize,
    },
    /// An array record too short for the element wanted.
    NoElement {
        /// The element wanted.
        index: usize,
        /// The elements the record has.
        len: usize,
    },
    /// A `struct:` type whose schema the file does not carry.
    UnknownStruct {
        /// The struct's name.
        name: String,
        /// The struct types whose schema the file has.
        known: Vec<String>,
    },
    /// A struct schema that cannot be read.
    BadSchema {
        /// The struct's name.
        name: String,
        /// What is wrong with its text.
        why: String,
    },
    /// No entry of the file is the signal or a prefix of it.
    EntryAbsent {
        /// The signal as mapped.
        signal: String,
        /// The entries the file has.
        present: Vec<String>,
    },
    /// A field path that the entry's struct does not have.
    FieldAbsent {
        /// The field path as written.
        field: String,
        /// The struct's name.
        name: String,
        /// The numeric fields it has (paths).
        fields: Vec<String>,
    },
    /// A struct entry mapped without a field, to a column whose name picks none of its fields.
    FieldNeeded {
        /// Our column.
        ours: String,
        /// The struct's name.
        name: String,
        /// The numeric fields it has (paths).
        fields: Vec<String>,
    },
    /// A field path after an entry whose type has no fields (`double`, `int64`).
    NoFields {
        /// The entry's type.
        kind: String,
        /// The field path asked for.
        field: String,
    },
    /// An array entry (`double[]`, `struct:Pose2d[]`) mapped without an element `[i]`.
    ElementNeeded {
        /// The entry's type.
        kind: String,
    },
    /// A timestamp too large to be a time in nanoseconds (over 292 years).
    TimeTooLarge {
        /// The timestamp, µs.
        micros: u64,
    },
    /// An entry (or field) whose type holds no number: `string`, `raw`, `char`.
    WrongType {
        /// The type.
        kind: String,
        /// What was asked of it.
        asked: String,
    },
    /// Anything not yet sorted into its own variant (free text).
    Unsupported(String),
}

impl fmt::Display for WpilogProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WpilogProblem::BadMagic => f.write_str("not a data log (no 'WPILOG' at its start)"),
            WpilogProblem::UnsupportedVersion { version } => write!(
                f,
                "format version {}.{} (only 1.0 is read)",
                version >> 8,
                version & 0xff
            ),
            WpilogProblem::Truncated { needed, available } => write!(
                f,
                "the file ends inside a record ({needed} bytes needed, {available} left): \
                 the records before it are whole"
            ),
            WpilogProblem::BadControl { why } => write!(f, "bad control record: {why}"),
            WpilogProblem::NotStarted { id } => {
                write!(
                    f,
                    "a record for entry id {id}, which no Start record started"
                )
            }
            WpilogProblem::PayloadSize {
                kind,
                size,
                expected,
            } => write!(
                f,
                "a payload of {size} bytes for type '{kind}', which needs {expected}"
            ),
            WpilogProblem::NoElement { index, len } => write!(
                f,
                "element [{index}] wanted, the record's array has {len} elements"
            ),
            WpilogProblem::UnknownStruct { .. }
            | WpilogProblem::BadSchema { .. }
            | WpilogProblem::EntryAbsent { .. }
            | WpilogProblem::FieldAbsent { .. }
            | WpilogProblem::FieldNeeded { .. }
            | WpilogProblem::NoFields { .. }
            | WpilogProblem::ElementNeeded { .. } => self.fmt_mapping(f),
            WpilogProblem::TimeTooLarge { micros } => {
                write!(f, "timestamp {micros} µs is too large for a time in ns")
            }
            WpilogProblem::WrongType { kind, asked } => {
                write!(f, "type '{kind}' holds no number ({asked})")
            }
            WpilogProblem::Unsupported(text) => f.write_str(text),
        }
    }
}

impl WpilogProblem {
    /// The problems of a `--map` against the log's entries, types and schemas, with what the
    /// file does have.
    fn fmt_mapping(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WpilogProblem::UnknownStruct { name, known } => {
                write!(f, "no schema for struct '{name}' in the file; it has: ")?;
                list(f, known)
            }
            WpilogProblem::BadSchema { name, why } => {
                write!(f, "the schema of struct '{name}': {why}")
            }
            WpilogProblem::EntryAbsent { signal, present } => {
                write!(f, "no entry '{signal}' in the log; it has: ")?;
                list(f, present)
            }
            WpilogProblem::FieldAbsent {
                field,
                name,
                fields,
            } => {
                write!(f, "struct '{name}' has no field '{field}'; it has: ")?;
                list(f, fields)
            }
            WpilogProblem::FieldNeeded { ours, name, fields } if name == "ChassisSpeeds" => {
                write!(
                    f,
                    "a ChassisSpeeds is robot-relative: map it to vx_body, vy_body and omega, \
                     not to '{ours}'; it has: "
                )?;
                list(f, fields)
            }
            WpilogProblem::FieldNeeded { ours, name, fields } => {
                write!(
                    f,
                    "which field of struct '{name}' is '{ours}'? Map it as ENTRY.FIELD; it has: "
                )?;
                list(f, fields)
            }
            WpilogProblem::NoFields { kind, field } => {
                write!(f, "type '{kind}' has no fields (asked for '{field}')")
            }
            WpilogProblem::ElementNeeded { kind } => write!(
                f,
                "an entry of type '{kind}' needs an element: map it as NAME[i]"
            ),
            // Only the variants above are sent here.
            other => write!(f, "{other:?}"),
        }
    }
}

impl fmt::Display for WpilogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "WPILib data log: byte {}", self.offset)?;
        if let Some(entry) = &self.entry {
            write!(f, ", entry '{entry}'")?;
        }
        write!(f, ": {}", self.problem)
    }
}

impl std::error::Error for WpilogError {}
