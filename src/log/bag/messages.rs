//! The ROS 2 messages read and written, as serde structs in each message's exact field order
//! (the field order is the wire format: CDR carries no names), and the message types read.
//! [`super::decode`] and [`super::encode`] give and take their CDR bytes.

use serde::{Deserialize, Serialize};

/// builtin_interfaces/msg/Time.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds, 0..1e9.
    pub nanosec: u32,
}

impl Time {
    /// The time in ns.
    pub fn ns(self) -> i64 {
        i64::from(self.sec) * 1_000_000_000 + i64::from(self.nanosec)
    }

    /// `ns` as a ROS time (the seconds floored, so the nanoseconds stay in 0..1e9); None when
    /// the seconds do not fit an int32.
    pub fn from_ns(ns: i64) -> Option<Time> {
        let sec = i32::try_from(ns.div_euclid(1_000_000_000)).ok()?;
        let nanosec = ns.rem_euclid(1_000_000_000) as u32;
        Some(Time { sec, nanosec })
    }
}

/// std_msgs/msg/Header.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Header {
    /// When the data was taken.
    pub stamp: Time,
    /// The frame it is in.
    pub frame_id: String,
}

/// geometry_msgs/msg/Point, geometry_msgs/msg/Vector3.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// geometry_msgs/msg/Quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Quaternion {
    /// The yaw (rotation about z, rad, in (−π, π]) of this orientation, the z-y-x convention
    /// of tf2's `getRPY`.
    pub fn yaw(&self) -> f64 {
        let Quaternion { x, y, z, w } = *self;
        // The unit quaternion's form (ROS's are normalized): exact where it matters, a yaw
        // written and read back is the same double.
        (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
    }

    /// A rotation by `yaw` about z.
    pub fn from_yaw(yaw: f64) -> Quaternion {
        let (s, c) = (yaw / 2.0).sin_cos();
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }
    }
}

/// geometry_msgs/msg/Pose.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Pose {
    /// Position (a Point).
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

/// geometry_msgs/msg/Twist.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Linear velocity.
    pub linear: Vector3,
    /// Angular velocity.
    pub angular: Vector3,
}

/// A `float64[36]` covariance, row-major 6×6 (serde's arrays stop at 32 elements; nested
/// arrays are the same bytes, fixed-size arrays carrying no length in CDR).
pub type Covariance = [[f64; 6]; 6];

/// geometry_msgs/msg/PoseWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Its covariance.
    pub covariance: Covariance,
}

/// geometry_msgs/msg/TwistWithCovariance.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// The twist.
    pub twist: Twist,
    /// Its covariance.
    pub covariance: Covariance,
}

/// nav_msgs/msg/Odometry: the pose in `header.frame_id`, the twist in `child_frame_id` (the
/// body).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Odometry {
    /// Stamp and pose frame.
    pub header: Header,
    /// The twist's frame.
    pub child_frame_id: String,
    /// Pose.
    pub pose: PoseWithCovariance,
    /// Body twist.
    pub twist: TwistWithCovariance,
}

/// geometry_msgs/msg/PoseStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Stamp and frame.
    pub header: Header,
    /// Pose.
    pub pose: Pose,
}

/// geometry_msgs/msg/TwistStamped.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct TwistStamped {
    /// Stamp and frame.
    pub header: Header,
    /// Twist.
    pub twist: Twist,
}

/// nav_msgs/msg/Path.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct PathMsg {
    /// Stamp and frame.
    pub header: Header,
    /// The poses, in order.
    pub poses: Vec<PoseStamped>,
}

/// sensor_msgs/msg/JointState.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct JointState {
    /// Stamp.
    pub header: Header,
    /// Joint names.
    pub name: Vec<String>,
    /// Positions (rad), one per joint, or empty.
    pub position: Vec<f64>,
    /// Velocities (rad/s), one per joint, or empty.
    pub velocity: Vec<f64>,
    /// Efforts (N·m), one per joint, or empty.
    pub effort: Vec<f64>,
}

/// sensor_msgs/msg/Imu.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Imu {
    /// Stamp and frame.
    pub header: Header,
    /// Orientation.
    pub orientation: Quaternion,
    /// Its covariance, row-major 3×3.
    pub orientation_covariance: [f64; 9],
    /// Angular velocity, rad/s.
    pub angular_velocity: Vector3,
    /// Its covariance.
    pub angular_velocity_covariance: [f64; 9],
    /// Linear acceleration, m/s².
    pub linear_acceleration: Vector3,
    /// Its covariance.
    pub linear_acceleration_covariance: [f64; 9],
}

/// The message types read, by the schema name a ROS 2 bag gives them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Kind {
    /// nav_msgs/msg/Path.
    Path,
    /// nav_msgs/msg/Odometry.
    Odometry,
    /// geometry_msgs/msg/PoseStamped.
    PoseStamped,
    /// geometry_msgs/msg/TwistStamped.
    TwistStamped,
    /// geometry_msgs/msg/Twist.
    Twist,
    /// sensor_msgs/msg/JointState.
    JointState,
    /// sensor_msgs/msg/Imu.
    Imu,
}

/// Every kind, in the order the docs list them.
pub(crate) const KINDS: [Kind; 7] = [
    Kind::Path,
    Kind::Odometry,
    Kind::PoseStamped,
    Kind::TwistStamped,
    Kind::Twist,
    Kind::JointState,
    Kind::Imu,
];

impl Kind {
    /// The schema name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Path => "nav_msgs/msg/Path",
            Kind::Odometry => "nav_msgs/msg/Odometry",
            Kind::PoseStamped => "geometry_msgs/msg/PoseStamped",
            Kind::TwistStamped => "geometry_msgs/msg/TwistStamped",
            Kind::Twist => "geometry_msgs/msg/Twist",
            Kind::JointState => "sensor_msgs/msg/JointState",
            Kind::Imu => "sensor_msgs/msg/Imu",
        }
    }

    /// The kind a schema name names; ROS 1 style names without `msg/` are taken too, as
    /// some converters write them.
    pub fn from_name(name: &str) -> Option<Kind> {
        KINDS.into_iter().find(|k| {
            let full = k.name();
            full == name || full.replacen("/msg/", "/", 1) == name
        })
    }

    /// The numeric fields a flat message (all but Path and JointState) has, by path, in the
    /// order a flat read holds them.
    pub fn leaves(self) -> &'static [&'static str] {
        match self {
            Kind::Odometry => &[
                "pose.pose.position.x",
                "pose.pose.position.y",
                "pose.pose.position.z",
                "pose.pose.orientation.x",
                "pose.pose.orientation.y",
                "pose.pose.orientation.z",
                "pose.pose.orientation.w",
                "twist.twist.linear.x",
                "twist.twist.linear.y",
                "twist.twist.linear.z",
                "twist.twist.angular.x",
                "twist.twist.angular.y",
                "twist.twist.angular.z",
            ],
            Kind::PoseStamped => &[
                "pose.position.x",
                "pose.position.y",
                "pose.position.z",
                "pose.orientation.x",
                "pose.orientation.y",
                "pose.orientation.z",
                "pose.orientation.w",
            ],
            Kind::TwistStamped => &[
                "twist.linear.x",
                "twist.linear.y",
                "twist.linear.z",
                "twist.angular.x",
                "twist.angular.y",
                "twist.angular.z",
            ],
            Kind::Twist => &[
                "linear.x",
                "linear.y",
                "linear.z",
                "angular.x",
                "angular.y",
                "angular.z",
            ],
            Kind::Imu => &[
                "orientation.x",
                "orientation.y",
                "orientation.z",
                "orientation.w",
                "angular_velocity.x",
                "angular_velocity.y",
                "angular_velocity.z",
                "linear_acceleration.x",
                "linear_acceleration.y",
                "linear_acceleration.z",
            ],
            Kind::Path | Kind::JointState => &[],
        }
    }

    /// Whether the message has a header (all but Twist).
    pub fn has_header(self) -> bool {
        self != Kind::Twist
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_by_its_name_and_the_list_read() {
        let names: Vec<&str> = KINDS.iter().map(|k| k.name()).collect();
        assert_eq!(names, crate::log::bag::READ_TYPES);
        for k in KINDS {
            assert_eq!(Kind::from_name(k.name()), Some(k));
        }
        assert_eq!(Kind::from_name("nav_msgs/Odometry"), Some(Kind::Odometry));
        assert_eq!(Kind::from_name("std_msgs/msg/String"), None);
        // Leaves name distinct fields.
        for k in KINDS {
            let mut leaves = k.leaves().to_vec();
            leaves.sort();
            leaves.dedup();
            assert_eq!(leaves.len(), k.leaves().len());
        }
    }
}
