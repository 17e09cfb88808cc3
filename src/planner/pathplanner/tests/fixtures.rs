//! The reader against PathPlannerLib's own numbers: the fixtures
//! `scripts/pathplanner_fixture.py` made with robotpy-pathplannerlib 2026.1.2 (`NAME.csv`) and
//! with PathPlannerLib's Java code (`NAME.upstream.csv`).

use super::*;

/// The fixtures: the `.path` (under `tests/data/pathplanner/` unless it says where) and the
/// CSV PathPlannerLib's Python port made of it.
const FIXTURES: [(&str, &str); 8] = [
    ("straight", "tests/data/pathplanner/straight.path"),
    ("s_curve", "tests/data/pathplanner/s_curve.path"),
    (
        "rotation_targets",
        "tests/data/pathplanner/rotation_targets.path",
    ),
    ("point_towards", "tests/data/pathplanner/point_towards.path"),
    (
        "constraint_zones",
        "tests/data/pathplanner/constraint_zones.path",
    ),
    (
        "degenerate_controls",
        "tests/data/pathplanner/degenerate_controls.path",
    ),
    ("long_line", "tests/data/pathplanner/long_line.path"),
    (
        "frc_mecanum_example",
        "trajectories/frc_mecanum_example.path",
    ),
];

/// One row of a fixture: x, y, rotation (rad, wrapped), distance, waypoint position, the
/// constraints' five numbers (SI, rad) and `unlimited`.
struct Row {
    x: f64,
    y: f64,
    rotation: f64,
    distance: f64,
    waypoint_pos: f64,
    limits: [f64; 5],
    unlimited: bool,
}

/// The fixture `tests/data/pathplanner/{name}.csv`.
fn fixture(name: &str) -> Vec<Row> {
    let text = String::from_utf8(file(&format!("tests/data/pathplanner/{name}.csv"))).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('x'))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
            Row {
                x: v[0],
                y: v[1],
                rotation: v[2],
                distance: v[3],
                waypoint_pos: v[4],
                limits: [v[5], v[6], v[7], v[8], v[9]],
                unlimited: v[10] == 1.0,
            }
        })
        .collect()
}

fn limits(c: &Constraints) -> [f64; 5] {
    [
        c.max_velocity,
        c.max_acceleration,
        c.max_angular_velocity,
        c.max_angular_acceleration,
        c.nominal_voltage,
    ]
}

/// The worst differences of `path` from the fixture `rows`: position (m), heading (rad),
/// distance (m), waypoint position, constraints (relative). Panics unless the counts agree.
fn differences(name: &str, path: &Path, rows: &[Row]) -> [f64; 5] {
    assert_eq!(path.points.len(), rows.len(), "{name}: point count");
    let mut worst = [0.0f64; 5];
    for (i, (p, r)) in path.points.iter().zip(rows).enumerate() {
        assert_eq!(p.constraints.unlimited, r.unlimited, "{name} point {i}");
        let d = [
            (p.x - r.x).hypot(p.y - r.y),
            wrap(p.heading - r.rotation).abs(),
            (p.distance - r.distance).abs(),
            (p.waypoint_pos - r.waypoint_pos).abs(),
            limits(&p.constraints)
                .iter()
                .zip(r.limits)
                .map(|(a, b)| {
                    if *a == b {
                        0.0
                    } else if a.is_infinite() || b.is_infinite() {
                        // Unlimited on one side only (their quotient would be NaN, which
                        // a max passes over).
                        f64::INFINITY
                    } else {
                        ((a - b) / b).abs()
                    }
                })
                .fold(0.0, f64::max),
        ];
        for k in 0..5 {
            worst[k] = worst[k].max(d[k]);
        }
    }
    worst
}

/// The worst differences over all fixtures, reading as `dialect` and comparing with the
/// fixtures named `{name}{suffix}`.
fn worst_over_fixtures(dialect: Dialect, suffix: &str) -> [f64; 5] {
    let mut worst = [0.0f64; 5];
    for (name, path_file) in FIXTURES {
        let path = read_as(&file(path_file), dialect).unwrap();
        let d = differences(name, &path, &fixture(&format!("{name}{suffix}")));
        println!("{name}{suffix}: {} points, worst {d:?}", path.points.len());
        for k in 0..5 {
            worst[k] = worst[k].max(d[k]);
        }
    }
    println!(
        "all fixtures {dialect:?}: position {:e} m, heading {:e} rad, distance {:e} m, \
         waypoint pos {:e}, constraints {:e} (relative)",
        worst[0], worst[1], worst[2], worst[3], worst[4]
    );
    worst
}

/// The same arithmetic in the same order: positions, distances and waypoint positions are
/// PathPlannerLib's to the bit or nearly; headings pass through sin, cos and atan2, where a
/// libm may round differently in the last place.
fn assert_close(worst: [f64; 5]) {
    assert!(worst[0] <= 1e-12, "position {:e}", worst[0]);
    assert!(worst[1] <= 1e-14, "heading {:e}", worst[1]);
    assert!(worst[2] <= 1e-12, "distance {:e}", worst[2]);
    assert!(worst[3] <= 1e-15, "waypoint position {:e}", worst[3]);
    assert!(worst[4] <= 1e-15, "constraints {:e}", worst[4]);
}

#[test]
fn the_python_dialect_gives_the_python_ports_points_and_rotations() {
    assert_close(worst_over_fixtures(Dialect::Python, ""));
}

#[test]
fn the_reader_gives_the_java_codes_points_and_rotations() {
    assert_close(worst_over_fixtures(Dialect::Upstream, ".upstream"));
}

#[test]
fn upstream_and_python_agree_except_where_the_python_port_differs() {
    for (name, path_file) in FIXTURES {
        let bytes = file(path_file);
        let up = read(&bytes).unwrap();
        let py = read_as(&bytes, Dialect::Python).unwrap();
        match name {
            // The long segment's last step is too long: Python stops at the corrected
            // point, 0.59 m short; upstream walks on to the last waypoint.
            "long_line" => {
                let (u, p) = (up.points.last().unwrap(), py.points.last().unwrap());
                assert_eq!([u.x, u.y], [16.0, 0.5]);
                assert!((16.0 - p.x) > 0.5, "{}", p.x);
                // Before the end the walks are the same.
                let xy =
                    |p: &Path| -> Vec<[f64; 2]> { p.points.iter().map(|q| [q.x, q.y]).collect() };
                let same = py.points.len() - 1;
                assert_eq!(xy(&up)[..same], xy(&py)[..same]);
                println!(
                    "long_line: upstream ends at {}, {} points; Python at {}, {} points",
                    u.x,
                    up.points.len(),
                    p.x,
                    py.points.len()
                );
            }
            // The sharp corners: Python revisits the points it added and adds more.
            "degenerate_controls" => {
                println!(
                    "degenerate_controls: upstream {} points, Python {}",
                    up.points.len(),
                    py.points.len()
                );
                assert!(up.points.len() < py.points.len());
            }
            _ => assert!(up == py, "{name}"),
        }
    }
}

#[test]
fn the_shipped_example_is_an_frc_path() {
    let path = read(&file("trajectories/frc_mecanum_example.path")).unwrap();
    // On a 2025 FRC field (16.54 m × 8.07 m), 0.4 m from its walls (a robot's half width).
    for p in &path.points {
        assert!(
            (0.4..=16.14).contains(&p.x) && (0.4..=7.67).contains(&p.y),
            "{}, {}",
            p.x,
            p.y
        );
    }
    assert_eq!(path.global.max_velocity, 4.0);
    assert_eq!(path.global.max_acceleration, 3.0);
    assert_eq!(path.zones.len(), 1);
    let end = path.points.last().unwrap();
    // 180° → 150° → 60° → −54°, each leg the short way round: −234° in all, continuously
    // (not the +126° of the ends alone).
    let turned = end.heading - path.points[0].heading;
    assert!(
        (turned.to_degrees() + 234.0).abs() < 1e-9,
        "{}",
        turned.to_degrees()
    );
    assert!((6.9..7.1).contains(&end.distance), "{}", end.distance);
}
