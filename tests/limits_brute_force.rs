//! The limits of one wheel (SPEC 8–10) against SPEC's formulas written out here, and the
//! slowdown against a brute-force search of the slower runs: the least k ≥ 1 such that the
//! state run k′ times slower keeps the limit for every k′ ≥ k, where x = 1/k scales the speed
//! by x, the inertial torque, traction and load by x², and leaves the static parts and the
//! free current's sense as at k = 1.

mod common;

use common::*;
use omnidrive::Robot;
use omnidrive::drive::limits::{Limit, WheelLimits, WheelState};
use omnidrive::model::Motor;
use proptest::prelude::*;

/// A motor of the file's `motor:` map, as a wheel of a kiwi gets it.
fn motor(map: &str) -> Motor {
    let robot = Robot::from_yaml(&format!(
        "model: general
angle_unit: deg
mass: 10
motor: {map}
wheels:
  - {{radius: 0.05, position: [0.2, 0], direction: 90}}
  - {{radius: 0.05, position: [-0.1, 0.17], direction: 210}}
  - {{radius: 0.05, position: [-0.1, -0.17], direction: 330}}
"
    ))
    .unwrap();
    robot.wheels()[0].motor.clone().unwrap()
}

/// The limits of a wheel with everything: speed, torque, a motor at `battery`, traction, lift.
fn limits(motor: Motor, battery: f64) -> WheelLimits {
    WheelLimits {
        max_speed: Some(150.0),
        max_torque: Some(4.0),
        motor: Some((motor, battery)),
        friction: Some(0.8),
        lift: true,
        fair_load: 100.0,
    }
}

/// `s` run 1/x times slower.
fn scaled(s: &WheelState, x: f64) -> WheelState {
    WheelState {
        omega: s.omega * x,
        dynamic_torque: s.dynamic_torque * x * x,
        traction: s.traction * x * x,
        dynamic_load: s.dynamic_load * x * x,
        ..*s
    }
}

/// The ratio of `s` run 1/x times slower to `limit`, from SPEC 8–10 (not the library's
/// electrics): the gearbox by the sign of T·ω, the free current in its sense at k = 1.
fn spec_ratio(l: &WheelLimits, limit: Limit, s: &WheelState, x: f64) -> f64 {
    let t1 = s.dynamic_torque + s.static_torque;
    let sense = if s.rolling {
        s.omega.signum()
    } else if t1 == 0.0 {
        0.0
    } else {
        t1.signum()
    };
    let now = scaled(s, x);
    let torque = now.dynamic_torque + now.static_torque;
    let load = now.static_load + now.dynamic_load;
    match limit {
        Limit::Speed => now.omega.abs() / l.max_speed.unwrap(),
        Limit::Torque => torque.abs() / l.max_torque.unwrap(),
        Limit::Voltage | Limit::Current | Limit::SupplyCurrent => {
            let (m, battery) = l.motor.as_ref().unwrap();
            let n = f64::from(m.count());
            let tau = if torque * now.omega >= 0.0 {
                torque / (m.gear_ratio() * m.efficiency())
            } else {
                torque * m.efficiency() / m.gear_ratio()
            };
            let amps = tau / m.kt() + sense * n * m.datasheet().free_current;
            let volts = m.gear_ratio() * now.omega / m.kv() + m.resistance() * amps;
            match limit {
                Limit::Current => amps.abs() / (n * m.current_limit().unwrap()),
                Limit::Voltage => volts.abs() / battery,
                // SPEC 12 at a bus that stays at V_b; 0 where the motor has no such limit.
                _ => m
                    .supply_current_limit()
                    .map_or(0.0, |c| (volts * amps).abs() / battery / (n * c)),
            }
        }
        Limit::Traction => {
            let grip = l.friction.unwrap() * load;
            if now.traction == 0.0 {
                0.0
            } else if grip > 0.0 {
                now.traction.abs() / grip
            } else {
                f64::INFINITY
            }
        }
        Limit::Lift => 1.0 - load / l.fair_load,
        // The bus's, no wheel's: nothing to break here.
        Limit::Brownout => 0.0,
    }
}

/// Checks `slowdown` of every limit of `l` at `s` against the definition: no slower run up to
/// it breaks the limit (searched on 800 values of x = 1/k, linear and logarithmic), and a run
/// a little faster than it does. Returns the slowdowns.
fn check_against_brute_force(l: &WheelLimits, s: &WheelState) -> Vec<(Limit, f64)> {
    let mut out = Vec::new();
    for limit in Limit::ALL.iter().copied().filter(|&limit| l.has(limit)) {
        let ratio = l.ratio(limit, s).unwrap();
        let want = spec_ratio(l, limit, s, 1.0);
        assert!(
            ratio == want || (ratio - want).abs() <= 1e-12 * want.max(1.0),
            "{limit:?} {s:?}: ratio {ratio}, SPEC's {want}"
        );
        let k = l.slowdown(limit, s, Some(ratio));
        let broken = |x: f64| spec_ratio(l, limit, s, x) > 1.0 + 1e-9;
        assert!(k >= 1.0, "{limit:?} {s:?}: k {k}");
        if k.is_infinite() {
            // Broken at rest, or as near it as a slowdown in f64 gets.
            assert!(
                spec_ratio(l, limit, s, 0.0) > 1.0 - 1e-9 || broken(1e-12),
                "{limit:?} {s:?}: k = ∞ but the limit holds at rest"
            );
            out.push((limit, k));
            continue;
        }
        let top = (1.0 / k) * (1.0 - 1e-9);
        for j in 1..=400 {
            for x in [
                top * f64::from(j) / 400.0,
                top * 10f64.powf(-f64::from(j) / 40.0),
            ] {
                assert!(
                    !broken(x),
                    "{limit:?} {s:?}: k {k}, but x = {x} (k′ = {}) breaks it: ratio {}",
                    1.0 / x,
                    spec_ratio(l, limit, s, x)
                );
            }
        }
        assert!(
            spec_ratio(l, limit, s, 0.0) <= 1.0 + 1e-9,
            "{limit:?} {s:?}: k {k}, but broken at rest"
        );
        if k > 1.0 {
            let x = 1.0 / k;
            let faster = (0..16).any(|m| {
                let y = (x * (1.0 + 1e-9 * 4f64.powi(m))).min(1.0);
                spec_ratio(l, limit, s, y) > 1.0
            });
            assert!(
                faster,
                "{limit:?} {s:?}: k {k} is not the least: faster runs keep the limit"
            );
        }
        out.push((limit, k));
    }
    out
}

fn state_strategy() -> impl Strategy<Value = WheelState> {
    (
        -200.0..200.0f64,
        any::<bool>(),
        -8.0..8.0f64,
        -0.6..0.6f64,
        -200.0..200.0f64,
        -20.0..150.0f64,
        -150.0..150.0f64,
    )
        .prop_map(
            |(
                omega,
                rolling,
                dynamic_torque,
                static_torque,
                traction,
                static_load,
                dynamic_load,
            )| {
                WheelState {
                    omega: if rolling { omega } else { omega * 1e-3 },
                    rolling,
                    dynamic_torque,
                    // A standing wheel has no rolling resistance (SPEC 2's standstill rule).
                    static_torque: if rolling {
                        static_torque.abs() * omega.signum()
                    } else {
                        0.0
                    },
                    traction,
                    static_load,
                    dynamic_load,
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// Every limit's slowdown is the least safe k of a brute-force search, on random states of
    /// a wheel with every limit: driving and braking, the torque reversing between the two
    /// inside the range searched (T = D·x² + S with D and S of opposite signs), standing and
    /// rolling, lifting and not.
    #[test]
    fn slowdown_is_the_least_safe_k_of_a_brute_force_search(
        s in state_strategy(),
        gear in 4.0..20.0f64,
        efficiency in 0.7..1.0f64,
        count in 1u32..=3,
        current_limit in 5.0..60.0f64,
        battery in 9.0..13.0f64,
    ) {
        let m = motor(&format!(
            "{{type: neo, gear_ratio: {gear:?}, efficiency: {efficiency:?}, count: {count}, current_limit: {current_limit:?}}}"
        ));
        let l = limits(m, battery);
        check_against_brute_force(&l, &s);
        // The worst ratio at k = 1 is SPEC's.
        let worst = Limit::ALL
            .iter()
            .map(|&limit| spec_ratio(&l, limit, &s, 1.0))
            .fold(0.0, f64::max);
        let got = l.worst_ratio(&s);
        prop_assert!(
            got == worst || (got - worst).abs() <= 1e-12 * worst.max(1.0),
            "worst ratio {got} against SPEC's {worst}"
        );
    }
}

/// The state of a NEO wheel at speed `omega` whose current at k = 1 is `ratio` times the
/// current limit, all of it inertial torque of sign `sign` (driving when sign·ω > 0).
fn at_current_ratio(m: &Motor, omega: f64, sign: f64, ratio: f64) -> WheelState {
    let n = f64::from(m.count());
    let free = n * m.datasheet().free_current;
    let limit = n * m.current_limit().unwrap();
    let rolling = omega != 0.0;
    let sense = if rolling { omega.signum() } else { sign };
    // I = τ_m/k_t + sense·free = sign·ratio·limit.
    let tau = (sign * ratio * limit - sense * free) * m.kt();
    let torque = if tau * omega >= 0.0 {
        tau * m.gear_ratio() * m.efficiency()
    } else {
        tau * m.gear_ratio() / m.efficiency()
    };
    WheelState {
        omega,
        rolling,
        dynamic_torque: torque,
        ..WheelState::default()
    }
}

/// The two shortcuts of the slowdown (a limit that holds at k = 1 and at rest holds between;
/// the motor's current and voltage at their extremes) give the exact answer at the edge: a
/// current or voltage limit broken by a part in 10¹⁰ needs a slowdown above 1, one kept by a
/// part in 10¹⁰ needs none; standing, driving and braking.
#[test]
fn a_barely_broken_motor_limit_needs_a_slowdown() {
    let m = motor("{type: neo, gear_ratio: 10, efficiency: 0.9, count: 2, current_limit: 30}");
    let l = limits(m.clone(), 12.0);
    for (omega, sign) in [
        (0.0, 1.0),
        (0.0, -1.0),
        (20.0, 1.0),
        (20.0, -1.0),
        (-20.0, 1.0),
    ] {
        for (ratio, needs) in [(1.0 + 1e-10, true), (1.0 - 1e-10, false)] {
            let s = at_current_ratio(&m, omega, sign, ratio);
            let r = l.ratio(Limit::Current, &s).unwrap();
            assert!(
                (r - ratio).abs() < 1e-12,
                "ω {omega} sign {sign}: ratio {r}"
            );
            let k = l.slowdown(Limit::Current, &s, Some(r));
            assert_eq!(k > 1.0, needs, "ω {omega} sign {sign} ratio {ratio}: k {k}");
            check_against_brute_force(&l, &s);
        }
    }
    // Voltage: at speed ω the back-EMF plus R·I just above and just below the battery.
    for sign in [1.0, -1.0] {
        let omega = 40.0;
        let emf = m.gear_ratio() * omega / m.kv();
        for (ratio, needs) in [(1.0 + 1e-10, true), (1.0 - 1e-10, false)] {
            // R·I = ratio·V_b − emf, I = τ_m/k_t + n·I_free.
            let amps = (ratio * 12.0 - emf) / m.resistance();
            let tau = (amps - m.total_free_current()) * m.kt();
            let torque = if tau * omega >= 0.0 {
                tau * m.gear_ratio() * m.efficiency()
            } else {
                tau * m.gear_ratio() / m.efficiency()
            };
            let s = WheelState {
                omega: omega * sign,
                rolling: true,
                dynamic_torque: torque * sign,
                ..WheelState::default()
            };
            let r = l.ratio(Limit::Voltage, &s).unwrap();
            assert!((r - ratio).abs() < 1e-12, "sign {sign}: ratio {r}");
            let k = l.slowdown(Limit::Voltage, &s, Some(r));
            assert_eq!(k > 1.0, needs, "sign {sign} ratio {ratio}: k {k}");
            check_against_brute_force(&l, &s);
        }
    }
}

/// The other limits at the edge: just broken at k = 1 needs a slowdown, just kept does not.
#[test]
fn a_barely_broken_limit_without_a_motor_needs_a_slowdown() {
    let l = limits(motor("{type: neo, gear_ratio: 10}"), 1e9);
    // A part in 10¹⁰, or in 10⁶ for the lift (a load below 1e-9·M·g/N is rounding, 0).
    let edge = 1.0 + 1e-10;
    let cases = [
        (
            Limit::Speed,
            WheelState {
                omega: 150.0 * edge,
                rolling: true,
                ..WheelState::default()
            },
        ),
        (
            Limit::Torque,
            WheelState {
                omega: 1.0,
                rolling: true,
                dynamic_torque: 3.9 * edge,
                static_torque: 0.1 * edge,
                ..WheelState::default()
            },
        ),
        (
            Limit::Traction,
            WheelState {
                traction: 80.0 * edge,
                static_load: 50.0,
                dynamic_load: 50.0,
                ..WheelState::default()
            },
        ),
        (
            Limit::Lift,
            WheelState {
                static_load: 30.0,
                dynamic_load: -30.0 * (1.0 + 1e-6),
                ..WheelState::default()
            },
        ),
    ];
    for (limit, s) in cases {
        let k = l.slowdown(limit, &s, l.ratio(limit, &s));
        assert!(k > 1.0 && k < 1.0 + 1e-5, "{limit:?}: k {k}");
        let kept = scaled(&s, 1.0 - 1e-6);
        assert_eq!(
            l.slowdown(limit, &kept, l.ratio(limit, &kept)),
            1.0,
            "{limit:?}"
        );
        check_against_brute_force(&l, &s);
    }
}

/// `convert --emit <emit>` and `check --json` of `robot` (YAML text) on `gen line`, 2 m in 1 s.
fn convert_and_check(robot: &str, emit: &str) -> ((Vec<String>, Vec<Vec<f64>>), serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.yaml"), robot).unwrap();
    gen_line(dir.path(), "1");
    let out = omnidrive(
        dir.path(),
        &["convert", "--robot", "r.yaml", "line.csv", "--emit", emit],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let columns = parse_csv(&text(&out.stdout));
    let out = omnidrive(
        dir.path(),
        &["check", "--robot", "r.yaml", "line.csv", "--json"],
        None,
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", text(&out.stderr)));
    (columns, json)
}

const SQUARE: &str = "wheels:
  - {name: a, radius: 0.05, position: [0.2, 0.2], direction: 135}
  - {name: b, radius: 0.05, position: [-0.2, 0.2], direction: 225}
  - {name: c, radius: 0.05, position: [-0.2, -0.2], direction: 315}
  - {name: d, radius: 0.05, position: [0.2, -0.2], direction: 45}
";

/// The lift ratio is 1 − N_i/(M·g/N) with N_i the loads `convert --emit loads` writes and
/// M·g/N the fair share: its peak per wheel, exceeded exactly for the wheels that lift; for a
/// centre of mass 0.4 m up wheel c lifts and check says so (exit 3), 0.05 m up none does.
#[test]
fn lift_ratio_is_one_minus_the_load_over_the_fair_share() {
    for (height, lifts) in [(0.4, true), (0.05, false)] {
        let robot = format!(
            "model: general\nangle_unit: deg\nmass: 40\ngravity: 9.81\ncenter_of_mass: [0.05, 0.02]\ncom_height: {height}\n{SQUARE}"
        );
        let ((header, rows), json) = convert_and_check(&robot, "loads");
        let fair = 40.0 * 9.81 / 4.0;
        for wheel in ["a", "b", "c", "d"] {
            let j = header
                .iter()
                .position(|h| *h == format!("load_{wheel}"))
                .unwrap();
            let (least, at) = rows
                .iter()
                .map(|r| (r[j], r[0]))
                .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
            let lift = limit_of(&json, wheel, "lift");
            let peak = lift["peak_ratio"].as_f64().unwrap();
            let want = 1.0 - least / fair;
            assert!(
                (peak - want).abs() <= 1e-12 * want.abs().max(1.0),
                "{wheel}: {peak} against 1 − {least}/{fair}"
            );
            assert_eq!(lift["peak_t"].as_f64().unwrap(), at, "{wheel}");
            assert_eq!(lift["exceeded"], least < 0.0, "{wheel}");
        }
        let c = limit_of(&json, "c", "lift");
        assert_eq!(c["exceeded"], lifts, "height {height}");
        assert_eq!(json["within_limits"], !lifts);
    }
}

/// A wheel with `count` motors has n·current_limit and n·I_free: its current limit, the
/// current `--emit electrical` writes over it, and the slowdown the limit sets all use n.
#[test]
fn current_limit_counts_every_motor_of_a_wheel() {
    let robot = format!(
        "model: general\nangle_unit: deg\nmass: 40\nrolling_resistance: 0.002\nmotor: {{type: neo, gear_ratio: 10, count: 2, current_limit: 8}}\n{SQUARE}"
    );
    let ((header, rows), json) = convert_and_check(&robot, "electrical");
    for wheel in ["a", "b", "c", "d"] {
        let j = header
            .iter()
            .position(|h| *h == format!("current_{wheel}"))
            .unwrap();
        let peak_amps = rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
        let current = limit_of(&json, wheel, "current");
        assert_eq!(current["value"].as_f64().unwrap(), 16.0, "{wheel}: 2 × 8 A");
        let peak = current["peak_ratio"].as_f64().unwrap();
        assert!(
            (peak - peak_amps / 16.0).abs() <= 1e-12 * peak,
            "{wheel}: {peak} against {peak_amps}/16"
        );
    }
    // One motor with twice the limit per motor is not the same wheel: its free current is half.
    let one = robot.replace("count: 2, current_limit: 8", "count: 1, current_limit: 16");
    let (_, single) = convert_and_check(&one, "electrical");
    let two = limit_of(&json, "a", "current")["peak_ratio"]
        .as_f64()
        .unwrap();
    let once = limit_of(&single, "a", "current")["peak_ratio"]
        .as_f64()
        .unwrap();
    assert!(
        two > once,
        "two motors draw twice the free current: {two} against {once}"
    );
}

/// A wheel the weight alone lifts (N_i < 0 at rest) keeps its traction limit at k = 1 and
/// pushes nothing at rest, but just short of rest has no grip for the traction it still needs:
/// no slowdown helps (the at-rest shortcut said 1; found by the brute-force search above).
#[test]
fn traction_of_a_wheel_the_weight_lifts_has_no_slowdown() {
    let l = limits(motor("{type: neo, gear_ratio: 10}"), 12.0);
    let s = WheelState {
        traction: -19.4,
        static_load: -18.2,
        dynamic_load: 69.3,
        ..WheelState::default()
    };
    assert!(l.ratio(Limit::Traction, &s).unwrap() <= 1.0);
    assert_eq!(
        l.slowdown(Limit::Traction, &s, l.ratio(Limit::Traction, &s)),
        f64::INFINITY
    );
    check_against_brute_force(&l, &s);
}
