//! A Choreo v3 `.traj` written from a timed path: what ChoreoLib
//! (`load_swerve_trajectory_string`) and PathPlannerLib (`fromChoreoTrajectory`) read.
//!
//! The bytes are deterministic: fields in a fixed order, numbers as Rust's shortest
//! round-trip form (serde_json), one sample to a line. Nothing is written unless every value
//! is finite and every sample has 4 module forces.

use std::io::Write;

use serde::Serialize;

use super::modules::quadrants;
use super::{Sample, VERSION, choreo};
use crate::error::{ChoreoProblem, Result};
use crate::model::Robot;

/// A trajectory to write.
#[derive(Debug, Clone, PartialEq)]
pub struct Written {
    /// The trajectory's name (ChoreoLib and PathPlannerLib find the file by it: use the
    /// file's stem).
    pub name: String,
    /// The samples, heading as continuous as wanted; `fx`, `fy` 4 each (FL, FR, BL, BR).
    pub samples: Vec<Sample>,
    /// Times of the waypoints, s (start and end when there are no others).
    pub waypoints: Vec<f64>,
    /// Index of the first sample of each split, `[0]` for one segment.
    pub splits: Vec<usize>,
    /// The `config` block.
    pub config: Config,
}

/// Choreo's robot model (`trajectory.config`, `RobotConfig` in Choreo's `src-core`), SI;
/// Choreo mirrors the left modules to the right.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Config {
    /// The front-left module's position (x, y), m.
    pub front_left: Module,
    /// The back-left module's position (x, y), m.
    pub back_left: Module,
    /// Mass, kg.
    pub mass: f64,
    /// Moment of inertia about the vertical axis, kg·m².
    pub inertia: f64,
    /// Gear ratio, motor turns per wheel turn.
    pub gearing: f64,
    /// Wheel radius, m.
    pub radius: f64,
    /// Motor top speed, motor rad/s.
    pub vmax: f64,
    /// Motor top torque, motor N·m (the wheel's is `tmax·gearing`).
    pub tmax: f64,
    /// Coefficient of friction of the wheels.
    pub cof: f64,
    /// Distances from the centre to the bumper's edges, m.
    pub bumper: Bumper,
    /// Track width for a differential drive, m.
    pub differential_track_width: f64,
}

/// A module's position in the body frame, m.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Module {
    /// Forward, m.
    pub x: f64,
    /// Left, m.
    pub y: f64,
}

/// Distances from the robot's centre to its bumper's edges, m.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Bumper {
    /// To the front edge, m.
    pub front: f64,
    /// To each side edge, m.
    pub side: f64,
    /// To the back edge, m.
    pub back: f64,
}

impl Config {
    /// The config of `robot` as far as it maps, zeros where it does not: mass and inertia
    /// of its body; the mean wheel radius; the FL and BL wheels' contact points for a robot
    /// whose 4 wheels map to modules; the first wheel's gearing, motor free speed at the
    /// battery (or its `max_speed`) and torque at the current limit or stall (or its
    /// `max_torque`, the lower of the two when both are given) expressed at the motor;
    /// `wheel_friction` as `cof`; the wheels' extent as the bumper (the real bumper is
    /// larger) and twice its side as the track width.
    pub fn of(robot: &Robot) -> Config {
        let wheels = robot.wheels();
        let n = wheels.len().max(1) as f64;
        let (front_left, back_left) = match quadrants(robot) {
            Ok([fl, _, bl, _]) => (module(robot, fl), module(robot, bl)),
            Err(_) => (Module::default(), Module::default()),
        };
        let body = robot.body();
        let extent =
            |f: fn([f64; 2]) -> f64| wheels.iter().map(|w| f(w.position)).fold(0.0, f64::max);
        let bumper = Bumper {
            front: extent(|p| p[0]),
            side: extent(|p| p[1].abs()),
            back: extent(|p| -p[0]),
        };
        let (gearing, vmax, tmax) = drive(robot);
        Config {
            front_left,
            back_left,
            mass: body.map_or(0.0, |b| b.mass()),
            inertia: body.map_or(0.0, |b| b.inertia()),
            gearing,
            radius: wheels.iter().map(|w| w.radius).sum::<f64>() / n,
            vmax,
            tmax,
            cof: body.and_then(|b| b.wheel_friction()).unwrap_or(0.0),
            bumper,
            differential_track_width: 2.0 * bumper.side,
        }
    }
}

/// Wheel `i`'s contact point as a module position.
fn module(robot: &Robot, i: usize) -> Module {
    let [x, y] = robot.wheels()[i].position;
    Module { x, y }
}

/// (gearing, vmax, tmax) of the first wheel: its motor's, limited by its own maxima.
fn drive(robot: &Robot) -> (f64, f64, f64) {
    let Some(w) = robot.wheels().first() else {
        return (0.0, 0.0, 0.0);
    };
    let lower = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    let battery = robot.battery_for(0);
    let (gearing, speed, torque) = match &w.motor {
        Some(m) => {
            let v = battery.unwrap_or(m.datasheet().nominal_voltage);
            let torque = m
                .torque_at_current_limit()
                .map_or(m.stall_torque(v), |t| t.min(m.stall_torque(v)));
            (m.gear_ratio(), Some(m.free_speed(v)), Some(torque))
        }
        None => (1.0, None, None),
    };
    let speed = lower(speed, w.max_speed).unwrap_or(0.0);
    let torque = lower(torque, w.max_torque).unwrap_or(0.0);
    (gearing, speed * gearing, torque / gearing)
}

/// Writes `traj` as a Choreo v3 document to `out`. Nothing is written when a value is not
/// finite or a sample's module forces are not 4 (the error names it by its JSON path).
pub fn write<W: Write>(mut out: W, traj: &Written) -> Result<()> {
    check(traj)?;
    let mut text = String::with_capacity(200 * traj.samples.len() + 1000);
    text.push_str("{\n");
    text.push_str(&format!(" \"name\":{},\n", json(&traj.name)));
    text.push_str(&format!(" \"version\":{VERSION},\n"));
    // No waypoints to regenerate from: Choreo's editor sees the snapshot equal to the
    // parameters and keeps the samples as they are.
    text.push_str(" \"snapshot\":{\"waypoints\":[],\"constraints\":[],\"targetDt\":0.05},\n");
    text.push_str(
        " \"params\":{\"waypoints\":[],\"constraints\":[],\"targetDt\":{\"exp\":\"0.05 s\",\
         \"val\":0.05}},\n",
    );
    text.push_str(" \"trajectory\":{\n");
    text.push_str(&format!("  \"config\":{},\n", json(&traj.config)));
    text.push_str("  \"sampleType\":\"Swerve\",\n");
    text.push_str(&format!("  \"waypoints\":{},\n", json(&traj.waypoints)));
    text.push_str("  \"samples\":[");
    for (i, s) in traj.samples.iter().enumerate() {
        text.push_str(if i == 0 { "\n   " } else { ",\n   " });
        text.push_str(&json(&Out::from(s)));
    }
    text.push_str("],\n");
    text.push_str(&format!("  \"splits\":{}\n", json(&traj.splits)));
    text.push_str(" },\n \"events\":[]\n}\n");
    out.write_all(text.as_bytes())?;
    out.flush()?;
    Ok(())
}

/// serde_json's compact text of `v`.
fn json<T: Serialize + ?Sized>(v: &T) -> String {
    // Plain structs, strings and finite numbers (checked) always serialize.
    serde_json::to_string(v).unwrap_or_default()
}

/// A sample as written, in Choreo's field order.
#[derive(Serialize)]
struct Out<'a> {
    t: f64,
    x: f64,
    y: f64,
    heading: f64,
    vx: f64,
    vy: f64,
    omega: f64,
    ax: f64,
    ay: f64,
    alpha: f64,
    fx: &'a [f64],
    fy: &'a [f64],
}

impl<'a> From<&'a Sample> for Out<'a> {
    fn from(s: &'a Sample) -> Self {
        Out {
            t: s.t,
            x: s.x,
            y: s.y,
            heading: s.heading,
            vx: s.vx,
            vy: s.vy,
            omega: s.omega,
            ax: s.ax,
            ay: s.ay,
            alpha: s.alpha,
            fx: &s.fx,
            fy: &s.fy,
        }
    }
}

/// Every number finite, every sample with 4 module forces.
fn check(traj: &Written) -> Result<()> {
    let finite = |at: String, v: f64| {
        if v.is_finite() {
            Ok(())
        } else {
            Err(choreo(at, ChoreoProblem::NotFinite { value: v }))
        }
    };
    for (i, s) in traj.samples.iter().enumerate() {
        let named = [
            ("t", s.t),
            ("x", s.x),
            ("y", s.y),
            ("heading", s.heading),
            ("vx", s.vx),
            ("vy", s.vy),
            ("omega", s.omega),
            ("ax", s.ax),
            ("ay", s.ay),
            ("alpha", s.alpha),
        ];
        for (name, v) in named {
            finite(format!("trajectory.samples[{i}].{name}"), v)?;
        }
        for (name, f) in [("fx", &s.fx), ("fy", &s.fy)] {
            if f.len() != 4 {
                return Err(choreo(
                    format!("trajectory.samples[{i}].{name}"),
                    ChoreoProblem::ModuleForces { found: f.len() },
                ));
            }
            for (j, &v) in f.iter().enumerate() {
                finite(format!("trajectory.samples[{i}].{name}[{j}]"), v)?;
            }
        }
    }
    for (i, &v) in traj.waypoints.iter().enumerate() {
        finite(format!("trajectory.waypoints[{i}]"), v)?;
    }
    let c = &traj.config;
    let config = [
        ("frontLeft.x", c.front_left.x),
        ("frontLeft.y", c.front_left.y),
        ("backLeft.x", c.back_left.x),
        ("backLeft.y", c.back_left.y),
        ("mass", c.mass),
        ("inertia", c.inertia),
        ("gearing", c.gearing),
        ("radius", c.radius),
        ("vmax", c.vmax),
        ("tmax", c.tmax),
        ("cof", c.cof),
        ("bumper.front", c.bumper.front),
        ("bumper.side", c.bumper.side),
        ("bumper.back", c.bumper.back),
        ("differentialTrackWidth", c.differential_track_width),
    ];
    for (name, v) in config {
        finite(format!("trajectory.config.{name}"), v)?;
    }
    Ok(())
}
