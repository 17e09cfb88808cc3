//! Robot logs as they are recorded: WPILib DataLog files ([`wpilog`], `.wpilog`) and ROS 2
//! bags ([`bag`], `.mcap` files and rosbag2 folders).
//!
//! A reader hands over [`Series`]: one recorded signal each, with its own timestamps. The
//! [`align`] step puts them on one clock (the rows of one signal, the others interpolated at
//! those times) and gives a [`crate::io::Table`] with our column names, which every command
//! reads as it reads a CSV file: nothing after the reader knows where the rows came from.

mod align;
pub mod bag;
pub mod stream;
mod words;
pub mod wpilog;

pub use align::{AlignOptions, Aligned, Clock, Dropped, align};
pub use stream::{RowClock, Streamed, Tell, Told};
pub use words::{cut_words, dropped_words};

/// What a log holds, as `omnidrive inspect` lists it.
#[derive(Debug, Clone, PartialEq)]
pub struct Inventory {
    /// What kind of file: `WPILib data log`, `ROS 2 bag`.
    pub kind: &'static str,
    /// Its entries (a data log) or topics (a bag), in the order the file first names them.
    pub items: Vec<Item>,
}

/// One entry of a data log, or one topic of a bag.
#[derive(Debug, Clone, PartialEq)]
pub struct Item {
    /// The entry's or topic's name.
    pub name: String,
    /// Its type: `double`, `struct:Pose2d`, `nav_msgs/msg/Odometry`.
    pub kind: String,
    /// How many records or messages it has.
    pub count: u64,
    /// Its first and last timestamp, ns (a data log's µs times 1000; a bag's log time), when
    /// it has any record.
    pub span: Option<(i64, i64)>,
}

/// One of our columns wanted from a log: `ours` is our name (`x`, `gyro`, `pos_fl`), `signal`
/// what the user mapped to it: an entry or topic, then any field path after dots
/// (`/Odometry/Robot.translation.x`, `/joint_states.front_left_wheel_joint`), or an array
/// element `NAME[i]`.
///
/// Without a field, a reader picks the field by our name where the type has an obvious one:
/// a Pose2d's `translation.x` for `x`, its `rotation.value` for `phi`; a JointState joint's
/// position for `pos_*`, its velocity for `omega_*`; an Imu's yaw for `gyro`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Want {
    /// Our column name.
    pub ours: String,
    /// The entry or topic, and the field path, as the user wrote them.
    pub signal: String,
}

impl Want {
    /// `ours` from `signal`.
    pub fn new(ours: impl Into<String>, signal: impl Into<String>) -> Want {
        Want {
            ours: ours.into(),
            signal: signal.into(),
        }
    }
}

/// One recorded signal: the values of one [`Want`] at the times they were recorded.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Our column name (the [`Want::ours`] it answers).
    pub ours: String,
    /// Where it came from, for messages: `/Odometry/Robot.translation.x`.
    pub signal: String,
    /// Timestamps, ns, in increasing order (a reader sorts records that the file allows out
    /// of order, stably; equal times are kept, and refused by [`align`]).
    pub times: Vec<i64>,
    /// The value at each time (booleans 0 or 1, integers as the nearest double, radians
    /// for angles; unwrapped later, by [`align`]).
    pub values: Vec<f64>,
    /// The values are radians by their type (a Rotation2d's value, a quaternion's yaw), not
    /// in whatever unit a plain number was logged in: `--heading-unit deg` does not apply.
    pub radians: bool,
}

/// Which timestamp of a bag's message is its time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stamp {
    /// The message's header stamp (the log time for messages without a header: Twist).
    #[default]
    Header,
    /// The time the message was logged (`--log-time`).
    Log,
}
