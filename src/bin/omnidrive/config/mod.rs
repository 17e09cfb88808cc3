//! The second stage of argument handling: every command's clap arguments become a plain,
//! checked config, and the rules for standard input/output and delimiters live here, once.

use std::path::PathBuf;

use omnidrive::frame::Pose;
use omnidrive::io::Columns;
use omnidrive::tools::generate::{Heading, PathSpec, Shape, Waypoints};
use omnidrive::tools::odometry::{Integration, OdometryOptions};
use omnidrive::{Convention, Options, PathOptions, Stencil};

use omnidrive::planner::{Format, ReadOptions};

use crate::cli::{
    CheckArgs, ColumnArgs, FormatArgs, FormatName, GenArgs, HeadingRule, HeadingUnit, Integrator,
    OdometryArgs, PathArgs, PlotArgs, RetimeArgs, ShapeName, TimeOrigin, TimeUnit,
};
use crate::exit::Usage;
use crate::logs::LogOptions;

mod convert_jobs;
mod diff;

pub use convert_jobs::{ConvertConfig, Job};
pub use diff::DiffConfig;

type Result<T> = std::result::Result<T, Usage>;

/// Where data comes from or goes to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Stream {
    /// Standard input or standard output.
    Std,
    /// A named file.
    File(PathBuf),
}

impl Stream {
    /// `-` or no path is standard input/output.
    pub fn from_arg(arg: Option<&PathBuf>) -> Stream {
        match arg {
            Some(p) if p.as_os_str() != "-" => Stream::File(p.clone()),
            _ => Stream::Std,
        }
    }

    /// Name for messages.
    pub fn name(&self) -> String {
        match self {
            Stream::Std => "<stdin>".into(),
            Stream::File(p) => p.display().to_string(),
        }
    }

    /// The delimiter of this stream: `explicit` if given; else, for a file, tab for `.tsv`
    /// and `,` otherwise; for standard input or output, `std_default`.
    pub fn delimiter(&self, explicit: Option<u8>, std_default: u8) -> u8 {
        explicit.unwrap_or(match self {
            Stream::File(p) if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("tsv")) => {
                b'\t'
            }
            Stream::File(_) => b',',
            Stream::Std => std_default,
        })
    }
}

/// A trajectory to read: where from, in which format, and how a planner's file is read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Source {
    pub stream: Stream,
    pub format: Format,
    pub planner: ReadOptions,
    /// How a log's signals become rows.
    pub log: LogOptions,
}

impl Source {
    /// Name for messages.
    pub fn name(&self) -> String {
        self.stream.name()
    }

    /// The source with the log flags of `args` (refused where they do not apply).
    pub fn with_log(mut self, args: &ColumnArgs) -> Result<Source> {
        args.check_for(self.format, &self.name())?;
        self.log = args.log_options(&args.columns()?);
        Ok(self)
    }
}

impl FormatArgs {
    /// The format of `stream`: `--format` if given, else by the file's extension (CSV for
    /// standard input).
    pub fn format_of(&self, stream: &Stream) -> Format {
        match (self.format, stream) {
            (Some(FormatName::Csv), _) => Format::Csv,
            (Some(FormatName::Choreo), _) => Format::Choreo,
            (Some(FormatName::Pathplanner), _) => Format::PathPlanner,
            (Some(FormatName::Wpilog), _) => Format::Wpilog,
            (Some(FormatName::Bag), _) => Format::Bag,
            (None, Stream::File(p)) => Format::of_path(p),
            (None, Stream::Std) => Format::Csv,
        }
    }

    /// The source `stream` is, read with `--split` and `differentiate`: those two are
    /// refused for a file they do not apply to.
    pub fn source(&self, stream: Stream, differentiate: bool) -> Result<Source> {
        let format = self.format_of(&stream);
        let name = stream.name();
        if format != Format::Choreo {
            let flag = match (self.split, differentiate) {
                (Some(_), _) => Some("--split"),
                (None, true) => Some("--differentiate"),
                (None, false) => None,
            };
            if let Some(flag) = flag {
                return Err(Usage::new(format!(
                    "{flag} applies to a Choreo trajectory (.traj or --format choreo); {name} \
                     is read as {}",
                    match format {
                        Format::PathPlanner => "a PathPlanner path",
                        _ => "CSV",
                    }
                )));
            }
        }
        Ok(Source {
            stream,
            format,
            planner: ReadOptions {
                split: self.split,
                differentiate,
            },
            log: LogOptions::default(),
        })
    }
}

/// A checked `check` invocation.
#[derive(Debug)]
pub struct CheckConfig {
    pub robot: PathBuf,
    /// The trajectory to check the limits on, if any.
    pub trajectory: Option<Source>,
    pub json: bool,
    /// Conversion options, the trajectory's delimiter included.
    pub options: Options,
}

/// A checked `odometry` invocation.
#[derive(Debug)]
pub struct OdometryConfig {
    pub robot: PathBuf,
    pub input: Source,
    pub output: Stream,
    pub options: OdometryOptions,
}

/// A checked `retime` invocation.
#[derive(Debug)]
pub struct RetimeConfig {
    pub robot: PathBuf,
    pub input: Source,
    /// Time a PathPlanner path by the robot alone.
    pub ignore_path_constraints: bool,
    /// Which of a path's own settings the command line gives.
    pub given: crate::planned::Given,
    pub output: Stream,
    pub quiet: bool,
    pub options: omnidrive::retime::RetimeOptions,
}

/// A checked `plot` invocation.
#[derive(Debug)]
pub struct PlotConfig {
    pub robot: Option<PathBuf>,
    pub input: Source,
    pub output: Stream,
    /// `--title`, or the input's file name; `None` for standard input (see
    /// [`PlotConfig::title`]).
    pub title: Option<String>,
    pub delimiter: u8,
    pub columns: Columns,
}

impl PlotConfig {
    /// The title: the one given, or the input's file name; for standard input, that and the
    /// robot's name and file when `--robot` gives them (`robot` is that file read).
    pub fn title(&self, robot: Option<&omnidrive::Robot>) -> String {
        const INPUT: &str = "standard input";
        if let Some(title) = &self.title {
            return title.clone();
        }
        let (Some(path), Some(robot)) = (&self.robot, robot) else {
            return INPUT.into();
        };
        let file = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into(),
        );
        match robot.name() {
            Some(name) => format!("{INPUT}, robot {name} ({file})"),
            None => format!("{INPUT}, robot {file}"),
        }
    }
}

/// A checked `gen` invocation.
#[derive(Debug)]
pub struct GenConfig {
    pub spec: PathSpec,
    pub output: Stream,
    pub delimiter: u8,
}

/// The library's heading unit for the command line's.
fn heading_unit(unit: HeadingUnit) -> omnidrive::path::HeadingUnit {
    match unit {
        HeadingUnit::Rad => omnidrive::path::HeadingUnit::Radians,
        HeadingUnit::Deg => omnidrive::path::HeadingUnit::Degrees,
    }
}

/// Parses `--start X,Y,PHI`, PHI in `unit`, into metres and radians.
pub fn parse_start(text: Option<&str>, unit: HeadingUnit) -> Result<Pose> {
    let Some(text) = text else {
        return Ok(Pose::default());
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let nums: Vec<f64> = parts.iter().filter_map(|p| p.parse().ok()).collect();
    if parts.len() != 3 || nums.len() != 3 || nums.iter().any(|v| !v.is_finite()) {
        return Err(Usage::new(format!(
            "--start: expected three finite numbers X,Y,PHI, got \"{text}\""
        )));
    }
    let phi = match unit {
        HeadingUnit::Rad => nums[2],
        HeadingUnit::Deg => nums[2].to_radians(),
    };
    Ok(Pose([nums[0], nums[1], phi]))
}

/// Parses a `--delimiter` value.
pub fn parse_delimiter(text: &str) -> Result<u8> {
    let d = match text {
        "tab" | "\\t" | "\t" => b'\t',
        t if t.len() == 1 && t.is_ascii() => t.as_bytes()[0],
        _ => {
            return Err(Usage::new(format!(
                "--delimiter: expected one ASCII character or `tab`, got \"{text}\""
            )));
        }
    };
    if d.is_ascii_alphanumeric() || b".+-\"\n\r".contains(&d) {
        return Err(Usage::new(format!(
            "--delimiter: '{}' can appear inside numbers or quotes",
            d as char
        )));
    }
    Ok(d)
}

impl ColumnArgs {
    /// An explicit `--delimiter`.
    pub fn delimiter(&self) -> Result<Option<u8>> {
        self.delimiter.as_deref().map(parse_delimiter).transpose()
    }

    /// The column map and time unit.
    pub fn columns(&self) -> Result<Columns> {
        let mut columns = Columns::default();
        columns.time_unit = match self.time_unit {
            TimeUnit::S => omnidrive::io::TimeUnit::S,
            TimeUnit::Ms => omnidrive::io::TimeUnit::Ms,
            TimeUnit::Us => omnidrive::io::TimeUnit::Us,
            TimeUnit::Ns => omnidrive::io::TimeUnit::Ns,
        };
        columns.time_origin = match self.time_origin {
            TimeOrigin::File => omnidrive::io::TimeOrigin::File,
            TimeOrigin::First => omnidrive::io::TimeOrigin::First,
        };
        for text in &self.map {
            columns = columns.with_map(text).map_err(Usage::from_library)?;
        }
        Ok(columns)
    }
}

impl PathArgs {
    /// The conversion options these arguments describe.
    pub(super) fn options(&self) -> Result<Options> {
        let stencil = Stencil::new(self.window, self.order).map_err(Usage::from_library)?;
        let heading_unit = heading_unit(self.heading_unit);
        Ok(Options {
            path: PathOptions {
                stencil,
                start: parse_start(self.start.as_deref(), self.heading_unit)?,
                heading_unit,
                unwrap: !self.no_unwrap,
            },
            standstill: self.standstill.0,
            convention: if self.as_printed {
                Convention::AsPrinted
            } else {
                Convention::Corrected
            },
            columns: self.columns.columns()?,
            ..Options::default()
        })
    }
}

impl CheckArgs {
    /// Checks the arguments.
    pub fn config(&self) -> Result<CheckConfig> {
        let trajectory = self.trajectory.as_ref().map(|p| Stream::from_arg(Some(p)));
        let columns = &self.path.columns;
        if trajectory.is_none()
            && (!columns.map.is_empty()
                || columns.time_unit != TimeUnit::S
                || columns.time_origin != TimeOrigin::File
                || columns.delimiter.is_some()
                || columns.clock.is_some()
                || columns.hold
                || columns.topic.is_some()
                || columns.log_time)
        {
            return Err(Usage::new(
                "--map, --time-unit, --delimiter and the log flags read a trajectory: give one \
                 (or `-` for standard input)",
            ));
        }
        let mut options = self.path.options()?;
        if let Some(t) = &trajectory {
            options.delimiter = t.delimiter(columns.delimiter()?, b',');
        }
        let differentiate = self.path.differentiate;
        let trajectory = match trajectory {
            Some(t) => Some(
                self.format
                    .source(t, differentiate)?
                    .with_log(&self.path.columns)?,
            ),
            None if self.format.format.is_some()
                || self.format.split.is_some()
                || differentiate =>
            {
                return Err(Usage::new(
                    "--format, --split and --differentiate read a trajectory: give one",
                ));
            }
            None => None,
        };
        Ok(CheckConfig {
            robot: self.robot.clone(),
            trajectory,
            json: self.json,
            options,
        })
    }
}

impl OdometryArgs {
    /// Checks the arguments.
    pub fn config(&self) -> Result<OdometryConfig> {
        let input = Stream::from_arg(self.input.as_ref());
        let options = OdometryOptions {
            start: parse_start(self.start.as_deref(), self.heading_unit)?,
            integration: match self.integrator {
                Integrator::Exact => Integration::ExactArc,
                Integrator::Trapezoid => Integration::Trapezoid,
            },
            gyro_unit: heading_unit(self.heading_unit),
            delimiter: input.delimiter(self.columns.delimiter()?, b','),
            columns: self.columns.columns()?,
            emit_slip: self.emit.contains(&crate::cli::OdometryEmit::Slip),
        };
        let input = self.format.source(input, false)?;
        if input.format.planner().is_some() {
            return Err(Usage::new(format!(
                "odometry reads wheel positions or speeds: {} is a planner's file",
                input.name()
            )));
        }
        let input = input.with_log(&self.columns)?;
        Ok(OdometryConfig {
            robot: self.robot.clone(),
            input,
            output: Stream::from_arg(self.output.as_ref()),
            options,
        })
    }
}

impl RetimeArgs {
    /// Checks the arguments.
    pub fn config(&self) -> Result<RetimeConfig> {
        let input = Stream::from_arg(self.input.as_ref());
        let output = Stream::from_arg(self.output.as_ref());
        let heading_unit = heading_unit(self.heading_unit);
        let delimiter = self.columns.delimiter()?;
        // As convert: standard output follows the input (a `.tsv` input gives tabs).
        let input_delimiter = input.delimiter(delimiter, b',');
        // The angular limits in the heading unit, the library's in radians; a value the library
        // refuses is passed as typed, so that its message shows it.
        let angular = |v: f64| match self.heading_unit {
            HeadingUnit::Deg if v.is_finite() && v > 0.0 => v.to_radians(),
            _ => v,
        };
        let options = omnidrive::retime::RetimeOptions {
            margin: self.margin,
            rate: self.rate,
            path: PathOptions {
                start: parse_start(self.start.as_deref(), self.heading_unit)?,
                heading_unit,
                ..PathOptions::default()
            },
            delimiter: input_delimiter,
            columns: self.columns.columns()?,
            output_delimiter: output.delimiter(delimiter, input_delimiter),
            planner: omnidrive::retime::PlannerLimits {
                max_velocity: self.max_velocity,
                max_acceleration: self.max_acceleration,
                max_angular_velocity: self.max_angular_velocity.map(angular),
                max_angular_acceleration: self.max_angular_acceleration.map(angular),
            },
            zones: Vec::new(),
            start_speed: self.start_speed.unwrap_or(0.0),
            end_speed: self.end_speed.unwrap_or(0.0),
            emit_twist: self.emit.contains(&crate::cli::RetimeEmit::Twist),
        };
        // The library's rules, checked before any file is opened.
        options.check().map_err(Usage::from_library)?;
        Ok(RetimeConfig {
            robot: self.robot.clone(),
            input: self.format.source(input, false)?.with_log(&self.columns)?,
            ignore_path_constraints: self.ignore_path_constraints,
            given: crate::planned::Given {
                start_speed: self.start_speed.is_some(),
                end_speed: self.end_speed.is_some(),
            },
            output,
            quiet: self.quiet,
            options,
        })
    }
}

impl PlotArgs {
    /// Checks the arguments; the title defaults to the input's file name.
    pub fn config(&self) -> Result<PlotConfig> {
        let input = Stream::from_arg(self.input.as_ref());
        let title = self.title.clone().or_else(|| match &input {
            Stream::File(p) => Some(
                p.file_name()
                    .map_or(input.name(), |n| n.to_string_lossy().into_owned()),
            ),
            Stream::Std => None,
        });
        Ok(PlotConfig {
            robot: self.robot.clone(),
            delimiter: input.delimiter(self.columns.delimiter()?, b','),
            columns: self.columns.columns()?,
            input: self.format.source(input, false)?.with_log(&self.columns)?,
            output: Stream::from_arg(self.output.as_ref()),
            title,
        })
    }
}

impl GenArgs {
    /// Checks the arguments.
    pub fn config(&self) -> Result<GenConfig> {
        let waypoints = self.shape == ShapeName::Waypoints;
        if self.points.is_some() != waypoints {
            return Err(Usage::new(if waypoints {
                "gen waypoints needs --points \"X,Y,PHI;X,Y,PHI;…\""
            } else {
                "--points is for `gen waypoints`"
            }));
        }
        if self.angle.is_some() && self.shape != ShapeName::Line {
            return Err(Usage::new("--angle is the direction of `gen line`"));
        }
        if waypoints && self.heading == HeadingRule::Tangent {
            return Err(Usage::new(
                "--heading tangent does not apply to waypoints: each point gives its heading",
            ));
        }
        let shape = match self.shape {
            ShapeName::Line => Shape::Line {
                length: self.length,
                angle: self.angle.unwrap_or(0.0).to_radians(),
            },
            ShapeName::Circle => Shape::Circle {
                radius: self.radius,
            },
            ShapeName::Lemniscate => Shape::Lemniscate {
                radius: self.radius,
            },
            ShapeName::Spin => Shape::Spin { turns: self.turns },
            ShapeName::Waypoints => {
                let points = parse_points(self.points.as_deref().unwrap_or_default())?;
                Shape::Waypoints(Waypoints::new(&points).map_err(Usage::from_library)?)
            }
        };
        let spec = PathSpec {
            shape,
            heading: match self.heading {
                HeadingRule::Fixed => Heading::Fixed,
                HeadingRule::Tangent => Heading::Tangent,
            },
            duration: self.duration,
            rate: self.rate,
        };
        spec.samples().map_err(Usage::from_library)?;
        let output = Stream::from_arg(self.output.as_ref());
        Ok(GenConfig {
            spec,
            delimiter: output.delimiter(None, b','),
            output,
        })
    }
}

/// Parses `--points "X,Y,PHI;X,Y,PHI;…"` (a trailing `;` allowed).
fn parse_points(text: &str) -> Result<Vec<[f64; 3]>> {
    let mut points = Vec::new();
    for (k, point) in text.split(';').map(str::trim).enumerate() {
        if point.is_empty() && k > 0 {
            continue;
        }
        let nums: Vec<Option<f64>> = point.split(',').map(|v| v.trim().parse().ok()).collect();
        match nums[..] {
            [Some(x), Some(y), Some(phi)] => points.push([x, y, phi]),
            _ => {
                return Err(Usage::new(format!(
                    "--points: point {}: expected three numbers X,Y,PHI, got \"{point}\"",
                    k + 1
                )));
            }
        }
    }
    Ok(points)
}
