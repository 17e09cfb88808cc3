//! # omnidrive
//!
//! Turns a planned path of an omnidirectional mobile robot into the commands its wheels need:
//! per-wheel angular velocity ω_i and torque T_i, sample by sample.
//!
//! The data flow follows the modules:
//!
//! ```text
//! robot file ──model::spec──▶ RobotSpec ──model::build──▶ Robot (wheels, J₀, A₀⁺, once)
//! CSV rows ──io::csv_in──▶ path::trajectory (samples) ──path::state──▶ states (x, ẋ, ẍ)
//! states ──drive::kinematics / drive::dynamics──▶ ω_i, T_i ──io::csv_out──▶ CSV rows
//! ```
//!
//! [`Converter`] ties it together. Whether and how fast a robot can drive a path are
//! [`check`] (the limit check, SPEC 10) and [`retime`] (time-optimal retiming, SPEC 11);
//! [`tools`] holds the rest of what goes beyond the document (odometry, sample paths,
//! golden-file comparison, plots).
//!
//! ```
//! use omnidrive::{Converter, Options, Robot};
//!
//! let robot = Robot::from_yaml(
//!     "model: omni
//! angle_unit: deg
//! wheels:
//!   - {radius: 0.05, distance: 0.2, alpha: 90, theta: 0}
//!   - {radius: 0.05, distance: 0.2, alpha: 210, theta: 120}
//!   - {radius: 0.05, distance: 0.2, alpha: 330, theta: 240}
//! ",
//! )?;
//! // Spinning in place at 1 rad/s: every wheel rolls R/r = 4 rad/s.
//! let path = "t,x,y,phi\n0,0,0,0\n1,0,0,1\n2,0,0,2\n";
//! let mut out = Vec::new();
//! Converter::new(&robot, Options::default())?.run(path.as_bytes(), &mut out)?;
//! assert_eq!(
//!     String::from_utf8(out).unwrap(),
//!     "t,omega_1,omega_2,omega_3\n0.0,4.0,4.0,4.0\n1.0,4.0,4.0,4.0\n2.0,4.0,4.0,4.0\n"
//! );
//! # Ok::<(), omnidrive::Error>(())
//! ```

pub mod check;
pub mod convert;
pub mod drive;
pub mod error;
pub mod frame;
pub mod io;
pub mod log;
pub mod model;
pub mod path;
pub mod planner;
pub mod retime;
pub mod tools;

pub(crate) mod tolerance;

pub use convert::{Converter, Options, Summary};
pub use error::{Error, Result};
pub use model::{Convention, ModelKind, Robot, Wheel};
pub use path::{PathOptions, State, Stencil};
