//! WPILib DataLog files (`.wpilog`, DataLog v1.0 of WPILib's `wpiutil/doc/datalog.adoc`;
//! AdvantageKit writes the same format), with `struct:` entries decoded by the schemas the
//! file carries (`struct.adoc`).

use super::{Inventory, Series, Want};
use crate::error::{Result, WpilogError, WpilogProblem};

/// The entries of the log in `bytes`.
pub fn inventory(bytes: &[u8]) -> Result<Inventory> {
    let _ = bytes;
    Err(WpilogError::at(0, WpilogProblem::Unsupported("not yet read".into())).into())
}

/// The series `wants` name, decoded from the log in `bytes` (only the wanted entries).
pub fn series(bytes: &[u8], wants: &[Want]) -> Result<Vec<Series>> {
    let _ = (bytes, wants);
    Err(WpilogError::at(0, WpilogProblem::Unsupported("not yet read".into())).into())
}
