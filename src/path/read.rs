//! Reading a whole trajectory: CSV rows → samples → states, for the commands that stream the
//! states ([`read_states`]) and for those that need the path's poses ([`poses`]).

use std::io::Read;

use super::state::{PathOptions, State, StateBuilder};
use super::trajectory::Layout;
use crate::error::Result;
use crate::io::CsvIn;

/// A consumer of ready states (each with its sample's line); false stops the reading.
pub type Take<'a> = dyn FnMut(&[(State, u64)]) -> Result<bool> + 'a;

/// Reads, parses and differentiates every row, handing the states as they become ready
/// (each with the line of its sample) to `take`, which returns false to stop early.
pub fn read_states<R: Read>(
    reader: &mut CsvIn<R>,
    layout: &Layout,
    path: PathOptions,
    take: &mut Take<'_>,
) -> Result<()> {
    let mut builder = StateBuilder::new(layout.form, path);
    let mut record = csv::ByteRecord::new();
    while let Some(line) = reader.next_record(&mut record)? {
        let sample = layout.parse(&record, line)?;
        if !take(builder.push(sample, line)?)? {
            return Ok(());
        }
    }
    take(builder.finish()?).map(|_| ())
}

/// The time and pose (x, y, unwrapped or integrated φ) of every sample of a trajectory in any
/// of its three forms.
pub fn poses<R: Read>(input: R, delimiter: u8, path: PathOptions) -> Result<Vec<(f64, [f64; 3])>> {
    let mut reader = CsvIn::new(input, delimiter)?;
    let layout = Layout::from_header(reader.names())?;
    let mut out = Vec::new();
    read_states(&mut reader, &layout, path, &mut |states| {
        out.extend(states.iter().map(|(s, _)| (s.t, s.pose)));
        Ok(true)
    })?;
    Ok(out)
}
