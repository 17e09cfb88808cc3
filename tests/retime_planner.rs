//! `omnidrive retime` under a path planner's limits (issue 22): closed forms of lines and
//! spins under max velocity and acceleration with speeds at the ends, a zone, and the
//! properties (tighter is never faster; the rows keep every planner limit).

mod common;

use common::*;
use omnidrive::Robot;
use omnidrive::frame::Pose;
use omnidrive::path::State;
use omnidrive::retime::{
    LimitZone, PlannerLimit, PlannerLimits, RetimeOptions, Retimed, TimedRow, retime, retime_states,
};
use proptest::prelude::*;

/// A kiwi of 10 kg whose wheel limits are far from anything the tests ask (1000 rad/s,
/// 1000 N·m): the planner's limits alone bind.
fn far_kiwi() -> Robot {
    let wheels: String = [90.0f64, 210.0, 330.0]
        .iter()
        .map(|deg| {
            let a = deg.to_radians();
            format!(
                "  - {{radius: 0.05, position: [{:?}, {:?}], direction: {:?}, max_speed: 1000, \
                 max_torque: 1000}}\n",
                0.2 * a.cos(),
                0.2 * a.sin(),
                a + std::f64::consts::FRAC_PI_2
            )
        })
        .collect();
    Robot::from_yaml(&format!(
        "model: general\nmass: 10\ninertia: 0.2\nwheels:\n{wheels}"
    ))
    .unwrap()
}

/// The states of `poses` (untimed: their times are only increasing).
fn states(poses: &[[f64; 3]]) -> Vec<(State, u64)> {
    poses
        .iter()
        .enumerate()
        .map(|(k, p)| {
            (
                State {
                    t: k as f64 * 0.01,
                    pose: Pose(*p),
                    ..State::default()
                },
                k as u64 + 2,
            )
        })
        .collect()
}

fn line(length: f64, n: usize) -> Vec<[f64; 3]> {
    (0..=n)
        .map(|k| [k as f64 * length / n as f64, 0.0, 0.0])
        .collect()
}

fn limits(v: Option<f64>, a: Option<f64>, w: Option<f64>, alpha: Option<f64>) -> PlannerLimits {
    PlannerLimits {
        max_velocity: v,
        max_acceleration: a,
        max_angular_velocity: w,
        max_angular_acceleration: alpha,
    }
}

fn run(poses: &[[f64; 3]], options: RetimeOptions) -> Retimed {
    retime_states(&far_kiwi(), &states(poses), false, options).unwrap()
}

fn planner(planner: PlannerLimits, ends: (f64, f64)) -> RetimeOptions {
    RetimeOptions {
        margin: 0.0,
        planner,
        start_speed: ends.0,
        end_speed: ends.1,
        ..RetimeOptions::default()
    }
}

/// The time of a line of `length` from speed v0 to v1 at acceleration at most `a` and speed
/// at most `v`: a trapezoid, or a triangle where it cannot reach v.
fn trapezoid(length: f64, v: f64, a: f64, (v0, v1): (f64, f64)) -> f64 {
    let (up, down) = ((v * v - v0 * v0) / (2.0 * a), (v * v - v1 * v1) / (2.0 * a));
    if up + down <= length {
        (v - v0) / a + (length - up - down) / v + (v - v1) / a
    } else {
        let peak = ((2.0 * a * length + v0 * v0 + v1 * v1) / 2.0).sqrt();
        (peak - v0) / a + (peak - v1) / a
    }
}

/// Every row's model motion within the planner limits (to `tol`, relative): the speed of
/// (ẋ, ẏ), the rate of change of that speed, |φ̇| and |φ̈|; the worst ratio of each.
fn worst_ratios(rows: &[TimedRow], l: &PlannerLimits) -> [f64; 4] {
    let mut worst = [0.0f64; 4];
    for r in rows {
        let [vx, vy, w] = r.vel.0;
        let [ax, ay, alpha] = r.acc.0;
        let speed = vx.hypot(vy);
        let tangential = if speed > 0.0 {
            (vx * ax + vy * ay) / speed
        } else {
            0.0
        };
        let values = [speed, tangential.abs(), w.abs(), alpha.abs()];
        let most = [
            l.max_velocity,
            l.max_acceleration,
            l.max_angular_velocity,
            l.max_angular_acceleration,
        ];
        for ((w, v), m) in worst.iter_mut().zip(values).zip(most) {
            if let Some(m) = m {
                *w = w.max(v / m);
            }
        }
    }
    worst
}

#[test]
fn a_line_under_velocity_and_acceleration_is_the_trapezoid_with_speeds_at_its_ends() {
    let (length, v, a) = (3.0, 1.5, 2.0);
    let l = limits(Some(v), Some(a), None, None);
    for ends in [(0.0, 0.0), (0.5, 1.0), (1.5, 0.0), (1.2, 1.4)] {
        let want = trapezoid(length, v, a, ends);
        let got = run(&line(length, 3000), planner(l, ends));
        let error = (got.summary.duration - want).abs() / want;
        eprintln!(
            "trapezoid {ends:?}: {} s vs {want} s ({error:e})",
            got.summary.duration
        );
        assert!(
            error <= 1e-6,
            "{ends:?}: {} vs {want}",
            got.summary.duration
        );
        let first = got.rows[0].vel.0[0];
        let last = got.rows[got.rows.len() - 1].vel.0[0];
        assert!((first - ends.0).abs() <= 1e-9 && (last - ends.1).abs() <= 1e-6 * v.max(1.0));
        let worst = worst_ratios(&got.rows, &l);
        assert!(
            worst[0] <= 1.0 + 1e-9 && worst[1] <= 1.0 + 1e-9,
            "{worst:?}"
        );
        assert!(worst[0] > 0.999 && worst[1] > 0.999, "both bind: {worst:?}");
        assert!(got.summary.input_duration.is_none() && got.summary.uniform.is_none());
        let kinds: Vec<PlannerLimit> = got.summary.planner_binding.iter().map(|b| b.0).collect();
        assert!(
            kinds.contains(&PlannerLimit::Velocity) && kinds.contains(&PlannerLimit::Acceleration)
        );
    }
    // Too short to reach v: a triangle.
    let want = trapezoid(0.5, v, a, (0.2, 0.3));
    let got = run(&line(0.5, 1000), planner(l, (0.2, 0.3)));
    let error = (got.summary.duration - want).abs() / want;
    eprintln!(
        "triangle: {} s vs {want} s ({error:e})",
        got.summary.duration
    );
    assert!(error <= 1e-6, "{} vs {want}", got.summary.duration);
}

#[test]
fn a_spin_in_place_under_angular_velocity_and_acceleration_is_the_trapezoid() {
    let (turn, w, alpha) = (2.0 * std::f64::consts::PI, 2.0, 3.0);
    let poses: Vec<[f64; 3]> = (0..=3000)
        .map(|k| [0.0, 0.0, k as f64 * turn / 3000.0])
        .collect();
    let l = limits(Some(1.0), Some(1.0), Some(w), Some(alpha));
    let got = run(&poses, planner(l, (0.0, 0.0)));
    let want = trapezoid(turn, w, alpha, (0.0, 0.0));
    let error = (got.summary.duration - want).abs() / want;
    eprintln!("spin: {} s vs {want} s ({error:e})", got.summary.duration);
    assert!(error <= 1e-6, "{} vs {want}", got.summary.duration);
    let worst = worst_ratios(&got.rows, &l);
    assert!(
        worst[2] <= 1.0 + 1e-9 && worst[3] <= 1.0 + 1e-9,
        "{worst:?}"
    );
    // A speed at an end that only turns is refused.
    let e = retime_states(&far_kiwi(), &states(&poses), false, planner(l, (0.0, 0.5))).unwrap_err();
    assert!(
        e.to_string().contains("only turns in place at its end"),
        "{e}"
    );
}

#[test]
fn a_zone_lowers_the_speed_on_its_stretch_of_a_line() {
    let (v, a, slow) = (2.0, 2.0, 0.5);
    let mut options = planner(limits(Some(v), Some(a), None, None), (0.0, 0.0));
    // Samples 1000 to 2000 of 3000: from 1 m to 2 m.
    options.zones = vec![LimitZone {
        from: 1000,
        to: 2000,
        limits: limits(Some(slow), Some(a), None, None),
    }];
    let got = run(&line(3.0, 3000), options);
    let want = 2.0 * trapezoid(1.0, v, a, (0.0, slow)) + 1.0 / slow;
    let error = (got.summary.duration - want).abs() / want;
    eprintln!("zone: {} s vs {want} s ({error:e})", got.summary.duration);
    assert!(error <= 1e-6, "{} vs {want}", got.summary.duration);
    for r in &got.rows {
        if (1.0..=2.0).contains(&r.pose.0[0]) {
            assert!(r.vel.0[0] <= slow * (1.0 + 1e-9), "{r:?}");
        }
    }
    // A zone past the path's end, or backwards, is refused by its index.
    for (from, to) in [(2000, 3001), (2000, 1000)] {
        let mut options = planner(limits(Some(v), Some(a), None, None), (0.0, 0.0));
        options.zones = vec![LimitZone {
            from,
            to,
            limits: limits(Some(slow), None, None, None),
        }];
        let e = retime_states(&far_kiwi(), &states(&line(3.0, 3000)), false, options).unwrap_err();
        assert!(
            e.to_string().contains(&format!(
                "limit zone 0 (samples {from} to {to}) is not a stretch of the path's 3001 samples"
            )),
            "{e}"
        );
    }
}

#[test]
fn tighter_planner_limits_are_never_faster_and_the_rows_keep_them() {
    // A figure eight turning as it goes, on a robot whose wheel limits bind too.
    let poses: Vec<[f64; 3]> = (0..=400)
        .map(|k| {
            let s = k as f64 / 400.0 * std::f64::consts::TAU;
            [1.5 * s.sin(), 0.75 * (2.0 * s).sin(), 3.0 * s]
        })
        .collect();
    let (yaml, _) = kiwi_robot(", max_speed: 60, max_torque: 1.5");
    let robot = Robot::from_yaml(&yaml).unwrap();
    let base = limits(Some(1.6), Some(3.0), Some(2.5), Some(6.0));
    let time = |l: PlannerLimits, rate: Option<f64>| {
        let options = RetimeOptions {
            planner: l,
            rate,
            ..RetimeOptions::default()
        };
        let r = retime_states(&robot, &states(&poses), false, options).unwrap();
        let worst = worst_ratios(&r.rows, &l);
        // On a curve the rows between grid points read the spline's own q′ and q″, the
        // profile's at the points: a few parts in a million.
        eprintln!("rows at {rate:?}: worst ratios {worst:?}");
        assert!(worst.iter().all(|&w| w <= 1.0 + 1e-5), "{l:?}: {worst:?}");
        r.summary.duration
    };
    let d0 = time(base, None);
    let _ = time(base, Some(100.0));
    let tighter = [
        PlannerLimits {
            max_velocity: Some(1.2),
            ..base
        },
        PlannerLimits {
            max_acceleration: Some(1.5),
            ..base
        },
        PlannerLimits {
            max_angular_velocity: Some(1.5),
            ..base
        },
        PlannerLimits {
            max_angular_acceleration: Some(1.0),
            ..base
        },
    ];
    for l in tighter {
        let d = time(l, None);
        eprintln!("{l:?}: {d} s vs {d0} s");
        // Each binds on this path: tightening it costs time.
        assert!(d > d0 * (1.0 + 1e-3), "{l:?}: {d} vs {d0}");
    }
    // No planner limit at all is never slower than some.
    let free = time(PlannerLimits::default(), None);
    assert!(free <= d0 * (1.0 + 1e-9), "{free} vs {d0}");
}

#[test]
fn the_defaults_write_what_retime_wrote_and_emit_twist_adds_the_models_columns() {
    let (yaml, _) = kiwi_robot(", max_speed: 60, max_torque: 0.4");
    let robot = Robot::from_yaml(&yaml).unwrap();
    let mut csv = String::from("t,x,y,phi\n");
    for k in 0..=200 {
        csv += &format!("{},{},0,0\n", k as f64 * 0.01, k as f64 * 0.01);
    }
    let mut plain = Vec::new();
    retime(&robot, csv.as_bytes(), &mut plain, RetimeOptions::default()).unwrap();
    let mut twist = Vec::new();
    let options = RetimeOptions {
        emit_twist: true,
        ..RetimeOptions::default()
    };
    let summary = retime(&robot, csv.as_bytes(), &mut twist, options).unwrap();
    let (plain, twist) = (
        String::from_utf8(plain).unwrap(),
        String::from_utf8(twist).unwrap(),
    );
    assert!(
        twist.starts_with("t,x,y,phi,vx,vy,omega,ax,ay,alpha\n"),
        "{twist}"
    );
    assert_eq!(summary.input_duration, Some(2.0));
    // The same t, x, y, phi in front of the twist.
    for (p, t) in plain.lines().zip(twist.lines()).skip(1) {
        let t: Vec<&str> = t.split(',').collect();
        assert_eq!(p, t[..4].join(","));
        assert_eq!(t.len(), 10);
    }
}

#[test]
fn end_speeds_the_limits_do_not_allow_are_refused_by_name() {
    let l = limits(Some(1.0), Some(1.0), None, None);
    let robot = far_kiwi();
    let e = retime_states(
        &robot,
        &states(&line(1.0, 100)),
        false,
        planner(l, (0.0, 2.0)),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("RetimeOptions::end_speed 2 m/s is more than"),
        "{e}"
    );
    // Reachable as a speed, not from rest over 0.1 m at 1 m/s².
    let e = retime_states(
        &robot,
        &states(&line(0.1, 100)),
        false,
        planner(l, (0.0, 0.9)),
    )
    .unwrap_err();
    assert!(e.to_string().contains("cannot be reached"), "{e}");
    // A start speed the path cannot slow down from in 0.1 m at 1 m/s².
    let l3 = limits(Some(3.0), Some(1.0), None, None);
    let e = retime_states(
        &robot,
        &states(&line(0.1, 100)),
        false,
        planner(l3, (2.0, 0.0)),
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .contains("RetimeOptions::start_speed 2 m/s: no timing"),
        "{e}"
    );
    let bad = RetimeOptions {
        planner: limits(Some(-1.0), None, None, None),
        ..RetimeOptions::default()
    };
    let e = retime_states(&robot, &states(&line(1.0, 100)), false, bad).unwrap_err();
    assert!(e.to_string().contains("PlannerLimits::max_velocity"), "{e}");
}

#[test]
fn the_command_line_takes_the_planner_limits_in_the_heading_unit() {
    let dir = tempfile::tempdir().unwrap();
    let robot = dir.path().join("far.yaml");
    let (yaml, _) = kiwi_robot(", max_speed: 1000, max_torque: 1000");
    std::fs::write(&robot, yaml).unwrap();
    let mut csv = String::from("t,x,y,phi\n");
    for k in 0..=300 {
        csv += &format!(
            "{},{},0,{}\n",
            k as f64 * 0.01,
            k as f64 * 0.01,
            k as f64 * 0.3
        );
    }
    let path = dir.path().join("line.csv");
    std::fs::write(&path, csv).unwrap();
    let (r, p) = (robot.to_str().unwrap(), path.to_str().unwrap());
    let out = omnidrive(
        dir.path(),
        &[
            "retime",
            "-r",
            r,
            p,
            "--heading-unit",
            "deg",
            "--max-velocity",
            "2",
            "--max-angular-velocity",
            "45",
            "--max-acceleration",
            "4",
            "--emit",
            "twist",
            "--margin",
            "0",
        ],
        None,
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("max angular velocity"), "{stderr}");
    // 90° over the path at 45°/s at most: 2 s, and the acceleration's ends.
    let text = String::from_utf8(out.stdout).unwrap();
    let last = text.lines().last().unwrap();
    let t: f64 = last.split(',').next().unwrap().parse().unwrap();
    assert!(t > 2.0 && t < 2.6, "{t}");
    for row in text.lines().skip(1) {
        let omega: f64 = row.split(',').nth(6).unwrap().parse().unwrap();
        assert!(omega.abs() <= 45f64.to_radians() * (1.0 + 1e-9), "{row}");
    }
    let bad = omnidrive(
        dir.path(),
        &["retime", "-r", r, p, "--max-acceleration", "-1"],
        None,
    );
    assert_eq!(bad.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&bad.stderr);
    assert!(stderr.contains("--max-acceleration"), "{stderr}");
    let bad = omnidrive(
        dir.path(),
        &["retime", "-r", r, p, "--end-speed", "-1"],
        None,
    );
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--end-speed"));
}

/// The far kiwi's YAML with `limits` on every wheel.
fn kiwi_robot(limits: &str) -> (String, ()) {
    let wheels: String = [90.0f64, 210.0, 330.0]
        .iter()
        .map(|deg| {
            let a = deg.to_radians();
            format!(
                "  - {{radius: 0.05, position: [{:?}, {:?}], direction: {:?}{limits}}}\n",
                0.2 * a.cos(),
                0.2 * a.sin(),
                a + std::f64::consts::FRAC_PI_2
            )
        })
        .collect();
    (
        format!("model: general\nmass: 10\ninertia: 0.2\nwheels:\n{wheels}"),
        (),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// On a curve that turns as it goes, with the wheels' limits binding too: tightening any
    /// one planner limit never makes the timing faster, and the rows keep every limit.
    #[test]
    fn tightening_any_planner_limit_is_never_faster(
        v in 0.8f64..2.5,
        a in 1.0f64..5.0,
        w in 1.0f64..4.0,
        alpha in 2.0f64..10.0,
        which in 0usize..4,
        by in 0.3f64..0.95,
        bend in 0.2f64..1.0,
        ends in (0.0f64..0.4, 0.0f64..0.4),
    ) {
        let poses: Vec<[f64; 3]> = (0..=300)
            .map(|k| {
                let s = k as f64 / 300.0;
                [2.0 * s, bend * (3.0 * s).sin(), 1.5 * s]
            })
            .collect();
        let (yaml, _) = kiwi_robot(", max_speed: 60, max_torque: 1.5");
        let robot = Robot::from_yaml(&yaml).unwrap();
        let loose = limits(Some(v), Some(a), Some(w), Some(alpha));
        let mut tight = loose;
        let field = [
            &mut tight.max_velocity,
            &mut tight.max_acceleration,
            &mut tight.max_angular_velocity,
            &mut tight.max_angular_acceleration,
        ]
        .into_iter()
        .nth(which)
        .unwrap();
        *field = field.map(|x| x * by);
        let time = |l: PlannerLimits| {
            let options = RetimeOptions {
                planner: l,
                start_speed: ends.0,
                end_speed: ends.1,
                ..RetimeOptions::default()
            };
            retime_states(&robot, &states(&poses), false, options).map(|r| {
                let worst = worst_ratios(&r.rows, &l);
                (r.summary.duration, worst)
            })
        };
        // An end speed a tighter limit cannot keep is refused, not timed.
        let Ok((loose_d, loose_w)) = time(loose) else { return Ok(()) };
        prop_assert!(loose_w.iter().all(|&r| r <= 1.0 + 1e-5), "{:?}", loose_w);
        if let Ok((tight_d, tight_w)) = time(tight) {
            prop_assert!(tight_w.iter().all(|&r| r <= 1.0 + 1e-5), "{:?}", tight_w);
            prop_assert!(tight_d >= loose_d * (1.0 - 1e-9), "{} < {}", tight_d, loose_d);
        }
    }
}

/// The largest of each planner limit over a PathPlanner fixture's points, as PathPlannerLib
/// gave them (its companion CSV: max_velocity, max_acceleration, max_angular_velocity,
/// max_angular_acceleration in SI, and `unlimited`): [v, a, ω, α], ∞ where a point has none.
fn fixture_limits(csv: &str) -> [f64; 4] {
    let mut most = [0.0f64; 4];
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("a header").split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let columns = [
        "max_velocity",
        "max_acceleration",
        "max_angular_velocity",
        "max_angular_acceleration",
    ]
    .map(column);
    let unlimited = column("unlimited");
    for line in lines {
        let fields: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        for (m, &c) in most.iter_mut().zip(&columns) {
            let v = if fields[unlimited] != 0.0 {
                f64::INFINITY
            } else {
                fields[c]
            };
            *m = m.max(v);
        }
    }
    most
}

/// Every committed PathPlanner fixture, retimed under its own constraints for the FRC mecanum
/// robot and the omni base on DC motors (with motors the passes find the accelerations that
/// arrive at a point by steps, and a point-towards zone makes the heading's acceleration a
/// near cap on the speed there, steeper than the steps follow): retime succeeds (it fails
/// where its own profile breaks a planner limit at either end of an interval), `check` passes
/// what it wrote, and the model's motion at every row keeps the largest of the path's limits.
#[test]
fn every_pathplanner_fixture_retimes_under_its_own_constraints_and_passes_check() {
    let dir = tempfile::tempdir().unwrap();
    let fixtures = root().join("tests/data/pathplanner");
    let mut paths: Vec<_> = std::fs::read_dir(&fixtures)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "path"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 7, "{paths:?}");
    for robot in ["robots/mecanum_frc.yaml", "robots/omni4_dc.yaml"] {
        let robot = root().join(robot).display().to_string();
        for path in &paths {
            let name = path.display().to_string();
            let args = [
                "retime", "-r", &robot, &name, "--emit", "twist", "-o", "out.csv",
            ];
            let retimed = omnidrive(dir.path(), &args, None);
            let stderr = text(&retimed.stderr);
            assert!(retimed.status.success(), "{robot} {name}: {stderr}");
            let checked = omnidrive(dir.path(), &["check", "-r", &robot, "out.csv"], None);
            assert!(
                checked.status.success(),
                "{robot} {name}: {}",
                text(&checked.stderr)
            );
            let most =
                fixture_limits(&std::fs::read_to_string(path.with_extension("csv")).unwrap());
            let out = std::fs::read_to_string(dir.path().join("out.csv")).unwrap();
            let (_, rows) = parse_csv(&out);
            assert!(rows.len() > 10, "{robot} {name}");
            for r in &rows {
                let (speed, w) = (r[4].hypot(r[5]), r[6].abs());
                let tangential = if speed > 0.0 {
                    (r[4] * r[7] + r[5] * r[8]) / speed
                } else {
                    0.0
                };
                let values = [speed, tangential.abs(), w, r[9].abs()];
                for (v, m) in values.iter().zip(most) {
                    assert!(
                        *v <= m * (1.0 + 1e-9),
                        "{robot} {name} at t = {}: {v} > {m}",
                        r[0]
                    );
                }
            }
        }
    }
}
