//! The examples and notes under each command's `--help`.

pub const CONVERT_EXAMPLES: &str = "\
Trajectory forms (recognised from the header; column order free; extra columns ignored):
  pose         t, x, y, phi     the heading may be named phi, psi, theta, yaw or heading
  world twist  t, vx, vy, omega
  body twist   t, vx_body, vy_body, omega   (velocity in the body frame)
Units: t in s, x and y in m, velocities in m/s, headings in rad and omega in rad/s
(--heading-unit deg for degrees). Twist files are integrated from --start (default 0,0,0).

Output: t, [state], omega_<wheel> (rad/s), torque_<wheel> (N·m, with mass),
[current_<wheel> (A), voltage_<wheel> (V)], [load_<wheel> (N), traction_<wheel> (N)].

Exit status: 0 ok (also when a downstream pipe closes early), 1 a failure of the system
(I/O, a full disk), 2 bad input or usage.

Examples:
  omnidrive convert --robot robots/kiwi.yaml trajectories/s_curve.csv -o wheels.csv
  planner | omnidrive convert --robot robots/mecanum.yaml --emit state | head
  omnidrive convert --robot robots/mecanum.yaml trajectories/strafe_twist.csv --start 1,2,90 --heading-unit deg
  omnidrive convert --robot robots/kiwi.yaml paths/*.csv --out-dir wheels/ -j 2";

pub const CHECK_EXAMPLES: &str = "\
Exit status with a trajectory: 0 when every limit holds, 3 when one is exceeded.

Examples:
  omnidrive check --robot robots/mecanum.yaml
  omnidrive check --robot robots/mecanum.yaml trajectories/s_curve.csv --json
  omnidrive check --robot robots/mecanum_frc.yaml trajectories/frc_mecanum_example.traj";

pub const ODOMETRY_EXAMPLES: &str = "\
Input: t and, for every wheel, omega_<name> (rad/s) or pos_<name> (accumulated wheel angle,
rad; a file with both uses the positions); an optional gyro column (heading, in
--heading-unit) replaces each interval's heading change. Columns named otherwise: --map.

Examples:
  omnidrive convert --robot robots/omni4.yaml trajectories/s_curve.csv | omnidrive odometry --robot robots/omni4.yaml
  omnidrive odometry --robot robots/mecanum_frc.yaml log.csv --map t=timestamp,gyro=yaw_deg --time-unit ms --heading-unit deg";

pub const PLOT_EXAMPLES: &str = "\
Examples:
  omnidrive convert --robot robots/mecanum.yaml trajectories/s_curve.csv --emit state -o wheels.csv
  omnidrive plot wheels.csv -o wheels.svg";

pub const RETIME_EXAMPLES: &str = "\
Examples:
  omnidrive gen lemniscate --radius 1.5 --duration 8 --heading tangent | omnidrive retime --robot robots/omni4_dc.yaml -o fast.csv
  omnidrive retime --robot robots/omni4.yaml planned.csv --rate 100 | omnidrive convert --robot robots/omni4.yaml
  omnidrive retime --robot robots/mecanum_frc.yaml trajectories/frc_mecanum_example.path --rate 50 -o fast.traj
  omnidrive retime --robot robots/mecanum.yaml line.csv --max-velocity 1.5 --max-acceleration 2 --end-speed 0.5";

pub const GEN_EXAMPLES: &str = "\
Examples:
  omnidrive gen lemniscate --radius 1.5 --duration 20 --rate 100 --heading tangent -o eight.csv
  omnidrive gen spin --turns 2 --duration 6 | omnidrive convert --robot robots/mecanum.yaml
  omnidrive gen line --length 2 --angle 30 --duration 4
  omnidrive gen waypoints --points \"0,0,0;1,0.5,1.57;2,0,3.14\" --duration 6 -o path.csv";

pub const DIFF_EXAMPLES: &str = "\
Examples:
  omnidrive diff tests/golden/wheels.csv wheels.csv
  omnidrive diff expected.csv actual.csv --rtol 1e-6 --columns omega_fl,omega_fr
  omnidrive diff tests/golden out --tol phi=1e-6:1e-9
  omnidrive diff tests/golden out --bless";

pub const INSPECT_EXAMPLES: &str = "\
Examples:
  omnidrive inspect tests/data/logs/mecanum.wpilog
  omnidrive inspect tests/data/bags/omni3.mcap";
