//! A wheel's feedforward constants (SPEC 13), as WPILib's `SimpleMotorFeedforward` takes them
//! at the rim: k_V = G/(k_v·r), the volts per m/s of rim speed the back-EMF needs, and k_S,
//! the volts that start the wheel at rest: R·n·I_free for the motors' own friction plus R
//! times the current the rolling resistance of the wheel's share of the weight needs.

use serde::Serialize;

use super::dynamics::{Dynamics, STANDSTILL};
use crate::model::motor::Motion;
use crate::model::{Convention, Robot};

/// One wheel's k_V and k_S.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelFeedforward {
    /// Wheel name.
    pub name: String,
    /// k_V = G/(k_v·r), V per m/s at the rim.
    pub kv: f64,
    /// k_S, V: R·n·I_free plus the voltage the static load's rolling resistance needs at rest
    /// (the free current alone without mass).
    pub ks: f64,
}

/// k_V and k_S of every wheel of `robot` that has a motor, in the robot's order.
pub fn feedforward_constants(robot: &Robot) -> Vec<WheelFeedforward> {
    let dynamics = Dynamics::new(robot, Convention::Corrected, STANDSTILL);
    robot
        .wheels()
        .iter()
        .enumerate()
        .filter_map(|(i, w)| {
            let m = w.motor.as_ref()?;
            let resistance = dynamics
                .as_ref()
                .map_or(0.0, |d| d.static_rolling_torque(i));
            // At rest the wheel stands: the free current follows the torque's sign, forwards.
            let amps = m.current(resistance, 0.0, Motion::Standing);
            let ks = if resistance == 0.0 {
                m.resistive_voltage(m.total_free_current())
            } else {
                m.voltage(0.0, amps)
            };
            Some(WheelFeedforward {
                name: w.name.clone(),
                kv: m.back_emf(1.0 / w.radius),
                ks,
            })
        })
        .collect()
}
