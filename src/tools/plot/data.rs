//! What a plot shows, read from a converted file: one panel per column group present, each
//! series thinned by keeping every bucket's smallest and largest value (so no spike is lost),
//! and the path with its heading.

use std::io::Read;

use crate::drive::limits::{Limit, WheelLimits};
use crate::error::{Error, Result};
use crate::io::schema::{BUS_COLUMNS, POSE_COLUMNS, TIME};
use crate::io::{Columns, CsvIn, Record, WheelGroup};

/// Points drawn per line at most (two per bucket).
pub const MAX_POINTS: usize = 4000;

/// The largest magnitude a plotted value may have: the drawing library needs finite axis
/// spans with room for ticks, and fails (or never finishes) near the end of the f64 range.
pub const MAX_PLOTTED: f64 = 1e300;

/// The column groups, in panel order: group, panel title, axis label.
pub const GROUPS: [(WheelGroup, &str, &str); 6] = [
    (WheelGroup::Omega, "Wheel speeds", "wheel speed ω [rad/s]"),
    (WheelGroup::Torque, "Wheel torques", "wheel torque T [N·m]"),
    (WheelGroup::Current, "Motor currents", "current I [A]"),
    (WheelGroup::Voltage, "Motor voltages", "voltage V [V]"),
    (WheelGroup::Load, "Normal loads", "normal load N [N]"),
    (WheelGroup::Traction, "Traction", "traction g [N]"),
];

/// Limits drawn as horizontal lines at ±value, per column group.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotLimits {
    /// (group, label, value) for every distinct limit.
    pub lines: Vec<(WheelGroup, String, f64)>,
    /// The battery's brownout voltage (SPEC 12), drawn on the bus voltage panel.
    pub brownout: Option<f64>,
    /// The battery sags (R_b > 0): the bus voltage panel is drawn even where the file's bus
    /// stays level.
    pub sags: bool,
    /// The limits of each wheel (by name) that has `wheel_friction`: its ±μ·N_i, from the
    /// file's normal loads, is drawn on the traction panel.
    pub grip: Vec<(String, WheelLimits)>,
}

impl PlotLimits {
    /// The limits `robot` gives: max_speed, the motor's free speed at the battery voltage,
    /// max_torque, the battery voltage and the current limit (of all the motors of a wheel),
    /// each distinct value once; and the traction limit μ·N_i of each wheel, as `check` takes it.
    pub fn of(robot: &crate::model::Robot) -> PlotLimits {
        let mut lines: Vec<(WheelGroup, String, f64)> = Vec::new();
        let mut add = |group: WheelGroup, label: &str, v: Option<f64>| {
            if let Some(v) = v
                && !lines.iter().any(|(g, _, x)| *g == group && *x == v)
            {
                lines.push((group, label.to_string(), v));
            }
        };
        for (i, w) in robot.wheels().iter().enumerate() {
            add(WheelGroup::Omega, "max_speed", w.max_speed);
            let free = w.motor.as_ref().zip(robot.battery_for(i));
            add(
                WheelGroup::Omega,
                "free speed",
                free.map(|(m, v)| m.free_speed(v)),
            );
            add(WheelGroup::Torque, "max_torque", w.max_torque);
            add(WheelGroup::Voltage, "battery", robot.battery_for(i));
            add(
                WheelGroup::Current,
                "current limit",
                w.motor.as_ref().and_then(|m| m.total_current_limit()),
            );
        }
        let battery = robot.battery_model();
        let grip = robot
            .wheels()
            .iter()
            .zip(WheelLimits::of(robot))
            .filter(|(_, l)| l.has(Limit::Traction))
            .map(|(w, l)| (w.name.clone(), l))
            .collect();
        PlotLimits {
            lines,
            brownout: battery.and_then(|b| b.brownout()),
            sags: battery.is_some_and(|b| b.sags()),
            grip,
        }
    }
}

/// One line: its name and its (t, value) points.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

/// One panel against time.
pub struct Panel {
    pub title: &'static str,
    pub axis: &'static str,
    /// The wheel columns' group; `None` for the bus voltage (SPEC 12).
    pub group: Option<WheelGroup>,
    pub series: Vec<Series>,
}

/// The path in the plane, with the heading where the file has it.
pub struct PathData {
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub phi: Option<Vec<f64>>,
}

/// Everything drawn.
pub struct Data {
    pub t: (f64, f64),
    pub panels: Vec<Panel>,
    pub path: Option<PathData>,
}

impl Data {
    /// μ·N_i of `wheel` against time, from its normal loads and its `limits` as `check` takes
    /// them; `None` without the wheel's `load_` column or without `wheel_friction`.
    pub fn grip(&self, wheel: &str, limits: &WheelLimits) -> Option<Vec<(f64, f64)>> {
        let loads = self
            .panels
            .iter()
            .find(|p| p.group == Some(WheelGroup::Load))?
            .series
            .iter()
            .find(|s| s.name == wheel)?;
        loads
            .points
            .iter()
            .map(|&(t, load)| Some((t, limits.grip(load)?)))
            .collect()
    }
}

/// One cell as a finite number within ±[`MAX_PLOTTED`].
fn plottable(record: &Record, k: usize, line: u64, column: &str) -> Result<f64> {
    let v = record.number(k, line, column)?;
    if v.abs() <= MAX_PLOTTED {
        return Ok(v);
    }
    Err(Error::Cell {
        line,
        column: column.to_string(),
        value: crate::error::num(v),
        problem: crate::error::CellProblem::TooLarge { max: MAX_PLOTTED },
    })
}

/// Buckets kept per line at most before neighbours are merged (two points each).
const BUCKETS: usize = MAX_POINTS / 2;

/// Streaming min/max thinning of one line (M4 without knowing the length in advance): each
/// bucket of `size` rows keeps its smallest and largest point; when there are 2·[`BUCKETS`]
/// buckets, neighbours merge and the size doubles. Memory stays bounded at any length, and
/// every extreme survives.
#[derive(Debug, Clone)]
struct MinMax {
    size: usize,
    filled: usize,
    /// (smallest, largest) point of each full bucket, and of the open one last.
    buckets: Vec<[(f64, f64); 2]>,
    first: Option<(f64, f64)>,
    last: Option<(f64, f64)>,
}

impl MinMax {
    fn new() -> Self {
        MinMax {
            size: 1,
            filled: 0,
            buckets: Vec::new(),
            first: None,
            last: None,
        }
    }

    fn push(&mut self, p: (f64, f64)) {
        self.first.get_or_insert(p);
        self.last = Some(p);
        if self.filled == 0 {
            self.buckets.push([p, p]);
        } else {
            let b = self.buckets.last_mut().expect("an open bucket");
            if p.1 < b[0].1 {
                b[0] = p;
            }
            if p.1 > b[1].1 {
                b[1] = p;
            }
        }
        self.filled += 1;
        if self.filled == self.size {
            self.filled = 0;
            if self.buckets.len() >= 2 * BUCKETS {
                self.merge();
            }
        }
    }

    fn merge(&mut self) {
        let merged = self
            .buckets
            .chunks(2)
            .map(|pair| {
                let mut b = pair[0];
                for other in &pair[1..] {
                    if other[0].1 < b[0].1 {
                        b[0] = other[0];
                    }
                    if other[1].1 > b[1].1 {
                        b[1] = other[1];
                    }
                }
                b
            })
            .collect();
        self.buckets = merged;
        self.size *= 2;
    }

    /// The kept points in time order, the first and last rows included.
    fn points(&self) -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = self.first.into_iter().collect();
        for [lo, hi] in &self.buckets {
            let (a, b) = if lo.0 <= hi.0 { (lo, hi) } else { (hi, lo) };
            for p in [a, b] {
                if out.last() != Some(p) {
                    out.push(*p);
                }
            }
        }
        if let Some(p) = self.last
            && out.last() != Some(&p)
        {
            out.push(p);
        }
        out
    }
}

/// Streaming thinning of the path: every `step`-th row, the step doubling (and every other
/// kept row dropped) when [`MAX_POINTS`] rows are kept; the last row always.
#[derive(Debug, Clone)]
struct Every {
    step: usize,
    seen: usize,
    rows: Vec<[f64; 3]>,
    last: Option<[f64; 3]>,
}

impl Every {
    fn push(&mut self, row: [f64; 3]) {
        if self.seen.is_multiple_of(self.step) {
            self.rows.push(row);
            if self.rows.len() >= 2 * MAX_POINTS {
                self.rows = self.rows.iter().step_by(2).copied().collect();
                self.step *= 2;
            }
        }
        self.seen += 1;
        self.last = Some(row);
    }

    fn rows(mut self) -> Vec<[f64; 3]> {
        if let Some(l) = self.last
            && self.rows.last() != Some(&l)
        {
            self.rows.push(l);
        }
        self.rows
    }
}

/// What a plot reads, for messages.
const PLOT_READS: &str =
    "t, omega_, torque_, current_, voltage_, load_, traction_<wheel>, x, y, phi";

/// The columns of a converted file a plot reads, found in its header.
struct Found {
    /// The header's names (after the column map).
    names: Vec<String>,
    /// Per group of [`GROUPS`], its columns and their wheels.
    groups: Vec<Vec<(usize, String)>>,
    /// The path's x and y, and the heading with them.
    xy: Option<(usize, usize)>,
    phi: Option<usize>,
    /// `bus_voltage`, if the file has it (`convert --emit electrical` with a battery map).
    bus: Option<usize>,
    /// Every column read per row: t, the wheel columns group by group, bus_voltage, x, y, phi.
    wanted: Vec<usize>,
}

impl Found {
    /// The columns of `reader`'s header: `t` and at least the `omega_` group, or an error.
    fn of<R: Read>(reader: &CsvIn<R>) -> Result<Found> {
        let names = reader.names().to_vec();
        let find = |n: &str| names.iter().position(|h| h == n);
        let t_col = find(TIME).ok_or_else(|| reader.missing(&[TIME], "a plot's time axis"))?;
        let groups: Vec<Vec<(usize, String)>> = GROUPS
            .iter()
            .map(|(group, _, _)| {
                names
                    .iter()
                    .enumerate()
                    .filter_map(|(i, n)| group.wheel_of(n).map(|w| (i, w.to_string())))
                    .collect()
            })
            .collect();
        if groups[0].is_empty() {
            return Err(Error::header(
                "no omega_<name> columns: expected the output of `omnidrive convert`",
            ));
        }
        let [x, y, phi] = POSE_COLUMNS;
        let xy = find(x).zip(find(y));
        let phi = find(phi).filter(|_| xy.is_some());
        let bus = find(BUS_COLUMNS[0]);
        let wanted: Vec<usize> = std::iter::once(t_col)
            .chain(groups.iter().flatten().map(|c| c.0))
            .chain(bus)
            .chain(xy.into_iter().flat_map(|(a, b)| [a, b]))
            .chain(phi)
            .collect();
        reader.check_used(&wanted, PLOT_READS)?;
        Ok(Found {
            names,
            groups,
            xy,
            phi,
            bus,
            wanted,
        })
    }

    /// The lines against time: every wheel column, and the bus voltage.
    fn lines(&self) -> usize {
        self.groups.iter().map(Vec::len).sum::<usize>() + usize::from(self.bus.is_some())
    }
}

/// The thinned lines and path of the rows read so far.
struct Thinned {
    lines: Vec<MinMax>,
    path: Every,
    rows: u64,
    t: (f64, f64),
}

impl Thinned {
    fn new(lines: usize) -> Thinned {
        Thinned {
            lines: vec![MinMax::new(); lines],
            path: Every {
                step: 1,
                seen: 0,
                rows: Vec::new(),
                last: None,
            },
            rows: 0,
            t: (0.0, 0.0),
        }
    }

    /// One row: `values` as [`Found::wanted`] orders them, t in seconds.
    fn push(&mut self, found: &Found, t: f64, values: &[f64]) {
        self.t = if self.rows == 0 {
            (t, t)
        } else {
            (self.t.0, t)
        };
        self.rows += 1;
        for (m, &v) in self.lines.iter_mut().zip(&values[1..]) {
            m.push((t, v));
        }
        if found.xy.is_some() {
            let k = 1 + self.lines.len();
            let phi = found.phi.map_or(0.0, |_| values[k + 2]);
            self.path.push([values[k], values[k + 1], phi]);
        }
    }

    /// The panels and the path, once at least two rows are in.
    fn into_data(self, found: &Found) -> Result<Data> {
        if self.rows < 2 {
            return Err(Error::TooShort {
                samples: self.rows,
                needed: 2,
                reason: "a plot draws lines between rows",
            });
        }
        let mut lines = self.lines.iter();
        let mut panels = Vec::new();
        for (columns, &(group, title, axis)) in found.groups.iter().zip(&GROUPS) {
            let series: Vec<Series> = columns
                .iter()
                .zip(lines.by_ref())
                .map(|((_, name), line)| Series {
                    name: name.clone(),
                    points: line.points(),
                })
                .collect();
            if !series.is_empty() {
                panels.push(Panel {
                    title,
                    axis,
                    group: Some(group),
                    series,
                });
            }
        }
        if let (Some(_), Some(line)) = (found.bus, lines.next()) {
            panels.push(Panel {
                title: "Bus voltage",
                axis: "bus voltage V_bus [V]",
                group: None,
                series: vec![Series {
                    name: "bus".to_string(),
                    points: line.points(),
                }],
            });
        }
        let path = found.xy.map(|_| {
            let rows = self.path.rows();
            PathData {
                x: rows.iter().map(|r| r[0]).collect(),
                y: rows.iter().map(|r| r[1]).collect(),
                phi: found.phi.map(|_| rows.iter().map(|r| r[2]).collect()),
            }
        });
        Ok(Data {
            t: self.t,
            panels,
            path,
        })
    }
}

/// Reads a converted file.
pub fn read(input: impl Read, delimiter: u8, columns: &Columns) -> Result<Data> {
    columns.refuse_unread(
        |name| {
            [TIME].iter().chain(&POSE_COLUMNS).any(|c| *c == name)
                || GROUPS
                    .iter()
                    .any(|(group, _, _)| group.wheel_of(name).is_some())
        },
        PLOT_READS,
    )?;
    let mut reader = CsvIn::open(input, delimiter, columns)?;
    let time_unit = reader.time_unit();
    let found = Found::of(&reader)?;
    let mut thinned = Thinned::new(found.lines());
    let mut record = crate::io::Record::default();
    let mut values = vec![0.0; found.wanted.len()];
    while let Some(line) = reader.next_record(&mut record)? {
        for (v, &c) in values.iter_mut().zip(&found.wanted) {
            *v = plottable(&record, c, line, &found.names[c])?;
        }
        thinned.push(&found, time_unit.seconds(values[0]), &values);
    }
    thinned.into_data(&found)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spike_survives_streaming_thinning_in_bounded_memory() {
        let mut m = MinMax::new();
        for k in 0..1_000_000u64 {
            let v = match k {
                543_210 => 7.0,
                123_456 => -3.0,
                _ => (k as f64 * 1e-5).sin(),
            };
            m.push((k as f64, v));
        }
        let p = m.points();
        assert!(p.len() <= 2 * 2 * BUCKETS + 2, "{} points", p.len());
        assert!(p.contains(&(543_210.0, 7.0)) && p.contains(&(123_456.0, -3.0)));
        assert!(p.windows(2).all(|w| w[0].0 < w[1].0), "in time order");
        assert_eq!((p[0].0, p[p.len() - 1].0), (0.0, 999_999.0));
    }
}
