//! What a plot shows, read from a converted file: one panel per column group present, each
//! series thinned by keeping every bucket's smallest and largest value (so no spike is lost),
//! and the path with its heading.

use std::io::Read;

use crate::error::{Error, Result};
use crate::io::{CsvIn, parse_cell};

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

/// The indices kept of a series of `n` values: in every bucket of `bucket` rows the smallest
/// and the largest value, in order, and the first and last rows.
fn min_max(values: &[f64], bucket: usize) -> Vec<usize> {
    let n = values.len();
    if bucket <= 1 {
        return (0..n).collect();
    }
    let mut kept = vec![0];
    for start in (0..n).step_by(bucket) {
        let end = (start + bucket).min(n);
        let (mut lo, mut hi) = (start, start);
        for k in start..end {
            if values[k] < values[lo] {
                lo = k;
            }
            if values[k] > values[hi] {
                hi = k;
            }
        }
        let (a, b) = (lo.min(hi), lo.max(hi));
        for k in [a, b] {
            if *kept.last().unwrap() != k {
                kept.push(k);
            }
        }
    }
    if *kept.last().unwrap() != n - 1 {
        kept.push(n - 1);
    }
    kept
}

/// Reads a converted file.
pub fn read(input: impl Read, delimiter: u8) -> Result<Data> {
    let mut reader = CsvIn::new(input, delimiter)?;
    let names = reader.names().to_vec();
    let find = |n: &str| names.iter().position(|h| h == n);
    let t_col = find("t").ok_or_else(|| Error::header("missing column 't'"))?;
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
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); wanted.len()];
    let mut record = csv::ByteRecord::new();
    while let Some(line) = reader.next_record(&mut record)? {
        for (col, &c) in columns.iter_mut().zip(&wanted) {
            col.push(plottable(&record[c], line, &names[c])?);
        }
    }
    let rows = columns[0].len();
    if rows < 2 {
        return Err(Error::TooShort {
            samples: rows as u64,
            needed: 2,
            reason: "a plot draws lines between rows",
        });
    }
    let t = &columns[0];
    let bucket = rows.div_ceil(MAX_POINTS / 2);
    let mut next = 1;
    let mut panels = Vec::new();
    for (group, &(prefix, title, axis)) in groups.iter().zip(&GROUPS) {
        let mut series = Vec::new();
        for (_, name) in group {
            let v = &columns[next];
            next += 1;
            let points = min_max(v, bucket)
                .into_iter()
                .map(|k| (t[k], v[k]))
                .collect();
            series.push(Series {
                name: name.clone(),
                points,
            });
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
    let stride = rows.div_ceil(MAX_POINTS);
    let thin = |c: &Vec<f64>| {
        let mut v: Vec<f64> = c.iter().step_by(stride).copied().collect();
        if !(rows - 1).is_multiple_of(stride) {
            v.push(c[rows - 1]);
        }
        v
    };
    let path = xy.map(|_| PathData {
        x: thin(&columns[next]),
        y: thin(&columns[next + 1]),
        phi: phi.map(|_| thin(&columns[next + 2])),
    });
    Ok(Data {
        t: (t[0], t[rows - 1]),
        panels,
        path,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_spike_survives_thinning() {
        let mut v = vec![0.0; 100_000];
        v[54_321] = 7.0;
        v[12_345] = -3.0;
        let kept = min_max(&v, 50);
        assert!(kept.contains(&54_321) && kept.contains(&12_345));
        assert!(kept.len() <= 2 * 2000 + 2);
        assert!(kept.windows(2).all(|w| w[0] < w[1]));
        assert_eq!((kept[0], *kept.last().unwrap()), (0, 99_999));
    }
}
