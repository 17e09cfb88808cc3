//! ROS 2 bags: `.mcap` files and rosbag2 folders (metadata.yaml and its `.mcap` files), the
//! messages decoded from CDR; and bags written from our results (wheel joint states,
//! odometry).

use std::io::Write;
use std::path::Path;

use super::{Inventory, Series, Stamp, Want};
use crate::error::{BagError, BagProblem, Result};

/// A bag opened for reading: one `.mcap` file or a rosbag2 folder.
#[derive(Debug)]
pub struct Bag {
    _private: (),
}

impl Bag {
    /// Opens the `.mcap` file or rosbag2 folder at `path`.
    pub fn open(path: &Path) -> Result<Bag> {
        let _ = path;
        Err(BagError::new(BagProblem::Unsupported("not yet read".into())).into())
    }

    /// The bag's topics.
    pub fn inventory(&self) -> Result<Inventory> {
        Err(BagError::new(BagProblem::Unsupported("not yet read".into())).into())
    }

    /// The series `wants` name (only the wanted topics are decoded), timed by `stamp`.
    pub fn series(&self, wants: &[Want], stamp: Stamp) -> Result<Vec<Series>> {
        let _ = (wants, stamp);
        Err(BagError::new(BagProblem::Unsupported("not yet read".into())).into())
    }

    /// A whole trajectory from one topic (`--topic`): for a Path, Odometry or PoseStamped
    /// the series `x`, `y`, `phi`; for a TwistStamped or Twist `vx_body`, `vy_body`, `omega`.
    /// All on the same times. A Path whose stamps are all zero has times 0, 1, 2, … ns and
    /// [`Trajectory::timed`] false (geometry only, for `retime`).
    pub fn trajectory(&self, topic: &str, stamp: Stamp) -> Result<Trajectory> {
        let _ = (topic, stamp);
        Err(BagError::new(BagProblem::Unsupported("not yet read".into())).into())
    }
}

/// A whole trajectory read from one topic.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Its series, all on the same times.
    pub series: Vec<Series>,
    /// False for a Path without stamps: the poses are geometry only.
    pub timed: bool,
}

/// Writes `rows` as sensor_msgs/msg/JointState messages on `/omnidrive/wheels` to an MCAP
/// file: one joint per wheel, named `wheels[i]`, velocity ω_i (rad/s) and effort T_i (N·m)
/// when given (empty arrays otherwise), the header stamp and log time `t` (ns). The schema is
/// embedded (ros2msg), so any MCAP reader decodes it.
pub fn write_joint_states<W: Write + std::io::Seek>(
    out: W,
    wheels: &[String],
    rows: &mut dyn Iterator<Item = JointRow>,
) -> Result<()> {
    let _ = (out, wheels, rows);
    Err(BagError::new(BagProblem::Unsupported("not yet written".into())).into())
}

/// One JointState message's numbers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointRow {
    /// Time, ns.
    pub t: i64,
    /// ω_i, rad/s, one per wheel.
    pub velocity: Vec<f64>,
    /// T_i, N·m, one per wheel, or empty.
    pub effort: Vec<f64>,
}

/// Writes `rows` as nav_msgs/msg/Odometry messages on `/omnidrive/odom` (frame `odom`,
/// child frame `base_link`; pose x, y and the yaw as a quaternion; twist in the body frame as
/// ROS wants it) to an MCAP file, schema embedded.
pub fn write_odometry<W: Write + std::io::Seek>(
    out: W,
    rows: &mut dyn Iterator<Item = OdomRow>,
) -> Result<()> {
    let _ = (out, rows);
    Err(BagError::new(BagProblem::Unsupported("not yet written".into())).into())
}

/// One Odometry message's numbers.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OdomRow {
    /// Time, ns.
    pub t: i64,
    /// Pose: x, y (m), heading φ (rad).
    pub pose: [f64; 3],
    /// Body-frame twist: vx, vy (m/s), ω (rad/s).
    pub twist: [f64; 3],
}
