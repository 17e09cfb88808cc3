//! What `check` prints for a person to trust: the chassis's top speeds in the robot table, a
//! verdict only beside a number it judges, and help texts that say what `lift`, `binds` and
//! `--as-printed` mean without a document the user does not have.

mod common;

use common::{omnidrive, root, text};

/// The robot table of `robot`, as `check` prints it without a trajectory.
fn robot_table(robot: &str) -> String {
    let out = omnidrive(root(), &["check", "--robot", robot], None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    text(&out.stdout)
}

/// The lines of the top-speed table, from its heading to the blank line after it.
fn top_speed_lines(table: &str) -> Vec<&str> {
    table
        .lines()
        .skip_while(|l| !l.starts_with("top speeds"))
        .take_while(|l| !l.is_empty())
        .collect()
}

/// omni4 is an X-drive: r = 0.0508 m, R = 0.26 m, every wheel rolling at 45° to the body
/// axes, max_speed 30 rad/s (below its Falcon 500s' 668.1/8.45 = 79.06 rad/s free speed).
/// +x or +y at v turns every wheel at v·cos 45°/r: 30·0.0508/0.70711 = 2.1553 m/s. Along the
/// diagonal rl and fr roll straight along it (v/r) and fl and rr stand: 30·0.0508 = 1.5240 m/s.
/// Spinning, every wheel rolls R/r per rad/s: 30·0.0508/0.26 = 5.8615 rad/s.
#[test]
fn the_x_drive_tops_out_slower_along_its_diagonal() {
    let table = robot_table("robots/omni4.yaml");
    assert_eq!(
        top_speed_lines(&table),
        [
            "top speeds, where the first wheel reaches its speed limit (max_speed, or the motor's free speed at V_b), unloaded:",
            "motion               top speed  set by",
            "+x fwd              2.1553 m/s  fl, rl, rr, fr",
            "+y left             2.1553 m/s  fl, rl, rr, fr",
            "+x+y diagonal       1.5240 m/s  rl, fr",
            "+phi spin ccw     5.8615 rad/s  fl, rl, rr, fr",
        ],
        "{table}"
    );
    // The sign checks stay the table's last lines (the README shows them as its end).
    assert!(
        table.find("top speeds") < table.find("wheel speeds [rad/s] for unit motions"),
        "{table}"
    );
}

/// mecanum_frc has no max_speed: its NEOs' free speed limits it, 55.4985 rad/s at the wheel
/// at 12 V (5676 rpm through 10.71:1, the motor table's `free ω`), r = 0.0762 m. A mecanum
/// wheel with 45° rollers turns (vx ± vy)/r: 55.4985·0.0762 = 4.2290 m/s forward and sideways,
/// and √2 times slower along the diagonal, 2.9903 m/s, where fl and rr stand. Spinning it turns
/// (a + b)/r per rad/s, a = 0.275, b = 0.25: 55.4985·0.0762/0.525 = 8.0552 rad/s.
#[test]
fn a_motor_without_max_speed_limits_the_chassis_at_its_free_speed() {
    let table = robot_table("robots/mecanum_frc.yaml");
    assert!(
        table.contains("fl     neo                10.71      12         55.4985"),
        "{table}"
    );
    assert_eq!(
        top_speed_lines(&table)[2..],
        [
            "+x fwd              4.2290 m/s  fl, fr, rl, rr",
            "+y left             4.2290 m/s  fl, fr, rl, rr",
            "+x+y diagonal       2.9903 m/s  fr, rl",
            "+phi spin ccw     8.0552 rad/s  fl, fr, rl, rr",
        ],
        "{table}"
    );
}

#[test]
fn a_robot_without_speed_limits_says_it_has_no_top_speed() {
    for robot in [
        "robots/mecanum.yaml",
        "robots/mixed.yaml",
        "robots/ros_omni3.yaml",
    ] {
        let table = robot_table(robot);
        assert_eq!(
            top_speed_lines(&table),
            [
                "top speeds: none (no wheel gives max_speed or a motor, so nothing bounds the wheel speeds)"
            ],
            "{robot}: {table}"
        );
    }
}

/// Every shipped robot on every shipped trajectory: a peaks row's `ok` is `-` exactly where
/// it shows neither max_speed nor max_torque, and no limit row has `-` beside its verdict.
#[test]
fn no_verdict_stands_beside_a_dash() {
    let listed = |dir: &str, ext: &[&str]| {
        let mut files: Vec<String> = std::fs::read_dir(root().join(dir))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| ext.iter().any(|x| e == *x)))
            .map(|p| format!("{dir}/{}", p.file_name().unwrap().to_string_lossy()))
            .collect();
        files.sort();
        files
    };
    let (mut peaks, mut dashes, mut limits) = (0, 0, 0);
    for robot in listed("robots", &["yaml"]) {
        for path in listed("trajectories", &["csv", "traj"]) {
            let out = omnidrive(root(), &["check", "--robot", &robot, &path], None);
            let report = text(&out.stdout);
            let mut in_peaks = false;
            for line in report.lines() {
                let cells: Vec<&str> = line.split_whitespace().collect();
                if cells.first() == Some(&"wheel") {
                    in_peaks = cells.get(1) == Some(&"peak");
                    continue;
                }
                let Some((&verdict, rest)) = cells.split_last() else {
                    in_peaks = false;
                    continue;
                };
                if in_peaks {
                    // wheel, peak |ω|, at t, max_speed, peak |T|, at t, max_torque, ok
                    let shows_none = cells[3] == "-" && cells[6] == "-";
                    assert_eq!(verdict == "-", shows_none, "{robot} {path}: {line}");
                    if shows_none {
                        dashes += 1;
                    }
                    peaks += 1;
                } else if verdict == "NO" || verdict == "yes" {
                    assert_ne!(rest.last(), Some(&"-"), "{robot} {path}: {line}");
                    limits += 1;
                }
            }
        }
    }
    // The walk saw both kinds of peaks row and the limit rows.
    assert!(
        peaks > 100 && dashes > 40 && limits > 100,
        "{peaks} {dashes} {limits}"
    );
}

/// The peaks row of a wheel whose voltage is exceeded but that has neither max_speed nor
/// max_torque used to say `NO` beside two `-`: omni4_dc on the S-curve breaks rl's voltage.
#[test]
fn an_exceeded_voltage_is_judged_in_its_own_row_not_beside_the_dashes() {
    let out = omnidrive(
        root(),
        &[
            "check",
            "--robot",
            "robots/omni4_dc.yaml",
            "trajectories/s_curve.csv",
        ],
        None,
    );
    assert_eq!(out.status.code(), Some(3));
    let report = text(&out.stdout);
    for row in [
        "rl          17.6119    3.960          -        0.6447    3.460          -       -",
        "rl     voltage          12 V       1.0564    3.640     1.0380      NO",
    ] {
        assert!(report.lines().any(|l| l == row), "{row}\n{report}");
    }
}

/// A limit that no slowdown keeps says so where its slowdown would be: rolling resistance
/// (22·9.80665·0.002/4 = 0.108 N·m a wheel) above a 0.1 N·m max_torque.
#[test]
fn a_limit_no_slowdown_keeps_reads_none_helps() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = std::fs::read_to_string(root().join("robots/mecanum.yaml"))
        .unwrap()
        .replace("inertia: 4.0e-4}", "inertia: 4.0e-4, max_torque: 0.1}");
    std::fs::write(dir.path().join("r.yaml"), yaml).unwrap();
    let path = root().join("trajectories/s_curve.csv");
    let out = omnidrive(
        dir.path(),
        &["check", "--robot", "r.yaml", path.to_str().unwrap()],
        None,
    );
    assert_eq!(out.status.code(), Some(3));
    let report = text(&out.stdout);
    assert!(
        report.contains("fl     torque        0.1 N·m       2.6094    3.180 none helps      NO"),
        "{report}"
    );
}

#[test]
fn the_help_says_what_lift_top_speeds_binding_and_as_printed_mean() {
    let help = |args: &[&str]| text(&omnidrive(root(), args, None).stdout);
    let check = help(&["check", "--help"]);
    for needle in [
        "The lift ratio is 1 − N_i/(M·g/N)",
        "0 where the wheel carries its share",
        "1 where it carries nothing and lifts off the floor",
        "A top speed is how fast the robot goes straight ahead (+x), sideways to the left (+y), \
         along the diagonal between them (m/s) or spinning in place (rad/s)",
        "its max_speed, or its motor's free speed at the battery voltage",
        "ok judges those two alone, `-` without either",
    ] {
        assert!(check.contains(needle), "{needle}\n{check}");
    }
    let retime = help(&["retime", "--help"]);
    for needle in [
        "A limit binds at a point of the path where some wheel is at 99 % or more of what \
         retime aims at, (1 − M)·the limit",
        "the shares may add up to more",
    ] {
        assert!(retime.contains(needle), "{needle}\n{retime}");
    }
    for command in ["convert", "check"] {
        for flag in ["--help", "-h"] {
            let h = help(&[command, flag]);
            let at = h.find("--as-printed").unwrap();
            let about = &h[at..h[at..].find("--standstill").unwrap() + at];
            assert!(
                about.contains("a roller wheel's rotation sign")
                    && about.contains("rolling resistance always braking forwards"),
                "{about}"
            );
            for word in ["document", "seed", "4.7", "2.16"] {
                assert!(!about.contains(word), "{word}: {about}");
            }
        }
    }
}
