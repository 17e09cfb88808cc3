//! The `.path` file's JSON, as serde reads it: field names and units as PathPlanner writes them
//! (degrees, waypoint-relative positions). Nothing here is checked beyond its JSON type; the
//! reader ([`super::read`]) validates and converts.
//!
//! Fields the reader does not use (`eventMarkers`, `folder`, `isLocked`, `linkedName`, a
//! zone's `name`, `useDefaultConstraints`, `reversed`) are not declared, so serde skips them
//! whatever they hold.

use serde::Deserialize;

/// Just the version, read before the rest so that another version's shape is reported as
/// its version and not as a missing field. Only a JSON object is taken (serde's derived
/// structs also take an array, by position, which no `.path` is).
#[derive(Debug)]
pub(super) struct Versioned {
    pub version: serde_json::Value,
}

impl<'de> Deserialize<'de> for Versioned {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Versioned;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a PathPlanner path (a JSON object)")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(
                self,
                mut map: A,
            ) -> Result<Versioned, A::Error> {
                let mut version = None;
                while let Some(key) = map.next_key::<String>()? {
                    if key == "version" {
                        version = Some(map.next_value()?);
                    } else {
                        map.next_value::<serde::de::IgnoredAny>()?;
                    }
                }
                let version = version.ok_or_else(|| serde::de::Error::missing_field("version"))?;
                Ok(Versioned { version })
            }
        }
        d.deserialize_map(Visitor)
    }
}

/// A `.path` file, version 2025.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct PathFile {
    pub waypoints: Vec<WaypointSpec>,
    #[serde(default)]
    pub rotation_targets: Vec<RotationTargetSpec>,
    #[serde(default)]
    pub constraint_zones: Vec<ConstraintZoneSpec>,
    #[serde(default)]
    pub point_towards_zones: Vec<PointTowardsSpec>,
    pub global_constraints: ConstraintsSpec,
    pub goal_end_state: StateSpec,
    pub ideal_starting_state: StateSpec,
}

/// A field point, m.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(expecting = "a point {\"x\": m, \"y\": m}")]
pub(super) struct PointSpec {
    pub x: f64,
    pub y: f64,
}

/// A waypoint: its anchor and the control points of the segments before and after it
/// (`null` at the ends).
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct WaypointSpec {
    pub anchor: PointSpec,
    pub prev_control: Option<PointSpec>,
    pub next_control: Option<PointSpec>,
}

/// A rotation the robot should have at a waypoint-relative position.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct RotationTargetSpec {
    pub waypoint_relative_pos: f64,
    pub rotation_degrees: f64,
}

/// Constraints between two waypoint-relative positions.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct ConstraintZoneSpec {
    pub min_waypoint_relative_pos: f64,
    pub max_waypoint_relative_pos: f64,
    pub constraints: ConstraintsSpec,
}

/// Between two waypoint-relative positions, face a field point (plus an offset).
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct PointTowardsSpec {
    pub field_position: PointSpec,
    pub rotation_offset: f64,
    pub min_waypoint_relative_pos: f64,
    pub max_waypoint_relative_pos: f64,
}

/// Kinematic limits as the file gives them: m/s, m/s², deg/s, deg/s², V.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "camelCase")]
pub(super) struct ConstraintsSpec {
    pub max_velocity: f64,
    pub max_acceleration: f64,
    pub max_angular_velocity: f64,
    pub max_angular_acceleration: f64,
    pub nominal_voltage: f64,
    pub unlimited: bool,
}

/// `idealStartingState` / `goalEndState`: m/s and degrees.
#[derive(Debug, Deserialize)]
pub(super) struct StateSpec {
    pub velocity: f64,
    pub rotation: f64,
}
