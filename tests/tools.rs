//! The tools beyond the document: odometry round trips, slip, motor limits and slowdown, and
//! the path generator — on the real binary.

mod common;

use std::fs;
use std::path::Path;
use std::process::Output;

use common::{parse_csv, retimed, root};

fn run(args: &[&str], stdin: Option<&[u8]>) -> Output {
    common::omnidrive(root(), args, stdin)
}

fn ok(args: &[&str], stdin: Option<&[u8]>) -> String {
    let out = run(args, stdin);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// Column `name` of a parsed CSV.
fn column(header: &[String], rows: &[Vec<f64>], name: &str) -> Vec<f64> {
    let k = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    rows.iter().map(|r| r[k]).collect()
}

/// max |f'''| estimated by third divided differences.
fn third_derivative_bound(t: &[f64], f: &[f64]) -> f64 {
    let dd = |a: usize, b: usize, g: &[f64]| (g[b] - g[a]) / (t[b] - t[a]);
    let d1: Vec<f64> = (0..t.len() - 1)
        .map(|i| (f[i + 1] - f[i]) / (t[i + 1] - t[i]))
        .collect();
    let d2: Vec<f64> = (0..d1.len() - 1)
        .map(|i| (d1[i + 1] - d1[i]) / (t[i + 2] - t[i]))
        .collect();
    let d3: Vec<f64> = (0..d2.len() - 1)
        .map(|i| (d2[i + 1] - d2[i]) / (t[i + 3] - t[i]))
        .collect();
    let _ = dd;
    // 6·f[t0..t3] = f'''(ξ).
    d3.iter().fold(0.0f64, |m, v| m.max(6.0 * v.abs()))
}

/// convert → odometry on every shipped robot × trajectory gives the path back within the
/// integration error. For twist input both directions use the same trapezoid rule on the same
/// rates, so the pose comes back to rounding. For pose input the wheel speeds carry the
/// three-point derivative, whose error is at most h²/6·M₃ inside and h²/3·M₃ at the ends
/// (M₃ = max|f'''|), and the trapezoid rule adds at most T·h²/12·M₃; so the heading error is at
/// most E_φ = M₃,φ·h²·(T/4 + h/3), and x, y also feel the heading error through the rotation of
/// the velocity: E_xy ≤ M₃,xy·h²·(T/4 + h/3) + T·max|v|·E_φ. M₃ is estimated from third
/// divided differences of the path and doubled for safety.
///
/// With the exact arc (odometry's default) the twist forms no longer share convert's rule:
/// the heading still comes back to rounding (both integrate the heading rate by the
/// trapezoid), and x, y differ by the two rules' quadrature errors, bounded by the same law.
#[test]
fn convert_then_odometry_gives_the_path_back() {
    for integrator in ["trapezoid", "exact"] {
        round_trip(integrator);
    }
}

fn round_trip(integrator: &str) {
    let mut worst = (0.0f64, String::new());
    for robot in ["kiwi", "omni4", "mecanum", "mixed"] {
        let robot_path = format!("robots/{robot}.yaml");
        for traj in [
            "s_curve",
            "strafe_twist",
            "spin",
            "arc_body_twist",
            "jittered_deg",
        ] {
            let traj_path = format!("trajectories/{traj}.csv");
            let mut args = vec![
                "convert",
                "--robot",
                &robot_path,
                &traj_path,
                "--emit",
                "state",
            ];
            if traj.ends_with("deg") {
                args.extend(["--heading-unit", "deg"]);
            }
            let converted = ok(&args, None);
            let (h, rows) = parse_csv(&converted);
            let (t, x, y, phi) = (
                column(&h, &rows, "t"),
                column(&h, &rows, "x"),
                column(&h, &rows, "y"),
                column(&h, &rows, "phi"),
            );
            let start = format!("{:?},{:?},{:?}", x[0], y[0], phi[0]);
            let back = ok(
                &[
                    "odometry",
                    "--robot",
                    &robot_path,
                    "--start",
                    &start,
                    "--integrator",
                    integrator,
                ],
                Some(converted.as_bytes()),
            );
            let (hb, rb) = parse_csv(&back);
            let (xb, yb, pb) = (
                column(&hb, &rb, "x"),
                column(&hb, &rb, "y"),
                column(&hb, &rb, "phi"),
            );
            let slip = column(&hb, &rb, "slip");
            let twist_form = traj.contains("twist");
            let (bound_phi, bound_xy) = if twist_form && integrator == "trapezoid" {
                (1e-9, 1e-9)
            } else {
                let step = t.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
                let span = t[t.len() - 1] - t[0];
                let law = step * step * (span / 4.0 + step / 3.0);
                let m = |f: &[f64]| 2.0 * third_derivative_bound(&t, f);
                let speed = column(&h, &rows, "dx")
                    .iter()
                    .zip(column(&h, &rows, "dy"))
                    .map(|(a, b)| a.hypot(b))
                    .fold(0.0, f64::max);
                let e_phi = if twist_form {
                    1e-9
                } else {
                    m(&phi) * law + 1e-12
                };
                (e_phi, m(&x).max(m(&y)) * law + span * speed * e_phi + 1e-12)
            };
            let e_phi = pb
                .iter()
                .zip(&phi)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let e_xy = xb
                .iter()
                .zip(&x)
                .zip(yb.iter().zip(&y))
                .map(|((a, b), (c, d))| (a - b).hypot(c - d))
                .fold(0.0, f64::max);
            assert!(
                e_phi <= bound_phi,
                "{robot} × {traj}: heading error {e_phi:e} > bound {bound_phi:e}"
            );
            assert!(
                e_xy <= bound_xy,
                "{robot} × {traj}: position error {e_xy:e} > bound {bound_xy:e}"
            );
            let omega_max = h
                .iter()
                .zip(0..)
                .filter(|(n, _)| n.starts_with("omega_"))
                .flat_map(|(_, k)| rows.iter().map(move |r| r[k].abs()))
                .fold(1.0f64, f64::max);
            let slip_max = slip.iter().fold(0.0f64, |m, s| m.max(*s));
            assert!(
                slip_max <= 1e-9 * omega_max,
                "{robot} × {traj}: slip {slip_max:e} for consistent wheels"
            );
            if e_xy > worst.0 {
                worst = (e_xy, format!("{robot} × {traj}"));
            }
        }
    }
    eprintln!(
        "{integrator}: worst round-trip position error {:e} m ({})",
        worst.0, worst.1
    );
}

#[test]
fn slip_shows_a_wheel_that_turns_ten_percent_too_fast() {
    for robot in ["omni4", "mecanum", "mixed"] {
        let robot_path = format!("robots/{robot}.yaml");
        let converted = ok(
            &[
                "convert",
                "--robot",
                &robot_path,
                "trajectories/s_curve.csv",
            ],
            None,
        );
        let (h, rows) = parse_csv(&converted);
        // The last wheel: in `mixed` only the two omni wheels share a redundant direction
        // (their rows of J₀ are equal), so an error of a mecanum wheel there is unobservable.
        let k = h.iter().rposition(|n| n.starts_with("omega_")).unwrap();
        let mut text = h.join(",") + "\n";
        let mut omega_max = 0.0f64;
        for r in &rows {
            let mut r = r.clone();
            omega_max = omega_max.max(r[k].abs());
            r[k] *= 1.1;
            text += &(r
                .iter()
                .map(|v| format!("{v:?}"))
                .collect::<Vec<_>>()
                .join(",")
                + "\n");
        }
        let back = ok(&["odometry", "--robot", &robot_path], Some(text.as_bytes()));
        let (hb, rb) = parse_csv(&back);
        let slip = column(&hb, &rb, "slip").into_iter().fold(0.0f64, f64::max);
        assert!(
            slip > 0.01 * omega_max,
            "{robot}: slip {slip} with one wheel 10 % off (max ω {omega_max})"
        );
    }
}

/// The mecanum robot with motor limits, for the slowdown tests.
fn limited_robot(dir: &Path, max_speed: f64, max_torque: f64) -> String {
    let text = fs::read_to_string(root().join("robots/mecanum.yaml")).unwrap();
    let text = text.replace(
        "inertia: 4.0e-4}",
        &format!("inertia: 4.0e-4, max_speed: {max_speed:?}, max_torque: {max_torque:?}}}"),
    );
    let path = dir.join("limited.yaml");
    fs::write(&path, text).unwrap();
    path.display().to_string()
}

/// t → k·t in a pose file.
/// The largest ratio of a peak to its limit over all wheels.
fn worst_ratio(robot: &str, path: &str, max_speed: f64, max_torque: f64) -> f64 {
    let out = ok(&["convert", "--robot", robot, "-"], Some(path.as_bytes()));
    let (h, rows) = parse_csv(&out);
    let mut worst = 0.0f64;
    for (k, name) in h.iter().enumerate() {
        let limit = if name.starts_with("omega_") {
            max_speed
        } else if name.starts_with("torque_") {
            max_torque
        } else {
            continue;
        };
        for r in &rows {
            worst = worst.max(r[k].abs() / limit);
        }
    }
    worst
}

#[test]
fn slowdown_is_the_least_retiming_that_meets_every_limit() {
    let dir = tempfile::tempdir().unwrap();
    let path = ok(
        &[
            "gen",
            "lemniscate",
            "--radius",
            "1.2",
            "--duration",
            "6",
            "--rate",
            "50",
            "--heading",
            "tangent",
        ],
        None,
    );
    fs::write(dir.path().join("eight.csv"), &path).unwrap();
    let eight = dir.path().join("eight.csv").display().to_string();
    for (max_speed, max_torque) in [(20.0, 50.0), (200.0, 0.8), (25.0, 1.0)] {
        let robot = limited_robot(dir.path(), max_speed, max_torque);
        let out = run(&["check", "--robot", &robot, &eight, "--json"], None);
        assert_eq!(out.status.code(), Some(3), "limits should be exceeded");
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(report["within_limits"], false);
        let k = report["slowdown"].as_f64().expect("a slowdown");
        assert!(k > 1.0);
        let at_k = worst_ratio(&robot, &retimed(&path, k), max_speed, max_torque);
        assert!(
            (1.0 - 1e-6..=1.0 + 1e-9).contains(&at_k),
            "limits {max_speed}/{max_torque}: worst ratio {at_k} at k = {k}"
        );
        let faster = worst_ratio(&robot, &retimed(&path, 0.999 * k), max_speed, max_torque);
        assert!(
            faster > 1.0,
            "0.999·k = {} stays within limits ({faster})",
            0.999 * k
        );
        let slower = retimed(&path, k * 1.0001);
        fs::write(dir.path().join("slow.csv"), slower).unwrap();
        let out = run(
            &[
                "check",
                "--robot",
                &robot,
                &dir.path().join("slow.csv").display().to_string(),
                "--json",
            ],
            None,
        );
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
    }
}

#[test]
fn no_slowdown_helps_when_rolling_resistance_exceeds_a_torque_limit() {
    let dir = tempfile::tempdir().unwrap();
    // Rolling torque per wheel is M·g·η/N = 22·9.80665·0.002/4 ≈ 0.108 N·m.
    let robot = limited_robot(dir.path(), 1000.0, 0.1);
    let out = run(
        &[
            "check",
            "--robot",
            &robot,
            "trajectories/s_curve.csv",
            "--json",
        ],
        None,
    );
    assert_eq!(out.status.code(), Some(3));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(report["slowdown"].is_null(), "{report}");
    assert_eq!(report["wheels"].as_array().unwrap().len(), 4);
    let text = ok(
        &[
            "check",
            "--robot",
            "robots/mecanum.yaml",
            "trajectories/s_curve.csv",
        ],
        None,
    );
    assert!(text.contains("every wheel within its limits"), "{text}");
}

#[test]
fn generated_shapes_are_exact_and_rest_at_both_ends() {
    let parse = |args: &[&str]| parse_csv(&ok(args, None)).1;
    let line = parse(&[
        "gen",
        "line",
        "--length",
        "3",
        "--duration",
        "5",
        "--rate",
        "40",
    ]);
    assert_eq!(line.len(), 201);
    assert_eq!((line[0][1], line[200][1], line[200][0]), (0.0, 3.0, 5.0));
    assert!(line.iter().all(|r| r[2] == 0.0 && r[3] == 0.0));
    let circle = parse(&["gen", "circle", "--radius", "0.7", "--heading", "tangent"]);
    for r in &circle {
        assert!(
            (r[1].hypot(r[2] - 0.7) - 0.7).abs() < 1e-12,
            "off the circle: {r:?}"
        );
    }
    assert!((circle.last().unwrap()[3] - std::f64::consts::TAU).abs() < 1e-12);
    let eight = parse(&[
        "gen",
        "lemniscate",
        "--radius",
        "1.5",
        "--heading",
        "tangent",
    ]);
    for r in &eight {
        let (x, y) = (r[1], r[2]);
        assert!(
            (y * y - x * x * (1.0 - x * x / 2.25)).abs() < 1e-12,
            "off the lemniscate: {r:?}"
        );
    }
    let steps: Vec<f64> = eight
        .windows(2)
        .map(|w| (w[1][3] - w[0][3]).abs())
        .collect();
    assert!(
        steps.iter().all(|s| *s < 0.5),
        "tangent heading is not unwrapped"
    );
    let spin = parse(&[
        "gen",
        "spin",
        "--turns",
        "-2",
        "--duration",
        "4",
        "--rate",
        "25",
    ]);
    assert!((spin.last().unwrap()[3] + 2.0 * std::f64::consts::TAU).abs() < 1e-12);
    // Rest at both ends, and convert accepts every shape.
    for shape in ["line", "circle", "lemniscate", "spin"] {
        let path = ok(
            &["gen", shape, "--heading", "tangent", "--rate", "100"],
            None,
        );
        assert_eq!(
            path,
            ok(
                &["gen", shape, "--heading", "tangent", "--rate", "100"],
                None
            ),
            "not deterministic"
        );
        let out = ok(
            &["convert", "--robot", "robots/kiwi.yaml", "--emit", "state"],
            Some(path.as_bytes()),
        );
        let (h, rows) = parse_csv(&out);
        let speed = |r: &Vec<f64>| {
            ["dx", "dy", "dphi"]
                .iter()
                .map(|c| r[h.iter().position(|n| n == c).unwrap()].abs())
                .fold(0.0, f64::max)
        };
        let peak = rows.iter().map(speed).fold(0.0, f64::max);
        for r in [&rows[0], &rows[rows.len() - 1]] {
            assert!(
                speed(r) < 1e-3 * peak,
                "{shape}: not at rest at an end: {} vs peak {peak}",
                speed(r)
            );
        }
    }
}

#[test]
fn plot_draws_one_labelled_line_per_wheel_and_panel() {
    let dir = tempfile::tempdir().unwrap();
    let wheels = dir.path().join("wheels.csv");
    let svg = dir.path().join("wheels.svg");
    let (w, s) = (wheels.display().to_string(), svg.display().to_string());
    ok(
        &[
            "convert",
            "--robot",
            "robots/mecanum.yaml",
            "trajectories/s_curve.csv",
            "--emit",
            "state",
            "-o",
            &w,
        ],
        None,
    );
    ok(&["plot", &w, "-o", &s], None);
    let text = fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    for label in [
        "time t [s]",
        "wheel speed ω [rad/s]",
        "wheel torque T [N·m]",
        "x [m]",
        "y [m]",
        "Path in the plane",
    ] {
        assert!(text.contains(label), "no {label}");
    }
    // tab10 colours of the four wheels: at least a data line and a legend line in each of two
    // panels (dashed lines are drawn dash by dash).
    for (name, colour) in [
        ("fl", "#1F77B4"),
        ("fr", "#FF7F0E"),
        ("rl", "#2CA02C"),
        ("rr", "#D62728"),
    ] {
        let coloured = text
            .split("<polyline")
            .filter(|p| p.split('>').next().unwrap().contains(colour))
            .count();
        assert!(coloured >= 4, "{name}: {coloured} lines in {colour}");
        assert_eq!(
            text.matches(&format!("\n{name}\n</text>")).count(),
            2,
            "legend entries for {name}"
        );
    }
    // Without --emit state there is no path panel; without mass no torque panel.
    ok(
        &[
            "convert",
            "--robot",
            "robots/mecanum.yaml",
            "trajectories/s_curve.csv",
            "-o",
            &w,
        ],
        None,
    );
    let two = ok(&["plot", &w], None);
    assert!(two.contains("wheel torque") && !two.contains("Path in the plane"));
}

#[test]
fn plot_keeps_identical_curves_and_spikes_visible_and_draws_the_limits() {
    let dir = tempfile::tempdir().unwrap();
    let (path, svg) = (dir.path().join("w.csv"), dir.path().join("p.svg"));
    // Identical curves (fl = rl), and one spike among 100 000 rows.
    let mut csv = String::from("t,omega_fl,omega_rl,torque_fl,torque_rl,current_fl,current_rl\n");
    for k in 0..100_000 {
        let v = if k == 54_321 {
            99.0
        } else {
            (k as f64 * 1e-4).sin()
        };
        csv += &format!("{},{v},{v},0,0,1,1\n", k as f64 * 1e-3);
    }
    fs::write(&path, csv).unwrap();
    let dc = root().join("robots/omni4_dc.yaml");
    let out = common::omnidrive(
        dir.path(),
        &[
            "plot",
            path.to_str().unwrap(),
            "--robot",
            dc.to_str().unwrap(),
            "-o",
            svg.to_str().unwrap(),
        ],
        None,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = fs::read_to_string(&svg).unwrap();
    // The second wheel is dashed: its colour shows in many short pieces over the first.
    let orange = text.matches("#FF7F0E").count();
    assert!(orange > 20, "{orange} pieces of the dashed line");
    // The spike is drawn: the speed axis reaches 99.
    assert!(
        text.contains("\n90.0\n"),
        "the speed axis reaches the spike of 99"
    );
    // A panel for currents, and the battery-less current panel has no limit; no voltage panel.
    assert!(text.contains("Motor currents") && !text.contains("Motor voltages"));
}
