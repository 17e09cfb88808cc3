//! The `omnidrive` Python package's native part: the library's robot, conversion, check,
//! retime, odometry and readers on numpy arrays, with the GIL released while Rust computes.
//! The Python layer (`python/omnidrive/__init__.py`) gives the functions their keywords.

mod errors;
mod input;
mod logs;
mod options;

use numpy::PyArray2;
use omnidrive::convert::Reading;
use omnidrive::io::Table;
use omnidrive::planner::Planned;
use omnidrive::retime::RetimeOptions;
use omnidrive::tools::odometry::{Integration, Odometry, OdometryOptions};
use omnidrive::{Convention, Converter, Error};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use errors::{InputError, OmnidriveError, to_py};
use input::{Given, Input, Said, read_csv, to_dict};
use options::{ConvertKw, PathKw};

/// A validated robot: its wheels, J₀ and the torque map, built once.
#[pyclass(frozen, module = "omnidrive._omnidrive")]
struct Robot {
    robot: omnidrive::Robot,
}

#[pymethods]
impl Robot {
    /// The robot of a YAML text; its warnings warned unless `quiet` (a robot unpickled: they
    /// were warned where it was read).
    #[staticmethod]
    #[pyo3(signature = (text, file, quiet = false))]
    fn from_yaml_text(
        py: Python<'_>,
        text: &str,
        file: Option<&str>,
        quiet: bool,
    ) -> PyResult<Robot> {
        let robot = omnidrive::Robot::from_yaml(text).map_err(|e| to_py(e, file))?;
        if !quiet {
            let said: Vec<String> = robot
                .warnings()
                .iter()
                .map(|w| format!("{}{w}", about(file)))
                .collect();
            warn(py, &said)?;
        }
        Ok(Robot { robot })
    }

    /// The wheels' table: name, contact point, rolling direction and roller angle (rad),
    /// radius, inertia and limits.
    #[getter]
    fn wheels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for w in self.robot.wheels() {
            let d = PyDict::new(py);
            d.set_item("name", &w.name)?;
            d.set_item("x", w.position[0])?;
            d.set_item("y", w.position[1])?;
            d.set_item("direction", w.direction)?;
            d.set_item("roller", w.roller)?;
            d.set_item("radius", w.radius)?;
            d.set_item("inertia", w.inertia)?;
            d.set_item("max_speed", w.max_speed)?;
            d.set_item("max_torque", w.max_torque)?;
            d.set_item("motor", w.motor.is_some())?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// J₀ (N×3): ω = J₀ · (u, v, φ̇), the body twist; `as_printed` with the roller wheels'
    /// rotation term signed as usually printed (README: Errata).
    fn j0<'py>(&self, py: Python<'py>, as_printed: bool) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let convention = if as_printed {
            Convention::AsPrinted
        } else {
            Convention::Corrected
        };
        let rows: Vec<Vec<f64>> = self
            .robot
            .matrices(convention)
            .j0
            .iter()
            .map(|r| r.to_vec())
            .collect();
        Ok(PyArray2::from_vec2(py, &rows)?)
    }

    /// (rank, condition number, singular values) of J₀.
    #[getter]
    fn conditioning(&self) -> (usize, f64, [f64; 3]) {
        let c = self.robot.conditioning();
        (c.rank, c.condition_number, c.singular_values)
    }

    /// What looks like a mistake in the robot file but is not an error, in the CLI's words
    /// (`check` warns them).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.robot.warnings().to_vec()
    }

    /// Whether the robot has mass (so torques are computed).
    #[getter]
    fn has_mass(&self) -> bool {
        self.robot.body().is_some()
    }
}

/// Converts `given`: the columns of `convert`'s output by name, and the warnings.
#[pyfunction]
fn convert<'py>(
    py: Python<'py>,
    robot: &Robot,
    given: Given<'py>,
    path: PathKw,
    kw: ConvertKw,
) -> PyResult<Bound<'py, PyDict>> {
    let file = given.file();
    let log = path.log()?;
    let options = kw.options(&path)?;
    let options_path = options.path;
    let mut said = Said::new();
    let result = {
        let input = given.pending()?;
        py.detach(|| {
            let converter = Converter::new(&robot.robot, options)?;
            let (table, summary) = match input.open(options_path, &log, &mut said)? {
                Input::Table(t) => converter.run_columns(t, Reading::ThisThread),
                Input::Csv(f) => converter.run_columns(f, Reading::OwnThread),
                Input::Planned(p) => converter.run_states_columns(&p.timed()?.states),
            }?;
            said.extend(degrees(file.as_deref(), options_path, &summary.heading));
            Ok(table)
        })
    };
    let table = result.map_err(|e| failed(py, &said, to_py(e, file.as_deref())))?;
    warn(py, &said)?;
    to_dict(py, table)
}

/// The warning of a heading read in radians that looks like degrees.
fn degrees(
    file: Option<&str>,
    path: omnidrive::PathOptions,
    heading: &omnidrive::path::HeadingSpan,
) -> Option<String> {
    if path.heading_unit != omnidrive::path::HeadingUnit::Radians {
        return None;
    }
    let question = heading.degrees_question()?;
    Some(format!(
        "{}{question} Then pass heading_unit=\"deg\"",
        about(file)
    ))
}

/// Warns each of `said` as an `OmnidriveWarning` at the caller of the package's function (the
/// CLI's warnings); a warnings filter that makes one an error raises it, as `--strict` stops
/// at the first warning.
fn warn(py: Python<'_>, said: &[String]) -> PyResult<()> {
    let category = py.import("omnidrive")?.getattr("OmnidriveWarning")?;
    for message in said {
        let text = std::ffi::CString::new(message.replace('\0', " "))?;
        // 2: the caller of the package's function (1 is the package's own line).
        PyErr::warn(py, &category, &text, 2)?;
    }
    Ok(())
}

/// `err`, once the warnings said before it are warned (the CLI says them before its error);
/// a warning made an error by a filter is raised instead.
fn failed(py: Python<'_>, said: &[String], err: PyErr) -> PyErr {
    match warn(py, said) {
        Ok(()) => err,
        Err(warning) => warning,
    }
}

/// What a warning is about: `FILE: `, or nothing for columns.
fn about(file: Option<&str>) -> String {
    file.map_or(String::new(), |f| format!("{f}: "))
}

/// Checks `given` against the robot's limits: `check --json`'s fields, as JSON text, and
/// the warnings.
#[pyfunction]
fn check(
    py: Python<'_>,
    robot: &Robot,
    given: Given<'_>,
    path: PathKw,
    kw: ConvertKw,
) -> PyResult<String> {
    let file = given.file();
    let log = path.log()?;
    let options = kw.options(&path)?;
    let (input, at) = (given.pending()?, options.path);
    let mut said = Said::new();
    let report = py.detach(|| {
        let converter = Converter::new(&robot.robot, options)?;
        let r = &robot.robot;
        let report = match input.open(at, &log, &mut said)? {
            Input::Table(t) => omnidrive::check::check_limits(r, &converter, t),
            Input::Csv(f) => omnidrive::check::check_limits(r, &converter, f),
            Input::Planned(p) => omnidrive::check::check_states(r, &converter, &p.timed()?.states),
        }?;
        said.extend(degrees(file.as_deref(), at, &report.heading));
        Ok(report)
    });
    let report = report.map_err(|e| failed(py, &said, to_py(e, file.as_deref())))?;
    let json =
        serde_json::to_string(&report).map_err(|e| OmnidriveError::new_err(e.to_string()))?;
    warn(py, &said)?;
    Ok(json)
}

/// Retime's keywords beyond the path's.
#[derive(FromPyObject, Default)]
#[pyo3(from_item_all)]
struct RetimeKw {
    margin: Option<f64>,
    rate: Option<f64>,
    emit_twist: Option<bool>,
}

/// A retiming's duration, the input's own, and the input run by its uniform slowdown.
type Durations = (f64, Option<f64>, Option<f64>);

/// Retimes `given`: the retimed rows' columns, the summary's duration, the input's own and
/// the uniform slowdown's, and the warnings.
#[pyfunction]
fn retime<'py>(
    py: Python<'py>,
    robot: &Robot,
    given: Given<'py>,
    path: PathKw,
    kw: RetimeKw,
) -> PyResult<(Bound<'py, PyDict>, Durations)> {
    let file = given.file();
    let log = path.log()?;
    let default = RetimeOptions::default();
    let options = RetimeOptions {
        margin: kw.margin.unwrap_or(default.margin),
        rate: kw.rate,
        emit_twist: kw.emit_twist.unwrap_or(false),
        path: path.path()?,
        delimiter: path.delimiter()?,
        columns: path.columns()?,
        ..default
    };
    let (input, at) = (given.pending()?, options.path);
    let (rate, mut said) = (options.rate, Said::new());
    let result = py.detach(|| -> omnidrive::Result<_> {
        let (r, mut csv) = (&robot.robot, Vec::new());
        let twist = options.emit_twist;
        let summary = match input.open(at, &log, &mut said)? {
            Input::Table(t) => omnidrive::retime::retime(r, t, &mut csv, options)?,
            Input::Csv(f) => omnidrive::retime::retime(r, f, &mut csv, options)?,
            Input::Planned(p) => {
                let (states, timed) = match p {
                    Planned::Timed(t) => (t.states, true),
                    Planned::Untimed(_) => return Err(untimed_path()),
                };
                let retimed = omnidrive::retime::retime_states(r, &states, timed, options)?;
                omnidrive::retime::write_csv(&mut csv, b',', twist, &retimed.rows)?;
                retimed.summary
            }
        };
        said.extend(degrees(file.as_deref(), at, &summary.heading));
        // What the CLI's summary counts, and its --strict refuses: Python has no summary.
        if summary.dropped > 0 && rate.is_none() {
            said.push(format!(
                "{}{} poses dropped (repeats, or too close to the one before for their times \
                 to differ): the output has fewer rows than the input",
                about(file.as_deref()),
                summary.dropped
            ));
        }
        // Retimed rows are a few thousand: their text is the CLI's, read back exactly.
        Ok((
            read_csv(csv.as_slice(), b',', &Default::default())?,
            summary,
        ))
    });
    let (table, s) = result.map_err(|e| failed(py, &said, to_py(e, file.as_deref())))?;
    warn(py, &said)?;
    Ok((
        to_dict(py, table)?,
        (s.duration, s.input_duration, s.uniform),
    ))
}

/// A PathPlanner path's constraints are the CLI's to read (`omnidrive retime PATH.path`).
fn untimed_path() -> Error {
    Error::Io(std::io::Error::new(
        std::io::ErrorKind::Unsupported,
        "a PathPlanner .path is retimed by the omnidrive CLI, not yet from Python",
    ))
}

/// Odometry's keywords beyond the path's.
#[derive(FromPyObject, Default)]
#[pyo3(from_item_all)]
struct OdometryKw {
    integrator: Option<String>,
}

/// The path driven by the wheel speeds or positions (and gyro) of `given`, and the warnings.
#[pyfunction]
fn odometry<'py>(
    py: Python<'py>,
    robot: &Robot,
    given: Given<'py>,
    path: PathKw,
    kw: OdometryKw,
) -> PyResult<Bound<'py, PyDict>> {
    let file = given.file();
    let log = path.log()?;
    let integration = match kw.integrator.as_deref() {
        None | Some("exact") => Integration::ExactArc,
        Some("trapezoid") => Integration::Trapezoid,
        Some(other) => {
            return Err(InputError::new_err(format!(
                "integrator: expected \"exact\" or \"trapezoid\", got {other:?}"
            )));
        }
    };
    let options = OdometryOptions {
        start: path.start()?,
        integration,
        gyro_unit: path.heading_unit()?,
        delimiter: path.delimiter()?,
        columns: path.columns()?,
        ..OdometryOptions::default()
    };
    let input = given.pending()?;
    let mut said = Said::new();
    let result = py.detach(|| -> omnidrive::Result<Table> {
        let (odometry, mut csv) = (Odometry::new(&robot.robot), Vec::new());
        let path = omnidrive::PathOptions {
            heading_unit: options.gyro_unit,
            ..Default::default()
        };
        let summary = match input.open(path, &log, &mut said)? {
            Input::Table(t) => odometry.run(t, &mut csv, &options)?,
            Input::Csv(f) => odometry.run(f, &mut csv, &options)?,
            Input::Planned(_) => return Err(wheels_expected()),
        };
        let about = about(file.as_deref());
        if let Some((question, degrees)) = summary.gyro_unit_question() {
            let hint = if degrees { "pass" } else { "leave out" };
            said.push(format!(
                "{about}{question} Then {hint} heading_unit=\"deg\""
            ));
        }
        if let Some(suspect) = summary.slip.suspect() {
            said.push(format!("{about}{suspect}"));
        }
        read_csv(csv.as_slice(), options.delimiter, &Default::default())
    });
    let table = result.map_err(|e| failed(py, &said, to_py(e, file.as_deref())))?;
    warn(py, &said)?;
    to_dict(py, table)
}

fn wheels_expected() -> Error {
    Error::Io(std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        "odometry reads wheel positions or speeds (CSV), not a planner's file",
    ))
}

/// Every column of a file as numbers: a CSV file's columns (renamed by the map, times in
/// seconds); a Choreo trajectory's t, x, y, phi and their derivatives as given; a log's
/// mapped signals on one clock.
#[pyfunction]
fn read<'py>(
    py: Python<'py>,
    given: std::path::PathBuf,
    path: PathKw,
) -> PyResult<Bound<'py, PyDict>> {
    let file = given.display().to_string();
    let log = path.log()?;
    let (delimiter, columns, options) = (path.delimiter()?, path.columns()?, path.path()?);
    let mut said = Said::new();
    let result =
        py.detach(
            || match input::Pending::Path(&given).open(options, &log, &mut said)? {
                Input::Csv(f) => read_csv(f, delimiter, &columns),
                Input::Planned(p) => {
                    let states = p.timed()?.states;
                    let mut names = vec!["t".to_string()];
                    names.extend(
                        omnidrive::convert::STATE_COLUMNS
                            .iter()
                            .map(|c| c.to_string()),
                    );
                    let mut data = vec![Vec::with_capacity(states.len()); names.len()];
                    for (s, _) in &states {
                        let row = [s.t]
                            .into_iter()
                            .chain(s.pose.0)
                            .chain(s.vel.0)
                            .chain(s.acc.0);
                        for (column, v) in data.iter_mut().zip(row) {
                            column.push(v);
                        }
                    }
                    Ok(Table::new(names, data))
                }
                Input::Table(t) => Ok(t),
            },
        );
    let table = result.map_err(|e| failed(py, &said, to_py(e, Some(&file))))?;
    warn(py, &said)?;
    to_dict(py, table)
}

#[pymodule]
fn _omnidrive(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add_function(wrap_pyfunction!(convert, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(retime, m)?)?;
    m.add_function(wrap_pyfunction!(odometry, m)?)?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add("OmnidriveError", m.py().get_type::<OmnidriveError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    Ok(())
}
