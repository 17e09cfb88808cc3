//! The drive physics: wheel speeds from the cart's motion ([`kinematics`], equations 1.10 and
//! 4.7) and wheel torques from its acceleration ([`dynamics`], equations 2.2–2.17).

pub mod dynamics;
pub mod kinematics;

pub use dynamics::Dynamics;
pub use kinematics::Kinematics;
