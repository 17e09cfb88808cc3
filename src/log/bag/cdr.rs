//! CDR as ROS 2 writes it: a 4-byte encapsulation header (`00 00` big endian, `00 01` little
//! endian, then two option bytes), then the fields with XCDR1 alignment (each primitive on a
//! multiple of its size, counted from the end of the header), by the `cdr-encoding` crate;
//! and the flat reads, which take only a message's numbers.

use byteorder::{BigEndian, LittleEndian};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::messages::{Kind, Pose, PoseWithCovariance, Quaternion, Time, Twist, Vector3};
use crate::error::BagProblem;

/// A flat message's numbers: its header stamp (None for a Twist) and its numeric fields in
/// the order of [`Kind::leaves`].
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Flat {
    /// Header stamp, ns.
    pub stamp: Option<i64>,
    /// The numeric fields.
    pub leaves: Vec<f64>,
}

/// A string read and dropped (a frame id): nothing allocated.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Skipped;

impl<'de> Deserialize<'de> for Skipped {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Skipped, D::Error> {
        struct Drop;
        impl serde::de::Visitor<'_> for Drop {
            type Value = ();
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a string")
            }
            fn visit_str<E: serde::de::Error>(self, _: &str) -> Result<(), E> {
                Ok(())
            }
        }
        d.deserialize_str(Drop).map(|()| Skipped)
    }
}

/// A Header as the flat reads take it: the stamp, the frame id skipped.
#[derive(Deserialize)]
pub(crate) struct StampOnly {
    pub(crate) stamp: Time,
    _frame_id: Skipped,
}

/// An Odometry up to its twist: the twist's covariance, last, is not read (a check of the
/// length stands for it).
#[derive(Deserialize)]
struct OdometryRead {
    header: StampOnly,
    _child_frame_id: Skipped,
    pose: PoseWithCovariance,
    twist: Twist,
}

/// An Imu up to its linear acceleration (its covariance, last, not read).
#[derive(Deserialize)]
struct ImuRead {
    header: StampOnly,
    orientation: Quaternion,
    /// Read for its first element only: −1 marks no orientation.
    _orientation_covariance: [f64; 9],
    angular_velocity: Vector3,
    _angular_velocity_covariance: [f64; 9],
    linear_acceleration: Vector3,
}

/// A PoseStamped, its frame id skipped.
#[derive(Deserialize)]
struct PoseStampedRead {
    header: StampOnly,
    pose: Pose,
}

/// A TwistStamped, its frame id skipped.
#[derive(Deserialize)]
struct TwistStampedRead {
    header: StampOnly,
    twist: Twist,
}

/// Decodes a flat message of `kind` (not a Path or a JointState) into `out`. Only the
/// numbers a flat message offers are read: frame ids are skipped without being copied, and
/// the last covariance of an Odometry or Imu only checked to be there.
pub(crate) fn decode_flat(kind: Kind, data: &[u8], out: &mut Flat) -> Result<(), BagProblem> {
    out.leaves.clear();
    let v = |p: Vector3| [p.x, p.y, p.z];
    let q = |q: Quaternion| [q.x, q.y, q.z, q.w];
    match kind {
        Kind::Odometry => {
            let m: OdometryRead = decode_prefix(data, 36 * 8)?;
            out.stamp = Some(m.header.stamp.ns());
            let (pose, twist) = (m.pose.pose, m.twist);
            out.leaves.extend(v(pose.position));
            out.leaves.extend(q(pose.orientation));
            out.leaves.extend(v(twist.linear));
            out.leaves.extend(v(twist.angular));
        }
        Kind::PoseStamped => {
            let m: PoseStampedRead = decode(data)?;
            out.stamp = Some(m.header.stamp.ns());
            out.leaves.extend(v(m.pose.position));
            out.leaves.extend(q(m.pose.orientation));
        }
        Kind::TwistStamped => {
            let m: TwistStampedRead = decode(data)?;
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
            let m: ImuRead = decode_prefix(data, 9 * 8)?;
            out.stamp = Some(m.header.stamp.ns());
            // REP 145: an IMU without an orientation estimate marks it so; its quaternion is
            // no heading (often all zeros, whose yaw would read as 0).
            if m._orientation_covariance[0] == -1.0 {
                out.leaves.extend([f64::NAN; 4]);
            } else {
                out.leaves.extend(q(m.orientation));
            }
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
    decode_prefix(data, 0)
}

/// [`decode`] of a message whose last `rest` bytes (fixed-size fields, already aligned) are
/// not read, only checked to be there.
fn decode_prefix<T: DeserializeOwned>(data: &[u8], rest: usize) -> Result<T, BagProblem> {
    let (endian, body) = encapsulated(data)?;
    let decoded = match endian {
        Endian::Big => cdr_encoding::from_bytes::<T, BigEndian>(body),
        Endian::Little => cdr_encoding::from_bytes::<T, LittleEndian>(body),
    };
    match decoded {
        Ok((_, used)) if body.len() < used + rest => Err(too_short(data)),
        Ok((value, _)) => Ok(value),
        Err(e) => Err(problem(e, data)),
    }
}

/// The byte order a CDR message's encapsulation header names, and the message after it.
pub(crate) fn encapsulated(data: &[u8]) -> Result<(Endian, &[u8]), BagProblem> {
    let (head, body) = data.split_at_checked(4).ok_or_else(|| too_short(data))?;
    match [head[0], head[1]] {
        [0, 0] => Ok((Endian::Big, body)),
        [0, 1] => Ok((Endian::Little, body)),
        other => Err(BagProblem::BadMessage(format!(
            "encapsulation {:02x} {:02x} is not plain CDR (00 00 big endian or 00 01 little endian)",
            other[0], other[1]
        ))),
    }
}

/// The CDR crate's error on the message `data`, as ours.
pub(crate) fn problem(e: cdr_encoding::Error, data: &[u8]) -> BagProblem {
    match e {
        cdr_encoding::Error::Eof => too_short(data),
        e => BagProblem::BadMessage(e.to_string()),
    }
}

/// `data` ends too soon.
pub(crate) fn too_short(data: &[u8]) -> BagProblem {
    BagProblem::TooShort {
        length: data.len() as u64,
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
    use super::super::messages::*;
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

    /// The flat reads skip frame ids and the last covariance: the numbers are the full
    /// decode's, and a message missing its last byte is still too short.
    #[test]
    fn flat_reads_agree_with_the_full_structs() {
        let m = Odometry {
            header: Header {
                stamp: Time { sec: 5, nanosec: 6 },
                frame_id: "odom".into(),
            },
            child_frame_id: "base_link_x".into(),
            pose: PoseWithCovariance {
                pose: Pose {
                    position: Vector3 {
                        x: 1.0,
                        y: 2.0,
                        z: 3.0,
                    },
                    orientation: Quaternion {
                        x: 0.1,
                        y: 0.2,
                        z: 0.3,
                        w: 0.4,
                    },
                },
                covariance: [[7.0; 6]; 6],
            },
            twist: TwistWithCovariance {
                twist: Twist {
                    linear: Vector3 {
                        x: 4.0,
                        y: 5.0,
                        z: 6.0,
                    },
                    angular: Vector3 {
                        x: 7.0,
                        y: 8.0,
                        z: 9.0,
                    },
                },
                covariance: [[1.0; 6]; 6],
            },
        };
        let mut bytes = Vec::new();
        encode(&m, &mut bytes).unwrap();
        let mut flat = Flat::default();
        decode_flat(Kind::Odometry, &bytes, &mut flat).unwrap();
        assert_eq!(flat.stamp, Some(5_000_000_006));
        let want: Vec<f64> = (1..=3)
            .map(f64::from)
            .chain([0.1, 0.2, 0.3, 0.4])
            .chain((4..=9).map(f64::from))
            .collect();
        assert_eq!(flat.leaves, want);
        assert_eq!(
            decode_flat(Kind::Odometry, &bytes[..bytes.len() - 1], &mut flat),
            Err(BagProblem::TooShort {
                length: bytes.len() as u64 - 1
            })
        );
        let imu = Imu {
            header: m.header.clone(),
            orientation: m.pose.pose.orientation,
            orientation_covariance: [1.0; 9],
            angular_velocity: m.twist.twist.angular,
            angular_velocity_covariance: [2.0; 9],
            linear_acceleration: m.twist.twist.linear,
            linear_acceleration_covariance: [3.0; 9],
        };
        encode(&imu, &mut bytes).unwrap();
        decode_flat(Kind::Imu, &bytes, &mut flat).unwrap();
        assert_eq!(
            flat.leaves,
            [0.1, 0.2, 0.3, 0.4, 7.0, 8.0, 9.0, 4.0, 5.0, 6.0]
        );
        assert!(decode_flat(Kind::Imu, &bytes[..bytes.len() - 8], &mut flat).is_err());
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
