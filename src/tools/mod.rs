//! Tools beyond the document, built on [`crate::io`], [`crate::path`] and [`crate::drive`]:
//! the way back from wheel speeds to a path ([`odometry`]), sample paths ([`generate`]),
//! golden-file comparison ([`diff`]) and plots (`plot`, with the `plot` feature). The limit
//! check and the retiming, which answer whether and how fast a robot can drive a path, are
//! [`crate::check`] and [`crate::retime`].

pub mod diff;
pub mod generate;
pub mod odometry;
#[cfg(feature = "plot")]
pub mod plot;
