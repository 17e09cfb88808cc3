//! The binary as a user meets it: pipelines, atomic output, and every kind of bad input
//! getting one located message, a non-zero exit and no output file (SPEC 6).

mod common;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const GOOD_PATH: &str =
    "t,x,y,phi\n0,0,0,0\n0.1,0.01,0,0.02\n0.2,0.04,0.001,0.05\n0.3,0.09,0.003,0.09\n";

const KIWI: &str = "\
model: omni
angle_unit: deg
mass: 8.5
wheels:
  - {name: front, radius: 0.05, distance: 0.19, theta: -90, alpha: 0}
  - {name: left, radius: 0.05, distance: 0.19, theta: 30, alpha: 120}
  - {name: right, radius: 0.05, distance: 0.19, theta: 150, alpha: 240}
";

struct Env {
    dir: tempfile::TempDir,
}

impl Env {
    fn new() -> Self {
        let env = Env {
            dir: tempfile::tempdir().unwrap(),
        };
        env.write("robot.yaml", KIWI);
        env.write("path.csv", GOOD_PATH);
        env
    }

    fn path(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    fn write(&self, name: &str, text: impl AsRef<[u8]>) {
        fs::write(self.path(name), text).unwrap();
    }

    fn run(&self, args: &[&str]) -> Output {
        self.run_with_stdin(args, None)
    }

    fn run_with_stdin(&self, args: &[&str], stdin: Option<&[u8]>) -> Output {
        common::omnidrive(self.dir.path(), args, stdin)
    }

    /// Files in the folder other than the inputs written by the test.
    fn leftovers(&self, inputs: &[&str]) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(self.dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| !inputs.contains(&n.as_str()) && n != "robot.yaml" && n != "path.csv")
            .collect();
        names.sort();
        names
    }
}

/// Runs `convert -o out.csv` and checks: exit status 2, one message on stderr that contains
/// every `needle`, no panic, and no output file (nor temporary file) left behind.
fn assert_bad_input(env: &Env, args: &[&str], inputs: &[&str], needles: &[&str]) {
    let mut full = vec!["convert"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["-o", "out.csv"]);
    let out = env.run(&full);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "args {args:?}: stderr {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.starts_with("omnidrive: "), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "expected {needle:?} in: {stderr}");
    }
    assert!(out.stdout.is_empty());
    assert_eq!(
        env.leftovers(inputs),
        Vec::<String>::new(),
        "output left behind for {args:?}"
    );
}

fn bad_path(text: impl AsRef<[u8]>, needles: &[&str]) {
    let env = Env::new();
    env.write("bad.csv", text);
    assert_bad_input(
        &env,
        &["--robot", "robot.yaml", "bad.csv"],
        &["bad.csv"],
        needles,
    );
}

fn bad_robot(text: &str, needles: &[&str]) {
    let env = Env::new();
    env.write("bad.yaml", text);
    assert_bad_input(
        &env,
        &["--robot", "bad.yaml", "path.csv"],
        &["bad.yaml"],
        needles,
    );
}

#[test]
fn pipeline_stdin_to_stdout_equals_file_to_file() {
    let env = Env::new();
    let piped = env.run_with_stdin(
        &["convert", "--robot", "robot.yaml"],
        Some(GOOD_PATH.as_bytes()),
    );
    assert!(piped.status.success());
    let dash = env.run_with_stdin(
        &["convert", "--robot", "robot.yaml", "-", "-o", "-"],
        Some(GOOD_PATH.as_bytes()),
    );
    assert_eq!(piped.stdout, dash.stdout);
    let file = env.run(&[
        "convert",
        "--robot",
        "robot.yaml",
        "path.csv",
        "-o",
        "out.csv",
    ]);
    assert!(file.status.success() && file.stdout.is_empty() && file.stderr.is_empty());
    assert_eq!(fs::read(env.path("out.csv")).unwrap(), piped.stdout);
    assert_eq!(env.leftovers(&["out.csv"]), Vec::<String>::new());
}

#[test]
fn closed_downstream_pipe_exits_quietly() {
    let env = Env::new();
    let mut long = String::from("t,x,y,phi\n");
    for k in 0..200_000 {
        long += &format!("{},{},0,0\n", k as f64 * 0.01, (k as f64 * 0.01).sin());
    }
    env.write("long.csv", &long);
    let script = format!(
        "'{}' convert --robot robot.yaml long.csv | head -n 1",
        env!("CARGO_BIN_EXE_omnidrive")
    );
    let out = Command::new("bash")
        .args(["-c", &format!("set -o pipefail; {script}")])
        .current_dir(env.dir.path())
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        String::from_utf8_lossy(&out.stdout),
        "t,omega_front,omega_left,omega_right,torque_front,torque_left,torque_right\n"
    );
}

#[test]
fn failed_conversion_keeps_the_previous_output_file() {
    let env = Env::new();
    env.write("out.csv", "precious\n");
    let mut text = String::from(GOOD_PATH);
    for k in 4..5000 {
        text += &format!("{},0,0,0\n", k as f64 * 0.1);
    }
    text += "1000,zz,0,0\n";
    env.write("late.csv", &text);
    let out = env.run(&[
        "convert",
        "--robot",
        "robot.yaml",
        "late.csv",
        "-o",
        "out.csv",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("late.csv: line 5002, column 'x': \"zz\" is not a number"),
        "{stderr}"
    );
    assert_eq!(
        fs::read_to_string(env.path("out.csv")).unwrap(),
        "precious\n"
    );
    assert_eq!(
        env.leftovers(&["out.csv", "late.csv"]),
        Vec::<String>::new()
    );
}

#[test]
fn check_prints_the_sign_table() {
    let env = Env::new();
    let out = env.run(&["check", "--robot", "robot.yaml"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("J0: rank 3 of 3"), "{text}");
    // front wheel rolls along +y: +y motion gives +1/r = 20 rad/s, spin gives R/r = 3.8.
    let front = text.lines().rev().find(|l| l.starts_with("front")).unwrap();
    let cols: Vec<&str> = front.split_whitespace().collect();
    assert_eq!(cols[1..], ["0.0000", "20.0000", "3.8000"], "{front}");
}

// ---- bad trajectories ----

#[test]
fn empty_trajectory_file() {
    bad_path("", &["bad.csv", "empty file"]);
}

#[test]
fn header_only() {
    bad_path("t,x,y,phi\n", &["bad.csv", "0 samples, but at least 3"]);
}

#[test]
fn missing_column() {
    bad_path(
        "t,x,phi\n0,0,0\n",
        &["bad.csv: line 1 (header): missing column 'y'"],
    );
}

#[test]
fn missing_heading_column() {
    bad_path(
        "t,x,y\n0,0,0\n",
        &["missing column 'phi (or psi, theta, yaw, heading)'"],
    );
}

#[test]
fn duplicate_column() {
    bad_path(
        "t,x,y,x,phi\n0,0,0,0,0\n",
        &["line 1 (header): column 'x' appears twice"],
    );
}

#[test]
fn two_heading_columns() {
    bad_path(
        "t,x,y,yaw,phi\n0,0,0,0,0\n",
        &["more than one heading column (yaw, phi)"],
    );
}

#[test]
fn ragged_row() {
    bad_path(
        "t,x,y,phi\n0,0,0,0\n0.1,0,0\n0.2,0,0,0\n",
        &["bad.csv: line 3: 3 fields, but the header has 4"],
    );
}

#[test]
fn non_numeric_value() {
    bad_path(
        "t,x,y,phi\n0,0,0,0\n0.1,1.2.3,0,0\n0.2,0,0,0\n",
        &["bad.csv: line 3, column 'x': \"1.2.3\" is not a number"],
    );
}

#[test]
fn empty_cell() {
    bad_path(
        "t,x,y,phi\n0,0,0,0\n0.1,0,,0\n0.2,0,0,0\n",
        &["line 3, column 'y': empty, expected a number"],
    );
}

#[test]
fn nan_and_infinite_values() {
    for v in ["NaN", "inf", "-inf", "1e400"] {
        bad_path(
            format!("t,x,y,phi\n0,0,0,0\n0.1,0,0,{v}\n0.2,0,0,0\n"),
            &[&format!(
                "line 3, column 'phi': \"{v}\" is not a finite number"
            )],
        );
    }
}

#[test]
fn time_decreasing_or_repeated() {
    bad_path(
        "t,x,y,phi\n0,0,0,0\n0.2,0,0,0\n0.1,0,0,0\n",
        &["line 4: t = 0.1 does not increase (previous sample, line 3, has t = 0.2)"],
    );
    bad_path(
        "t,x,y,phi\n0,0,0,0\n0.1,0,0,0\n0.1,0,0,0\n",
        &["line 4: t = 0.1 does not increase"],
    );
}

#[test]
fn fewer_than_three_samples() {
    bad_path(
        "t,x,y,phi\n0,0,0,0\n0.1,0,0,0\n",
        &["2 samples, but at least 3 are needed"],
    );
}

#[test]
fn fewer_samples_than_the_window() {
    let env = Env::new();
    assert_bad_input(
        &env,
        &[
            "--robot",
            "robot.yaml",
            "path.csv",
            "--window",
            "5",
            "--order",
            "2",
        ],
        &[],
        &["4 samples, but at least 5 are needed"],
    );
}

#[test]
fn time_step_so_small_that_the_derivative_overflows() {
    bad_path(
        "t,x,y,phi\n0,0,0,0\n1e-320,1e300,0,0\n2e-320,0,0,0\n",
        &["line 2: column 'omega_front' comes out as"],
    );
}

#[test]
fn non_utf8_bytes() {
    bad_path(
        b"t,x,y,phi\n0,0,0,0\n0.1,\xff\xfe,0,0\n0.2,0,0,0\n",
        &["line 3, column 'x'", "not UTF-8"],
    );
    bad_path(
        b"t,\xffx,y,phi\n0,0,0,0\n",
        &["line 1 (header)", "not UTF-8"],
    );
}

#[test]
fn missing_input_file() {
    let env = Env::new();
    assert_bad_input(
        &env,
        &["--robot", "robot.yaml", "nope.csv"],
        &[],
        &["nope.csv: cannot open"],
    );
}

// ---- bad robot files ----

#[test]
fn robot_file_that_is_not_yaml() {
    bad_robot("model: omni\nwheels: [ {radius: 1\n", &["bad.yaml"]);
}

#[test]
fn robot_file_that_is_not_a_mapping() {
    bad_robot("- 1\n- 2\n", &["bad.yaml", "expected"]);
}

#[test]
fn empty_robot_file() {
    bad_robot("", &["bad.yaml: empty file"]);
}

#[test]
fn unknown_and_misspelt_keys() {
    bad_robot(
        &KIWI.replace("mass:", "mas:"),
        &["bad.yaml", "unknown field `mas`"],
    );
    bad_robot(
        &KIWI.replace("{name: left, radius", "{name: left, raduis"),
        &["wheels[1]", "unknown field `raduis`"],
    );
}

#[test]
fn missing_keys() {
    bad_robot(
        &KIWI.replace("theta: 30, ", ""),
        &["wheels[1] ('left').theta: missing (model omni needs it)"],
    );
    bad_robot(
        &KIWI.replace(
            "radius: 0.05, distance: 0.19, theta: 150",
            "distance: 0.19, theta: 150",
        ),
        &["wheels[2] ('right').radius: missing"],
    );
    bad_robot("angle_unit: deg\nwheels: []\n", &["missing field `model`"]);
}

#[test]
fn key_of_the_other_dialect() {
    bad_robot(
        &KIWI.replace("alpha: 240}", "alpha: 240, delta: 45}"),
        &["wheels[2] ('right').delta: not a key of model omni"],
    );
}

#[test]
fn unknown_model_name() {
    bad_robot(
        &KIWI.replace("model: omni", "model: swerve"),
        &["model: unknown variant `swerve`"],
    );
}

#[test]
fn non_positive_radius() {
    bad_robot(
        &KIWI.replace("name: left, radius: 0.05", "name: left, radius: 0"),
        &["wheels[1] ('left').radius: must be > 0, got 0"],
    );
    bad_robot(
        &KIWI.replace("name: left, radius: 0.05", "name: left, radius: -0.05"),
        &["must be > 0, got -0.05"],
    );
}

#[test]
fn negative_mass_or_inertia() {
    bad_robot(
        &KIWI.replace("mass: 8.5", "mass: -1"),
        &["mass: must be ≥ 0, got -1"],
    );
    bad_robot(
        &KIWI.replace("mass: 8.5", "mass: 8.5\ninertia: -0.1"),
        &["inertia: must be ≥ 0, got -0.1"],
    );
    bad_robot(
        &KIWI.replace("alpha: 240}", "alpha: 240, inertia: -1e-4}"),
        &["wheels[2] ('right').inertia: must be ≥ 0"],
    );
}

#[test]
fn roller_angle_of_ninety_degrees_or_more() {
    let mecanum = "model: roller\nangle_unit: deg\nwheels:\n  - {radius: 0.05, distance: 0.26, alpha: 40, delta: -45}\n  - {radius: 0.05, distance: 0.26, alpha: -40, delta: 90}\n  - {radius: 0.05, distance: 0.26, alpha: 140, delta: 45}\n  - {radius: 0.05, distance: 0.26, alpha: -140, delta: -45}\n";
    bad_robot(
        mecanum,
        &["wheels[1] ('2').delta: roller angle must be strictly between -90 and 90, got 90"],
    );
}

#[test]
fn fewer_than_three_wheels() {
    let two: String = KIWI.lines().take(6).map(|l| format!("{l}\n")).collect();
    bad_robot(
        &two,
        &["unusable robot: needs at least 3 wheels, the file has 2"],
    );
}

#[test]
fn all_rolling_directions_parallel() {
    let text = "model: general\nwheels:\n  - {radius: 0.05, position: [0.2, 0.1], direction: 0}\n  - {radius: 0.05, position: [-0.2, 0.1], direction: 0}\n  - {radius: 0.05, position: [0, -0.2], direction: 3.141592653589793}\n";
    bad_robot(
        text,
        &["unusable robot: the roller axes of all wheels are parallel"],
    );
}

#[test]
fn all_contact_points_on_one_line() {
    let text = "model: general\nwheels:\n  - {radius: 0.05, position: [0.2, 0], direction: 0}\n  - {radius: 0.05, position: [0, 0], direction: 1.5707963267948966}\n  - {radius: 0.05, position: [-0.2, 0], direction: 1.5707963267948966}\n";
    bad_robot(
        text,
        &["unusable robot: all contact points lie on one straight line"],
    );
}

#[test]
fn rank_deficient_geometry() {
    // Omni wheels rolling radially: every line of action passes through the centre.
    let text = KIWI
        .replace("alpha: 0", "alpha: -90")
        .replace("alpha: 120", "alpha: 30")
        .replace("alpha: 240", "alpha: 150");
    bad_robot(&text, &["unusable robot: J₀ has rank 2 < 3"]);
}

#[test]
fn duplicate_wheel_names() {
    bad_robot(
        &KIWI.replace("name: right", "name: left"),
        &["wheels[2].name: duplicate wheel name 'left'"],
    );
}

#[test]
fn extreme_values_do_not_become_inf_or_nan() {
    bad_robot(
        &KIWI.replace("name: left, radius: 0.05", "name: left, radius: 1e-320"),
        &["wheels[1] ('left').radius", "overflow"],
    );
    // 1/r is finite but the wheel speed overflows on the first sample that moves.
    let env = Env::new();
    env.write(
        "tiny.yaml",
        KIWI.replace("name: left, radius: 0.05", "name: left, radius: 1e-300"),
    );
    env.write("fast.csv", "t,x,y,phi\n0,0,0,0\n0.1,1e8,0,0\n0.2,2e8,0,0\n");
    assert_bad_input(
        &env,
        &["--robot", "tiny.yaml", "fast.csv"],
        &["tiny.yaml", "fast.csv"],
        &["fast.csv: line 2: column 'omega_left' comes out as -inf"],
    );
    let env = Env::new();
    env.write("heavy.yaml", KIWI.replace("mass: 8.5", "mass: 1e308"));
    assert_bad_input(
        &env,
        &["--robot", "heavy.yaml", "path.csv"],
        &["heavy.yaml"],
        &["heavy.yaml: mass: 1e308 kg makes the weight M·g overflow"],
    );
}

#[test]
fn missing_robot_file() {
    let env = Env::new();
    assert_bad_input(
        &env,
        &["--robot", "nope.yaml", "path.csv"],
        &[],
        &["nope.yaml: cannot read"],
    );
}

// ---- bad options ----

/// The library names its options' fields (`RetimeOptions::margin`); the command line's
/// messages name the flags that set them, the flags of the problem's other fields too.
#[test]
fn option_errors_name_the_flags() {
    let env = Env::new();
    for (args, says) in [
        (
            &["--standstill=-1"][..],
            "--standstill must be a speed ≥ 0 (m/s), got -1",
        ),
        (
            &["--order", "1"],
            "--order must be at least 2 (accelerations need a second derivative), got 1",
        ),
        (
            &["--emit", "electrical"],
            "--emit electrical needs `mass` and a `motor` on every wheel; no motor on wheel \
             front, left, right",
        ),
    ] {
        let mut full = vec!["--robot", "robot.yaml", "path.csv"];
        full.extend_from_slice(args);
        assert_bad_input(&env, &full, &[], &[says]);
    }
    for (args, says) in [
        (
            &[
                "retime",
                "--robot",
                "robot.yaml",
                "path.csv",
                "--margin",
                "0.7",
            ][..],
            "omnidrive: --margin must be a fraction in [0, 0.5), got 0.7\n",
        ),
        (
            &["retime", "--robot", "robot.yaml", "path.csv", "--rate=-1"],
            "omnidrive: --rate must be a positive number of samples per second, got -1\n",
        ),
        (
            &["gen", "line", "--duration", "0"],
            "omnidrive: --duration must be a positive number of seconds, got 0\n",
        ),
        (
            &["gen", "line", "--duration", "1", "--rate", "1"],
            "omnidrive: --rate times --duration must give between 3 and 10⁹ + 1 samples\n",
        ),
    ] {
        let out = env.run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert_eq!(String::from_utf8_lossy(&out.stderr), says, "{args:?}");
    }
}

#[test]
fn conflicting_options() {
    let env = Env::new();
    assert_bad_input(
        &env,
        &[
            "--robot",
            "robot.yaml",
            "path.csv",
            "--window",
            "5",
            "--order",
            "5",
        ],
        &[],
        &["--order (5) must be less than --window (5)"],
    );
    assert_bad_input(
        &env,
        &["--robot", "robot.yaml", "path.csv", "--window", "4"],
        &[],
        &["--window must be odd, got 4"],
    );
    assert_bad_input(
        &env,
        &["--robot", "robot.yaml", "path.csv", "--start", "1,2"],
        &[],
        &["--start: expected three finite numbers"],
    );
    let out = env.run(&[
        "convert",
        "--robot",
        "robot.yaml",
        "path.csv",
        "--heading-unit",
        "grad",
        "-o",
        "out.csv",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("invalid value 'grad'"));
    assert!(!env.path("out.csv").exists());
}

#[test]
fn output_folder_missing_or_not_writable() {
    let env = Env::new();
    let out = env.run(&[
        "convert",
        "--robot",
        "robot.yaml",
        "path.csv",
        "-o",
        "no/such/dir/out.csv",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("cannot write in folder no/such/dir"),
        "{stderr}"
    );
    // A folder without write permission (meaningless for root, who may write anywhere).
    let locked = env.path("locked");
    fs::create_dir(&locked).unwrap();
    let mut perms = fs::metadata(&locked).unwrap().permissions();
    std::os::unix::fs::PermissionsExt::set_mode(&mut perms, 0o555);
    fs::set_permissions(&locked, perms).unwrap();
    if fs::write(locked.join("probe"), "x").is_err() {
        let out = env.run(&[
            "convert",
            "--robot",
            "robot.yaml",
            "path.csv",
            "-o",
            "locked/out.csv",
        ]);
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write in folder locked"));
    } else {
        let _ = fs::remove_file(locked.join("probe"));
    }
    assert!(!Path::new(&env.path("locked/out.csv")).exists());
}

#[test]
fn full_disk_is_a_failure_not_bad_input() {
    let env = Env::new();
    let Ok(full) = fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full on this system
    };
    let out = common::command(
        env.dir.path(),
        &["convert", "--robot", "robot.yaml", "path.csv"],
    )
    .stdout(full)
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.starts_with("omnidrive: ") && stderr.contains("No space left"),
        "{stderr}"
    );
}

/// Motor keys that would load but make no motor (issue 20, finding 12): a free current of 0,
/// a current limit at or below the free current, an infinite gear ratio, a count beyond 64
/// bits; each refused by key and wheel.
#[test]
fn motor_keys_out_of_range() {
    let with = |top: &str, wheel: &str| {
        KIWI.replace("mass: 8.5", &format!("mass: 8.5\n{top}"))
            .replace(
                "name: left, radius: 0.05",
                &format!("name: left, radius: 0.05{wheel}"),
            )
    };
    let custom = "{type: custom, gear_ratio: 10, stall_torque: 2.6, stall_current: 105, free_current: 0, free_speed: 5676, nominal_voltage: 12}";
    bad_robot(
        &with(&format!("motor: {custom}"), ""),
        &["motor.free_current: must be a finite number > 0", "got 0"],
    );
    bad_robot(
        &with(
            "",
            &format!(
                ", motor: {}",
                custom.replace("free_current: 0", "free_current: -1")
            ),
        ),
        &[
            "wheels[1] ('left').motor.free_current: must be a finite number > 0",
            "got -1",
        ],
    );
    bad_robot(
        &with("motor: {type: neo, gear_ratio: 10, current_limit: 1}", ""),
        &["motor.current_limit: must be above the motor's free current (1.8 A), got 1 A"],
    );
    bad_robot(
        &with(
            "",
            ", motor: {type: neo, gear_ratio: 10, current_limit: 1.8}",
        ),
        &[
            "wheels[1] ('left').motor.current_limit: must be above the motor's free current (1.8 A), got 1.8 A",
        ],
    );
    bad_robot(
        &with("motor: {type: neo, gear_ratio: .inf}", ""),
        &["motor.gear_ratio: must be a finite number > 0, got inf"],
    );
    bad_robot(
        &with(
            "",
            ", motor: {type: neo, gear_ratio: 10, count: 100000000000000000000000000}",
        ),
        &["wheels[1] ('left').motor.count: must be a positive integer up to 1000000, got 1e26"],
    );
}
