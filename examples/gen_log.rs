//! Writes the same N samples at 100 Hz as a robot log and as CSV, for the benchmark of the log
//! readers (`scripts/bench_logs.sh`). Usage: `gen_log N DIR`. Writes in DIR:
//! - `pose.wpilog` (one `struct:Pose2d` entry, `/Odometry/Robot`, with its schemas) and
//!   `pose.csv` (t,x,y,phi): the path of `gen_path`;
//! - `wheels.wpilog` (five `double` entries: `/Drive/FL/Position` … and `/Gyro/Yaw`) and
//!   `wheels.csv` (t,pos_fl,pos_fr,pos_rl,pos_rr,gyro);
//! - `wheels.mcap` (sensor_msgs/JointState on `/omnidrive/wheels`, written by omnidrive's own
//!   writer: velocity = the wheel speeds) and `speeds.csv` (t,omega_fl,…).
//!
//! The times are whole microseconds, so the CSV's `t` (µs / 1e6, shortest text) is the very
//! double the log's timestamps give.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// A minimal DataLog v1.0 writer: every record with a 4-byte entry id, a 4-byte payload size
/// and an 8-byte timestamp (header byte 0x7F).
struct DataLog<W: Write> {
    out: W,
}

impl<W: Write> DataLog<W> {
    fn new(mut out: W) -> std::io::Result<Self> {
        out.write_all(b"WPILOG")?;
        out.write_all(&0x0100u16.to_le_bytes())?;
        out.write_all(&0u32.to_le_bytes())?;
        Ok(DataLog { out })
    }

    fn record(&mut self, entry: u32, t_us: u64, payload: &[u8]) -> std::io::Result<()> {
        self.out.write_all(&[0x7F])?;
        self.out.write_all(&entry.to_le_bytes())?;
        self.out.write_all(&(payload.len() as u32).to_le_bytes())?;
        self.out.write_all(&t_us.to_le_bytes())?;
        self.out.write_all(payload)
    }

    fn start(&mut self, entry: u32, name: &str, kind: &str) -> std::io::Result<()> {
        let mut p = vec![0u8];
        p.extend(entry.to_le_bytes());
        for text in [name, kind, ""] {
            p.extend((text.len() as u32).to_le_bytes());
            p.extend(text.as_bytes());
        }
        self.record(0, 0, &p)
    }
}

fn path(t: f64) -> [f64; 3] {
    [
        3.0 * (0.05 * t).sin(),
        1.5 * (0.1 * t).sin(),
        0.8 * (0.03 * t).sin() + 0.001 * t,
    ]
}

fn wheels(t: f64) -> [f64; 5] {
    [
        20.0 * (0.05 * t).sin() + 3.0 * t,
        -15.0 * (0.07 * t).sin() + 2.0 * t,
        12.0 * (0.04 * t).sin() + 2.5 * t,
        -9.0 * (0.06 * t).sin() + 1.0 * t,
        0.8 * (0.03 * t).sin() + 0.001 * t,
    ]
}

fn csv_line(out: &mut impl Write, values: &[f64]) -> std::io::Result<()> {
    let mut buf = ryu::Buffer::new();
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            out.write_all(b",")?;
        }
        out.write_all(buf.format(*v).as_bytes())?;
    }
    out.write_all(b"\n")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let n: u64 = args
        .next()
        .and_then(|a| a.parse().ok())
        .unwrap_or(1_000_000);
    let dir = args.next().unwrap_or_else(|| ".".into());
    let dir = Path::new(&dir);
    let file = |name: &str| -> std::io::Result<BufWriter<File>> {
        Ok(BufWriter::with_capacity(
            1 << 16,
            File::create(dir.join(name))?,
        ))
    };
    let time = |k: u64| (k * 10_000, (k * 10_000) as f64 / 1e6);

    let mut log = DataLog::new(file("pose.wpilog")?)?;
    let schemas = [
        ("Pose2d", "Translation2d translation;Rotation2d rotation"),
        ("Translation2d", "double x;double y"),
        ("Rotation2d", "double value"),
    ];
    for (k, (name, schema)) in schemas.iter().enumerate() {
        let id = k as u32 + 1;
        log.start(id, &format!("/.schema/struct:{name}"), "structschema")?;
        log.record(id, 0, schema.as_bytes())?;
    }
    log.start(10, "/Odometry/Robot", "struct:Pose2d")?;
    let mut csv = file("pose.csv")?;
    writeln!(csv, "t,x,y,phi")?;
    for k in 0..n {
        let (us, t) = time(k);
        let p = path(t);
        let payload: Vec<u8> = p.iter().flat_map(|v| v.to_le_bytes()).collect();
        log.record(10, us, &payload)?;
        csv_line(&mut csv, &[t, p[0], p[1], p[2]])?;
    }
    log.out.flush()?;
    csv.flush()?;

    let mut log = DataLog::new(file("wheels.wpilog")?)?;
    let names = [
        "/Drive/FL/Position",
        "/Drive/FR/Position",
        "/Drive/RL/Position",
        "/Drive/RR/Position",
        "/Gyro/Yaw",
    ];
    for (k, name) in names.iter().enumerate() {
        log.start(k as u32 + 1, name, "double")?;
    }
    let mut csv = file("wheels.csv")?;
    writeln!(csv, "t,pos_fl,pos_fr,pos_rl,pos_rr,gyro")?;
    for k in 0..n {
        let (us, t) = time(k);
        let w = wheels(t);
        for (e, v) in w.iter().enumerate() {
            log.record(e as u32 + 1, us, &v.to_le_bytes())?;
        }
        csv_line(&mut csv, &[t, w[0], w[1], w[2], w[3], w[4]])?;
    }
    log.out.flush()?;
    csv.flush()?;

    // Wheel speeds: the derivatives of the positions above.
    let speeds = |t: f64| {
        [
            (0.05 * t).cos() + 3.0,
            -1.05 * (0.07 * t).cos() + 2.0,
            0.48 * (0.04 * t).cos() + 2.5,
            -0.54 * (0.06 * t).cos() + 1.0,
        ]
    };
    let wheel_names: Vec<String> = ["fl", "fr", "rl", "rr"].map(String::from).to_vec();
    let mut rows = (0..n).map(|k| {
        let (us, t) = time(k);
        omnidrive::log::bag::JointRow {
            t: us as i64 * 1000,
            velocity: speeds(t).to_vec(),
            effort: Vec::new(),
        }
    });
    let bag = File::create(dir.join("wheels.mcap"))?;
    omnidrive::log::bag::write_joint_states(BufWriter::new(bag), &wheel_names, &mut rows)?;
    let mut csv = file("speeds.csv")?;
    writeln!(csv, "t,omega_fl,omega_fr,omega_rl,omega_rr")?;
    for k in 0..n {
        let (_, t) = time(k);
        let s = speeds(t);
        csv_line(&mut csv, &[t, s[0], s[1], s[2], s[3]])?;
    }
    csv.flush()?;
    Ok(())
}
