//! Reading a whole trajectory: CSV rows → samples → states, for the commands that stream the
//! states ([`read_states`]) and for those that need the path's poses ([`poses`]).

use crate::io::Source;
use std::io::Read;

use super::state::{PathOptions, State, StateBuilder};
use super::trajectory::Layout;
use crate::error::Result;
use crate::io::{Columns, CsvIn};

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
    let mut record = crate::io::Record::default();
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
pub fn poses<S: Source>(
    input: S,
    delimiter: u8,
    columns: &Columns,
    path: PathOptions,
) -> Result<Vec<(f64, [f64; 3])>> {
    let mut reader = input.open_rows(delimiter, columns)?;
    let layout = Layout::of(&reader)?;
    let mut out = Vec::new();
    read_states(&mut reader, &layout, path, &mut |states| {
        out.extend(states.iter().map(|(s, _)| (s.t, s.pose.0)));
        Ok(true)
    })?;
    Ok(out)
}

/// Every state of a trajectory in any of its three forms, each with its sample's line: what
/// [`poses`] keeps of them, and what `check` judges.
pub fn states<S: Source>(
    input: S,
    delimiter: u8,
    columns: &Columns,
    path: PathOptions,
) -> Result<Vec<(State, u64)>> {
    let mut reader = input.open_rows(delimiter, columns)?;
    let layout = Layout::of(&reader)?;
    let mut out = Vec::new();
    read_states(&mut reader, &layout, path, &mut |states| {
        out.extend_from_slice(states);
        Ok(true)
    })?;
    Ok(out)
}

/// States per batch [`read_batches`] hands on.
pub const BATCH: usize = 1024;

/// [`read_states`] in batches of about [`BATCH`] states handed to `send`, which returns false
/// to stop (the producer of `io::pipeline`, to read on a second thread):
/// the last batch is partial, and an error comes after the states before it.
pub fn read_batches<R: Read>(
    reader: &mut CsvIn<R>,
    layout: &Layout,
    path: PathOptions,
    send: &mut dyn FnMut(Vec<(State, u64)>) -> bool,
) -> Result<()> {
    // Not sized by the window: a window larger than the file must not allocate up front.
    let capacity = BATCH + 16;
    let mut batch = Vec::with_capacity(capacity);
    let mut open = true;
    let result = read_states(reader, layout, path, &mut |states| {
        batch.extend_from_slice(states);
        if batch.len() >= BATCH {
            let full = std::mem::replace(&mut batch, Vec::with_capacity(capacity));
            // Refused: the consumer stopped (its own error, or a closed pipe).
            open = send(full);
            return Ok(open);
        }
        Ok(true)
    });
    if open {
        send(batch);
    }
    result
}
