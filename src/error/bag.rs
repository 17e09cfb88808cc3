//! Why a ROS 2 bag cannot be read or written: where (the file, the topic, the message) and
//! what ([`BagProblem`]).

use std::fmt;

/// The ROS 2 message types read from bags, by their schema names (here rather than in
/// `log::bag` so that its errors can list them without the error module using the reader).
pub const READ_TYPES: [&str; 7] = [
    "nav_msgs/msg/Path",
    "nav_msgs/msg/Odometry",
    "geometry_msgs/msg/PoseStamped",
    "geometry_msgs/msg/TwistStamped",
    "geometry_msgs/msg/Twist",
    "sensor_msgs/msg/JointState",
    "sensor_msgs/msg/Imu",
];

/// A bag that cannot be read or used.
#[derive(Debug, Clone, PartialEq)]
pub struct BagError {
    /// The `.mcap` file at fault inside a rosbag2 folder, when the bag has several.
    pub file: Option<Box<str>>,
    /// The topic at fault, when known.
    pub topic: Option<Box<str>>,
    /// The message's index in its topic (0-based, in log-time order), when known.
    pub message: Option<u64>,
    /// [`BagError::record_at`].
    record_at: Option<u64>,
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
            record_at: None,
            problem,
        }
    }

    /// `problem` on `topic`.
    pub fn on(topic: &str, problem: BagProblem) -> BagError {
        BagError {
            topic: Some(topic.into()),
            ..BagError::new(problem)
        }
    }

    /// The same error, at message `k` of its topic.
    pub fn at_message(mut self, k: u64) -> BagError {
        self.message = Some(k);
        self
    }

    /// The same error, in the record (or chunk) that starts at byte `at` of the file,
    /// unless it is already placed.
    pub fn at_record(mut self, at: u64) -> BagError {
        self.record_at.get_or_insert(at);
        self
    }

    /// The byte of the file where the record at fault starts (for a record inside a chunk,
    /// the chunk's), when the container itself is at fault.
    pub fn record_at(&self) -> Option<u64> {
        self.record_at
    }

    /// The same error, in `file` (of a rosbag2 folder).
    pub fn in_file(mut self, file: impl Into<String>) -> BagError {
        self.file = Some(file.into().into_boxed_str());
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
    /// A Path topic asked for as a column: a Path is a whole path, read as a trajectory.
    PathAsColumn,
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
    /// has no default for our column (boxed: the error stays small).
    FieldAbsent(Box<MissingField>),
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
    /// A heading was asked of a message whose orientation is unknown: an Imu marking it so
    /// (its first orientation covariance = −1, REP 145) or a quaternion of zero length.
    NoOrientation,
    /// A topic without any message, where one is needed (a Path).
    NoMessage,
    /// A header stamp that is not after the previous message's in the same topic.
    StampOrder {
        /// The previous message's stamp, ns.
        previous: i64,
        /// This message's stamp, ns.
        stamp: i64,
    },
    /// A message logged before the one before it in its topic, where the bag's message
    /// indexes (and chunk spans) say the topic's messages are in log-time order: the indexes
    /// do not describe the messages (a damaged or badly rewritten bag).
    IndexOrder {
        /// The previous message's log time, ns.
        previous: i64,
        /// This message's log time, ns.
        logged: i64,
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
                READ_TYPES.join(", "),
                bag_types.join(", ")
            ),
            BagProblem::WrongType { found, expected } => write!(
                f,
                "message type {found} cannot be read here; one of {} is needed",
                expected.join(", ")
            ),
            BagProblem::PathAsColumn => f.write_str(
                "a nav_msgs/msg/Path holds a whole path: it is read as a trajectory (--topic), not as a column",
            ),
            BagProblem::TopicAbsent { present } => {
                write!(f, "no such topic; the bag has {}", list(present))
            }
            BagProblem::JointAbsent { joint, present } => write!(
                f,
                "no joint '{joint}' in the JointState; its joints are {}",
                list(present)
            ),
            BagProblem::FieldAbsent(a) => a.fmt(f),
            BagProblem::NoSchema => {
                f.write_str("the channel has no schema, so its message type is unknown")
            }
            BagProblem::Encoding { found } => write!(
                f,
                "{found}: only ROS 2 messages (schema encoding ros2msg, message encoding cdr) are read"
            ),
            BagProblem::TooShort { .. }
            | BagProblem::BadMessage(_)
            | BagProblem::NoOrientation
            | BagProblem::NoMessage
            | BagProblem::StampOrder { .. }
            | BagProblem::IndexOrder { .. } => self.fmt_message(f),
            BagProblem::NoMetadata => f.write_str(
                "a folder without metadata.yaml is not a rosbag2 bag; a recording cut off before it ended has none: give its .mcap file, or rebuild the metadata with `ros2 bag reindex`",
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

impl BagProblem {
    /// The problems of one message (its bytes, its heading, its place in the topic's order).
    fn fmt_message(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BagProblem::TooShort { length } => write!(
                f,
                "the CDR message ends before its last field ({length} bytes)"
            ),
            BagProblem::BadMessage(text) => write!(f, "the CDR message cannot be decoded: {text}"),
            BagProblem::NoOrientation => f.write_str(
                "its orientation is unknown (an Imu's orientation_covariance[0] = -1, or a \
                 quaternion of zero length): it gives no heading",
            ),
            BagProblem::NoMessage => f.write_str("the topic has no message"),
            BagProblem::StampOrder { previous, stamp } => write!(
                f,
                "header stamp {stamp} ns is {} the previous message's {previous} ns; read the log time instead with --log-time",
                if stamp == previous {
                    "the same as"
                } else {
                    "before"
                }
            ),
            BagProblem::IndexOrder { previous, logged } => write!(
                f,
                "it was logged at {logged} ns, before the previous message ({previous} ns), but \
                 the bag's message index has the topic's messages in log-time order: the index \
                 does not match the messages (a damaged bag; `mcap recover` rewrites it)"
            ),
            _ => unreachable!("not a message's problem: {self:?}"),
        }
    }
}

/// A field that a message type does not have: [`BagProblem::FieldAbsent`].
#[derive(Debug, Clone, PartialEq)]
pub struct MissingField {
    /// Our column name.
    pub ours: String,
    /// The field path asked for (empty: none given).
    pub field: String,
    /// The message type.
    pub kind: String,
    /// The fields it has.
    pub fields: Vec<String>,
}

impl fmt::Display for MissingField {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (kind, fields) = (&self.kind, self.fields.join(", "));
        if self.field.is_empty() {
            let ours = &self.ours;
            write!(
                f,
                "a {kind} has no field read as '{ours}' by default: name one ({fields})"
            )
        } else {
            let field = &self.field;
            write!(
                f,
                "a {kind} has no field '{field}'; its fields are {fields}"
            )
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
        if let Some(at) = self.record_at() {
            write!(f, ", the record at byte {at}")?;
        }
        write!(f, ": {}", self.problem)
    }
}

impl std::error::Error for BagError {}
