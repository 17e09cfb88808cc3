//! The robot model: the file's schema (`spec`) is validated into a [`Robot`] (`build`) of
//! general [`Wheel`]s, whose geometry-only matrices are built once (`robot`). In code the
//! same schema is filled by [`Robot::builder`] and checked by the same validator.

pub mod battery;
pub(crate) mod build;
mod builder;
mod chassis;
pub(crate) mod dialect;
pub mod motor;
pub(crate) mod robot;
pub(crate) mod spec;
pub(crate) mod usable;
pub(crate) mod wheel;

pub use battery::Battery;
pub use builder::RobotBuilder;
pub use dialect::ModelKind;
pub use motor::Motor;
pub use robot::{Body, Conditioning, Matrices, Robot, STANDARD_GRAVITY};
pub use spec::{AngleUnit, BatteryMapSpec, BatterySpec, MotorSpec, RobotSpec, WheelSpec};
pub use wheel::{Convention, Wheel};
