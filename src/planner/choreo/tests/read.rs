use super::SWERVE;
use crate::error::Result;
use crate::planner::choreo::*;

const CHOREOLIB_TEST: &str = include_str!("../../../../tests/data/choreo/swerve_test.traj");
const DIFFERENTIAL: &str = include_str!("../../../../tests/data/choreo/differential.traj");
const SWERVE_V2: &str = include_str!("../../../../tests/data/choreo/swerve_v2.traj");

fn message(text: &str) -> String {
    read(text.as_bytes()).unwrap_err().to_string()
}

/// A v3 swerve document with `samples` (JSON text of the array) and `splits`.
fn doc(samples: &str, splits: &str) -> String {
    format!(
        "{{\"name\":\"t\",\"version\":3,\"trajectory\":{{\"sampleType\":\"Swerve\",\
         \"waypoints\":[0.0],\"samples\":{samples},\"splits\":{splits}}},\"events\":[]}}"
    )
}

/// A sample's JSON at time `t` and heading `h`, everything else 0.
fn at(t: &str, h: f64) -> String {
    format!(
        "{{\"t\":{t},\"x\":0,\"y\":0,\"heading\":{h},\"vx\":0,\"vy\":0,\"omega\":0,\"ax\":0,\
         \"ay\":0,\"alpha\":0,\"fx\":[0,0,0,0],\"fy\":[0,0,0,0]}}"
    )
}

#[test]
fn choreos_own_v3_file_reads_with_its_samples_waypoints_and_split() {
    let traj = read(SWERVE.as_bytes()).unwrap();
    assert_eq!(traj.name, "swerve");
    assert_eq!(traj.samples.len(), 55);
    assert_eq!((traj.samples[0].t, traj.samples[54].t), (0.0, 1.19651));
    assert_eq!(traj.waypoints, [0.0, 1.19616, 1.19651]);
    assert_eq!(traj.splits, [0]);
    // Sample 12 as the file spells it.
    let s = &traj.samples[12];
    assert_eq!(
        (s.t, s.x, s.y, s.heading),
        (0.53163, 1.80444, 1.80495, 1.36847)
    );
    assert_eq!((s.vx, s.vy, s.omega), (2.91613, 3.0205, 1.83628));
    assert_eq!((s.ax, s.ay, s.alpha), (4.73456, 4.78451, -17.67975));
    assert_eq!(s.fx, [120.66824, 30.12423, 24.17615, 147.16564]);
    let (state, index) = traj.states(None).unwrap()[12];
    assert_eq!(index, 12);
    assert_eq!(state.pose.0, [1.80444, 1.80495, 1.36847]);
    assert_eq!(state.vel.0, [2.91613, 3.0205, 1.83628]);
    assert_eq!(state.acc.0, [4.73456, 4.78451, -17.67975]);
    assert_eq!(traj.poses(Some(0)).unwrap()[12], (0.53163, state.pose.0));
}

#[test]
fn choreolibs_test_file_without_splits_gets_split_zero() {
    let traj = read(CHOREOLIB_TEST.as_bytes()).unwrap();
    assert_eq!(traj.name, "test");
    assert_eq!(traj.samples.len(), 17);
    assert_eq!(traj.samples[16].t, 1.3926677138988457);
    assert_eq!(traj.splits, [0]);
    assert_eq!(traj.segment(Some(0)).unwrap().len(), 17);
}

#[test]
fn a_differential_file_and_other_versions_are_refused_naming_what_they_are() {
    assert_eq!(
        message(DIFFERENTIAL),
        "Choreo trajectory: trajectory.sampleType: sampleType Differential is not read; only \
         Swerve samples (x, y, heading, vx, vy, omega, ax, ay, alpha) are"
    );
    assert_eq!(
        message(SWERVE_V2),
        "Choreo trajectory: version: version 2 is not known; this reader reads 3"
    );
    // The beta files' version is a string.
    let beta = doc("[]", "[]").replace("\"version\":3", "\"version\":\"v2025.0.0\"");
    assert_eq!(
        message(&beta),
        "Choreo trajectory: version: version \"v2025.0.0\" is not known; this reader reads 3"
    );
    let never_generated = doc("[]", "[]").replace("\"Swerve\"", "null");
    assert!(message(&never_generated).contains("trajectory.sampleType: sampleType null is not"));
    let missing = doc("[]", "[]").replace("\"sampleType\":\"Swerve\",", "");
    assert!(message(&missing).contains("trajectory.sampleType: sampleType missing is not"));
    // No object at all (serde would read a struct from an array).
    assert_eq!(
        message("[3, {\"trajectory\": {\"sampleType\": \"Swerve\"}}]"),
        "Choreo trajectory: a Choreo trajectory is a JSON object"
    );
}

#[test]
fn bad_json_and_bad_fields_are_located() {
    let broken = SWERVE.replacen("\"version\":3,", "\"version\":3", 1);
    assert_eq!(
        message(&broken),
        "Choreo trajectory: line 4, column 2: not valid JSON: expected `,` or `}`"
    );
    let two = format!("[{},\n{}]", at("0", 0.0), at("1", 0.0));
    let mistyped = doc(&two, "[0]").replacen("\"vx\":0", "\"vx\":\"fast\"", 2);
    let mistyped = mistyped.replacen("\"vx\":\"fast\"", "\"vx\":0", 1);
    assert_eq!(
        message(&mistyped),
        "Choreo trajectory: trajectory.samples[1].vx (line 2, column 42): invalid type: string \
         \"fast\", expected f64"
    );
    let missing = doc(&two, "[0]").replacen("\"alpha\":0,", "", 1);
    assert!(
        message(&missing).starts_with("Choreo trajectory: trajectory.samples[0] (line 1,"),
        "{}",
        message(&missing)
    );
    assert!(message(&missing).ends_with("missing field `alpha`"));
}

#[test]
fn nan_and_non_increasing_times_and_too_few_samples_are_refused() {
    // JSON has no NaN: a file that writes one is not JSON, and says where.
    let nan = doc(&format!("[{},\n{}]", at("0", 0.0), at("NaN", 0.0)), "[0]");
    assert_eq!(
        message(&nan),
        "Choreo trajectory: trajectory.samples (line 2, column 6): not valid JSON: expected \
         value"
    );
    let back = doc(
        &format!("[{},{},{}]", at("0", 0.0), at("0.5", 0.0), at("0.5", 0.0)),
        "[0]",
    );
    assert_eq!(
        message(&back),
        "Choreo trajectory: trajectory.samples[2].t: t = 0.5 s does not come after the \
         previous sample's 0.5 s"
    );
    assert_eq!(
        message(&doc(&format!("[{}]", at("0", 0.0)), "[0]")),
        "Choreo trajectory: trajectory.samples: the trajectory has 1 sample; at least 2 are \
         needed"
    );
}

/// The real file with its one split moved to sample 20, or `splits` given.
fn split_at(splits: &str) -> Result<Trajectory> {
    read(SWERVE.replace("\"splits\":[0]", splits).as_bytes())
}

#[test]
fn splits_are_segments_sharing_their_boundary_sample_as_choreolib_cuts_them() {
    assert!(SWERVE.contains("\"splits\":[0]"));
    let traj = split_at("\"splits\":[0, 20]").unwrap();
    assert_eq!(traj.splits, [0, 20]);
    assert_eq!(traj.segment(None).unwrap().len(), 55);
    let first = traj.segment(Some(0)).unwrap();
    let second = traj.segment(Some(1)).unwrap();
    assert_eq!((first.len(), second.len()), (21, 35));
    assert_eq!(first[20], second[0]);
    let states = traj.states(Some(1)).unwrap();
    assert_eq!((states[0].1, states[34].1), (20, 54));
    assert_eq!(states[0].0.t, traj.samples[20].t);
    assert_eq!(
        traj.segment(Some(2)).unwrap_err().to_string(),
        "Choreo trajectory: trajectory.splits: there is no split 2: the trajectory has 2 splits \
         (0 to 1)"
    );
    assert!(traj.states(Some(5)).is_err() && traj.poses(Some(2)).is_err());
    // A split file without the leading 0, as ChoreoLib takes it.
    assert_eq!(split_at("\"splits\":[20]").unwrap().splits, [0, 20]);
}

#[test]
fn splits_past_the_samples_or_out_of_order_are_refused_by_path() {
    assert_eq!(
        split_at("\"splits\":[0, 54]").unwrap_err().to_string(),
        "Choreo trajectory: trajectory.splits[1]: split at sample 54 is not after the previous \
         split and before the last of the 55 samples"
    );
    assert!(
        split_at("\"splits\":[0, 30, 10]")
            .unwrap_err()
            .to_string()
            .starts_with("Choreo trajectory: trajectory.splits[2]: split at sample 10")
    );
    let mistyped = split_at("\"splits\":[0, -1]").unwrap_err().to_string();
    assert!(mistyped.starts_with("Choreo trajectory: trajectory.splits[1] (line"));
}

#[test]
fn the_heading_is_unwrapped_into_a_continuous_angle() {
    let h = [3.0, -3.0, -2.5, 3.1];
    let samples: Vec<String> = (0..4).map(|i| at(&i.to_string(), h[i])).collect();
    let traj = read(doc(&format!("[{}]", samples.join(",")), "[0]").as_bytes()).unwrap();
    let tau = std::f64::consts::TAU;
    let got: Vec<f64> = traj.poses(None).unwrap().iter().map(|p| p.1[2]).collect();
    assert_eq!(got, [3.0, -3.0 + tau, -2.5 + tau, 3.1]);
}

/// (x_{k+1} − x_{k−1})/(t_{k+1} − t_{k−1}): the central difference of `f` at `k`.
fn central(t: &[f64], f: &[f64], k: usize) -> f64 {
    (f[k + 1] - f[k - 1]) / (t[k + 1] - t[k - 1])
}

#[test]
fn the_velocities_and_accelerations_agree_with_the_differentiated_poses() {
    // Choreo's samples obey its integrator: translation x_{k+1} = x_k + v_k·h + a_k·h²/2,
    // v_{k+1} = v_k + a_k·h, heading θ_{k+1} = θ_k + ω_k·h. On a uniform step the central
    // difference of the positions is then v_k + (a_k − a_{k−1})·h/4 and of the heading
    // ω_k − α_{k−1}·h/2, of the velocities (a_k + a_{k−1})/2: the stencil's error here, plus
    // the 1e-5 rounding of every value (t included) over the step.
    let traj = read(SWERVE.as_bytes()).unwrap();
    let states = traj.states(None).unwrap();
    let t: Vec<f64> = states.iter().map(|s| s.0.t).collect();
    let mut checked = 0;
    for k in 1..27 {
        let (h, s0, s) = (t[k + 1] - t[k], &states[k - 1].0, &states[k].0);
        for j in 0..3 {
            let pose: Vec<f64> = states.iter().map(|s| s.0.pose[j]).collect();
            let vel: Vec<f64> = states.iter().map(|s| s.0.vel[j]).collect();
            let stencil = if j < 2 {
                (s.acc[j] - s0.acc[j]).abs() * h / 4.0
            } else {
                s0.acc[j].abs() * h / 2.0
            };
            let rounding = 2e-5 * (1.0 + vel[k].abs() + s.acc[j].abs()) / h;
            let dv = central(&t, &pose, k) - s.vel[j];
            assert!(
                dv.abs() <= stencil + rounding,
                "{k} {j}: {dv} {stencil} {rounding}"
            );
            let da = central(&t, &vel, k) - (s.acc[j] + s0.acc[j]) / 2.0;
            assert!(da.abs() <= rounding, "{k} {j}: {da} {rounding}");
            checked += 1;
        }
    }
    assert_eq!(checked, 78);
}

#[test]
fn choreos_generator_writes_module_forces_in_its_own_fl_bl_br_fr_order() {
    // Noticed, not relied on: ChoreoLib documents (and mirrors) fx, fy as FL, FR, BL, BR,
    // but the moment of Choreo's first sample about the centre is J·α only in trajoptlib's
    // module order FL, BL, BR, FR. The writer follows ChoreoLib.
    let traj = read(SWERVE.as_bytes()).unwrap();
    let s = &traj.samples[0];
    let (mass, inertia, a) = (68.0388555, 6.0, 0.2794);
    let sum: f64 = s.fx.iter().sum();
    assert!((sum - mass * s.ax).abs() < 0.01, "{sum}");
    let moment =
        |p: [[f64; 2]; 4]| -> f64 { (0..4).map(|i| p[i][0] * s.fy[i] - p[i][1] * s.fx[i]).sum() };
    let trajopt = moment([[a, a], [-a, a], [-a, -a], [a, -a]]);
    let choreolib = moment([[a, a], [a, -a], [-a, a], [-a, -a]]);
    assert!((trajopt - inertia * s.alpha).abs() < 0.01, "{trajopt}");
    assert!((choreolib - inertia * s.alpha).abs() > 20.0, "{choreolib}");
}

/// Values no robot on a field has, and waypoints out of order or outside the samples' times,
/// are refused at their place (a 1e308 acceleration made NaN torques downstream).
#[test]
fn absurd_values_and_waypoints_are_refused_at_their_place() {
    let two = format!("[{},{}]", at("0", 0.0), at("1", 0.0));
    let far = doc(&two, "[0]").replacen("\"x\":0", "\"x\":2e4", 1);
    assert_eq!(
        message(&far),
        "Choreo trajectory: trajectory.samples[0].x: 20000 is beyond what a robot on a field \
         can have (at most 10000 in magnitude is read)"
    );
    let hard = doc(&two, "[0]").replacen("\"ax\":0", "\"ax\":1e308", 2);
    assert!(message(&hard).starts_with("Choreo trajectory: trajectory.samples[0].ax: "));
    let force = doc(&two, "[0]").replacen("\"fy\":[0,0,0,0]", "\"fy\":[0,0,-3e6,0]", 1);
    assert!(message(&force).starts_with("Choreo trajectory: trajectory.samples[0].fy[2]: "));
    let late = doc(&two, "[0]").replace("\"waypoints\":[0.0]", "\"waypoints\":[0.0,5]");
    assert_eq!(
        message(&late),
        "Choreo trajectory: trajectory.waypoints[1]: a waypoint at t = 5 s is before the \
         waypoint before it, or outside the samples' times (0 to 1 s)"
    );
    let back = doc(&two, "[0]").replace("\"waypoints\":[0.0]", "\"waypoints\":[0.5,0.2]");
    assert!(message(&back).starts_with("Choreo trajectory: trajectory.waypoints[1]: "));
    let edge = doc(&two, "[0]").replace("\"waypoints\":[0.0]", "\"waypoints\":[0,0.5,1.000001]");
    assert_eq!(
        read(edge.as_bytes()).unwrap().waypoints,
        [0.0, 0.5, 1.000001]
    );
}
