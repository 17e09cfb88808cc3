//! The closed sets of values some options take.

use clap::ValueEnum;

/// Unit of the heading (pose form) or of omega (twist forms) in the trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum HeadingUnit {
    Rad,
    Deg,
}

/// Unit of a file's time column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TimeUnit {
    S,
    Ms,
    Us,
    Ns,
}

/// Where a file's times count from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TimeOrigin {
    /// As the file writes them.
    File,
    /// From the first row's time (which becomes 0).
    First,
}

/// How odometry integrates each interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Integrator {
    /// The SE(2) exponential of the interval's body displacement (exact for a constant twist).
    Exact,
    /// Heading, then world velocity, by the trapezoid rule (as convert integrates twist files).
    Trapezoid,
}

/// Extra column groups to write.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Emit {
    /// x, y, phi, dx, dy, dphi, ddx, ddy, ddphi after t.
    State,
    /// current_<name> (A) then voltage_<name> (V) after the torques; needs a motor per wheel.
    Electrical,
    /// load_<name> (normal force, N) then traction_<name> (N); needs mass.
    Loads,
    /// rim_speed_, rim_accel_, rim_force_, motor_rpm_, torque_current_, duty_ per wheel, last
    /// (SPEC 13; the force with mass, the last three with a motor on every wheel).
    Feedforward,
}

/// Extra column groups of `omnidrive retime`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RetimeEmit {
    /// vx, vy, omega, ax, ay, alpha (world frame, SI, rad) after t, x, y, phi: the model's own.
    Twist,
}

/// Extra column groups of `omnidrive odometry`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OdometryEmit {
    /// slip_<name> after slip: the wheel's residual ω_i − (J₀·u)_i, rad/s.
    Slip,
}

/// Shapes of `omnidrive gen`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ShapeName {
    Line,
    Circle,
    Lemniscate,
    Spin,
    /// Through --points.
    Waypoints,
}

/// Heading rules of `omnidrive gen`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum HeadingRule {
    /// φ = 0 throughout.
    Fixed,
    /// Along the path's tangent.
    Tangent,
}

/// A number given on the command line, shown in exponent form (`1e-9`, as a default in the
/// help) where that is shorter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sci(pub f64);

impl std::str::FromStr for Sci {
    type Err = std::num::ParseFloatError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        text.parse().map(Sci)
    }
}

impl std::fmt::Display for Sci {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (plain, exponent) = (self.0.to_string(), format!("{:e}", self.0));
        f.write_str(if exponent.len() < plain.len() {
            &exponent
        } else {
            &plain
        })
    }
}

/// The form a trajectory file comes in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatName {
    /// CSV with a header row (pose, world twist or body twist).
    Csv,
    /// A Choreo trajectory (`.traj`, schema version 3, swerve samples).
    Choreo,
    /// A PathPlanner path (`.path`, version 2025.0): geometry and constraints, no timing.
    Pathplanner,
    /// A WPILib data log (`.wpilog`); entries named with --map.
    Wpilog,
    /// A ROS 2 bag (`.mcap` or a rosbag2 folder); topics named with --topic or --map.
    Bag,
}
