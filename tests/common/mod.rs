//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::f64::consts::PI;

use proptest::prelude::*;

/// One wheel of a `general` robot: position, rolling direction, roller angle (rad), radius.
#[derive(Debug, Clone)]
pub struct GenWheel {
    pub position: [f64; 2],
    pub direction: f64,
    pub roller: f64,
    pub radius: f64,
    /// Wheel-and-rotor inertia J_w, kg·m² (0: not written).
    pub inertia: f64,
}

/// YAML text of a `general` robot in radians.
pub fn general_yaml(wheels: &[GenWheel], body: Option<(f64, f64, f64)>) -> String {
    let mut s = String::from("model: general\nangle_unit: rad\n");
    if let Some((mass, inertia, eta)) = body {
        s += &format!("mass: {mass:?}\ninertia: {inertia:?}\nrolling_resistance: {eta:?}\n");
    }
    s += "wheels:\n";
    for w in wheels {
        let inertia = if w.inertia > 0.0 {
            format!(", inertia: {:?}", w.inertia)
        } else {
            String::new()
        };
        s += &format!(
            "  - {{radius: {:?}, position: [{:?}, {:?}], direction: {:?}, roller: {:?}{inertia}}}\n",
            w.radius, w.position[0], w.position[1], w.direction, w.roller
        );
    }
    s
}

pub fn wheel_strategy() -> impl Strategy<Value = GenWheel> {
    (
        -0.5..0.5f64,
        -0.5..0.5f64,
        -PI..PI,
        -1.2..1.2f64,
        0.02..0.2f64,
    )
        .prop_map(|(x, y, direction, roller, radius)| GenWheel {
            position: [x, y],
            direction,
            roller,
            radius,
            inertia: 0.0,
        })
}

/// A wheel with its own inertia, 1e-5 to 1e-2 kg·m².
pub fn inertial_wheel_strategy() -> impl Strategy<Value = GenWheel> {
    (wheel_strategy(), -5.0..-2.0f64).prop_map(|(mut w, log_j)| {
        w.inertia = 10f64.powf(log_j);
        w
    })
}

pub fn wheels_strategy() -> impl Strategy<Value = Vec<GenWheel>> {
    prop::collection::vec(wheel_strategy(), 3..=6)
}

/// Relative closeness with an absolute floor scaled by `scale`.
pub fn assert_close(got: f64, want: f64, scale: f64, what: &str) {
    let tol = 1e-9 * (scale + want.abs());
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, want {want} (|diff| {:e} > {tol:e})",
        (got - want).abs()
    );
}

/// Parses the output CSV of the converter into its header and rows.
pub fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
        .collect();
    (header, rows)
}

/// The binary, to be run in `dir` with `args`: the one way every test starts it.
pub fn command(dir: &std::path::Path, args: &[&str]) -> std::process::Command {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_omnidrive"));
    cmd.current_dir(dir).args(args);
    cmd
}

/// The repository's root, where `robots/` and `trajectories/` are.
pub fn root() -> &'static std::path::Path {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary in `dir` with `args`, feeding `stdin` (or nothing) to it.
pub fn omnidrive(
    dir: &std::path::Path,
    args: &[&str],
    stdin: Option<&[u8]>,
) -> std::process::Output {
    use std::io::Write;
    use std::process::Stdio;
    let mut child = command(dir, args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary starts");
    let mut pipe = child.stdin.take().expect("a stdin pipe");
    if let Some(bytes) = stdin {
        // A binary that refuses its arguments exits without reading: a closed pipe then.
        if let Err(e) = pipe.write_all(bytes) {
            assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "stdin: {e}");
        }
    }
    drop(pipe);
    child.wait_with_output().expect("the binary finishes")
}
