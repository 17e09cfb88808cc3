//! The planners' files on the command line: opening a trajectory in any format, a
//! PathPlanner path's constraints as retime's options, and a retimed path written as a
//! Choreo trajectory.

use std::io::{Read, Write};

use anyhow::{Context, Result};
use omnidrive::Robot;
use omnidrive::path::{PathOptions, State};
use omnidrive::planner::{self, Format, Marks, Planned, choreo};
use omnidrive::retime::{RetimeOptions, TimedRow};

use crate::config::{Source, Stream};
use crate::files::reader;
use crate::logs::RowTimes;
use omnidrive::io::Rows;

/// A trajectory as a command reads it.
pub enum Input {
    /// Rows: CSV text to be streamed, or a robot log's table; `At` locates an error in them.
    Rows(Rows<Box<dyn Read + Send>>, At),
    /// A planner's file, read whole.
    Planned(Planned),
}

/// Where an error in the rows is: at a line of a CSV file, or at a time of a log.
#[derive(Debug, Clone, Default)]
pub struct At {
    log: Option<RowTimes>,
    /// False for a log's planned path without stamps (geometry only).
    pub timed: bool,
}

impl At {
    /// Refuses rows without a timing (a planned path without stamps) for a command other
    /// than `retime`.
    pub fn require_timing(&self, name: &str) -> Result<()> {
        if self.timed {
            return Ok(());
        }
        Err(crate::exit::BadInput(format!(
            "{name}: the path has no stamps (geometry only): `omnidrive retime` times it"
        ))
        .into())
    }

    /// What the rows' `t` counts from, ns: a bag's clock's first sample, else 0.
    pub fn origin(&self) -> i64 {
        self.log.as_ref().map_or(0, RowTimes::origin)
    }

    /// The command's error `e`, told where it is.
    pub fn locate(&self, e: omnidrive::Error) -> anyhow::Error {
        match &self.log {
            Some(times) => times.locate(e),
            None => e.into(),
        }
    }

    /// A failure to write the output, `e`, unless the log has an error of its own: that one
    /// (named after `source`) comes first, as reading the log whole tells it before any row
    /// is written (and what the log still had to tell, rows dropped at the ends, is told
    /// now).
    pub fn output_failure(&self, e: omnidrive::Error, source: &str) -> anyhow::Error {
        match self.log.as_ref().and_then(RowTimes::verdict) {
            Some(log) => anyhow::Error::from(log).context(source.to_string()),
            None => e.into(),
        }
    }
}

/// Opens `source` in its format (a planner's file is read whole, and one over
/// [`planner::MAX_BYTES`] is refused before reading; a log is read into a table of our
/// columns); `wrap` wraps the reader (a progress bar).
pub fn open(
    source: &Source,
    path: PathOptions,
    wrap: impl FnOnce(Box<dyn Read + Send>) -> Box<dyn Read + Send>,
) -> Result<Input> {
    if source.format.is_log() {
        let turn = match path.heading_unit {
            omnidrive::path::HeadingUnit::Degrees => 360.0,
            omnidrive::path::HeadingUnit::Radians => std::f64::consts::TAU,
        };
        let rows = crate::logs::read(source, turn)?;
        let at = At {
            log: Some(rows.at),
            timed: rows.timed,
        };
        return Ok(Input::Rows(Rows::Table(rows.table), at));
    }
    let input = wrap(reader(&source.stream)?);
    let Some(file) = source.format.planner() else {
        let at = At {
            log: None,
            timed: true,
        };
        return Ok(Input::Rows(Rows::Text(input), at));
    };
    let name = source.name();
    if let Stream::File(p) = &source.stream
        && let Ok(meta) = std::fs::metadata(p)
        && meta.len() > planner::MAX_BYTES
    {
        return Err(anyhow::Error::from(planner::too_large(file, meta.len())).context(name));
    }
    let bytes = planner::read_limited(input, file).with_context(|| name.clone())?;
    let planned =
        planner::read(&bytes, source.format, source.planner, path).with_context(|| name)?;
    Ok(Input::Planned(planned))
}

/// Which of the path's own settings the command line gave.
#[derive(Debug, Clone, Copy, Default)]
pub struct Given {
    pub start_speed: bool,
    pub end_speed: bool,
}

impl Given {
    /// The (start, end) speeds the command line gave, kept over an input's own.
    pub fn kept(&self) -> (bool, bool) {
        (self.start_speed, self.end_speed)
    }
}

/// Writes `rows` (retimed from the input poses `input`) as a Choreo trajectory named `name`
/// for `robot`, with the input's `marks`; returns a note for the user when the module forces
/// could not be given.
pub fn write_traj(
    out: &mut dyn Write,
    name: &str,
    robot: &Robot,
    input: &[[f64; 3]],
    rows: &[TimedRow],
    marks: &Marks,
) -> Result<Option<String>> {
    let (written, note) = planner::choreo_of(robot, name, input, rows, marks);
    choreo::write(out, &written)?;
    Ok(note.map(|n| n.to_string()))
}

/// Whether `stream` is to be written as a Choreo trajectory (a `.traj` file).
pub fn writes_traj(stream: &Stream) -> bool {
    matches!(stream, Stream::File(p) if Format::of_name(p) == Format::Choreo)
}

/// What `retime` times: the states (with whether their times are a timing), the robot and
/// options they are timed with, and what a Choreo output keeps of the input.
pub struct RetimeJob {
    pub states: Vec<(State, u64)>,
    pub timed: bool,
    pub robot: Robot,
    pub options: RetimeOptions,
    pub marks: Marks,
}

impl RetimeJob {
    /// The job for `input`: a CSV file's states, a Choreo trajectory's, or a PathPlanner
    /// path's points under its own constraints (unless `ignore_path`) with its nominal
    /// voltage as the battery where the robot file gives none.
    pub fn new(
        input: Input,
        robot: Robot,
        mut options: RetimeOptions,
        ignore_path: bool,
        given: &Given,
    ) -> Result<RetimeJob> {
        let (states, timed, marks, robot) = match input {
            Input::Rows(reader, at) => {
                let states = omnidrive::path::read::states(
                    reader,
                    options.delimiter,
                    &options.columns,
                    options.path,
                )
                .map_err(|e| at.locate(e))?;
                let marks = Marks::ends(states.len());
                (states, at.timed, marks, robot)
            }
            Input::Planned(Planned::Timed(t)) => {
                let marks = Marks::of_trajectory(&t);
                options = t.retime_options(options, given.kept());
                (t.states, true, marks, robot)
            }
            Input::Planned(Planned::Untimed(path)) => {
                let states = path.states();
                let marks = Marks::of_path(&path);
                let robot = if ignore_path {
                    robot
                } else {
                    options = path.retime_options(options, given.kept());
                    robot.with_default_battery(path.global.nominal_voltage)
                };
                (states, false, marks, robot)
            }
        };
        Ok(RetimeJob {
            states,
            timed,
            robot,
            options,
            marks,
        })
    }

    /// Where the speeds at the ends are the input's own (a PathPlanner path's, a Choreo
    /// trajectory's) and not at rest, a note saying so, for an error of the retiming.
    pub fn own_speeds(&self, given: &Given) -> Option<String> {
        let (start, end) = (self.options.start_speed, self.options.end_speed);
        let own = (!given.start_speed && start > 0.0) || (!given.end_speed && end > 0.0);
        own.then(|| {
            format!(
                "timed from {} m/s to {} m/s, the input's own speeds at its ends \
                 (--start-speed and --end-speed set others)",
                crate::report::number(start),
                crate::report::number(end)
            )
        })
    }

    /// The input's poses, in order.
    pub fn poses(&self) -> Vec<[f64; 3]> {
        self.states.iter().map(|(s, _)| s.pose.0).collect()
    }
}

/// `states` converted for `robot` as `plot` draws them: the state, and the motors' and the
/// loads' columns where the robot has them.
pub fn convert_for_plot(robot: &Robot, states: &[(State, u64)]) -> omnidrive::Result<Vec<u8>> {
    let mut csv = Vec::new();
    omnidrive::Converter::new(robot, plot_options(robot))?.run_states(states, &mut csv)?;
    Ok(csv)
}

/// The options `plot` converts a trajectory with for `robot`: the state, and the motors'
/// and the loads' columns where the robot has them.
pub fn plot_options(robot: &Robot) -> omnidrive::Options {
    let has_motors = robot.wheels().iter().all(|w| w.motor.is_some());
    omnidrive::Options {
        emit: omnidrive::convert::Emit {
            state: true,
            electrical: has_motors && robot.body().is_some(),
            loads: robot.body().is_some(),
        },
        ..omnidrive::Options::default()
    }
}

/// A conversion's error at a state of a planner's trajectory: a row's problem is told at the
/// sample it comes from (`trajectory.samples[150]`), not at a line the file does not have.
pub fn at_sample(e: omnidrive::Error) -> anyhow::Error {
    match e {
        omnidrive::Error::Row { line, problem } => {
            crate::exit::BadInput(format!("trajectory.samples[{line}]: {problem}")).into()
        }
        e => e.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use omnidrive::error::{RowProblem, Suspect};

    /// A row's problem in a planner's states names the sample, every other error passes as
    /// it is.
    #[test]
    fn a_rows_problem_is_told_at_its_sample() {
        let row = omnidrive::Error::Row {
            line: 150,
            problem: RowProblem::NotFinite {
                column: "torque_fl".into(),
                value: f64::NAN,
                suspect: Suspect::Extremes,
            },
        };
        let shown = at_sample(row).to_string();
        assert!(shown.starts_with("trajectory.samples[150]: "), "{shown}");
        assert!(shown.contains("torque_fl"), "{shown}");
        let other = omnidrive::Error::Empty;
        assert_eq!(
            at_sample(other).to_string(),
            omnidrive::Error::Empty.to_string()
        );
    }
}
