//! Robot logs on the command line: a data log or a bag read into a table of our columns
//! (`--map`, `--topic`, `--clock`, `--hold`, `--log-time`), which every command then reads as
//! it reads a CSV file; errors in those rows told at the log's time, not at a line; and
//! `inspect`, what a user runs first.

use std::io::Read;
use std::sync::{Arc, Mutex};

use anyhow::{Context, Result};
use omnidrive::io::{Columns, Table};
use omnidrive::log::{
    self, AlignOptions, Clock, Dropped, Inventory, RowClock, Series, Stamp, Streamed, Tell, Told,
    Want, bag,
};
use omnidrive::planner::Format;

use crate::cli::ColumnArgs;
use crate::config::{Source, Stream};
use crate::exit::{BadInput, Usage};

/// How a log's signals become rows: the column map (our name, the entry or topic), the
/// clock, and the rest of the log flags.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LogOptions {
    /// (our name, the entry or topic and field), from `--map`.
    pub map: Vec<(String, String)>,
    pub clock: Option<String>,
    pub hold: bool,
    pub topic: Option<String>,
    pub stamp: Stamp,
    /// No warnings (convert's `--quiet`).
    pub quiet: bool,
}

impl ColumnArgs {
    /// The log flags, with the column map already parsed into `columns`.
    pub fn log_options(&self, columns: &Columns) -> LogOptions {
        LogOptions {
            map: columns
                .pairs()
                .map(|(o, t)| (o.to_string(), t.to_string()))
                .collect(),
            clock: self.clock.clone(),
            hold: self.hold,
            topic: self.topic.clone(),
            stamp: if self.log_time {
                Stamp::Log
            } else {
                Stamp::Header
            },
            quiet: false,
        }
    }

    /// Refuses the log flags for an input that is not a log, and the CSV flags for one that
    /// is.
    pub fn check_for(&self, format: Format, name: &str) -> std::result::Result<(), Usage> {
        let log_flag = [
            (self.clock.is_some(), "--clock"),
            (self.hold, "--hold"),
            (self.topic.is_some(), "--topic"),
            (self.log_time, "--log-time"),
        ];
        if !format.is_log() {
            if let Some((_, flag)) = log_flag.iter().find(|(given, _)| *given) {
                return Err(Usage::new(format!(
                    "{flag} reads a robot log (.wpilog, .mcap or a rosbag2 folder); {name} is \
                     not one"
                )));
            }
            return Ok(());
        }
        let csv_flag = [
            (self.time_unit != crate::cli::TimeUnit::S, "--time-unit"),
            (self.delimiter.is_some(), "--delimiter"),
            (
                self.time_origin != crate::cli::TimeOrigin::File,
                "--time-origin",
            ),
        ];
        if let Some((_, flag)) = csv_flag.iter().find(|(given, _)| *given) {
            return Err(Usage::new(format!(
                "{flag} applies to CSV; {name} is a robot log (its times are its own)"
            )));
        }
        if format == Format::Wpilog && (self.topic.is_some() || self.log_time) {
            let flag = if self.topic.is_some() {
                "--topic"
            } else {
                "--log-time"
            };
            return Err(Usage::new(format!(
                "{flag} reads a ROS 2 bag; {name} is a WPILib data log: name its entries with \
                 --map"
            )));
        }
        Ok(())
    }
}

/// A log's rows as a command reads them, and what locates an error in them.
pub struct LogRows {
    pub table: Table,
    pub at: RowTimes,
    /// False for a planned Path without stamps: geometry only (for `retime`).
    pub timed: bool,
}

/// Each row's time, and the signal whose times the rows are.
#[derive(Debug, Clone)]
pub struct RowTimes {
    clock: String,
    /// The table's column names.
    names: Vec<String>,
    t: RowClock,
}

impl RowTimes {
    /// What `t` counts from, ns (a bag's clock's first sample; 0 for a data log).
    pub fn origin(&self) -> i64 {
        self.t.origin()
    }

    /// The log's own error, if it has one (read whole to know it when the command stopped
    /// reading early): see [`RowClock::settle`].
    pub fn verdict(&self) -> Option<omnidrive::Error> {
        self.t.settle()
    }

    /// A command's error at a row of a log's table, told at the row's time and clock sample
    /// (the table's "line" is the row's index plus two, as if it had a header).
    pub fn locate(&self, e: omnidrive::Error) -> anyhow::Error {
        let at = |line: u64| {
            let row = line.saturating_sub(2) as usize;
            match self.t.time(row) {
                Some(t) => format!("t = {t} s (row {} on the clock '{}')", row + 1, self.clock),
                None => format!("row {}", row + 1),
            }
        };
        // The log's own error comes first, as when it was read whole before any row.
        if let Some(log) = self.t.settle() {
            return log.into();
        }
        match e {
            omnidrive::Error::Row { line, problem } => {
                BadInput(format!("{}: {problem}", at(line))).into()
            }
            e @ omnidrive::Error::Derivative { line, .. } => {
                let shown = e.to_string();
                let rest = shown.split_once(": ").map_or(shown.as_str(), |(_, r)| r);
                BadInput(format!("{}: {rest}", at(line))).into()
            }
            omnidrive::Error::Cell {
                line,
                column,
                value,
                problem,
            } => BadInput(format!(
                "{}, column '{column}': {}",
                at(line),
                problem.describe(&value)
            ))
            .into(),
            // The table's names are the mapped ones: a missing column is a name to map.
            omnidrive::Error::Header { problem, .. } => BadInput(format!(
                "the columns read from the log ({}): {problem}; map the others with --map \
                 NAME=ENTRY[.FIELD] or NAME=TOPIC[.FIELD]",
                self.names.join(", ")
            ))
            .into(),
            e => e.into(),
        }
    }
}

/// Reads the log `source` into rows of our columns, warning (unless `quiet`) about rows
/// dropped at the ends. `turn` is a full turn in the heading unit (angles are unwrapped by
/// it).
pub fn read(source: &Source, turn: f64) -> Result<LogRows> {
    let name = source.name();
    let options = &source.log;
    let wants: Vec<Want> = options
        .map
        .iter()
        .map(|(ours, signal)| Want::new(ours, signal))
        .collect();
    if let Some((ours, _)) = options.map.iter().find(|(o, _)| o == "t") {
        return Err(Usage::new(format!(
            "--map {ours}=…: a log's times are its own timestamps; map its other columns"
        ))
        .into());
    }
    // Without --clock the first series is the clock: --topic's trajectory comes first.
    let align = AlignOptions {
        clock: options.clock.clone().map_or(Clock::First, Clock::Of),
        hold: options.hold,
        turn: Some(turn),
        from_clock_start: source.format == Format::Bag,
    };
    let (tell, failed) = warnings(&name, options.quiet);
    let (streamed, timed) = match source.format {
        Format::Wpilog => {
            let bytes = whole(&source.stream)?;
            if wants.is_empty() {
                let inventory = log::wpilog::inventory(&bytes).with_context(|| name.clone())?;
                return Err(BadInput(unmapped(&name, &inventory, false)).into());
            }
            let streamed = if crate::exit::strict() {
                // Warnings are errors: read whole, so that each is told (and fails the run)
                // before any row, as it is without streaming.
                let read = log::wpilog::read(&bytes, &wants).with_context(|| name.clone())?;
                if let Some(at) = read.truncated_at {
                    crate::exit::warn_unless(
                        options.quiet,
                        format_args!("{}", cut_words(&name, at)),
                    )?;
                }
                log::stream::stream(read.series, &align, tell)
            } else {
                log::wpilog::stream(bytes, &wants, &align, tell)
            };
            (streamed.with_context(|| name.clone())?, true)
        }
        Format::Bag => {
            let bag = open_bag(source)?;
            let (wanted, timed) = bag_wants(&bag, source, wants)?;
            let streamed = match wanted {
                // Warnings are errors: read whole, so that each is told (and fails the run)
                // before any row, as it is without streaming.
                Wanted::All(wants) if !crate::exit::strict() => {
                    bag.stream(&wants, options.stamp, &align, tell)
                }
                wanted => {
                    let series = bag_series(&bag, source, wanted)?;
                    log::stream::stream(series, &align, tell)
                }
            };
            (streamed.with_context(|| name.clone())?, timed)
        }
        _ => unreachable!("only logs are read here"),
    };
    // A warning told before any row that --strict makes an error.
    if let Some(strict) = lock(&failed).take() {
        return Err(strict.into());
    }
    let Streamed { table, clock, rows } = streamed;
    let names = table.names().to_vec();
    Ok(LogRows {
        table,
        at: RowTimes {
            clock,
            names,
            t: rows,
        },
        timed,
    })
}

/// A warning that `--strict` made an error, kept by the one who heard it.
type Failed = Arc<Mutex<Option<crate::exit::Strict>>>;

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// What a log's reading tells on the way: a cut, rows dropped at the ends (unless `quiet`);
/// a warning that `--strict` makes an error is kept in the slot returned (with `--strict` a
/// log is read whole, so that it is told before any row).
fn warnings(name: &str, quiet: bool) -> (Tell, Failed) {
    let failed = Failed::default();
    let slot = Arc::clone(&failed);
    let name = name.to_string();
    let tell: Tell = Box::new(move |told| {
        let said = match told {
            Told::Cut { at } => {
                crate::exit::warn_unless(quiet, format_args!("{}", cut_words(&name, at)))
            }
            Told::Dropped { clock, dropped } => warn_dropped(&name, clock, dropped, quiet),
        };
        if let Err(strict) = said {
            lock(&slot).get_or_insert(strict);
        }
    });
    (tell, failed)
}

/// The warning for a data log cut short inside the record at byte `at`.
fn cut_words(name: &str, at: u64) -> String {
    format!("{name}: {}", log::cut_words(at))
}

/// The bag `source` names (a file or a rosbag2 folder) opened, a file cut short warned of.
fn open_bag(source: &Source) -> Result<bag::Bag> {
    let name = source.name();
    let Stream::File(path) = &source.stream else {
        return Err(Usage::new(
            "a ROS 2 bag is read from its file or folder, not from standard input",
        )
        .into());
    };
    let bag = bag::Bag::open(path).with_context(|| name.clone())?;
    for damage in bag.damage() {
        crate::exit::warn_unless(source.log.quiet, format_args!("{name}: {damage}"))?;
    }
    Ok(bag)
}

/// What is read of a bag: the series of these wants (`--topic`'s trajectory first: its
/// times are the clock unless `--clock` says otherwise), or a planned Path's poses (its last
/// message, read) and then these.
enum Wanted {
    All(Vec<Want>),
    Path(bag::Trajectory, Vec<Want>),
}

/// What `source`'s options read of `bag`, and whether its rows are timed (false for a
/// planned Path without stamps).
fn bag_wants(bag: &bag::Bag, source: &Source, wants: Vec<Want>) -> Result<(Wanted, bool)> {
    let name = source.name();
    let Some(topic) = &source.log.topic else {
        if wants.is_empty() {
            let inventory = bag.inventory().with_context(|| name.clone())?;
            return Err(BadInput(unmapped(&name, &inventory, true)).into());
        }
        return Ok((Wanted::All(wants), true));
    };
    match bag.trajectory_wants(topic).with_context(|| name.clone())? {
        Some(mut all) => {
            all.extend(wants);
            Ok((Wanted::All(all), true))
        }
        None => {
            let path = bag
                .trajectory(topic, source.log.stamp)
                .with_context(|| name.clone())?;
            let timed = path.timed;
            Ok((Wanted::Path(path, wants), timed))
        }
    }
}

/// The series of what is wanted of `bag`, read whole.
fn bag_series(bag: &bag::Bag, source: &Source, wanted: Wanted) -> Result<Vec<Series>> {
    let name = source.name();
    let stamp = source.log.stamp;
    let (mut series, wants) = match wanted {
        Wanted::All(wants) => (Vec::new(), wants),
        Wanted::Path(path, wants) => {
            let mut series = path.series;
            if !path.timed {
                // A Path without stamps: its poses one second apart, geometry only.
                for s in &mut series {
                    for (k, t) in s.times.iter_mut().enumerate() {
                        *t = k as i64 * 1_000_000_000;
                    }
                }
            }
            (series, wants)
        }
    };
    if !wants.is_empty() {
        series.extend(bag.series(&wants, stamp).with_context(|| name.clone())?);
    }
    Ok(series)
}

/// A data log's bytes, whole: a file mapped, standard input read.
enum Bytes {
    Mapped(memmap2::Mmap),
    Read(Vec<u8>),
}

impl std::ops::Deref for Bytes {
    type Target = [u8];

    fn deref(&self) -> &[u8] {
        match self {
            Bytes::Mapped(map) => map,
            Bytes::Read(bytes) => bytes,
        }
    }
}

/// The bytes of a data log: a regular file is mapped (a log of 100 MB is not copied), anything
/// else read whole.
fn whole(stream: &Stream) -> Result<Bytes> {
    if let Stream::File(path) = stream
        && std::fs::metadata(path).is_ok_and(|m| m.is_file() && m.len() > 0)
    {
        let file = crate::files::open(path)?;
        // SAFETY: the map is only read, as a byte slice. A log rewritten by another process
        // while it is read gives wrong bytes (or a bus error if it is cut shorter), as for any
        // reader of a mapped file; nothing here writes through it.
        let map = unsafe { memmap2::Mmap::map(&file) }
            .with_context(|| format!("{}: cannot map", path.display()))?;
        return Ok(Bytes::Mapped(map));
    }
    let mut bytes = Vec::new();
    crate::files::reader(stream)?
        .read_to_end(&mut bytes)
        .with_context(|| stream.name())?;
    Ok(Bytes::Read(bytes))
}

/// The error for a log read without a map: what it holds, and how to say which is which.
fn unmapped(name: &str, inventory: &Inventory, bag: bool) -> String {
    let how = if bag {
        "say which topic is the trajectory with --topic, or which topics and fields are our \
         columns with --map (e.g. --map pos_fl=/joint_states.front_left_wheel_joint,\
         gyro=/imu/data)"
    } else {
        "say which entries are our columns with --map (e.g. --map \
         x=/Odometry/Robot.translation.x,pos_fl=/Drive/FL/Position,gyro=/Gyro/Yaw)"
    };
    let mut text = format!("{name} is a {}: {how}; it holds:", inventory.kind);
    for item in inventory.items.iter().take(20) {
        text += &format!("\n  {} ({}, {})", item.name, item.kind, item.count);
    }
    if inventory.items.len() > 20 {
        text += &format!(
            "\n  … and {} more (omnidrive inspect lists them all)",
            inventory.items.len() - 20
        );
    }
    text
}

/// Warns about the rows of the clock dropped at the ends because a signal had no sample
/// around them.
fn warn_dropped(
    name: &str,
    clock: &str,
    dropped: &[Dropped],
    quiet: bool,
) -> Result<(), crate::exit::Strict> {
    for said in log::dropped_words(clock, dropped) {
        crate::exit::warn_unless(quiet, format_args!("{name}: {said}"))?;
    }
    Ok(())
}

/// `omnidrive inspect`: a log's entries or a bag's topics, with their types, counts and
/// time spans.
pub fn inspect(path: &std::path::Path, out: &mut dyn std::io::Write) -> Result<()> {
    let name = path.display().to_string();
    let inventory = match Format::of_path(path) {
        Format::Wpilog => {
            let bytes = whole(&Stream::File(path.to_path_buf()))?;
            let (inventory, cut) =
                log::wpilog::inventory_and_cut(&bytes).with_context(|| name.clone())?;
            if let Some(at) = cut {
                crate::exit::warn(format_args!(
                    "{name}: the log is cut short inside the record at byte {at}: listed up to \
                     the record before it"
                ))?;
            }
            inventory
        }
        Format::Bag => {
            let bag = bag::Bag::open(path).with_context(|| name.clone())?;
            for damage in bag.damage() {
                crate::exit::warn(format_args!("{name}: {damage}"))?;
            }
            bag.inventory().with_context(|| name.clone())?
        }
        _ => {
            return Err(BadInput(format!(
                "{name}: inspect reads a WPILib data log (.wpilog) or a ROS 2 bag (.mcap, or \
                 a rosbag2 folder)"
            ))
            .into());
        }
    };
    write!(out, "{}", InventoryTable(&inventory))?;
    Ok(())
}

/// An inventory as `inspect` prints it: one line per entry or topic, in columns.
struct InventoryTable<'a>(&'a Inventory);

impl std::fmt::Display for InventoryTable<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let inventory = self.0;
        let (what, many) = if inventory.kind.contains("bag") {
            ("topic", "topics")
        } else {
            ("entry", "entries")
        };
        let count = inventory.items.len();
        let said = if count == 1 { what } else { many };
        writeln!(f, "{}: {count} {said}", inventory.kind)?;
        let seconds = |ns: i64| format!("{:.6}", ns as f64 / 1e9);
        let rows: Vec<[String; 5]> = inventory
            .items
            .iter()
            .map(|i| {
                let (first, last) = match i.span {
                    Some((a, b)) => (seconds(a), seconds(b)),
                    None => ("-".into(), "-".into()),
                };
                // A name is printed as text: a control character in it could fake a row.
                let shown = |s: &str| {
                    if s.chars().any(char::is_control) {
                        s.escape_debug().to_string()
                    } else {
                        s.to_string()
                    }
                };
                [
                    shown(&i.name),
                    shown(&i.kind),
                    i.count.to_string(),
                    first,
                    last,
                ]
            })
            .collect();
        // The times a record or message was logged (a bag's header stamps may differ).
        let head = [what, "type", "count", "first logged (s)", "last logged (s)"].map(String::from);
        let mut width = head.clone().map(|h| h.chars().count());
        for r in &rows {
            for (w, cell) in width.iter_mut().zip(r) {
                *w = (*w).max(cell.chars().count());
            }
        }
        for r in std::iter::once(&head).chain(&rows) {
            let line = format!(
                "{:<w0$}  {:<w1$}  {:>w2$}  {:>w3$}  {:>w4$}",
                r[0],
                r[1],
                r[2],
                r[3],
                r[4],
                w0 = width[0],
                w1 = width[1],
                w2 = width[2],
                w3 = width[3],
                w4 = width[4]
            );
            writeln!(f, "{}", line.trim_end())?;
        }
        Ok(())
    }
}

/// Refuses an output named as a log that `command` does not write: only `convert` and
/// `odometry` write bags, and nothing writes a data log (they would get CSV text under that
/// name).
pub fn refuse_log_output(output: &Stream, command: &str, writes_bags: bool) -> Result<()> {
    let Stream::File(path) = output else {
        return Ok(());
    };
    let format = Format::of_name(path);
    let what = match format {
        Format::Wpilog => "a WPILib data log",
        Format::Bag if !writes_bags => "a ROS 2 bag",
        _ => return Ok(()),
    };
    Err(Usage::new(format!(
        "{}: {command} does not write {what} (convert and odometry write bags, nothing writes a \
         data log)",
        path.display()
    ))
    .into())
}

/// True when `stream` is a file named `.mcap`: a command writes a bag there.
pub fn writes_bag(stream: &Stream) -> bool {
    matches!(stream, Stream::File(p) if Format::of_name(p) == Format::Bag)
}

/// The columns of a CSV written by a command, by name, and its rows.
struct Written {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Written {
    fn read(csv: &[u8], delimiter: u8) -> omnidrive::Result<Written> {
        let mut reader = omnidrive::io::CsvIn::new(csv, delimiter)?;
        let names = reader.names().to_vec();
        let mut record = omnidrive::io::Record::default();
        let mut rows = Vec::new();
        while let Some(line) = reader.next_record(&mut record)? {
            let row = (0..names.len())
                .map(|k| record.number(k, line, &names[k]))
                .collect::<omnidrive::Result<Vec<f64>>>()?;
            rows.push(row);
        }
        Ok(Written { names, rows })
    }

    fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// Seconds as the nanoseconds of a message's stamp, counted from `origin` (ns).
fn stamp(t: f64, origin: i64) -> i64 {
    origin + (t * 1e9).round() as i64
}

/// `convert`'s CSV (t, omega_<wheel>…, torque_<wheel>…) written as a bag of JointState
/// messages on `/omnidrive/wheels`, stamped `origin` + t.
pub fn write_wheels(
    (csv, delimiter): (&[u8], u8),
    origin: i64,
    out: &mut dyn std::io::Write,
) -> Result<()> {
    let written = Written::read(csv, delimiter)?;
    let wheels: Vec<String> = written
        .names
        .iter()
        .filter_map(|n| n.strip_prefix("omega_").map(str::to_string))
        .collect();
    let column = |prefix: &str| -> Vec<usize> {
        wheels
            .iter()
            .filter_map(|w| written.column(&format!("{prefix}{w}")))
            .collect()
    };
    let (omega, torque) = (column("omega_"), column("torque_"));
    let Some(t) = written.column("t") else {
        anyhow::bail!("convert's output lacks its t column");
    };
    let mut rows = written.rows.iter().map(|r| bag::JointRow {
        t: stamp(r[t], origin),
        velocity: omega.iter().map(|&k| r[k]).collect(),
        effort: torque.iter().map(|&k| r[k]).collect(),
    });
    let mut bytes = std::io::Cursor::new(Vec::new());
    bag::write_joint_states(&mut bytes, &wheels, &mut rows)?;
    out.write_all(bytes.get_ref())?;
    Ok(())
}

/// `odometry`'s CSV (t, x, y, phi, dx, dy, dphi: the twist in the world frame) written as a
/// bag of Odometry messages on `/omnidrive/odom`, the twist turned into the body frame as ROS
/// wants it, stamped `origin` + t. With `over_intervals` (encoder positions) a row's twist is
/// the chord of the interval ending at it, turned by the interval's middle heading (the arc's
/// chord direction, to second order); else it is at the row, turned by the row's heading.
pub fn write_odometry(
    (csv, delimiter): (&[u8], u8),
    origin: i64,
    over_intervals: bool,
    out: &mut dyn std::io::Write,
) -> Result<()> {
    let written = Written::read(csv, delimiter)?;
    let k = ["t", "x", "y", "phi", "dx", "dy", "dphi"].map(|n| written.column(n));
    let [
        Some(t),
        Some(x),
        Some(y),
        Some(phi),
        Some(dx),
        Some(dy),
        Some(dphi),
    ] = k
    else {
        anyhow::bail!("odometry's output lacks a column of t,x,y,phi,dx,dy,dphi");
    };
    let mut rows = written.rows.iter().enumerate().map(|(k, r)| {
        // The first row takes the first interval's twist, as odometry writes it.
        let j = k.max(1);
        let heading = match written.rows.get(j) {
            Some(end) if over_intervals => 0.5 * (written.rows[j - 1][phi] + end[phi]),
            _ => r[phi],
        };
        let (sin, cos) = heading.sin_cos();
        bag::OdomRow {
            t: stamp(r[t], origin),
            pose: [r[x], r[y], r[phi]],
            twist: [
                cos * r[dx] + sin * r[dy],
                -sin * r[dx] + cos * r[dy],
                r[dphi],
            ],
        }
    });
    let mut bytes = std::io::Cursor::new(Vec::new());
    bag::write_odometry(&mut bytes, &mut rows)?;
    out.write_all(bytes.get_ref())?;
    Ok(())
}
