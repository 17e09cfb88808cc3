//! The reader against Choreo's own files and bad ones ([`read`]); the module map, the pushes
//! and the writer ([`write`]).

use crate::model::Robot;

mod read;
mod write;

/// Choreo's own v3 swerve trajectory (tests/data/choreo/README.md).
const SWERVE: &str = include_str!("../../../../tests/data/choreo/swerve.traj");

/// The shipped FRC mecanum base without its centre-of-mass offset.
pub(super) const MECANUM: &str =
    "model: roller\nangle_unit: deg\nmass: 54.0\nrolling_resistance: 0.002
wheel_friction: 1.0\nbattery: 12.0
motor: {type: neo, gear_ratio: 10.71, efficiency: 0.9, current_limit: 40}
wheels:
  - {name: fl, radius: 0.0762, distance: 0.371652, alpha: 42.273689,   delta: -45, inertia: 1.2e-3}
  - {name: fr, radius: 0.0762, distance: 0.371652, alpha: -42.273689,  delta: 45,  inertia: 1.2e-3}
  - {name: rl, radius: 0.0762, distance: 0.371652, alpha: 137.726311,  delta: 45,  inertia: 1.2e-3}
  - {name: rr, radius: 0.0762, distance: 0.371652, alpha: -137.726311, delta: -45, inertia: 1.2e-3}
";

pub(super) fn mecanum() -> Robot {
    Robot::from_yaml(MECANUM).unwrap()
}
