//! A motor's datasheet and the presets (WPILib 2026 `DCMotor`), each by name.

/// A motor's datasheet: nominal voltage, stall torque and current, free current and speed.
///
/// A plain value: a datasheet is these five numbers and nothing derived from them, so its
/// fields are public. Whether they describe a motor (finite, positive, the free current below
/// the stall current) is checked once, where a [`Motor`](super::Motor) is built from them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Datasheet {
    /// V_n, V.
    pub nominal_voltage: f64,
    /// τ_stall, N·m.
    pub stall_torque: f64,
    /// I_stall, A.
    pub stall_current: f64,
    /// I_free, A.
    pub free_current: f64,
    /// ω_f, rpm.
    pub free_speed_rpm: f64,
}

/// The presets by name (WPILib 2026 `DCMotor`; SPEC 8's table, whose values these are: the
/// NEO Vortex's free current is 3.6 A there, 3.615 A in WPILib's source, a 7e-5 difference in
/// its k_v).
#[rustfmt::skip]
pub const PRESETS: &[(&str, Datasheet)] = &[
    ("cim",            Datasheet { nominal_voltage: 12.0, stall_torque: 2.42, stall_current: 133.0, free_current: 2.7,   free_speed_rpm: 5310.0 }),
    ("minicim",        Datasheet { nominal_voltage: 12.0, stall_torque: 1.41, stall_current: 89.0,  free_current: 3.0,   free_speed_rpm: 5840.0 }),
    ("bag",            Datasheet { nominal_voltage: 12.0, stall_torque: 0.43, stall_current: 53.0,  free_current: 1.8,   free_speed_rpm: 13180.0 }),
    ("775pro",         Datasheet { nominal_voltage: 12.0, stall_torque: 0.71, stall_current: 134.0, free_current: 0.7,   free_speed_rpm: 18730.0 }),
    ("neo",            Datasheet { nominal_voltage: 12.0, stall_torque: 2.6,  stall_current: 105.0, free_current: 1.8,   free_speed_rpm: 5676.0 }),
    ("neo550",         Datasheet { nominal_voltage: 12.0, stall_torque: 0.97, stall_current: 100.0, free_current: 1.4,   free_speed_rpm: 11000.0 }),
    ("neo_vortex",     Datasheet { nominal_voltage: 12.0, stall_torque: 3.60, stall_current: 211.0, free_current: 3.6,   free_speed_rpm: 6784.0 }),
    ("falcon500",      Datasheet { nominal_voltage: 12.0, stall_torque: 4.69, stall_current: 257.0, free_current: 1.5,   free_speed_rpm: 6380.0 }),
    ("falcon500_foc",  Datasheet { nominal_voltage: 12.0, stall_torque: 5.84, stall_current: 304.0, free_current: 1.5,   free_speed_rpm: 6080.0 }),
    ("kraken_x60",     Datasheet { nominal_voltage: 12.0, stall_torque: 7.09, stall_current: 366.0, free_current: 2.0,   free_speed_rpm: 6000.0 }),
    ("kraken_x60_foc", Datasheet { nominal_voltage: 12.0, stall_torque: 9.37, stall_current: 483.0, free_current: 2.0,   free_speed_rpm: 5800.0 }),
];

/// The datasheet of a preset, by name.
pub fn preset(name: &str) -> Option<Datasheet> {
    PRESETS.iter().find(|(n, _)| *n == name).map(|(_, d)| *d)
}
