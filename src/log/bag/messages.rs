//! The ROS 2 messages read and written, as serde structs in each message's exact field order,
//! and their CDR encoding: a 4-byte encapsulation header (`00 00` big endian, `00 01` little
//! endian, then two option bytes), then the fields with XCDR1 alignment (each primitive on a
//! multiple of its size, counted from the end of the header), as ROS 2's rmw layers write it.
//! The field order is the wire format: CDR carries no names.

use byteorder::{BigEndian, LittleEndian};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::error::BagProblem;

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

/// A float64[36] covariance, row-major 6×6 (serde's arrays stop at 32 elements; nested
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
pub enum Kind {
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
pub const KINDS: [Kind; 7] = [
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
    /// order [`Flat::leaves`] holds them.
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

/// A flat message's numbers: its header stamp (None for a Twist) and its numeric fields in
/// the order of [`Kind::leaves`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Flat {
    /// Header stamp, ns.
    pub stamp: Option<i64>,
    /// The numeric fields.
    pub leaves: Vec<f64>,
}

/// Decodes a flat message of `kind` (not a Path or a JointState) into `out`.
pub fn decode_flat(kind: Kind, data: &[u8], out: &mut Flat) -> Result<(), BagProblem> {
    out.leaves.clear();
    let v = |p: Vector3| [p.x, p.y, p.z];
    let q = |q: Quaternion| [q.x, q.y, q.z, q.w];
    match kind {
        Kind::Odometry => {
            let m: Odometry = decode(data)?;
            out.stamp = Some(m.header.stamp.ns());
            let (pose, twist) = (m.pose.pose, m.twist.twist);
            out.leaves.extend(v(pose.position));
            out.leaves.extend(q(pose.orientation));
            out.leaves.extend(v(twist.linear));
            out.leaves.extend(v(twist.angular));
        }
        Kind::PoseStamped => {
            let m: PoseStamped = decode(data)?;
            out.stamp = Some(m.header.stamp.ns());
            out.leaves.extend(v(m.pose.position));
            out.leaves.extend(q(m.pose.orientation));
        }
        Kind::TwistStamped => {
            let m: TwistStamped = decode(data)?;
            out.stamp = Some(m.header.stamp.ns());
            out.leaves.extend(v(m.twist.linear));
            out.leaves.extend(v(m.twist.angular));
        }
        Kind::Twist => {
            let m: Twist = decode(data)?;
            out.stamp = None;
            out.leaves.extend(v(m.linear));
            out.leaves.extend(v(m.angular));
        }
        Kind::Imu => {
            let m: Imu = decode(data)?;
            out.stamp = Some(m.header.stamp.ns());
            out.leaves.extend(q(m.orientation));
            out.leaves.extend(v(m.angular_velocity));
            out.leaves.extend(v(m.linear_acceleration));
        }
        Kind::Path | Kind::JointState => {
            return Err(BagProblem::Unsupported(format!(
                "{} is not a flat message",
                kind.name()
            )));
        }
    }
    Ok(())
}

/// The byte order a CDR payload's encapsulation header names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Endian {
    /// `00 00`: CDR_BE.
    Big,
    /// `00 01`: CDR_LE.
    Little,
}

/// Decodes one CDR message: the encapsulation header, then `T` in its byte order.
pub fn decode<T: DeserializeOwned>(data: &[u8]) -> Result<T, BagProblem> {
    let too_short = || BagProblem::TooShort {
        length: data.len() as u64,
    };
    let (head, body) = data.split_at_checked(4).ok_or_else(too_short)?;
    let endian = match [head[0], head[1]] {
        [0, 0] => Endian::Big,
        [0, 1] => Endian::Little,
        other => {
            return Err(BagProblem::BadMessage(format!(
                "encapsulation {:02x} {:02x} is not plain CDR (00 00 big endian or 00 01 little endian)",
                other[0], other[1]
            )));
        }
    };
    let decoded = match endian {
        Endian::Big => cdr_encoding::from_bytes::<T, BigEndian>(body),
        Endian::Little => cdr_encoding::from_bytes::<T, LittleEndian>(body),
    };
    match decoded {
        Ok((value, _)) => Ok(value),
        Err(cdr_encoding::Error::Eof) => Err(too_short()),
        Err(e) => Err(BagProblem::BadMessage(e.to_string())),
    }
}

/// Encodes one message as little-endian CDR with its encapsulation header, as ROS 2 on every
/// common platform writes it.
pub fn encode<T: Serialize>(value: &T, out: &mut Vec<u8>) -> Result<(), BagProblem> {
    out.clear();
    out.extend_from_slice(&[0, 1, 0, 0]);
    cdr_encoding::to_writer::<T, LittleEndian, _>(&mut *out, value)
        .map_err(|e| BagProblem::BadMessage(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(value: &T) {
        let mut bytes = Vec::new();
        encode(value, &mut bytes).unwrap();
        let back: T = decode(&bytes).unwrap();
        assert_eq!(&back, value);
    }

    /// A Header's bytes as ROS 2 writes them, by hand: the alignment of the f64 after a
    /// string is counted from the end of the encapsulation header.
    #[test]
    fn pose_stamped_bytes_are_xcdr1_little_endian() {
        let m = PoseStamped {
            header: Header {
                stamp: Time { sec: 1, nanosec: 2 },
                frame_id: "map".into(),
            },
            pose: Pose {
                position: Vector3 {
                    x: 1.5,
                    y: 0.0,
                    z: 0.0,
                },
                orientation: Quaternion::from_yaw(0.0),
            },
        };
        let mut bytes = Vec::new();
        encode(&m, &mut bytes).unwrap();
        let mut want = vec![0, 1, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 4, 0, 0, 0];
        want.extend_from_slice(b"map\0");
        // 16 bytes of body so far: x starts aligned without padding.
        want.extend_from_slice(&1.5f64.to_le_bytes());
        assert_eq!(&bytes[..want.len()], &want[..]);
        assert_eq!(bytes.len(), 4 + 16 + 7 * 8);
        // A frame id of 4 characters (5 bytes with its NUL) ends the string at body byte 17:
        // 7 bytes of padding put x at 24.
        let mut longer = m.clone();
        longer.header.frame_id = "odom".into();
        encode(&longer, &mut bytes).unwrap();
        assert_eq!(bytes.len(), 4 + 17 + 7 + 7 * 8);
        assert_eq!(&bytes[21..28], &[0; 7]);
        assert_eq!(&bytes[28..36], &1.5f64.to_le_bytes());
        assert_eq!(decode::<PoseStamped>(&bytes).unwrap(), longer);
    }

    #[test]
    fn big_endian_decodes() {
        let mut bytes = vec![0, 0, 0, 0];
        bytes.extend_from_slice(&(-3i32).to_be_bytes());
        bytes.extend_from_slice(&7u32.to_be_bytes());
        assert_eq!(
            decode::<Time>(&bytes).unwrap(),
            Time {
                sec: -3,
                nanosec: 7
            }
        );
    }

    #[test]
    fn short_and_foreign_payloads_are_refused() {
        assert_eq!(
            decode::<Time>(&[0, 1, 0]),
            Err(BagProblem::TooShort { length: 3 })
        );
        assert_eq!(
            decode::<Time>(&[0, 1, 0, 0, 1, 0, 0, 0]),
            Err(BagProblem::TooShort { length: 8 })
        );
        assert!(matches!(
            decode::<Time>(&[0, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]),
            Err(BagProblem::BadMessage(_))
        ));
    }

    #[test]
    fn yaw_of_a_quaternion_from_yaw() {
        for yaw in [-3.0, -1.0, 0.0, 0.5, 3.1] {
            assert!((Quaternion::from_yaw(yaw).yaw() - yaw).abs() < 1e-15);
        }
    }

    #[test]
    fn time_from_ns_floors() {
        assert_eq!(
            Time::from_ns(-1),
            Some(Time {
                sec: -1,
                nanosec: 999_999_999
            })
        );
        assert_eq!(Time::from_ns(1_500_000_000).unwrap().ns(), 1_500_000_000);
        assert_eq!(Time::from_ns(i64::MAX), None);
    }

    fn vector() -> impl Strategy<Value = Vector3> {
        (any::<f64>(), any::<f64>(), any::<f64>()).prop_map(|(x, y, z)| Vector3 { x, y, z })
    }

    fn header() -> impl Strategy<Value = Header> {
        (any::<i32>(), any::<u32>(), "[a-z_/]{0,9}").prop_map(|(sec, nanosec, frame_id)| Header {
            stamp: Time { sec, nanosec },
            frame_id,
        })
    }

    proptest! {
        /// Bit-equal values back (NaN included: compared by bits).
        #[test]
        fn odometry_round_trips(h in header(), child in "[a-z]{0,7}", p in vector(), t in vector(),
                                cov in proptest::array::uniform6(any::<f64>())) {
            let m = Odometry {
                header: h,
                child_frame_id: child,
                pose: PoseWithCovariance {
                    pose: Pose { position: p, orientation: Quaternion { x: p.z, y: t.x, z: t.y, w: t.z } },
                    covariance: [cov; 6],
                },
                twist: TwistWithCovariance { twist: Twist { linear: t, angular: p }, covariance: [cov; 6] },
            };
            let mut bytes = Vec::new();
            encode(&m, &mut bytes).unwrap();
            let back: Odometry = decode(&bytes).unwrap();
            prop_assert_eq!(format!("{:?}", bits(&back)), format!("{:?}", bits(&m)));
            prop_assert_eq!(&back.header, &m.header);
        }

        #[test]
        fn joint_state_round_trips(h in header(),
                                   joints in proptest::collection::vec(("[a-z_0-9]{0,12}", -1e9f64..1e9, any::<i64>()), 0..6)) {
            let m = JointState {
                header: h,
                name: joints.iter().map(|j| j.0.clone()).collect(),
                position: joints.iter().map(|j| j.1).collect(),
                velocity: joints.iter().map(|j| j.2 as f64).collect(),
                effort: vec![],
            };
            round_trip(&m);
        }

        #[test]
        fn path_and_imu_round_trip(h in header(), poses in proptest::collection::vec((header(), vector()), 0..5),
                                   a in vector(), c in proptest::array::uniform9(-1e300f64..1e300)) {
            let path = PathMsg {
                header: h.clone(),
                poses: poses.into_iter().map(|(header, p)| PoseStamped {
                    header,
                    pose: Pose { position: p, orientation: Quaternion { x: 0.0, y: 0.0, z: p.x, w: p.y } },
                }).collect(),
            };
            let path_bits = |m: &PathMsg| m.poses.iter().map(|p| p.pose.position.x.to_bits()).collect::<Vec<_>>();
            let mut bytes = Vec::new();
            encode(&path, &mut bytes).unwrap();
            let back: PathMsg = decode(&bytes).unwrap();
            prop_assert_eq!(path_bits(&back), path_bits(&path));
            prop_assert_eq!(back.poses.len(), path.poses.len());
            let imu = Imu {
                header: h,
                orientation: Quaternion { x: a.x, y: a.y, z: a.z, w: 1.0 },
                orientation_covariance: c,
                angular_velocity: a,
                angular_velocity_covariance: c,
                linear_acceleration: a,
                linear_acceleration_covariance: c,
            };
            round_trip(&imu);
        }
    }

    /// Every float of an Odometry by its bits, so that NaN payloads compare.
    fn bits(m: &Odometry) -> Vec<u64> {
        let p = m.pose.pose;
        let t = m.twist.twist;
        let mut out: Vec<u64> = [
            p.position.x,
            p.position.y,
            p.position.z,
            p.orientation.x,
            p.orientation.y,
            p.orientation.z,
            p.orientation.w,
            t.linear.x,
            t.linear.y,
            t.linear.z,
            t.angular.x,
            t.angular.y,
            t.angular.z,
        ]
        .iter()
        .map(|v| v.to_bits())
        .collect();
        for row in m.pose.covariance.iter().chain(&m.twist.covariance) {
            out.extend(row.iter().map(|v| v.to_bits()));
        }
        out
    }
}
