//! Command-line arguments as clap parses them: the only module that knows clap. `config`
//! checks them into plain per-command configs.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use omnidrive::tools::diff::Tolerance;

mod examples;
mod values;
use examples::*;
pub use values::*;

/// Turn a planned path of an omnidirectional robot into wheel speeds and torques.
///
/// omnidrive reads a robot description (YAML) and a trajectory (CSV: pose, world twist or body
/// twist), differentiates or integrates it along the path, and writes the angular velocity ω_i
/// (rad/s) and torque T_i (N·m) of every wheel, one row per sample.
#[derive(Debug, Parser)]
#[command(name = "omnidrive", version, propagate_version = true)]
pub struct Cli {
    /// Make every warning an error: exit status 2 and nothing written. For CI, where a
    /// warning on standard error goes unread: a heading in degrees read as radians, a gyro in
    /// the other unit, epoch timestamps, rows of a log dropped at its ends, a cut log, wheels
    /// that slip or an encoder wired backwards, a robot's doubtful geometry. --quiet does not
    /// hide them from --strict.
    #[arg(long, global = true)]
    pub strict: bool,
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
    ///
    /// Without a trajectory: the wheels as written and as placed, J0, the mass properties,
    /// each wheel's motor, the chassis's top speeds and the wheel speeds of unit motions (to
    /// compare their signs with the real robot). A top speed is how fast the robot goes
    /// straight ahead (+x), sideways to the left (+y), along the diagonal between them (m/s) or
    /// spinning in place (rad/s) when the first wheel reaches its speed limit: its max_speed,
    /// or its motor's free speed at the battery voltage, whichever is lower; unloaded, so a
    /// motor-limited robot tops out a little lower.
    ///
    /// With a trajectory: per wheel its peak speed and torque against max_speed and
    /// max_torque (ok judges those two alone, `-` without either), then per limit the peak
    /// ratio to the limit (above 1: exceeded), when it peaks, and the slowdown that limit alone
    /// needs. The lift ratio is 1 − N_i/(M·g/N), N_i the wheel's normal load and M·g/N its
    /// share of the weight: 0 where the wheel carries its share, negative where it carries
    /// more, 1 where it carries nothing and lifts off the floor (above 1 it would have to be
    /// pulled down: the limit is broken).
    #[command(after_long_help = CHECK_EXAMPLES)]
    Check(CheckArgs),
    /// Compare two CSV files cell by cell as numbers (golden-file tests), or two folders.
    ///
    /// Exit status 0 when the files agree within tolerance, 1 when they differ (the first
    /// differing cells and the worst error per column are printed), 2 for bad input. Two
    /// folders: files paired by relative path at any depth, `.csv` and `.tsv` files compared
    /// as tables and any other file byte for byte; a file on one side only differs; one line
    /// per file and a total. The time column `t` is compared even when --columns leaves it out
    /// (--no-time skips it).
    #[command(after_long_help = DIFF_EXAMPLES)]
    Diff(DiffArgs),
    /// Integrate wheel speeds or encoder positions (and a gyro) back into a path.
    ///
    /// The least-squares body twist of the wheels, integrated per interval along the exact
    /// arc (SE(2) exponential, as ros2_controllers and WPILib do), or by the trapezoid rule
    /// with --integrator trapezoid. Writes t,x,y,phi,dx,dy,dphi,slip; slip is the norm (rad/s)
    /// of the part of the wheel speeds that no rigid motion explains (always 0 for three
    /// wheels); --emit slip adds each wheel's part, and a warning names a wheel that slips
    /// far more than the others or whose flipped sign would explain the log.
    #[command(after_long_help = ODOMETRY_EXAMPLES)]
    Odometry(OdometryArgs),
    /// Plot a converted file as SVG: wheel speeds and torques against time, and the path
    /// (with --emit state files).
    #[command(after_long_help = PLOT_EXAMPLES)]
    Plot(PlotArgs),
    /// Generate a sample path (pose form) that starts and ends at rest.
    #[command(after_long_help = GEN_EXAMPLES)]
    Gen(GenArgs),
    /// Give a path the fastest timing that keeps every limit of the robot (and a planner's).
    ///
    /// Keeps the geometry (the poses; a twist file is integrated first; a Choreo trajectory's
    /// poses; a PathPlanner path's points) and ignores the input's timing; from rest to rest
    /// unless --start-speed/--end-speed (or a PathPlanner path) say otherwise. Writes
    /// t,x,y,phi (phi in radians, whatever --heading-unit the input had) at the input's poses
    /// with new times, or every 1/HZ s with --rate; a Choreo trajectory for `-o NAME.traj`.
    /// The result passes `omnidrive check` with the same robot. A summary (new and input
    /// duration, the uniform slowdown's duration, the limits that bind) goes to standard
    /// error. Exit status 2 when the robot gives no limits or no timing can keep them.
    ///
    /// A limit binds at a point of the path where some wheel is at 99 % or more of what
    /// retime aims at, (1 − M)·the limit, with the acceleration leaving or arriving at the
    /// point: the limit that holds the timing back there. The summary gives the share of the
    /// path's points (on the internal grid, not the rows written) where any limit binds, then
    /// each limit's own share; two can bind at one point, so the shares may add up to more.
    /// The planner's limits (--max-velocity, …, a PathPlanner path's constraints) bind within
    /// 1 % of their value.
    #[command(after_long_help = RETIME_EXAMPLES)]
    Retime(RetimeArgs),
    /// List a robot log's entries (a WPILib .wpilog) or topics (a ROS 2 bag: .mcap or a
    /// rosbag2 folder): name, type, count, first and last time. What to run first, to write
    /// the --map that reads it.
    #[command(after_long_help = INSPECT_EXAMPLES)]
    Inspect {
        /// The log: FILE.wpilog, FILE.mcap or a rosbag2 folder.
        #[arg(value_name = "LOG")]
        log: PathBuf,
    },
    /// Print a shell completion script.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
}

/// How a file's columns are named and its time counted, for every command that reads a
/// trajectory or wheel file.
#[derive(Debug, Args)]
pub struct ColumnArgs {
    /// The file's column for each of ours, NAME=COLUMN[,NAME=COLUMN…]: t, x, y, phi, vx, vy,
    /// omega, vx_body, vy_body, omega_<wheel>, pos_<wheel>, gyro. For a robot log, the entry
    /// or topic and field: x=/Odometry/Robot.translation.x, pos_fl=/Drive/FL/Position,
    /// pos_a=/joint_states.wheel_a_joint, gyro=/imu/data (`omnidrive inspect` lists them).
    #[arg(long, value_name = "NAME=COLUMN,…")]
    pub map: Vec<String>,

    /// Unit of the time column; outputs count seconds.
    #[arg(long, value_enum, default_value = "s", value_name = "UNIT")]
    pub time_unit: TimeUnit,

    /// Where a CSV file's times count from: as written, or from the first row's time.
    ///
    /// `first` subtracts the first time exactly, on the cell's decimal text before the unit
    /// divides it, so epoch stamps (ROS nanoseconds, 1.7e18) keep every digit of their steps.
    /// A robot log's rows already count from their own first time.
    #[arg(long, value_enum, default_value = "file", value_name = "ORIGIN")]
    pub time_origin: TimeOrigin,

    /// Field delimiter of input and output (a character, or `tab`); default `,`, or tab for
    /// files ending in `.tsv`.
    #[arg(long, value_name = "CHAR")]
    pub delimiter: Option<String>,

    /// A log's rows are the times of this mapped entry or topic (default: the first mapped);
    /// the others are interpolated at those times.
    #[arg(long, value_name = "SIGNAL")]
    pub clock: Option<String>,

    /// Hold a log's values from sample to sample instead of interpolating them.
    #[arg(long)]
    pub hold: bool,

    /// The whole trajectory from one topic of a bag (nav_msgs/Path, Odometry, PoseStamped,
    /// TwistStamped, Twist).
    #[arg(long, value_name = "TOPIC")]
    pub topic: Option<String>,

    /// Time a bag's messages by when they were logged, not by their header stamps.
    #[arg(long)]
    pub log_time: bool,
}

/// Which form a trajectory file comes in, for every command that reads one.
#[derive(Debug, Args)]
pub struct FormatArgs {
    /// The trajectory's format; default: by its extension (`.traj` Choreo, `.path`
    /// PathPlanner, anything else CSV), CSV on standard input.
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub format: Option<FormatName>,

    /// Read only split K (0 = the first) of a Choreo trajectory, a segment between two
    /// of its split points.
    #[arg(long, value_name = "K")]
    pub split: Option<usize>,
}

/// Arguments of `omnidrive convert`.
#[derive(Debug, Args)]
pub struct ConvertArgs {
    /// Robot description (YAML).
    #[arg(long, short = 'r', value_name = "ROBOT.yaml")]
    pub robot: PathBuf,

    /// Trajectory files (CSV, or Choreo `.traj`); `-` or none reads standard input. Several
    /// need --out-dir.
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

    /// Extra column groups, comma-separated, any order: state, electrical, loads.
    #[arg(long, value_enum, value_delimiter = ',', value_name = "GROUPS")]
    pub emit: Vec<Emit>,

    #[command(flatten)]
    pub path: PathArgs,

    #[command(flatten)]
    pub format: FormatArgs,

    /// Write P decimals instead of the shortest round-trip form.
    #[arg(long, value_name = "P")]
    pub precision: Option<usize>,
}

/// How a trajectory is read, shared by `convert` and `check`.
#[derive(Debug, Args)]
pub struct PathArgs {
    /// Samples in the derivative window (odd); 3 is the exact three-point quadratic.
    #[arg(long, default_value_t = omnidrive::Stencil::default().window(), value_name = "W")]
    pub window: usize,

    /// Degree of the least-squares polynomial over the window (2 ≤ P < W).
    #[arg(long, default_value_t = omnidrive::Stencil::default().order(), value_name = "P")]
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

    /// Differentiate a Choreo trajectory's poses instead of using its velocities and
    /// accelerations as given.
    #[arg(long)]
    pub differentiate: bool,

    /// Use two terms as usually printed, not corrected: a roller wheel's rotation sign, and
    /// rolling resistance always braking forwards.
    ///
    /// A roller (mecanum) wheel's rotation term takes the opposite sign, R_i·sin(α_i − δ_i)·φ̇,
    /// which turns the left wheels of a mecanum cart forwards when it spins counter-clockwise
    /// (`model: roller` only); and rolling resistance brakes every wheel as if it turned
    /// forwards (s_i = +1), whichever way it turns. For comparing with numbers computed from
    /// the printed equations; the README's Errata derive both corrections.
    #[arg(long)]
    pub as_printed: bool,

    /// Contact speed |r·ω| (m/s) below which a wheel is at rest: no rolling resistance.
    #[arg(long, default_value_t = Sci(omnidrive::drive::STANDSTILL), value_name = "V")]
    pub standstill: Sci,

    #[command(flatten)]
    pub columns: ColumnArgs,
}

/// Arguments of `omnidrive diff`.
#[derive(Debug, Args)]
pub struct DiffArgs {
    /// The expected file (the golden file) or folder; `-` reads standard input.
    pub expected: PathBuf,
    /// The file or folder to check; `-` reads standard input (one of the two at most).
    pub actual: PathBuf,
    /// Print nothing; only the exit status tells (0 equal, 1 different, 2 bad input).
    #[arg(long, short = 'q')]
    pub quiet: bool,
    /// Relative tolerance.
    #[arg(long, default_value_t = Sci(Tolerance::DEFAULT.rtol), value_name = "R")]
    pub rtol: Sci,
    /// Absolute tolerance.
    #[arg(long, default_value_t = Sci(Tolerance::DEFAULT.atol), value_name = "A")]
    pub atol: Sci,
    /// Compare only these columns (comma-separated names), and `t`.
    #[arg(long, value_delimiter = ',', value_name = "C1,C2,…")]
    pub columns: Option<Vec<String>>,
    /// A column's own tolerances (repeatable); ATOL defaults to --atol.
    #[arg(long = "tol", value_name = "COLUMN=RTOL[:ATOL]")]
    pub tol: Vec<String>,
    /// Do not compare the time column `t`.
    #[arg(long)]
    pub no_time: bool,
    /// Write each actual file that differs over its expected file, and copy in the ones the
    /// expected folder lacks; each written file is named on standard error.
    ///
    /// Each file is written to a temporary file beside it, then renamed into place. Files of
    /// the expected folder that the actual one lacks are left alone (and still differ); the
    /// exit status is 0 once every other difference is written.
    #[arg(long)]
    pub bless: bool,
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

    /// A trajectory (CSV, or Choreo `.traj`) to check against the robot's limits (`-`:
    /// standard input).
    #[arg(value_name = "TRAJ.csv")]
    pub trajectory: Option<PathBuf>,

    /// Print the limit check as one JSON object.
    #[arg(long, requires = "trajectory")]
    pub json: bool,

    #[command(flatten)]
    pub path: PathArgs,

    #[command(flatten)]
    pub format: FormatArgs,
}

/// Arguments of `omnidrive odometry`.
#[derive(Debug, Args)]
pub struct OdometryArgs {
    /// Robot description (YAML).
    #[arg(long, short = 'r', value_name = "ROBOT.yaml")]
    pub robot: PathBuf,

    /// Wheel log: t and omega_<name> or pos_<name> for every wheel, optionally gyro; `-` or
    /// none reads standard input.
    #[arg(value_name = "WHEELS.csv")]
    pub input: Option<PathBuf>,

    /// Output CSV; `-` or none writes standard output.
    #[arg(long, short = 'o', value_name = "OUT.csv")]
    pub output: Option<PathBuf>,

    /// Start pose X,Y,PHI (PHI in radians, or degrees with --heading-unit deg).
    #[arg(long, value_name = "X,Y,PHI", allow_hyphen_values = true)]
    pub start: Option<String>,

    /// Unit of PHI in --start and of the gyro column.
    #[arg(long, value_enum, default_value = "rad", value_name = "UNIT")]
    pub heading_unit: HeadingUnit,

    /// How each interval is integrated.
    #[arg(long, value_enum, default_value = "exact", value_name = "RULE")]
    pub integrator: Integrator,

    /// Extra column groups: slip (slip_<wheel> after slip: each wheel's residual, rad/s).
    #[arg(long, value_enum, value_delimiter = ',', value_name = "GROUPS")]
    pub emit: Vec<OdometryEmit>,

    #[command(flatten)]
    pub columns: ColumnArgs,

    #[command(flatten)]
    pub format: FormatArgs,
}

/// Arguments of `omnidrive plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// Output of `omnidrive convert`, or a Choreo `.traj` (converted for --robot first); `-`
    /// or none reads standard input.
    #[arg(value_name = "OUT.csv")]
    pub input: Option<PathBuf>,
    /// The SVG file to write; `-` or none writes standard output.
    #[arg(long, short = 'o', value_name = "PLOT.svg")]
    pub output: Option<PathBuf>,
    /// Title above the panels (default: the input's file name; for standard input, "standard
    /// input" and the robot's name and file).
    #[arg(long)]
    pub title: Option<String>,
    /// The robot the file was converted for: its limits are drawn. A Choreo trajectory is
    /// converted for it first.
    #[arg(long, short = 'r', value_name = "ROBOT.yaml")]
    pub robot: Option<PathBuf>,

    #[command(flatten)]
    pub columns: ColumnArgs,

    #[command(flatten)]
    pub format: FormatArgs,
}

/// Arguments of `omnidrive retime`.
#[derive(Debug, Args)]
pub struct RetimeArgs {
    /// Robot description (YAML) with its limits.
    #[arg(long, short = 'r', value_name = "ROBOT.yaml")]
    pub robot: PathBuf,

    /// The path: any trajectory form, a Choreo `.traj` or a PathPlanner `.path`; `-` or none
    /// reads standard input.
    #[arg(value_name = "PATH.csv")]
    pub input: Option<PathBuf>,

    /// Output CSV (t,x,y,phi, and the twist with --emit twist), or a Choreo trajectory for a
    /// name ending in `.traj`; `-` or none writes standard output.
    #[arg(long, short = 'o', value_name = "OUT.csv")]
    pub output: Option<PathBuf>,

    /// Resample every 1/HZ s (and at the end) instead of timing the input's poses.
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,

    /// Aim at (1 − M) of every wheel limit (the --max-* limits are kept exactly).
    #[arg(
        long,
        default_value_t = omnidrive::retime::RetimeOptions::default().margin,
        value_name = "M"
    )]
    pub margin: f64,

    /// No summary on standard error.
    #[arg(long, short = 'q')]
    pub quiet: bool,

    /// Unit of the heading column (pose) or of omega (twist forms).
    #[arg(long, value_enum, default_value = "rad", value_name = "UNIT")]
    pub heading_unit: HeadingUnit,

    /// Start pose X,Y,PHI for integrating twist input (PHI in the heading unit).
    #[arg(long, value_name = "X,Y,PHI", allow_hyphen_values = true)]
    pub start: Option<String>,

    /// Largest speed of the path's reference point (x, y), m/s; kept exactly (no margin).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub max_velocity: Option<f64>,

    /// Largest tangential acceleration of the reference point (the rate of change of its
    /// speed, as PathPlanner's maxAcceleration), m/s²; kept exactly.
    #[arg(long, value_name = "M/S²", allow_hyphen_values = true)]
    pub max_acceleration: Option<f64>,

    /// Largest turning rate of the heading, in the heading unit per second; kept exactly.
    #[arg(long, value_name = "UNIT/S", allow_hyphen_values = true)]
    pub max_angular_velocity: Option<f64>,

    /// Largest angular acceleration of the heading, in the heading unit per s²; kept exactly.
    #[arg(long, value_name = "UNIT/S²", allow_hyphen_values = true)]
    pub max_angular_acceleration: Option<f64>,

    /// Speed of the reference point at the path's first pose, m/s along the path; default 0
    /// (a PathPlanner path's own idealStartingState.velocity, a Choreo trajectory's own).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub start_speed: Option<f64>,

    /// Speed of the reference point at the path's last pose, m/s along the path; default 0
    /// (a PathPlanner path's own goalEndState.velocity, a Choreo trajectory's own).
    #[arg(long, value_name = "M/S", allow_hyphen_values = true)]
    pub end_speed: Option<f64>,

    /// Extra column groups: twist (vx, vy, omega, ax, ay, alpha after t, x, y, phi).
    #[arg(long, value_enum, value_delimiter = ',', value_name = "GROUPS")]
    pub emit: Vec<RetimeEmit>,

    #[command(flatten)]
    pub columns: ColumnArgs,

    #[command(flatten)]
    pub format: FormatArgs,

    /// Time a PathPlanner path by the robot's limits alone, not by the path's own
    /// constraints (globalConstraints, constraintZones, the start and goal speeds).
    #[arg(long)]
    pub ignore_path_constraints: bool,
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
    /// Length of a line, m (negative: along −x).
    #[arg(
        long,
        default_value_t = 2.0,
        value_name = "M",
        allow_hyphen_values = true
    )]
    pub length: f64,
    /// Radius of a circle or half-width of a lemniscate, m (negative: mirrored).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "M",
        allow_hyphen_values = true
    )]
    pub radius: f64,
    /// Turns of a spin (negative: clockwise).
    #[arg(
        long,
        default_value_t = 1.0,
        value_name = "N",
        allow_hyphen_values = true
    )]
    pub turns: f64,
    /// Direction of a line, degrees counter-clockwise from +x.
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub angle: Option<f64>,
    /// The waypoints' poses, PHI in radians: "X,Y,PHI;X,Y,PHI;…" (at least two).
    ///
    /// The path passes through each point with its heading: x, y and the heading are natural
    /// cubic splines over the chord length between the poses (C2), timed from rest to rest by
    /// the quintic of every shape; the heading turns the short way between consecutive points.
    #[arg(long, value_name = "X,Y,PHI;…", allow_hyphen_values = true)]
    pub points: Option<String>,
    /// Heading: fixed at 0, or along the tangent.
    #[arg(long, value_enum, default_value = "fixed")]
    pub heading: HeadingRule,
    /// Output CSV; `-` or none writes standard output.
    #[arg(long, short = 'o', value_name = "OUT.csv")]
    pub output: Option<PathBuf>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn cli_is_well_formed() {
        Cli::command().debug_assert();
    }
}
