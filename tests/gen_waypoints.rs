//! `gen waypoints`, `gen line --angle` and the rate `gen` suggests, on the real binary.

mod common;

use common::{omnidrive, parse_csv, root, text};

fn generate(args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let out = omnidrive(root(), &[&["gen"], args].concat(), None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    parse_csv(&text(&out.stdout))
}

#[test]
fn waypoints_pass_through_every_pose_from_rest_to_rest() {
    let points = [[0.0, 0.0, 0.0], [1.0, 0.5, 3.0], [2.0, 0.0, -3.0]];
    let (header, rows) = generate(&[
        "waypoints",
        "--points",
        "0,0,0; 1,0.5,3; 2,0,-3",
        "--duration",
        "4",
        "--rate",
        "1000",
    ]);
    assert_eq!(header, ["t", "x", "y", "phi"]);
    assert_eq!(rows.len(), 4001);
    assert_eq!(rows[0][1..], points[0]);
    // The last heading is −3 reached the short way from 3: through π, 2π − 3.
    let last = &rows[4000];
    assert_eq!(last[1..3], [2.0, 0.0]);
    assert!(
        (last[3] - (std::f64::consts::TAU - 3.0)).abs() < 1e-12,
        "{last:?}"
    );
    // The middle pose is on the path (to the distance a 1 ms step moves).
    let near = rows
        .iter()
        .map(|r| (r[1] - 1.0).hypot(r[2] - 0.5).hypot(r[3] - 3.0))
        .fold(f64::INFINITY, f64::min);
    assert!(near < 5e-3, "{near}");
    // At rest at both ends, and the acceleration (second differences) continuous: no step
    // between neighbouring samples larger than a smooth path's.
    let dt = 1e-3;
    let speed = |a: &Vec<f64>, b: &Vec<f64>| (b[1] - a[1]).hypot(b[2] - a[2]) / dt;
    assert!(speed(&rows[0], &rows[1]) < 1e-5 && speed(&rows[3999], &rows[4000]) < 1e-5);
    let accel: Vec<f64> = rows
        .windows(3)
        .map(|w| (w[0][1] - 2.0 * w[1][1] + w[2][1]) / (dt * dt))
        .collect();
    let jump = accel
        .windows(2)
        .map(|a| (a[1] - a[0]).abs())
        .fold(0.0, f64::max);
    assert!(jump < 0.05, "largest change of ẍ between samples: {jump}");
}

#[test]
fn a_line_at_an_angle_and_round_rates_suggested() {
    let (_, rows) = generate(&[
        "line",
        "--length",
        "2",
        "--angle",
        "90",
        "--duration",
        "1",
        "--rate",
        "4",
    ]);
    let last = &rows[4];
    assert!(last[1].abs() < 1e-15 && last[2] == 2.0, "{last:?}");
    let out = omnidrive(
        root(),
        &["gen", "line", "--duration", "1.5", "--rate", "7"],
        None,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("choose a rate that does, such as 6 or 8 Hz"),
        "{}",
        text(&out.stderr)
    );
    for (args, says) in [
        (&["waypoints"][..], "gen waypoints needs --points"),
        (
            &["circle", "--points", "0,0,0;1,0,0"][..],
            "--points is for `gen waypoints`",
        ),
        (
            &["circle", "--angle", "3"][..],
            "--angle is the direction of `gen line`",
        ),
        (
            &["waypoints", "--points", "0,0,0;0,0,0"][..],
            "--points point 2: is the pose before it again",
        ),
    ] {
        let out = omnidrive(root(), &[&["gen"], args].concat(), None);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(
            text(&out.stderr).contains(says),
            "{args:?}: {}",
            text(&out.stderr)
        );
    }
}
