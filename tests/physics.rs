//! Physics as properties, each checked against a computation from the geometry that does not
//! go through the code under test (contact-point velocities, the force matrix A written out
//! from the wheel directions, virtual work).

mod common;

use std::f64::consts::PI;

use common::*;
use omnidrive::drive::Dynamics;
use omnidrive::drive::Kinematics;
use omnidrive::frame::{Pose, WorldAccel, WorldTwist};
use omnidrive::{Convention, Converter, Options, Robot, State};
use proptest::prelude::*;

/// A random robot, if it is usable and not so badly conditioned that rounding alone
/// (about cond(J₀)·ε in the pseudo-inverse) would approach the tolerances below.
fn load(wheels: &[GenWheel], body: Option<(f64, f64, f64)>) -> Option<Robot> {
    Robot::from_yaml(&general_yaml(wheels, body))
        .ok()
        .filter(|r| r.conditioning().condition_number < 1e5)
}

/// World-frame contact point and roller axis of wheel `w` at heading `phi`.
fn world_geometry(w: &GenWheel, phi: f64) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let (s, c) = phi.sin_cos();
    let p = [
        c * w.position[0] - s * w.position[1],
        s * w.position[0] + c * w.position[1],
    ];
    let tangent = [(phi + w.direction).cos(), (phi + w.direction).sin()];
    let axis = [
        (phi + w.direction + w.roller).cos(),
        (phi + w.direction + w.roller).sin(),
    ];
    (p, tangent, axis)
}

/// A smooth path with known derivatives: q_j(t) = a_j + b_j·t + c_j·sin(d_j·t).
#[derive(Debug, Clone, Copy)]
struct Smooth {
    coef: [[f64; 4]; 3],
}

impl Smooth {
    fn state(&self, t: f64) -> State {
        let mut s = State {
            t,
            ..State::default()
        };
        for (j, [a, b, c, d]) in self.coef.iter().copied().enumerate() {
            let (sn, cs) = (d * t).sin_cos();
            s.pose[j] = a + b * t + c * sn;
            s.vel[j] = b + c * d * cs;
            s.acc[j] = -c * d * d * sn;
        }
        s
    }
}

fn smooth_strategy() -> impl Strategy<Value = Smooth> {
    prop::array::uniform3(prop::array::uniform4(-1.5..1.5f64)).prop_map(|coef| Smooth { coef })
}

/// The force shares f = A⁺·F written out from the geometry (A's columns are the roller-axis
/// force and moment per unit wheel force), for the world-frame force `force` at heading `phi`.
fn force_shares(wheels: &[GenWheel], phi: f64, force: [f64; 3]) -> Vec<f64> {
    let a = nalgebra::DMatrix::from_fn(3, wheels.len(), |i, j| {
        let (p, _, axis) = world_geometry(&wheels[j], phi);
        let k = wheels[j].roller.cos();
        [
            axis[0] / k,
            axis[1] / k,
            (p[0] * axis[1] - p[1] * axis[0]) / k,
        ][i]
    });
    let f = a.pseudo_inverse(1e-300).unwrap() * nalgebra::Vector3::from(force);
    f.iter().copied().collect()
}

proptest! {

    /// With wheel inertia and rolling resistance: T_i − r_i·f_i − friction_i = J_w,i·ω̇_i,
    /// where f comes from the geometry, friction_i = sign(ω_i)·M·g·η/N and ω̇ is a central
    /// finite difference of ω along the path (error O(h²)); and the power balance
    /// Σ T_i·ω_i = F·q̇ + Σ friction_i·ω_i + Σ J_w,i·ω̇_i·ω_i.
    #[test]
    fn torque_is_force_share_plus_rolling_resistance_plus_wheel_spin(
        wheels in prop::collection::vec(inertial_wheel_strategy(), 3..=6),
        mass in 0.5..50.0f64,
        inertia in 0.01..2.0f64,
        eta in 1e-4..1e-2f64,
        path in smooth_strategy(),
        t in 0.0..5.0f64,
    ) {
        let robot = load(&wheels, Some((mass, inertia, eta)));
        prop_assume!(robot.is_some(), "unusable or badly conditioned robot");
        let robot = robot.unwrap();
        let kin = Kinematics::new(&robot, Convention::Corrected);
        let dynamics = Dynamics::new(&robot, Convention::Corrected, omnidrive::drive::STANDSTILL).unwrap();
        let n = wheels.len();
        let speeds = |s: &State| {
            let mut omega = vec![0.0; n];
            kin.wheel_speeds(s.pose[2], s.vel, &mut omega);
            omega
        };
        let state = path.state(t);
        let omega = speeds(&state);
        // Every wheel clearly rolling, so the sign of its rolling resistance is not in doubt.
        prop_assume!(
            wheels.iter().zip(&omega).all(|(w, o)| (w.radius * o).abs() > 1e-2),
            "a wheel near standstill"
        );
        let h = 1e-5;
        let (ahead, behind) = (speeds(&path.state(t + h)), speeds(&path.state(t - h)));
        let mut torque = vec![0.0; n];
        dynamics.torques(&kin, &state, &omega, &mut torque);
        let force = [mass * state.acc[0], mass * state.acc[1], inertia * state.acc[2]];
        let f = force_shares(&wheels, state.pose[2], force);
        let g = 9.80665;
        let scale = torque.iter().map(|t| t.abs()).fold(1.0, f64::max);
        let mut power = 0.0;
        let mut want = (0..3).map(|j| force[j] * state.vel[j]).sum::<f64>();
        for i in 0..n {
            let domega = (ahead[i] - behind[i]) / (2.0 * h);
            let friction = omega[i].signum() * mass * g * eta / n as f64;
            let spin = wheels[i].inertia * domega;
            let rest = torque[i] - wheels[i].radius * f[i] - friction;
            // The central difference is good to h²·|ω⁽³⁾|/6, plus rounding ε·|ω|/h.
            let tol = 1e-6 * scale + 1e-9 * wheels[i].inertia * omega[i].abs() / h;
            prop_assert!(
                (rest - spin).abs() <= tol,
                "wheel {i}: T − r·f − friction = {rest}, J_w·ω̇ = {spin}"
            );
            power += torque[i] * omega[i];
            want += friction * omega[i] + spin * omega[i];
        }
        let power_scale = scale * omega.iter().map(|o| o.abs()).fold(1.0, f64::max) * n as f64;
        prop_assert!(
            (power - want).abs() <= 1e-6 * power_scale,
            "Σ T·ω = {power}, F·q̇ + friction + spin = {want}"
        );
    }

    /// (v_M, l) = 0 for every wheel: the contact point does not slip along the roller axis.
    #[test]
    fn no_slip_along_every_roller_axis(
        wheels in wheels_strategy(),
        phi in -10.0..10.0f64,
        twist in prop::array::uniform3(-3.0..3.0f64),
    ) {
        let robot = load(&wheels, None);
        prop_assume!(robot.is_some(), "unusable or badly conditioned robot");
        let robot = robot.unwrap();
        let kin = Kinematics::new(&robot, Convention::Corrected);
        let mut omega = vec![0.0; wheels.len()];
        kin.wheel_speeds(phi, WorldTwist(twist), &mut omega);
        for (w, om) in wheels.iter().zip(&omega) {
            let (p, tangent, axis) = world_geometry(w, phi);
            // Velocity of the body point over the contact, minus the wheel's own rolling.
            let vm = [
                twist[0] - twist[2] * p[1] - w.radius * om * tangent[0],
                twist[1] + twist[2] * p[0] - w.radius * om * tangent[1],
            ];
            let slip = vm[0] * axis[0] + vm[1] * axis[1];
            prop_assert!(slip.abs() < 1e-9, "slip {slip} along the roller axis");
        }
    }

    /// A·f = F and Σ T_i·ω_i = F·q̇ (η = 0, J_w = 0), with A written out from the geometry.
    #[test]
    fn forces_balance_and_power_is_conserved(
        wheels in wheels_strategy(),
        mass in 0.5..50.0f64,
        inertia in 0.01..2.0f64,
        phi in -10.0..10.0f64,
        vel in prop::array::uniform3(-3.0..3.0f64),
        acc in prop::array::uniform3(-5.0..5.0f64),
    ) {
        let robot = load(&wheels, Some((mass, inertia, 0.0)));
        prop_assume!(robot.is_some(), "unusable or badly conditioned robot");
        let robot = robot.unwrap();
        let kin = Kinematics::new(&robot, Convention::Corrected);
        let dynamics = Dynamics::new(&robot, Convention::Corrected, omnidrive::drive::STANDSTILL).unwrap();
        let n = wheels.len();
        let (mut omega, mut torque) = (vec![0.0; n], vec![0.0; n]);
        kin.wheel_speeds(phi, WorldTwist(vel), &mut omega);
        let state = State { t: 0.0, pose: Pose([0.3, -0.2, phi]), vel: WorldTwist(vel), acc: WorldAccel(acc) };
        dynamics.torques(&kin, &state, &omega, &mut torque);
        let force = [mass * acc[0], mass * acc[1], inertia * acc[2]];
        let mut af = [0.0; 3];
        for (w, t) in wheels.iter().zip(&torque) {
            let (p, _, axis) = world_geometry(w, phi);
            let f = t / w.radius;
            let k = w.roller.cos();
            af[0] += f * axis[0] / k;
            af[1] += f * axis[1] / k;
            af[2] += f * (p[0] * axis[1] - p[1] * axis[0]) / k;
        }
        let scale = force.iter().map(|f| f.abs()).fold(1.0, f64::max);
        for j in 0..3 {
            assert_close(af[j], force[j], scale, "A·f vs F");
        }
        let power: f64 = torque.iter().zip(&omega).map(|(t, o)| t * o).sum();
        let want: f64 = (0..3).map(|j| force[j] * vel[j]).sum();
        assert_close(power, want, scale * 10.0, "Σ T·ω vs F·q̇");
    }

    /// A rigid rotation and translation of the whole path leaves every wheel speed unchanged.
    #[test]
    fn wheel_speeds_are_invariant_under_a_rigid_motion_of_the_path(
        wheels in wheels_strategy(),
        coef in prop::array::uniform9(-1.0..1.0f64),
        gamma in -PI..PI,
        shift in prop::array::uniform2(-5.0..5.0f64),
    ) {
        let robot = load(&wheels, None);
        prop_assume!(robot.is_some(), "unusable or badly conditioned robot");
        let robot = robot.unwrap();
        let (sg, cg) = gamma.sin_cos();
        let (mut a, mut b) = (String::from("t,x,y,phi\n"), String::from("t,x,y,phi\n"));
        for k in 0..40 {
            let t = k as f64 * 0.05;
            let x = coef[0] * t + coef[1] * t * t + coef[2] * (2.0 * t).sin();
            let y = coef[3] * t + coef[4] * t * t + coef[5] * (3.0 * t).cos();
            let phi = coef[6] * t + coef[7] * t * t + coef[8] * t.sin();
            a += &format!("{t:?},{x:?},{y:?},{phi:?}\n");
            let (xr, yr) = (cg * x - sg * y + shift[0], sg * x + cg * y + shift[1]);
            b += &format!("{t:?},{xr:?},{yr:?},{:?}\n", phi + gamma);
        }
        let conv = Converter::new(&robot, Options::default()).unwrap();
        let run = |text: &str| {
            let mut out = Vec::new();
            conv.run(text.as_bytes(), &mut out).unwrap();
            parse_csv(&String::from_utf8(out).unwrap()).1
        };
        let (ra, rb) = (run(&a), run(&b));
        let scale = ra.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
        for (x, y) in ra.iter().zip(&rb) {
            for (u, v) in x.iter().zip(y) {
                prop_assert!((u - v).abs() <= 1e-8 * scale, "{u} vs {v}");
            }
        }
    }

    /// Erratum 1: a standard mecanum cart spinning counter-clockwise turns its left wheels
    /// backwards and its right wheels forwards; the printed sign of equation 4.7 does the opposite.
    #[test]
    fn mecanum_spin_turns_left_wheels_backwards(
        a in 0.1..0.5f64, b in 0.1..0.5f64, r in 0.03..0.1f64, rate in 0.1..3.0f64,
    ) {
        let alpha = b.atan2(a).to_degrees();
        let dist = a.hypot(b);
        let wheel = |name: &str, al: f64, de: f64| {
            format!("  - {{name: {name}, radius: {r:?}, distance: {dist:?}, alpha: {al:?}, delta: {de:?}}}\n")
        };
        let yaml = format!(
            "model: roller\nangle_unit: deg\nwheels:\n{}{}{}{}",
            wheel("fl", alpha, -45.0),
            wheel("fr", -alpha, 45.0),
            wheel("rl", 180.0 - alpha, 45.0),
            wheel("rr", alpha - 180.0, -45.0)
        );
        let robot = Robot::from_yaml(&yaml).unwrap();
        let mut omega = [0.0; 4];
        Kinematics::new(&robot, Convention::Corrected).wheel_speeds(0.7, WorldTwist([0.0, 0.0, rate]), &mut omega);
        // The textbook mecanum inverse kinematics: ω = ∓(a + b)·φ̇ / r.
        let want = (a + b) * rate / r;
        for (got, sign) in omega.iter().zip([-1.0, 1.0, -1.0, 1.0]) {
            assert_close(*got, sign * want, want, "spin wheel speed");
        }
        Kinematics::new(&robot, Convention::AsPrinted).wheel_speeds(0.7, WorldTwist([0.0, 0.0, rate]), &mut omega);
        prop_assert!(omega[0] > 0.0 && omega[2] > 0.0 && omega[1] < 0.0 && omega[3] < 0.0);
    }
}

/// `--as-printed` changes exactly what the errata say: for omni wheels only the friction sign
/// (s_i = +1 instead of sign ω_i), for roller wheels also the rotation term of ω.
#[test]
fn as_printed_differs_exactly_where_the_errata_say() {
    let root = env!("CARGO_MANIFEST_DIR");
    let path = std::fs::read_to_string(format!("{root}/trajectories/s_curve.csv")).unwrap();
    for name in ["kiwi", "mecanum"] {
        let text = std::fs::read_to_string(format!("{root}/robots/{name}.yaml")).unwrap();
        let robot = Robot::from_yaml(&text).unwrap();
        let body = robot.body().unwrap();
        let n = robot.wheels().len();
        let run = |convention| {
            let options = Options {
                convention,
                emit: omnidrive::convert::Emit {
                    state: true,
                    ..Default::default()
                },
                ..Options::default()
            };
            let mut out = Vec::new();
            Converter::new(&robot, options)
                .unwrap()
                .run(path.as_bytes(), &mut out)
                .unwrap();
            parse_csv(&String::from_utf8(out).unwrap()).1
        };
        let (fixed, printed) = (run(Convention::Corrected), run(Convention::AsPrinted));
        let friction = body.mass() * body.gravity() * body.rolling_resistance() / n as f64;
        for (c, p) in fixed.iter().zip(&printed) {
            assert_eq!(
                c[..10],
                p[..10],
                "the state does not depend on the convention"
            );
            let dphi = c[6];
            for (i, w) in robot.wheels().iter().enumerate() {
                let (oc, op) = (c[10 + i], p[10 + i]);
                if name == "kiwi" {
                    assert_eq!(oc, op, "omni wheel speeds are unaffected");
                    // SPEC 2's standstill rule: no rolling resistance below |r·ω| = 1e-3 m/s.
                    let s = if (w.radius * oc).abs() < 1e-3 {
                        0.0
                    } else {
                        oc.signum()
                    };
                    let (tc, tp) = (c[10 + n + i], p[10 + n + i]);
                    assert_close(tp - tc, (1.0 - s) * friction, 1.0, "friction term");
                } else {
                    // Rotation term R·sin(δ−α)·φ̇/(r cos δ) flips sign.
                    let [px, py] = w.position;
                    let spin =
                        (px * w.roller.sin() - py * w.roller.cos()) / (w.radius * w.roller.cos());
                    assert_close(oc - op, 2.0 * spin * dphi, 1.0, "roller rotation term");
                }
            }
        }
    }
}
