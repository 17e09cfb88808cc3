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

/// The shipped trajectories (under `trajectories/`): every form, uniform and jittered grids.
pub const TRAJECTORIES: [&str; 5] = [
    "s_curve",
    "strafe_twist",
    "spin",
    "arc_body_twist",
    "jittered_deg",
];

/// The shipped kiwi robot.
pub fn kiwi() -> omnidrive::Robot {
    omnidrive::Robot::from_yaml(&std::fs::read_to_string(kiwi_file()).unwrap()).unwrap()
}

/// The library's conversion of `text` for the kiwi robot with `--emit state`: the rows
/// t, x, y, phi, dx, dy, dphi, ddx, ddy, ddphi, then the wheels.
pub fn states(text: &str, path: omnidrive::PathOptions) -> Vec<Vec<f64>> {
    let options = omnidrive::Options {
        path,
        emit: omnidrive::convert::Emit {
            state: true,
            ..Default::default()
        },
        ..omnidrive::Options::default()
    };
    let mut out = Vec::new();
    omnidrive::Converter::new(&kiwi(), options)
        .unwrap()
        .run(text.as_bytes(), &mut out)
        .unwrap();
    parse_csv(&String::from_utf8(out).unwrap()).1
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

/// `omnidrive gen line --length 2 --duration SECONDS -o line.csv` in `dir`: a 2 m line from
/// rest to rest; panics with the binary's message if it fails.
#[allow(dead_code)] // not every test crate draws lines
pub fn gen_line(dir: &std::path::Path, seconds: &str) {
    let args = [
        "gen",
        "line",
        "--length",
        "2",
        "--duration",
        seconds,
        "-o",
        "line.csv",
    ];
    let made = omnidrive(dir, &args, None);
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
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

/// Standard output or error as text.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A short valid pose path.
pub const SHORT_PATH: &str =
    "t,x,y,phi\n0,0,0,0\n0.1,0.01,0,0.02\n0.2,0.04,0.001,0.05\n0.3,0.09,0.003,0.09\n";

/// The shipped kiwi robot's file, as an absolute path.
pub fn kiwi_file() -> String {
    root().join("robots/kiwi.yaml").display().to_string()
}

/// A temporary folder holding `path.csv` ([`SHORT_PATH`]).
pub fn folder_with_path() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("path.csv"), SHORT_PATH).unwrap();
    dir
}

/// The README's figure eight (`gen lemniscate --radius 1.5 --duration 8 --heading tangent`),
/// written to `path`.
pub fn write_eight(path: &std::path::Path) {
    let out = omnidrive(
        root(),
        &[
            "gen",
            "lemniscate",
            "--radius",
            "1.5",
            "--duration",
            "8",
            "--heading",
            "tangent",
            "-o",
            path.to_str().unwrap(),
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
}

/// A `t,x,y,phi` CSV text with every time scaled by `k` (the same path run k times slower).
pub fn retimed(path: &str, k: f64) -> String {
    let (h, rows) = parse_csv(path);
    let mut text = h.join(",") + "\n";
    for r in rows {
        text += &format!("{:?},{:?},{:?},{:?}\n", r[0] * k, r[1], r[2], r[3]);
    }
    text
}

/// The limit `limit` of wheel `wheel` in `check --json`.
pub fn limit_of<'a>(
    json: &'a serde_json::Value,
    wheel: &str,
    limit: &str,
) -> &'a serde_json::Value {
    json["wheels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["name"] == wheel)
        .unwrap()["limits"]
        .as_array()
        .unwrap()
        .iter()
        .find(|l| l["limit"] == limit)
        .unwrap()
}

/// Runs every `$ omnidrive …` line of the console blocks of the README's section `title` (up to
/// the next heading) in a
/// folder holding links to the repository's `folders`, and asserts that each prints what the
/// block shows (standard output, then standard error; `| tail -N` keeps the last N lines);
/// returns how many commands ran. A block's commands run in order in the same folder, so
/// one may read what another wrote.
#[cfg(unix)]
pub fn run_readme_section(title: &str, folders: &[&str]) -> usize {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = readme.find(title).expect(title);
    // The section ends at the next heading of level 2 or 3.
    let rest = &readme[start + 1..];
    let next = ["\n## ", "\n### "].map(|h| rest.find(h).unwrap_or(rest.len()));
    let end = start + 1 + next[0].min(next[1]);
    let section = &readme[start..end];
    let dir = tempfile::tempdir().unwrap();
    for folder in folders {
        std::os::unix::fs::symlink(root().join(folder), dir.path().join(folder)).unwrap();
    }
    let mut commands = 0;
    for block in section.split("```console\n").skip(1) {
        let block = &block[..block.find("```").unwrap()];
        let mut lines = block.lines().peekable();
        while let Some(line) = lines.next() {
            let command = line.strip_prefix("$ omnidrive ").expect("a command line");
            let mut shown = Vec::new();
            while let Some(l) = lines.next_if(|l| !l.starts_with("$ ")) {
                shown.push(l);
            }
            let (command, tail) = match command.split_once(" | tail -") {
                Some((c, n)) => (c, Some(n.parse::<usize>().unwrap())),
                None => (command, None),
            };
            let args: Vec<&str> = command.split(' ').collect();
            let out = omnidrive(dir.path(), &args, None);
            let printed = text(&out.stdout) + &text(&out.stderr);
            let printed: Vec<&str> = printed.lines().collect();
            let printed = match tail {
                Some(n) => &printed[printed.len().saturating_sub(n)..],
                None => &printed[..],
            };
            assert_eq!(printed, &shown[..], "{command}");
            commands += 1;
        }
    }
    commands
}

/// `wheels.csv` in `dir`: the wheel speeds of a figure eight (`eight.csv`, heading along
/// the path), converted for `robots/mecanum.yaml`; returns its text.
#[allow(dead_code)] // for the tests of odometry's warnings
pub fn wheel_log(dir: &std::path::Path) -> String {
    let eight = [
        "gen",
        "lemniscate",
        "--radius",
        "1",
        "--duration",
        "6",
        "--heading",
        "tangent",
        "-o",
        "eight.csv",
    ];
    assert!(omnidrive(dir, &eight, None).status.success());
    let robot = root().join("robots/mecanum.yaml").display().to_string();
    let convert = [
        "convert",
        "--robot",
        &robot,
        "eight.csv",
        "-o",
        "wheels.csv",
    ];
    let out = omnidrive(dir, &convert, None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    std::fs::read_to_string(dir.join("wheels.csv")).unwrap()
}

/// `csv` with every value of column `name` negated.
#[allow(dead_code)] // for the tests of odometry's warnings
pub fn flipped(csv: &str, name: &str) -> String {
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    let k = header.split(',').position(|c| c == name).unwrap();
    let mut out = format!("{header}\n");
    for line in lines {
        let cells: Vec<String> = line
            .split(',')
            .enumerate()
            .map(|(j, c)| {
                let v: f64 = c.parse().unwrap();
                if j == k {
                    format!("{:?}", -v)
                } else {
                    c.to_string()
                }
            })
            .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}
