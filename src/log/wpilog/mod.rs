//! WPILib DataLog files (`.wpilog`, DataLog v1.0 of WPILib's `datalog.adoc`; AdvantageKit
//! writes the same format), with `struct:` entries decoded by the schemas the file carries
//! (`struct.adoc`, in its `/.schema/struct:NAME` entries).
//!
//! Entry types read as numbers: `double`, `float`, `int64`, `boolean`, their arrays
//! (`double[]` …, one element each), and `struct:NAME` and `struct:NAME[]` for any struct
//! whose schema the file has: WPILib's Pose2d, Rotation2d, Translation2d, ChassisSpeeds,
//! MecanumDriveWheelPositions, MecanumDriveWheelSpeeds and the rest, and a team's own, read
//! from the schema text (members of every integer and float type and `bool`, fixed arrays,
//! nested structs, enums as their integer, bit-fields; `char` members hold no number).
//!
//! Two passes over the bytes, both cheap: the first reads only record headers and control
//! and schema records (what [`inventory`] lists, and every schema whatever its place in the
//! file), the second decodes the wanted entries' records alone, each through an extractor
//! (payload shape, byte offset, number type) worked out once per entry and schema. Nothing
//! is allocated per record beyond the output.

mod layout;
mod pack;
mod records;
mod resolve;
mod scan;
mod schema;
mod streamed;

use std::collections::{HashMap, HashSet};

use records::{Control, Cut, Ids, Records, control};
use resolve::{Extract, Misfit, entry_of, extract};
use schema::Schemas;
pub use streamed::stream;

use super::{Inventory, Item, Series, Want};
use crate::error::{Result, WpilogError, WpilogProblem};

/// The prefix of the names of the entries that carry struct schemas.
const SCHEMA_PREFIX: &str = "/.schema/struct:";

/// The entries of the log in `bytes`, in the order the file first starts them (an entry
/// started again, with the same name and type, is one item). A log cut short lists the
/// records before the cut.
pub fn inventory(bytes: &[u8]) -> Result<Inventory> {
    inventory_and_cut(bytes).map(|(inventory, _)| inventory)
}

/// [`inventory`], and the byte where the log is cut short inside a record, if it is (what
/// [`Read::truncated_at`] says), from the same single pass.
pub fn inventory_and_cut(bytes: &[u8]) -> Result<(Inventory, Option<u64>)> {
    let scan = Scan::of(bytes)?;
    let mut items: Vec<Item> = Vec::new();
    let mut seen: HashMap<(&str, &str), usize> = HashMap::new();
    for started in &scan.starts {
        let span = match started.span {
            Some((a, b)) => Some((ns(a, started)?, ns(b, started)?)),
            None => None,
        };
        match seen.get(&(started.name.as_str(), started.kind.as_str())) {
            Some(&k) => {
                let item = &mut items[k];
                item.count += started.count;
                item.span = match (item.span, span) {
                    (Some((a, b)), Some((c, d))) => Some((a.min(c), b.max(d))),
                    (a, b) => a.or(b),
                };
            }
            None => {
                seen.insert((&started.name, &started.kind), items.len());
                items.push(Item {
                    name: started.name.clone(),
                    kind: started.kind.clone(),
                    count: started.count,
                    span,
                });
            }
        }
    }
    let inventory = Inventory {
        kind: "WPILib data log",
        items,
    };
    Ok((inventory, scan.cut.map(|c| c.offset as u64)))
}

/// What [`read`] gives: the series, and where the file was cut short, if it was.
#[derive(Debug, Clone, PartialEq)]
pub struct Read {
    /// One series per want, in the wants' order.
    pub series: Vec<Series>,
    /// The byte offset of a record the file ends inside: the records before it are read,
    /// and the caller should say so.
    pub truncated_at: Option<u64>,
}

/// The series `wants` name, decoded from the log in `bytes` (only the wanted entries'
/// records): one [`Series`] per want, in order, times in ns (the log's µs × 1000), sorted by
/// time stably (equal times are kept). An error if the log is cut short: [`read`] reads up to
/// the cut.
///
/// A want's signal is an entry name, the longest of the file's that is a prefix of it followed
/// by its end, `.` or `[`; what follows is a field path into a struct entry
/// (`/Odometry/Robot.translation.x`, nested structs and fixed arrays: `.arr[2]`) or an element
/// of an array entry (`/Drive/Positions[1]` of a `double[]`, `float[]`, `int64[]`,
/// `boolean[]`; `/Poses[1].rotation.value` of a `struct:Pose2d[]`). A scalar entry (`double`,
/// `float`, `int64`, `boolean`) needs nothing after its name.
///
/// A struct entry mapped without a field gives the one numeric field our column's name picks,
/// tried in this order: the field whose name (or path) is ours (a Pose2d's `translation.x`
/// for `x`, a Translation2d's `y` for `y`); a ChassisSpeeds, robot-relative in WPILib, gives
/// its `vx`, `vy`, `omega` for our body twist `vx_body`, `vy_body`, `omega` only; for an angle
/// (`phi`, `heading`, `theta`, `yaw`, `gyro`) the one field under a `rotation` (a Pose2d's
/// `rotation.value`); for a wheel's column (`pos_<w>`, `omega_<w>`, `v_<w>`) the field named
/// `<w>`, or its long name for `fl`, `fr`, `rl`, `rr` (`front_left` … `rear_right` of
/// MecanumDriveWheelPositions and MecanumDriveWheelSpeeds; `bl`, `br` as rear); else the
/// struct's only numeric field (a Rotation2d's `value`). Otherwise the error lists the fields.
/// Values are as recorded: WPILib's wheel positions are metres, our `pos_<w>` radians.
pub fn series(bytes: &[u8], wants: &[Want]) -> Result<Vec<Series>> {
    let (read, cut) = read_to_cut(bytes, wants)?;
    match cut {
        Some(cut) => Err(cut.error().into()),
        None => Ok(read.series),
    }
}

/// [`series`], up to the end of the last whole record of a log cut short (reported in
/// [`Read::truncated_at`]).
pub fn read(bytes: &[u8], wants: &[Want]) -> Result<Read> {
    read_to_cut(bytes, wants).map(|(read, _)| read)
}

/// [`read`], and the cut.
fn read_to_cut(bytes: &[u8], wants: &[Want]) -> Result<(Read, Option<Cut>)> {
    let mut scan = Scan::of(bytes)?;
    let plans = scan.plans(wants)?;
    let mut out: Vec<Series> = wants
        .iter()
        .map(|w| Series {
            ours: w.ours.clone(),
            signal: w.signal.clone(),
            ..Series::default()
        })
        .collect();
    for (k, plan) in plans.iter().enumerate() {
        for e in plan {
            out[e.want].radians = e.radians;
            out[e.want].times.reserve(scan.starts[k].count as usize);
            out[e.want].values.reserve(scan.starts[k].count as usize);
        }
    }
    decode(bytes, &scan, &plans, &mut |want, t, value| {
        let s = &mut out[want];
        s.times.push(t);
        s.values.push(value);
        true
    })?;
    for s in &mut out {
        sort_by_time(s);
    }
    let read = Read {
        series: out,
        truncated_at: scan.cut.map(|c| c.offset as u64),
    };
    Ok((read, scan.cut))
}

/// The second pass: every wanted record's numbers, in file order, to `sink` (the want, the
/// time in ns, the value), until it says stop (false).
fn decode(
    bytes: &[u8],
    scan: &Scan,
    plans: &[Vec<Extract>],
    sink: &mut impl FnMut(usize, i64, f64) -> bool,
) -> Result<()> {
    Decoding::new(scan).run(bytes, scan, plans, sink, usize::MAX)?;
    Ok(())
}

/// Where a decoding of the records is, to go on from there ([`Decoding::run`]).
#[derive(Debug)]
struct Decoding {
    /// The next record's offset.
    pos: usize,
    ids: Ids,
    /// Entries started so far.
    starts: u32,
}

impl Decoding {
    /// From the first record.
    fn new(scan: &Scan) -> Decoding {
        Decoding {
            pos: scan.first,
            ids: Ids::default(),
            starts: 0,
        }
    }

    /// [`decode`] on from where the last run stopped, until the records end or `sink` has
    /// heard at least `samples` numbers (the record's last is then the last heard): true
    /// when records are left. `sink` returns false to stop at once (the rest of its record
    /// unheard).
    fn run(
        &mut self,
        bytes: &[u8],
        scan: &Scan,
        plans: &[Vec<Extract>],
        sink: &mut impl FnMut(usize, i64, f64) -> bool,
        samples: usize,
    ) -> Result<bool> {
        let mut records = Records::new(bytes, self.pos);
        let mut heard = 0usize;
        while heard < samples {
            let Ok(Some(r)) = records.next_record() else {
                self.pos = records.pos();
                return Ok(false);
            };
            self.pos = records.pos();
            if r.id == 0 {
                // Checked by the first pass.
                match control(r.payload) {
                    Ok(Control::Start { id, .. }) => {
                        self.ids.start(id, self.starts);
                        self.starts += 1;
                    }
                    Ok(Control::Finish { id }) => {
                        self.ids.finish(id);
                    }
                    _ => {}
                }
                continue;
            }
            let Some(k) = self.ids.get(r.id) else {
                continue;
            };
            let plan = &plans[k as usize];
            if plan.is_empty() {
                continue;
            }
            let started = &scan.starts[k as usize];
            let t = ns(r.micros, started).map_err(|e| WpilogError {
                offset: r.offset as u64,
                ..e
            })?;
            for e in plan {
                let value = e.read(r.payload).map_err(|misfit| {
                    let problem = match misfit {
                        Misfit::Size { expected } => WpilogProblem::PayloadSize {
                            kind: started.kind.clone(),
                            size: r.payload.len(),
                            expected,
                        },
                        Misfit::NoElement { len } => WpilogProblem::NoElement {
                            index: e.index,
                            len,
                        },
                    };
                    WpilogError::at(r.offset as u64, problem).in_entry(&started.name)
                })?;
                if !sink(e.want, t, value) {
                    return Ok(true);
                }
                heard += 1;
            }
        }
        Ok(true)
    }
}

/// `micros` as ns.
fn ns(micros: u64, started: &Started) -> Result<i64, WpilogError> {
    i64::try_from(micros)
        .ok()
        .and_then(|m| m.checked_mul(1000))
        .ok_or_else(|| {
            WpilogError::at(
                started.offset as u64,
                WpilogProblem::TimeTooLarge { micros },
            )
            .in_entry(&started.name)
        })
}

/// `s` in time order, equal times in the file's order.
fn sort_by_time(s: &mut Series) {
    if s.times.is_sorted() {
        return;
    }
    let mut order: Vec<usize> = (0..s.times.len()).collect();
    order.sort_by_key(|&k| s.times[k]);
    s.times = order.iter().map(|&k| s.times[k]).collect();
    s.values = order.iter().map(|&k| s.values[k]).collect();
}

/// One Start record's entry and what its records hold.
#[derive(Debug, Clone)]
struct Started {
    name: String,
    kind: String,
    count: u64,
    /// Its earliest and latest timestamp, µs.
    span: Option<(u64, u64)>,
    /// Byte offset of its Start record.
    offset: usize,
    /// The struct whose schema it carries (`/.schema/struct:NAME`).
    schema_of: Option<String>,
    /// Started while another entry of the same name was live: the two entries' records
    /// cannot be told apart by name.
    twin: bool,
    /// Its records are in time order in the file.
    ordered: bool,
}

/// The first pass: every Start, with its records' count and span, and the schemas.
#[derive(Debug)]
struct Scan {
    /// The first record's offset.
    first: usize,
    starts: Vec<Started>,
    schemas: Schemas,
    /// Where the file ends inside a record, if it does.
    cut: Option<Cut>,
}

impl Scan {
    /// For every start, what to read of its records for `wants` (nothing for most).
    fn plans(&mut self, wants: &[Want]) -> Result<Vec<Vec<Extract>>, WpilogError> {
        let mut plans: Vec<Vec<Extract>> = vec![Vec::new(); self.starts.len()];
        let mut seen: HashSet<&str> = HashSet::new();
        let mut names: Vec<&str> = Vec::new();
        for s in &self.starts {
            if seen.insert(&s.name) {
                names.push(&s.name);
            }
        }
        let names: Vec<String> = names.into_iter().map(str::to_owned).collect();
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        for (w, want) in wants.iter().enumerate() {
            let Some((entry, rest)) = entry_of(&want.signal, &refs) else {
                let present = refs
                    .iter()
                    .filter(|n| !n.starts_with(SCHEMA_PREFIX))
                    .map(|n| (*n).to_owned())
                    .collect();
                return Err(WpilogError::at(
                    self.first as u64,
                    WpilogProblem::EntryAbsent {
                        signal: want.signal.clone(),
                        present,
                    },
                ));
            };
            for (k, started) in self.starts.iter().enumerate() {
                if started.name != entry {
                    continue;
                }
                if started.twin {
                    return Err(WpilogError::at(
                        started.offset as u64,
                        WpilogProblem::BadControl {
                            why: format!(
                                "it starts a second entry '{entry}' while the first is not \
                                 finished: their records cannot be told apart by name"
                            ),
                        },
                    )
                    .in_entry(entry));
                }
                let e = extract(w, &want.ours, &started.kind, rest, &mut self.schemas)
                    .map_err(|p| WpilogError::at(started.offset as u64, p).in_entry(entry))?;
                plans[k].push(e);
            }
        }
        Ok(plans)
    }
}
