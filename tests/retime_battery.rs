//! `retime` with a battery that sags (SPEC 11 and 12): against an independent reference of the
//! same limit model, a brute-force forward and backward pass on a dense grid whose admissible
//! path accelerations are found by bisection on the limits of one state at a time (check's
//! model through the public API, none of retime's interval algebra); properties: a stiffer
//! battery or a lower brownout is never slower, and `check` passes what retime writes.

use omnidrive::check::check_limits;
use omnidrive::drive::Split;
use omnidrive::drive::battery::{Bus, brownout_ratio, supply_ratio, voltage_ratio};
use omnidrive::drive::limits::{Limit, WheelLimits, WheelState, wheel_states};
use omnidrive::frame::{Pose, WorldAccel, WorldTwist};
use omnidrive::retime::{RetimeOptions, RetimeSummary, retime};
use omnidrive::{Converter, Options, Robot, State};
use proptest::prelude::*;

/// The shipped FRC mecanum robot with a battery that sags (12.6 V, 18 mΩ, brownout 6.8 V).
fn sag_yaml() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/robots/mecanum_frc_sag.yaml"
    ))
    .unwrap()
}

/// The shipped robot with its battery map replaced by `battery`.
fn with_battery(battery: &str) -> Robot {
    let yaml = sag_yaml().replace(
        "battery: {voltage: 12.6, resistance: 0.018, brownout: 6.8}",
        battery,
    );
    assert!(yaml.contains(battery));
    Robot::from_yaml(&yaml).unwrap()
}

/// A path as a function of σ in [0, 1]: the pose and its first two derivatives.
type Curve = fn(f64) -> [[f64; 3]; 3];

/// 3 m along x at a fixed heading: full throttle.
fn line(t: f64) -> [[f64; 3]; 3] {
    [[3.0 * t, 0.0, 0.0], [3.0, 0.0, 0.0], [0.0; 3]]
}

/// An S-curve 3 m along x and 1 m across, heading fixed.
fn s_curve(t: f64) -> [[f64; 3]; 3] {
    let w = std::f64::consts::PI * t;
    [
        [3.0 * t, 0.5 * (1.0 - w.cos()), 0.0],
        [3.0, 0.5 * std::f64::consts::PI * w.sin(), 0.0],
        [0.0, 0.5 * std::f64::consts::PI.powi(2) * w.cos(), 0.0],
    ]
}

/// Two turns in place.
fn spin(t: f64) -> [[f64; 3]; 3] {
    let turn = 2.0 * std::f64::consts::TAU;
    [[0.0, 0.0, turn * t], [0.0, 0.0, turn], [0.0; 3]]
}

/// The input poses of a curve, `n` + 1 of them (the times are ignored by retime).
fn poses_csv(curve: Curve, n: usize) -> String {
    let mut s = String::from("t,x,y,phi\n");
    for k in 0..=n {
        let t = k as f64 / n as f64;
        let [q, _, _] = curve(t);
        s += &format!("{t:?},{:?},{:?},{:?}\n", q[0], q[1], q[2]);
    }
    s
}

/// The limits of one state as `check` judges them (SPEC 10, 12): the largest ratio to any
/// limit, the motors' voltage and supply current at the bus, the brownout, infinite where the
/// battery cannot deliver.
struct Judge {
    robot: Robot,
    converter: Converter,
    limits: Vec<WheelLimits>,
    omega: Vec<f64>,
    torque: Vec<f64>,
    splits: Vec<Split>,
    states: Vec<WheelState>,
}

impl Judge {
    fn new(robot: Robot) -> Judge {
        let n = robot.wheels().len();
        Judge {
            converter: Converter::new(&robot, Options::default()).unwrap(),
            limits: WheelLimits::of(&robot),
            robot,
            omega: vec![0.0; n],
            torque: vec![0.0; n],
            splits: vec![Split::default(); n],
            states: vec![WheelState::default(); n],
        }
    }

    /// The worst ratio at pose q with path velocity q′·√u and acceleration q′·a + q″·u.
    fn worst(&mut self, [q, q1, q2]: [[f64; 3]; 3], u: f64, a: f64) -> f64 {
        let s = State {
            t: 0.0,
            pose: Pose(q),
            vel: WorldTwist(q1.map(|v| v * u.sqrt())),
            acc: WorldAccel(std::array::from_fn(|c| q1[c] * a + q2[c] * u)),
        };
        self.converter
            .commands(&s, &mut self.omega, &mut self.torque);
        wheel_states(
            self.converter.dynamics(),
            &s,
            (&self.omega, &self.torque),
            &mut self.splits,
            &mut self.states,
        );
        let draws: Vec<(f64, f64)> = self
            .states
            .iter()
            .zip(&self.limits)
            .map(|(st, l)| l.electrics(st).map_or((0.0, 0.0), |(i, v)| (v, i)))
            .collect();
        let battery = self.robot.battery_model().unwrap();
        let bus = Bus::of(battery, draws.iter().copied());
        let mut worst = brownout_ratio(battery, &bus);
        for ((st, l), &draw) in self.states.iter().zip(&self.limits).zip(&draws) {
            for &k in Limit::ALL {
                let r = match k {
                    Limit::Voltage if l.has(k) => Some(voltage_ratio(&bus, draw.0)),
                    Limit::SupplyCurrent => l.supply_limit().map(|c| supply_ratio(&bus, draw, c)),
                    _ => l.ratio(k, st),
                };
                worst = worst.max(r.unwrap_or(0.0));
            }
        }
        if worst.is_nan() { f64::INFINITY } else { worst }
    }
}

/// The reference: on `n` + 1 points of σ, the largest u from which the path can still be
/// followed and the fastest profile under it, by a forward pass at each point's largest and
/// a backward pass at its smallest admissible σ̈, each found by bisection on the state's
/// limits (an admissible σ̈ to start from by golden-section search of the worst ratio, which
/// is quasi-convex in σ̈); where no σ̈ is admissible, u is bisected down to where one is.
/// Returns the duration, s.
fn reference(judge: &mut Judge, curve: Curve, n: usize) -> f64 {
    let h = 1.0 / n as f64;
    let at = |k: usize| curve(k as f64 * h);
    // An admissible a at (k, u) near `hint`, if any.
    let admissible = |judge: &mut Judge, k: usize, u: f64, hint: f64| -> Option<f64> {
        let q = at(k);
        if judge.worst(q, u, hint) <= 1.0 {
            return Some(hint);
        }
        let (mut l, mut r) = (-200.0, 200.0);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        let (mut x1, mut x2) = (r - g * (r - l), l + g * (r - l));
        let (mut f1, mut f2) = (judge.worst(q, u, x1), judge.worst(q, u, x2));
        for _ in 0..80 {
            if f1 <= 1.0 {
                return Some(x1);
            }
            if f2 <= 1.0 {
                return Some(x2);
            }
            if f1 < f2 {
                r = x2;
                (x2, f2) = (x1, f1);
                x1 = r - g * (r - l);
                f1 = judge.worst(q, u, x1);
            } else {
                l = x1;
                (x1, f1) = (x2, f2);
                x2 = l + g * (r - l);
                f2 = judge.worst(q, u, x2);
            }
        }
        None
    };
    // The end of the admissible a from `a0` in direction `dir`.
    let edge = |judge: &mut Judge, k: usize, u: f64, a0: f64, dir: f64| -> f64 {
        let q = at(k);
        let mut step = 1.0;
        while judge.worst(q, u, a0 + dir * step) <= 1.0 {
            step *= 2.0;
            assert!(step < 1e6, "nothing bounds the acceleration");
        }
        let (mut good, mut bad) = (0.0, step);
        for _ in 0..60 {
            let mid = 0.5 * (good + bad);
            if judge.worst(q, u, a0 + dir * mid) <= 1.0 {
                good = mid;
            } else {
                bad = mid;
            }
        }
        a0 + dir * good
    };
    // u lowered to where some a is admissible, with that a.
    let lower = |judge: &mut Judge, k: usize, u: f64, hint: f64| -> (f64, f64) {
        if let Some(a) = admissible(judge, k, u, hint) {
            return (u, a);
        }
        let (mut good, mut bad, mut a) = (0.0, u, 0.0);
        for _ in 0..50 {
            let mid = 0.5 * (good + bad);
            match admissible(judge, k, mid, a) {
                Some(x) => (good, a) = (mid, x),
                None => bad = mid,
            }
        }
        (good, a)
    };
    let mut forward = vec![0.0; n + 1];
    let mut hint = 0.0;
    for k in 0..n {
        let (u, a) = lower(judge, k, forward[k], hint);
        forward[k] = u;
        let hi = edge(judge, k, u, a, 1.0);
        hint = hi;
        forward[k + 1] = (u + 2.0 * hi * h).max(0.0);
    }
    forward[n] = 0.0;
    let mut backward = vec![0.0; n + 1];
    hint = 0.0;
    for k in (1..=n).rev() {
        let (u, a) = lower(judge, k, backward[k], hint);
        backward[k] = u;
        let lo = edge(judge, k, u, a, -1.0);
        hint = lo;
        backward[k - 1] = (u - 2.0 * lo * h).max(0.0);
    }
    let u: Vec<f64> = (0..=n).map(|k| forward[k].min(backward[k])).collect();
    (0..n)
        .map(|k| 2.0 * h / (u[k].sqrt() + u[k + 1].sqrt()))
        .sum()
}

/// retime's summary and output for `robot` on the poses of `curve`.
fn retimed(robot: &Robot, curve: Curve, margin: f64) -> (RetimeSummary, String) {
    let mut out = Vec::new();
    let options = RetimeOptions {
        margin,
        ..RetimeOptions::default()
    };
    let summary = retime(robot, poses_csv(curve, 300).as_bytes(), &mut out, options).unwrap();
    (summary, String::from_utf8(out).unwrap())
}

/// `check`'s verdict on a retimed file, with its lowest V_bus − brownout.
fn checked(robot: &Robot, text: &str) -> (bool, Option<f64>) {
    let converter = Converter::new(robot, Options::default()).unwrap();
    let report = check_limits(robot, &converter, text.as_bytes()).unwrap();
    (
        report.within_limits,
        report.bus.and_then(|b| b.brownout_margin),
    )
}

/// A battery whose brownout binds: 60 mΩ and the controller's brownout at 9 V.
const WEAK: &str = "battery: {voltage: 12.6, resistance: 0.06, brownout: 9.0}";

/// retime at `--margin 0` against the reference on `curve` for `battery`, on `grid` + 1
/// points of the reference: the relative gap and the lowest V_bus − brownout of retime's
/// result, after check has passed it.
fn gap_to_reference(battery: &str, name: &str, curve: Curve, grid: usize) -> (f64, f64) {
    let robot = with_battery(battery);
    let (summary, text) = retimed(&robot, curve, 0.0);
    let want = reference(&mut Judge::new(with_battery(battery)), curve, grid);
    let (passes, margin) = checked(&robot, &text);
    eprintln!(
        "{battery} {name}: retime {:.5} s, reference {want:.5} s ({:+.3} %), brownout margin {margin:?} V",
        summary.duration,
        100.0 * (summary.duration / want - 1.0)
    );
    assert!(passes, "{battery} {name}: check fails the result");
    (summary.duration / want - 1.0, margin.unwrap())
}

/// At full throttle on a line with the weak battery, whose brownout binds: retime within 1 %
/// of the reference (the full table of three paths and two batteries is the ignored test
/// below, a minute in a debug build).
#[test]
fn retime_with_a_binding_brownout_is_within_one_percent_of_a_brute_force_reference() {
    let (gap, low) = gap_to_reference(WEAK, "line", line, 400);
    assert!(gap.abs() <= 0.01, "{gap:+e}");
    assert!(
        (0.0..0.01).contains(&low),
        "V_bus − brownout {low} V: binding, and kept"
    );
}

/// retime at `--margin 0` within 1 % of the reference on a line at full throttle, an S-curve
/// and a spin, for the shipped robot and the weak battery; check passes every result. Run
/// with `cargo test --release --test retime_battery -- --ignored --nocapture` for the table.
#[test]
#[ignore = "a minute in a debug build: run with --release -- --ignored"]
fn retime_with_the_sag_is_within_one_percent_of_a_brute_force_reference() {
    let paths: [(&str, Curve); 3] = [("line", line), ("s-curve", s_curve), ("spin", spin)];
    for battery in [
        "battery: {voltage: 12.6, resistance: 0.018, brownout: 6.8}",
        WEAK,
    ] {
        for (name, curve) in paths {
            let (gap, _) = gap_to_reference(battery, name, curve, 1500);
            assert!(gap.abs() <= 0.01, "{battery} {name}: {gap:+e}");
        }
    }
}

/// With the weak battery the brownout binds: the retimed path comes down to brownout·(1 + M)
/// and not below (at a margin of 5 %, 0.45 V above the brownout; at 0, in the test above).
#[test]
fn the_brownout_binds_and_is_kept_at_its_margin() {
    let robot = with_battery(WEAK);
    let margin = 0.05;
    let (_, text) = retimed(&robot, line, margin);
    let (passes, low) = checked(&robot, &text);
    let low = low.unwrap();
    assert!(passes);
    let floor = 9.0 * margin;
    assert!(low >= floor - 1e-3, "V_bus − brownout {low}");
    assert!(low <= floor + 0.05, "the brownout binds, {low} V above it");
}

/// A supply current limit (10 A per NEO): with a bus that stays at V_b it is an interval of
/// the passes and binds; with the sag the rounds' check at V_bus and their repairs keep it.
/// check passes both.
#[test]
fn a_supply_current_limit_is_kept_with_and_without_the_sag() {
    for (battery, binds) in [
        ("battery: {voltage: 12.6, brownout: 6.8}", true),
        (
            "battery: {voltage: 12.6, resistance: 0.018, brownout: 6.8}",
            false,
        ),
    ] {
        let yaml = sag_yaml()
            .replace(
                "battery: {voltage: 12.6, resistance: 0.018, brownout: 6.8}",
                battery,
            )
            .replace(
                "current_limit: 40}",
                "current_limit: 40, supply_current_limit: 10}",
            );
        let robot = Robot::from_yaml(&yaml).unwrap();
        assert!(WheelLimits::of(&robot)[0].has(Limit::SupplyCurrent));
        let (summary, text) = retimed(&robot, line, 0.005);
        assert!(checked(&robot, &text).0, "{battery}");
        let share = summary
            .binding
            .iter()
            .find(|(k, _)| *k == Limit::SupplyCurrent)
            .map_or(0.0, |b| b.1);
        if binds {
            assert!(
                share > 0.05,
                "{battery}: the supply current binds on {share}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2))]

    /// A battery with more resistance or a higher brownout is never faster, and check passes
    /// what retime writes.
    #[test]
    fn more_sag_or_a_higher_brownout_is_never_faster(
        r in 0.0..0.05f64,
        dr in 0.0..0.05f64,
        b in 5.0..8.0f64,
        db in 0.0..2.0f64,
    ) {
        let run = |r: f64, b: f64| {
            let robot = with_battery(&format!(
                "battery: {{voltage: 12.6, resistance: {r:?}, brownout: {b:?}}}"
            ));
            let (summary, text) = retimed(&robot, line, 0.005);
            prop_assert!(checked(&robot, &text).0, "R_b {r}, brownout {b}");
            Ok(summary.duration)
        };
        let base = run(r, b)?;
        // Within the passes' own accuracy (their bisections and the repairs' rounding).
        let slack = 1e-6 * base;
        prop_assert!(run(r + dr, b)? >= base - slack, "R_b {r} → {}", r + dr);
        prop_assert!(run(r, b + db)? >= base - slack, "brownout {b} → {}", b + db);
    }
}
