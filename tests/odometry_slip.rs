//! `odometry --emit slip` and the warning that names a wheel: a mecanum log made from a known
//! motion, clean and with one wheel's sign flipped.

mod common;

use std::fs;

use common::{flipped, omnidrive, parse_csv, root, text, wheel_log};

fn mecanum() -> String {
    root().join("robots/mecanum.yaml").display().to_string()
}

#[test]
fn an_inverted_wheel_is_named_and_its_flip_explains_the_log() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let clean = wheel_log(d);
    let robot = mecanum();
    let odometry = |file: &str| {
        let args = [
            "odometry", "--robot", &robot, file, "--emit", "slip", "-o", "odo.csv",
        ];
        let out = omnidrive(d, &args, None);
        assert!(out.status.success(), "{}", text(&out.stderr));
        let (header, rows) = parse_csv(&fs::read_to_string(d.join("odo.csv")).unwrap());
        (text(&out.stderr), header, rows)
    };
    let (err, header, rows) = odometry("wheels.csv");
    assert_eq!(err, "", "a clean log warns of nothing");
    let wheels = ["fl", "fr", "rl", "rr"];
    let want: Vec<String> = ["t", "x", "y", "phi", "dx", "dy", "dphi", "slip"]
        .iter()
        .map(|c| c.to_string())
        .chain(wheels.iter().map(|w| format!("slip_{w}")))
        .collect();
    assert_eq!(header, want);
    assert!(rows.iter().all(|r| r[7] < 1e-9), "no slip in a clean log");
    for name in wheels {
        fs::write(
            d.join("flipped.csv"),
            flipped(&clean, &format!("omega_{name}")),
        )
        .unwrap();
        let (err, _, rows) = odometry("flipped.csv");
        let says = format!("with wheel '{name}''s sign flipped it would be ");
        assert!(err.contains(&says), "{name}: {err}");
        assert!(err.contains("flipping it explains the log"), "{err}");
        assert_eq!(err.matches("warning").count(), 1, "{err}");
        // The total is the norm of the per-wheel residuals, row by row.
        for r in &rows {
            let norm = r[8..12].iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((norm - r[7]).abs() <= 1e-9 * (1.0 + r[7]), "{r:?}");
        }
        assert!(rows.iter().any(|r| r[7] > 1.0), "{name}: the flip slips");
    }
}
