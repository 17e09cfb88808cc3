//! One wheel model for every robot (SPEC 1.3).
//!
//! The document describes omni wheels (sections 1–2) and roller wheels (sections 3–4) in two
//! different sets of angles. Both are the same physical constraint: the contact point may slide
//! freely along one direction and not at all along the roller axis. A [`Wheel`] stores that
//! constraint in body-frame terms (contact point, rolling direction, roller angle) and yields
//! its row of the Jacobian J₀; nothing downstream knows which dialect a wheel came from,
//! except the one `--as-printed` sign of equation 4.7.

use super::dialect::ModelKind;
use super::motor::Motor;

/// Which form of the document's equations to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Convention {
    /// The corrected equations of SPEC (errata 1 and 2).
    #[default]
    Corrected,
    /// Equations 4.7 and 2.16 exactly as printed.
    AsPrinted,
}

/// A wheel in the body frame. Angles are radians, counter-clockwise positive.
///
/// The fields are public to read: a wheel derives nothing from them (its row of J₀ is
/// computed on each call), a robot hands its wheels out only by shared reference, and no
/// function takes a wheel in, so a changed copy can never leave a robot's matrices stale.
/// `#[non_exhaustive]` keeps wheels from being made outside the crate without validation
/// (use [`crate::Robot::builder`]) and lets the wheel gain fields.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Wheel {
    /// Name used in column names (`omega_<name>`).
    pub name: String,
    /// Contact point p_i in the body frame, metres.
    pub position: [f64; 2],
    /// Rolling direction β_i, from the body x axis.
    pub direction: f64,
    /// Roller angle δ_i between the rolling direction and the roller axis (0 for omni wheels).
    pub roller: f64,
    /// Wheel radius r_i, metres.
    pub radius: f64,
    /// Wheel-and-rotor inertia about the axle J_w,i, kg·m².
    pub inertia: f64,
    /// The dialect the wheel was described in.
    pub dialect: ModelKind,
    /// Motor speed limit |ω_i| ≤ max_speed, rad/s.
    pub max_speed: Option<f64>,
    /// Motor torque limit |T_i| ≤ max_torque, N·m.
    pub max_torque: Option<f64>,
    /// The DC motor driving this wheel, if any (SPEC 8).
    pub motor: Option<Motor>,
    /// The wheel's geometry keys as the file wrote them (`alpha 45°, theta -45°`), to show
    /// next to the derived contact point and directions.
    pub as_written: String,
}

impl Wheel {
    /// Distance R_i from the body centre to the contact point.
    pub fn distance(&self) -> f64 {
        self.position[0].hypot(self.position[1])
    }

    /// Direction of the roller axis l_i in the body frame, β_i + δ_i.
    pub fn axis_angle(&self) -> f64 {
        self.direction + self.roller
    }

    /// The wheel's row of J₀: ω_i = row · (u, v, φ̇) with (u, v) the body-frame velocity of
    /// the centre.
    ///
    /// ω_i = (v_i · l_i) / (r_i cos δ_i), where v_i = (u − φ̇·p_y, v + φ̇·p_x) is the velocity of
    /// the contact point and l_i the roller axis. With [`Convention::AsPrinted`] a roller-dialect
    /// wheel takes the rotation term with the sign printed in equation 4.7.
    pub fn row(&self, convention: Convention) -> [f64; 3] {
        let (ly, lx) = self.axis_angle().sin_cos();
        let scale = 1.0 / (self.radius * self.roller.cos());
        let [px, py] = self.position;
        let mut spin = px * ly - py * lx;
        if convention == Convention::AsPrinted && self.dialect == ModelKind::Roller {
            spin = -spin;
        }
        [lx * scale, ly * scale, spin * scale]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
    }

    /// Equation 1.10 row for an omni wheel, written as printed.
    fn omni_row(r: f64, big_r: f64, alpha: f64, theta: f64, phi: f64) -> [f64; 3] {
        [
            -(phi + alpha).sin() / r,
            (phi + alpha).cos() / r,
            big_r * (alpha - theta).sin() / r,
        ]
    }

    #[test]
    fn omni_dialect_matches_equation_1_10_at_zero_heading() {
        for &(alpha, theta) in &[(0.3f64, -1.1f64), (FRAC_PI_2, 0.0), (2.0, 2.5)] {
            let (r, big_r) = (0.05, 0.2);
            let wheel = Wheel {
                name: "1".into(),
                position: [-big_r * theta.sin(), big_r * theta.cos()],
                direction: alpha + FRAC_PI_2,
                roller: 0.0,
                radius: r,
                inertia: 0.0,
                dialect: ModelKind::Omni,
                max_speed: None,
                max_torque: None,
                motor: None,
                as_written: String::new(),
            };
            let got = wheel.row(Convention::Corrected);
            let want = omni_row(r, big_r, alpha, theta, 0.0);
            for k in 0..3 {
                assert!(close(got[k], want[k]), "{got:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn as_printed_flips_only_the_roller_rotation_term() {
        let mut wheel = Wheel {
            name: "1".into(),
            position: [0.2, 0.15],
            direction: 0.0,
            roller: 0.6,
            radius: 0.04,
            inertia: 0.0,
            dialect: ModelKind::Roller,
            max_speed: None,
            max_torque: None,
            motor: None,
            as_written: String::new(),
        };
        let a = wheel.row(Convention::Corrected);
        let b = wheel.row(Convention::AsPrinted);
        assert_eq!((a[0], a[1], a[2]), (b[0], b[1], -b[2]));
        assert_ne!(a[2], 0.0);
        wheel.dialect = ModelKind::General;
        assert_eq!(wheel.row(Convention::AsPrinted), a);
    }
}
