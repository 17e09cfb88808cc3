//! Tools beyond the document, built on [`crate::io`], [`crate::path`] and [`crate::drive`]:
//! the way back from wheel speeds to a path ([`odometry`]), the limit check of a path
//! ([`limits`]), its time-optimal retiming ([`retime`]), sample paths ([`generate`]),
//! golden-file comparison ([`diff`]) and plots (`plot`, with the `plot` feature).

pub mod diff;
pub mod generate;
pub mod limits;
pub mod odometry;
#[cfg(feature = "plot")]
pub mod plot;
pub mod retime;
