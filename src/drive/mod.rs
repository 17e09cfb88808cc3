//! The drive physics: wheel speeds from the cart's motion (`kinematics`, equations 1.10 and
//! 4.7), wheel torques, normal loads and traction from its acceleration (`dynamics`,
//! equations 2.2–2.17 and SPEC 9), and the limit model of a wheel at one state ([`limits`],
//! SPEC 10), whose motors' current and voltage are [`Motor`](crate::model::Motor)'s (SPEC 8), and
//! the chassis's top speeds that the wheels' speed limits allow ([`top_speed`]).

pub mod battery;
pub(crate) mod dynamics;
pub mod feedforward;
pub(crate) mod kinematics;
pub mod limits;
pub(crate) mod quadratic;
pub mod top_speed;

pub use dynamics::{Dynamics, PathTerms, STANDSTILL, Split};
pub use kinematics::Kinematics;
