//! Why a ROS 2 bag cannot be read or written: where (the file, the topic, the message) and
//! what ([`BagProblem`]).

use std::fmt;

/// A bag that cannot be read or used.
#[derive(Debug, Clone, PartialEq)]
pub struct BagError {
    /// The `.mcap` file at fault inside a rosbag2 folder, when the bag has several.
    pub file: Option<String>,
    /// The topic at fault, when known.
    pub topic: Option<String>,
    /// The message's index in its topic (0-based, in log-time order), when known.
    pub message: Option<u64>,
    /// What is wrong.
    pub problem: BagProblem,
}

impl BagError {
    /// `problem`, not yet located.
    pub fn new(problem: BagProblem) -> BagError {
        BagError {
            file: None,
            topic: None,
            message: None,
            problem,
        }
    }

    /// `problem` on `topic`.
    pub fn on(topic: &str, problem: BagProblem) -> BagError {
        BagError {
            topic: Some(topic.to_string()),
            ..BagError::new(problem)
        }
    }

    /// The same error, at message `k` of its topic.
    pub fn at_message(mut self, k: u64) -> BagError {
        self.message = Some(k);
        self
    }

    /// The same error, in `file` (of a rosbag2 folder).
    pub fn in_file(mut self, file: impl Into<String>) -> BagError {
        self.file = Some(file.into());
        self
    }
}

/// What is wrong with a bag.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum BagProblem {
    /// Anything not yet sorted into its own variant (free text).
    Unsupported(String),
    /// The file does not start with the MCAP magic bytes.
    NotMcap {
        /// The file's first bytes (up to 8).
        found: Vec<u8>,
    },
    /// The file ends before its end magic: a recording cut short. The last whole record (or
    /// chunk) before the cut is read as the end; this is reported, not refused.
    Truncated {
        /// Bytes read, up to the end of the last whole record.
        kept: u64,
        /// The file's length.
        length: u64,
    },
    /// A chunk is compressed with a codec this build does not read.
    Compression {
        /// The chunk's codec, as the file names it.
        codec: String,
    },
    /// A wanted topic's message type is not one that is decoded.
    UnknownType {
        /// The topic's message type.
        found: String,
        /// The message types the bag has.
        bag_types: Vec<String>,
    },
    /// A topic's type is read, but not for this use (a JointState as a trajectory).
    WrongType {
        /// The topic's message type.
        found: String,
        /// The types that would do.
        expected: Vec<&'static str>,
    },
    /// No topic of that name.
    TopicAbsent {
        /// The topics the bag has.
        present: Vec<String>,
    },
    /// A JointState has no joint of that name.
    JointAbsent {
        /// The joint asked for.
        joint: String,
        /// The message's joints.
        present: Vec<String>,
    },
    /// A field path that the message type does not have, or no field given where the type
    /// has no default for our column.
    FieldAbsent {
        /// Our column name.
        ours: String,
        /// The field path asked for (empty: none given).
        field: String,
        /// The message type.
        kind: String,
        /// The fields it has.
        fields: Vec<String>,
    },
    /// A channel has no schema, so its message type is unknown.
    NoSchema,
    /// A channel's schema is not a ROS 2 message definition, or its messages are not CDR.
    Encoding {
        /// What the channel says: `message encoding 'json'`, `schema encoding 'protobuf'`.
        found: String,
    },
    /// A CDR message ends before its last field.
    TooShort {
        /// The message's length, bytes.
        length: u64,
    },
    /// A CDR message that cannot be decoded for another reason (its encapsulation header,
    /// a string that is not UTF-8).
    BadMessage(String),
    /// A header stamp that is not after the previous message's in the same topic.
    StampOrder {
        /// The previous message's stamp, ns.
        previous: i64,
        /// This message's stamp, ns.
        stamp: i64,
    },
    /// A message in a rosbag2 folder's metadata or the MCAP container that cannot be read
    /// (a bad CRC, a record that contradicts the summary): the reader's words.
    Container(String),
    /// A folder without `metadata.yaml`: not a rosbag2 folder.
    NoMetadata,
    /// A rosbag2 folder whose metadata cannot be read.
    Metadata(String),
    /// A rosbag2 folder whose storage is not MCAP.
    Storage {
        /// Its `storage_identifier`.
        found: String,
    },
    /// The file could not be read or written.
    Io(String),
}

impl fmt::Display for BagProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BagProblem::Unsupported(text) | BagProblem::Container(text) => f.write_str(text),
            BagProblem::NotMcap { found } => write!(
                f,
                "not an MCAP file: it starts with {} where MCAP files start with 89 4d 43 41 50 30 0d 0a (\\x89MCAP0\\r\\n)",
                hex(found)
            ),
            BagProblem::Truncated { kept, length } => write!(
                f,
                "the file is cut short: read up to byte {kept} of {length}, the end of its last whole record; anything after is lost"
            ),
            BagProblem::Compression { codec } => write!(
                f,
                "a chunk is compressed with '{codec}', which is not read (zstd, lz4 and uncompressed chunks are)"
            ),
            BagProblem::UnknownType { found, bag_types } => write!(
                f,
                "message type {found} is not read (the types read are {}); the bag has {}",
                crate::log::bag::READ_TYPES.join(", "),
                bag_types.join(", ")
            ),
            BagProblem::WrongType { found, expected } => {
                write!(f, "message type {found} is not one of {}", expected.join(", "))
            }
            BagProblem::TopicAbsent { present } => {
                write!(f, "no such topic; the bag has {}", list(present))
            }
            BagProblem::JointAbsent { joint, present } => write!(
                f,
                "no joint '{joint}' in the JointState; its joints are {}",
                list(present)
            ),
            BagProblem::FieldAbsent {
                ours,
                field,
                kind,
                fields,
            } if field.is_empty() => write!(
                f,
                "a {kind} has no field read as '{ours}' by default: name one ({})",
                fields.join(", ")
            ),
            BagProblem::FieldAbsent {
                field,
                kind,
                fields,
                ..
            } => write!(
                f,
                "a {kind} has no field '{field}'; its fields are {}",
                fields.join(", ")
            ),
            BagProblem::NoSchema => {
                f.write_str("the channel has no schema, so its message type is unknown")
            }
            BagProblem::Encoding { found } => write!(
                f,
                "{found}: only ROS 2 messages (schema encoding ros2msg, message encoding cdr) are read"
            ),
            BagProblem::TooShort { length } => write!(
                f,
                "the CDR message ends before its last field ({length} bytes)"
            ),
            BagProblem::BadMessage(text) => write!(f, "the CDR message cannot be decoded: {text}"),
            BagProblem::StampOrder { previous, stamp } => write!(
                f,
                "header stamp {stamp} ns is {} the previous message's {previous} ns; read the log time instead with --log-time",
                if stamp == previous { "the same as" } else { "before" }
            ),
            BagProblem::NoMetadata => f.write_str(
                "a folder without metadata.yaml is not a rosbag2 bag (give the folder of a bag, or one .mcap file)",
            ),
            BagProblem::Metadata(text) => write!(f, "metadata.yaml: {text}"),
            BagProblem::Storage { found } if found == "sqlite3" => f.write_str(
                "the bag is stored in sqlite3, which is not read; convert it to MCAP with `ros2 bag convert` (storage_id: mcap)",
            ),
            BagProblem::Storage { found } => write!(
                f,
                "the bag's storage is '{found}', which is not read (only mcap is)"
            ),
            BagProblem::Io(text) => f.write_str(text),
        }
    }
}

/// `a, b, c`, or `none` for an empty list.
fn list(names: &[String]) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}

/// Bytes as spaced hexadecimal pairs.
fn hex(bytes: &[u8]) -> String {
    if bytes.is_empty() {
        return "nothing (the file is empty)".to_string();
    }
    bytes
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect::<Vec<_>>()
        .join(" ")
}

impl fmt::Display for BagError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("ROS 2 bag")?;
        if let Some(file) = &self.file {
            write!(f, " {file}")?;
        }
        if let Some(topic) = &self.topic {
            write!(f, ", topic '{topic}'")?;
        }
        if let Some(k) = self.message {
            write!(f, ", message {k}")?;
        }
        write!(f, ": {}", self.problem)
    }
}

impl std::error::Error for BagError {}
