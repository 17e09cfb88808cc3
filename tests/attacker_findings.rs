//! Regressions of issue 20's attacker pass, on the real binary: each test is named after what
//! it guards.

mod common;

use std::path::Path;
use std::process::Output;

use common::{omnidrive, root, text};

/// The shipped robot `name` under `robots/`, as an absolute path.
fn robot(name: &str) -> String {
    root().join("robots").join(name).display().to_string()
}

/// Writes `contents` to `dir/name` and returns its path as text.
fn write(dir: &Path, name: &str, contents: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, contents).unwrap();
    path.display().to_string()
}

/// Runs `args` in `dir` without standard input.
fn run(dir: &Path, args: &[&str]) -> Output {
    omnidrive(dir, args, None)
}

/// Exit status 2, no panic, and every needle in the one message.
fn assert_bad_input(out: &Output, needles: &[&str]) {
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "expected {needle:?} in: {stderr}");
    }
}

/// The shipped kiwi's text with `from` replaced by `to` (which must occur).
fn kiwi_with(from: &str, to: &str) -> String {
    let kiwi = std::fs::read_to_string(robot("kiwi.yaml")).unwrap();
    assert!(kiwi.contains(from), "{from}");
    kiwi.replace(from, to)
}

// Finding 10.
#[test]
fn retime_to_standard_output_follows_a_tsv_input_with_tabs() {
    let dir = tempfile::tempdir().unwrap();
    let out = run(
        dir.path(),
        &["gen", "line", "--duration", "2", "-o", "line.tsv"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out = run(
        dir.path(),
        &["retime", "--robot", &robot("omni4.yaml"), "line.tsv", "-q"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let written = text(&out.stdout);
    assert!(written.starts_with("t\tx\ty\tphi\n"), "{written}");
    assert!(!written.contains(','), "{written}");
    // A named output keeps its own rule: `.csv` is commas.
    let out = run(
        dir.path(),
        &[
            "retime",
            "--robot",
            &robot("omni4.yaml"),
            "line.tsv",
            "-q",
            "-o",
            "fast.csv",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let written = std::fs::read_to_string(dir.path().join("fast.csv")).unwrap();
    assert!(written.starts_with("t,x,y,phi\n"), "{written}");
}

// Finding 13.
#[test]
fn no_friction_at_all_is_refused_at_load_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (mu, says) in [
        ("0", "no traction at all"),
        ("-0.5", "must be a number > 0, got -0.5"),
    ] {
        let file = write(
            dir.path(),
            "kiwi.yaml",
            &kiwi_with("wheel_friction: 0.8", &format!("wheel_friction: {mu}")),
        );
        let out = run(dir.path(), &["check", "--robot", &file]);
        assert_bad_input(&out, &["wheel_friction: must be a number > 0", says]);
        assert!(!text(&out.stderr).contains("rolling resistance"));
    }
}

// Finding 14.
#[test]
fn wheel_names_that_cannot_be_read_back_are_refused_naming_the_wheel() {
    let dir = tempfile::tempdir().unwrap();
    for (name, says) in [
        ("\"front \"", "begins or ends with whitespace"),
        ("\" front\"", "begins or ends with whitespace"),
        ("\"fr,ont\"", "holds a comma or a quote"),
        ("'fr\"ont'", "holds a comma or a quote"),
        ("\"fr\\tont\"", "holds a control character"),
    ] {
        let file = write(
            dir.path(),
            "kiwi.yaml",
            &kiwi_with("name: front", &format!("name: {name}")),
        );
        let out = run(dir.path(), &["check", "--robot", &file]);
        assert_bad_input(&out, &["kiwi.yaml: wheels[0].name: ", says]);
    }
    // Inner spaces and other punctuation read back: still accepted.
    let file = write(
        dir.path(),
        "kiwi.yaml",
        &kiwi_with("name: front", "name: \"front wheel-1\""),
    );
    let out = run(dir.path(), &["check", "--robot", &file]);
    assert!(out.status.success(), "{}", text(&out.stderr));
}

// Finding 15.
#[test]
fn chassis_errors_name_an_unnamed_wheel_by_its_default_name() {
    let dir = tempfile::tempdir().unwrap();
    let mecanum = write(
        dir.path(),
        "m.yaml",
        "model: mecanum\nwheelbase: 0.4\ntrack: 0.3\nradius: 0.05\nwheels:\n  - {}\n  - {delta: 3}\n  - {}\n  - {}\n",
    );
    let out = run(dir.path(), &["check", "--robot", &mecanum]);
    assert_bad_input(&out, &["wheels[1] ('fr').delta: not a wheel key"]);
    assert!(!text(&out.stderr).contains("('')"));
    let ring = write(
        dir.path(),
        "r.yaml",
        "model: omni_ring\nwheel_count: 3\nrobot_radius: 0.2\nradius: 0.05\nwheels:\n  - {}\n  - {}\n  - {radius: 1}\n",
    );
    let out = run(dir.path(), &["check", "--robot", &ring]);
    assert_bad_input(&out, &["wheels[2] ('3').radius: not a wheel key"]);
}

// Finding 16.
#[test]
fn limit_tables_and_summaries_show_tiny_and_huge_numbers_in_significant_digits() {
    let dir = tempfile::tempdir().unwrap();
    // Metres per nanosecond: ratios beyond 1e16.
    let fast = write(
        dir.path(),
        "fast.csv",
        "t,x,y,phi\n0,0,0,0\n1e-9,1,0,0\n2e-9,4,0,0\n3e-9,9,0,0\n",
    );
    let out = run(
        dir.path(),
        &["check", "--robot", &robot("omni4.yaml"), &fast],
    );
    assert_eq!(out.status.code(), Some(3), "{}", text(&out.stderr));
    let table = text(&out.stdout);
    assert!(table.lines().all(|l| l.len() < 120), "{table}");
    assert!(table.contains("e17 ") && table.contains("e-9 "), "{table}");
    assert!(
        table.contains("slowdown: run the path 2.784e9 times slower (t → 2.784e9·t)"),
        "{table}"
    );
    // Ten nanometres: a duration under 0.5 ms.
    let tiny = write(
        dir.path(),
        "tiny.csv",
        "t,x,y,phi\n0,0,0,0\n1,0.00000001,0,0\n2,0.00000002,0,0\n",
    );
    let out = run(
        dir.path(),
        &["retime", "--robot", &robot("omni4.yaml"), &tiny],
    );
    let summary = text(&out.stderr);
    assert!(out.status.success(), "{summary}");
    assert!(summary.starts_with("omnidrive: retime: 1.5"), "{summary}");
    assert!(summary.contains("e-4 s (input 2.000 s;"), "{summary}");
    assert!(!summary.contains(" 0 %"), "{summary}");
}

// Finding 17.
#[test]
fn a_verdict_on_a_full_disk_keeps_its_status_and_reports_the_write() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full on this system
    };
    let dir = tempfile::tempdir().unwrap();
    let eight = dir.path().join("eight.csv");
    common::write_eight(&eight);
    let eight = eight.display().to_string();
    for (json, args) in [(false, vec![]), (true, vec!["--json"])] {
        let out = common::command(
            dir.path(),
            &[
                &["check", "--robot", &robot("omni4.yaml"), &eight][..],
                &args,
            ]
            .concat(),
        )
        .stdout(full.try_clone().unwrap())
        .output()
        .unwrap();
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(3), "json {json}: {stderr}");
        assert!(
            stderr.starts_with("omnidrive: standard output: No space left"),
            "{stderr}"
        );
    }
    // A path within the limits, unwritten, is no success.
    let slow = write(dir.path(), "slow.csv", common::SHORT_PATH);
    let out = common::command(
        dir.path(),
        &["check", "--robot", &robot("omni4.yaml"), &slow],
    )
    .stdout(full)
    .output()
    .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
}

// Finding 5.
#[test]
fn the_slowdown_of_a_twist_file_says_to_scale_its_speeds_not_only_its_times() {
    let dir = tempfile::tempdir().unwrap();
    let eight = dir.path().join("eight.csv");
    common::write_eight(&eight);
    let out = run(
        dir.path(),
        &[
            "convert",
            "--robot",
            &robot("omni4.yaml"),
            eight.to_str().unwrap(),
            "--emit",
            "state",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (_, rows) = common::parse_csv(&text(&out.stdout));
    let twist = |header: &str| -> String {
        let mut s = format!("{header}\n");
        for r in &rows {
            // t, then the state's dx, dy, dphi (world twist; the body twist at heading 0 is
            // not the same motion, but a body twist file all the same).
            s += &format!("{:?},{:?},{:?},{:?}\n", r[0], r[4], r[5], r[6]);
        }
        s
    };
    for (header, speeds) in [
        ("t,vx,vy,omega", "divide vx, vy and omega by "),
        (
            "t,vx_body,vy_body,omega",
            "divide vx_body, vy_body and omega by ",
        ),
    ] {
        let file = write(dir.path(), "twist.csv", &twist(header));
        let out = run(
            dir.path(),
            &["check", "--robot", &robot("omni4.yaml"), &file],
        );
        assert_eq!(out.status.code(), Some(3), "{}", text(&out.stderr));
        let table = text(&out.stdout);
        let last = table.lines().last().unwrap();
        assert!(
            last.contains(speeds) && last.contains("omnidrive retime") && !last.contains("(t → "),
            "{last}"
        );
    }
    // A pose file keeps t → k·t.
    let out = run(
        dir.path(),
        &[
            "check",
            "--robot",
            &robot("omni4.yaml"),
            eight.to_str().unwrap(),
        ],
    );
    let table = text(&out.stdout);
    assert!(
        table.contains("slowdown: run the path 1.714414 times slower (t → 1.714414·t)"),
        "{table}"
    );
    assert!(!table.contains("divide"), "{table}");
}

// Finding 18.
#[test]
fn check_and_retime_warn_of_a_heading_in_degrees_read_as_radians_as_convert_does() {
    let planner = root().join("logs/planner_path.csv").display().to_string();
    let map = "t=time_ms,x=X,y=pos_y,phi=yaw_deg";
    let robot = robot("mecanum_frc.yaml");
    let warning = "the heading spans 46 rad and turns up to 29 rad/s: is it in degrees? Then \
                   pass --heading-unit deg";
    for command in ["convert", "check", "retime"] {
        let args = [
            command,
            "--robot",
            &robot,
            &planner,
            "--map",
            map,
            "--time-unit",
            "ms",
        ];
        let out = run(root(), &args);
        let stderr = text(&out.stderr);
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(
            stderr.contains(&format!("warning: {planner}: {warning}")),
            "{command}: {stderr}"
        );
        let out = run(root(), &[&args[..], &["--heading-unit", "deg"]].concat());
        assert!(
            !text(&out.stderr).contains("is it in degrees"),
            "{command}: {}",
            text(&out.stderr)
        );
    }
}

// Finding 7.
#[test]
fn a_map_of_a_name_the_command_does_not_read_is_refused_as_such() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "path.csv", common::SHORT_PATH);
    let omni4 = robot("omni4.yaml");
    let out = run(
        dir.path(),
        &["convert", "--robot", &omni4, &path, "-o", "wheels.csv"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let trajectory = "it reads t, x, y, phi|psi|theta|yaw|heading, vx, vy, omega, vx_body, vy_body";
    for (args, says) in [
        (
            vec!["retime", "--robot", &omni4, &path, "--map", "gyro=x"],
            vec![
                "--map gyro=x: this command does not read 'gyro' (",
                trajectory,
            ],
        ),
        (
            vec!["check", "--robot", &omni4, &path, "--map", "gyro=x"],
            vec!["this command does not read 'gyro' (", trajectory],
        ),
        (
            vec!["convert", "--robot", &omni4, &path, "--map", "slip=y"],
            vec!["this command does not read 'slip' (", trajectory],
        ),
        (
            vec![
                "odometry",
                "--robot",
                &omni4,
                "wheels.csv",
                "--map",
                "phi=t",
            ],
            vec![
                "--map phi=t: this command does not read 'phi' (",
                "it reads t, omega_<wheel> or pos_<wheel>, gyro",
            ],
        ),
        (
            vec!["plot", "wheels.csv", "--map", "gyro=t", "-o", "p.svg"],
            vec!["--map gyro=t: this command does not read 'gyro' ("],
        ),
    ] {
        let out = run(dir.path(), &args);
        assert_bad_input(&out, &says);
        assert!(!text(&out.stderr).contains("missing column"), "{args:?}");
    }
    assert!(!dir.path().join("p.svg").exists());
}

/// The words of a shell line with single quotes (what a suggestion holds).
fn shell_words(line: &str) -> Vec<String> {
    let (mut words, mut word, mut quoted, mut any) = (Vec::new(), String::new(), false, false);
    for c in line.chars() {
        match c {
            '\'' => (quoted, any) = (!quoted, true),
            ' ' if !quoted => {
                if any {
                    words.push(std::mem::take(&mut word));
                }
                any = false;
            }
            c => (word, any) = (word + &c.to_string(), true),
        }
    }
    if any {
        words.push(word);
    }
    words
}

// Finding 8.
#[test]
fn the_map_suggestion_names_every_needed_column_and_can_be_followed() {
    let dir = tempfile::tempdir().unwrap();
    let planner = std::fs::read_to_string(root().join("logs/planner_path.csv")).unwrap();
    let body = planner.split_once('\n').unwrap().1;
    let mecanum = robot("mecanum.yaml");
    let reference = run(
        root(),
        &[
            "convert",
            "--robot",
            &mecanum,
            "logs/planner_path.csv",
            "--map",
            "t=time_ms,x=X,y=pos_y,phi=yaw_deg",
            "--time-unit",
            "ms",
            "--heading-unit",
            "deg",
        ],
    );
    assert!(reference.status.success(), "{}", text(&reference.stderr));
    // Milliseconds as nanoseconds, for the stamp_ns header.
    let in_ns: String = body
        .lines()
        .map(|l| {
            let (t, rest) = l.split_once(',').unwrap();
            format!("{}000000,{rest}\n", t)
        })
        .collect();
    for (header, rows, says) in [
        (
            "time ms, X ,pos_y,yaw_deg",
            body.to_string(),
            "pass --map 't=time ms,x=X,y=pos_y,phi=yaw_deg' --time-unit ms --heading-unit deg",
        ),
        (
            "stamp_ns,X,pos_y,yaw_deg",
            in_ns,
            "pass --map t=stamp_ns,x=X,y=pos_y,phi=yaw_deg --time-unit ns --heading-unit deg",
        ),
    ] {
        let file = write(dir.path(), "log.csv", &format!("{header}\n{rows}"));
        let out = run(dir.path(), &["convert", "--robot", &mecanum, &file]);
        assert_bad_input(&out, &[says]);
        let stderr = text(&out.stderr);
        let advice = stderr.trim_end().rsplit_once("pass ").unwrap().1;
        let args: Vec<String> = ["convert", "--robot", &mecanum, &file]
            .iter()
            .map(|s| s.to_string())
            .chain(shell_words(advice))
            .collect();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let followed = run(dir.path(), &args);
        assert!(
            followed.status.success(),
            "{args:?}: {}",
            text(&followed.stderr)
        );
        assert!(
            followed.stdout == reference.stdout,
            "{header}: other wheel speeds"
        );
    }
    // A column that nothing fits is named, not left out.
    let file = write(
        dir.path(),
        "log.csv",
        &format!("clock,X,pos_y,yaw_deg\n{body}"),
    );
    let out = run(dir.path(), &["convert", "--robot", &mecanum, &file]);
    assert_bad_input(
        &out,
        &["pass --map x=X,y=pos_y,phi=yaw_deg --heading-unit deg, and map 't' too"],
    );
}

// Finding 6.
#[test]
fn the_gyro_unit_warning_judges_the_gyro_change_odometry_uses() {
    let dir = tempfile::tempdir().unwrap();
    // ros2_controllers' omni base: robot radius 1, wheel radius 0.1 (wheels −10·ω rad/s).
    let robot = write(
        dir.path(),
        "omni.yaml",
        "model: omni_ring\nwheel_count: 4\nrobot_radius: 1.0\nradius: 0.1\n",
    );
    let wrap = |a: f64, half: f64| (a + half).rem_euclid(2.0 * half) - half;
    // `rows` rows 0.1 s apart turning `per_row` rad each, the gyro wrapping in its own unit.
    let log = |per_row: f64, rows: usize, degrees: bool| -> String {
        let w = -10.0 * per_row / 0.1;
        let mut s = String::from("t,omega_1,omega_2,omega_3,omega_4,gyro\n");
        for k in 0..=rows {
            let phi = per_row * k as f64;
            let gyro = if degrees {
                wrap(phi.to_degrees(), 180.0)
            } else {
                wrap(phi, std::f64::consts::PI)
            };
            s += &format!("{:?},{w:?},{w:?},{w:?},{w:?},{gyro:?}\n", k as f64 / 10.0);
        }
        s
    };
    let odometry = |csv: &str, extra: &[&str]| -> (f64, String) {
        let file = write(dir.path(), "log.csv", csv);
        let out = run(
            dir.path(),
            &[&["odometry", "--robot", &robot, &file][..], extra].concat(),
        );
        assert!(out.status.success(), "{}", text(&out.stderr));
        let (_, rows) = common::parse_csv(&text(&out.stdout));
        (rows.last().unwrap()[3], text(&out.stderr))
    };
    let deg = ["--heading-unit", "deg"];
    // A radian gyro that wraps at ±π, 0.99 turn per row: the right heading, and no word
    // about a --heading-unit deg that was never given.
    let per_row = 0.99 * std::f64::consts::TAU;
    let (phi, said) = odometry(&log(per_row, 10, false), &[]);
    assert!((phi - 10.0 * per_row).abs() < 1e-9, "{phi}");
    assert_eq!(said, "");
    // The same spin in degrees, read in degrees: as right, as quiet.
    let (phi, said) = odometry(&log(per_row, 10, true), &deg);
    assert!((phi - 10.0 * per_row).abs() < 1e-9, "{phi}");
    assert_eq!(said, "");
    // A wrapped degree gyro at 11.5° a row read as radians: warned about.
    let per_row = 11.5f64.to_radians();
    let rows = (10.0 / per_row).round() as usize;
    let (_, said) = odometry(&log(per_row, rows, true), &[]);
    assert!(
        said.contains("the gyro turns 57.296 times as far as the wheels: is it in degrees? Then pass --heading-unit deg"),
        "{said}"
    );
    let (phi, said) = odometry(&log(per_row, rows, true), &deg);
    assert!((phi - per_row * rows as f64).abs() < 1e-9, "{phi}");
    assert_eq!(said, "");
    // Radians read as degrees: the hint to leave out the --heading-unit deg that was given.
    let (_, said) = odometry(&log(per_row, rows, false), &deg);
    assert!(
        said.contains("the gyro turns 0.017 times as far as the wheels: is it in radians? Then leave out --heading-unit deg"),
        "{said}"
    );
}

// Finding 9 (the check is in retime's time_path, which is being rewritten).
#[test]
fn retime_of_a_spin_of_half_a_turn_a_row_does_not_blame_a_rate_never_given() {
    let dir = tempfile::tempdir().unwrap();
    // A spin in place of exactly π a row: read as written (a jump of π is not unwrapped).
    let mut spin = String::from("t,x,y,phi\n");
    for k in 0..9 {
        spin += &format!(
            "{:?},0,0,{:?}\n",
            k as f64 * 0.5,
            k as f64 * std::f64::consts::PI
        );
    }
    let path = write(dir.path(), "spin.csv", &spin);
    let omni4 = robot("omni4.yaml");
    let out = run(
        dir.path(),
        &["retime", "--robot", &omni4, &path, "-o", "fast.csv"],
    );
    let stderr = text(&out.stderr);
    assert!(!stderr.contains("--rate"), "{stderr}");
    assert!(out.status.success(), "{stderr}");
    // The retimed spin reads back as the same motion and keeps every limit.
    let out = run(dir.path(), &["check", "--robot", &omni4, "fast.csv"]);
    assert!(out.status.success(), "{}", text(&out.stdout));
}
