//! The path: trajectory files (`trajectory`) give samples; the heading is unwrapped or the
//! pose integrated ([`integrate`]); derivatives (`derivative`) over a window of samples
//! turn them into world-frame states (`state`).

pub(crate) mod derivative;
pub(crate) mod heading;
pub mod integrate;
pub(crate) mod least_squares;
pub mod read;
pub(crate) mod state;
pub(crate) mod trajectory;

pub use derivative::Stencil;
pub use heading::HeadingSpan;
pub use state::{HeadingUnit, PathOptions, State, StateBuilder};
pub use trajectory::{Form, Layout, Sample};
