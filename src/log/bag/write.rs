//! Bags of our results, for Foxglove and `ros2 bag play`: MCAP files of profile `ros2`, each
//! channel's schema the full ros2msg definition (the message's text, then each type it uses
//! after a line of 80 `=` and `MSG: pkg/Type`, as rosbag2 records it), messages in CDR. The
//! bytes depend on the rows alone: no wall-clock time is written anywhere.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use mcap::records::MessageHeader;
use mcap::{Compression, McapError, WriteOptions, Writer};

use super::messages::{
    Header, JointState, Odometry, Pose, PoseWithCovariance, Quaternion, Time, Twist,
    TwistWithCovariance, Vector3,
};
use crate::error::{BagError, BagProblem, Result};

/// The topic of [`write_joint_states`].
pub const WHEELS_TOPIC: &str = "/omnidrive/wheels";
/// The topic of [`write_odometry`].
pub const ODOM_TOPIC: &str = "/omnidrive/odom";

/// The separator between the definitions of a ros2msg schema.
macro_rules! msg {
    ($name:literal) => {
        concat!(
            "================================================================================\nMSG: ",
            $name,
            "\n"
        )
    };
}

/// std_msgs/Header and builtin_interfaces/Time, after their separators.
macro_rules! header_defs {
    () => {
        concat!(
            msg!("std_msgs/Header"),
            "builtin_interfaces/Time stamp\nstring frame_id\n",
            msg!("builtin_interfaces/Time"),
            "int32 sec\nuint32 nanosec\n"
        )
    };
}

/// sensor_msgs/msg/JointState's full definition.
pub const JOINT_STATE_DEFINITION: &str = concat!(
    "std_msgs/Header header\n",
    "string[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n",
    header_defs!()
);

/// nav_msgs/msg/Odometry's full definition.
pub const ODOMETRY_DEFINITION: &str = concat!(
    "std_msgs/Header header\n",
    "string child_frame_id\n",
    "geometry_msgs/PoseWithCovariance pose\n",
    "geometry_msgs/TwistWithCovariance twist\n",
    header_defs!(),
    msg!("geometry_msgs/PoseWithCovariance"),
    "geometry_msgs/Pose pose\nfloat64[36] covariance\n",
    msg!("geometry_msgs/Pose"),
    "geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
    msg!("geometry_msgs/Point"),
    "float64 x\nfloat64 y\nfloat64 z\n",
    msg!("geometry_msgs/Quaternion"),
    "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
    msg!("geometry_msgs/TwistWithCovariance"),
    "geometry_msgs/Twist twist\nfloat64[36] covariance\n",
    msg!("geometry_msgs/Twist"),
    "geometry_msgs/Vector3 linear\ngeometry_msgs/Vector3 angular\n",
    msg!("geometry_msgs/Vector3"),
    "float64 x\nfloat64 y\nfloat64 z\n"
);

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

/// Writes `rows` as sensor_msgs/msg/JointState messages on `/omnidrive/wheels` to an MCAP
/// file: one joint per wheel, named `wheels[i]`, velocity ω_i (rad/s) and effort T_i (N·m)
/// when given (empty arrays otherwise; no positions), the header stamp and log time `t` (ns).
/// The schema is embedded (ros2msg), so any MCAP reader decodes it.
pub fn write_joint_states<W: Write + Seek>(
    out: W,
    wheels: &[String],
    rows: &mut dyn Iterator<Item = JointRow>,
) -> Result<()> {
    let mut bag = Out::new(
        out,
        "sensor_msgs/msg/JointState",
        JOINT_STATE_DEFINITION,
        WHEELS_TOPIC,
    )?;
    let mut m = JointState {
        name: wheels.to_vec(),
        ..JointState::default()
    };
    for row in rows {
        let k = bag.sequence;
        for (what, values) in [("velocity", &row.velocity), ("effort", &row.effort)] {
            if !(values.len() == wheels.len() || what == "effort" && values.is_empty()) {
                return Err(bag.at(
                    BagProblem::Unsupported(format!(
                        "{} {what} values for {} wheels",
                        values.len(),
                        wheels.len()
                    )),
                    k,
                ));
            }
        }
        m.header.stamp = stamp(row.t).map_err(|p| bag.at(p, k))?;
        m.velocity.clone_from(&row.velocity);
        m.effort.clone_from(&row.effort);
        bag.put(row.t, &m)?;
    }
    bag.finish()
}

/// Writes `rows` as nav_msgs/msg/Odometry messages on `/omnidrive/odom` (frame `odom`,
/// child frame `base_link`; pose x, y and the yaw as a quaternion; twist in the body frame as
/// ROS wants it; covariances zero) to an MCAP file, schema embedded.
pub fn write_odometry<W: Write + Seek>(
    out: W,
    rows: &mut dyn Iterator<Item = OdomRow>,
) -> Result<()> {
    let mut bag = Out::new(
        out,
        "nav_msgs/msg/Odometry",
        ODOMETRY_DEFINITION,
        ODOM_TOPIC,
    )?;
    let mut m = Odometry {
        header: Header {
            stamp: Time::default(),
            frame_id: "odom".into(),
        },
        child_frame_id: "base_link".into(),
        ..Odometry::default()
    };
    for row in rows {
        let k = bag.sequence;
        m.header.stamp = stamp(row.t).map_err(|p| bag.at(p, k))?;
        let [x, y, phi] = row.pose;
        let [vx, vy, omega] = row.twist;
        m.pose = PoseWithCovariance {
            pose: Pose {
                position: Vector3 { x, y, z: 0.0 },
                orientation: Quaternion::from_yaw(phi),
            },
            covariance: Default::default(),
        };
        m.twist = TwistWithCovariance {
            twist: Twist {
                linear: Vector3 {
                    x: vx,
                    y: vy,
                    z: 0.0,
                },
                angular: Vector3 {
                    x: 0.0,
                    y: 0.0,
                    z: omega,
                },
            },
            covariance: Default::default(),
        };
        bag.put(row.t, &m)?;
    }
    bag.finish()
}

/// A ROS time for `t` ns; a time before 1970 or beyond 2038 has no log time or stamp.
fn stamp(t: i64) -> std::result::Result<Time, BagProblem> {
    match Time::from_ns(t) {
        Some(time) if t >= 0 => Ok(time),
        _ => Err(BagProblem::Unsupported(format!(
            "time {t} ns cannot be a ROS 2 stamp and MCAP log time (0 to 2^31 s)"
        ))),
    }
}

/// A bag being written: one channel.
struct Out<W: Write + Seek> {
    writer: Writer<W>,
    channel: u16,
    topic: &'static str,
    sequence: u32,
    buffer: Vec<u8>,
}

impl<W: Write + Seek> Out<W> {
    fn new(out: W, schema: &str, definition: &str, topic: &'static str) -> Result<Out<W>> {
        let failed = |e: McapError| BagError::on(topic, written(e));
        // zstd at its default level without worker threads: multithreaded zstd's bytes may
        // differ from single-threaded zstd's, and the writer defaults to one worker per core,
        // so the same rows would give other bytes on another machine.
        let mut writer = WriteOptions::new()
            .profile("ros2")
            .library(concat!("omnidrive ", env!("CARGO_PKG_VERSION")))
            .compression(Some(Compression::Zstd))
            .compression_threads(0)
            .create(out)
            .map_err(failed)?;
        let schema = writer
            .add_schema(schema, "ros2msg", definition.as_bytes())
            .map_err(failed)?;
        let channel = writer
            .add_channel(schema, topic, "cdr", &BTreeMap::new())
            .map_err(failed)?;
        Ok(Out {
            writer,
            channel,
            topic,
            sequence: 0,
            buffer: Vec::new(),
        })
    }

    /// `problem` at message `k`.
    fn at(&self, problem: BagProblem, k: u32) -> crate::error::Error {
        BagError::on(self.topic, problem)
            .at_message(u64::from(k))
            .into()
    }

    /// Writes one message, logged at `t` (already checked to be a stamp, so not negative).
    fn put<T: serde::Serialize>(&mut self, t: i64, m: &T) -> Result<()> {
        let k = self.sequence;
        super::cdr::encode(m, &mut self.buffer).map_err(|p| self.at(p, k))?;
        let header = MessageHeader {
            channel_id: self.channel,
            sequence: k,
            log_time: t as u64,
            publish_time: t as u64,
        };
        self.writer
            .write_to_known_channel(&header, &self.buffer)
            .map_err(|e| self.at(written(e), k))?;
        self.sequence = self.sequence.wrapping_add(1);
        Ok(())
    }

    fn finish(mut self) -> Result<()> {
        self.writer
            .finish()
            .map_err(|e| BagError::on(self.topic, written(e)))?;
        Ok(())
    }
}

/// The MCAP writer's error.
fn written(e: McapError) -> BagProblem {
    BagProblem::Io(format!("writing the bag: {e}"))
}
