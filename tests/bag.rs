//! ROS 2 bags read and written by the library (issue 23): the fixtures under tests/data/bags
//! were written by real writers (scripts/bag_fixture.py: Foxglove's `mcap` with
//! mcap-ros2-support, and rosbags); omni3_truth.csv holds every number they wrote, so every
//! value read here is checked against the script's numbers, never against our own reading.

use std::collections::BTreeMap;
use std::io::Cursor;
use std::path::{Path, PathBuf};

#[path = "common/mcap_writer.rs"]
mod mcap_writer;

use mcap_writer::chunk_starts;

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
        Error::Bag(b) => *b,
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
        // A joint's name alone is a joint of the bag's one JointState topic.
        let short = series(&bag, &[("omega_2", "wheel_2_joint")], Stamp::Log);
        assert_eq!(short[0].values, column(rows, 4));
        assert_eq!(short[0].signal, "/joint_states.wheel_2_joint");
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

#[test]
fn the_last_plan_is_the_trajectory_of_a_path() {
    let truth = truth();
    let rows = &truth["/plan"];
    for name in ["omni3.mcap", "omni3"] {
        let bag = Bag::open(&data(name)).unwrap();
        let t = bag.trajectory("/plan", Stamp::Header).unwrap();
        assert!(!t.timed);
        let names: Vec<&str> = t.series.iter().map(|s| s.ours.as_str()).collect();
        assert_eq!(names, ["x", "y", "phi"]);
        // The second plan (41 poses), not the stale first one (11).
        assert_eq!(t.series[0].times, (0..41).collect::<Vec<i64>>());
        assert_eq!(t.series[0].values, column(rows, 0));
        assert_eq!(t.series[1].values, column(rows, 1));
        for (a, b) in t.series[2].values.iter().zip(column(rows, 2)) {
            assert!((a - b).abs() < 1e-15, "{a} {b}");
        }
    }
}

#[test]
fn trajectories_of_odometry_and_twist() {
    let truth = truth();
    let bag = Bag::open(&data("omni3.mcap")).unwrap();
    let odom = bag.trajectory("/odom", Stamp::Log).unwrap();
    let rows = &truth["/odom"];
    assert!(odom.timed);
    assert_eq!(odom.series[0].ours, "x");
    assert_eq!(odom.series[0].values, column(rows, 0));
    assert_eq!(odom.series[1].values, column(rows, 1));
    assert_eq!(
        odom.series[2].times,
        rows.iter().map(|r| r.log).collect::<Vec<_>>()
    );
    let cmd = bag.trajectory("/cmd_vel", Stamp::Header).unwrap();
    let rows = &truth["/cmd_vel"];
    let names: Vec<&str> = cmd.series.iter().map(|s| s.ours.as_str()).collect();
    assert_eq!(names, ["vx_body", "vy_body", "omega"]);
    for (i, s) in cmd.series.iter().enumerate() {
        assert_eq!(s.values, column(rows, i));
    }
    let e = bag_error(bag.trajectory("/joint_states", Stamp::Header).unwrap_err());
    assert!(matches!(e.problem, BagProblem::WrongType { .. }), "{e}");
}

/// A want that fails, as its error.
fn fails(bag: &Bag, ours: &str, signal: &str) -> BagError {
    bag_error(
        bag.series(&[Want::new(ours, signal)], Stamp::Header)
            .unwrap_err(),
    )
}

#[test]
fn absent_topics_joints_fields_and_unknown_types_are_named() {
    let bag = Bag::open(&data("omni3.mcap")).unwrap();
    let e = fails(&bag, "x", "/odometry");
    assert_eq!(e.topic.as_deref(), Some("/odometry"));
    match &e.problem {
        BagProblem::TopicAbsent { present } => {
            assert!(present.contains(&"/odom".to_string()), "{e}");
            assert_eq!(present.len(), 6);
        }
        _ => panic!("{e}"),
    }
    let e = fails(&bag, "pos_1", "/joint_states.wheel_9_joint");
    assert_eq!(e.message, Some(0));
    assert_eq!(
        e.problem,
        BagProblem::JointAbsent {
            joint: "wheel_9_joint".into(),
            present: vec![
                "wheel_1_joint".into(),
                "wheel_2_joint".into(),
                "wheel_3_joint".into()
            ],
        }
    );
    let e = fails(&bag, "x", "/plan");
    assert_eq!(e.problem, BagProblem::PathAsColumn);
    // A topic without its slash is not taken for a joint.
    let e = fails(&bag, "x", "odom");
    assert!(matches!(e.problem, BagProblem::TopicAbsent { .. }), "{e}");
    let e = fails(&bag, "x", "/odom.pose.x");
    assert!(
        matches!(&e.problem, BagProblem::FieldAbsent(a) if a.fields.contains(&"pose.pose.position.x".to_string())),
        "{e}"
    );
    let e = fails(&bag, "gyro", "/cmd_vel");
    assert!(
        matches!(&e.problem, BagProblem::FieldAbsent(a) if a.field.is_empty() && a.ours == "gyro"),
        "{e}"
    );
    let e = fails(&bag, "x", "/chatter");
    match &e.problem {
        BagProblem::UnknownType { found, bag_types } => {
            assert_eq!(found, "std_msgs/msg/String");
            assert!(bag_types.contains(&"sensor_msgs/msg/Imu".to_string()));
            assert!(e.to_string().contains("nav_msgs/msg/Path"), "{e}");
        }
        _ => panic!("{e}"),
    }
}

#[test]
fn odd_messages_of_a_real_writer() {
    let bag = Bag::open(&data("odd.mcap")).unwrap();
    // A repeated header stamp, located, with --log-time suggested; the log times are fine.
    let e = fails(&bag, "x", "/odom");
    assert_eq!((e.topic.as_deref(), e.message), (Some("/odom"), Some(3)));
    assert!(matches!(e.problem, BagProblem::StampOrder { previous, stamp } if previous == stamp));
    assert!(e.to_string().contains("--log-time"), "{e}");
    let by_log = bag.series(&[Want::new("x", "/odom")], Stamp::Log).unwrap();
    assert_eq!(by_log[0].values, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
    let e = fails(&bag, "x", "/odom_json");
    assert!(
        matches!(&e.problem, BagProblem::Encoding { found } if found.contains("jsonschema")),
        "{e}"
    );
    let e = fails(&bag, "x", "/short");
    assert_eq!(e.problem, BagProblem::TooShort { length: 20 });
    assert_eq!(e.message, Some(0));
    // Big-endian CDR.
    let be = bag.trajectory("/twist_be", Stamp::Header).unwrap();
    let values: Vec<f64> = be.series.iter().map(|s| s.values[0]).collect();
    assert_eq!(values, [1.25, -0.5, 0.75]);
    assert_eq!(be.series[0].times, [1_000_000_000]);
}

/// `bytes` as a bag file in a fresh temporary folder.
fn temp_bag(bytes: &[u8]) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bag.mcap");
    std::fs::write(&path, bytes).unwrap();
    (dir, path)
}

#[test]
fn a_wrong_magic_is_not_an_mcap_file() {
    let mut bytes = std::fs::read(data("omni3.mcap")).unwrap();
    bytes[1] = b'X';
    let (_dir, path) = temp_bag(&bytes);
    let e = bag_error(Bag::open(&path).unwrap_err());
    assert_eq!(
        e.problem,
        BagProblem::NotMcap {
            found: vec![0x89, b'X', b'C', b'A', b'P', b'0', b'\r', b'\n']
        }
    );
    let (_dir, path) = temp_bag(b"");
    let e = bag_error(Bag::open(&path).unwrap_err());
    assert!(e.to_string().contains("empty"), "{e}");
    let (_dir, path) = temp_bag(b"time,x\n0,1\n");
    assert!(matches!(
        bag_error(Bag::open(&path).unwrap_err()).problem,
        BagProblem::NotMcap { .. }
    ));
}

#[test]
fn a_truncated_bag_ends_at_its_last_whole_chunk_and_says_so() {
    let truth = truth();
    let rows = &truth["/joint_states"];
    let whole = std::fs::read(data("omni3.mcap")).unwrap();
    for cut in [whole.len() / 3, whole.len() * 2 / 3, whole.len() - 3] {
        let (_dir, path) = temp_bag(&whole[..cut]);
        let bag = Bag::open(&path).unwrap();
        let damage = bag.damage();
        assert_eq!(damage.len(), 1);
        match damage[0].problem {
            BagProblem::Truncated { kept, length } => {
                assert_eq!(length, cut as u64);
                assert!(kept <= length && kept > 8, "{}", damage[0]);
            }
            ref p => panic!("{p}"),
        }
        let got = series(
            &bag,
            &[("pos_2", "/joint_states.wheel_2_joint")],
            Stamp::Header,
        );
        let n = got[0].values.len();
        // What is read is what was written, up to a whole chunk: a prefix of the messages.
        assert!(n > 0 && n <= rows.len(), "{n}");
        assert_eq!(got[0].values, column(&rows[..n], 1));
        if cut < whole.len() / 2 {
            assert!(n < rows.len());
        }
        let inv = bag.inventory().unwrap();
        let js = inv
            .items
            .iter()
            .find(|i| i.name == "/joint_states")
            .unwrap();
        assert_eq!(js.count, n as u64);
    }
}

/// A chunk whose compressed bytes are damaged is named by the byte it starts at, read whole
/// (the library) and streamed (the command, exit 2).
#[test]
fn a_damaged_chunk_is_named_by_its_byte() {
    let mut bytes = std::fs::read(data("omni3.mcap")).unwrap();
    let (starts, _) = chunk_starts(&bytes);
    assert!(starts.len() > 10, "{starts:?}");
    let chunk = starts[starts.len() / 2];
    // Past the chunk's header (record header 9, times and sizes 28, codec name 4 + 4, the
    // records' length 8), inside its compressed records.
    for b in &mut bytes[chunk + 60..chunk + 68] {
        *b ^= 0x5a;
    }
    let (_dir, path) = temp_bag(&bytes);
    let at = format!("the record at byte {chunk}:");
    let bag = Bag::open(&path).unwrap();
    let wants = [Want::new("gyro", "/imu/data")];
    let e = bag_error(bag.series(&wants, Stamp::Header).unwrap_err());
    assert_eq!(e.record_at(), Some(chunk as u64), "{e}");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_omnidrive"))
        .args(["odometry", "--robot", "robots/ros_omni3.yaml"])
        .arg(&path)
        .args(["--map", "pos_1=/joint_states.wheel_1_joint,pos_2=/joint_states.wheel_2_joint,pos_3=/joint_states.wheel_3_joint,gyro=/imu/data"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(&at), "{stderr}");
}

#[test]
fn an_unknown_codec_is_named() {
    let mut bytes = std::fs::read(data("omni3.mcap")).unwrap();
    // Every chunk (and chunk index) names its codec: rename zstd to a codec of the same length.
    let mut renamed = 0;
    for i in 0..bytes.len() - 4 {
        if &bytes[i..i + 4] == b"zstd" {
            bytes[i..i + 4].copy_from_slice(b"brot");
            renamed += 1;
        }
    }
    assert!(renamed > 2);
    let (_dir, path) = temp_bag(&bytes);
    let e = match Bag::open(&path) {
        Err(e) => bag_error(e),
        Ok(bag) => fails(&bag, "x", "/odom"),
    };
    assert_eq!(
        e.problem,
        BagProblem::Compression {
            codec: "brot".into()
        }
    );
}

#[test]
fn rosbag2_folders_without_metadata_or_in_sqlite3() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(data("omni3.mcap"), dir.path().join("omni3_0.mcap")).unwrap();
    let e = bag_error(Bag::open(dir.path()).unwrap_err());
    assert_eq!(e.problem, BagProblem::NoMetadata);
    let meta = std::fs::read_to_string(data("omni3/metadata.yaml")).unwrap();
    std::fs::write(
        dir.path().join("metadata.yaml"),
        meta.replace("storage_identifier: mcap", "storage_identifier: sqlite3"),
    )
    .unwrap();
    let e = bag_error(Bag::open(dir.path()).unwrap_err());
    assert_eq!(
        e.problem,
        BagProblem::Storage {
            found: "sqlite3".into()
        }
    );
    assert!(e.to_string().contains("ros2 bag convert"), "{e}");
    // Two files, read in the metadata's order: the same file twice doubles every topic, and a
    // file missing is named.
    std::fs::write(
        dir.path().join("metadata.yaml"),
        meta.replace("  - omni3.mcap\n", "  - omni3_0.mcap\n  - omni3_0.mcap\n"),
    )
    .unwrap();
    let bag = Bag::open(dir.path()).unwrap();
    let inv = bag.inventory().unwrap();
    assert_eq!(
        inv.items.iter().find(|i| i.name == "/odom").unwrap().count,
        402
    );
    std::fs::write(
        dir.path().join("metadata.yaml"),
        meta.replace("  - omni3.mcap\n", "  - gone.mcap\n"),
    )
    .unwrap();
    let e = bag_error(Bag::open(dir.path()).unwrap_err());
    assert_eq!(e.file.as_deref(), Some("gone.mcap"));
    assert!(matches!(e.problem, BagProblem::Io(_)));
}

fn wheels() -> Vec<String> {
    vec!["1".into(), "2".into(), "3".into()]
}

fn joint_rows() -> Vec<JointRow> {
    (0..300)
        .map(|k| {
            let t = 1_700_000_000_000_000_000 + k * 10_000_000;
            let x = k as f64 * 0.37;
            JointRow {
                t,
                velocity: vec![x.sin(), -x.cos() * 1e3, 1.0 / (1.0 + x)],
                effort: vec![0.1 * x, -0.2, f64::MIN_POSITIVE],
            }
        })
        .collect()
}

fn odom_rows() -> Vec<OdomRow> {
    (0..300)
        .map(|k| {
            let x = k as f64 * 0.011;
            OdomRow {
                t: 5_000_000 * k,
                pose: [x.cos() * 3.0, x.sin(), (3.0 * x).sin() * 3.0],
                twist: [0.5 - x, 1.0 / 3.0, -x * x],
            }
        })
        .collect()
}

fn written_joints(rows: &[JointRow]) -> Vec<u8> {
    let mut out = Cursor::new(Vec::new());
    write_joint_states(&mut out, &wheels(), &mut rows.iter().cloned()).unwrap();
    out.into_inner()
}

fn written_odometry(rows: &[OdomRow]) -> Vec<u8> {
    let mut out = Cursor::new(Vec::new());
    write_odometry(&mut out, &mut rows.iter().copied()).unwrap();
    out.into_inner()
}

#[test]
fn joint_states_written_read_back_bit_equal() {
    let rows = joint_rows();
    let bytes = written_joints(&rows);
    assert_eq!(
        bytes,
        written_joints(&rows),
        "the same rows, the same bytes"
    );
    let (_dir, path) = temp_bag(&bytes);
    let bag = Bag::open(&path).unwrap();
    let inv = bag.inventory().unwrap();
    assert_eq!(inv.items.len(), 1);
    assert_eq!(inv.items[0].name, "/omnidrive/wheels");
    assert_eq!(inv.items[0].kind, "sensor_msgs/msg/JointState");
    assert_eq!(inv.items[0].count, 300);
    for stamp in [Stamp::Header, Stamp::Log] {
        let got = series(
            &bag,
            &[
                ("omega_1", "/omnidrive/wheels.1"),
                ("omega_3", "/omnidrive/wheels.3"),
                ("T_2", "/omnidrive/wheels.2.effort"),
                ("T_3", "/omnidrive/wheels.3"),
            ],
            stamp,
        );
        let times: Vec<i64> = rows.iter().map(|r| r.t).collect();
        assert_eq!(got[0].times, times);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        let col = |f: &dyn Fn(&JointRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
        assert_eq!(bits(&got[0].values), bits(&col(&|r| r.velocity[0])));
        assert_eq!(bits(&got[1].values), bits(&col(&|r| r.velocity[2])));
        assert_eq!(bits(&got[2].values), bits(&col(&|r| r.effort[1])));
        assert_eq!(bits(&got[3].values), bits(&col(&|r| r.effort[2])));
    }
    // No positions are written: asking for one names the gap.
    let e = fails(&bag, "pos_1", "/omnidrive/wheels.1");
    assert!(e.to_string().contains("position"), "{e}");
}

#[test]
fn odometry_written_read_back_bit_equal() {
    let rows = odom_rows();
    let bytes = written_odometry(&rows);
    assert_eq!(
        bytes,
        written_odometry(&rows),
        "the same rows, the same bytes"
    );
    let (_dir, path) = temp_bag(&bytes);
    let bag = Bag::open(&path).unwrap();
    let got = series(
        &bag,
        &[
            ("x", "/omnidrive/odom"),
            ("y", "/omnidrive/odom"),
            ("vx_body", "/omnidrive/odom"),
            ("vy_body", "/omnidrive/odom"),
            ("omega", "/omnidrive/odom"),
            ("qz", "/omnidrive/odom.pose.pose.orientation.z"),
            ("qw", "/omnidrive/odom.pose.pose.orientation.w"),
            ("phi", "/omnidrive/odom"),
        ],
        Stamp::Header,
    );
    let col = |f: &dyn Fn(&OdomRow) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
    assert_eq!(got[0].times, rows.iter().map(|r| r.t).collect::<Vec<_>>());
    assert_eq!(got[0].values, col(&|r| r.pose[0]));
    assert_eq!(got[1].values, col(&|r| r.pose[1]));
    assert_eq!(got[2].values, col(&|r| r.twist[0]));
    assert_eq!(got[3].values, col(&|r| r.twist[1]));
    assert_eq!(got[4].values, col(&|r| r.twist[2]));
    assert_eq!(got[5].values, col(&|r| (r.pose[2] / 2.0).sin()));
    assert_eq!(got[6].values, col(&|r| (r.pose[2] / 2.0).cos()));
    for (a, r) in got[7].values.iter().zip(&rows) {
        let want = r.pose[2].sin().atan2(r.pose[2].cos());
        assert!((a - want).abs() < 1e-14, "{a} {want}");
    }
    let traj = bag.trajectory("/omnidrive/odom", Stamp::Log).unwrap();
    assert_eq!(traj.series[0].values, col(&|r| r.pose[0]));
}

#[test]
fn messages_logged_out_of_order_are_sorted_by_log_time() {
    // Rows written in blocks of 50 from the last block to the first: chunks out of order.
    let rows = joint_rows();
    let mut shuffled: Vec<JointRow> = Vec::new();
    for block in rows.chunks(50).rev() {
        shuffled.extend_from_slice(block);
    }
    let (_dir, path) = temp_bag(&written_joints(&shuffled));
    let bag = Bag::open(&path).unwrap();
    for stamp in [Stamp::Header, Stamp::Log] {
        let got = series(&bag, &[("omega_2", "/omnidrive/wheels.2")], stamp);
        assert_eq!(got[0].times, rows.iter().map(|r| r.t).collect::<Vec<_>>());
        assert_eq!(
            got[0].values,
            rows.iter().map(|r| r.velocity[1]).collect::<Vec<_>>()
        );
    }
}

#[test]
fn writing_refuses_rows_that_do_not_fit() {
    let mut out = Cursor::new(Vec::new());
    let bad = JointRow {
        t: 0,
        velocity: vec![1.0, 2.0],
        effort: vec![],
    };
    let e =
        bag_error(write_joint_states(&mut out, &wheels(), &mut std::iter::once(bad)).unwrap_err());
    assert_eq!(e.message, Some(0));
    let mut out = Cursor::new(Vec::new());
    let early = OdomRow {
        t: -1,
        ..OdomRow::default()
    };
    let e = bag_error(write_odometry(&mut out, &mut std::iter::once(early)).unwrap_err());
    assert_eq!(e.topic.as_deref(), Some("/omnidrive/odom"));
}

#[test]
fn no_rows_make_an_empty_but_valid_bag() {
    let (_dir, path) = temp_bag(&written_odometry(&[]));
    let bag = Bag::open(&path).unwrap();
    let inv = bag.inventory().unwrap();
    assert_eq!(inv.items[0].count, 0);
    assert_eq!(inv.items[0].span, None);
    let got = series(&bag, &[("x", "/omnidrive/odom")], Stamp::Header);
    assert!(got[0].times.is_empty() && got[0].values.is_empty());
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
    /// Any finite or not numbers, any increasing times: written, then read through the
    /// container, bit-equal.
    #[test]
    fn any_joint_rows_read_back_bit_equal(
        steps in proptest::collection::vec((1i64..10_000_000_000, proptest::prelude::any::<[f64; 3]>(), proptest::prelude::any::<bool>()), 1..200),
    ) {
        let mut t = 0;
        let rows: Vec<JointRow> = steps
            .iter()
            .map(|(dt, v, effort)| {
                t += dt;
                JointRow { t, velocity: v.to_vec(), effort: if *effort { v.iter().map(|x| -x).collect() } else { vec![] } }
            })
            .collect();
        // A JointState's effort array is empty or full in every message of our writer; ask
        // for efforts only when every row has them.
        let (_dir, path) = temp_bag(&written_joints(&rows));
        let bag = Bag::open(&path).unwrap();
        let got = series(&bag, &[("omega_1", "/omnidrive/wheels.1"), ("omega_3", "/omnidrive/wheels.3")], Stamp::Header);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        proptest::prop_assert_eq!(&got[0].times, &rows.iter().map(|r| r.t).collect::<Vec<_>>());
        proptest::prop_assert_eq!(bits(&got[0].values), bits(&rows.iter().map(|r| r.velocity[0]).collect::<Vec<_>>()));
        proptest::prop_assert_eq!(bits(&got[1].values), bits(&rows.iter().map(|r| r.velocity[2]).collect::<Vec<_>>()));
        if rows.iter().all(|r| !r.effort.is_empty()) {
            let e = series(&bag, &[("T_2", "/omnidrive/wheels.2.effort")], Stamp::Log);
            proptest::prop_assert_eq!(bits(&e[0].values), bits(&rows.iter().map(|r| r.effort[1]).collect::<Vec<_>>()));
        }
    }
}

/// Every read of `path`, for the damage test: errors are fine, panics are not.
fn read_all(path: &Path) -> Result<usize, Error> {
    let bag = Bag::open(path)?;
    let inv = bag.inventory()?;
    let mut n = 0;
    for item in &inv.items {
        let ours = if item.kind.contains("JointState") {
            "pos_1"
        } else {
            "x"
        };
        let signal = if item.kind.contains("JointState") {
            format!("{}.wheel_1_joint", item.name)
        } else {
            item.name.clone()
        };
        match bag.series(&[Want::new(ours, signal)], Stamp::Log) {
            Ok(s) => n += s[0].values.len(),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
        if let Ok(t) = bag.trajectory(&item.name, Stamp::Header) {
            n += t.series.len();
        }
    }
    Ok(n)
}

#[test]
fn damaged_bytes_anywhere_give_errors_never_panics() {
    for name in ["odd.mcap", "omni3_lz4.mcap"] {
        let whole = std::fs::read(data(name)).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bag.mcap");
        let (mut errors, mut cases) = (0, 0);
        let step = whole.len() / 50 + 1;
        for at in (0..whole.len()).step_by(step) {
            for flip in [0xff_u8, 0x01] {
                let mut bytes = whole.clone();
                bytes[at] ^= flip;
                std::fs::write(&path, &bytes).unwrap();
                cases += 1;
                if read_all(&path).is_err() {
                    errors += 1;
                }
            }
        }
        assert!(errors > 0 && errors < cases, "{name}: {errors} of {cases}");
    }
}

/// An Imu that marks its orientation unknown (REP 145: orientation_covariance[0] = −1) gives
/// no heading: asked for one, the reader refuses it, naming the message; its rates stay
/// readable.
#[test]
fn an_imu_without_orientation_gives_no_heading() {
    use omnidrive::log::bag::messages::{Header, Imu, Quaternion, Time, Vector3};
    let imu = |k: i32| Imu {
        header: Header {
            stamp: Time { sec: k, nanosec: 0 },
            frame_id: "imu".into(),
        },
        orientation: Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 0.0,
        },
        orientation_covariance: [-1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        angular_velocity: Vector3 {
            x: 0.0,
            y: 0.0,
            z: 0.25 * k as f64,
        },
        angular_velocity_covariance: [0.0; 9],
        linear_acceleration: Vector3 {
            x: 0.0,
            y: 0.0,
            z: 9.81,
        },
        linear_acceleration_covariance: [0.0; 9],
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("imu.mcap");
    let mut writer = mcap::Writer::new(std::io::BufWriter::new(
        std::fs::File::create(&path).unwrap(),
    ))
    .unwrap();
    let schema = writer
        .add_schema("sensor_msgs/msg/Imu", "ros2msg", b"")
        .unwrap();
    let channel = writer
        .add_channel(schema, "/imu", "cdr", &BTreeMap::new())
        .unwrap();
    for k in 0..3 {
        let mut data = Vec::new();
        omnidrive::log::bag::encode(&imu(k), &mut data).unwrap();
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: k as u32,
            log_time: k as u64 * 1_000_000_000,
            publish_time: k as u64 * 1_000_000_000,
        };
        writer.write_to_known_channel(&header, &data).unwrap();
    }
    writer.finish().unwrap();
    drop(writer);
    let bag = Bag::open(&path).unwrap();
    let e = bag
        .series(&[Want::new("gyro", "/imu")], Stamp::Header)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("message 0") && e.contains("orientation is unknown"),
        "{e}"
    );
    let rates = bag
        .series(
            &[Want::new("omega", "/imu.angular_velocity.z")],
            Stamp::Header,
        )
        .unwrap();
    assert_eq!(rates[0].values, [0.0, 0.25, 0.5]);
}

/// A rosbag2 folder's metadata may name only files inside the folder: `../x.mcap` is not
/// followed out of it.
#[test]
fn a_folders_files_stay_inside_it() {
    let dir = tempfile::tempdir().unwrap();
    let bag = dir.path().join("bag");
    std::fs::create_dir(&bag).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/bags/omni3");
    std::fs::copy(src.join("omni3.mcap"), dir.path().join("omni3.mcap")).unwrap();
    let meta = std::fs::read_to_string(src.join("metadata.yaml")).unwrap();
    let escaped = meta.replace("- omni3.mcap", "- ../omni3.mcap");
    assert_ne!(escaped, meta);
    std::fs::write(bag.join("metadata.yaml"), escaped).unwrap();
    let e = Bag::open(&bag).unwrap_err().to_string();
    assert!(
        e.contains("'../omni3.mcap', which is not a file inside"),
        "{e}"
    );
}
