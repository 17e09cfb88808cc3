//! The conversion: trajectory CSV rows → samples → states → wheel commands → CSV rows,
//! streamed, holding only the derivative window.

use crate::io::Source;
use std::io::Write;

use crate::drive::battery::Bus;
use crate::drive::{Dynamics, Kinematics, STANDSTILL};
use crate::error::{Error, Field, Lacks, OptionProblem, Range, Result, Unit};
use crate::io::csv_out::finite_row;
use crate::io::pipeline::pipeline;
use crate::io::schema::{ACCELERATION, BUS_COLUMNS, POSE, TIME, VELOCITY};
use crate::io::{Columns, RowWriter, Table, WheelGroup};
use crate::model::Battery;
use crate::model::motor::Motion;
use crate::model::{Convention, Robot};
use crate::path::read::{read_batches, read_states};
use crate::path::{Form, HeadingSpan, Layout, PathOptions, State};
use smallvec::SmallVec;

/// Columns written by `--emit state`, after `t` (the schema's, [`crate::io::schema`]).
pub use crate::io::schema::STATE_COLUMNS;

mod feedforward;

/// Everything that shapes a conversion besides the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// From samples to states.
    pub path: PathOptions,
    /// Corrected or as-printed equations.
    pub convention: Convention,
    /// Extra column groups to write.
    pub emit: Emit,
    /// v_ε, the contact speed (m/s) below which a wheel is not rolling.
    pub standstill: f64,
    /// Fixed decimals instead of shortest round-trip numbers.
    pub precision: Option<usize>,
    /// Field delimiter of the trajectory.
    pub delimiter: u8,
    /// Column map and time unit of the trajectory.
    pub columns: Columns,
    /// Field delimiter of the output.
    pub output_delimiter: u8,
    /// The feedforward columns of `--emit feedforward` (SPEC 13), after every other group:
    /// `rim_speed_`, `rim_accel_`, with mass `rim_force_`, and with a motor on every wheel
    /// `motor_rpm_`, `torque_current_`, `duty_`. (Beside [`Emit`] rather than in it, so that
    /// `Emit`'s struct literals stay as they are.)
    pub feedforward: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            path: PathOptions::default(),
            convention: Convention::default(),
            emit: Emit::default(),
            standstill: STANDSTILL,
            precision: None,
            delimiter: b',',
            columns: Columns::default(),
            output_delimiter: b',',
            feedforward: false,
        }
    }
}

/// The extra column groups of `--emit` (SPEC 4.3); the columns always come in one order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Emit {
    /// x, y, phi and their derivatives, after `t`.
    pub state: bool,
    /// `current_<name>` then `voltage_<name>`, after the torques (needs a motor on every wheel).
    pub electrical: bool,
    /// `load_<name>` then `traction_<name>`, after those (needs `mass`).
    pub loads: bool,
}

/// Where a conversion reads and parses its input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reading {
    /// On a reading thread of its own, a few batches ahead of the wheel commands.
    OwnThread,
    /// On the converting thread (for running many conversions side by side).
    ThisThread,
}

impl Emit {
    /// The wheel column groups of a row, in order: ω, T with `torques`, and those emitted.
    pub fn groups(self, torques: bool) -> impl Iterator<Item = WheelGroup> {
        WheelGroup::ALL.iter().copied().filter(move |g| match g {
            WheelGroup::Omega => true,
            WheelGroup::Torque => torques,
            WheelGroup::Current | WheelGroup::Voltage => self.electrical,
            WheelGroup::Load | WheelGroup::Traction => self.loads,
            // Options::feedforward's, after these.
            _ => false,
        })
    }
}

impl Offsets {
    /// Where each group starts for `n` wheels, the groups `emit` asks for, with or without
    /// torques, with or without the bus columns.
    fn new(n: usize, emit: Emit, torques: bool, bus: bool) -> Offsets {
        let omega = 1 + if emit.state { STATE_COLUMNS.len() } else { 0 };
        let torque = omega + n;
        let electrical = torque + if torques { n } else { 0 };
        let bus_at = electrical + 2 * n;
        let loads = electrical
            + if emit.electrical {
                2 * n + if bus { BUS_COLUMNS.len() } else { 0 }
            } else {
                0
            };
        Offsets {
            omega,
            torque,
            electrical,
            bus: (emit.electrical && bus).then_some(bus_at),
            loads,
            feedforward: loads + if emit.loads { 2 * n } else { 0 },
        }
    }
}

/// A robot prepared for converting paths: J₀ and the torque map built once.
pub struct Converter {
    kinematics: Kinematics,
    dynamics: Option<Dynamics>,
    /// Each wheel's motor, when `electrical` or the feedforward's motor columns are emitted.
    motors: Vec<crate::model::Motor>,
    /// The battery with its resistance, when the file gives it as a map (SPEC 12).
    battery: Option<Battery>,
    /// V_b of each wheel's motor, for the duty of a battery without a map.
    volts: Vec<f64>,
    /// The feedforward groups written (SPEC 13).
    feedforward: Vec<WheelGroup>,
    /// r_i.
    radii: Vec<f64>,
    options: Options,
    /// Where each column group starts in a row.
    offsets: Offsets,
    columns: Vec<String>,
}

/// Where each group of an output row starts.
#[derive(Debug, Clone, Copy)]
struct Offsets {
    omega: usize,
    torque: usize,
    electrical: usize,
    /// The bus columns, when written.
    bus: Option<usize>,
    loads: usize,
    feedforward: usize,
}

/// What a finished conversion did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Rows written (one per sample).
    pub rows: u64,
    /// How far and how fast the heading turned (unwrapped or integrated).
    pub heading: HeadingSpan,
}

/// Refuses states already read that give no row to write.
fn not_empty(states: &[(State, u64)]) -> Result<()> {
    if states.is_empty() {
        return Err(Error::TooShort {
            samples: 0,
            needed: 1,
            reason: "a row to write",
        });
    }
    Ok(())
}

/// Where a conversion's finished rows go: the CSV writer, or columns of numbers.
trait RowSink {
    /// Takes the header, once, before the first row.
    fn header(&mut self, columns: &[String]) -> Result<()>;
    /// Takes one finished row of finite numbers.
    fn row(&mut self, values: &[f64]) -> Result<()>;
}

impl<W: Write> RowSink for RowWriter<W> {
    fn header(&mut self, columns: &[String]) -> Result<()> {
        Ok(RowWriter::header(self, columns)?)
    }

    fn row(&mut self, values: &[f64]) -> Result<()> {
        Ok(RowWriter::row(self, values)?)
    }
}

/// A row sink that keeps every column's numbers.
#[derive(Default)]
struct ColumnSink {
    columns: Vec<Vec<f64>>,
    /// The rows expected (0: not known), reserved in every column at the header.
    rows: usize,
}

impl RowSink for ColumnSink {
    fn header(&mut self, columns: &[String]) -> Result<()> {
        self.columns = columns
            .iter()
            .map(|_| Vec::with_capacity(self.rows))
            .collect();
        Ok(())
    }

    fn row(&mut self, values: &[f64]) -> Result<()> {
        for (column, &v) in self.columns.iter_mut().zip(values) {
            column.push(v);
        }
        Ok(())
    }
}

impl Converter {
    /// Prepares `robot` for conversions with `options`. Fails when `electrical` is asked of
    /// a wheel without a motor, or `loads` of a robot without mass.
    pub fn new(robot: &Robot, options: Options) -> Result<Self> {
        if !(options.standstill.is_finite() && options.standstill >= 0.0) {
            let (value, range) = (options.standstill, Range::AtLeast(0.0));
            let problem = OptionProblem::out_of_range(value, range, Unit::MetresPerSecond);
            return Err(Error::option(Field::Standstill, problem));
        }
        let kinematics = Kinematics::new(robot, options.convention);
        let dynamics = Dynamics::new(robot, options.convention, options.standstill);
        let emit = options.emit;
        let feedforward = feedforward::groups(robot, options.feedforward, dynamics.is_some());
        check_emit(robot, emit, dynamics.is_some())?;
        // Every wheel has one where the electrical or the motors' feedforward columns are
        // written (checked above, or by `feedforward::groups`).
        let motors = if emit.electrical || feedforward.contains(&WheelGroup::Duty) {
            robot
                .wheels()
                .iter()
                .filter_map(|w| w.motor.clone())
                .collect()
        } else {
            Vec::new()
        };
        let mut columns = vec![TIME.to_string()];
        if emit.state {
            columns.extend(STATE_COLUMNS.iter().map(|c| c.to_string()));
        }
        let battery = robot.battery_model().copied();
        for group in emit.groups(dynamics.is_some()) {
            columns.extend(robot.wheels().iter().map(|w| group.column(&w.name)));
            if group == WheelGroup::Voltage && battery.is_some() {
                columns.extend(BUS_COLUMNS.iter().map(|c| c.to_string()));
            }
        }
        for group in &feedforward {
            columns.extend(robot.wheels().iter().map(|w| group.column(&w.name)));
        }
        let n = kinematics.len();
        Ok(Converter {
            offsets: Offsets::new(n, emit, dynamics.is_some(), battery.is_some()),
            kinematics,
            dynamics,
            motors,
            battery,
            volts: (0..n)
                .map(|i| robot.battery_for(i).unwrap_or(f64::NAN))
                .collect(),
            feedforward,
            radii: robot.wheels().iter().map(|w| w.radius).collect(),
            options,
            columns,
        })
    }

    /// The wheel-speed map.
    pub fn kinematics(&self) -> &Kinematics {
        &self.kinematics
    }

    /// The options it converts with.
    pub fn options(&self) -> &Options {
        &self.options
    }

    /// The output header.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The wheel commands for one state: ω into `omega`, T into `torque` (left untouched for a
    /// robot without mass).
    pub fn commands(&self, s: &State, omega: &mut [f64], torque: &mut [f64]) {
        self.commands_at(s.pose[2].sin_cos(), s, omega, torque);
    }

    /// [`Converter::commands`] with (sin φ, cos φ) already computed.
    fn commands_at(&self, sin_cos: (f64, f64), s: &State, omega: &mut [f64], torque: &mut [f64]) {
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
    pub fn run<S: Source<Reader: Send>, W: Write>(&self, input: S, output: W) -> Result<Summary> {
        self.run_with(input, output, Reading::OwnThread)
    }

    /// [`Converter::run`] without the reading thread, for running many conversions side by side.
    pub fn run_on_one_thread<S: Source<Reader: Send>, W: Write>(
        &self,
        input: S,
        output: W,
    ) -> Result<Summary> {
        self.run_with(input, output, Reading::ThisThread)
    }

    fn run_with<S: Source<Reader: Send>, W: Write>(
        &self,
        input: S,
        output: W,
        reading: Reading,
    ) -> Result<Summary> {
        self.write_rows(output, |emit| {
            self.for_each_state(input, reading, emit).map(|_| ())
        })
    }

    /// Converts states already read (each with its sample's line or index), such as a
    /// planner's trajectory ([`crate::planner`]) whose velocities and accelerations are given,
    /// writing the output CSV to `output` as [`Converter::run`] does.
    pub fn run_states<W: Write>(&self, states: &[(State, u64)], output: W) -> Result<Summary> {
        not_empty(states)?;
        self.write_rows(output, |emit| {
            states.iter().try_for_each(|(s, line)| emit(s, *line))
        })
    }

    /// Writes the header and a row for every state `states` hands to its callback.
    fn write_rows<W: Write>(
        &self,
        output: W,
        states: impl FnOnce(&mut dyn FnMut(&State, u64) -> Result<()>) -> Result<()>,
    ) -> Result<Summary> {
        let mut writer = RowWriter::new(
            output,
            self.options.precision,
            self.options.output_delimiter,
        );
        let summary = self.rows_into(&mut writer, states)?;
        writer.finish()?;
        Ok(summary)
    }

    /// [`Converter::run`] into columns of numbers instead of CSV text: the table's names are
    /// the header's and its numbers the very doubles the CSV's shortest text stands for.
    /// `reading` says whether to read on a thread of its own, as [`Converter::run`] does, or
    /// on the calling thread alone, as [`Converter::run_on_one_thread`] does.
    pub fn run_columns<S: Source<Reader: Send>>(
        &self,
        input: S,
        reading: Reading,
    ) -> Result<(Table, Summary)> {
        let mut sink = ColumnSink {
            rows: input.rows_hint(),
            ..ColumnSink::default()
        };
        let summary = self.rows_into(&mut sink, |emit| {
            self.for_each_state(input, reading, emit).map(|_| ())
        })?;
        Ok((Table::new(self.columns.clone(), sink.columns), summary))
    }

    /// [`Converter::run_states`] into columns of numbers, as [`Converter::run_columns`].
    pub fn run_states_columns(&self, states: &[(State, u64)]) -> Result<(Table, Summary)> {
        not_empty(states)?;
        let mut sink = ColumnSink {
            rows: states.len(),
            ..ColumnSink::default()
        };
        let summary = self.rows_into(&mut sink, |emit| {
            states.iter().try_for_each(|(s, line)| emit(s, *line))
        })?;
        Ok((Table::new(self.columns.clone(), sink.columns), summary))
    }

    /// Hands the header and a row for every state `states` hands to its callback to `sink`.
    fn rows_into(
        &self,
        sink: &mut dyn RowSink,
        states: impl FnOnce(&mut dyn FnMut(&State, u64) -> Result<()>) -> Result<()>,
    ) -> Result<Summary> {
        let mut header_written = false;
        let mut values = vec![0.0; self.columns.len()];
        let mut summary = Summary {
            rows: 0,
            heading: HeadingSpan::default(),
        };
        let mut write = |s: &State, line: u64| -> Result<()> {
            if !header_written {
                sink.header(&self.columns)?;
                header_written = true;
            }
            self.row(s, line, &mut values)?;
            summary.rows += 1;
            summary.heading.push(s);
            sink.row(&values)
        };
        // Success means at least one row (a trajectory has ≥ 3 samples), so the header is out.
        states(&mut write)?;
        Ok(summary)
    }

    /// Calls `visit` with every state and its wheel commands (ω, T; T empty without mass),
    /// on the calling thread and one reading thread. Non-finite commands are an error.
    /// Returns the rows visited and the trajectory's form.
    pub fn visit<S: Source<Reader: Send>>(
        &self,
        input: S,
        mut visit: impl FnMut(&State, &[f64], &[f64]) -> Result<()>,
    ) -> Result<(u64, Form)> {
        let mut values = vec![0.0; self.columns.len()];
        let (first, n) = (self.offsets.omega, self.kinematics.len());
        let mut rows = 0;
        let form = self.for_each_state(input, Reading::OwnThread, &mut |s, line| {
            self.row(s, line, &mut values)?;
            rows += 1;
            let (omega, torque) = values[first..].split_at(n);
            visit(s, omega, torque)
        })?;
        Ok((rows, form))
    }

    /// [`Converter::visit`] on states already read (each with its sample's line), on the
    /// calling thread: the same commands, and the same error for non-finite ones.
    pub fn visit_states(
        &self,
        states: &[(State, u64)],
        mut visit: impl FnMut(&State, &[f64], &[f64]) -> Result<()>,
    ) -> Result<u64> {
        let mut values = vec![0.0; self.columns.len()];
        let (first, n) = (self.offsets.omega, self.kinematics.len());
        for (s, line) in states {
            self.row(s, *line, &mut values)?;
            let (omega, torque) = values[first..].split_at(n);
            visit(s, omega, torque)?;
        }
        Ok(states.len() as u64)
    }

    /// Fills one output row for state `s` (from `line`): t, the state if emitted, ω, T.
    fn row(&self, s: &State, line: u64, values: &mut [f64]) -> Result<()> {
        values[0] = s.t;
        if self.options.emit.state {
            values[POSE].copy_from_slice(&s.pose.0);
            values[VELOCITY].copy_from_slice(&s.vel.0);
            values[ACCELERATION].copy_from_slice(&s.acc.0);
        }
        let at = self.offsets;
        let n = self.kinematics.len();
        let (omega, rest) = values[at.omega..].split_at_mut(n);
        let (torque, rest) = rest.split_at_mut(at.electrical - at.torque);
        let sin_cos = s.pose[2].sin_cos();
        self.commands_at(sin_cos, s, omega, torque);
        let mut electrics: SmallVec<[(f64, f64); 8]> = SmallVec::new();
        if let Some(d) = &self.dynamics {
            for (i, motor) in self.motors.iter().enumerate() {
                let motion = Motion::rolling_if(d.rolls(i, omega[i]));
                let amps = motor.current(torque[i], omega[i], motion);
                electrics.push((amps, motor.voltage(omega[i], amps)));
            }
            if self.options.emit.electrical {
                let (currents, volts) = rest.split_at_mut(n);
                for (i, &(amps, v)) in electrics.iter().enumerate() {
                    currents[i] = amps;
                    volts[i] = v;
                }
            }
            if self.options.emit.loads {
                let (load, traction) = values[at.loads..].split_at_mut(n);
                d.loads_at(sin_cos, s, load, traction);
            }
        }
        let bus = self.battery.as_ref().map(|b| {
            let bus = Bus::of(b, electrics.iter().map(|&(amps, v)| (v, amps)));
            // Where the battery cannot deliver the power, its most: V_b/2 and V_b/(2·R_b).
            let v = bus.voltage.unwrap_or(0.5 * b.voltage());
            let current = bus
                .battery_current()
                .unwrap_or(0.5 * b.voltage() / b.resistance());
            (v, current)
        });
        if let (Some(at_bus), Some((v, current))) = (at.bus, bus) {
            values[at_bus] = v;
            values[at_bus + 1] = current;
        }
        if !self.feedforward.is_empty() {
            self.feedforward_row(sin_cos, s, &electrics, bus.map(|(v, _)| v), values);
        }
        finite_row(values, &self.columns, line, crate::error::Suspect::Extremes)
    }

    /// Reads the trajectory and hands every state, in order, to `emit`; returns its form.
    fn for_each_state<S: Source<Reader: Send>>(
        &self,
        input: S,
        reading: Reading,
        emit: &mut dyn FnMut(&State, u64) -> Result<()>,
    ) -> Result<Form> {
        let mut reader = input.open_rows(self.options.delimiter, &self.options.columns)?;
        let layout = Layout::of(&reader)?;
        let path = self.options.path;
        if reading == Reading::OwnThread {
            // Reading, parsing and differentiating on a second thread, a few batches ahead.
            let (reader, layout) = (&mut reader, &layout);
            pipeline(
                |send: &mut dyn FnMut(Vec<(State, u64)>) -> bool| {
                    read_batches(reader, layout, path, send)
                },
                &mut |batch: Vec<(State, u64)>| {
                    for (s, line) in &batch {
                        emit(s, *line)?;
                    }
                    Ok(())
                },
            )?;
        } else {
            read_states(&mut reader, &layout, path, &mut |states| {
                for (s, line) in states {
                    emit(s, *line)?;
                }
                Ok(true)
            })?;
        }
        Ok(layout.form)
    }

    /// The torque map, for a robot with mass.
    pub fn dynamics(&self) -> Option<&Dynamics> {
        self.dynamics.as_ref()
    }
}

/// Refuses the columns `emit` asks that the robot cannot give: `electrical` needs a motor on
/// every wheel and a mass, `loads` a mass (`has_dynamics`).
fn check_emit(robot: &Robot, emit: Emit, has_dynamics: bool) -> Result<()> {
    if emit.electrical {
        let missing: Vec<&str> = robot
            .wheels()
            .iter()
            .filter(|w| w.motor.is_none())
            .map(|w| w.name.as_str())
            .collect();
        if !missing.is_empty() || !has_dynamics {
            return Err(Error::option(
                Field::EmitElectrical,
                OptionProblem::Needs {
                    motors: true,
                    lacks: if missing.is_empty() {
                        Lacks::Mass
                    } else {
                        Lacks::Motors(missing.iter().map(|m| m.to_string()).collect())
                    },
                },
            ));
        }
    }
    if emit.loads && !has_dynamics {
        return Err(Error::option(
            Field::EmitLoads,
            OptionProblem::Needs {
                motors: false,
                lacks: Lacks::Mass,
            },
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// States already read convert to the bytes the file gives, every column group emitted.
    #[test]
    fn states_already_read_convert_as_their_file_does() {
        let robot = Robot::from_yaml(include_str!("../robots/omni4_dc.yaml")).unwrap();
        let options = Options {
            emit: Emit {
                state: true,
                electrical: true,
                loads: true,
            },
            ..Options::default()
        };
        let converter = Converter::new(&robot, options).unwrap();
        let text = include_str!("../trajectories/s_curve.csv");
        let states = crate::path::read::states(
            text.as_bytes(),
            b',',
            &Columns::default(),
            PathOptions::default(),
        )
        .unwrap();
        let (mut from_file, mut from_states) = (Vec::new(), Vec::new());
        let a = converter.run(text.as_bytes(), &mut from_file).unwrap();
        let b = converter.run_states(&states, &mut from_states).unwrap();
        assert_eq!(a, b);
        assert!(a.rows > 100);
        assert_eq!(from_file, from_states);
        assert!(matches!(
            converter.run_states(&[], Vec::new()),
            Err(Error::TooShort { samples: 0, .. })
        ));
    }
}
