//! A log's rows streamed while it is decoded (`log::wpilog::stream`, `log::stream::stream`)
//! are the rows of reading it whole then aligning it (`wpilog::read`, `log::align`): the same
//! numbers bit for bit, the same warnings, and the same error, whatever the order of the
//! records, a cut, a repeated time or a NaN in the middle, and when the command stops
//! reading early.

use std::sync::{Arc, Mutex};

use omnidrive::io::{Columns, CsvIn, Record, Table};
use omnidrive::log::{self, AlignOptions, Aligned, Clock, Streamed, Tell, Told, Want, wpilog};
use proptest::prelude::*;

#[path = "common/datalog.rs"]
mod datalog;
use datalog::Log;
#[path = "common/mcap_writer.rs"]
mod mcap_writer;

/// Our names of the entries `/e0`, `/e1`, … (`gyro` is an angle: unwrapped).
const OURS: [&str; 4] = ["x", "gyro", "y", "omega"];

/// What was told, as text.
fn listener() -> (Tell, Arc<Mutex<Vec<String>>>) {
    let heard = Arc::new(Mutex::new(Vec::new()));
    let ears = Arc::clone(&heard);
    let tell: Tell = Box::new(move |told: Told<'_>| {
        ears.lock().unwrap().push(match told {
            Told::Cut { at } => format!("cut at {at}"),
            Told::Dropped { clock, dropped } => format!("{clock}: dropped {dropped:?}"),
        })
    });
    (tell, heard)
}

/// The told warnings of reading whole: the cut (read's), then the dropped rows.
fn told_whole(read: &wpilog::Read, aligned: &Aligned) -> Vec<String> {
    let mut told: Vec<String> = read
        .truncated_at
        .iter()
        .map(|at| format!("cut at {at}"))
        .collect();
    told.push(format!("{}: dropped {:?}", aligned.clock, aligned.dropped));
    told
}

/// Up to `stop` rows of a streamed table, as a command reads them; then the error that
/// ended them, if one did before `stop`.
fn rows_of(table: Table, stop: usize) -> (Vec<Vec<u64>>, Option<String>) {
    let width = table.names().len();
    let mut csv = CsvIn::<std::io::Empty>::table(table, &Columns::default()).unwrap();
    let mut record = Record::default();
    let mut rows = Vec::new();
    while rows.len() < stop {
        match csv.next_record(&mut record) {
            Ok(Some(line)) => rows.push(
                (0..width)
                    .map(|k| record.number(k, line, "?").unwrap().to_bits())
                    .collect(),
            ),
            Ok(None) => return (rows, None),
            Err(e) => return (rows, Some(e.to_string())),
        }
    }
    (rows, None)
}

/// The rows of an aligned table, as bits.
fn rows_whole(aligned: &Aligned) -> Vec<Vec<u64>> {
    let columns = aligned.table.columns();
    (0..aligned.table.rows())
        .map(|r| columns.iter().map(|c| c[r].to_bits()).collect())
        .collect()
}

/// The error `whole` of reading a log whole is the streamed log's: refused before any row,
/// or its verdict once up to `stop` rows are read (the rows end with an error, unless the
/// command stopped first).
fn same_error(streamed: omnidrive::Result<Streamed>, whole: &omnidrive::Error, stop: usize) {
    let said = whole.to_string();
    match streamed {
        Err(early) => assert_eq!(early.to_string(), said),
        Ok(s) => {
            let (_, error) = rows_of(s.table, stop);
            let verdict = s.rows.settle().expect("the log's error");
            assert_eq!(verdict.to_string(), said);
            if error.is_none() {
                assert!(stop < usize::MAX);
            }
        }
    }
}

/// A log of `signals` (each a list of (µs, value)), its records in the order of `order`
/// (indices into all the records, signal by signal), then `cut` bytes cut off its end.
fn build(signals: &[Vec<(u64, f64)>], order: &[usize], cut: usize) -> Vec<u8> {
    let mut log = Log::new();
    for k in 0..signals.len() {
        log.start(k as u32 + 1, &format!("/e{k}"), "double");
    }
    let all: Vec<(u32, u64, f64)> = signals
        .iter()
        .enumerate()
        .flat_map(|(k, s)| s.iter().map(move |&(t, v)| (k as u32 + 1, t, v)))
        .collect();
    for &i in order {
        let (id, t, v) = all[i];
        log.record(id, t, &v.to_le_bytes());
    }
    let mut bytes = log.0;
    bytes.truncate(bytes.len() - cut.min(8));
    bytes
}

/// Checks that streaming `bytes` gives what reading it whole gives; `stop` rows are read
/// before the command stops.
fn same_as_whole(bytes: Vec<u8>, wants: &[Want], options: &AlignOptions, stop: usize) {
    let whole = wpilog::read(&bytes, wants).and_then(|read| {
        let aligned = log::align(read.series.clone(), options)?;
        Ok((read, aligned))
    });
    let (tell, heard) = listener();
    let streamed = wpilog::stream(bytes, wants, options, tell);
    match whole {
        Ok((read, aligned)) => {
            let Streamed {
                table,
                clock,
                rows: clock_rows,
            } = streamed.unwrap();
            assert_eq!(clock.as_str(), aligned.clock.as_str());
            let (rows, error) = rows_of(table, stop);
            assert_eq!(error, None);
            assert_eq!(clock_rows.origin(), 0);
            let want = rows_whole(&aligned);
            assert_eq!(rows[..], want[..rows.len().min(want.len())]);
            if stop > want.len() {
                assert_eq!(rows.len(), want.len());
            }
            assert!(clock_rows.settle().is_none());
            assert_eq!(*heard.lock().unwrap(), told_whole(&read, &aligned));
            if let Some(first) = rows.first() {
                assert_eq!(clock_rows.time(0), Some(f64::from_bits(first[0])));
            }
        }
        Err(e) => {
            same_error(streamed, &e, stop);
            // Nothing told that reading whole would not have told: at most the cut.
            assert!(heard.lock().unwrap().iter().all(|t| t.starts_with("cut")));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn streamed_rows_are_those_of_the_whole_log(
        signals in proptest::collection::vec(
            (0u64..300, proptest::collection::vec((1u64..40, -4.0f64..4.0), 0..80)), 1..4),
        swaps in proptest::collection::vec(any::<prop::sample::Index>(), 0..3),
        repeat in proptest::option::weighted(0.1, any::<prop::sample::Index>()),
        nan in proptest::option::weighted(0.1, any::<prop::sample::Index>()),
        cut in prop_oneof![4 => Just(0usize), 1 => 1usize..8],
        clock in 0usize..5,
        hold in any::<bool>(),
        degrees in any::<bool>(),
        stop in prop_oneof![3 => Just(usize::MAX), 1 => 0usize..30],
    ) {
        let mut signals: Vec<Vec<(u64, f64)>> = signals
            .iter()
            .map(|(at, steps)| {
                steps.iter().scan(*at, |t, &(dt, v)| { *t += dt; Some((*t, v)) }).collect()
            })
            .collect();
        let total: usize = signals.iter().map(Vec::len).sum();
        let mut at_of: Vec<(usize, usize)> = Vec::new();
        for (k, s) in signals.iter().enumerate() {
            at_of.extend((0..s.len()).map(|i| (k, i)));
        }
        if total > 0 {
            if let Some(r) = repeat {
                let (k, i) = at_of[r.index(total)];
                if i > 0 {
                    signals[k][i].0 = signals[k][i - 1].0;
                }
            }
            if let Some(n) = nan {
                let (k, i) = at_of[n.index(total)];
                signals[k][i].1 = f64::NAN;
            }
        }
        // Every record in time order (as a logger writes), then a few swapped.
        let mut order: Vec<usize> = (0..total).collect();
        order.sort_by_key(|&i| {
            let (k, j) = at_of[i];
            signals[k][j].0
        });
        for s in &swaps {
            if total > 1 {
                let i = s.index(total - 1);
                order.swap(i, i + 1);
            }
        }
        let bytes = build(&signals, &order, cut);
        let wants: Vec<Want> = (0..signals.len())
            .map(|k| Want::new(OURS[k], format!("/e{k}")))
            .collect();
        let options = AlignOptions {
            clock: match clock {
                0 => Clock::First,
                4 => Clock::Of("/none".into()),
                k => Clock::Of(format!("/e{}", k.min(signals.len()) - 1)),
            },
            hold,
            turn: degrees.then_some(360.0),
            from_clock_start: false,
        };
        same_as_whole(bytes, &wants, &options, stop);
    }
}

/// A long log, every record in order: many batches, and memory trimmed on the way.
#[test]
fn a_long_log_in_order_streams_every_row() {
    let n = 50_000u64;
    let clock: Vec<(u64, f64)> = (0..n).map(|k| (1000 + 20 * k, k as f64 * 0.001)).collect();
    let gyro: Vec<(u64, f64)> = (0..n / 2)
        .map(|k| (990 + 40 * k, (k as f64 * 0.37).sin() * 3.1))
        .collect();
    let signals = [clock, gyro];
    let mut order: Vec<usize> = (0..signals[0].len() + signals[1].len()).collect();
    let time = |i: usize| {
        if i < signals[0].len() {
            signals[0][i].0
        } else {
            signals[1][i - signals[0].len()].0
        }
    };
    order.sort_by_key(|&i| time(i));
    let wants = [Want::new("x", "/e0"), Want::new("gyro", "/e1")];
    for hold in [false, true] {
        let options = AlignOptions {
            hold,
            ..AlignOptions::default()
        };
        same_as_whole(build(&signals, &order, 0), &wants, &options, usize::MAX);
        // A command that stops after a few rows: the log is fine, its warnings still told.
        same_as_whole(build(&signals, &order, 0), &wants, &options, 3000);
    }
}

/// A log whose last record holds a NaN: the rows before it are made, then the error is the
/// one reading whole gives, also to a command that failed on its own at an earlier row.
#[test]
fn an_error_late_in_the_log_is_its_verdict_even_after_the_command_stopped() {
    let n = 20_000u64;
    let mut clock: Vec<(u64, f64)> = (0..n).map(|k| (10 * k, k as f64)).collect();
    clock[n as usize - 1].1 = f64::NAN;
    let order: Vec<usize> = (0..n as usize).collect();
    let wants = [Want::new("x", "/e0")];
    let bytes = build(&[clock], &order, 0);
    let whole = wpilog::read(&bytes, &wants)
        .and_then(|r| log::align(r.series, &AlignOptions::default()))
        .unwrap_err()
        .to_string();
    assert_eq!(whole, "'/e0' at 0.19999 s: NaN is not a finite number");
    for stop in [10, usize::MAX] {
        let (tell, heard) = listener();
        let s = wpilog::stream(bytes.clone(), &wants, &AlignOptions::default(), tell).unwrap();
        let (rows, error) = rows_of(s.table, stop);
        if stop == usize::MAX {
            assert!(error.is_some());
            assert!(rows.len() > 1000, "{}", rows.len());
        }
        assert_eq!(s.rows.settle().unwrap().to_string(), whole);
        assert!(heard.lock().unwrap().is_empty());
    }
}

/// Series read whole (a bag's) stream the rows of `align`, and its errors come before any.
#[test]
fn whole_series_stream_the_rows_of_align() {
    let series = |ours: &str, times: &[i64], values: &[f64]| log::Series {
        ours: ours.into(),
        signal: format!("/{ours}"),
        times: times.to_vec(),
        values: values.to_vec(),
        radians: ours == "phi",
    };
    let make = || {
        vec![
            series("x", &[3, 10, 20, 30, 40], &[0.0, 1.0, 2.0, 3.0, 4.0]),
            series("phi", &[5, 25, 35], &[3.0, -3.0, 3.1]),
        ]
    };
    let options = AlignOptions {
        turn: Some(360.0),
        from_clock_start: true,
        ..AlignOptions::default()
    };
    let aligned = log::align(make(), &options).unwrap();
    let (tell, heard) = listener();
    let s = log::stream::stream(make(), &options, tell).unwrap();
    assert_eq!(rows_of(s.table, usize::MAX), (rows_whole(&aligned), None));
    // Known once the first row is handed over: the clock's first sample, a row dropped.
    assert_eq!((s.rows.origin(), aligned.origin), (3, 3));
    assert_eq!(
        *heard.lock().unwrap(),
        [format!("/x: dropped {:?}", aligned.dropped)]
    );
    let mut bad = make();
    bad[1].values[1] = f64::INFINITY;
    let whole = log::align(bad.clone(), &options).unwrap_err().to_string();
    assert!(whole.ends_with("inf is not a finite number"), "{whole}");
    let (tell, _) = listener();
    let e = log::stream::stream(bad, &options, tell).unwrap_err();
    assert_eq!(e.to_string(), whole);
}

mod common;

/// A data log of four encoders and a gyro, every record in time order, 100 Hz; the gyro's
/// sample `nan_at` (if any) a NaN, and the gyro starting `late` samples after the encoders.
fn encoder_log(n: u64, nan_at: Option<usize>, late: u64) -> Vec<u8> {
    let names = [
        "/Drive/FL/Position",
        "/Drive/FR/Position",
        "/Drive/RL/Position",
        "/Drive/RR/Position",
        "/Gyro/Yaw",
    ];
    let mut log = Log::new();
    for (k, name) in names.iter().enumerate() {
        log.start(k as u32 + 1, name, "double");
    }
    for i in 0..n {
        let t = 10_000 * (i + 1);
        for k in 0..4u32 {
            log.record(
                k + 1,
                t,
                &(i as f64 * 0.01 * f64::from(k + 1)).to_le_bytes(),
            );
        }
        if i >= late {
            let gyro = if nan_at == Some(i as usize) {
                f64::NAN
            } else {
                i as f64 * 1e-3
            };
            log.record(5, t, &gyro.to_le_bytes());
        }
    }
    log.0
}

/// Through the command line: a NaN late in a long log fails the run with the log's located
/// error, after rows were already converted, and leaves no output; rows dropped at the start
/// are warned about once the log has been read.
#[test]
fn a_late_error_in_a_streamed_log_leaves_nothing_written() {
    let dir = std::env::temp_dir().join(format!("omnidrive-log-stream-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map = "pos_fl=/Drive/FL/Position,pos_fr=/Drive/FR/Position,pos_rl=/Drive/RL/Position,\
               pos_rr=/Drive/RR/Position,gyro=/Gyro/Yaw";
    let log = dir.join("late.wpilog");
    let out = dir.join("out.csv");
    std::fs::write(&log, encoder_log(20_000, Some(19_000), 0)).unwrap();
    let (log_s, out_s) = (log.to_str().unwrap(), out.to_str().unwrap());
    let args = [
        "odometry",
        "-r",
        "robots/mecanum.yaml",
        log_s,
        "--map",
        map,
        "-o",
        out_s,
    ];
    let run = common::omnidrive(common::root(), &args, None);
    let said = common::text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{said}");
    assert!(
        said.contains("'/Gyro/Yaw' at 190.01 s: NaN is not a finite number"),
        "{said}"
    );
    assert!(!said.contains("warning"), "{said}");
    assert!(!out.exists());

    std::fs::write(&log, encoder_log(20_000, None, 3)).unwrap();
    let run = common::omnidrive(common::root(), &args, None);
    let said = common::text(&run.stderr);
    assert!(run.status.success(), "{said}");
    assert!(
        said.contains(
            "dropped 3 rows of '/Drive/FL/Position' before the first sample of '/Gyro/Yaw'"
        ),
        "{said}"
    );
    let rows = std::fs::read_to_string(&out).unwrap().lines().count();
    assert_eq!(rows, 1 + 20_000 - 3);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// One message of a bag's topic: (log time, header stamp, number); `absent`: a JointState
/// naming only joint `a`.
#[derive(Debug, Clone, Copy)]
struct Message {
    log: u64,
    stamp: u64,
    value: f64,
    absent: bool,
}

/// The bag's topics: a PoseStamped, a JointState of joints `a` and `b`, a Twist (no header).
const TOPICS: [(&str, &str); 3] = [
    ("/pose", "geometry_msgs/msg/PoseStamped"),
    ("/js", "sensor_msgs/msg/JointState"),
    ("/cmd", "geometry_msgs/msg/Twist"),
];

/// What may be mapped of the bag: (ours, signal).
const BAG_WANTS: [(&str, &str); 5] = [
    ("x", "/pose"),
    ("phi", "/pose"),
    ("pos_a", "/js.a"),
    ("omega_b", "/js.b"),
    ("vx_body", "/cmd"),
];

/// The CDR bytes of message `m` of topic `topic` (an index into [`TOPICS`]).
fn cdr_of(topic: usize, m: &Message) -> Vec<u8> {
    use omnidrive::log::bag::messages::{JointState, PoseStamped, Twist};
    let header = mcap_writer::header(m.stamp);
    let mut bytes = Vec::new();
    match topic {
        0 => {
            let mut p = PoseStamped {
                header,
                ..PoseStamped::default()
            };
            p.pose.position.x = m.value;
            // A yaw of `value` radians.
            p.pose.orientation.z = (m.value / 2.0).sin();
            p.pose.orientation.w = (m.value / 2.0).cos();
            omnidrive::log::bag::encode(&p, &mut bytes)
        }
        1 => {
            let names: &[&str] = if m.absent { &["a"] } else { &["a", "b"] };
            let j = JointState {
                header,
                name: names.iter().map(|n| n.to_string()).collect(),
                position: names.iter().map(|_| m.value).collect(),
                velocity: names.iter().map(|_| -m.value).collect(),
                ..JointState::default()
            };
            omnidrive::log::bag::encode(&j, &mut bytes)
        }
        _ => {
            let mut t = Twist::default();
            t.linear.x = m.value;
            omnidrive::log::bag::encode(&t, &mut bytes)
        }
    }
    .unwrap();
    bytes
}

/// A bag of `topics` (messages per topic of [`TOPICS`]), written by the mcap crate in the
/// order of `order` (indices into all the messages, topic by topic) in chunks of about
/// `chunk` bytes; `indexed`: with chunk and message indexes (else a reader reads it through).
fn bag_of(topics: &[Vec<Message>], order: &[usize], chunk: u64, indexed: bool) -> Vec<u8> {
    let all: Vec<(usize, Message)> = topics
        .iter()
        .enumerate()
        .flat_map(|(k, ms)| ms.iter().map(move |m| (k, *m)))
        .collect();
    let messages = order.iter().map(|&i| {
        let (k, m) = all[i];
        (k, m.log, cdr_of(k, &m))
    });
    mcap_writer::bag(&TOPICS, messages, chunk, indexed)
}

/// Checks that streaming the bag at `path` gives what reading it whole gives; `stop` rows
/// are read before the command stops.
fn bag_same_as_whole(
    path: &std::path::Path,
    wants: &[Want],
    stamp: log::Stamp,
    options: &AlignOptions,
    stop: usize,
) {
    let whole = log::bag::Bag::open(path)
        .and_then(|bag| bag.series(wants, stamp))
        .and_then(|series| log::align(series, options));
    let (tell, heard) = listener();
    let streamed =
        log::bag::Bag::open(path).and_then(|bag| bag.stream(wants, stamp, options, tell));
    match whole {
        Ok(aligned) => {
            let s = streamed.unwrap();
            assert_eq!(s.clock, aligned.clock);
            let (rows, error) = rows_of(s.table, stop);
            assert_eq!(error, None);
            let want = rows_whole(&aligned);
            assert_eq!(rows[..], want[..rows.len().min(want.len())]);
            if stop > want.len() {
                assert_eq!(rows.len(), want.len());
            }
            assert!(s.rows.settle().is_none());
            if !rows.is_empty() {
                assert_eq!(s.rows.origin(), aligned.origin);
            }
            let told = [format!("{}: dropped {:?}", aligned.clock, aligned.dropped)];
            assert_eq!(*heard.lock().unwrap(), told);
        }
        Err(e) => {
            same_error(streamed, &e, stop);
            assert!(heard.lock().unwrap().is_empty());
        }
    }
}

/// A step of a bag's times, ms: now and then 0 (a repeated time).
fn step() -> impl Strategy<Value = u64> {
    prop_oneof![60 => 1u64..4, 1 => Just(0u64)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// A bag streamed (`Bag::stream`) gives the rows, warnings and error of reading it whole
    /// (`Bag::series`, then `align`): header stamps or log times, repeated or out of order,
    /// chunks in or out of log-time order, indexed or not, a NaN, JointStates without a
    /// wanted joint, and a command that stops reading early.
    #[test]
    fn streamed_bag_rows_are_those_of_the_whole_bag(
        topics in proptest::collection::vec(
            proptest::collection::vec(
                (step(), step(), -3.0f64..3.0, proptest::bool::weighted(0.05)), 0..60),
            3),
        swaps in proptest::collection::vec(any::<prop::sample::Index>(), 0..3),
        nan in proptest::option::weighted(0.1, any::<prop::sample::Index>()),
        mapped in proptest::sample::subsequence((0..BAG_WANTS.len()).collect::<Vec<_>>(), 1..=3),
        clock in 0usize..3,
        header in any::<bool>(),
        hold in any::<bool>(),
        chunk in 100u64..3000,
        indexed in proptest::bool::weighted(0.8),
        stop in prop_oneof![3 => Just(usize::MAX), 1 => 0usize..30],
    ) {
        // Times rise by 1–3 ms a message (rarely 0: a repeated time), from 1 s on.
        let mut topics: Vec<Vec<Message>> = topics
            .iter()
            .map(|steps| {
                steps
                    .iter()
                    .scan((1_000_000_000u64, 1_000_000_000u64), |(log, stamp), &(dl, ds, value, absent)| {
                        *log += dl * 1_000_000;
                        *stamp += ds * 1_000_000;
                        Some(Message { log: *log, stamp: *stamp, value, absent })
                    })
                    .collect()
            })
            .collect();
        let at_of: Vec<(usize, usize)> = topics
            .iter()
            .enumerate()
            .flat_map(|(k, ms)| (0..ms.len()).map(move |i| (k, i)))
            .collect();
        let total = at_of.len();
        if let (Some(n), true) = (nan, total > 0) {
            let (k, i) = at_of[n.index(total)];
            topics[k][i].value = f64::NAN;
        }
        // Every message in log-time order (as a recorder writes), then a few swapped.
        let mut order: Vec<usize> = (0..total).collect();
        order.sort_by_key(|&i| topics[at_of[i].0][at_of[i].1].log);
        for s in &swaps {
            if total > 1 {
                let i = s.index(total - 1);
                order.swap(i, i + 1);
            }
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("b.mcap");
        std::fs::write(&path, bag_of(&topics, &order, chunk, indexed)).unwrap();
        let wants: Vec<Want> = mapped.iter().map(|&w| Want::new(BAG_WANTS[w].0, BAG_WANTS[w].1)).collect();
        let options = AlignOptions {
            clock: match clock {
                0 => Clock::First,
                k => Clock::Of(wants[k.min(wants.len()) - 1].signal.clone()),
            },
            hold,
            turn: None,
            from_clock_start: true,
        };
        let stamp = if header { log::Stamp::Header } else { log::Stamp::Log };
        bag_same_as_whole(&path, &wants, stamp, &options, stop);
    }
}

/// A data log cut short is told before its first row, as reading it whole tells it: a
/// command whose output is closed early (`| head -1`) still warns of the cut.
#[test]
fn a_cut_is_told_before_the_first_row() {
    let mut log = Log::new();
    log.start(1, "/x", "double")
        .start(2, "/y", "double")
        .start(3, "/phi", "double");
    for k in 0..50_000u64 {
        for id in 1..=3 {
            log.double(id, 1000 + 10_000 * k, k as f64 * 1e-3);
        }
    }
    let mut bytes = log.bytes();
    bytes.truncate(bytes.len() - 3);
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("cut.wpilog"), &bytes).unwrap();
    let robot = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/mecanum.yaml");
    let out = std::process::Command::new("bash")
        .args([
            "-c",
            "set -o pipefail; \"$B\" convert -r \"$R\" cut.wpilog --map x=/x,y=/y,phi=/phi \
             | head -1",
        ])
        .env("B", env!("CARGO_BIN_EXE_omnidrive"))
        .env("R", robot)
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    // The output (50 000 rows) is far more than a pipe holds: the command was stopped early.
    assert_eq!(out.status.code(), Some(0), "{err}");
    assert_eq!(String::from_utf8_lossy(&out.stdout).lines().count(), 1);
    assert!(
        err.contains("the log is cut short inside the record at byte"),
        "{err}"
    );
}
