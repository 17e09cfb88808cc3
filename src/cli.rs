//! Command-line arguments, in two stages: clap parses [`Cli`], then [`ConvertArgs::config`]
//! checks it into a plain [`ConvertConfig`] that nothing below `main` needs clap to read.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};

use omnidrive::{Convention, Options, PathOptions, Stencil};

/// Turn a planned path of an omnidirectional robot into wheel speeds and torques.
///
/// omnidrive reads a robot description (YAML) and a trajectory (CSV: pose, world twist or body
/// twist), differentiates or integrates it along the path, and writes the angular velocity ω_i
/// (rad/s) and torque T_i (N·m) of every wheel, one row per sample.
#[derive(Debug, Parser)]
#[command(name = "omnidrive", version, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Convert a trajectory CSV into per-wheel speeds and torques.
    #[command(after_long_help = CONVERT_EXAMPLES)]
    Convert(ConvertArgs),
    /// Validate a robot file; show its wheels, J0's rank and condition, and sign checks;
    /// with a trajectory, check the motor limits and compute the slowdown that meets them.
    #[command(after_long_help = CHECK_EXAMPLES)]
    Check(CheckArgs),
    /// Compare two CSV files cell by cell as numbers (golden-file tests).
    ///
    /// Exit status 0 when the files agree within tolerance, 1 when they differ (the first
    /// differing cells and the worst error per column are printed), 2 for bad input.
    #[command(after_long_help = DIFF_EXAMPLES)]
    Diff(DiffArgs),
    /// Integrate wheel speeds back into a path (least-squares body twist, trapezoid rule).
    ///
    /// Writes t,x,y,phi,dx,dy,dphi,slip; slip is the norm (rad/s) of the part of the wheel
    /// speeds that no rigid motion explains (always 0 for three wheels).
    #[command(after_long_help = ODOMETRY_EXAMPLES)]
    Odometry(OdometryArgs),
    /// Plot a converted file as SVG: wheel speeds and torques against time, and the path
    /// (with --emit state files).
    #[command(after_long_help = PLOT_EXAMPLES)]
    Plot(PlotArgs),
    /// Generate a sample path (pose form) that starts and ends at rest.
    #[command(after_long_help = GEN_EXAMPLES)]
    Gen(GenArgs),
    /// Print a shell completion script.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
}

const CONVERT_EXAMPLES: &str = "\
Examples:
  omnidrive convert --robot robots/kiwi.yaml trajectories/s_curve.csv -o wheels.csv
  planner | omnidrive convert --robot robots/mecanum.yaml --emit state | head
  omnidrive convert --robot robots/mecanum.yaml trajectories/strafe_twist.csv --start 1,2,90 --heading-unit deg
  omnidrive convert --robot robots/kiwi.yaml paths/*.csv --out-dir wheels/ -j 2";

const CHECK_EXAMPLES: &str = "\
Exit status with a trajectory: 0 when every limit holds, 3 when one is exceeded.

Examples:
  omnidrive check --robot robots/mecanum.yaml
  omnidrive check --robot robots/mecanum.yaml trajectories/s_curve.csv --json";

const ODOMETRY_EXAMPLES: &str = "\
Examples:
  omnidrive convert --robot robots/omni4.yaml trajectories/s_curve.csv | omnidrive odometry --robot robots/omni4.yaml";

const PLOT_EXAMPLES: &str = "\
Examples:
  omnidrive convert --robot robots/mecanum.yaml trajectories/s_curve.csv --emit state -o wheels.csv
  omnidrive plot wheels.csv -o wheels.svg";

const GEN_EXAMPLES: &str = "\
Examples:
  omnidrive gen lemniscate --radius 1.5 --duration 20 --rate 100 --heading tangent -o eight.csv
  omnidrive gen spin --turns 2 --duration 6 | omnidrive convert --robot robots/mecanum.yaml";

const DIFF_EXAMPLES: &str = "\
Examples:
  omnidrive diff tests/golden/wheels.csv wheels.csv
  omnidrive diff expected.csv actual.csv --rtol 1e-6 --columns omega_fl,omega_fr";

/// Unit of the heading (pose form) or of omega (twist forms) in the trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum HeadingUnit {
    Rad,
    Deg,
}

/// Extra columns to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Emit {
    /// x, y, phi, dx, dy, dphi, ddx, ddy, ddphi after t.
    State,
}

/// Arguments of `omnidrive convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Robot description (YAML).
    #[arg(long, short = 'r', value_name = "ROBOT.yaml")]
    pub robot: PathBuf,

    /// Trajectory CSV files; `-` or none reads standard input. Several need --out-dir.
    #[arg(value_name = "TRAJ.csv")]
    pub inputs: Vec<PathBuf>,

    /// Output CSV; `-` or none writes standard output. A file is replaced only on success.
    #[arg(long, short = 'o', value_name = "OUT.csv", conflicts_with = "out_dir")]
    pub output: Option<PathBuf>,

    /// Write each input's result to DIR under the input's file name (DIR is created).
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,

    /// Files converted at once (default: the number of cores).
    #[arg(long, short = 'j', value_name = "N")]
    pub jobs: Option<usize>,

    /// No progress bar.
    #[arg(long, short = 'q')]
    pub quiet: bool,

    /// Field delimiter of input and output (a character, or `tab`); default `,`, or tab for
    /// files ending in `.tsv`.
    #[arg(long, value_name = "CHAR")]
    pub delimiter: Option<String>,

    /// Also write the state used (pose and its derivatives) after t.
    #[arg(long, value_enum, value_name = "WHAT")]
    pub emit: Option<Emit>,

    #[command(flatten)]
    pub path: PathArgs,

    /// Write P decimals instead of the shortest round-trip form.
    #[arg(long, value_name = "P")]
    pub precision: Option<usize>,
}

/// How a trajectory is read, shared by `convert` and `check`.
#[derive(Debug, Args)]
pub struct PathArgs {
    /// Samples in the derivative window (odd); 3 is the exact three-point quadratic.
    #[arg(long, default_value_t = 3, value_name = "W")]
    pub window: usize,

    /// Degree of the least-squares polynomial over the window (2 ≤ P < W).
    #[arg(long, default_value_t = 2, value_name = "P")]
    pub order: usize,

    /// Start pose X,Y,PHI for integrating twist input (PHI in the heading unit).
    #[arg(long, value_name = "X,Y,PHI", allow_hyphen_values = true)]
    pub start: Option<String>,

    /// Unit of the heading column (pose) or of omega (twist forms).
    #[arg(long, value_enum, default_value = "rad", value_name = "UNIT")]
    pub heading_unit: HeadingUnit,

    /// Do not unwrap heading jumps larger than π.
    #[arg(long)]
    pub no_unwrap: bool,

    /// Use equations 4.7 and 2.16 exactly as printed in the document (see the README's errata).
    #[arg(long)]
    pub as_printed: bool,
}

impl PathArgs {
    /// The conversion options these arguments describe.
    pub fn options(&self) -> Result<Options> {
        let stencil = Stencil::new(self.window, self.order)?;
        let heading_scale = match self.heading_unit {
            HeadingUnit::Rad => 1.0,
            HeadingUnit::Deg => 1f64.to_radians(),
        };
        Ok(Options {
            path: PathOptions {
                stencil,
                start: parse_start(self.start.as_deref(), self.heading_unit)?,
                heading_scale,
                unwrap: !self.no_unwrap,
            },
            convention: if self.as_printed {
                Convention::AsPrinted
            } else {
                Convention::Corrected
            },
            ..Options::default()
        })
    }
}

/// Parses `--start X,Y,PHI`, PHI in `unit`, into metres and radians.
pub fn parse_start(text: Option<&str>, unit: HeadingUnit) -> Result<[f64; 3]> {
    let Some(text) = text else {
        return Ok([0.0; 3]);
    };
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let nums: Vec<f64> = parts.iter().filter_map(|p| p.parse().ok()).collect();
    if parts.len() != 3 || nums.len() != 3 || nums.iter().any(|v| !v.is_finite()) {
        bail!("--start: expected three finite numbers X,Y,PHI, got \"{text}\"");
    }
    let phi = match unit {
        HeadingUnit::Rad => nums[2],
        HeadingUnit::Deg => nums[2].to_radians(),
    };
    Ok([nums[0], nums[1], phi])
}

/// Arguments of `omnidrive diff`.
#[derive(Debug, Args)]
pub struct DiffArgs {
    /// The expected file (the golden file).
    pub expected: PathBuf,
    /// The file to check.
    pub actual: PathBuf,
    /// Relative tolerance.
    #[arg(long, default_value_t = 1e-9, value_name = "R")]
    pub rtol: f64,
    /// Absolute tolerance.
    #[arg(long, default_value_t = 1e-12, value_name = "A")]
    pub atol: f64,
    /// Compare only these columns (comma-separated names).
    #[arg(long, value_delimiter = ',', value_name = "C1,C2,…")]
    pub columns: Option<Vec<String>>,
    /// Field delimiter (a character, or `tab`); default `,`, or tab for `.tsv` files.
    #[arg(long, value_name = "CHAR")]
    pub delimiter: Option<String>,
}

/// Arguments of `omnidrive check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Robot description (YAML).
    #[arg(long, short = 'r', value_name = "ROBOT.yaml")]
    pub robot: PathBuf,

    /// A trajectory to check against the wheels' max_speed and max_torque (`-`: standard input).
    #[arg(value_name = "TRAJ.csv")]
    pub trajectory: Option<PathBuf>,

    /// Print the limit check as one JSON object.
    #[arg(long, requires = "trajectory")]
    pub json: bool,

    #[command(flatten)]
    pub path: PathArgs,
}

/// Arguments of `omnidrive odometry`.
#[derive(Debug, Args)]
pub struct OdometryArgs {
    /// Robot description (YAML).
    #[arg(long, short = 'r', value_name = "ROBOT.yaml")]
    pub robot: PathBuf,

    /// Wheel speeds: t and omega_<name> for every wheel; `-` or none reads standard input.
    #[arg(value_name = "WHEELS.csv")]
    pub input: Option<PathBuf>,

    /// Output CSV; `-` or none writes standard output.
    #[arg(long, short = 'o', value_name = "OUT.csv")]
    pub output: Option<PathBuf>,

    /// Start pose X,Y,PHI (PHI in radians, or degrees with --heading-unit deg).
    #[arg(long, value_name = "X,Y,PHI", allow_hyphen_values = true)]
    pub start: Option<String>,

    /// Unit of PHI in --start.
    #[arg(long, value_enum, default_value = "rad", value_name = "UNIT")]
    pub heading_unit: HeadingUnit,
}

/// Arguments of `omnidrive plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Output of `omnidrive convert`; `-` or none reads standard input.
    #[arg(value_name = "OUT.csv")]
    pub input: Option<PathBuf>,
    /// The SVG file to write; `-` or none writes standard output.
    #[arg(long, short = 'o', value_name = "PLOT.svg")]
    pub output: Option<PathBuf>,
    /// Title above the panels (default: the input's file name).
    #[arg(long)]
    pub title: Option<String>,
}

/// Shapes of `omnidrive gen`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ShapeName {
    Line,
    Circle,
    Lemniscate,
    Spin,
}

/// Heading rules of `omnidrive gen`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum HeadingRule {
    /// φ = 0 throughout.
    Fixed,
    /// Along the path's tangent.
    Tangent,
}

/// Arguments of `omnidrive gen`.
#[derive(Debug, Args)]
pub struct GenArgs {
    /// The shape.
    #[arg(value_enum)]
    pub shape: ShapeName,
    /// Duration, s.
    #[arg(long, default_value_t = 10.0, value_name = "S")]
    pub duration: f64,
    /// Samples per second (duration·rate + 1 samples, both ends included).
    #[arg(long, default_value_t = 50.0, value_name = "HZ")]
    pub rate: f64,
    /// Length of a line, m.
    #[arg(long, default_value_t = 2.0, value_name = "M")]
    pub length: f64,
    /// Radius of a circle or half-width of a lemniscate, m.
    #[arg(long, default_value_t = 1.0, value_name = "M")]
    pub radius: f64,
    /// Turns of a spin (negative: clockwise).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "N",
        allow_hyphen_values = true
    )]
    pub turns: f64,
    /// Heading: fixed at 0, or along the tangent.
    #[arg(long, value_enum, default_value = "fixed")]
    pub heading: HeadingRule,
    /// Output CSV; `-` or none writes standard output.
    #[arg(long, short = 'o', value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
}

/// Where data comes from or goes to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Stream {
    Std,
    File(PathBuf),
}

impl Stream {
    pub fn from_arg(arg: &Option<PathBuf>) -> Stream {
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
}

/// One file to convert and where its result goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Job {
    pub input: Stream,
    pub output: Stream,
}

/// A checked `convert` invocation.
#[derive(Debug)]
pub struct ConvertConfig {
    pub robot: PathBuf,
    pub jobs: Vec<Job>,
    /// Conversions at once, ≥ 1.
    pub threads: usize,
    /// The folder of a batch, created if needed.
    pub out_dir: Option<PathBuf>,
    pub quiet: bool,
    /// An explicit `--delimiter`.
    pub delimiter: Option<u8>,
    pub options: Options,
}

/// Parses a `--delimiter` value.
pub fn parse_delimiter(text: &str) -> Result<u8> {
    let d = match text {
        "tab" | "\\t" | "\t" => b'\t',
        t if t.len() == 1 && t.is_ascii() => t.as_bytes()[0],
        _ => bail!("--delimiter: expected one ASCII character or `tab`, got \"{text}\""),
    };
    if d.is_ascii_alphanumeric() || b".+-\"\n\r".contains(&d) {
        bail!(
            "--delimiter: '{}' can appear inside numbers or quotes",
            d as char
        );
    }
    Ok(d)
}

/// The delimiter for a stream: the explicit one; else, for a file, tab for `.tsv` and `,`
/// otherwise; for standard input or output, `std_default`.
pub fn delimiter_for(stream: &Stream, explicit: Option<u8>, std_default: u8) -> u8 {
    explicit.unwrap_or(match stream {
        Stream::File(p) if p.extension().is_some_and(|e| e.eq_ignore_ascii_case("tsv")) => b'\t',
        Stream::File(_) => b',',
        Stream::Std => std_default,
    })
}

impl ConvertArgs {
    /// Checks the arguments and builds the library's options.
    pub fn config(&self) -> Result<ConvertConfig> {
        if let Some(p) = self.precision.filter(|&p| p > 17) {
            bail!("--precision: at most 17 decimals, got {p}");
        }
        let jobs = self.plan()?;
        let threads = match self.jobs {
            Some(0) => bail!("--jobs must be at least 1"),
            Some(j) => j,
            None => std::thread::available_parallelism().map_or(1, |n| n.get()),
        };
        Ok(ConvertConfig {
            robot: self.robot.clone(),
            jobs,
            threads,
            out_dir: self.out_dir.clone(),
            quiet: self.quiet,
            delimiter: self.delimiter.as_deref().map(parse_delimiter).transpose()?,
            options: Options {
                emit_state: self.emit == Some(Emit::State),
                precision: self.precision,
                ..self.path.options()?
            },
        })
    }

    /// Inputs and outputs: one stream to one stream, or many files into `--out-dir`.
    fn plan(&self) -> Result<Vec<Job>> {
        let inputs: Vec<Stream> = if self.inputs.is_empty() {
            vec![Stream::Std]
        } else {
            self.inputs
                .iter()
                .map(|p| Stream::from_arg(&Some(p.clone())))
                .collect()
        };
        let Some(dir) = &self.out_dir else {
            if inputs.len() > 1 {
                bail!(
                    "{} inputs need --out-dir DIR (-o takes a single input)",
                    inputs.len()
                );
            }
            let output = Stream::from_arg(&self.output);
            return Ok(vec![Job {
                input: inputs[0].clone(),
                output,
            }]);
        };
        let mut seen = std::collections::HashMap::new();
        let mut jobs = Vec::new();
        for input in inputs {
            let Stream::File(path) = &input else {
                bail!("--out-dir needs named input files, not standard input");
            };
            let Some(name) = path.file_name() else {
                bail!("{}: not a file name", path.display());
            };
            if let Some(first) = seen.insert(name.to_owned(), path.clone()) {
                bail!(
                    "{} and {} would both be written to {}",
                    first.display(),
                    path.display(),
                    dir.join(name).display()
                );
            }
            jobs.push(Job {
                output: Stream::File(dir.join(name)),
                input,
            });
        }
        Ok(jobs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_is_well_formed() {
        Cli::command().debug_assert();
    }

    #[test]
    fn start_accepts_negative_numbers_in_the_heading_unit() {
        let cli = Cli::try_parse_from([
            "omnidrive",
            "convert",
            "--robot",
            "r.yaml",
            "--start",
            "-1,2,90",
            "--heading-unit",
            "deg",
        ])
        .unwrap();
        let Command::Convert(args) = cli.command else {
            panic!("not convert")
        };
        let c = args.config().unwrap();
        assert_eq!(c.options.path.start, [-1.0, 2.0, 90f64.to_radians()]);
        assert_eq!(
            c.jobs,
            [Job {
                input: Stream::Std,
                output: Stream::Std
            }]
        );
    }
}

#[cfg(test)]
mod plan_tests {
    use super::*;

    fn convert(args: &[&str]) -> Result<ConvertConfig> {
        let mut full = vec!["omnidrive", "convert", "--robot", "r.yaml"];
        full.extend_from_slice(args);
        match Cli::try_parse_from(full)?.command {
            Command::Convert(a) => a.config(),
            _ => unreachable!(),
        }
    }

    #[test]
    fn batch_maps_inputs_into_the_folder_and_refuses_clashes() {
        let c = convert(&["a/x.csv", "b/y.tsv", "--out-dir", "out"]).unwrap();
        assert_eq!(c.jobs[1].output, Stream::File("out/y.tsv".into()));
        let e = convert(&["a/x.csv", "b/x.csv", "--out-dir", "out"]).unwrap_err();
        assert!(
            e.to_string().contains("would both be written to out/x.csv"),
            "{e}"
        );
        assert!(convert(&["a.csv", "b.csv"]).is_err());
        assert!(convert(&["a.csv", "b.csv", "-o", "c.csv"]).is_err());
    }

    #[test]
    fn delimiters() {
        assert_eq!(parse_delimiter("tab").unwrap(), b'\t');
        assert_eq!(parse_delimiter(";").unwrap(), b';');
        assert!(parse_delimiter("1").is_err());
        assert!(parse_delimiter("ab").is_err());
        let tsv = Stream::File("x.TSV".into());
        assert_eq!(delimiter_for(&tsv, None, b','), b'\t');
        assert_eq!(delimiter_for(&tsv, Some(b';'), b','), b';');
        assert_eq!(delimiter_for(&Stream::Std, None, b'\t'), b'\t');
        assert_eq!(
            delimiter_for(&Stream::File("x.csv".into()), None, b'\t'),
            b','
        );
    }
}
