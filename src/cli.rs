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
    /// Validate a robot file; show its wheels, J0's rank and condition, and sign checks.
    #[command(after_long_help = CHECK_EXAMPLES)]
    Check(CheckArgs),
}

const CONVERT_EXAMPLES: &str = "\
Examples:
  omnidrive convert --robot robots/kiwi.yaml trajectories/s_curve.csv -o wheels.csv
  planner | omnidrive convert --robot robots/mecanum.yaml --emit state | head
  omnidrive convert --robot robots/mecanum.yaml trajectories/strafe_twist.csv --start 1,2,90 --heading-unit deg";

const CHECK_EXAMPLES: &str = "\
Examples:
  omnidrive check --robot robots/mecanum.yaml";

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

    /// Trajectory CSV; `-` or none reads standard input.
    #[arg(value_name = "TRAJ.csv")]
    pub input: Option<PathBuf>,

    /// Output CSV; `-` or none writes standard output. A file is replaced only on success.
    #[arg(long, short = 'o', value_name = "OUT.csv")]
    pub output: Option<PathBuf>,

    /// Also write the state used (pose and its derivatives) after t.
    #[arg(long, value_enum, value_name = "WHAT")]
    pub emit: Option<Emit>,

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

    /// Write P decimals instead of the shortest round-trip form.
    #[arg(long, value_name = "P")]
    pub precision: Option<usize>,
}

/// Arguments of `omnidrive check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Robot description (YAML).
    #[arg(long, short = 'r', value_name = "ROBOT.yaml")]
    pub robot: PathBuf,
}

/// Where data comes from or goes to.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Stream {
    Std,
    File(PathBuf),
}

impl Stream {
    fn from_arg(arg: &Option<PathBuf>) -> Stream {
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

/// A checked `convert` invocation.
#[derive(Debug)]
pub struct ConvertConfig {
    pub robot: PathBuf,
    pub input: Stream,
    pub output: Stream,
    pub options: Options,
}

impl ConvertArgs {
    /// Checks the arguments and builds the library's options.
    pub fn config(&self) -> Result<ConvertConfig> {
        let stencil = Stencil::new(self.window, self.order)?;
        let heading_scale = match self.heading_unit {
            HeadingUnit::Rad => 1.0,
            HeadingUnit::Deg => 1f64.to_radians(),
        };
        let start = match &self.start {
            None => [0.0; 3],
            Some(text) => {
                let parts: Vec<&str> = text.split(',').map(str::trim).collect();
                let nums: Vec<f64> = parts.iter().filter_map(|p| p.parse().ok()).collect();
                if parts.len() != 3 || nums.len() != 3 || nums.iter().any(|v: &f64| !v.is_finite())
                {
                    bail!("--start: expected three finite numbers X,Y,PHI, got \"{text}\"");
                }
                let phi = match self.heading_unit {
                    HeadingUnit::Rad => nums[2],
                    HeadingUnit::Deg => nums[2].to_radians(),
                };
                [nums[0], nums[1], phi]
            }
        };
        if let Some(p) = self.precision.filter(|&p| p > 17) {
            bail!("--precision: at most 17 decimals, got {p}");
        }
        Ok(ConvertConfig {
            robot: self.robot.clone(),
            input: Stream::from_arg(&self.input),
            output: Stream::from_arg(&self.output),
            options: Options {
                path: PathOptions {
                    stencil,
                    start,
                    heading_scale,
                    unwrap: !self.no_unwrap,
                },
                convention: if self.as_printed {
                    Convention::AsPrinted
                } else {
                    Convention::Corrected
                },
                emit_state: self.emit == Some(Emit::State),
                precision: self.precision,
            },
        })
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
        assert_eq!(c.input, Stream::Std);
    }
}
