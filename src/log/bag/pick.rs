//! Which number of which message a [`Want`] names: the topic, then a field path, a
//! JointState joint, or the default field for our column name.

use super::messages::Kind;
use crate::error::{BagError, BagProblem, MissingField};
use crate::io::schema::ANGLES as HEADINGS;
use crate::log::Want;

/// A part of a JointState joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    /// `position`.
    Position,
    /// `velocity`.
    Velocity,
    /// `effort`.
    Effort,
}

impl Part {
    /// The field's name.
    pub fn name(self) -> &'static str {
        match self {
            Part::Position => "position",
            Part::Velocity => "velocity",
            Part::Effort => "effort",
        }
    }
}

/// One number of a message.
#[derive(Debug, Clone, PartialEq)]
pub enum Pick {
    /// A flat message's numeric field, by its index in [`Kind::leaves`].
    Leaf(usize),
    /// The yaw of the quaternion whose x is the leaf at this index (y, z, w follow).
    Yaw(usize),
    /// A JointState joint's position, velocity or effort.
    Joint {
        /// The joint's name.
        name: String,
        /// Which array.
        part: Part,
    },
}

/// `TOPIC[.FIELD…]` split at the first dot (ROS topic names have none).
pub fn split(signal: &str) -> (&str, &str) {
    signal.split_once('.').unwrap_or((signal, ""))
}

/// The pick of `want`'s field from a message of `kind` on `topic`.
pub fn pick(want: &Want, kind: Kind, topic: &str) -> Result<Pick, BagError> {
    let (_, field) = split(&want.signal);
    let absent = |fields: Vec<String>| {
        BagError::on(
            topic,
            BagProblem::FieldAbsent(Box::new(MissingField {
                ours: want.ours.clone(),
                field: field.to_string(),
                kind: kind.name().to_string(),
                fields,
            })),
        )
    };
    match kind {
        Kind::Path => Err(BagError::on(topic, BagProblem::PathAsColumn)),
        Kind::JointState => joint(want, field).ok_or_else(|| {
            absent(vec![
                "JOINT (its position for pos_*, velocity for omega_*)".into(),
                "JOINT.position".into(),
                "JOINT.velocity".into(),
                "JOINT.effort".into(),
            ])
        }),
        _ => {
            let leaves = kind.leaves();
            let found = if field.is_empty() {
                default(&want.ours, kind)
            } else {
                leaves.iter().position(|l| *l == field).map(Pick::Leaf)
            };
            found.ok_or_else(|| absent(leaves.iter().map(|l| l.to_string()).collect()))
        }
    }
}

/// A JointState joint: `JOINT` (the part by our name), `JOINT.position` and the like.
fn joint(want: &Want, field: &str) -> Option<Pick> {
    if field.is_empty() {
        return None;
    }
    for part in [Part::Position, Part::Velocity, Part::Effort] {
        if let Some(name) = field
            .strip_suffix(part.name())
            .and_then(|n| n.strip_suffix('.'))
        {
            return Some(Pick::Joint {
                name: name.to_string(),
                part,
            });
        }
    }
    let part = if want.ours.starts_with("pos_") {
        Part::Position
    } else if want.ours.starts_with("omega_") {
        Part::Velocity
    } else if want.ours.starts_with("T_") {
        Part::Effort
    } else {
        return None;
    };
    Some(Pick::Joint {
        name: field.to_string(),
        part,
    })
}

/// The field our column `ours` means in a message of `kind` when none is named.
fn default(ours: &str, kind: Kind) -> Option<Pick> {
    let leaf = |path: &str| kind.leaves().iter().position(|l| l.ends_with(path));
    let pose = matches!(kind, Kind::Odometry | Kind::PoseStamped);
    let twist = matches!(kind, Kind::Odometry | Kind::TwistStamped | Kind::Twist);
    match ours {
        "x" if pose => leaf("position.x").map(Pick::Leaf),
        "y" if pose => leaf("position.y").map(Pick::Leaf),
        h if HEADINGS.contains(&h) && (pose || kind == Kind::Imu) => {
            leaf("orientation.x").map(Pick::Yaw)
        }
        "vx_body" if twist => leaf("linear.x").map(Pick::Leaf),
        "vy_body" if twist => leaf("linear.y").map(Pick::Leaf),
        "omega" if twist => leaf("angular.z").map(Pick::Leaf),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn on(ours: &str, signal: &str, kind: Kind) -> Result<Pick, BagError> {
        pick(&Want::new(ours, signal), kind, split(signal).0)
    }

    #[test]
    fn defaults_by_our_name() {
        assert_eq!(on("x", "/odom", Kind::Odometry), Ok(Pick::Leaf(0)));
        assert_eq!(on("phi", "/odom", Kind::Odometry), Ok(Pick::Yaw(3)));
        assert_eq!(on("omega", "/odom", Kind::Odometry), Ok(Pick::Leaf(12)));
        assert_eq!(on("vy_body", "/cmd", Kind::Twist), Ok(Pick::Leaf(1)));
        assert_eq!(on("gyro", "/imu", Kind::Imu), Ok(Pick::Yaw(0)));
        assert_eq!(on("y", "/goal", Kind::PoseStamped), Ok(Pick::Leaf(1)));
        assert!(on("x", "/imu", Kind::Imu).is_err());
        assert!(on("omega", "/imu", Kind::Imu).is_err());
    }

    #[test]
    fn paths_and_joints() {
        assert_eq!(
            on("vx", "/odom.twist.twist.linear.x", Kind::Odometry),
            Ok(Pick::Leaf(7))
        );
        assert_eq!(
            on("pos_1", "/js.wheel_1", Kind::JointState),
            Ok(Pick::Joint {
                name: "wheel_1".into(),
                part: Part::Position
            })
        );
        assert_eq!(
            on("w", "/js.a.b.effort", Kind::JointState),
            Ok(Pick::Joint {
                name: "a.b".into(),
                part: Part::Effort
            })
        );
        assert_eq!(
            on("omega_1", "/js.wheel_1", Kind::JointState),
            Ok(Pick::Joint {
                name: "wheel_1".into(),
                part: Part::Velocity
            })
        );
        let e = on("x", "/odom.pose.x", Kind::Odometry).unwrap_err();
        assert!(e.to_string().contains("pose.pose.position.x"), "{e}");
        assert!(on("t", "/js.wheel_1", Kind::JointState).is_err());
        assert!(on("x", "/plan", Kind::Path).is_err());
    }
}
