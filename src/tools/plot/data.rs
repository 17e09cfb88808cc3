//! What a plot shows, read from a converted file: one panel per column group present, each
//! series thinned by keeping every bucket's smallest and largest value (so no spike is lost),
//! and the path with its heading.

use std::io::Read;

use crate::error::{Error, Result};
use crate::io::{Columns, CsvIn, parse_cell};

/// Points drawn per line at most (two per bucket).
pub const MAX_POINTS: usize = 4000;

/// The largest magnitude a plotted value may have: the drawing library needs finite axis
/// spans with room for ticks, and fails (or never finishes) near the end of the f64 range.
pub const MAX_PLOTTED: f64 = 1e300;

/// The column groups, in panel order: prefix, panel title, axis label.
pub const GROUPS: [(&str, &str, &str); 6] = [
    ("omega_", "Wheel speeds", "wheel speed ω [rad/s]"),
    ("torque_", "Wheel torques", "wheel torque T [N·m]"),
    ("current_", "Motor currents", "current I [A]"),
    ("voltage_", "Motor voltages", "voltage V [V]"),
    ("load_", "Normal loads", "normal load N [N]"),
    ("traction_", "Traction", "traction g [N]"),
];

/// Limits drawn as horizontal lines at ±value, per column group prefix.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotLimits {
    /// (group prefix, label, value) for every distinct limit.
    pub lines: Vec<(&'static str, String, f64)>,
}

impl PlotLimits {
    /// The limits `robot` gives: max_speed, max_torque, the battery voltage and the current
    /// limit (of all the motors of a wheel), each distinct value once.
    pub fn of(robot: &crate::model::Robot) -> PlotLimits {
        let mut lines: Vec<(&'static str, String, f64)> = Vec::new();
        let mut add = |prefix: &'static str, label: &str, v: Option<f64>| {
            if let Some(v) = v
                && !lines.iter().any(|(p, _, x)| *p == prefix && *x == v)
            {
                lines.push((prefix, label.to_string(), v));
            }
        };
        for (i, w) in robot.wheels.iter().enumerate() {
            add("omega_", "max_speed", w.max_speed);
            add("torque_", "max_torque", w.max_torque);
            add("voltage_", "battery", robot.battery_for(i));
            add(
                "current_",
                "current limit",
                w.motor.as_ref().and_then(|m| m.total_current_limit()),
            );
        }
        PlotLimits { lines }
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
    pub prefix: &'static str,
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

/// One cell as a finite number within ±[`MAX_PLOTTED`].
fn plottable(raw: &[u8], line: u64, column: &str) -> Result<f64> {
    let v = parse_cell(raw, line, column)?;
    if v.abs() <= MAX_PLOTTED {
        return Ok(v);
    }
    Err(Error::Cell {
        line,
        column: column.to_string(),
        value: crate::error::num(v),
        problem: format!(
            "{} is too large to plot (at most {MAX_PLOTTED:e} in magnitude)",
            crate::error::num(v)
        ),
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

/// Reads a converted file.
pub fn read(input: impl Read, delimiter: u8, columns: &Columns) -> Result<Data> {
    columns.refuse_unread(
        |name| {
            ["t", "x", "y", "phi"].contains(&name)
                || GROUPS.iter().any(|(prefix, _, _)| name.starts_with(prefix))
        },
        PLOT_READS,
    )?;
    let mut reader = CsvIn::open(input, delimiter, columns)?;
    let time_unit = reader.time_unit();
    let names = reader.names().to_vec();
    let find = |n: &str| names.iter().position(|h| h == n);
    let t_col = find("t").ok_or_else(|| reader.missing(&["t"], "a plot's time axis"))?;
    let groups: Vec<Vec<(usize, String)>> = GROUPS
        .iter()
        .map(|(prefix, _, _)| {
            names
                .iter()
                .enumerate()
                .filter_map(|(i, n)| n.strip_prefix(prefix).map(|w| (i, w.to_string())))
                .collect()
        })
        .collect();
    if groups[0].is_empty() {
        return Err(Error::header(
            "no omega_<name> columns: expected the output of `omnidrive convert`",
        ));
    }
    let xy = find("x").zip(find("y"));
    let phi = find("phi").filter(|_| xy.is_some());
    let wanted: Vec<usize> = std::iter::once(t_col)
        .chain(groups.iter().flatten().map(|c| c.0))
        .chain(xy.into_iter().flat_map(|(a, b)| [a, b]))
        .chain(phi)
        .collect();
    reader.check_used(&wanted, PLOT_READS)?;
    let lines = wanted.len()
        - 1
        - if xy.is_some() {
            2 + usize::from(phi.is_some())
        } else {
            0
        };
    let mut thin: Vec<MinMax> = vec![MinMax::new(); lines];
    let mut path = Every {
        step: 1,
        seen: 0,
        rows: Vec::new(),
        last: None,
    };
    let (mut rows, mut t_range) = (0u64, (0.0, 0.0));
    let mut record = crate::io::Record::default();
    let mut values = vec![0.0; wanted.len()];
    while let Some(line) = reader.next_record(&mut record)? {
        for (v, &c) in values.iter_mut().zip(&wanted) {
            *v = plottable(&record[c], line, &names[c])?;
        }
        let t = time_unit.seconds(values[0]);
        t_range = if rows == 0 { (t, t) } else { (t_range.0, t) };
        rows += 1;
        for (m, &v) in thin.iter_mut().zip(&values[1..]) {
            m.push((t, v));
        }
        if xy.is_some() {
            let k = 1 + lines;
            path.push([values[k], values[k + 1], phi.map_or(0.0, |_| values[k + 2])]);
        }
    }
    if rows < 2 {
        return Err(Error::TooShort {
            samples: rows,
            needed: 2,
            reason: "a plot draws lines between rows",
        });
    }
    let mut next = 0;
    let mut panels = Vec::new();
    for (group, &(prefix, title, axis)) in groups.iter().zip(&GROUPS) {
        let mut series = Vec::new();
        for (_, name) in group {
            series.push(Series {
                name: name.clone(),
                points: thin[next].points(),
            });
            next += 1;
        }
        if !series.is_empty() {
            panels.push(Panel {
                title,
                axis,
                prefix,
                series,
            });
        }
    }
    let path = xy.map(|_| {
        let rows = path.rows();
        PathData {
            x: rows.iter().map(|r| r[0]).collect(),
            y: rows.iter().map(|r| r[1]).collect(),
            phi: phi.map(|_| rows.iter().map(|r| r[2]).collect()),
        }
    });
    Ok(Data {
        t: t_range,
        panels,
        path,
    })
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
