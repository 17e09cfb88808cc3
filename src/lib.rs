//! # omnidrive
//!
//! Turns a planned path of an omnidirectional mobile robot into the commands its wheels need:
//! per-wheel angular velocity ω_i and torque T_i, sample by sample.
//!
//! The data flow follows the modules: a robot file ([`robot_file`]) becomes a [`Robot`] of
//! general [`Wheel`]s; CSV rows ([`trajectory`]) become samples, samples become states
//! ([`state`], with [`derivative`]), states become wheel commands ([`kinematics`],
//! [`dynamics`]), and those become CSV rows again ([`csv_io`]). [`Converter`] ties it together.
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
//! Converter::new(&robot, Options::default()).run(path.as_bytes(), &mut out)?;
//! assert_eq!(
//!     String::from_utf8(out).unwrap(),
//!     "t,omega_1,omega_2,omega_3\n0.0,4.0,4.0,4.0\n1.0,4.0,4.0,4.0\n2.0,4.0,4.0,4.0\n"
//! );
//! # Ok::<(), omnidrive::Error>(())
//! ```

pub mod check;
pub mod compare;
pub mod convert;
pub mod csv_io;
pub mod derivative;
pub mod dynamics;
pub mod error;
pub mod generate;
pub mod kinematics;
pub mod limits;
pub mod odometry;
pub mod plot;
pub mod robot;
pub mod robot_file;
pub mod state;
pub mod trajectory;
pub mod wheel;

pub use convert::{Converter, Options, Summary};
pub use derivative::Stencil;
pub use error::{Error, Result};
pub use robot::Robot;
pub use state::{PathOptions, State};
pub use wheel::{Convention, Wheel};
