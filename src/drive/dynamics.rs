//! Wheel torques from the cart's acceleration: equations 2.2–2.17 for every wheel kind, with
//! the centre of mass off the reference point and the normal loads of SPEC 9.
//!
//! F = B·ü is shared out over the wheels by the Moore–Penrose pseudo-inverse of A = Jᵀ·diag(r)
//! (equation 2.10; for N = 3 it is A⁻¹). Since A(φ) = diag(Rot(φ), 1)·A₀ with A₀ = J₀ᵀ·diag(r),
//! A(φ)⁺ = A₀⁺·diag(Rot(−φ), 1): the pseudo-inverse is taken once per robot and each sample only
//! rotates F into the body frame. Rolling resistance opposes each wheel's motion (erratum 2),
//! is zero for a wheel at rest (SPEC 2's standstill rule), and the wheel's own inertia adds
//! J_w,i·ω̇_i with ω̇ the exact derivative along the path.

use super::kinematics::{Kinematics, twist_rate};
use crate::frame::{Pose, WorldAccel, WorldTwist, to_body, to_world};
use crate::model::{Convention, Robot};
use crate::path::State;

/// Default contact speed |r_i·ω_i| (m/s) below which a wheel is not rolling (`--standstill`).
pub const STANDSTILL: f64 = 1e-3;

/// Everything the torque computation needs that depends on the robot alone.
#[derive(Debug, Clone, PartialEq)]
pub struct Dynamics {
    /// Rows of diag(r)·A₀⁺: T_inertial,i = row_i · F_body.
    force_rows: Vec<[f64; 3]>,
    /// Radii r_i.
    radii: Vec<f64>,
    /// 1/(r_i·cos δ_i): the force along the roller axis per unit wheel torque.
    traction_scale: Vec<f64>,
    /// Rolling-resistance force M·g·η/(N·r_i) at the top of each wheel (equation 2.14).
    resistance: Vec<f64>,
    /// J_w,i.
    wheel_inertia: Vec<f64>,
    /// (cos, sin) of each roller axis β_i + δ_i in the body frame.
    axes: Vec<[f64; 2]>,
    mass: f64,
    body_inertia: f64,
    convention: Convention,
    /// v_ε, m/s.
    standstill: f64,
    /// c in the body frame, m.
    com: [f64; 2],
    /// The normal loads follow the centre of mass (SPEC 9) rather than M·g/N each.
    load_model: bool,
    /// Rows of P⁺ (see [`crate::model::Body::load_map`]).
    load_map: Vec<[f64; 3]>,
    /// Each wheel's share of the weight, N: M·g/N, or P⁺'s first column · M·g.
    static_load: Vec<f64>,
    /// h·M, kg·m: the inertial moment's lever per unit acceleration of the centre of mass.
    height_mass: f64,
    /// η, m.
    eta: f64,
}

/// One wheel at one state, split into what running the path k times slower scales by 1/k²
/// (`dynamic`) and what it leaves alone (`static`, the weight and the rolling resistance on it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Split {
    /// Rolling resistance on the static load, N·m.
    pub static_torque: f64,
    /// Traction g_i = f_i / cos δ_i along the roller axis, N (all inertial).
    pub traction: f64,
    /// The weight's share of the normal load, N.
    pub static_load: f64,
    /// The inertial moments' share of the normal load, N.
    pub dynamic_load: f64,
}

/// One wheel along a path q(s) at one point, as affine functions of the path acceleration s̈
/// (`a`) and the squared path speed ṡ² (`u`): q̇ = q'·ṡ, q̈ = q'·s̈ + q''·ṡ².
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PathTerms {
    /// ω_i per unit ṡ (rad/s per m/s of path speed).
    pub speed: f64,
    /// Cart share and wheel spin of T_i: [per a, per u] (no rolling resistance).
    pub torque: [f64; 2],
    /// g_i: [per a, per u].
    pub traction: [f64; 2],
    /// N_i: [weight share, per a, per u].
    pub load: [f64; 3],
}

/// The body-frame wrench of one state and the acceleration of the centre of mass.
struct Wrench {
    /// F_body (x, y) and the moment M_t about the body origin.
    force: [f64; 3],
    /// a_c in the body frame.
    acc_com: [f64; 2],
}

impl Dynamics {
    /// The torque map of `robot` under `convention` with standstill speed `standstill` (m/s),
    /// or `None` for a robot without mass.
    pub fn new(robot: &Robot, convention: Convention, standstill: f64) -> Option<Self> {
        let body = robot.body()?;
        let n = robot.wheels().len();
        let radii: Vec<f64> = robot.wheels().iter().map(|w| w.radius).collect();
        let force_rows = robot.matrices(convention).torque.clone();
        let weight = body.mass() * body.gravity() * body.rolling_resistance();
        let static_load = (0..n)
            .map(|i| {
                if body.load_model() {
                    body.load_map()[i][0] * (body.mass() * body.gravity())
                } else {
                    body.mass() * body.gravity() / n as f64
                }
            })
            .collect();
        Some(Dynamics {
            force_rows,
            resistance: radii.iter().map(|r| weight / (n as f64 * r)).collect(),
            traction_scale: robot
                .wheels()
                .iter()
                .map(|w| 1.0 / (w.radius * w.roller.cos()))
                .collect(),
            radii,
            wheel_inertia: robot.wheels().iter().map(|w| w.inertia).collect(),
            axes: robot
                .wheels()
                .iter()
                .map(|w| {
                    let (sin, cos) = w.axis_angle().sin_cos();
                    [cos, sin]
                })
                .collect(),
            mass: body.mass(),
            body_inertia: body.inertia(),
            convention,
            standstill,
            com: body.center_of_mass(),
            load_model: body.load_model(),
            load_map: body.load_map().to_vec(),
            static_load,
            height_mass: body.com_height() * body.mass(),
            eta: body.rolling_resistance(),
        })
    }

    /// True when wheel `i` at speed `omega` rolls: its contact speed |r_i·ω_i| ≥ v_ε.
    pub fn rolls(&self, i: usize, omega: f64) -> bool {
        (self.radii[i] * omega).abs() >= self.standstill
    }

    /// The least ω_i² at which wheel `i` rolls ((v_ε/r_i)²).
    pub fn rolling_speed_squared(&self, i: usize) -> f64 {
        (self.standstill / self.radii[i]).powi(2)
    }

    /// s_i: sign ω_i for a rolling wheel, 0 at standstill; +1 always as printed.
    pub fn sign(&self, i: usize, omega: f64) -> f64 {
        match self.convention {
            Convention::AsPrinted => 1.0,
            Convention::Corrected if !self.rolls(i, omega) => 0.0,
            Convention::Corrected => omega.signum(),
        }
    }

    /// Wheel torques T_i (N·m) for the state `s`, given the wheel speeds ω already computed
    /// for it.
    ///
    /// T_i = r_i·f_i + s_i·η·N_i + J_w,i·ω̇_i, with f = A⁺·F; with the document's uniform
    /// loads N_i = M·g/N this is r_i·(f_i + s_i·M·g·η/(N·r_i)) + J_w,i·ω̇_i (equation 2.17).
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
        let wrench = self.wrench(sc, s);
        let du = twist_rate(sc, s);
        for i in 0..out.len() {
            let inertial = dot(&self.force_rows[i], &wrench.force);
            let domega = dot(&kinematics.rows()[i], &du);
            let rolling = if self.load_model {
                let [n0, n1] = self.load(i, &wrench);
                self.sign(i, omega[i]) * self.eta * (n0 + n1)
            } else {
                self.radii[i] * (self.sign(i, omega[i]) * self.resistance[i])
            };
            out[i] = inertial + rolling + self.wheel_inertia[i] * domega;
        }
    }

    /// η·N_i of the weight alone: the rolling resistance torque (N·m) that wheel `i` must
    /// overcome to start rolling (SPEC 13's k_S), 0 for a wheel the weight lifts.
    pub fn static_rolling_torque(&self, i: usize) -> f64 {
        self.eta * self.static_load[i].max(0.0)
    }

    /// Normal loads N_i (N) and traction g_i (N) of every wheel at state `s`.
    pub fn loads_at(&self, sc: (f64, f64), s: &State, load: &mut [f64], traction: &mut [f64]) {
        let wrench = self.wrench(sc, s);
        for i in 0..load.len() {
            let [n0, n1] = self.load(i, &wrench);
            load[i] = n0 + n1;
            traction[i] = self.traction(i, &wrench);
        }
    }

    /// Each wheel's push on the robot in the world frame (N, x and y) at state `s`: the
    /// traction g_i along its roller axis l_i (SPEC 9), rotated by φ. With f = A⁺·F the pushes
    /// sum to F = M·a_c and their moments about the body origin to M_t; Choreo's module forces.
    pub fn pushes(&self, s: &State, out: &mut [[f64; 2]]) {
        let sc = s.pose[2].sin_cos();
        let wrench = self.wrench(sc, s);
        for (i, push) in out.iter_mut().enumerate() {
            let g = self.traction(i, &wrench);
            let [lx, ly] = self.axes[i];
            *push = to_world(sc, [g * lx, g * ly]);
        }
    }

    /// Every wheel's static torque, traction and load split by how they scale with a slower
    /// run (see [`Split`]); `omega` gives the signs of the rolling resistance. The torque's
    /// dynamic part is T_i minus the static one.
    pub fn split_at(&self, sc: (f64, f64), s: &State, omega: &[f64], out: &mut [Split]) {
        let wrench = self.wrench(sc, s);
        for (i, split) in out.iter_mut().enumerate() {
            let [n0, n1] = self.load(i, &wrench);
            let sign = self.sign(i, omega[i]);
            *split = Split {
                static_torque: sign * self.eta * n0,
                traction: self.traction(i, &wrench),
                static_load: n0,
                dynamic_load: n1,
            };
        }
    }

    /// Every wheel's [`PathTerms`] at pose `pose` of a path with derivatives `q1` = q'(s) and
    /// `q2` = q''(s): everything but the inertial terms is linear in the acceleration, and the
    /// velocity products (φ̇², φ̇·u) are quadratic in the speed, so the terms in s̈ are those of
    /// the state (q̇, q̈) = (0, q') and the terms in ṡ² those of (q', q'').
    pub fn path_terms(
        &self,
        kinematics: &Kinematics,
        pose: [f64; 3],
        (q1, q2): ([f64; 3], [f64; 3]),
        out: &mut [PathTerms],
    ) {
        let sc = pose[2].sin_cos();
        let [u, v] = to_body(sc, [q1[0], q1[1]]);
        let at = |vel, acc| State {
            t: 0.0,
            pose: Pose(pose),
            vel: WorldTwist(vel),
            acc: WorldAccel(acc),
        };
        let (sa, su) = (at([0.0; 3], q1), at(q1, q2));
        let (wa, wu) = (self.wrench(sc, &sa), self.wrench(sc, &su));
        let (da, du) = (twist_rate(sc, &sa), twist_rate(sc, &su));
        for (i, p) in out.iter_mut().enumerate() {
            let spin = |d: &[f64; 3]| self.wheel_inertia[i] * dot(&kinematics.rows()[i], d);
            let torque = |w: &Wrench, d: &[f64; 3]| dot(&self.force_rows[i], &w.force) + spin(d);
            let ([n0, na], [_, nu]) = (self.load(i, &wa), self.load(i, &wu));
            *p = PathTerms {
                speed: dot(&kinematics.rows()[i], &[u, v, q1[2]]),
                torque: [torque(&wa, &da), torque(&wu, &du)],
                traction: [self.traction(i, &wa), self.traction(i, &wu)],
                load: [n0, na, nu],
            };
        }
    }

    /// The rolling-resistance torque of wheel `i` with sign `sign` (±1 rolling, 0 at rest) as
    /// [constant, per a, per u] for a normal load given as [weight share, per a, per u].
    pub fn rolling_terms(&self, i: usize, sign: f64, load: [f64; 3]) -> [f64; 3] {
        if self.load_model {
            load.map(|n| sign * self.eta * n)
        } else {
            [self.radii[i] * (sign * self.resistance[i]), 0.0, 0.0]
        }
    }

    /// The wrench about the body origin (SPEC 9): F = M·a_c, M_t = J_r·φ̈ + M·(c × a_c), in
    /// the body frame, with a_c = a + φ̈·(−c_y, c_x) − φ̇²·(c_x, c_y) there.
    #[inline]
    fn wrench(&self, sc: (f64, f64), s: &State) -> Wrench {
        let [mut ax, mut ay] = to_body(sc, [s.acc[0], s.acc[1]]);
        let (dphi, ddphi) = (s.vel[2], s.acc[2]);
        let mut moment = self.body_inertia * ddphi;
        if self.com != [0.0, 0.0] {
            let [cx, cy] = self.com;
            ax += -ddphi * cy - dphi * dphi * cx;
            ay += ddphi * cx - dphi * dphi * cy;
            moment += self.mass * (cx * ay - cy * ax);
        }
        Wrench {
            force: [self.mass * ax, self.mass * ay, moment],
            acc_com: [ax, ay],
        }
    }

    /// Wheel `i`'s normal load as (weight share, inertial share), N.
    #[inline]
    fn load(&self, i: usize, w: &Wrench) -> [f64; 2] {
        if !self.load_model {
            return [self.static_load[i], 0.0];
        }
        let row = &self.load_map[i];
        [
            self.static_load[i],
            -self.height_mass * (row[1] * w.acc_com[0] + row[2] * w.acc_com[1]),
        ]
    }

    /// g_i = f_i / cos δ_i with f_i = T_inertial,i / r_i.
    #[inline]
    fn traction(&self, i: usize, w: &Wrench) -> f64 {
        dot(&self.force_rows[i], &w.force) * self.traction_scale[i]
    }
}

#[inline]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
