//! From a [`Want`](crate::log::Want) to what to read: which entry its signal names (the
//! longest entry name that is a prefix of it), and, for each start of that entry, where its
//! number sits in a record's payload ([`Extract`]), worked out once per entry and schema.

use super::layout::{Layout, Leaf, Prim};
use super::schema::Schemas;
use crate::error::WpilogProblem;
use crate::io::schema::ANGLES;

/// How a payload holds its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Shape {
    /// One value (or struct) of this many bytes.
    Fixed(usize),
    /// Any number of values (or structs) of this many bytes each.
    Array(usize),
}

/// Where one wanted number sits in each record of an entry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Extract {
    /// The want it answers (its index in the caller's list).
    pub want: usize,
    /// The payload's shape.
    pub shape: Shape,
    /// The element of an array (0 for a fixed payload).
    pub index: usize,
    /// The number inside the value or struct.
    pub leaf: Leaf,
    /// The number is a rotation's angle (a Rotation2d's `value`): radians by its type.
    pub radians: bool,
}

/// Why a payload does not hold the number.
pub(super) enum Misfit {
    /// The payload's size is wrong for the shape.
    Size { expected: usize },
    /// The array is too short.
    NoElement { len: usize },
}

impl Extract {
    /// The number in `payload`.
    #[inline]
    pub fn read(&self, payload: &[u8]) -> Result<f64, Misfit> {
        match self.shape {
            Shape::Fixed(size) => {
                if payload.len() != size {
                    return Err(Misfit::Size { expected: size });
                }
                Ok(self.leaf.read(payload))
            }
            Shape::Array(stride) => {
                if !payload.len().is_multiple_of(stride) {
                    return Err(Misfit::Size { expected: stride });
                }
                let start = self.index.saturating_mul(stride);
                if start.saturating_add(stride) > payload.len() {
                    return Err(Misfit::NoElement {
                        len: payload.len() / stride,
                    });
                }
                Ok(self.leaf.read(&payload[start..]))
            }
        }
    }
}

/// The entry that `signal` names among `names` (the longest that is a prefix of it followed
/// by its end, `.` or `[`), and the rest: the field path or element.
pub(super) fn entry_of<'a, 's>(signal: &'s str, names: &[&'a str]) -> Option<(&'a str, &'s str)> {
    names
        .iter()
        .filter(|name| {
            signal.strip_prefix(**name).is_some_and(|rest| {
                rest.is_empty() || rest.starts_with('.') || rest.starts_with('[')
            })
        })
        .max_by_key(|name| name.len())
        .map(|name| (*name, &signal[name.len()..]))
}

/// The scalar types and the arrays of them, by type string.
fn numeric(kind: &str) -> Option<(Prim, bool)> {
    Some(match kind {
        "double" => (Prim::F64, false),
        "float" => (Prim::F32, false),
        "int64" => (Prim::I64, false),
        "boolean" => (Prim::Bool, false),
        "double[]" => (Prim::F64, true),
        "float[]" => (Prim::F32, true),
        "int64[]" => (Prim::I64, true),
        "boolean[]" => (Prim::Bool, true),
        _ => return None,
    })
}

/// `[i]` at the start of `rest`: the index and what follows.
fn element(rest: &str) -> Option<(usize, &str)> {
    let inner = rest.strip_prefix('[')?;
    let close = inner.find(']')?;
    Some((inner[..close].trim().parse().ok()?, &inner[close + 1..]))
}

/// What to read of an entry of type `kind` for our column `ours`, `rest` being what follows
/// the entry's name in the signal.
pub(super) fn extract(
    want: usize,
    ours: &str,
    kind: &str,
    rest: &str,
    schemas: &mut Schemas,
) -> Result<Extract, WpilogProblem> {
    if let Some((prim, array)) = numeric(kind) {
        return scalar(want, kind, prim, array, rest);
    }
    let Some(name) = kind.strip_prefix("struct:") else {
        return Err(WpilogProblem::WrongType {
            kind: kind.into(),
            asked: format!("for '{ours}'"),
        });
    };
    let (name, array) = match name.strip_suffix("[]") {
        Some(name) => (name, true),
        None => (name, false),
    };
    let layout = schemas.layout(name)?;
    if layout.size == 0 {
        return Err(WpilogProblem::BadSchema {
            name: name.into(),
            why: "it has no bytes".into(),
        });
    }
    let absent = |field: &str| WpilogProblem::FieldAbsent {
        field: field.into(),
        name: name.into(),
        fields: layout.paths(),
    };
    let (shape, index, path) = match (array, element(rest)) {
        (false, _) => (Shape::Fixed(layout.size), 0, rest),
        (true, Some((index, path))) => (Shape::Array(layout.size), index, path),
        (true, None) if rest.is_empty() => {
            return Err(WpilogProblem::ElementNeeded { kind: kind.into() });
        }
        (true, None) => return Err(absent(rest)),
    };
    let leaf = match path.strip_prefix('.') {
        Some(path) => layout.leaf(path).ok_or_else(|| absent(path))?,
        None if path.is_empty() => {
            default_leaf(ours, name, layout).ok_or_else(|| WpilogProblem::FieldNeeded {
                ours: ours.into(),
                name: name.into(),
                fields: layout.paths(),
            })?
        }
        None => return Err(absent(path)),
    };
    // WPILib's angles are Rotation2d's `value`, in radians: the struct itself, or a field of
    // that type (`rotation.value` of a Pose2d).
    let radians = name == "Rotation2d"
        || layout
            .leaves
            .iter()
            .any(|(p, l)| l.at == leaf.at && p.split('.').rev().nth(1) == Some("rotation"));
    Ok(Extract {
        want,
        shape,
        index,
        leaf,
        radians,
    })
}

/// What to read of a scalar entry (`array` false) or an array of scalars.
fn scalar(
    want: usize,
    kind: &str,
    prim: Prim,
    array: bool,
    rest: &str,
) -> Result<Extract, WpilogProblem> {
    let leaf = Leaf {
        at: 0,
        prim,
        bits: None,
    };
    match (array, rest, element(rest)) {
        (false, "", _) => Ok(Extract {
            want,
            shape: Shape::Fixed(prim.size()),
            index: 0,
            leaf,
            radians: false,
        }),
        (true, _, Some((index, ""))) => Ok(Extract {
            want,
            shape: Shape::Array(prim.size()),
            index,
            leaf,
            radians: false,
        }),
        (true, "", _) => Err(WpilogProblem::ElementNeeded { kind: kind.into() }),
        _ => Err(WpilogProblem::NoFields {
            kind: kind.into(),
            field: rest.into(),
        }),
    }
}

/// The prefixes of our per-wheel columns a struct of wheels answers.
const WHEEL_PREFIXES: [&str; 3] = ["pos_", "omega_", "v_"];
/// Short wheel names and the long ones WPILib's wheel structs use.
const WHEELS: [(&str, &str); 6] = [
    ("fl", "front_left"),
    ("fr", "front_right"),
    ("rl", "rear_left"),
    ("rr", "rear_right"),
    ("bl", "rear_left"),
    ("br", "rear_right"),
];

/// The one leaf of `layout` (of the struct `name`) our column `ours` obviously is, by the
/// rules of [`series`](super::series).
fn default_leaf(ours: &str, name: &str, layout: &Layout) -> Option<Leaf> {
    let unique = |keep: &dyn Fn(&str) -> bool| -> Option<Leaf> {
        let mut found = layout.leaves.iter().filter(|(p, _)| keep(p));
        let (_, leaf) = found.next()?;
        found.next().is_none().then_some(*leaf)
    };
    let last = |path: &str| path.rsplit('.').next().unwrap_or(path).to_owned();
    // WPILib's ChassisSpeeds is robot-relative: its vx, vy are our body twist, never our
    // world-frame vx, vy.
    if name == "ChassisSpeeds" {
        let field = match ours {
            "vx_body" => "vx",
            "vy_body" => "vy",
            "omega" => "omega",
            _ => return None,
        };
        return unique(&|p| p == field);
    }
    if let Some(leaf) = unique(&|p| p == ours || last(p) == ours) {
        return Some(leaf);
    }
    if ANGLES.contains(&ours)
        && let Some(leaf) = unique(&|p| p.split('.').any(|s| s == "rotation"))
    {
        return Some(leaf);
    }
    let wheel = WHEEL_PREFIXES
        .iter()
        .find_map(|prefix| ours.strip_prefix(prefix));
    if let Some(wheel) = wheel {
        let long = WHEELS
            .iter()
            .find(|(short, _)| *short == wheel)
            .map(|(_, long)| *long);
        let named = |p: &str| {
            let l = last(p);
            l == wheel || Some(l.as_str()) == long
        };
        if let Some(leaf) = unique(&named) {
            return Some(leaf);
        }
    }
    unique(&|_| true)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wpimath() -> Schemas {
        let mut s = Schemas::default();
        for (name, text) in [
            ("Pose2d", "Translation2d translation;Rotation2d rotation"),
            ("Translation2d", "double x;double y"),
            ("Rotation2d", "double value"),
            ("ChassisSpeeds", "double vx;double vy;double omega"),
            (
                "MecanumDriveWheelPositions",
                "double front_left;double front_right;double rear_left;double rear_right",
            ),
        ] {
            s.add(name, text.into());
        }
        s
    }

    #[test]
    fn the_longest_entry_name_before_a_dot_or_bracket_wins() {
        let names = ["/Drive", "/Drive/FL", "/Drive/FL/Position", "/Odo"];
        assert_eq!(
            entry_of("/Drive/FL/Position", &names),
            Some(("/Drive/FL/Position", ""))
        );
        assert_eq!(entry_of("/Drive/FL.x", &names), Some(("/Drive/FL", ".x")));
        assert_eq!(entry_of("/Drive[2]", &names), Some(("/Drive", "[2]")));
        // `/Odometry` is not `/Odo` followed by a field.
        assert_eq!(entry_of("/Odometry", &names), None);
    }

    #[test]
    fn a_pose_answers_x_y_and_angles_by_default() {
        let mut s = wpimath();
        let at = |ours: &str, s: &mut Schemas| {
            extract(0, ours, "struct:Pose2d", "", s).map(|e| e.leaf.at)
        };
        assert_eq!(at("x", &mut s).unwrap(), 0);
        assert_eq!(at("y", &mut s).unwrap(), 8);
        for angle in ANGLES {
            assert_eq!(at(angle, &mut s).unwrap(), 16, "{angle}");
        }
        assert_eq!(
            at("pos_fl", &mut s).unwrap_err(),
            WpilogProblem::FieldNeeded {
                ours: "pos_fl".into(),
                name: "Pose2d".into(),
                fields: vec![
                    "translation.x".into(),
                    "translation.y".into(),
                    "rotation.value".into()
                ]
            }
        );
    }

    #[test]
    fn wheel_structs_and_speeds_answer_by_name() {
        let mut s = wpimath();
        let at = |ours: &str, kind: &str, s: &mut Schemas| {
            extract(0, ours, kind, "", s).map(|e| e.leaf.at)
        };
        let wheels = "struct:MecanumDriveWheelPositions";
        assert_eq!(at("pos_fl", wheels, &mut s).unwrap(), 0);
        assert_eq!(at("pos_rr", wheels, &mut s).unwrap(), 24);
        assert_eq!(at("omega_front_right", wheels, &mut s).unwrap(), 8);
        assert!(at("pos_x", wheels, &mut s).is_err());
        assert_eq!(at("omega", "struct:ChassisSpeeds", &mut s).unwrap(), 16);
        assert_eq!(at("gyro", "struct:Rotation2d", &mut s).unwrap(), 0);
        assert_eq!(at("anything", "struct:Rotation2d", &mut s).unwrap(), 0);
    }

    #[test]
    fn paths_elements_and_refusals() {
        let mut s = wpimath();
        let e = extract(0, "x", "struct:Pose2d[]", "[2].rotation.value", &mut s).unwrap();
        assert_eq!((e.shape, e.index, e.leaf.at), (Shape::Array(24), 2, 16));
        let e = extract(0, "x", "double[]", "[3]", &mut s).unwrap();
        assert_eq!((e.shape, e.index), (Shape::Array(8), 3));
        assert!(matches!(
            extract(0, "x", "double[]", "", &mut s),
            Err(WpilogProblem::ElementNeeded { .. })
        ));
        assert!(matches!(
            extract(0, "x", "double", ".x", &mut s),
            Err(WpilogProblem::NoFields { .. })
        ));
        assert!(matches!(
            extract(0, "x", "string", "", &mut s),
            Err(WpilogProblem::WrongType { .. })
        ));
        assert!(matches!(
            extract(0, "x", "struct:Pose2d", ".translation.z", &mut s),
            Err(WpilogProblem::FieldAbsent { .. })
        ));
        assert!(matches!(
            extract(0, "x", "struct:Pose3d", "", &mut s),
            Err(WpilogProblem::UnknownStruct { .. })
        ));
    }
}
