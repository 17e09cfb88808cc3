//! A robot assembled in code rather than read from a file: [`Robot::builder`] fills the same
//! schema a robot file parses into ([`RobotSpec`]), and [`RobotBuilder::build`] runs the one
//! validator on it, so a bad value is refused with the same message, naming the same key, as
//! in a file (`wheels[0] ('1').radius: must be > 0, got -0.05`).
//!
//! ```
//! use omnidrive::model::{AngleUnit, ModelKind, WheelSpec};
//! use omnidrive::Robot;
//!
//! let robot = Robot::builder(ModelKind::Omni)
//!     .angle_unit(AngleUnit::Deg)
//!     .wheel(WheelSpec::omni(0.05, 0.2, 90.0, 0.0))
//!     .wheel(WheelSpec::omni(0.05, 0.2, 210.0, 120.0))
//!     .wheel(WheelSpec::omni(0.05, 0.2, 330.0, 240.0))
//!     .mass(10.0)
//!     .build()?;
//! assert_eq!(robot.wheels().len(), 3);
//! assert_eq!(robot.body().map(|b| b.mass()), Some(10.0));
//! # Ok::<(), omnidrive::Error>(())
//! ```

use super::dialect::ModelKind;
use super::robot::Robot;
use super::spec::{AngleUnit, BatterySpec, MotorSpec, RobotSpec, WheelSpec};
use crate::error::Result;

/// The robot file's keys set one by one; [`RobotBuilder::build`] validates them all.
#[derive(Debug, Clone)]
#[must_use]
pub struct RobotBuilder {
    spec: RobotSpec,
}

impl Robot {
    /// A builder for a robot in dialect `model`, angles in radians until
    /// [`RobotBuilder::angle_unit`] says otherwise, no wheels, no body.
    pub fn builder(model: ModelKind) -> RobotBuilder {
        RobotBuilder {
            spec: RobotSpec::new(model),
        }
    }
}

impl From<RobotSpec> for RobotBuilder {
    /// A builder holding a parsed robot file, to change before building.
    fn from(spec: RobotSpec) -> Self {
        RobotBuilder { spec }
    }
}

/// Setters of optional numbers, each the robot file's key of the same name.
macro_rules! numbers {
    ($($(#[$doc:meta])* $key:ident: $ty:ty;)*) => {$(
        $(#[$doc])*
        pub fn $key(mut self, value: $ty) -> Self {
            self.spec.$key = Some(value);
            self
        }
    )*};
}

impl RobotBuilder {
    /// Validates everything given, as a robot file is validated, and builds the robot's
    /// matrices once.
    pub fn build(self) -> Result<Robot> {
        Robot::try_from(self.spec)
    }

    /// The schema as filled in so far.
    pub fn spec(&self) -> &RobotSpec {
        &self.spec
    }

    /// The robot's name.
    pub fn name(mut self, name: impl Into<String>) -> Self {
        self.spec.name = Some(name.into());
        self
    }

    /// The unit of every angle given (default radians).
    pub fn angle_unit(mut self, unit: AngleUnit) -> Self {
        self.spec.angle_unit = unit;
        self
    }

    /// Adds a wheel, after those added before.
    pub fn wheel(mut self, wheel: WheelSpec) -> Self {
        self.spec.wheels.push(wheel);
        self
    }

    /// Every wheel's motor, unless the wheel gives its own (key `motor`): its keys, or a built
    /// [`crate::model::Motor`].
    pub fn motor(mut self, motor: impl Into<MotorSpec>) -> Self {
        self.spec.motor = Some(motor.into());
        self
    }

    /// The battery (key `battery`): V_b in volts (`12.0`), or a [`crate::model::BatteryMapSpec`] with its
    /// resistance and brownout (SPEC 12).
    pub fn battery(mut self, battery: impl Into<BatterySpec>) -> Self {
        self.spec.battery = Some(battery.into());
        self
    }

    numbers! {
        /// Cart mass M, kg (key `mass`): gives the robot a body, for torques.
        mass: f64;
        /// Cart moment of inertia J_r, kg·m² (default ½·M·max R_i²).
        inertia: f64;
        /// Rolling resistance η, m (default 0).
        rolling_resistance: f64;
        /// Gravity g, m/s² (default 9.80665).
        gravity: f64;
        /// Friction coefficient μ of the wheels on the floor.
        wheel_friction: f64;
        /// Centre of mass [c_x, c_y] in the body frame, m.
        center_of_mass: [f64; 2];
        /// Height h of the centre of mass, m.
        com_height: f64;
        /// mecanum: distance between the front and rear axles, m.
        wheelbase: f64;
        /// mecanum: distance between the left and right wheels, m.
        track: f64;
        /// mecanum, omni_ring: every wheel's radius, m.
        radius: f64;
        /// omni_ring: number of wheels, a whole number ≥ 3.
        wheel_count: f64;
        /// omni_ring: distance from the centre to every contact point, m.
        robot_radius: f64;
        /// omni_ring: angle of the first wheel from the body x axis.
        wheel_offset: f64;
    }
}
