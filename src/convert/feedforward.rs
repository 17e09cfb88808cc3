//! The feedforward columns of a row (SPEC 13): what robot code feeds its wheels, at the rim
//! and at the motor, from the wheel commands the row holds already.

use smallvec::SmallVec;

use super::Converter;
use crate::io::WheelGroup;
use crate::model::Robot;
use crate::path::State;

/// The feedforward groups a conversion writes: none unless asked; the rim's speed and
/// acceleration always, its force with mass, the motor's with mass and a motor on every wheel.
pub(super) fn groups(robot: &Robot, asked: bool, mass: bool) -> Vec<WheelGroup> {
    if !asked {
        return Vec::new();
    }
    let every_motor = robot.wheels().iter().all(|w| w.motor.is_some());
    WheelGroup::FEEDFORWARD
        .iter()
        .copied()
        .filter(|g| match g {
            WheelGroup::RimSpeed | WheelGroup::RimAccel => true,
            WheelGroup::RimForce => mass,
            _ => mass && every_motor,
        })
        .collect()
}

impl Converter {
    /// The feedforward columns (SPEC 13) of state `s`, whose ω and T are in `values` already,
    /// with each motor's (I_i, V_i) and V_bus when the battery is a map.
    pub(super) fn feedforward_row(
        &self,
        sin_cos: (f64, f64),
        s: &State,
        electrics: &[(f64, f64)],
        bus_voltage: Option<f64>,
        values: &mut [f64],
    ) {
        let at = self.offsets;
        let n = self.kinematics.len();
        let (head, out) = values.split_at_mut(at.feedforward);
        let omega = &head[at.omega..at.omega + n];
        let torque = &head[at.torque..at.electrical];
        let mut accel: SmallVec<[f64; 8]> = smallvec::smallvec![0.0; n];
        self.kinematics
            .wheel_accelerations_at(sin_cos, s, &mut accel);
        for (k, group) in self.feedforward.iter().enumerate() {
            for i in 0..n {
                let r = self.radii[i];
                out[k * n + i] = match group {
                    WheelGroup::RimSpeed => r * omega[i],
                    WheelGroup::RimAccel => r * accel[i],
                    WheelGroup::RimForce => torque[i] / r,
                    WheelGroup::MotorRpm => {
                        self.motors[i].gear_ratio() * omega[i] * 30.0 / std::f64::consts::PI
                    }
                    WheelGroup::TorqueCurrent => {
                        let m = &self.motors[i];
                        m.motor_torque_current(m.torque(torque[i], omega[i]))
                    }
                    _ => electrics[i].1 / bus_voltage.unwrap_or(self.volts[i]),
                };
            }
        }
    }
}
