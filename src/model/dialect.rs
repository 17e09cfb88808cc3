//! The robot file's dialects (SPEC 4.1). Its own module because both the file's schema
//! ([`super::spec`]) and the wheel model ([`super::wheel`]) name it: in either one it made the
//! circle spec → wheel → motor → spec.

use serde::Deserialize;

/// The robot-file dialect (SPEC 4.1): the `model` key of a robot, and where each wheel came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[non_exhaustive]
#[serde(rename_all = "lowercase")]
pub enum ModelKind {
    /// Omni wheels, document sections 1–2: α, θ from the body y axis.
    Omni,
    /// Roller (mecanum-type) wheels, document sections 3–4: α from the body x axis, roller
    /// angle δ.
    Roller,
    /// Contact point, rolling direction and roller angle given directly (SPEC 1.3).
    General,
    /// The standard four-wheel mecanum base from `wheelbase`, `track` and `radius`, rollers
    /// forming an X seen from above (ros2_controllers' `mecanum_drive_controller`).
    Mecanum,
    /// `wheel_count` omni wheels equally spaced on a circle of `robot_radius`, rolling
    /// tangentially (ros2_controllers' `omni_wheel_drive_controller`).
    #[serde(rename = "omni_ring")]
    OmniRing,
}

impl ModelKind {
    /// The name as the robot file writes it.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Omni => "omni",
            ModelKind::Roller => "roller",
            ModelKind::General => "general",
            ModelKind::Mecanum => "mecanum",
            ModelKind::OmniRing => "omni_ring",
        }
    }

    /// The dialect its wheels are described in: a chassis dialect (mecanum, omni_ring)
    /// writes general wheels.
    pub fn wheels(self) -> ModelKind {
        match self {
            ModelKind::Mecanum | ModelKind::OmniRing => ModelKind::General,
            other => other,
        }
    }
}
