//! The `.wpilog` reader (issue 23) on a log written by WPILib's own writer
//! (`scripts/wpilog_fixture.py`: tests/data/logs/mecanum.wpilog), checked against what the
//! Python side says it logged (mecanum.expected.json), and on logs built here byte by byte:
//! every refusal with its message, and random logs round-tripping.

use std::collections::BTreeMap;

use omnidrive::error::{Error, WpilogError, WpilogProblem};
use omnidrive::log::{Want, wpilog};
use proptest::prelude::*;
use serde_json::Value;

fn fixture() -> Vec<u8> {
    std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/logs/mecanum.wpilog"
    ))
    .unwrap()
}

fn expected() -> Value {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/logs/mecanum.expected.json"
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The sidecar's records of `signal`: (µs, value) in the order they were written.
fn logged(signal: &str) -> Vec<(i64, f64)> {
    expected()["values"][signal]
        .as_array()
        .unwrap_or_else(|| panic!("{signal} not in the sidecar"))
        .iter()
        .map(|p| (p[0].as_i64().unwrap(), p[1].as_f64().unwrap()))
        .collect()
}

fn wpilog_error(e: Error) -> WpilogError {
    match e {
        Error::Wpilog(e) => *e,
        other => panic!("not a data log error: {other}"),
    }
}

fn one(bytes: &[u8], ours: &str, signal: &str) -> (Vec<i64>, Vec<f64>) {
    let mut got = wpilog::series(bytes, &[Want::new(ours, signal)]).unwrap();
    let s = got.pop().unwrap();
    assert_eq!((s.ours.as_str(), s.signal.as_str()), (ours, signal));
    (s.times, s.values)
}

fn refusal(bytes: &[u8], wants: &[Want]) -> WpilogError {
    wpilog_error(wpilog::series(bytes, wants).unwrap_err())
}

#[test]
fn the_inventory_lists_what_the_python_side_logged() {
    let inventory = wpilog::inventory(&fixture()).unwrap();
    assert_eq!(inventory.kind, "WPILib data log");
    let (schemas, entries): (Vec<_>, Vec<_>) = inventory
        .items
        .iter()
        .partition(|i| i.name.starts_with("/.schema/"));
    let want = expected();
    let want = want["entries"].as_array().unwrap();
    assert_eq!(entries.len(), want.len());
    for (got, want) in entries.iter().zip(want) {
        assert_eq!(got.name, want["name"].as_str().unwrap());
        assert_eq!(got.kind, want["type"].as_str().unwrap(), "{}", got.name);
        assert_eq!(got.count, want["count"].as_u64().unwrap(), "{}", got.name);
        let us = |k: &str| want[k].as_i64().unwrap() * 1000;
        assert_eq!(
            got.span,
            Some((us("first_us"), us("last_us"))),
            "{}",
            got.name
        );
    }
    // The restarted entry is one item: two records over its two starts.
    let enabled = entries.iter().find(|i| i.name == "/DS/Enabled").unwrap();
    assert_eq!(enabled.count, 2);
    // One schema record per struct type, nested ones too.
    let mut names: Vec<&str> = schemas.iter().map(|i| i.name.as_str()).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "/.schema/struct:ChassisSpeeds",
            "/.schema/struct:MecanumDriveWheelPositions",
            "/.schema/struct:MecanumDriveWheelSpeeds",
            "/.schema/struct:Pose2d",
            "/.schema/struct:Rotation2d",
            "/.schema/struct:Translation2d",
        ]
    );
    assert!(
        schemas
            .iter()
            .all(|i| i.kind == "structschema" && i.count == 1)
    );
}

#[test]
fn every_logged_signal_reads_back_exactly_in_time_order() {
    let bytes = fixture();
    let want = expected();
    let values = want["values"].as_object().unwrap();
    assert!(values.len() > 20, "scalars, array elements, struct fields");
    let mut wanted: Vec<Want> = values.keys().map(|k| Want::new("v", k.clone())).collect();
    // The sidecar's keys are the entries and their fields: `/Drive/Positions[2]`,
    // `/Odometry/Robot.rotation.value`.
    wanted.sort_by(|a, b| a.signal.cmp(&b.signal));
    let got = wpilog::series(&bytes, &wanted).unwrap();
    for (want, s) in wanted.iter().zip(&got) {
        let mut records = logged(&want.signal);
        records.sort_by_key(|r| r.0); // stable: equal times keep the file's order
        let times: Vec<i64> = records.iter().map(|r| r.0 * 1000).collect();
        let values: Vec<f64> = records.iter().map(|r| r.1).collect();
        assert_eq!(s.times, times, "{}", want.signal);
        assert_eq!(s.values, values, "{}", want.signal);
    }
}

#[test]
fn records_out_of_time_order_come_out_sorted() {
    let written = logged("/Gyro/Yaw");
    assert!(
        !written.is_sorted_by_key(|r| r.0),
        "the fixture writes some gyro records out of order"
    );
    let (times, values) = one(&fixture(), "gyro", "/Gyro/Yaw");
    assert!(times.is_sorted());
    assert_eq!(times.len(), written.len());
    // The angle grows with time (the path turns one way), so values follow the times.
    assert!(values.is_sorted());
}

#[test]
fn struct_fields_by_our_columns_name_are_the_obvious_ones() {
    let bytes = fixture();
    let cases = [
        ("x", "/Odometry/Robot", "/Odometry/Robot.translation.x"),
        ("y", "/Odometry/Robot", "/Odometry/Robot.translation.y"),
        ("phi", "/Odometry/Robot", "/Odometry/Robot.rotation.value"),
        ("gyro", "/Odometry/Robot", "/Odometry/Robot.rotation.value"),
        (
            "pos_fl",
            "/Drive/WheelPositions",
            "/Drive/WheelPositions.front_left",
        ),
        (
            "pos_rl",
            "/Drive/WheelPositions",
            "/Drive/WheelPositions.rear_left",
        ),
        (
            "omega_rr",
            "/Drive/WheelSpeeds",
            "/Drive/WheelSpeeds.rear_right",
        ),
        (
            "omega_front_right",
            "/Drive/WheelSpeeds",
            "/Drive/WheelSpeeds.front_right",
        ),
        // A ChassisSpeeds is robot-relative: the body twist.
        ("vx_body", "/Drive/ChassisSpeeds", "/Drive/ChassisSpeeds.vx"),
        ("vy_body", "/Drive/ChassisSpeeds", "/Drive/ChassisSpeeds.vy"),
        (
            "omega",
            "/Drive/ChassisSpeeds",
            "/Drive/ChassisSpeeds.omega",
        ),
    ];
    // ...and never the world-frame vx, vy.
    for ours in ["vx", "vy"] {
        let e = refusal(&bytes, &[Want::new(ours, "/Drive/ChassisSpeeds")]);
        assert!(
            e.to_string().contains("robot-relative: map it to vx_body"),
            "{e}"
        );
    }
    for (ours, entry, by_path) in cases {
        let (times, values) = one(&bytes, ours, entry);
        let records = logged(by_path);
        assert_eq!(times.len(), records.len(), "{ours} {entry}");
        let logged: Vec<f64> = records.iter().map(|r| r.1).collect();
        assert_eq!(values, logged, "{ours} from {entry} is {by_path}");
    }
}

#[test]
fn the_wheels_and_the_odometry_pose_tell_the_same_story() {
    // An independent check of the decoded struct: WPILib's odometry logged in /Odometry/Robot
    // ends where the path ends (2, 0, π/2), and the wheel distances are the wheel angles × r.
    let bytes = fixture();
    let (_, x) = one(&bytes, "x", "/Odometry/Robot");
    let (_, phi) = one(&bytes, "phi", "/Odometry/Robot");
    assert!((x.last().unwrap() - 2.0).abs() < 1e-3, "{:?}", x.last());
    assert!((phi.last().unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-3);
    let (t_m, metres) = one(&bytes, "pos_fl", "/Drive/WheelPositions");
    let (t_rad, rad) = one(&bytes, "pos_fl", "/Drive/FL/Position");
    for (t, m) in t_m.iter().zip(&metres) {
        // The slow entries sit 1 ms after an encoder record; the encoder moves little in 1 ms.
        let k = t_rad.partition_point(|s| s <= t) - 1;
        assert!(
            (m / 0.0762 - rad[k]).abs() < 0.05,
            "at {t}: {m} m, {} rad",
            rad[k]
        );
    }
}

#[test]
fn an_absent_entry_lists_those_present() {
    let e = refusal(&fixture(), &[Want::new("gyro", "/Gyro/Pitch")]);
    let WpilogProblem::EntryAbsent { signal, present } = &e.problem else {
        panic!("{e}")
    };
    assert_eq!(signal, "/Gyro/Pitch");
    assert!(present.contains(&"/Gyro/Yaw".to_string()));
    assert!(!present.iter().any(|n| n.starts_with("/.schema/")));
    let message = e.to_string();
    assert!(
        message.contains("no entry '/Gyro/Pitch' in the log; it has: '/Drive/FL/Position'"),
        "{message}"
    );
}

#[test]
fn a_field_the_struct_lacks_or_cannot_guess_lists_its_fields() {
    let bytes = fixture();
    let e = refusal(&bytes, &[Want::new("x", "/Odometry/Robot.translation.z")]);
    assert_eq!(e.entry.as_deref(), Some("/Odometry/Robot"));
    assert_eq!(
        e.to_string(),
        format!(
            "WPILib data log: byte {}, entry '/Odometry/Robot': struct 'Pose2d' has no field \
             'translation.z'; it has: 'translation.x', 'translation.y', 'rotation.value'",
            e.offset
        )
    );
    let e = refusal(&bytes, &[Want::new("pos_fl", "/Odometry/Robot")]);
    assert!(
        e.to_string().ends_with(
            "which field of struct 'Pose2d' is 'pos_fl'? Map it as ENTRY.FIELD; it has: \
             'translation.x', 'translation.y', 'rotation.value'"
        ),
        "{e}"
    );
    let e = refusal(&bytes, &[Want::new("x", "/Drive/Positions")]);
    assert_eq!(
        e.problem,
        WpilogProblem::ElementNeeded {
            kind: "double[]".into()
        }
    );
    let e = refusal(&bytes, &[Want::new("x", "/Gyro/Yaw.value")]);
    assert!(
        e.to_string()
            .ends_with("type 'double' has no fields (asked for '.value')"),
        "{e}"
    );
}

#[test]
fn an_element_past_an_arrays_end_is_located() {
    let e = refusal(&fixture(), &[Want::new("x", "/Drive/Positions[4]")]);
    assert_eq!(e.problem, WpilogProblem::NoElement { index: 4, len: 4 });
    assert_eq!(e.entry.as_deref(), Some("/Drive/Positions"));
    assert!(e.offset > 0);
}

// ---- Logs built byte by byte -------------------------------------------------------------

#[path = "common/datalog.rs"]
mod datalog;
use datalog::Log;

#[test]
fn a_bad_magic_or_version_is_refused_at_the_header() {
    let mut bytes = fixture();
    bytes[0] = b'X';
    let e = wpilog_error(wpilog::inventory(&bytes).unwrap_err());
    assert_eq!(
        e.to_string(),
        "WPILib data log: byte 0: not a data log (no 'WPILOG' at its start)"
    );
    let mut bytes = fixture();
    bytes[7] = 2;
    let e = refusal(&bytes, &[Want::new("gyro", "/Gyro/Yaw")]);
    assert_eq!(
        e.to_string(),
        "WPILib data log: byte 6: format version 2.0 (only 1.0 is read)"
    );
    let e = wpilog_error(wpilog::inventory(b"WPILOG\x00\x01\x09").unwrap_err());
    assert!(matches!(e.problem, WpilogProblem::Truncated { .. }), "{e}");
}

#[test]
fn a_log_cut_short_reads_to_its_last_whole_record_and_says_where() {
    let good = fixture();
    let wants = [
        Want::new("gyro", "/Gyro/Yaw"),
        Want::new("v", "/PDH/Voltage"),
    ];
    let whole = wpilog::read(&good, &wants).unwrap();
    assert_eq!(whole.truncated_at, None);
    // The file's last record is the voltage's (the script writes it last): cut 3 bytes off.
    let cut = &good[..good.len() - 3];
    let read = wpilog::read(cut, &wants).unwrap();
    let at = read.truncated_at.expect("reported");
    assert!(at < cut.len() as u64 && at > cut.len() as u64 - 40, "{at}");
    // Only the cut record is lost: each series is the whole one, or it less one sample.
    let mut lost = 0;
    for (a, b) in whole.series.iter().zip(&read.series) {
        if a == b {
            continue;
        }
        lost += 1;
        assert_eq!(a.times.len(), b.times.len() + 1);
        let gone = (0..b.times.len())
            .find(|&k| a.times[k] != b.times[k])
            .unwrap_or(b.times.len());
        let mut less = a.clone();
        less.times.remove(gone);
        less.values.remove(gone);
        assert_eq!(&less, b);
    }
    assert_eq!(lost, 1, "the last record is a wanted entry's");
    let e = refusal(cut, &wants);
    assert_eq!(e.offset, at);
    assert!(e.to_string().contains("the file ends inside a record ("));
    // The inventory lists the records before the cut.
    assert!(wpilog::inventory(cut).is_ok());
}

#[test]
fn a_record_before_its_start_is_located() {
    let mut log = Log::new();
    log.start(1, "/a", "double")
        .double(1, 10, 1.0)
        .double(2, 20, 2.0);
    let e = wpilog_error(wpilog::inventory(&log.bytes()).unwrap_err());
    assert_eq!(e.problem, WpilogProblem::NotStarted { id: 2 });
    assert_eq!(e.offset, (log.bytes().len() - 12) as u64);
    // Finished, the id names nothing until it is started again.
    let mut log = Log::new();
    log.start(1, "/a", "double")
        .double(1, 10, 1.0)
        .finish(1)
        .double(1, 20, 2.0);
    let e = refusal(&log.bytes(), &[Want::new("v", "/a")]);
    assert_eq!(e.problem, WpilogProblem::NotStarted { id: 1 });
    let e = wpilog_error(wpilog::inventory(&Log::new().finish(5).bytes()).unwrap_err());
    assert!(
        e.to_string()
            .contains("bad control record: it finishes entry id 5")
    );
}

/// Two entries of one name live at once (two ids, neither finished) cannot be told apart:
/// their records interleaved made a heading turn at 626 392 rad/s. Refused; one finished
/// before the other starts is one entry restarted, read as one.
#[test]
fn two_live_entries_of_one_name_are_refused() {
    let mut log = Log::new();
    log.start(1, "/v", "double")
        .start(2, "/v", "float")
        .double(1, 10, 1.0)
        .record(2, 20, &2.0f32.to_le_bytes());
    let e = refusal(&log.bytes(), &[Want::new("x", "/v")]).to_string();
    assert!(
        e.contains("starts a second entry '/v' while the first is not finished"),
        "{e}"
    );
    let mut log = Log::new();
    log.start(1, "/v", "double")
        .double(1, 10, 1.0)
        .finish(1)
        .start(2, "/v", "double")
        .double(2, 20, 2.0);
    let got = wpilog::series(&log.bytes(), &[Want::new("x", "/v")]).unwrap();
    assert_eq!(got[0].values, [1.0, 2.0]);
}

#[test]
fn a_restarted_id_may_name_another_entry_and_metadata_is_ignored() {
    let mut log = Log::new();
    log.start(1, "/a", "double")
        .metadata(1)
        .double(1, 10, 1.0)
        .finish(1)
        .start(1, "/b", "int64")
        .record(1, 20, &(-7i64).to_le_bytes())
        .finish(1)
        .start(1, "/a", "double")
        .double(1, 30, 3.0);
    let bytes = log.bytes();
    let got = wpilog::series(&bytes, &[Want::new("a", "/a"), Want::new("b", "/b")]).unwrap();
    assert_eq!(
        (got[0].times.clone(), got[0].values.clone()),
        (vec![10_000, 30_000], vec![1.0, 3.0])
    );
    assert_eq!(
        (got[1].times.clone(), got[1].values.clone()),
        (vec![20_000], vec![-7.0])
    );
    let inventory = wpilog::inventory(&bytes).unwrap();
    let names: Vec<(&str, u64)> = inventory
        .items
        .iter()
        .map(|i| (i.name.as_str(), i.count))
        .collect();
    assert_eq!(names, [("/a", 2), ("/b", 1)]);
}

#[test]
fn a_long_list_of_entries_stops_at_twenty() {
    let mut log = Log::new();
    for k in 0..25 {
        log.start(k + 1, &format!("/e{k:02}"), "double");
    }
    let e = refusal(&log.bytes(), &[Want::new("v", "/nothing")]);
    let message = e.to_string();
    assert!(message.ends_with("'/e18', '/e19' … (5 more)"), "{message}");
    assert!(!message.contains("'/e20'"), "{message}");
}

#[test]
fn malformed_control_records_and_huge_times_are_located() {
    let mut log = Log::new();
    log.start(1, "/a", "double");
    let good = log.0.len();
    log.record(0, 0, &[7, 1, 0, 0, 0]);
    let e = wpilog_error(wpilog::inventory(&log.bytes()).unwrap_err());
    assert_eq!(e.offset, good as u64);
    assert!(
        e.to_string()
            .ends_with("bad control record: unknown control record type 7"),
        "{e}"
    );
    // A Start whose name runs past its payload.
    let mut log = Log::new();
    log.record(0, 0, &[0, 1, 0, 0, 0, 200, 0, 0, 0, b'x']);
    let e = wpilog_error(wpilog::inventory(&log.bytes()).unwrap_err());
    assert!(
        e.to_string()
            .ends_with("bad control record: its name runs past its end"),
        "{e}"
    );
    // A timestamp past 2^63 ns.
    let mut log = Log::new();
    log.start(1, "/a", "double").double(1, u64::MAX / 1000, 1.0);
    let e = refusal(&log.bytes(), &[Want::new("v", "/a")]);
    assert_eq!(
        e.problem,
        WpilogProblem::TimeTooLarge {
            micros: u64::MAX / 1000
        }
    );
    assert_eq!(e.offset, (log.0.len() - 18) as u64);
}

#[test]
fn a_payload_of_the_wrong_size_is_located_and_named() {
    let mut log = Log::new();
    log.start(3, "/a", "double")
        .double(3, 10, 1.0)
        .record(3, 20, &[0; 4]);
    let bytes = log.bytes();
    let e = refusal(&bytes, &[Want::new("v", "/a")]);
    assert_eq!(e.offset, (bytes.len() - 8) as u64);
    assert_eq!(
        e.to_string(),
        format!(
            "WPILib data log: byte {}, entry '/a': a payload of 4 bytes for type 'double', \
             which needs 8",
            bytes.len() - 8
        )
    );
    // Not wanted, not decoded: the inventory and other entries do not mind.
    assert_eq!(wpilog::inventory(&bytes).unwrap().items[0].count, 2);
}

#[test]
fn an_unknown_struct_is_named_with_those_the_file_has() {
    let mut log = Log::new();
    log.start(1, "/.schema/struct:Thing", "structschema")
        .record(1, 0, b"double a;int8 b")
        .start(2, "/p", "struct:Pose3d")
        .record(2, 5, &[0; 48]);
    let e = refusal(&log.bytes(), &[Want::new("x", "/p")]);
    assert_eq!(e.entry.as_deref(), Some("/p"));
    assert!(
        e.to_string()
            .ends_with("no schema for struct 'Pose3d' in the file; it has: 'Thing'"),
        "{e}"
    );
}

#[test]
fn a_struct_the_file_defines_is_read_by_its_schema() {
    // Not a WPILib type: an enum, a bit-field, an array and a nested struct.
    let mut log = Log::new();
    log.start(1, "/.schema/struct:Inner", "structschema")
        .record(1, 0, b"float f[2]")
        .start(2, "/.schema/struct:Status", "structschema")
        .record(
            2,
            0,
            b"enum {off=0, on=1} int8 mode; uint8 faults:3; bool brake:1; Inner inner; int16 k",
        )
        .start(3, "/s", "struct:Status");
    let mut payload = vec![1u8, 0b1101];
    payload.extend(1.5f32.to_le_bytes());
    payload.extend((-2.5f32).to_le_bytes());
    payload.extend((-300i16).to_le_bytes());
    log.record(3, 1, &payload);
    let bytes = log.bytes();
    let paths = ["/s.mode", "/s.faults", "/s.brake", "/s.inner.f[1]", "/s.k"];
    let wants: Vec<Want> = paths.iter().map(|p| Want::new("v", *p)).collect();
    let got = wpilog::series(&bytes, &wants).unwrap();
    let values: Vec<f64> = got.iter().map(|s| s.values[0]).collect();
    assert_eq!(values, [1.0, 5.0, 1.0, -2.5, -300.0]);
}

#[test]
fn struct_arrays_are_read_by_element() {
    let mut log = Log::new();
    log.start(1, "/.schema/struct:P", "structschema")
        .record(1, 0, b"double x;double y")
        .start(2, "/ps", "struct:P[]");
    let payload: Vec<u8> = [1.0f64, 2.0, 3.0, 4.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    log.record(2, 7, &payload);
    let (_, v) = one(&log.bytes(), "v", "/ps[1].x");
    assert_eq!(v, [3.0]);
    let e = refusal(&log.bytes(), &[Want::new("v", "/ps")]);
    assert_eq!(
        e.problem,
        WpilogProblem::ElementNeeded {
            kind: "struct:P[]".into()
        }
    );
}

#[test]
fn nan_passes_through_and_text_is_refused() {
    let mut log = Log::new();
    log.start(1, "/a", "double")
        .double(1, 1, f64::NAN)
        .start(2, "/s", "string")
        .record(2, 2, b"hello");
    let bytes = log.bytes();
    let (_, v) = one(&bytes, "v", "/a");
    assert!(v[0].is_nan());
    let e = refusal(&bytes, &[Want::new("v", "/s")]);
    assert_eq!(
        e.problem,
        WpilogProblem::WrongType {
            kind: "string".into(),
            asked: "for 'v'".into()
        }
    );
}

#[test]
fn every_scalar_type_reads_as_a_double() {
    let mut log = Log::new();
    log.start(1, "/f", "float")
        .record(1, 1, &0.25f32.to_le_bytes())
        .start(2, "/i", "int64")
        .record(2, 2, &(-3i64).to_le_bytes())
        .start(3, "/b", "boolean")
        .record(3, 3, &[1])
        .start(4, "/fa", "float[]")
        .record(
            4,
            4,
            &[0.5f32.to_le_bytes(), 0.75f32.to_le_bytes()].concat(),
        )
        .start(5, "/ia", "int64[]")
        .record(5, 5, &9i64.to_le_bytes())
        .start(6, "/ba", "boolean[]")
        .record(6, 6, &[0, 1, 0]);
    let wants: Vec<Want> = ["/f", "/i", "/b", "/fa[1]", "/ia[0]", "/ba[1]"]
        .iter()
        .map(|s| Want::new("v", *s))
        .collect();
    let got = wpilog::series(&log.bytes(), &wants).unwrap();
    let values: Vec<f64> = got.iter().map(|s| s.values[0]).collect();
    assert_eq!(values, [0.25, -3.0, 1.0, 0.75, 9.0, 1.0]);
    let times: Vec<i64> = got.iter().map(|s| s.times[0]).collect();
    assert_eq!(times, [1000, 2000, 3000, 4000, 5000, 6000]);
}

proptest! {
    #[test]
    fn random_doubles_round_trip_sorted_stably(
        records in prop::collection::vec((0u64..1u64 << 40, any::<f64>(), 0u32..3), 0..200),
        big_id in any::<bool>(),
    ) {
        // Up to three entries, one perhaps with an id past 2^16; the records interleaved and
        // in any time order, equal times included (few distinct times: 0..2^40 rarely repeats,
        // so half the times are folded onto a grid of 8).
        let ids = [1u32, 2, if big_id { 1 << 24 } else { 3 }];
        let mut log = Log::new();
        for (k, id) in ids.iter().enumerate() {
            log.start(*id, &format!("/e{k}"), "double");
        }
        let mut by_entry: BTreeMap<u32, Vec<(i64, f64)>> = BTreeMap::new();
        for (k, (t, v, which)) in records.iter().enumerate() {
            let t = if k % 2 == 0 { t % 8 } else { *t };
            log.double(ids[*which as usize], t, *v);
            by_entry.entry(*which).or_default().push((t as i64 * 1000, *v));
        }
        let wants: Vec<Want> = (0..3).map(|k| Want::new(format!("c{k}"), format!("/e{k}"))).collect();
        let got = wpilog::series(&log.bytes(), &wants).unwrap();
        for (k, s) in got.iter().enumerate() {
            let mut want = by_entry.remove(&(k as u32)).unwrap_or_default();
            want.sort_by_key(|r| r.0);
            let times: Vec<i64> = want.iter().map(|r| r.0).collect();
            let bits: Vec<u64> = want.iter().map(|r| r.1.to_bits()).collect();
            prop_assert_eq!(&s.times, &times);
            prop_assert_eq!(s.values.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), bits);
        }
    }
}

/// How fast a million rows decode, against the same rows read from CSV by the crate's CSV
/// reader (in memory both): `cargo test --release --test wpilog -- --ignored --nocapture
/// decode_speed`.
#[test]
#[ignore = "a measurement, run by hand"]
fn decode_speed() {
    let rows = 1_000_000u64;
    let mut log = Log::new();
    let names = [
        "/Drive/FL/Position",
        "/Drive/FR/Position",
        "/Drive/RL/Position",
        "/Drive/RR/Position",
        "/Gyro/Yaw",
    ];
    for (k, name) in names.iter().enumerate() {
        log.start(k as u32 + 1, name, "double");
    }
    let mut csv = String::from("t,pos_fl,pos_fr,pos_rl,pos_rr,gyro\n");
    for r in 0..rows {
        let t = 1_000_000 + r * 10_000;
        csv += &format!("{}", t as f64 * 1e-6);
        for k in 0..names.len() as u32 {
            let v = (r as f64 * 0.001 + f64::from(k)).sin();
            log.double(k + 1, t, v);
            csv += &format!(",{v}");
        }
        csv += "\n";
    }
    let bytes = log.bytes();
    let wants: Vec<Want> = names.iter().map(|n| Want::new("v", *n)).collect();
    // The best of five: the machine is shared.
    let best = |f: &dyn Fn()| {
        (0..5)
            .map(|_| {
                let start = std::time::Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let scan_s = best(&|| {
        wpilog::inventory(&bytes).unwrap();
    });
    let log_s = best(&|| {
        let got = wpilog::series(&bytes, &wants).unwrap();
        assert_eq!(got[4].times.len(), rows as usize);
    });
    println!("the first pass alone (inventory): {scan_s:.3} s");
    let csv_s = best(&|| {
        let mut reader = omnidrive::io::CsvIn::new(csv.as_bytes(), b',').unwrap();
        let mut record = omnidrive::io::Record::default();
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); 6];
        while let Some(line) = reader.next_record(&mut record).unwrap() {
            for (c, column) in columns.iter_mut().enumerate() {
                column.push(omnidrive::io::parse_cell(&record[c], line, "x").unwrap());
            }
        }
        assert_eq!(columns[5].len(), rows as usize);
    });
    println!(
        "{rows} rows × {} doubles: log {} MB in {log_s:.3} s ({:.2e} rows/s), CSV {} MB in \
         {csv_s:.3} s ({:.2e} rows/s): the log {:.1}× faster",
        names.len(),
        bytes.len() / 1_000_000,
        rows as f64 / log_s,
        csv.len() / 1_000_000,
        rows as f64 / csv_s,
        csv_s / log_s
    );
}

/// Every signal of the fixture a test of bad bytes asks for: scalars, an element, struct
/// fields by path and by default.
fn many_wants() -> Vec<Want> {
    [
        ("gyro", "/Gyro/Yaw"),
        ("pos_fl", "/Drive/FL/Position"),
        ("v", "/Drive/Positions[3]"),
        ("x", "/Odometry/Robot"),
        ("v", "/Drive/WheelPositions.rear_right"),
        ("v", "/PDH/Voltage"),
        ("v", "/DS/Enabled"),
        ("v", "/Drive/FL/Ticks"),
    ]
    .iter()
    .map(|(o, s)| Want::new(*o, *s))
    .collect()
}

#[test]
fn a_log_cut_anywhere_reads_or_is_refused_never_panics() {
    let mut log = Log::new();
    log.start(1, "/.schema/struct:P", "structschema")
        .record(1, 0, b"double x;double y")
        .start(2, "/p", "struct:P")
        .start(3, "/a", "double");
    for k in 0..4u64 {
        log.record(2, 10 * k, &[0u8; 16])
            .double(3, 10 * k + 5, k as f64);
    }
    let bytes = log.bytes();
    let wants = [Want::new("x", "/p"), Want::new("v", "/a")];
    for len in 0..bytes.len() {
        let cut = &bytes[..len];
        let _ = wpilog::inventory(cut);
        if let Ok(read) = wpilog::read(cut, &wants) {
            // Whatever is read, is read whole and in order.
            assert!(read.series.iter().all(|s| s.times.is_sorted()));
            assert_eq!(
                read.truncated_at.is_some(),
                wpilog::series(cut, &wants).is_err()
            );
        }
    }
    assert_eq!(wpilog::read(&bytes, &wants).unwrap().truncated_at, None);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn corrupt_bytes_give_an_answer_or_a_located_error(
        flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8),
    ) {
        let mut bytes = fixture();
        for (at, byte) in &flips {
            let at = at.index(bytes.len());
            bytes[at] = *byte;
        }
        let len = bytes.len() as u64;
        match wpilog::inventory(&bytes) {
            Ok(_) => {}
            Err(e) => prop_assert!(wpilog_error(e).offset < len),
        }
        match wpilog::read(&bytes, &many_wants()) {
            Ok(read) => prop_assert!(read.truncated_at.is_none_or(|at| at < len)),
            Err(e) => prop_assert!(wpilog_error(e).offset < len),
        }
    }
}
