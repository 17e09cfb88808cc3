//! The conversion: trajectory CSV rows → samples → states → wheel commands → CSV rows,
//! streamed, holding only the derivative window.

use std::io::{Read, Write};
use std::sync::mpsc::{self, SyncSender};

use crate::drive::{Dynamics, Kinematics};
use crate::error::{Error, Result};
use crate::io::{CsvIn, RowWriter};
use crate::model::{Convention, Robot};
use crate::path::{Layout, PathOptions, State, StateBuilder};

/// Columns written by `--emit state`, after `t`.
pub const STATE_COLUMNS: [&str; 9] = ["x", "y", "phi", "dx", "dy", "dphi", "ddx", "ddy", "ddphi"];

/// Everything that shapes a conversion besides the robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// From samples to states.
    pub path: PathOptions,
    /// Corrected or as-printed equations.
    pub convention: Convention,
    /// Write the state columns too.
    pub emit_state: bool,
    /// Fixed decimals instead of shortest round-trip numbers.
    pub precision: Option<usize>,
    /// Field delimiter of the trajectory.
    pub delimiter: u8,
    /// Field delimiter of the output.
    pub output_delimiter: u8,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            path: PathOptions::default(),
            convention: Convention::default(),
            emit_state: false,
            precision: None,
            delimiter: b',',
            output_delimiter: b',',
        }
    }
}

/// A robot prepared for converting paths: J₀ and the torque map built once.
pub struct Converter {
    kinematics: Kinematics,
    dynamics: Option<Dynamics>,
    options: Options,
    columns: Vec<String>,
}

/// What a finished conversion did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Summary {
    /// Rows written (one per sample).
    pub rows: u64,
}

impl Converter {
    /// Prepares `robot` for conversions with `options`.
    pub fn new(robot: &Robot, options: Options) -> Self {
        let kinematics = Kinematics::new(robot, options.convention);
        let dynamics = Dynamics::new(robot, options.convention);
        let mut columns = vec!["t".to_string()];
        if options.emit_state {
            columns.extend(STATE_COLUMNS.iter().map(|c| c.to_string()));
        }
        columns.extend(robot.wheels.iter().map(|w| format!("omega_{}", w.name)));
        if dynamics.is_some() {
            columns.extend(robot.wheels.iter().map(|w| format!("torque_{}", w.name)));
        }
        Converter {
            kinematics,
            dynamics,
            options,
            columns,
        }
    }

    /// The output header.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The wheel commands for one state: ω into `omega`, T into `torque` (left untouched for a
    /// robot without mass).
    pub fn commands(&self, s: &State, omega: &mut [f64], torque: &mut [f64]) {
        let sin_cos = s.pose[2].sin_cos();
        self.kinematics.wheel_speeds_at(sin_cos, s.vel, omega);
        if let Some(d) = &self.dynamics {
            d.torques_at(&self.kinematics, sin_cos, s, omega, torque);
        }
    }

    /// Converts a whole trajectory CSV from `input`, writing the output CSV to `output`.
    /// Rows are written as they are computed; on error, the rows before it have been written.
    ///
    /// Reading, parsing and differentiating run on a thread of their own, a few batches ahead
    /// of the wheel commands and the formatting, so the two halves of the work share two cores.
    /// [`Converter::run_on_one_thread`] gives the same bytes on the calling thread alone.
    pub fn run<R: Read + Send, W: Write>(&self, input: R, output: W) -> Result<Summary> {
        self.run_with(input, output, true)
    }

    /// [`Converter::run`] without the reading thread, for running many conversions side by side.
    pub fn run_on_one_thread<R: Read + Send, W: Write>(
        &self,
        input: R,
        output: W,
    ) -> Result<Summary> {
        self.run_with(input, output, false)
    }

    fn run_with<R: Read + Send, W: Write>(
        &self,
        input: R,
        output: W,
        two_threads: bool,
    ) -> Result<Summary> {
        let mut writer = RowWriter::new(
            output,
            self.options.precision,
            self.options.output_delimiter,
        );
        let mut header_written = false;
        let mut values = vec![0.0; self.columns.len()];
        let mut rows = 0;
        let mut write = |s: &State, line: u64| -> Result<()> {
            if !header_written {
                writer.header(&self.columns)?;
                header_written = true;
            }
            self.row(s, line, &mut values)?;
            rows += 1;
            Ok(writer.row(&values)?)
        };
        // Success means at least one row (a trajectory has ≥ 3 samples), so the header is out.
        self.for_each_state(input, two_threads, &mut write)?;
        writer.finish()?;
        Ok(Summary { rows })
    }

    /// Calls `visit` with every state and its wheel commands (ω, T; T empty without mass),
    /// on the calling thread and one reading thread. Non-finite commands are an error.
    pub fn visit<R: Read + Send>(
        &self,
        input: R,
        mut visit: impl FnMut(&State, &[f64], &[f64]) -> Result<()>,
    ) -> Result<u64> {
        let mut values = vec![0.0; self.columns.len()];
        let (first, n) = (self.omega_column(), self.kinematics.len());
        let mut rows = 0;
        self.for_each_state(input, true, &mut |s, line| {
            self.row(s, line, &mut values)?;
            rows += 1;
            let (omega, torque) = values[first..].split_at(n);
            visit(s, omega, torque)
        })?;
        Ok(rows)
    }

    /// Index of the first `omega_` column: after `t` and the state columns, if emitted.
    fn omega_column(&self) -> usize {
        1 + if self.options.emit_state {
            STATE_COLUMNS.len()
        } else {
            0
        }
    }

    /// Fills one output row for state `s` (from `line`): t, the state if emitted, ω, T.
    fn row(&self, s: &State, line: u64, values: &mut [f64]) -> Result<()> {
        values[0] = s.t;
        if self.options.emit_state {
            values[1..4].copy_from_slice(&s.pose);
            values[4..7].copy_from_slice(&s.vel);
            values[7..10].copy_from_slice(&s.acc);
        }
        let first = self.omega_column();
        let (omega, torque) = values[first..].split_at_mut(self.kinematics.len());
        self.commands(s, omega, torque);
        match values.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(k) => Err(Error::Row {
                line,
                problem: format!(
                    "column '{}' comes out as {} (a time step too small, or a radius or mass too extreme?)",
                    self.columns[k], values[k]
                ),
            }),
        }
    }

    /// Reads the trajectory and hands every state, in order, to `emit`.
    fn for_each_state<R: Read + Send>(
        &self,
        input: R,
        two_threads: bool,
        emit: &mut dyn FnMut(&State, u64) -> Result<()>,
    ) -> Result<()> {
        let mut reader = CsvIn::new(input, self.options.delimiter)?;
        let layout = Layout::from_header(reader.names())?;
        let path = self.options.path;
        if !two_threads {
            return read_states(&mut reader, &layout, path, &mut |states| {
                for (s, line) in states {
                    emit(s, *line)?;
                }
                Ok(true)
            });
        }
        std::thread::scope(|scope| -> Result<()> {
            let (tx, rx) = mpsc::sync_channel(BATCHES_AHEAD);
            scope.spawn(move || send_states(reader, layout, path, tx));
            for batch in rx {
                for (s, line) in batch? {
                    emit(&s, line)?;
                }
            }
            Ok(())
        })
    }

    /// The torque map, for a robot with mass.
    pub fn dynamics(&self) -> Option<&Dynamics> {
        self.dynamics.as_ref()
    }
}

/// A consumer of ready states (each with its sample's line); false stops the reading.
type Take<'a> = dyn FnMut(&[(State, u64)]) -> Result<bool> + 'a;

/// Reads, parses and differentiates every row, handing the states as they become ready
/// (each with the line of its sample) to `take`, which returns false to stop early.
fn read_states<R: Read>(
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

/// States per batch handed from the reading thread to the converting one.
const BATCH: usize = 1024;
/// Batches the reader may be ahead: memory stays bounded by BATCH·BATCHES_AHEAD states.
const BATCHES_AHEAD: usize = 4;

type Batch = Result<Vec<(State, u64)>>;

/// [`read_states`] on the reading thread: states go out in batches, then the first error
/// (after the states before it). Stops early when the receiver hangs up.
fn send_states<R: Read>(
    mut reader: CsvIn<R>,
    layout: Layout,
    path: PathOptions,
    tx: SyncSender<Batch>,
) {
    let capacity = BATCH + path.stencil.window();
    let mut batch = Vec::with_capacity(capacity);
    let result = read_states(&mut reader, &layout, path, &mut |states| {
        batch.extend_from_slice(states);
        if batch.len() >= BATCH {
            let full = std::mem::replace(&mut batch, Vec::with_capacity(capacity));
            // A failed send: the converting thread stopped (its own error, or a closed pipe).
            return Ok(tx.send(Ok(full)).is_ok());
        }
        Ok(true)
    });
    if tx.send(Ok(batch)).is_ok()
        && let Err(e) = result
    {
        let _ = tx.send(Err(e));
    }
}
