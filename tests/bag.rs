//! ROS 2 bags read and written by the library (issue 23): the fixtures under tests/data/bags
//! were written by real writers (scripts/bag_fixture.py: Foxglove's `mcap` with
//! mcap-ros2-support, and rosbags); omni3_truth.csv holds every number they wrote, so every
//! value read here is checked against the script's numbers, never against our own reading.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};

use omnidrive::Error;
use omnidrive::error::{BagError, BagProblem};
use omnidrive::log::bag::{Bag, JointRow, OdomRow, write_joint_states, write_odometry};
use omnidrive::log::{Series, Stamp, Want};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/bags")
        .join(name)
}

/// One row of omni3_truth.csv.
#[derive(Debug, Clone)]
struct Truth {
    header: i64,
    log: i64,
    v: Vec<f64>,
}

/// omni3_truth.csv by topic, in file order.
fn truth() -> BTreeMap<String, Vec<Truth>> {
    let text = std::fs::read_to_string(data("omni3_truth.csv")).unwrap();
    let mut out: BTreeMap<String, Vec<Truth>> = BTreeMap::new();
    for line in text.lines().skip(2) {
        let cells: Vec<&str> = line.split(',').collect();
        out.entry(cells[0].to_string()).or_default().push(Truth {
            header: cells[1].parse().unwrap(),
            log: cells[2].parse().unwrap(),
            v: cells[3..]
                .iter()
                .filter(|c| !c.is_empty())
                .map(|c| c.parse().unwrap())
                .collect(),
        });
    }
    out
}

fn column(rows: &[Truth], i: usize) -> Vec<f64> {
    rows.iter().map(|r| r.v[i]).collect()
}

fn bag_error(e: Error) -> BagError {
    match e {
        Error::Bag(b) => b,
        other => panic!("not a bag error: {other}"),
    }
}

fn series(bag: &Bag, wants: &[(&str, &str)], stamp: Stamp) -> Vec<Series> {
    let wants: Vec<Want> = wants.iter().map(|(o, s)| Want::new(*o, *s)).collect();
    bag.series(&wants, stamp).unwrap()
}

#[test]
fn inventory_of_the_fixture() {
    let truth = truth();
    for name in ["omni3.mcap", "omni3_lz4.mcap", "omni3"] {
        let bag = Bag::open(&data(name)).unwrap();
        assert!(bag.damage().is_empty());
        let inv = bag.inventory().unwrap();
        assert_eq!(inv.kind, "ROS 2 bag");
        let mut items: Vec<_> = inv
            .items
            .iter()
            .map(|i| (i.name.as_str(), i.kind.as_str(), i.count))
            .collect();
        items.sort();
        assert_eq!(
            items,
            [
                ("/chatter", "std_msgs/msg/String", 1),
                ("/cmd_vel", "geometry_msgs/msg/Twist", 201),
                ("/imu/data", "sensor_msgs/msg/Imu", 800),
                ("/joint_states", "sensor_msgs/msg/JointState", 401),
                ("/odom", "nav_msgs/msg/Odometry", 201),
                ("/plan", "nav_msgs/msg/Path", 2),
            ],
            "{name}"
        );
        for item in &inv.items {
            if let Some(rows) = truth.get(&item.name)
                && item.name != "/plan"
            {
                let first = rows.first().unwrap().log;
                let last = rows.last().unwrap().log;
                assert_eq!(item.span, Some((first, last)), "{name} {}", item.name);
            }
        }
    }
}

#[test]
fn joint_states_by_joint_name() {
    let truth = truth();
    let rows = &truth["/joint_states"];
    for name in ["omni3.mcap", "omni3_lz4.mcap", "omni3"] {
        let bag = Bag::open(&data(name)).unwrap();
        let got = series(
            &bag,
            &[
                ("pos_1", "/joint_states.wheel_1_joint"),
                ("pos_3", "/joint_states.wheel_3_joint"),
                ("omega_2", "/joint_states.wheel_2_joint"),
                ("w3", "/joint_states.wheel_3_joint.velocity"),
            ],
            Stamp::Header,
        );
        let header: Vec<i64> = rows.iter().map(|r| r.header).collect();
        for s in &got {
            assert_eq!(s.times, header, "{name}");
        }
        assert_eq!(got[0].values, column(rows, 0));
        assert_eq!(got[1].values, column(rows, 2));
        assert_eq!(got[2].values, column(rows, 4));
        assert_eq!(got[3].values, column(rows, 5));
        assert_eq!(got[0].ours, "pos_1");
        assert_eq!(got[0].signal, "/joint_states.wheel_1_joint");
    }
}

#[test]
fn default_fields_and_paths_of_odometry() {
    let truth = truth();
    let rows = &truth["/odom"];
    let bag = Bag::open(&data("omni3.mcap")).unwrap();
    let got = series(
        &bag,
        &[
            ("x", "/odom"),
            ("y", "/odom"),
            ("phi", "/odom"),
            ("vx_body", "/odom"),
            ("vy_body", "/odom"),
            ("omega", "/odom"),
            ("a", "/odom.pose.pose.position.x"),
            ("b", "/odom.twist.twist.angular.z"),
        ],
        Stamp::Header,
    );
    for (i, s) in got.iter().take(6).enumerate() {
        if i == 2 {
            // The yaw comes back through a quaternion: within rounding.
            for (a, b) in s.values.iter().zip(column(rows, 2)) {
                assert!((a - b).abs() < 1e-15, "{a} {b}");
            }
        } else {
            assert_eq!(s.values, column(rows, i), "{}", s.ours);
        }
    }
    assert_eq!(got[6].values, column(rows, 0));
    assert_eq!(got[7].values, column(rows, 5));
}

#[test]
fn imu_yaw_and_header_or_log_time() {
    let truth = truth();
    let rows = &truth["/imu/data"];
    let bag = Bag::open(&data("omni3.mcap")).unwrap();
    let header = series(&bag, &[("gyro", "/imu/data")], Stamp::Header);
    let log = series(&bag, &[("gyro", "/imu/data")], Stamp::Log);
    assert_eq!(
        header[0].times,
        rows.iter().map(|r| r.header).collect::<Vec<_>>()
    );
    assert_eq!(log[0].times, rows.iter().map(|r| r.log).collect::<Vec<_>>());
    assert_ne!(header[0].times, log[0].times);
    assert_eq!(header[0].values, log[0].values);
    for (a, b) in header[0].values.iter().zip(column(rows, 0)) {
        assert!((a - b).abs() < 1e-15, "{a} {b}");
    }
    assert_eq!(
        series(
            &bag,
            &[("w", "/imu/data.angular_velocity.z")],
            Stamp::Header
        )[0]
        .values,
        column(rows, 1)
    );
    // A Twist has no header: its log time either way.
    let cmd = series(&bag, &[("omega", "/cmd_vel")], Stamp::Header);
    let rows = &truth["/cmd_vel"];
    assert_eq!(cmd[0].times, rows.iter().map(|r| r.log).collect::<Vec<_>>());
    assert_eq!(cmd[0].values, column(rows, 2));
}
