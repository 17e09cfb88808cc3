use proptest::prelude::*;

use super::{MECANUM, mecanum};
use crate::drive::{Dynamics, STANDSTILL};
use crate::frame::{Pose, WorldAccel, WorldTwist};
use crate::model::{Convention, Robot};
use crate::path::State;
use crate::planner::choreo::*;

#[test]
fn wheels_map_to_modules_by_their_quadrant_or_not_at_all() {
    assert_eq!(ModuleMap::of(&mecanum()).wheels(), Some([0, 1, 2, 3]));
    assert_eq!(ModuleMap::of(&mecanum()).note(), None);
    // Listed rear first, the map follows the positions.
    let lines: Vec<&str> = MECANUM.lines().collect();
    let (head, wheels) = lines.split_at(lines.len() - 4);
    let reordered = [head, &[wheels[3], wheels[2], wheels[1], wheels[0]]].concat();
    let robot = Robot::from_yaml(&reordered.join("\n")).unwrap();
    assert_eq!(ModuleMap::of(&robot).wheels(), Some([3, 2, 1, 0]));
    let kiwi = Robot::from_yaml(include_str!("../../../../robots/kiwi.yaml")).unwrap();
    let map = ModuleMap::of(&kiwi);
    assert_eq!(map.note(), Some(NoForces::WheelCount(3)));
    assert!(map.note().unwrap().to_string().contains("3 wheels"));
    let massless = format!(
        "model: roller\nangle_unit: deg\nwheels:\n{}",
        wheels.join("\n")
    )
    .replace(",  inertia: 1.2e-3", "")
    .replace(", inertia: 1.2e-3", "");
    let map = ModuleMap::of(&Robot::from_yaml(&massless).unwrap());
    assert_eq!(map.note(), Some(NoForces::NoMass));
}

proptest! {
    #[test]
    fn the_pushes_sum_to_mass_times_acceleration_and_their_moments_to_the_torque(
        phi in -4.0..4.0f64,
        vel in prop::array::uniform3(-3.0..3.0f64),
        acc in prop::array::uniform3(-10.0..10.0f64),
    ) {
        let robot = mecanum();
        let dynamics = Dynamics::new(&robot, Convention::Corrected, STANDSTILL).unwrap();
        let body = robot.body().unwrap();
        let s = State {
            t: 0.0,
            pose: Pose([1.0, 2.0, phi]),
            vel: WorldTwist(vel),
            acc: WorldAccel(acc),
        };
        let map = ModuleMap::of(&robot);
        let (fx, fy) = map.forces(&dynamics, &s);
        let (sin, cos) = phi.sin_cos();
        let (mut sum, mut moment) = ([0.0, 0.0], 0.0);
        for (m, &w) in map.wheels().unwrap().iter().enumerate() {
            let [px, py] = robot.wheels()[w].position;
            let (x, y) = (cos * px - sin * py, sin * px + cos * py);
            sum = [sum[0] + fx[m], sum[1] + fy[m]];
            moment += x * fy[m] - y * fx[m];
        }
        let scale = body.mass() * 10.0;
        prop_assert!((sum[0] - body.mass() * acc[0]).abs() < 1e-9 * scale);
        prop_assert!((sum[1] - body.mass() * acc[1]).abs() < 1e-9 * scale);
        prop_assert!((moment - body.inertia() * acc[2]).abs() < 1e-9 * scale);
    }
}

/// A sample at `t` whose every field is a different number, forces `f`.
fn numbered(t: f64, f: f64) -> Sample {
    Sample {
        t,
        x: t + 0.1,
        y: t + 0.2,
        heading: t + 0.3,
        vx: 1.5,
        vy: -2.25,
        omega: 1e-7,
        ax: 0.0,
        ay: -0.0,
        alpha: 12.0,
        fx: vec![f, 2.0 * f, 3.0 * f, 4.0 * f],
        fy: vec![-f, 0.0, 0.5, 1e21],
    }
}

fn written(samples: Vec<Sample>) -> Written {
    Written {
        name: "line \"a\"".into(),
        waypoints: vec![samples[0].t, samples[samples.len() - 1].t],
        samples,
        splits: vec![0],
        config: Config::default(),
    }
}

fn bytes(traj: &Written) -> Vec<u8> {
    let mut out = Vec::new();
    write(&mut out, traj).unwrap();
    out
}

#[test]
fn the_writer_writes_these_bytes() {
    let text = String::from_utf8(bytes(&written(vec![
        numbered(0.0, 1.0),
        numbered(0.02, 0.5),
    ])))
    .unwrap();
    let expected = r#"{
 "name":"line \"a\"",
 "version":3,
 "snapshot":{"waypoints":[],"constraints":[],"targetDt":0.05},
 "params":{"waypoints":[],"constraints":[],"targetDt":{"exp":"0.05 s","val":0.05}},
 "trajectory":{
  "config":{"frontLeft":{"x":0.0,"y":0.0},"backLeft":{"x":0.0,"y":0.0},"mass":0.0,"inertia":0.0,"gearing":0.0,"radius":0.0,"vmax":0.0,"tmax":0.0,"cof":0.0,"bumper":{"front":0.0,"side":0.0,"back":0.0},"differentialTrackWidth":0.0},
  "sampleType":"Swerve",
  "waypoints":[0.0,0.02],
  "samples":[
   {"t":0.0,"x":0.1,"y":0.2,"heading":0.3,"vx":1.5,"vy":-2.25,"omega":1e-7,"ax":0.0,"ay":-0.0,"alpha":12.0,"fx":[1.0,2.0,3.0,4.0],"fy":[-1.0,0.0,0.5,1e+21]},
   {"t":0.02,"x":0.12000000000000001,"y":0.22,"heading":0.32,"vx":1.5,"vy":-2.25,"omega":1e-7,"ax":0.0,"ay":-0.0,"alpha":12.0,"fx":[0.5,1.0,1.5,2.0],"fy":[-0.5,0.0,0.5,1e+21]}],
  "splits":[0]
 },
 "events":[]
}
"#;
    assert_eq!(text, expected);
}

#[test]
fn the_written_document_has_choreos_schema_fields() {
    let out = bytes(&written(vec![numbered(0.0, 1.0), numbered(0.5, 2.0)]));
    let doc: serde_json::Value = serde_json::from_slice(&out).unwrap();
    let keys =
        |v: &serde_json::Value| -> Vec<String> { v.as_object().unwrap().keys().cloned().collect() };
    let mut top = keys(&doc);
    top.sort();
    assert_eq!(
        top,
        [
            "events",
            "name",
            "params",
            "snapshot",
            "trajectory",
            "version"
        ]
    );
    assert_eq!(doc["version"], 3);
    let traj = &doc["trajectory"];
    assert_eq!(traj["sampleType"], "Swerve");
    let mut config = keys(&traj["config"]);
    config.sort();
    assert_eq!(
        config,
        [
            "backLeft",
            "bumper",
            "cof",
            "differentialTrackWidth",
            "frontLeft",
            "gearing",
            "inertia",
            "mass",
            "radius",
            "tmax",
            "vmax"
        ]
    );
    let sample = &traj["samples"][1];
    let mut fields = keys(sample);
    fields.sort();
    assert_eq!(
        fields,
        [
            "alpha", "ax", "ay", "fx", "fy", "heading", "omega", "t", "vx", "vy", "x", "y"
        ]
    );
    assert_eq!(sample["fx"].as_array().unwrap().len(), 4);
    assert_eq!(traj["splits"], serde_json::json!([0]));
    assert_eq!(traj["waypoints"], serde_json::json!([0.0, 0.5]));
    assert_eq!(doc["events"], serde_json::json!([]));
}

#[test]
fn nothing_is_written_for_a_nan_or_three_module_forces() {
    let mut samples = vec![numbered(0.0, 1.0), numbered(0.5, 2.0)];
    samples[1].vx = f64::NAN;
    let mut out = Vec::new();
    let e = write(&mut out, &written(samples.clone())).unwrap_err();
    assert_eq!(
        e.to_string(),
        "Choreo trajectory: trajectory.samples[1].vx: NaN cannot be written: JSON numbers are \
         finite"
    );
    assert!(out.is_empty());
    samples[1].vx = 0.0;
    samples[0].fy.pop();
    let e = write(&mut out, &written(samples.clone())).unwrap_err();
    assert_eq!(
        e.to_string(),
        "Choreo trajectory: trajectory.samples[0].fy: 3 module forces given; Choreo takes 4 \
         (FL, FR, BL, BR)"
    );
    samples[0].fy.push(0.0);
    let mut traj = written(samples);
    traj.config.mass = f64::INFINITY;
    assert!(
        write(&mut out, &traj)
            .unwrap_err()
            .to_string()
            .contains("trajectory.config.mass: inf cannot be written")
    );
    assert!(out.is_empty());
}

proptest! {
    #[test]
    fn a_written_trajectory_reads_back_bit_for_bit(
        steps in prop::collection::vec((1e-4..0.1f64, -3.0..3.0f64, any::<f64>()), 2..40),
        split in 0usize..40,
    ) {
        let (mut t, mut heading) = (-1.0, 2.0);
        let samples: Vec<Sample> = steps
            .iter()
            .map(|&(dt, turn, free)| {
                t += dt;
                heading += turn;
                // Any digits, within the reader's bounds (positions 1e4 m, the rest 1e6).
                let free = if free.is_finite() { free % 1e3 } else { 0.0 };
                let [a, b, c] = [free, free / 3.0, -free * 1e-10];
                Sample {
                    t, x: a, y: b, heading, vx: c, vy: dt * 7.1, omega: turn / dt,
                    ax: a * 0.5, ay: b - c, alpha: -a,
                    fx: vec![a, b, c, dt], fy: vec![turn, -0.0, 1e-300, 5e-324],
                }
            })
            .collect();
        let mut traj = written(samples);
        if split >= 1 && split + 1 < traj.samples.len() {
            traj.splits = vec![0, split];
        }
        let back = read(&bytes(&traj)).unwrap();
        let bits = |s: &Sample| -> Vec<u64> {
            [s.t, s.x, s.y, s.heading, s.vx, s.vy, s.omega, s.ax, s.ay, s.alpha]
                .iter()
                .chain(&s.fx)
                .chain(&s.fy)
                .map(|v| v.to_bits())
                .collect()
        };
        prop_assert_eq!(back.samples.len(), traj.samples.len());
        for (a, b) in back.samples.iter().zip(&traj.samples) {
            prop_assert_eq!(bits(a), bits(b));
        }
        prop_assert_eq!(&back.name, &traj.name);
        prop_assert_eq!(&back.splits, &traj.splits);
        prop_assert_eq!(&back.waypoints, &traj.waypoints);
    }
}

#[test]
fn the_config_is_the_robots_as_far_as_it_maps() {
    let c = Config::of(&mecanum());
    // The wheels' contact points: 0.371652 m at ±42.273689° and ±137.726311°.
    assert!((c.front_left.x - 0.275).abs() < 1e-6 && (c.front_left.y - 0.25).abs() < 1e-6);
    assert!((c.back_left.x + 0.275).abs() < 1e-6 && (c.back_left.y - 0.25).abs() < 1e-6);
    assert_eq!(
        (c.mass, c.radius, c.gearing, c.cof),
        (54.0, 0.0762, 10.71, 1.0)
    );
    // A NEO at 12 V: free speed 5676 rpm at the motor; at 40 A, k_t·(40 − 1.8)·η_g with
    // k_t = 2.6/(105 − 1.8) N·m/A, at the motor.
    assert!(
        (c.vmax - 5676.0 * std::f64::consts::TAU / 60.0).abs() < 1e-9,
        "{}",
        c.vmax
    );
    let kt = 2.6 / (105.0 - 1.8);
    assert!((c.tmax - kt * 38.2 * 0.9).abs() < 1e-12, "{}", c.tmax);
    assert!((c.bumper.front - 0.275).abs() < 1e-6 && (c.bumper.back - 0.275).abs() < 1e-6);
    assert!((c.differential_track_width - 0.5).abs() < 1e-6);
    assert!(c.inertia > 0.0);
    let kiwi = Config::of(&Robot::from_yaml(include_str!("../../../../robots/kiwi.yaml")).unwrap());
    assert_eq!(
        (kiwi.front_left, kiwi.back_left),
        (Module::default(), Module::default())
    );
    assert_eq!((kiwi.mass, kiwi.cof, kiwi.gearing), (8.5, 0.8, 20.0));
}

#[test]
fn a_state_and_its_forces_make_a_sample_that_reads_back_as_the_state() {
    let robot = mecanum();
    let dynamics = Dynamics::new(&robot, Convention::Corrected, STANDSTILL).unwrap();
    let state = State {
        t: 0.25,
        pose: Pose([1.0, 2.0, 0.5]),
        vel: WorldTwist([0.5, -0.25, 1.0]),
        acc: WorldAccel([2.0, 1.0, -3.0]),
    };
    let forces = ModuleMap::of(&robot).forces(&dynamics, &state);
    let next = State { t: 0.5, ..state };
    let samples = vec![Sample::of(&state, forces), Sample::of(&next, forces)];
    assert_eq!(samples[0].fx, forces.0);
    assert_eq!(samples[0].fy, forces.1);
    let back = read(&bytes(&written(samples))).unwrap();
    assert_eq!(back.states(None).unwrap()[1], (next, 1));
}
