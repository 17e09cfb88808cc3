//! The retime solver's own run time (SPEC 11), for comparison with `toppra`'s
//! `compute_parameterization` on the same path and grid (`scripts/bench_retime.sh`):
//!
//!   cargo run --release --example retime_solver -- ROBOT.yaml PATH.csv [RUNS] [MARGIN]
//!
//! Prints the grid points, the best-of-RUNS (default 20) time of the set-up (the grid, every
//! point's wheel terms, speed caps and, without motors, its limits as lines) and of the passes (backward and forward, the first
//! solution before `check` and its repair), in seconds, and the first solution's duration.

use omnidrive::Robot;
use omnidrive::io::Columns;
use omnidrive::path::PathOptions;
use omnidrive::path::read::poses;
use omnidrive::retime::solver_timing;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [robot, path, rest @ ..] = &args[..] else {
        return Err("usage: retime_solver ROBOT.yaml PATH.csv [RUNS] [MARGIN]".into());
    };
    let robot = Robot::from_yaml(&std::fs::read_to_string(robot)?)?;
    let runs = rest.first().map_or(Ok(20), |r| r.parse())?;
    let margin = rest.get(1).map_or(Ok(0.005), |m| m.parse())?;
    let file = std::fs::File::open(path)?;
    let samples = poses(file, b',', &Columns::default(), PathOptions::default())?;
    let poses: Vec<[f64; 3]> = samples.iter().map(|s| s.1).collect();
    let t = solver_timing(&robot, &poses, margin, runs)?;
    println!(
        "points {} setup_s {:.6} passes_s {:.6} duration_s {:.6}",
        t.points, t.setup, t.passes, t.duration
    );
    Ok(())
}
