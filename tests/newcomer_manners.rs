//! The small manners a newcomer meets first: `diff` in pipelines, numbers printed as a person
//! writes them, and `gen` taking negative sizes and refusing rates that do not fit.

mod common;

use common::{omnidrive, root, text};

#[test]
fn diff_reads_standard_input_and_quiet_sets_only_the_status() {
    let golden = "tests/golden/kiwi__spin.csv";
    let same = std::fs::read(root().join(golden)).unwrap();
    let out = omnidrive(root(), &["diff", golden, "-"], Some(&same));
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let mut changed = text(&same).replacen("4.0", "4.5", 1).into_bytes();
    if changed == same {
        changed = text(&same).replacen(",0.0", ",0.5", 1).into_bytes();
    }
    let out = omnidrive(root(), &["diff", golden, "-", "-q"], Some(&changed));
    assert_eq!(out.status.code(), Some(1));
    assert!(out.stdout.is_empty() && out.stderr.is_empty());
    let out = omnidrive(root(), &["diff", "-", "-"], Some(&same));
    assert_eq!(out.status.code(), Some(2), "both on standard input");
}

#[test]
fn diff_of_a_column_neither_file_has_is_a_usage_error() {
    let golden = "tests/golden/kiwi__spin.csv";
    let out = omnidrive(
        root(),
        &["diff", golden, golden, "--columns", "omega_9"],
        None,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("--columns names 'omega_9'"),
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn diff_reports_errors_as_plain_numbers() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.csv"), "t,x\n0,1\n1,2\n").unwrap();
    std::fs::write(dir.path().join("b.csv"), "t,x\n0,1\n1,9.805\n").unwrap();
    let out = omnidrive(dir.path(), &["diff", "a.csv", "b.csv"], None);
    let report = text(&out.stdout);
    assert!(report.contains("|a - e| = 7.805)"), "{report}");
    assert!(!report.contains("e0"), "{report}");
}

#[test]
fn precision_never_writes_a_negative_zero() {
    let out = omnidrive(
        root(),
        &[
            "convert",
            "--robot",
            "robots/mecanum.yaml",
            "trajectories/s_curve.csv",
            "--precision",
            "3",
        ],
        None,
    );
    assert!(out.status.success());
    let csv = text(&out.stdout);
    assert!(csv.lines().count() > 100);
    assert!(
        !csv.split([',', '\n']).any(|c| c == "-0.000"),
        "a -0.000 cell"
    );
}

#[test]
fn check_prints_the_mass_properties_as_written() {
    let out = omnidrive(root(), &["check", "--robot", "robots/kiwi.yaml"], None);
    let report = text(&out.stdout);
    assert!(report.contains("body inertia 0.153425 kg·m²"), "{report}");
    assert!(!report.contains("00000000"), "{report}");
}

#[test]
fn gen_takes_negative_sizes_and_refuses_rates_that_do_not_fit() {
    let out = omnidrive(
        root(),
        &[
            "gen",
            "line",
            "--length",
            "-2",
            "--duration",
            "2",
            "--rate",
            "5",
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).trim_end().ends_with("2.0,-2.0,0.0,0.0"),
        "{}",
        text(&out.stdout)
    );
    let out = omnidrive(
        root(),
        &[
            "gen",
            "circle",
            "--radius",
            "-1",
            "--duration",
            "2",
            "--rate",
            "5",
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let out = omnidrive(
        root(),
        &["gen", "line", "--duration", "1.05", "--rate", "10"],
        None,
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("does not divide --duration"),
        "{}",
        text(&out.stderr)
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn common_unit_mistakes_are_warned_about_and_quiet_silences_them() {
    let dir = tempfile::tempdir().unwrap();
    // A planner's yaw in degrees, read as radians.
    let out = omnidrive(
        root(),
        &[
            "convert",
            "--robot",
            "robots/mecanum.yaml",
            "trajectories/jittered_deg.csv",
        ],
        None,
    );
    assert!(out.status.success());
    assert!(
        text(&out.stderr).contains("is it in degrees? Then pass --heading-unit deg"),
        "{}",
        text(&out.stderr)
    );
    let quiet = omnidrive(
        root(),
        &[
            "convert",
            "--robot",
            "robots/mecanum.yaml",
            "trajectories/jittered_deg.csv",
            "-q",
        ],
        None,
    );
    assert!(quiet.stderr.is_empty());
    assert_eq!(quiet.stdout, out.stdout, "a warning changes no number");
    let right = omnidrive(
        root(),
        &[
            "convert",
            "--robot",
            "robots/mecanum.yaml",
            "trajectories/jittered_deg.csv",
            "--heading-unit",
            "deg",
        ],
        None,
    );
    assert!(right.stderr.is_empty(), "{}", text(&right.stderr));
    // Degrees in a radian robot file.
    let deg_in_rad = std::fs::read_to_string(root().join("robots/omni4.yaml"))
        .unwrap()
        .replace("angle_unit: deg", "angle_unit: rad");
    std::fs::write(dir.path().join("rad.yaml"), deg_in_rad).unwrap();
    let out = omnidrive(dir.path(), &["check", "--robot", "rad.yaml"], None);
    assert!(
        text(&out.stderr).contains("more than a full turn; degrees need `angle_unit: deg`"),
        "{}",
        text(&out.stderr)
    );
    // Mecanum rollers on the wrong wheels.
    let mirrored = std::fs::read_to_string(root().join("robots/mecanum.yaml"))
        .unwrap()
        .replace("delta: -45", "delta: X")
        .replace("delta: 45", "delta: -45")
        .replace("delta: X", "delta: 45");
    std::fs::write(dir.path().join("mirrored.yaml"), mirrored).unwrap();
    let out = omnidrive(dir.path(), &["check", "--robot", "mirrored.yaml"], None);
    assert!(out.status.success());
    assert!(
        text(&out.stderr).contains("probably") || text(&out.stderr).contains("mirrored"),
        "{}",
        text(&out.stderr)
    );
    let shipped = omnidrive(root(), &["check", "--robot", "robots/mecanum.yaml"], None);
    assert!(shipped.stderr.is_empty(), "{}", text(&shipped.stderr));
}

#[test]
fn convert_help_answers_the_first_questions() {
    let out = omnidrive(root(), &["convert", "--help"], None);
    let help = text(&out.stdout);
    for needle in [
        "phi, psi, theta, yaw or heading",
        "t, vx_body, vy_body, omega",
        "Exit status",
        "--heading-unit deg",
    ] {
        assert!(help.contains(needle), "{needle}");
    }
    let diff = text(&omnidrive(root(), &["diff", "--help"], None).stdout);
    assert!(
        diff.contains("[default: 1e-9]") && diff.contains("[default: 1e-12]"),
        "{diff}"
    );
}

#[test]
fn messages_name_standard_output_on_a_full_disk_and_suggest_the_tab_delimiter() {
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let out = common::command(
            root(),
            &[
                "convert",
                "--robot",
                "robots/mecanum.yaml",
                "trajectories/s_curve.csv",
            ],
        )
        .stdout(full)
        .output()
        .unwrap();
        assert_eq!(out.status.code(), Some(1));
        let err = text(&out.stderr);
        assert!(
            err.starts_with("omnidrive: standard output: No space left"),
            "{err}"
        );
        assert!(!err.contains("s_curve.csv"), "{err}");
    }
    let tsv = b"t\tx\ty\tphi\n0\t0\t0\t0\n1\t1\t0\t0\n2\t2\t0\t0\n";
    let out = omnidrive(
        root(),
        &["convert", "--robot", "robots/mecanum.yaml"],
        Some(tsv),
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("pass --delimiter tab"),
        "{}",
        text(&out.stderr)
    );
    let ok = omnidrive(
        root(),
        &[
            "convert",
            "--robot",
            "robots/mecanum.yaml",
            "--delimiter",
            "tab",
        ],
        Some(tsv),
    );
    assert!(ok.status.success(), "{}", text(&ok.stderr));
}

#[test]
fn the_readme_names_no_document_the_repository_lacks_and_installs_before_use() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    assert!(!readme.contains("omnidirectional-wheel-models"));
    let install = readme
        .find("cargo install --locked --path .")
        .expect("an install step");
    let first_use = readme.find("omnidrive gen").expect("a first use");
    assert!(install < first_use, "install before the first use");
    let cargo = std::fs::read_to_string(root().join("Cargo.toml")).unwrap();
    assert!(cargo.contains("rust-version = \"1.89\"") && readme.contains("Rust 1.89"));
}

/// The README's table of motor presets is the code's (neo_vortex's free current is 3.615 A in
/// WPILib 2026; a table written once by hand drifts).
#[test]
fn readme_motor_presets_are_the_codes() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let rows: Vec<Vec<String>> = readme
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            l.split('|')
                .map(|c| c.trim().trim_matches('`').to_string())
                .filter(|c| !c.is_empty())
                .collect()
        })
        .collect();
    for &(name, d) in omnidrive::model::motor::PRESETS {
        assert_eq!(
            d.nominal_voltage, 12.0,
            "{name}: the README says V_n 12 V each"
        );
        let row = rows
            .iter()
            .find(|r| r[0] == name)
            .unwrap_or_else(|| panic!("{name} is not in the README's preset table"));
        let numbers: Vec<f64> = row[1..].iter().map(|c| c.parse().unwrap()).collect();
        assert_eq!(
            numbers,
            [
                d.stall_torque,
                d.stall_current,
                d.free_current,
                d.free_speed_rpm
            ],
            "{name}"
        );
    }
}
