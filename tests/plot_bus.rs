//! `omnidrive plot` with a battery that sags (SPEC 12): a bus voltage panel with the brownout
//! line labelled, from the `bus_voltage` column that `convert --emit electrical` writes, or
//! from a planner's file that plot converts for `--robot`; none where the bus stays level.

mod common;

use common::*;

/// The SVG `plot` writes in a temporary folder for `args` (its output is `p.svg`).
fn plotted(args: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let out = omnidrive(dir.path(), &[args, &["-o", "p.svg"]].concat(), None);
    assert!(out.status.success(), "{}", text(&out.stderr));
    std::fs::read_to_string(dir.path().join("p.svg")).unwrap()
}

/// A robot file in `dir`: the shipped sagging robot with `battery` instead of its own.
fn robot_with(dir: &std::path::Path, battery: &str) -> String {
    let yaml = std::fs::read_to_string(root().join("robots/mecanum_frc_sag.yaml"))
        .unwrap()
        .replace(
            "battery: {voltage: 12.6, resistance: 0.018, brownout: 6.8}",
            battery,
        );
    let path = dir.join("robot.yaml");
    std::fs::write(&path, yaml).unwrap();
    path.display().to_string()
}

#[test]
fn a_sagging_battery_gets_a_bus_voltage_panel_with_its_brownout_line() {
    let robot = root()
        .join("robots/mecanum_frc_sag.yaml")
        .display()
        .to_string();
    let traj = root()
        .join("trajectories/frc_mecanum_example.traj")
        .display()
        .to_string();
    // A planner's file, converted by plot for the robot.
    let svg = plotted(&["plot", "--robot", &robot, &traj]);
    for want in ["Bus voltage", "bus voltage V_bus [V]", "brownout 6.8 V"] {
        assert!(svg.contains(want), "no {want:?} in the plot");
    }
    // A file converted with --emit electrical, plotted without the robot: the panel from its
    // bus_voltage column (the brownout is the robot's, so no line).
    let dir = tempfile::tempdir().unwrap();
    let out = omnidrive(
        dir.path(),
        &[
            "convert",
            "--robot",
            &robot,
            "--emit",
            "electrical",
            &traj,
            "-o",
            "wheels.csv",
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let wheels = dir.path().join("wheels.csv").display().to_string();
    let svg = plotted(&["plot", &wheels]);
    assert!(svg.contains("Bus voltage") && !svg.contains("brownout"));
    let svg = plotted(&["plot", "--robot", &robot, &wheels]);
    assert!(svg.contains("Bus voltage") && svg.contains("brownout 6.8 V"));
}

#[test]
fn a_battery_without_resistance_gets_no_bus_voltage_panel() {
    let dir = tempfile::tempdir().unwrap();
    let robot = robot_with(dir.path(), "battery: {voltage: 12.6, brownout: 6.8}");
    let traj = root()
        .join("trajectories/frc_mecanum_example.traj")
        .display()
        .to_string();
    let svg = plotted(&["plot", "--robot", &robot, &traj]);
    assert!(
        svg.contains("Motor voltages"),
        "the electrical panels are there"
    );
    assert!(!svg.contains("Bus voltage") && !svg.contains("brownout"));
}
