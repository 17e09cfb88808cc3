//! The robot description file (SPEC 4.1), exactly as written on disk.
//!
//! These are plain serde types: every key optional where the file may omit it, angles in the
//! file's unit. [`crate::Robot`] is built from them by `TryFrom` (in `build`), which validates
//! every value and converts the three dialects into the one wheel model; the math never sees
//! this module. This is the only place that knows the file is YAML.

use serde::Deserialize;

use super::wheel::ModelKind;
use crate::error::{Error, Result};

/// Parses a robot file's text into its schema; serde_yaml's message and location are kept.
pub fn parse(text: &str) -> Result<RobotSpec> {
    if text.trim().is_empty() {
        return Err(Error::Yaml {
            message: "empty file: expected a robot description (YAML mapping)".into(),
            line: None,
            column: None,
        });
    }
    serde_yaml::from_str(text).map_err(|e| {
        let location = e.location();
        Error::Yaml {
            message: e.to_string(),
            line: location.as_ref().map(|l| l.line()),
            column: location.as_ref().map(|l| l.column()),
        }
    })
}

/// Unit of every angle in the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnit {
    /// Degrees.
    Deg,
    /// Radians (the default).
    #[default]
    Rad,
}

impl AngleUnit {
    /// Converts an angle in this unit to radians.
    pub fn to_rad(self, angle: f64) -> f64 {
        match self {
            AngleUnit::Deg => angle.to_radians(),
            AngleUnit::Rad => angle,
        }
    }

    /// A right angle in this unit.
    pub fn right_angle(self) -> f64 {
        match self {
            AngleUnit::Deg => 90.0,
            AngleUnit::Rad => std::f64::consts::FRAC_PI_2,
        }
    }
}

/// The whole robot file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Free-form robot name.
    pub name: Option<String>,
    /// Wheel dialect.
    pub model: ModelKind,
    /// Unit of all angles, default radians.
    #[serde(default)]
    pub angle_unit: AngleUnit,
    /// Cart mass M, kg. Without it only kinematics is computed.
    pub mass: Option<f64>,
    /// Cart moment of inertia J_r, kg·m²; default ½·M·max R_i².
    pub inertia: Option<f64>,
    /// Rolling resistance η, metres; default 0.
    pub rolling_resistance: Option<f64>,
    /// Gravity g, m/s²; default 9.80665.
    pub gravity: Option<f64>,
    /// Every wheel's motor, unless the wheel gives its own (SPEC 8).
    pub motor: Option<MotorSpec>,
    /// Voltage V_b at the motor controllers, V; default each motor's nominal voltage.
    pub battery: Option<f64>,
    /// Friction coefficient μ of the treads or rollers on the floor (SPEC 9).
    pub wheel_friction: Option<f64>,
    /// Centre of mass [c_x, c_y] in the body frame, m from the path's reference point.
    pub center_of_mass: Option<[f64; 2]>,
    /// Height h of the centre of mass above the floor, m.
    pub com_height: Option<f64>,
    /// The wheels, N ≥ 3.
    pub wheels: Vec<WheelSpec>,
}

/// A DC motor behind a gearbox (SPEC 8), as written in the file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotorSpec {
    /// A preset name of the table, or `custom`.
    #[serde(rename = "type")]
    pub kind: Option<String>,
    /// Motors geared to the wheel; a positive integer, default 1.
    pub count: Option<f64>,
    /// G, motor turns per wheel turn, > 0.
    pub gear_ratio: Option<f64>,
    /// Gearbox efficiency η_g in (0, 1]; default 1.
    pub efficiency: Option<f64>,
    /// Current limit per motor, A.
    pub current_limit: Option<f64>,
    /// custom: stall torque, N·m.
    pub stall_torque: Option<f64>,
    /// custom: stall current, A.
    pub stall_current: Option<f64>,
    /// custom: free current, A.
    pub free_current: Option<f64>,
    /// custom: free speed, rpm.
    pub free_speed: Option<f64>,
    /// custom: nominal voltage, V.
    pub nominal_voltage: Option<f64>,
}

/// One wheel as written in the file; which keys are allowed depends on the model.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelSpec {
    /// Name used in column names; default "1".."N".
    pub name: Option<String>,
    /// Radius r_i, m.
    pub radius: Option<f64>,
    /// omni, roller: distance R_i from the centre, m.
    pub distance: Option<f64>,
    /// omni: ∠(y_l, y_w,i); roller: ∠(E_x, R_i).
    pub alpha: Option<f64>,
    /// omni: ∠(y_l, R_i).
    pub theta: Option<f64>,
    /// roller: ∠(tangent, roller axis).
    pub delta: Option<f64>,
    /// general: contact point [x, y] in the body frame, m.
    pub position: Option<[f64; 2]>,
    /// general: rolling direction β_i from the body x axis.
    pub direction: Option<f64>,
    /// general: roller angle δ_i, default 0.
    pub roller: Option<f64>,
    /// Wheel-and-rotor inertia J_w,i, kg·m²; default 0.
    pub inertia: Option<f64>,
    /// Motor speed limit, rad/s (> 0); optional.
    pub max_speed: Option<f64>,
    /// Motor torque limit, N·m (> 0); optional.
    pub max_torque: Option<f64>,
    /// This wheel's motor, replacing the robot's `motor` whole.
    pub motor: Option<MotorSpec>,
}

impl WheelSpec {
    /// The dialect keys that are present, with their names.
    pub(crate) fn dialect_keys(&self) -> [(&'static str, bool); 7] {
        [
            ("distance", self.distance.is_some()),
            ("alpha", self.alpha.is_some()),
            ("theta", self.theta.is_some()),
            ("delta", self.delta.is_some()),
            ("position", self.position.is_some()),
            ("direction", self.direction.is_some()),
            ("roller", self.roller.is_some()),
        ]
    }
}
