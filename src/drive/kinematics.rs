//! Wheel speeds from the cart's motion: equations 1.10 and 4.7 through one Jacobian.
//!
//! J(φ) = J₀ · diag(Rot(−φ), 1), so J₀ is built once per robot and each sample only rotates
//! the world-frame velocity into the body frame (one sin/cos pair) and takes N dot products.

use crate::frame::{BodyTwist, WorldTwist, to_body};
use crate::model::{Convention, Robot};
use crate::path::State;

/// J₀ of a robot, row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    rows: Vec<[f64; 3]>,
}

impl Kinematics {
    /// J₀ of `robot` under `convention` (the robot built it when it was loaded).
    pub fn new(robot: &Robot, convention: Convention) -> Self {
        Kinematics {
            rows: robot.matrices(convention).j0.clone(),
        }
    }

    /// The rows of J₀, one per wheel.
    pub fn rows(&self) -> &[[f64; 3]] {
        &self.rows
    }

    /// Number of wheels.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Always false: a robot has at least three wheels.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// ω = J₀ · u for a body-frame twist u = (u, v, φ̇).
    #[inline]
    pub fn apply(&self, u: BodyTwist, out: &mut [f64]) {
        for (o, r) in out.iter_mut().zip(&self.rows) {
            *o = r[0] * u[0] + r[1] * u[1] + r[2] * u[2];
        }
    }

    /// Wheel speeds ω_i (rad/s) at heading φ for the world-frame twist (ẋ, ẏ, φ̇).
    pub fn wheel_speeds(&self, phi: f64, twist: WorldTwist, out: &mut [f64]) {
        self.wheel_speeds_at(phi.sin_cos(), twist, out);
    }

    /// Wheel accelerations ω̇_i (rad/s²) at state `s`, (sin φ, cos φ) already computed:
    /// J₀ times the rate of the body-frame twist, as the wheels' inertia takes it.
    pub fn wheel_accelerations_at(&self, sin_cos: (f64, f64), s: &State, out: &mut [f64]) {
        let du = twist_rate(sin_cos, s);
        for (o, r) in out.iter_mut().zip(&self.rows) {
            *o = r[0] * du[0] + r[1] * du[1] + r[2] * du[2];
        }
    }

    /// [`Kinematics::wheel_speeds`] with (sin φ, cos φ) already computed.
    #[inline]
    pub fn wheel_speeds_at(&self, sin_cos: (f64, f64), twist: WorldTwist, out: &mut [f64]) {
        self.apply(twist.to_body(sin_cos), out);
    }
}

/// d/dt of the body-frame twist: Rot(−φ)·a + φ̇·(v, −u), and φ̈.
#[inline]
pub(crate) fn twist_rate(sc: (f64, f64), s: &State) -> [f64; 3] {
    let [u, v] = to_body(sc, [s.vel[0], s.vel[1]]);
    let [au, av] = to_body(sc, [s.acc[0], s.acc[1]]);
    let dphi = s.vel[2];
    [au + dphi * v, av - dphi * u, s.acc[2]]
}
