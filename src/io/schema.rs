//! The columns of a converted file, in one place: convert writes them ([`crate::Converter`]'s
//! header), plot and odometry read them back, and the column map (`--map`) accepts them.
//!
//! A row is `t`, the state when emitted ([`STATE_COLUMNS`], at [`POSE`], [`VELOCITY`],
//! [`ACCELERATION`]), then one column per wheel for each [`WheelGroup`] present, always in
//! the order of [`WheelGroup::ALL`].

use std::ops::Range;

/// Names a file's columns may be mapped to (`Columns::with_map`): every column a command reads
/// by name; wheel columns go by their prefixes (`omega_`, `pos_`, …).
pub const MAPPABLE: [&str; 15] = [
    "t", "x", "y", "phi", "psi", "theta", "yaw", "heading", "vx", "vy", "omega", "vx_body",
    "vy_body", "gyro", "slip",
];

/// The time column, first in every file omnidrive reads or writes.
pub const TIME: &str = "t";

/// Our names whose values are angles: the pose form's heading names and the gyro (a log's
/// angles are unwrapped by these, and a heading field is their default).
pub const ANGLES: [&str; 6] = ["phi", "psi", "theta", "yaw", "heading", "gyro"];

/// Columns written by `--emit state`, after `t`: the pose, its velocity, its acceleration.
pub const STATE_COLUMNS: [&str; 9] = ["x", "y", "phi", "dx", "dy", "dphi", "ddx", "ddy", "ddphi"];

/// The pose columns (x, y, heading): the first three of [`STATE_COLUMNS`].
pub const POSE_COLUMNS: [&str; 3] = ["x", "y", "phi"];

/// Where the pose sits in a row that has the state (after `t`).
pub const POSE: Range<usize> = 1..4;
/// Where the world velocity sits in a row that has the state.
pub const VELOCITY: Range<usize> = 4..7;
/// Where the world acceleration sits in a row that has the state.
pub const ACCELERATION: Range<usize> = 7..10;

/// The bus columns of `--emit electrical` for a robot whose `battery` is a map (SPEC 12), after
/// the per-wheel currents and voltages: V_bus (V), then the battery current I_b (A).
pub const BUS_COLUMNS: [&str; 2] = ["bus_voltage", "battery_current"];

/// `pos_<wheel>`: an accumulated wheel angle (rad), which odometry reads in place of
/// `omega_<wheel>`; convert never writes it.
pub const POSITION_PREFIX: &str = "pos_";

/// A group of per-wheel columns, `<prefix><wheel name>` for every wheel in the robot's order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum WheelGroup {
    /// `omega_`: wheel speed, rad/s (always written).
    Omega,
    /// `torque_`: wheel torque, N·m (a robot with mass).
    Torque,
    /// `current_`: motor current, A (`--emit electrical`).
    Current,
    /// `voltage_`: motor voltage, V (`--emit electrical`).
    Voltage,
    /// `load_`: normal load, N (`--emit loads`).
    Load,
    /// `traction_`: traction force, N (`--emit loads`).
    Traction,
    /// `rim_speed_`: r_i·ω_i, m/s (`--emit feedforward`).
    RimSpeed,
    /// `rim_accel_`: r_i·ω̇_i, m/s² (`--emit feedforward`).
    RimAccel,
    /// `rim_force_`: T_i/r_i, N (`--emit feedforward`, a robot with mass).
    RimForce,
    /// `motor_rpm_`: G·ω_i·30/π, rpm (`--emit feedforward`, a motor on every wheel).
    MotorRpm,
    /// `torque_current_`: τ_m/k_t, A (`--emit feedforward`, a motor on every wheel).
    TorqueCurrent,
    /// `duty_`: V_i/V_bus (`--emit feedforward`, a motor on every wheel).
    Duty,
}

impl WheelGroup {
    /// Every group, in the order their columns come in a row.
    pub const ALL: &'static [WheelGroup] = &[
        WheelGroup::Omega,
        WheelGroup::Torque,
        WheelGroup::Current,
        WheelGroup::Voltage,
        WheelGroup::Load,
        WheelGroup::Traction,
        WheelGroup::RimSpeed,
        WheelGroup::RimAccel,
        WheelGroup::RimForce,
        WheelGroup::MotorRpm,
        WheelGroup::TorqueCurrent,
        WheelGroup::Duty,
    ];

    /// The feedforward groups (SPEC 13), in order: the last six of [`WheelGroup::ALL`].
    pub const FEEDFORWARD: &'static [WheelGroup] = Self::ALL.split_at(6).1;

    /// The prefix of the group's column names, `omega_` and so on.
    pub const fn prefix(self) -> &'static str {
        match self {
            WheelGroup::Omega => "omega_",
            WheelGroup::Torque => "torque_",
            WheelGroup::Current => "current_",
            WheelGroup::Voltage => "voltage_",
            WheelGroup::Load => "load_",
            WheelGroup::Traction => "traction_",
            WheelGroup::RimSpeed => "rim_speed_",
            WheelGroup::RimAccel => "rim_accel_",
            WheelGroup::RimForce => "rim_force_",
            WheelGroup::MotorRpm => "motor_rpm_",
            WheelGroup::TorqueCurrent => "torque_current_",
            WheelGroup::Duty => "duty_",
        }
    }

    /// The column of `wheel` in this group: `omega_fl`.
    pub fn column(self, wheel: &str) -> String {
        format!("{}{wheel}", self.prefix())
    }

    /// The wheel a column of this group names (`omega_fl` → `fl`), `None` for another column.
    pub fn wheel_of(self, column: &str) -> Option<&str> {
        column.strip_prefix(self.prefix())
    }
}

/// The prefixes of every per-wheel column omnidrive reads, in the order messages list them.
pub(crate) const WHEEL_PREFIXES: [&str; 7] = [
    WheelGroup::Omega.prefix(),
    POSITION_PREFIX,
    WheelGroup::Torque.prefix(),
    WheelGroup::Current.prefix(),
    WheelGroup::Voltage.prefix(),
    WheelGroup::Load.prefix(),
    WheelGroup::Traction.prefix(),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_feedforward_groups_are_the_rim_and_motor_ones_of_spec_13() {
        assert_eq!(
            WheelGroup::FEEDFORWARD,
            [
                WheelGroup::RimSpeed,
                WheelGroup::RimAccel,
                WheelGroup::RimForce,
                WheelGroup::MotorRpm,
                WheelGroup::TorqueCurrent,
                WheelGroup::Duty,
            ]
        );
    }

    #[test]
    fn the_state_ranges_cover_the_state_columns_in_order() {
        assert_eq!(POSE.start, 1, "after t");
        assert_eq!(
            (POSE.end, VELOCITY.end),
            (VELOCITY.start, ACCELERATION.start)
        );
        assert_eq!(ACCELERATION.end, 1 + STATE_COLUMNS.len());
        let shifted = |r: Range<usize>| r.start - 1..r.end - 1;
        assert_eq!(STATE_COLUMNS[shifted(POSE)], POSE_COLUMNS);
        assert_eq!(STATE_COLUMNS[shifted(VELOCITY)], ["dx", "dy", "dphi"]);
    }

    #[test]
    fn a_group_column_names_its_wheel() {
        for g in WheelGroup::ALL {
            assert_eq!(g.wheel_of(&g.column("fl")), Some("fl"));
            // The feedforward columns are written for robot code, never read back.
            let read = !WheelGroup::FEEDFORWARD.contains(g);
            assert_eq!(WHEEL_PREFIXES.contains(&g.prefix()), read, "{g:?}");
        }
        assert_eq!(WheelGroup::Torque.wheel_of("omega_fl"), None);
    }
}
