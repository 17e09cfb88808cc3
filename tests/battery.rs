//! The battery that sags (SPEC 12) and the feedforward columns (SPEC 13): the bus voltage
//! against its closed form, the number form unchanged, the bus's physics as properties, the
//! slowdown with the sag against the path slowed down, and bad input by key.

mod common;

use common::{omnidrive, parse_csv, retimed, root, text};
use omnidrive::drive::battery::{Bus, bus_voltage, power_for_bus};
use omnidrive::model::Battery;
use omnidrive::{Converter, Options, Robot};
use proptest::prelude::*;

/// The shipped FRC robot, its battery line replaced by `battery`.
fn frc_with(battery: &str) -> String {
    let text = std::fs::read_to_string(root().join("robots/mecanum_frc.yaml")).unwrap();
    assert!(text.contains("\nbattery: 12.0\n"));
    text.replace("\nbattery: 12.0\n", &format!("\nbattery: {battery}\n"))
}

/// A battery of open-circuit `voltage`, resistance `resistance` and brownout `brownout`, as a
/// robot file gives it.
fn battery(voltage: f64, resistance: f64, brownout: Option<f64>) -> Battery {
    let brownout = brownout.map_or(String::new(), |b| format!(", brownout: {b:?}"));
    let yaml = frc_with(&format!(
        "{{voltage: {voltage:?}, resistance: {resistance:?}{brownout}}}"
    ));
    *Robot::from_yaml(&yaml).unwrap().battery_model().unwrap()
}

/// NEO constants of SPEC 8's table, as the robot file's motor takes them: one motor through
/// 10.71:1 at 90 %.
struct Neo;

impl Neo {
    const G: f64 = 10.71;
    const EFFICIENCY: f64 = 0.9;
    const R: f64 = 12.0 / 105.0;
    fn kv() -> f64 {
        5676.0 * std::f64::consts::TAU / 60.0 / (12.0 - Self::R * 1.8)
    }
    fn kt() -> f64 {
        2.6 / (105.0 - 1.8)
    }
    /// (V, I) of SPEC 8 for wheel torque `t` at wheel speed `w`, rolling.
    fn draw(t: f64, w: f64) -> (f64, f64) {
        let tau = if t * w >= 0.0 {
            t / (Self::G * Self::EFFICIENCY)
        } else {
            t * Self::EFFICIENCY / Self::G
        };
        let sense = if w != 0.0 { w.signum() } else { t.signum() };
        let amps = tau / Self::kt() + sense * 1.8;
        (Self::G * w / Self::kv() + Self::R * amps, amps)
    }
}

/// A straight line along x at constant acceleration `a` from rest, every 10 ms for `seconds`.
fn constant_acceleration(a: f64, seconds: f64) -> String {
    let mut text = String::from("t,x,y,phi\n");
    let steps = (seconds * 100.0).round() as usize;
    for k in 0..=steps {
        let t = k as f64 / 100.0;
        text += &format!("{t:?},{:?},0,0\n", 0.5 * a * t * t);
    }
    text
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

/// On a straight line at constant acceleration P is SPEC 8's Σ V_i·I_i of each wheel's ω and
/// T, and the bus the written one is the quadratic's larger root, to 1e-12.
#[test]
fn the_bus_on_a_straight_line_is_the_quadratics_root() {
    let yaml = frc_with("{voltage: 12.6, resistance: 0.018, brownout: 6.8}");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.yaml"), &yaml).unwrap();
    std::fs::write(dir.path().join("line.csv"), constant_acceleration(2.0, 1.5)).unwrap();
    let out = omnidrive(
        dir.path(),
        &[
            "convert",
            "--robot",
            "r.yaml",
            "line.csv",
            "--emit",
            "electrical",
        ],
        None,
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let (header, rows) = parse_csv(&text(&out.stdout));
    let (bus, ib) = (
        column(&header, "bus_voltage"),
        column(&header, "battery_current"),
    );
    assert_eq!(
        (bus, ib),
        (
            column(&header, "voltage_rr") + 1,
            column(&header, "voltage_rr") + 2
        ),
        "after the per-wheel electrical columns"
    );
    let mut speeds = Vec::new();
    for row in &rows[1..] {
        let power: f64 = ["fl", "fr", "rl", "rr"]
            .iter()
            .map(|w| {
                let t = row[column(&header, &format!("torque_{w}"))];
                let omega = row[column(&header, &format!("omega_{w}"))];
                let (v, i) = Neo::draw(t, omega);
                v * i
            })
            .sum();
        let root = (12.6 + (12.6f64 * 12.6 - 4.0 * 0.018 * power).sqrt()) / 2.0;
        assert!(
            (row[bus] - root).abs() <= 1e-12 * root,
            "t = {}: {} against {root}",
            row[0],
            row[bus]
        );
        assert!((row[ib] - power / root).abs() <= 1e-12 * (power / root).abs().max(1.0));
        speeds.push((row[column(&header, "omega_fl")], row[bus]));
    }
    // The faster it goes the more the back-EMF draws: the bus falls all the way.
    assert!(
        speeds
            .windows(2)
            .all(|w| w[1].0 > w[0].0 && w[1].1 < w[0].1)
    );
    assert!(speeds.last().unwrap().1 < 12.0);
}

/// The same battery as a number and as a map without resistance: convert writes the same
/// bytes but for the two bus columns (which then read V_b and P/V_b), and check the same report
/// but for its bus part.
#[test]
fn a_battery_without_resistance_changes_nothing_but_the_bus_columns() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("number.yaml"), frc_with("12.0")).unwrap();
    std::fs::write(dir.path().join("map.yaml"), frc_with("{voltage: 12}")).unwrap();
    let traj = root().join("trajectories/s_curve.csv");
    let traj = traj.to_str().unwrap();
    let run = |robot: &str, args: &[&str]| {
        let mut all = vec![args[0], "--robot", robot, traj];
        all.extend(&args[1..]);
        let out = omnidrive(dir.path(), &all, None);
        assert!(out.status.code().is_some_and(|c| c == 0 || c == 3));
        text(&out.stdout)
    };
    for emit in [
        "state,loads",
        "state,electrical,loads",
        "electrical,feedforward",
    ] {
        let number = run("number.yaml", &["convert", "--emit", emit]);
        let map = run("map.yaml", &["convert", "--emit", emit]);
        if !emit.contains("electrical") {
            assert_eq!(number, map, "{emit}");
            continue;
        }
        let (h_number, rows_number) = parse_csv(&number);
        let (h_map, rows_map) = parse_csv(&map);
        let bus = column(&h_map, "bus_voltage");
        let mut stripped = h_map.clone();
        stripped.drain(bus..bus + 2);
        assert_eq!(stripped, h_number);
        for (a, b) in rows_number.iter().zip(&rows_map) {
            let mut b = b.clone();
            let (v, i): (f64, f64) = (b[bus], b[bus + 1]);
            b.drain(bus..bus + 2);
            assert_eq!(a, &b);
            assert_eq!(v, 12.0);
            let p: f64 = ["fl", "fr", "rl", "rr"]
                .iter()
                .map(|w| {
                    b[column(&h_number, &format!("current_{w}"))]
                        * b[column(&h_number, &format!("voltage_{w}"))]
                })
                .sum();
            assert!((i - p / 12.0).abs() <= 1e-12 * (p / 12.0).abs().max(1.0));
        }
        // The number form's bytes stay as they were: the bus columns are the map's alone.
        assert!(!number.contains("bus_voltage"));
    }
    let number = run("number.yaml", &["check"]);
    let map = run("map.yaml", &["check"]);
    // The map's table is the number's with the bus's lines (and the blank line before them).
    let mut lines: Vec<&str> = map.lines().collect();
    let at = lines
        .iter()
        .position(|l| l.starts_with("bus: battery 12 V, 0 Ω"))
        .unwrap();
    let end = at
        + 1
        + lines[at + 1..]
            .iter()
            .take_while(|l| l.starts_with("  "))
            .count();
    assert_eq!(lines[at - 1], "");
    lines.drain(at - 1..end);
    assert_eq!(lines, number.lines().collect::<Vec<_>>());
    let json = |robot| -> serde_json::Value {
        serde_json::from_str(&run(robot, &["check", "--json"])).unwrap()
    };
    let (number, mut map) = (json("number.yaml"), json("map.yaml"));
    assert!(number.get("bus").is_none());
    let bus = map.as_object_mut().unwrap().remove("bus").unwrap();
    assert_eq!(map, number);
    assert_eq!(bus["lowest_voltage"], 12.0);
    assert_eq!(bus["slowdown_without_sag"], number["slowdown"]);
}

fn power_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![-5000.0..5000.0f64, -1.0..1.0f64]
}

proptest! {
    /// More resistance, a lower bus (where the motors draw) or a higher one (where they feed
    /// back); the power balance V_b·I_b = P + R_b·I_b²; regeneration lifts the bus above V_b.
    #[test]
    fn the_bus_follows_the_power_balance(
        voltage in 8.0..14.0f64,
        r1 in 0.0..0.05f64,
        dr in 0.0..0.05f64,
        power in power_strategy(),
    ) {
        let (b1, b2) = (battery(voltage, r1, None), battery(voltage, r1 + dr, None));
        let (Some(v1), Some(v2)) = (bus_voltage(&b1, power), bus_voltage(&b2, power)) else {
            // Infeasible only past the battery's most, V_b²/(4·R_b).
            prop_assert!(4.0 * (r1 + dr) * power > voltage * voltage);
            return Ok(());
        };
        if power >= 0.0 {
            prop_assert!(v2 <= v1, "{v2} > {v1}");
        } else {
            prop_assert!(v2 >= v1 && v1 >= voltage, "{v2} < {v1}");
            if r1 > 0.0 {
                prop_assert!(v1 > voltage);
            }
        }
        let bus = Bus { power, voltage: Some(v2) };
        let ib = bus.battery_current().unwrap();
        let balance = power + (r1 + dr) * ib * ib;
        prop_assert!(
            (voltage * ib - balance).abs() <= 1e-9 * (voltage * ib).abs().max(balance.abs()).max(1e-300),
            "{} against {balance}", voltage * ib
        );
        // The most power at a floor keeps the bus at it.
        let floor = 0.6 * voltage;
        let most = power_for_bus(&b2, floor);
        prop_assert!(bus_voltage(&b2, most).is_some_and(|v| v >= floor * (1.0 - 1e-12)));
    }
}

/// `check`'s slowdown with the sag: the path slowed by k keeps every limit, slowed by
/// k·(1 − 1e-6) it breaks one, for the brownout and for the voltage at the bus.
#[test]
fn the_slowdown_with_the_sag_is_the_least_that_keeps_the_bus() {
    let dir = tempfile::tempdir().unwrap();
    // No traction or lift limits, a weak battery: the bus binds.
    let base = frc_with("BATTERY")
        .lines()
        .filter(|l| !l.starts_with("wheel_friction") && !l.starts_with("com_height"))
        .collect::<Vec<_>>()
        .join("\n")
        .replace("current_limit: 40", "current_limit: 80");
    let path = std::fs::read_to_string(root().join("trajectories/s_curve.csv")).unwrap();
    for (battery, fast, binds) in [
        (
            "{voltage: 12.6, resistance: 0.05, brownout: 10}",
            0.5,
            "bus's brownout",
        ),
        ("{voltage: 12.6, resistance: 0.05}", 0.3, " voltage"),
    ] {
        std::fs::write(dir.path().join("r.yaml"), base.replace("BATTERY", battery)).unwrap();
        let check = |k: f64| -> serde_json::Value {
            std::fs::write(dir.path().join("p.csv"), retimed(&path, fast * k)).unwrap();
            let out = omnidrive(
                dir.path(),
                &["check", "--robot", "r.yaml", "p.csv", "--json"],
                None,
            );
            serde_json::from_slice(&out.stdout).unwrap()
        };
        let first = check(1.0);
        let k = first["slowdown"].as_f64().unwrap();
        assert!(k > 1.01, "{battery}: {k}");
        let table = omnidrive(dir.path(), &["check", "--robot", "r.yaml", "p.csv"], None);
        let table = text(&table.stdout);
        let verdict = table.lines().find(|l| l.starts_with("slowdown:")).unwrap();
        assert!(verdict.contains(binds), "{table}");
        let without = first["bus"]["slowdown_without_sag"].as_f64().unwrap();
        assert!(
            without < k,
            "{battery}: the sag costs time ({without} ≥ {k})"
        );
        assert_eq!(check(k)["within_limits"], true, "{battery}: slowed by {k}");
        assert_eq!(
            check(k * (1.0 - 1e-6))["within_limits"],
            false,
            "{battery}: slowed by a little less than {k}"
        );
    }
}

/// Every bad battery or supply limit is refused naming its key, with status 2.
#[test]
fn bad_battery_keys_are_named() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("p.csv"), common::SHORT_PATH).unwrap();
    let supply = |v: &str| {
        frc_with("12.0").replace(
            "current_limit: 40}",
            &format!("current_limit: 40, supply_current_limit: {v}}}"),
        )
    };
    for (yaml, key, says) in [
        (
            frc_with("{voltage: 12, resistance: -0.01}"),
            "battery.resistance",
            "≥ 0",
        ),
        (
            frc_with("{voltage: 12, brownout: 12}"),
            "battery.brownout",
            "below battery.voltage",
        ),
        (
            frc_with("{voltage: 12, brownout: 0}"),
            "battery.brownout",
            "> 0",
        ),
        (
            frc_with("{voltage: 12, brownout: 13}"),
            "battery.brownout",
            "below",
        ),
        (frc_with("{voltage: -1}"), "battery.voltage", "> 0"),
        (frc_with("{resistance: 0.01}"), "battery.voltage", "missing"),
        (
            frc_with("{voltage: 12, resitance: 0.01}"),
            "battery",
            "expected one of `voltage`, `resistance`, `brownout`",
        ),
        (
            frc_with("{voltage: 12, resistance: low}"),
            "battery.resistance",
            "a number",
        ),
        (frc_with("[12]"), "battery", "a number (volts) or a map"),
        (supply("0"), "motor.supply_current_limit", "> 0"),
        (supply("-40"), "motor.supply_current_limit", "> 0"),
        (supply("forty"), "motor.supply_current_limit", "a number"),
    ] {
        std::fs::write(dir.path().join("r.yaml"), &yaml).unwrap();
        for args in [
            vec!["check", "--robot", "r.yaml"],
            vec!["convert", "--robot", "r.yaml", "p.csv"],
        ] {
            let out = omnidrive(dir.path(), &args, None);
            let err = text(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{key}: {err}");
            assert!(err.contains(&format!("r.yaml: {key}")), "{key}: {err}");
            assert!(err.contains(says), "{key}: {err}");
            assert_eq!(err.lines().count(), 1, "{err}");
        }
    }
}

/// A supply current limit binds as SPEC 12 says at a stiff bus: |V_i·I_i|/V_b ≤ n·limit, and
/// the path slowed by check's k keeps it.
#[test]
fn the_supply_current_is_the_power_over_the_bus() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = frc_with("12.0")
        .replace(
            "current_limit: 40}",
            "current_limit: 60, supply_current_limit: 20}",
        )
        .lines()
        .filter(|l| !l.starts_with("wheel_friction") && !l.starts_with("com_height"))
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(dir.path().join("r.yaml"), yaml).unwrap();
    let path = std::fs::read_to_string(root().join("trajectories/s_curve.csv")).unwrap();
    let check = |k: f64| -> serde_json::Value {
        std::fs::write(dir.path().join("p.csv"), retimed(&path, 0.5 * k)).unwrap();
        let out = omnidrive(
            dir.path(),
            &["check", "--robot", "r.yaml", "p.csv", "--json"],
            None,
        );
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let first = check(1.0);
    let supply = common::limit_of(&first, "rl", "supply_current");
    assert_eq!(supply["value"], 20.0);
    assert!(supply["peak_ratio"].as_f64().unwrap() > 1.0);
    // The peak against SPEC 12 from convert's own columns.
    let out = omnidrive(
        dir.path(),
        &[
            "convert",
            "--robot",
            "r.yaml",
            "p.csv",
            "--emit",
            "electrical",
        ],
        None,
    );
    let (header, rows) = parse_csv(&text(&out.stdout));
    let (i, v) = (column(&header, "current_rl"), column(&header, "voltage_rl"));
    let peak = rows
        .iter()
        .map(|r| (r[i] * r[v]).abs() / 12.0 / 20.0)
        .fold(0.0, f64::max);
    let got = supply["peak_ratio"].as_f64().unwrap();
    assert!((got - peak).abs() <= 1e-9 * peak, "{got} against {peak}");
    let k = first["slowdown"].as_f64().unwrap();
    assert!(k > 1.0);
    assert_eq!(check(k)["within_limits"], true);
    assert_eq!(check(k * (1.0 - 1e-6))["within_limits"], false);
}

/// The feedforward columns are SPEC 13's of the wheel commands: r·ω, T/r, G·ω·30/π, τ_m/k_t
/// (the current without the free current) and V/V_bus; r·ω̇ the derivative of r·ω.
#[test]
fn feedforward_columns_are_the_commands_at_the_rim() {
    let yaml = frc_with("{voltage: 12.6, resistance: 0.018, brownout: 6.8}");
    let robot = Robot::from_yaml(&yaml).unwrap();
    let options = Options {
        emit: omnidrive::convert::Emit {
            electrical: true,
            ..Default::default()
        },
        feedforward: true,
        ..Options::default()
    };
    let path = constant_acceleration(1.5, 1.0);
    let mut out = Vec::new();
    Converter::new(&robot, options)
        .unwrap()
        .run(path.as_bytes(), &mut out)
        .unwrap();
    let (header, rows) = parse_csv(&text(&out));
    let r = 0.0762;
    for row in &rows {
        let bus = row[column(&header, "bus_voltage")];
        for w in ["fl", "fr", "rl", "rr"] {
            let get = |prefix: &str| row[column(&header, &format!("{prefix}_{w}"))];
            let (omega, torque) = (get("omega"), get("torque"));
            assert_eq!(get("rim_speed"), r * omega);
            assert_eq!(get("rim_force"), torque / r);
            assert_eq!(
                get("motor_rpm"),
                Neo::G * omega * 30.0 / std::f64::consts::PI
            );
            let amps = get("current");
            let sense = if omega != 0.0 {
                omega.signum()
            } else {
                torque.signum()
            };
            assert!((get("torque_current") - (amps - sense * 1.8)).abs() < 1e-12);
            assert_eq!(get("duty"), get("voltage") / bus);
            // The line speeds up along x uniformly: every rim accelerates as r·ω does.
            let rim_accel = get("rim_accel");
            assert!(
                (rim_accel * row[0] - r * omega).abs() < 1e-9,
                "{w} at {}",
                row[0]
            );
        }
    }
}

/// check's k_V and k_S for the shipped FRC robot: G/(k_v·r), and R·n·I_free plus R times the
/// current of the rolling resistance on a wheel's static load.
#[test]
fn check_prints_each_wheels_kv_and_ks() {
    let out = omnidrive(
        root(),
        &["check", "--robot", "robots/mecanum_frc.yaml"],
        None,
    );
    let table = text(&out.stdout);
    assert!(table.contains("k_V [V/(m/s)]"), "{table}");
    let kv = Neo::G / (Neo::kv() * 0.0762);
    let line = table
        .lines()
        .find(|l| l.starts_with("fl ") && l.contains("2.78"))
        .unwrap();
    assert!(line.contains(&format!("{kv:.5}")), "{line} against {kv}");
    let check = omnidrive(
        root(),
        &[
            "check",
            "--robot",
            "robots/mecanum_frc.yaml",
            "trajectories/s_curve.csv",
            "--json",
        ],
        None,
    );
    let json: serde_json::Value = serde_json::from_slice(&check.stdout).unwrap();
    let ff = json["feedforward"].as_array().unwrap();
    assert_eq!(ff.len(), 4);
    for w in ff {
        assert!((w["kv"].as_f64().unwrap() - kv).abs() < 1e-12 * kv);
        let ks = w["ks"].as_f64().unwrap();
        // The free current's share alone, and the rest a rolling resistance of η·N ≈ 0.002 ×
        // 100–170 N through the gearbox.
        let free = Neo::R * 1.8;
        let rolling = (ks - free) / Neo::R * Neo::kt() * Neo::G * Neo::EFFICIENCY / 0.002;
        assert!(
            (80.0..200.0).contains(&rolling),
            "{}: N = {rolling}",
            w["name"]
        );
    }
    let sum: f64 = ff
        .iter()
        .map(|w| {
            (w["ks"].as_f64().unwrap() - Neo::R * 1.8) / Neo::R
                * Neo::kt()
                * Neo::G
                * Neo::EFFICIENCY
                / 0.002
        })
        .sum();
    // The static loads share the weight: Σ N_i = M·g.
    assert!((sum - 54.0 * 9.80665).abs() < 1e-9 * sum, "{sum}");
}

/// The README's section on the battery shows what its commands print: each `$ omnidrive …` of
/// its console blocks is run by the shell (in the repository, the binary first on the PATH)
/// and its standard output is the lines after it.
#[cfg(unix)]
#[test]
fn the_readmes_battery_section_shows_what_the_commands_print() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let start = readme.find("### The battery sags").unwrap();
    let end = start + readme[start..].find("\n### ").unwrap();
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_omnidrive"))
        .parent()
        .unwrap();
    let path = format!("{}:{}", bin.display(), std::env::var("PATH").unwrap());
    let mut commands = 0;
    for block in readme[start..end].split("```console\n").skip(1) {
        let block = &block[..block.find("```").unwrap()];
        for run in block.split("$ ").skip(1) {
            let (command, shown) = run.split_once('\n').unwrap();
            let out = std::process::Command::new("sh")
                .arg("-c")
                .arg(command)
                .current_dir(root())
                .env("PATH", &path)
                .output()
                .unwrap();
            assert_eq!(text(&out.stdout), shown, "$ {command}");
            commands += 1;
        }
    }
    assert_eq!(commands, 3);
}

/// The supply current of a NEO wheel at `battery` volts run 1/x times slower, from SPEC 8 and
/// 12 written out: the gearbox by the sign of T·ω, the free current in its sense at k = 1.
fn spec_supply_ratio(
    s: &omnidrive::drive::limits::WheelState,
    x: f64,
    battery: f64,
    limit: f64,
) -> f64 {
    let (omega, torque) = (s.omega * x, s.dynamic_torque * x * x + s.static_torque);
    let t1 = s.dynamic_torque + s.static_torque;
    let sense = if s.rolling {
        s.omega.signum()
    } else if t1 == 0.0 {
        0.0
    } else {
        t1.signum()
    };
    let tau = if torque * omega >= 0.0 {
        torque / (Neo::G * Neo::EFFICIENCY)
    } else {
        torque * Neo::EFFICIENCY / Neo::G
    };
    let amps = tau / Neo::kt() + sense * 1.8;
    let volts = Neo::G * omega / Neo::kv() + Neo::R * amps;
    (volts * amps).abs() / battery / limit
}

proptest! {
    /// The supply current's slowdown at a stiff bus is the least k that keeps it for every
    /// slower run, searched by brute force on 800 values of x = 1/k, and its ratio SPEC's.
    #[test]
    fn the_supply_slowdown_is_the_least_safe_k(
        omega in -60.0..60.0f64,
        rolling in any::<bool>(),
        dynamic_torque in -12.0..12.0f64,
        static_torque in 0.0..0.5f64,
        supply in 5.0..40.0f64,
    ) {
        use omnidrive::drive::limits::{Limit, WheelLimits, WheelState};
        let motor = omnidrive::model::Motor::preset("neo")
            .unwrap()
            .gear_ratio(Neo::G)
            .efficiency(Neo::EFFICIENCY)
            .supply_current_limit(supply)
            .build()
            .unwrap();
        let l = WheelLimits {
            max_speed: None,
            max_torque: None,
            motor: Some((motor, 12.0)),
            friction: None,
            lift: false,
            fair_load: 100.0,
        };
        let s = WheelState {
            omega: if rolling { omega } else { omega * 1e-4 },
            rolling,
            dynamic_torque,
            static_torque: if rolling { static_torque * omega.signum() } else { 0.0 },
            ..WheelState::default()
        };
        let ratio = l.ratio(Limit::SupplyCurrent, &s).unwrap();
        let want = spec_supply_ratio(&s, 1.0, 12.0, supply);
        prop_assert!((ratio - want).abs() <= 1e-12 * want.max(1.0), "{ratio} against {want}");
        let k = l.slowdown(Limit::SupplyCurrent, &s, Some(ratio));
        prop_assert!(k >= 1.0);
        if k.is_infinite() {
            prop_assert!(spec_supply_ratio(&s, 1e-9, 12.0, supply) > 1.0 - 1e-9);
            return Ok(());
        }
        for j in 1..=800 {
            let x = f64::from(j) / 800.0 / k * (1.0 - 1e-9);
            prop_assert!(
                spec_supply_ratio(&s, x, 12.0, supply) <= 1.0 + 1e-9,
                "broken at x = {x} below 1/k = {}", 1.0 / k
            );
        }
        if k > 1.0 {
            let beyond = (1.0 / k) * (1.0 + 1e-6);
            prop_assert!(
                spec_supply_ratio(&s, beyond, 12.0, supply) > 1.0,
                "k = {k} is not the least: x = {beyond} holds"
            );
        }
    }
}

/// A battery that cannot deliver the power: check names the first such time, gives no lowest
/// bus voltage, breaks the limits and still finds the slowdown that keeps the bus; convert
/// writes the battery's maximum-power point there.
#[test]
fn a_battery_that_cannot_deliver_is_reported_not_hidden() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("r.yaml"),
        frc_with("{voltage: 12, resistance: 0.3, brownout: 6.5}"),
    )
    .unwrap();
    let path = std::fs::read_to_string(root().join("trajectories/s_curve.csv")).unwrap();
    std::fs::write(dir.path().join("p.csv"), retimed(&path, 0.5)).unwrap();
    let out = omnidrive(
        dir.path(),
        &["check", "--robot", "r.yaml", "p.csv", "--json"],
        None,
    );
    assert_eq!(out.status.code(), Some(3));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let bus = &json["bus"];
    let first = bus["infeasible_t"].as_f64().unwrap();
    assert!(bus["lowest_voltage"].is_null());
    assert!(bus["brownout_margin"].is_null());
    assert_eq!(bus["brownout_limit"]["peak_ratio"], serde_json::Value::Null);
    assert_eq!(json["within_limits"], false);
    let k = json["slowdown"].as_f64().unwrap();
    assert!(k > 1.0);
    // The drawing there is the sample's, largest first.
    let drawn: Vec<f64> = bus["drawing"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["power"].as_f64().unwrap())
        .collect();
    assert!(drawn.windows(2).all(|w| w[0] >= w[1]));
    assert!(drawn.iter().sum::<f64>() > 12.0 * 12.0 / (4.0 * 0.3));
    let out = omnidrive(
        dir.path(),
        &[
            "convert",
            "--robot",
            "r.yaml",
            "p.csv",
            "--emit",
            "electrical",
        ],
        None,
    );
    let (header, rows) = parse_csv(&text(&out.stdout));
    let row = rows
        .iter()
        .find(|r| r[0] == first)
        .expect("the first infeasible sample");
    assert_eq!(row[column(&header, "bus_voltage")], 6.0);
    assert_eq!(row[column(&header, "battery_current")], 20.0);
    std::fs::write(dir.path().join("p.csv"), retimed(&path, 0.5 * k)).unwrap();
    let out = omnidrive(dir.path(), &["check", "--robot", "r.yaml", "p.csv"], None);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
}
