//! Renderers of the library's reports as text for a person.

pub mod diff;
pub mod limits;
pub mod retime;
pub mod robot;

pub use diff::DiffText;
pub use limits::LimitTable;
pub use retime::RetimeLine;
pub use robot::RobotReport;

/// Width of a table's name column: the longest name, at least "wheel".
fn name_width<'a>(names: impl Iterator<Item = &'a str>) -> usize {
    names.map(str::len).max().unwrap_or(0).max("wheel".len())
}
