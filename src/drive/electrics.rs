//! Motor electrics (SPEC 8, WPILib's `DCMotor` model): from a wheel's speed and torque to the
//! current and voltage of the n motors geared to it.
//!
//! Motor speed ω_m = G·ω. Driving (T·ω ≥ 0) the gearbox loses: τ_m = T/(G·η_g); braking the
//! loss helps: τ_m = T·η_g/G. The current I = τ_m/k_t + s_m·n·I_free, where the free current
//! is the motor's own friction, drawn in the sense of motion (s_m = sign ω while the wheel
//! rolls, sign T while it stands); the voltage V = ω_m/k_v + R·I.

use crate::model::Motor;

/// Torque of all n motors together (N·m) for wheel torque `torque` at wheel speed `omega`.
#[inline]
pub fn motor_torque(motor: &Motor, torque: f64, omega: f64) -> f64 {
    if torque * omega >= 0.0 {
        torque / (motor.gear_ratio * motor.efficiency)
    } else {
        torque * motor.efficiency / motor.gear_ratio
    }
}

/// s_m: the sense in which the free current flows.
#[inline]
pub fn friction_sign(torque: f64, omega: f64, rolling: bool) -> f64 {
    if rolling {
        omega.signum()
    } else if torque == 0.0 {
        0.0
    } else {
        torque.signum()
    }
}

/// Current of all n motors together (A).
#[inline]
pub fn current(motor: &Motor, torque: f64, omega: f64, rolling: bool) -> f64 {
    motor_torque(motor, torque, omega) / motor.kt
        + friction_sign(torque, omega, rolling) * motor.total_free_current()
}

/// Voltage across the motors (V) at wheel speed `omega` drawing `current`.
#[inline]
pub fn voltage(motor: &Motor, omega: f64, current: f64) -> f64 {
    motor.gear_ratio * omega / motor.kv + motor.resistance * current
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Robot;

    fn motor(text: &str) -> Motor {
        let robot = Robot::from_yaml(&format!(
            "model: general
mass: 10
motor: {text}
wheels:
  - {{radius: 0.05, position: [0.2, 0], direction: 90}}
  - {{radius: 0.05, position: [-0.1, 0.17], direction: 210}}
  - {{radius: 0.05, position: [-0.1, -0.17], direction: 330}}
angle_unit: deg
"
        ))
        .unwrap();
        robot.wheels()[0].motor.clone().unwrap()
    }

    /// Both datasheet corners hold exactly at the nominal voltage: free speed at zero torque
    /// drawing n·I_free, stall torque at rest drawing n·I_stall.
    #[test]
    fn datasheet_corners_hold_for_every_preset_and_count() {
        for (name, [vn, stall_torque, stall_current, free_current, rpm]) in
            crate::model::motor::PRESETS
        {
            for count in [1.0, 2.0] {
                let m = motor(&format!("{{type: {name}, gear_ratio: 1, count: {count}}}"));
                let free = rpm * std::f64::consts::TAU / 60.0;
                let i_free = current(&m, 0.0, free, true);
                assert!((i_free - count * free_current).abs() < 1e-9, "{name}");
                assert!((voltage(&m, free, i_free) - vn).abs() < 1e-9, "{name}");
                let t_stall = count * stall_torque;
                let i_stall = current(&m, t_stall, 0.0, false);
                assert!((i_stall - count * stall_current).abs() < 1e-9, "{name}");
                assert!((voltage(&m, 0.0, i_stall) - vn).abs() < 1e-9, "{name}");
            }
        }
    }

    /// WPILib's `DCMotorTest`-style numbers for one NEO: at 12 V and half its free speed, the
    /// torque is half the stall torque. Through a 10:1 gearbox at 90 % efficiency, braking
    /// needs less current than driving by a factor η².
    #[test]
    fn gearbox_efficiency_helps_when_braking() {
        let m = motor("{type: neo, gear_ratio: 10, efficiency: 0.9}");
        // A standing wheel (ω = 0) drives whichever way it pushes.
        assert_eq!(motor_torque(&m, -2.0, 0.0), -2.0 / 9.0);
        let drive = motor_torque(&m, 2.0, 1.0);
        let brake = motor_torque(&m, -2.0, 1.0);
        assert!((drive - 2.0 / 9.0).abs() < 1e-12);
        assert!((brake + 0.18).abs() < 1e-12);
        let half = 5676.0 * std::f64::consts::TAU / 60.0 / 2.0;
        let unit = motor("{type: neo, gear_ratio: 1}");
        // Torque at 12 V and half the free speed: I = (12 − ω/k_v)/R, τ = k_t·(I − I_free).
        let i = (12.0 - half / unit.kv) / unit.resistance;
        let tau = unit.kt * (i - 1.8);
        assert!((tau - 1.3).abs() < 0.01, "{tau}");
    }
}
