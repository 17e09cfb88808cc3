//! The motor model against its datasheet corners, its own inverses, and WPILib's numbers.

use proptest::prelude::*;

use super::*;
use crate::model::Robot;

const TAU: f64 = std::f64::consts::TAU;

/// A preset geared `gear_ratio`:1, `count` of them, through a gearbox of `efficiency`.
fn geared(name: &str, count: u32, gear_ratio: f64, efficiency: f64) -> Motor {
    Motor::preset(name)
        .unwrap()
        .count(count)
        .gear_ratio(gear_ratio)
        .efficiency(efficiency)
        .build()
        .unwrap()
}

/// The motor of a robot file's top-level `motor:` key.
fn from_file(text: &str) -> Motor {
    let robot = Robot::from_yaml(&format!(
        "model: general
mass: 10
motor: {text}
wheels:
  - {{radius: 0.05, position: [0.2, 0], direction: 90}}
  - {{radius: 0.05, position: [-0.1, 0.17], direction: 210}}
  - {{radius: 0.05, position: [-0.1, -0.17], direction: 330}}
angle_unit: deg
"
    ))
    .unwrap();
    robot.wheels[0].motor.clone().unwrap()
}

/// Both datasheet corners hold exactly at the nominal voltage: free speed at zero torque
/// drawing n·I_free, stall torque at rest drawing n·I_stall.
#[test]
fn datasheet_corners_hold_for_every_preset_and_count() {
    for (name, d) in PRESETS {
        for count in [1.0, 2.0] {
            let m = from_file(&format!("{{type: {name}, gear_ratio: 1, count: {count}}}"));
            let free = d.free_speed_rpm * TAU / 60.0;
            let i_free = m.current(0.0, free, Motion::Rolling);
            assert!((i_free - count * d.free_current).abs() < 1e-9, "{name}");
            assert!(
                (m.voltage(free, i_free) - d.nominal_voltage).abs() < 1e-9,
                "{name}"
            );
            let t_stall = count * d.stall_torque;
            let i_stall = m.current(t_stall, 0.0, Motion::Standing);
            assert!((i_stall - count * d.stall_current).abs() < 1e-9, "{name}");
            assert!(
                (m.voltage(0.0, i_stall) - d.nominal_voltage).abs() < 1e-9,
                "{name}"
            );
        }
    }
}

/// The corners as the motor reports them, at V_n, for every preset, count and a gearbox:
/// the wheel's free speed ω_f/G and its stall torque n·τ_stall·G·η_g, drawing n·I_stall.
#[test]
fn free_speed_and_stall_torque_at_the_nominal_voltage_are_the_datasheets() {
    for (name, d) in PRESETS {
        for count in 1..=4 {
            let (g, eta) = (8.45, 0.93);
            let m = geared(name, count, g, eta);
            let n = f64::from(count);
            let vn = d.nominal_voltage;
            let free = d.free_speed_rpm * TAU / 60.0 / g;
            assert!(
                (m.free_speed(vn) - free).abs() <= 1e-12 * free,
                "{name} × {count}"
            );
            let stall = n * d.stall_torque * g * eta;
            assert!(
                (m.stall_torque(vn) - stall).abs() <= 1e-12 * stall,
                "{name} × {count}"
            );
            let i_stall = n * d.stall_current;
            assert!(
                (m.stall_current(vn) - i_stall).abs() <= 1e-12 * i_stall,
                "{name}"
            );
            // At those corners the model draws the datasheet's currents at V_n.
            let i = m.current(0.0, free, Motion::Rolling);
            assert!((i - n * d.free_current).abs() < 1e-9, "{name}");
            assert!((m.voltage(free, i) - vn).abs() < 1e-9, "{name}");
            let i = m.current(stall, 0.0, Motion::Standing);
            assert!((i - i_stall).abs() < 1e-9, "{name}");
        }
    }
}

/// WPILib's `DCMotorTest`-style numbers for one NEO: at 12 V and half its free speed, the
/// torque is half the stall torque. Through a 10:1 gearbox at 90 % efficiency, braking
/// needs less current than driving by a factor η².
#[test]
fn gearbox_efficiency_helps_when_braking() {
    let m = from_file("{type: neo, gear_ratio: 10, efficiency: 0.9}");
    // A standing wheel (ω = 0) drives whichever way it pushes.
    assert_eq!(m.torque(-2.0, 0.0), -2.0 / 9.0);
    assert_eq!(PowerFlow::of(-2.0, 0.0), PowerFlow::Driving);
    let drive = m.torque(2.0, 1.0);
    let brake = m.torque(-2.0, 1.0);
    assert!((drive - 2.0 / 9.0).abs() < 1e-12);
    assert!((brake + 0.18).abs() < 1e-12);
    let half = 5676.0 * TAU / 60.0 / 2.0;
    let unit = from_file("{type: neo, gear_ratio: 1}");
    // Torque at 12 V and half the free speed: I = (12 − ω/k_v)/R, τ = k_t·(I − I_free).
    let i = (12.0 - half / unit.kv()) / unit.resistance();
    let tau = unit.kt() * (i - 1.8);
    assert!((tau - 1.3).abs() < 0.01, "{tau}");
}

/// The free current flows with the wheel's speed while it rolls, with its torque while it
/// stands, and not at all standing without torque.
#[test]
fn free_current_flows_in_the_sense_of_motion() {
    let m = geared("cim", 2, 5.0, 1.0);
    let free = 2.0 * 2.7;
    assert_eq!(m.free_current(3.0, -1.0, Motion::Rolling), -free);
    assert_eq!(m.free_current(-3.0, 1.0, Motion::Rolling), free);
    assert_eq!(m.free_current(-3.0, 0.0, Motion::Standing), -free);
    assert_eq!(m.free_current(3.0, 0.0, Motion::Standing), free);
    assert_eq!(m.free_current(0.0, 0.0, Motion::Standing), 0.0);
    assert_eq!(Motion::rolling_if(true), Motion::Rolling);
    assert_eq!(Motion::rolling_if(false), Motion::Standing);
}

/// A library user's builder gives the file's motor, defaults included.
#[test]
fn the_builder_gives_the_files_motor() {
    let built = Motor::preset("neo")
        .unwrap()
        .count(2)
        .gear_ratio(10.71)
        .efficiency(0.9)
        .current_limit(40.0)
        .build()
        .unwrap();
    let file =
        from_file("{type: neo, count: 2, gear_ratio: 10.71, efficiency: 0.9, current_limit: 40}");
    assert_eq!(built, file);
    assert_eq!(
        (
            built.kind(),
            built.count(),
            built.gear_ratio(),
            built.efficiency()
        ),
        ("neo", 2, 10.71, 0.9)
    );
    assert_eq!(built.current_limit(), Some(40.0));
    assert_eq!(built.total_current_limit(), Some(80.0));
    let plain = Motor::builder(*built.datasheet())
        .gear_ratio(3.0)
        .build()
        .unwrap();
    assert_eq!(
        (
            plain.kind(),
            plain.count(),
            plain.efficiency(),
            plain.current_limit()
        ),
        ("custom", 1, 1.0, None)
    );
    assert!(Motor::preset("neo9000").is_none());
}

/// The builder's errors name the field at fault, as the file's name its key.
#[test]
fn the_builders_errors_name_the_field() {
    let neo = preset("neo").unwrap();
    let error = |b: MotorBuilder| b.build().unwrap_err().to_string();
    assert_eq!(
        error(Motor::builder(neo)),
        "gear_ratio: missing (motor turns per wheel turn)"
    );
    assert_eq!(
        error(Motor::builder(neo).gear_ratio(1.0).count(0)),
        "count: must be a positive integer up to 1000000, got 0"
    );
    assert_eq!(
        error(Motor::builder(neo).gear_ratio(1.0).efficiency(1.5)),
        "efficiency: must be in (0, 1], got 1.5"
    );
    assert!(
        error(Motor::builder(neo).gear_ratio(1.0).current_limit(1.0))
            .starts_with("current_limit: must be above the motor's free current (1.8 A), got 1 A")
    );
    let swapped = Datasheet {
        free_current: 200.0,
        ..neo
    };
    assert_eq!(
        error(Motor::builder(swapped).gear_ratio(1.0)),
        "free_current: must be less than stall_current (105 A), got 200 A"
    );
    let negative = Datasheet {
        free_speed_rpm: -1.0,
        ..neo
    };
    assert_eq!(
        error(Motor::builder(negative).gear_ratio(1.0)),
        "free_speed: must be a finite number > 0, got -1"
    );
    // Each field is fine, but k_t = τ_stall/(I_stall − I_free) underflows to zero.
    let tiny = Datasheet {
        stall_torque: 1e-300,
        stall_current: 1e300,
        ..neo
    };
    assert_eq!(
        error(Motor::builder(tiny).gear_ratio(1.0)),
        "type: the datasheet gives no finite motor constants"
    );
}

/// A custom motor's keys fill the datasheet's fields of their names.
#[test]
fn custom_keys_fill_their_own_fields() {
    let m = from_file(
        "{type: custom, gear_ratio: 1, stall_torque: 1, stall_current: 2, free_current: 0.5, free_speed: 3, nominal_voltage: 4}",
    );
    assert_eq!(
        *m.datasheet(),
        Datasheet {
            nominal_voltage: 4.0,
            stall_torque: 1.0,
            stall_current: 2.0,
            free_current: 0.5,
            free_speed_rpm: 3.0,
        }
    );
    assert_eq!(m.kind(), "custom");
}

/// A motor of any preset, count and gearbox.
fn any_motor() -> impl Strategy<Value = Motor> {
    (0..PRESETS.len(), 1u32..=6, 1.0..30.0f64, 0.5..=1.0f64)
        .prop_map(|(p, n, g, eta)| geared(PRESETS[p].0, n, g, eta))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

proptest! {
    /// At any bus voltage the free speed draws the free current at that voltage, and the
    /// stall torque at rest draws V_b/R at it.
    #[test]
    fn free_speed_and_stall_torque_meet_the_bus_voltage(m in any_motor(), vb in 1.0..48.0f64) {
        let w = m.free_speed(vb);
        let i = m.current(0.0, w, Motion::Rolling);
        prop_assert!(close(i, m.total_free_current()));
        prop_assert!(close(m.voltage(w, i), vb), "{} V at the free speed", m.voltage(w, i));
        let t = m.stall_torque(vb);
        let i = m.current(t, 0.0, Motion::Standing);
        prop_assert!(close(i, vb / m.resistance()));
        prop_assert!(close(m.voltage(0.0, i), vb));
    }

    /// Free speed and stall torque are affine in the bus voltage (zero at R·n·I_free, where
    /// the free current alone takes the whole voltage).
    #[test]
    fn free_speed_and_stall_torque_are_affine_in_the_bus_voltage(
        m in any_motor(), v1 in 1.0..48.0f64, v2 in 1.0..48.0f64, a in 0.0..1.0f64,
    ) {
        let mix = a * v1 + (1.0 - a) * v2;
        for f in [Motor::free_speed, Motor::stall_torque] {
            let mixed = a * f(&m, v1) + (1.0 - a) * f(&m, v2);
            prop_assert!(close(f(&m, mix), mixed), "{} against {mixed}", f(&m, mix));
            prop_assert!(f(&m, m.resistance() * m.total_free_current()).abs() < 1e-9);
        }
    }

    /// current(T) inverts torque_at_current driving forwards (I ≥ n·I_free), and the braking
    /// torque per ampere below the free current; the per-ampere torque agrees with torque_at_current.
    #[test]
    fn current_inverts_torque_at_current(m in any_motor(), i in 0.0..600.0f64, w in 0.01..50.0f64) {
        let free = m.total_free_current();
        let t = m.torque_at_current(i);
        prop_assert!(close(t, m.torque_per_amp(PowerFlow::Driving) * (i - free)));
        if i >= free {
            prop_assert!(close(m.current(t, w, Motion::Rolling), i));
        } else {
            let t = m.torque_per_amp(PowerFlow::Braking) * (i - free);
            prop_assert_eq!(PowerFlow::of(t, w), PowerFlow::Braking);
            prop_assert!(close(m.current(t, w, Motion::Rolling), i));
        }
        if let Some(t) = m.torque_at_current_limit() {
            prop_assert!(close(m.current(t, w, Motion::Rolling), m.total_current_limit().unwrap()));
        }
    }

    /// Braking needs η² less current (beyond the free current) than driving the same torque.
    #[test]
    fn braking_needs_eta_squared_less_current(m in any_motor(), t in 0.01..50.0f64, w in 0.01..50.0f64) {
        let eta = m.efficiency();
        for w in [w, -w] {
            let drive = m.current(t * w.signum(), w, Motion::Rolling) - m.free_current(0.0, w, Motion::Rolling);
            let brake = m.current(-t * w.signum(), w, Motion::Rolling) - m.free_current(0.0, w, Motion::Rolling);
            prop_assert!(close(brake, -eta * eta * drive), "{brake} against {drive}");
        }
    }

    /// The voltage is the back-EMF plus R·I, and the current law's constants give the same.
    #[test]
    fn voltage_is_back_emf_plus_resistance(m in any_motor(), w in -50.0..50.0f64, i in -300.0..300.0f64) {
        let v = m.voltage(w, i);
        prop_assert!(close(v, m.gear_ratio() * w / m.kv() + m.resistance() * i));
        let law = m.current_law();
        prop_assert!(close(law.emf_per_speed() * w, m.back_emf(w)));
        prop_assert!(close((v - law.emf_per_speed() * w) * law.conductance(), i));
        prop_assert_eq!(law.free_current(), m.total_free_current());
    }

    /// The current law's torque range around a torque's own current holds that torque, and
    /// no torque whose current lies outside.
    #[test]
    fn torque_range_inverts_the_current(
        m in any_motor(), t in -50.0..50.0f64, w in -50.0..50.0f64, rolls in any::<bool>(),
    ) {
        // A standing wheel may still creep (below the standstill speed): its speed is drawn
        // small, not zero, so the gearbox's direction (the sign of T·ω) is exercised there too.
        let w = if rolls { w } else { w * 1e-4 };
        let motion = Motion::rolling_if(rolls);
        let i = m.current(t, w, motion);
        let (lo, hi) = m.current_law().torque_range(w, motion, (i - 1e-6, i + 1e-6));
        prop_assert!(lo <= t && t <= hi, "{t} not in ({lo}, {hi})");
        for end in [lo, hi] {
            let at = m.current(end, w, motion);
            prop_assert!(at >= i - 1e-6 - 1e-9 && at <= i + 1e-6 + 1e-9, "{end}: {at} A");
        }
    }
}
