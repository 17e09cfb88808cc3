//! The reader's tests: against PathPlannerLib's own numbers ([`fixtures`]), on bad input
//! ([`bad_input`]) and the geometry as properties ([`properties`]).

mod bad_input;
mod fixtures;
mod properties;

use super::*;

/// A file of the repository, by its path from the root.
fn file(relative: &str) -> Vec<u8> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(relative);
    std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `a` wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(std::f64::consts::TAU);
    if w > std::f64::consts::PI {
        w - std::f64::consts::TAU
    } else {
        w
    }
}

/// Waypoints as (prevControl, anchor, nextControl), `None` for a null control point.
type Waypoints = [Waypoint];

/// One waypoint as (prevControl, anchor, nextControl).
type Waypoint = (Option<[f64; 2]>, [f64; 2], Option<[f64; 2]>);

/// A path document: waypoints as (prev, anchor, next) with `None` at the ends, the starting
/// and goal rotations (deg), and rotation targets (position, deg).
fn doc(
    waypoints: &Waypoints,
    start_deg: f64,
    goal_deg: f64,
    targets: &[(f64, f64)],
) -> serde_json::Value {
    let pt = |p: Option<[f64; 2]>| match p {
        Some([x, y]) => serde_json::json!({"x": x, "y": y}),
        None => serde_json::Value::Null,
    };
    serde_json::json!({
        "version": "2025.0",
        "waypoints": waypoints.iter().map(|(p, a, n)| serde_json::json!({
            "anchor": pt(Some(*a)), "prevControl": pt(*p), "nextControl": pt(*n),
            "isLocked": false, "linkedName": null
        })).collect::<Vec<_>>(),
        "rotationTargets": targets.iter().map(|(p, d)| serde_json::json!({
            "waypointRelativePos": p, "rotationDegrees": d
        })).collect::<Vec<_>>(),
        "constraintZones": [],
        "pointTowardsZones": [],
        "eventMarkers": [],
        "globalConstraints": {
            "maxVelocity": 4.0, "maxAcceleration": 3.0, "maxAngularVelocity": 540.0,
            "maxAngularAcceleration": 720.0, "nominalVoltage": 12.0, "unlimited": false
        },
        "goalEndState": {"velocity": 0.0, "rotation": goal_deg},
        "reversed": false,
        "folder": null,
        "idealStartingState": {"velocity": 0.0, "rotation": start_deg},
        "useDefaultConstraints": false
    })
}

/// `doc` read.
fn read_doc(doc: &serde_json::Value) -> Result<Path> {
    read(serde_json::to_string_pretty(doc).unwrap().as_bytes())
}
