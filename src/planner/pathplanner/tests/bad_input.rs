//! Bad `.path` files: each refused with where (the JSON path, the line and column when the
//! parser knows them) and what, never a panic.

use super::*;

fn line() -> serde_json::Value {
    doc(
        &[
            (None, [1.0, 1.0], Some([2.0, 1.0])),
            (Some([3.0, 1.0]), [4.0, 1.0], Some([5.0, 1.5])),
            (Some([6.0, 2.0]), [7.0, 2.0], None),
        ],
        0.0,
        90.0,
        &[(0.5, 45.0)],
    )
}

/// The message reading `doc` gives.
fn message(doc: &serde_json::Value) -> String {
    read_doc(doc).unwrap_err().to_string()
}

/// The problem and its place reading `doc` gives.
fn problem(doc: &serde_json::Value) -> (String, PlannerProblem) {
    match read_doc(doc).unwrap_err() {
        Error::Planner { file, at, problem } => {
            assert_eq!(file, PlannerFile::PathPlanner);
            (at.path, problem)
        }
        other => panic!("not a planner error: {other}"),
    }
}

#[test]
fn the_base_document_reads() {
    let path = read_doc(&line()).unwrap();
    assert_eq!(path.waypoints, vec![[1.0, 1.0], [4.0, 1.0], [7.0, 2.0]]);
    assert!(path.points.len() > 20);
}

#[test]
fn malformed_json_is_located_by_line_and_column() {
    let text = "{\n  \"version\": \"2025.0\",\n  \"waypoints\": [\n    {\"anchor\": {\"x\": 1.0,, \
                \"y\": 2}}\n  ]\n}";
    let e = read(text.as_bytes()).unwrap_err().to_string();
    assert_eq!(
        e,
        "PathPlanner path: waypoints (line 4, column 26): not valid JSON: key must be a string"
    );
    let e = read(b"{\"version\": \"2025.0\"").unwrap_err().to_string();
    assert_eq!(
        e,
        "PathPlanner path: line 1, column 20: not valid JSON: EOF while parsing an object"
    );
}

#[test]
fn a_nan_or_infinite_coordinate_is_not_json_and_is_located() {
    // JSON has no NaN or infinity; the parser refuses them, and numbers beyond a double.
    for bad in ["NaN", "Infinity", "-Infinity", "1e400"] {
        let text = serde_json::to_string_pretty(&line()).unwrap().replacen(
            "\"x\": 2.0",
            &format!("\"x\": {bad}"),
            1,
        );
        let e = read(text.as_bytes()).unwrap_err().to_string();
        assert!(e.starts_with("PathPlanner path: "), "{e}");
        assert!(e.contains("line ") && e.contains("column "), "{e}");
    }
}

#[test]
fn a_missing_or_mistyped_field_is_named_by_its_path() {
    let mut d = line();
    d["waypoints"][2]["anchor"]
        .as_object_mut()
        .unwrap()
        .remove("x");
    let e = message(&d);
    assert!(
        e.starts_with("PathPlanner path: waypoints[2].anchor (line "),
        "{e}"
    );
    assert!(e.ends_with("missing field `x`"), "{e}");

    let mut d = line();
    d["waypoints"][1]["nextControl"]["x"] = serde_json::json!("far");
    let e = message(&d);
    assert!(
        e.starts_with("PathPlanner path: waypoints[1].nextControl.x (line "),
        "{e}"
    );
    assert!(
        e.ends_with("invalid type: string \"far\", expected f64"),
        "{e}"
    );

    let mut d = line();
    d["globalConstraints"]
        .as_object_mut()
        .unwrap()
        .remove("nominalVoltage");
    assert!(message(&d).contains("globalConstraints"));
    assert!(message(&d).ends_with("missing field `nominalVoltage`"));
}

#[test]
fn another_version_is_refused_by_its_version() {
    for (v, shown) in [
        (serde_json::json!("2024.0"), "2024.0"),
        (serde_json::json!(1.0), "1.0"),
    ] {
        // Without its waypoints too: the version is what is wrong.
        let d = serde_json::json!({"version": v});
        assert_eq!(
            problem(&d),
            (
                "version".to_string(),
                PlannerProblem::Version {
                    found: shown.to_string(),
                    expected: "2025.x"
                }
            )
        );
    }
    let mut d = line();
    d["version"] = serde_json::json!("2025.1");
    assert!(read_doc(&d).is_ok(), "PathPlannerLib reads any 2025.x");
}

#[test]
fn a_document_of_the_wrong_shape_says_what_was_expected() {
    assert_eq!(
        message(&serde_json::json!([1, 2])),
        "PathPlanner path: line 1: invalid type: sequence, expected a PathPlanner path (a JSON \
         object)"
    );
    let mut d = line();
    d["waypoints"][0]["anchor"] = serde_json::json!("here");
    assert!(
        message(&d)
            .ends_with("invalid type: string \"here\", expected a point {\"x\": m, \"y\": m}"),
        "{}",
        message(&d)
    );
}

#[test]
fn one_waypoint_is_too_few() {
    let d = doc(&[(None, [1.0, 1.0], None)], 0.0, 0.0, &[]);
    assert_eq!(
        problem(&d),
        (
            "waypoints".to_string(),
            PlannerProblem::PathPlanner(PathPlannerProblem::TooFewWaypoints { found: 1 })
        )
    );
    assert_eq!(
        message(&d),
        "PathPlanner path: waypoints: a path needs at least two waypoints, this one has 1"
    );
}

#[test]
fn a_missing_control_point_is_named() {
    let mut d = line();
    d["waypoints"][1]["prevControl"] = serde_json::Value::Null;
    assert_eq!(
        problem(&d),
        (
            "waypoints[1].prevControl".to_string(),
            PlannerProblem::PathPlanner(PathPlannerProblem::MissingControl)
        )
    );
}

#[test]
fn a_coordinate_at_the_limit_is_taken() {
    let mut d = line();
    d["waypoints"][2]["prevControl"]["y"] = serde_json::json!(-MAX_COORDINATE);
    assert!(read_doc(&d).is_ok());
}

#[test]
fn a_zone_of_one_position_is_taken() {
    let mut d = line();
    d["pointTowardsZones"] = serde_json::json!([{
        "fieldPosition": {"x": 0.0, "y": 5.5}, "rotationOffset": 0.0,
        "minWaypointRelativePos": 1.0, "maxWaypointRelativePos": 1.0, "name": "speaker"
    }]);
    assert!(read_doc(&d).is_ok());
}

#[test]
fn a_coordinate_too_far_away_is_refused_before_sampling() {
    let mut d = line();
    d["waypoints"][2]["prevControl"]["y"] = serde_json::json!(-1e15);
    assert_eq!(
        problem(&d),
        (
            "waypoints[2].prevControl.y".to_string(),
            PlannerProblem::PathPlanner(PathPlannerProblem::TooFar {
                value: -1e15,
                limit: MAX_COORDINATE
            })
        )
    );
}

#[test]
fn a_limit_must_be_positive_unless_unlimited() {
    for (field, value) in [
        ("maxVelocity", 0.0),
        ("maxAcceleration", -3.0),
        ("maxAngularVelocity", 0.0),
        ("maxAngularAcceleration", -1.0),
        ("nominalVoltage", 0.0),
    ] {
        let mut d = line();
        d["globalConstraints"][field] = serde_json::json!(value);
        assert_eq!(
            problem(&d),
            (
                format!("globalConstraints.{field}"),
                PlannerProblem::PathPlanner(PathPlannerProblem::NotPositive { value })
            )
        );
    }
    // Unlimited: the limits are not used (PathPlannerLib makes them infinite) but the
    // voltage is.
    let mut d = line();
    d["globalConstraints"]["unlimited"] = serde_json::json!(true);
    d["globalConstraints"]["maxVelocity"] = serde_json::json!(0.0);
    let path = read_doc(&d).unwrap();
    for c in [path.global, path.points[3].constraints] {
        assert_eq!(
            [
                c.max_velocity,
                c.max_acceleration,
                c.max_angular_velocity,
                c.max_angular_acceleration
            ],
            [f64::INFINITY; 4]
        );
        assert_eq!(c.nominal_voltage, 12.0);
        assert!(c.unlimited);
    }

    let mut d = line();
    d["constraintZones"] = serde_json::json!([{
        "name": "slow", "minWaypointRelativePos": 0.5, "maxWaypointRelativePos": 1.0,
        "constraints": {"maxVelocity": 1.0, "maxAcceleration": 1.0, "maxAngularVelocity": 90.0,
            "maxAngularAcceleration": -90.0, "nominalVoltage": 12.0, "unlimited": false}
    }]);
    assert_eq!(
        message(&d),
        "PathPlanner path: constraintZones[0].constraints.maxAngularAcceleration: is -90; it \
         must be positive"
    );
}

#[test]
fn a_negative_end_speed_is_refused() {
    let mut d = line();
    d["goalEndState"]["velocity"] = serde_json::json!(-0.5);
    assert_eq!(
        message(&d),
        "PathPlanner path: goalEndState.velocity: is -0.5; a speed must not be negative"
    );
}

#[test]
fn positions_off_the_path_and_backwards_zones_are_refused() {
    let mut d = line();
    d["rotationTargets"][0]["waypointRelativePos"] = serde_json::json!(2.5);
    assert_eq!(
        message(&d),
        "PathPlanner path: rotationTargets[0].waypointRelativePos: is 2.5; a waypoint-relative \
         position must lie on the path, from 0 to 2"
    );
    let mut d = line();
    d["pointTowardsZones"] = serde_json::json!([{
        "fieldPosition": {"x": 0.0, "y": 5.5}, "rotationOffset": 0.0,
        "minWaypointRelativePos": 1.5, "maxWaypointRelativePos": 0.5, "name": "speaker"
    }]);
    assert_eq!(
        problem(&d),
        (
            "pointTowardsZones[0]".to_string(),
            PlannerProblem::PathPlanner(PathPlannerProblem::ZoneBackwards { from: 1.5, to: 0.5 })
        )
    );
}

#[test]
fn ignored_fields_may_hold_anything() {
    let mut d = line();
    d["eventMarkers"] = serde_json::json!([{"name": "x", "command": {"type": "weird"}}]);
    d["folder"] = serde_json::json!({"any": [1, 2]});
    d["reversed"] = serde_json::json!(true);
    d["useDefaultConstraints"] = serde_json::json!(true);
    d["waypoints"][0]["prevControl"] = serde_json::json!({"x": 1e300, "y": 0.0});
    assert_eq!(read_doc(&d).unwrap(), read_doc(&line()).unwrap());
}

#[test]
fn no_bytes_make_it_panic() {
    // Every prefix of a real file: an error or a path, never a panic.
    let text = serde_json::to_string_pretty(&line()).unwrap();
    for end in (0..text.len()).step_by(7) {
        let _ = read(&text.as_bytes()[..end]);
    }
    assert!(read(text.as_bytes()).is_ok());
}
