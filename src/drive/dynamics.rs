//! Wheel torques from the cart's acceleration: equations 2.2–2.17 for every wheel kind.
//!
//! F = B·ü is shared out over the wheels by the Moore–Penrose pseudo-inverse of A = Jᵀ·diag(r)
//! (equation 2.10; for N = 3 it is A⁻¹). Since A(φ) = diag(Rot(φ), 1)·A₀ with A₀ = J₀ᵀ·diag(r),
//! A(φ)⁺ = A₀⁺·diag(Rot(−φ), 1): the pseudo-inverse is taken once per robot and each sample only
//! rotates F into the body frame. Rolling resistance opposes each wheel's motion (erratum 2),
//! and the wheel's own inertia adds J_w,i·ω̇_i with ω̇ the exact derivative along the path.

use super::kinematics::Kinematics;
use crate::frame::to_body;
use crate::model::{Convention, Robot};
use crate::path::State;

/// Below this |ω_i| (rad/s) a wheel counts as standing still and feels no rolling resistance.
pub const STANDSTILL: f64 = 1e-9;

/// Everything the torque computation needs that depends on the robot alone.
#[derive(Debug, Clone, PartialEq)]
pub struct Dynamics {
    /// Rows of diag(r)·A₀⁺: T_inertial,i = row_i · F_body.
    force_rows: Vec<[f64; 3]>,
    /// Radii r_i.
    radii: Vec<f64>,
    /// Rolling-resistance force M·g·η/(N·r_i) at the top of each wheel (equation 2.14).
    resistance: Vec<f64>,
    /// J_w,i.
    wheel_inertia: Vec<f64>,
    mass: f64,
    body_inertia: f64,
    convention: Convention,
}

impl Dynamics {
    /// The torque map of `robot` under `convention`, or `None` for a robot without mass.
    pub fn new(robot: &Robot, convention: Convention) -> Option<Self> {
        let body = robot.body.as_ref()?;
        let n = robot.wheels.len();
        let radii: Vec<f64> = robot.wheels.iter().map(|w| w.radius).collect();
        let force_rows = robot.matrices(convention).torque.clone();
        let weight = body.mass * body.gravity * body.rolling_resistance;
        Some(Dynamics {
            force_rows,
            resistance: radii.iter().map(|r| weight / (n as f64 * r)).collect(),
            radii,
            wheel_inertia: robot.wheels.iter().map(|w| w.inertia).collect(),
            mass: body.mass,
            body_inertia: body.inertia,
            convention,
        })
    }

    /// The rolling-resistance part of wheel `i`'s torque at speed `omega`:
    /// r_i·s_i·M·g·η/(N·r_i), with s_i = sign ω_i (0 at standstill), or +1 as printed.
    /// It does not change when the same path is run slower.
    pub fn resistance_torque(&self, i: usize, omega: f64) -> f64 {
        let sign = match self.convention {
            Convention::AsPrinted => 1.0,
            Convention::Corrected if omega.abs() < STANDSTILL => 0.0,
            Convention::Corrected => omega.signum(),
        };
        self.radii[i] * (sign * self.resistance[i])
    }

    /// Wheel torques T_i (N·m) for the state `s`, given the wheel speeds ω already computed
    /// for it.
    ///
    /// T_i = r_i·(f_i + s_i·M·g·η/(N·r_i)) + J_w,i·ω̇_i, with f = A⁺·B·ü.
    pub fn torques(&self, kinematics: &Kinematics, s: &State, omega: &[f64], out: &mut [f64]) {
        self.torques_at(kinematics, s.pose[2].sin_cos(), s, omega, out);
    }

    /// [`Dynamics::torques`] with (sin φ, cos φ) already computed.
    #[inline]
    pub fn torques_at(
        &self,
        kinematics: &Kinematics,
        sc: (f64, f64),
        s: &State,
        omega: &[f64],
        out: &mut [f64],
    ) {
        let [u, v] = to_body(sc, [s.vel[0], s.vel[1]]);
        let [au, av] = to_body(sc, [s.acc[0], s.acc[1]]);
        let dphi = s.vel[2];
        let ddphi = s.acc[2];
        // Body-frame force and moment.
        let force = [self.mass * au, self.mass * av, self.body_inertia * ddphi];
        // d/dt of the body-frame twist: Rot(−φ)·a + φ̇·(v, −u).
        let du = [au + dphi * v, av - dphi * u, ddphi];
        for i in 0..out.len() {
            let fr = &self.force_rows[i];
            let inertial = fr[0] * force[0] + fr[1] * force[1] + fr[2] * force[2];
            let row = &kinematics.rows()[i];
            let domega = row[0] * du[0] + row[1] * du[1] + row[2] * du[2];
            out[i] =
                inertial + self.resistance_torque(i, omega[i]) + self.wheel_inertia[i] * domega;
        }
    }
}
