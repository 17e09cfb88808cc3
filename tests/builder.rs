//! `Robot::builder()…build()`: the same robot as the shipped robot files, the same errors as
//! the robot file's keys give, and matrices that agree with the wheels they were built from.

mod common;

use common::*;
use omnidrive::convert::Emit;
use omnidrive::model::{AngleUnit, ModelKind, MotorSpec, RobotBuilder, WheelSpec};
use omnidrive::{Convention, Converter, Options, Robot};
use proptest::prelude::*;

/// `robots/kiwi.yaml`, key by key.
fn kiwi_builder() -> RobotBuilder {
    let wheel = |name: &str, theta: f64, alpha: f64| {
        WheelSpec::omni(0.05, 0.19, alpha, theta)
            .name(name)
            .inertia(2.0e-4)
    };
    Robot::builder(ModelKind::Omni)
        .name("kiwi")
        .angle_unit(AngleUnit::Deg)
        .mass(8.5)
        .rolling_resistance(0.0012)
        .motor(
            MotorSpec::new("neo550")
                .gear_ratio(20.0)
                .efficiency(0.85)
                .current_limit(20.0),
        )
        .battery(12.0)
        .wheel_friction(0.8)
        .wheel(wheel("front", -90.0, 0.0))
        .wheel(wheel("rear_left", 30.0, 120.0))
        .wheel(wheel("rear_right", 150.0, 240.0))
}

/// `robots/mecanum.yaml`, key by key.
fn mecanum_builder() -> RobotBuilder {
    let wheel = |name: &str, alpha: f64, delta: f64| {
        WheelSpec::roller_wheel(0.0485, 0.262488, alpha, delta)
            .name(name)
            .inertia(4.0e-4)
    };
    Robot::builder(ModelKind::Roller)
        .name("mecanum")
        .angle_unit(AngleUnit::Deg)
        .mass(22.0)
        .rolling_resistance(0.002)
        .wheel(wheel("fl", 40.364536, -45.0))
        .wheel(wheel("fr", -40.364536, 45.0))
        .wheel(wheel("rl", 139.635464, 45.0))
        .wheel(wheel("rr", -139.635464, -45.0))
}

fn shipped(name: &str) -> Robot {
    let path = root().join("robots").join(name);
    Robot::from_yaml(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The conversion of a shipped trajectory with every column group the robot allows.
fn convert(robot: &Robot, trajectory: &str, emit: Emit) -> Vec<u8> {
    let path = root()
        .join("trajectories")
        .join(format!("{trajectory}.csv"));
    let input = std::fs::read(path).unwrap();
    let options = Options {
        emit,
        ..Options::default()
    };
    let mut out = Vec::new();
    Converter::new(robot, options)
        .unwrap()
        .run(&input[..], &mut out)
        .unwrap();
    out
}

#[test]
fn the_builder_makes_the_shipped_kiwi_and_mecanum_robots() {
    let every = Emit {
        state: true,
        electrical: true,
        loads: true,
    };
    let no_motors = Emit {
        electrical: false,
        ..every
    };
    for (built, file, emit) in [
        (kiwi_builder().build().unwrap(), "kiwi.yaml", every),
        (
            mecanum_builder().build().unwrap(),
            "mecanum.yaml",
            no_motors,
        ),
    ] {
        let read = shipped(file);
        for convention in [Convention::Corrected, Convention::AsPrinted] {
            assert_eq!(
                built.matrices(convention),
                read.matrices(convention),
                "{file}"
            );
        }
        assert_eq!(built.body(), read.body(), "{file}");
        assert_eq!(built.wheels(), read.wheels(), "{file}");
        assert_eq!(built, read, "{file}");
        for trajectory in TRAJECTORIES {
            let out = convert(&built, trajectory, emit);
            assert!(out.len() > 1000, "{file} {trajectory}: {} bytes", out.len());
            assert!(
                out == convert(&read, trajectory, emit),
                "{file} {trajectory}: the outputs differ"
            );
        }
    }
}

/// The builder's error for `builder` and the file's for `yaml`, which must be the same text.
fn same_error(builder: RobotBuilder, yaml: &str, says: &str) {
    let built = builder.build().unwrap_err().to_string();
    let read = Robot::from_yaml(yaml).unwrap_err().to_string();
    assert_eq!(built, read);
    assert!(built.starts_with(says), "{built}");
}

const KIWI_YAML: &str = "model: omni
angle_unit: deg
wheels:
  - {radius: R0, distance: 0.2, alpha: 90, theta: 0}
  - {radius: 0.05, distance: 0.2, alpha: 210, theta: 120}
  - {radius: 0.05, distance: 0.2, alpha: 330, theta: 240}
";

fn small_kiwi(r0: f64) -> RobotBuilder {
    Robot::builder(ModelKind::Omni)
        .angle_unit(AngleUnit::Deg)
        .wheel(WheelSpec::omni(r0, 0.2, 90.0, 0.0))
        .wheel(WheelSpec::omni(0.05, 0.2, 210.0, 120.0))
        .wheel(WheelSpec::omni(0.05, 0.2, 330.0, 240.0))
}

#[test]
fn builder_errors_name_the_key_as_the_robot_file_does() {
    same_error(
        small_kiwi(-0.05),
        &KIWI_YAML.replace("R0", "-0.05"),
        "wheels[0] ('1').radius: must be > 0, got -0.05",
    );
    let kiwi = KIWI_YAML.replace("R0", "0.05");
    same_error(
        small_kiwi(0.05).mass(-1.0),
        &format!("{kiwi}mass: -1\n"),
        "mass: must be ≥ 0, got -1",
    );
    same_error(
        small_kiwi(0.05).mass(10.0).wheel_friction(0.0),
        &format!("{kiwi}mass: 10\nwheel_friction: 0\n"),
        "wheel_friction: must be a number > 0, got 0 (μ = 0",
    );
    same_error(
        small_kiwi(0.05).battery(12.0),
        &format!("{kiwi}battery: 12\n"),
        "battery: given, but no wheel has a `motor`",
    );
    same_error(
        small_kiwi(0.05).inertia(0.1),
        &format!("{kiwi}inertia: 0.1\n"),
        "inertia: given without `mass`",
    );
    same_error(
        small_kiwi(0.05).mass(10.0).motor(MotorSpec::new("cim")),
        &format!("{kiwi}mass: 10\nmotor: {{type: cim}}\n"),
        "motor.gear_ratio: ",
    );
    // A key of another dialect.
    let mut foreign = WheelSpec::omni(0.05, 0.2, 90.0, 0.0);
    foreign.position = Some([0.2, 0.0]);
    let wheels = small_kiwi(0.05).spec().wheels[1..].to_vec();
    let builder = wheels.into_iter().fold(
        Robot::builder(ModelKind::Omni)
            .angle_unit(AngleUnit::Deg)
            .wheel(foreign),
        |b, w| b.wheel(w),
    );
    same_error(
        builder,
        &KIWI_YAML.replace("R0", "0.05, position: [0.2, 0]"),
        "wheels[0] ('1').position: not a key of model omni (it needs distance, alpha, theta)",
    );
    let two = small_kiwi(0.05).spec().wheels[..2].to_vec();
    let mut builder = Robot::builder(ModelKind::Omni);
    for w in two {
        builder = builder.wheel(w);
    }
    let err = builder.build().unwrap_err().to_string();
    assert!(
        err.contains("needs at least 3 wheels, the file has 2"),
        "{err}"
    );
}

#[test]
fn a_chassis_dialect_builds_from_its_dimensions() {
    let built = Robot::builder(ModelKind::Mecanum)
        .wheelbase(0.4)
        .track(0.34)
        .radius(0.05)
        .build()
        .unwrap();
    let read =
        Robot::from_yaml("model: mecanum\nwheelbase: 0.4\ntrack: 0.34\nradius: 0.05\n").unwrap();
    assert_eq!(built, read);
    let names: Vec<_> = built.wheels().iter().map(|w| w.name.as_str()).collect();
    assert_eq!(names, ["fl", "fr", "rl", "rr"]);
    same_error(
        Robot::builder(ModelKind::OmniRing)
            .wheel_count(2.5)
            .robot_radius(0.2)
            .radius(0.05),
        "model: omni_ring\nwheel_count: 2.5\nrobot_radius: 0.2\nradius: 0.05\n",
        "wheel_count: must be a whole number from 3 to 1000, got 2.5",
    );
}

fn builder_of(wheels: &[GenWheel]) -> RobotBuilder {
    wheels
        .iter()
        .fold(Robot::builder(ModelKind::General), |b, w| {
            let mut spec = WheelSpec::general(w.radius, w.position, w.direction).roller(w.roller);
            if w.inertia > 0.0 {
                spec = spec.inertia(w.inertia);
            }
            b.wheel(spec)
        })
}

proptest! {
    /// Any robot the builder makes has the wheels it was given, and each row of its J₀ is
    /// the one no-slip condition of its wheel: the contact point's velocity less the wheel's
    /// rolling r·ω along its direction has no part along the roller axis. It is also the
    /// robot the same keys in a file make, or both are refused with one message.
    #[test]
    fn a_built_robots_j0_is_the_no_slip_condition_of_its_wheels(
        wheels in wheels_strategy(),
        twist in prop::array::uniform3(-3.0..3.0f64),
    ) {
        let built = builder_of(&wheels).build();
        let read = Robot::from_yaml(&general_yaml(&wheels, None));
        match (&built, &read) {
            (Ok(b), Ok(r)) => prop_assert_eq!(b, r),
            (Err(b), Err(r)) => prop_assert_eq!(b.to_string(), r.to_string()),
            _ => prop_assert!(false, "builder {built:?}, file {read:?}"),
        }
        prop_assume!(built.is_ok(), "unusable robot");
        let robot = built.unwrap();
        let j0 = &robot.matrices(Convention::Corrected).j0;
        prop_assert_eq!(j0.len(), wheels.len());
        for ((w, given), row) in robot.wheels().iter().zip(&wheels).zip(j0) {
            prop_assert_eq!(w.position, given.position);
            prop_assert_eq!(w.radius, given.radius);
            prop_assert_eq!((w.direction, w.roller), (given.direction, given.roller));
            let [u, v, spin] = twist;
            let omega = row[0] * u + row[1] * v + row[2] * spin;
            let [px, py] = w.position;
            let rolling = [w.direction.cos(), w.direction.sin()];
            let axis = [(w.direction + w.roller).cos(), (w.direction + w.roller).sin()];
            let slip = [
                u - spin * py - w.radius * omega * rolling[0],
                v + spin * px - w.radius * omega * rolling[1],
            ];
            let along = slip[0] * axis[0] + slip[1] * axis[1];
            let scale = 1.0 + u.abs() + v.abs() + spin.abs() + (w.radius * omega).abs();
            prop_assert!(along.abs() <= 1e-12 * scale, "slip {along} along the roller axis");
        }
    }
}

/// A built `Motor` goes on a robot as the file's motor does: the kiwi with its NEO 550 built by
/// `Motor::preset` is the shipped kiwi, and a custom motor survives the way through the file
/// schema unchanged (`Motor` → `MotorSpec` → the validator → the same `Motor`).
#[test]
fn a_built_motor_goes_on_a_robot_as_the_files_motor() {
    use omnidrive::model::Motor;
    use omnidrive::model::motor::Datasheet;
    let neo550 = Motor::preset("neo550")
        .unwrap()
        .gear_ratio(20.0)
        .efficiency(0.85)
        .current_limit(20.0)
        .build()
        .unwrap();
    let built = kiwi_builder().motor(neo550).build().unwrap();
    assert_eq!(built, shipped("kiwi.yaml"));

    let sheet = Datasheet {
        nominal_voltage: 12.0,
        stall_torque: 3.1,
        stall_current: 180.0,
        free_current: 2.2,
        free_speed_rpm: 6100.0,
    };
    let custom = Motor::builder(sheet)
        .count(2)
        .gear_ratio(8.45)
        .efficiency(0.9)
        .current_limit(35.0)
        .build()
        .unwrap();
    let robot = kiwi_builder().motor(custom.clone()).build().unwrap();
    for w in robot.wheels() {
        assert_eq!(w.motor.as_ref(), Some(&custom), "{}", w.name);
    }
    assert_eq!(robot.battery_for(0), Some(12.0));
    assert_eq!(
        robot.battery_for(robot.wheels().len()),
        None,
        "no such wheel"
    );
    // And it is validated there once more: a wheel's own custom motor with a bad ratio is
    // refused by the same key as in a file.
    let mut spec = omnidrive::model::MotorSpec::from(&custom);
    spec.gear_ratio = Some(-1.0);
    let err = kiwi_builder().motor(spec).build().unwrap_err().to_string();
    assert!(err.contains("motor.gear_ratio"), "{err}");
}
