//! `omnidrive plot`: wheel speeds and torques against time, and the path in the plane, as SVG.
//!
//! Reads the output of `convert` (with `--emit state` for the path panel). Long files are
//! thinned to at most [`MAX_POINTS`] points per line by keeping every k-th row, which is
//! invisible at plot resolution for paths sampled faster than their motion changes.

use std::io::Read;

use plotters::prelude::*;

use crate::error::{Error, Result};
use crate::io::{CsvIn, parse_cell};

/// Points drawn per line at most.
pub const MAX_POINTS: usize = 4000;

/// Line colours (the "tab10" palette), one per wheel.
const COLOURS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The columns of a converted file that the plot uses.
struct Data {
    t: Vec<f64>,
    omega: Vec<(String, Vec<f64>)>,
    torque: Vec<(String, Vec<f64>)>,
    path: Option<(Vec<f64>, Vec<f64>)>,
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

fn read(input: impl Read, delimiter: u8) -> Result<Data> {
    let mut reader = CsvIn::new(input, delimiter)?;
    let names = reader.names().to_vec();
    let find = |n: &str| names.iter().position(|h| h == n);
    let t_col = find("t").ok_or_else(|| Error::header("missing column 't'"))?;
    let pick = |prefix: &str| -> Vec<(usize, String)> {
        names
            .iter()
            .enumerate()
            .filter_map(|(i, n)| n.strip_prefix(prefix).map(|w| (i, w.to_string())))
            .collect()
    };
    let (omega_cols, torque_cols) = (pick("omega_"), pick("torque_"));
    if omega_cols.is_empty() {
        return Err(Error::header(
            "no omega_<name> columns: expected the output of `omnidrive convert`",
        ));
    }
    let xy = find("x").zip(find("y"));
    let mut rows: Vec<Vec<f64>> = Vec::new();
    let wanted: Vec<usize> = std::iter::once(t_col)
        .chain(omega_cols.iter().map(|c| c.0))
        .chain(torque_cols.iter().map(|c| c.0))
        .chain(xy.into_iter().flat_map(|(a, b)| [a, b]))
        .collect();
    let mut record = csv::ByteRecord::new();
    while let Some(line) = reader.next_record(&mut record)? {
        let row = wanted
            .iter()
            .map(|&c| plottable(&record[c], line, &names[c]))
            .collect::<Result<Vec<f64>>>()?;
        rows.push(row);
    }
    if rows.len() < 2 {
        return Err(Error::TooShort {
            samples: rows.len() as u64,
            needed: 2,
            reason: "a plot draws lines between rows",
        });
    }
    let stride = rows.len().div_ceil(MAX_POINTS);
    let mut kept: Vec<&Vec<f64>> = rows.iter().step_by(stride).collect();
    if !std::ptr::eq(*kept.last().unwrap(), rows.last().unwrap()) {
        kept.push(rows.last().unwrap());
    }
    let col = |k: usize| kept.iter().map(|r| r[k]).collect::<Vec<f64>>();
    let n = omega_cols.len();
    let m = torque_cols.len();
    Ok(Data {
        t: col(0),
        omega: omega_cols
            .iter()
            .enumerate()
            .map(|(j, (_, name))| (name.clone(), col(1 + j)))
            .collect(),
        torque: torque_cols
            .iter()
            .enumerate()
            .map(|(j, (_, name))| (name.clone(), col(1 + n + j)))
            .collect(),
        path: xy.map(|_| (col(1 + n + m), col(2 + n + m))),
    })
}

/// The largest magnitude a plotted value may have: the drawing library needs finite axis
/// spans with room for ticks, and fails (or never finishes) near the end of the f64 range.
pub const MAX_PLOTTED: f64 = 1e300;

/// The padded axis range of `series` (values within ±[`MAX_PLOTTED`], so nothing overflows).
fn range(series: &[(String, Vec<f64>)]) -> (f64, f64) {
    let (lo, hi) = series
        .iter()
        .flat_map(|(_, v)| v.iter())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    // Padding relative to the values too, so that a constant far from 0 keeps a span that
    // its own rounding does not swallow.
    let pad = ((hi - lo) * 0.05)
        .max(1e-9 * lo.abs().max(hi.abs()))
        .max(1e-9);
    (lo - pad, hi + pad)
}

fn plot_error<E: std::fmt::Debug>(e: E) -> Error {
    Error::Internal {
        what: "cannot draw the plot",
        problem: format!("{e:?}"),
    }
}

/// Draws the converted file from `input` as an SVG document.
pub fn plot(input: impl Read, delimiter: u8, title: &str) -> Result<String> {
    let data = read(input, delimiter)?;
    let panels = 1 + usize::from(!data.torque.is_empty()) + usize::from(data.path.is_some());
    let (width, panel_height) = (1000u32, 340u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, panel_height * panels as u32 + 40))
            .into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 22)).map_err(plot_error)?;
        let areas = root.split_evenly((panels, 1));
        let (t0, t1) = (data.t[0], data.t[data.t.len() - 1]);
        let mut time_panels = vec![(&data.omega, "wheel speed ω [rad/s]", "Wheel speeds")];
        if !data.torque.is_empty() {
            time_panels.push((&data.torque, "wheel torque T [N·m]", "Wheel torques"));
        }
        for (area, (series, unit, caption)) in areas.iter().zip(time_panels) {
            let (lo, hi) = range(series);
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(t0..t1, lo..hi)
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc("time t [s]")
                .y_desc(unit)
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(plot_error)?;
            for (i, (name, values)) in series.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                chart
                    .draw_series(LineSeries::new(
                        data.t.iter().copied().zip(values.iter().copied()),
                        colour.stroke_width(2),
                    ))
                    .map_err(plot_error)?
                    .label(name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(RGBColor(160, 160, 160))
                .draw()
                .map_err(plot_error)?;
        }
        if let Some((x, y)) = &data.path {
            let area = &areas[panels - 1];
            let (x_lo, x_hi) = range(&[(String::new(), x.clone())]);
            let (y_lo, y_hi) = range(&[(String::new(), y.clone())]);
            // Equal scales on both axes: widen the narrower range to the panel's aspect.
            let (w, h) = area.dim_in_pixel();
            let aspect = (w as f64 - 90.0) / (h as f64 - 90.0);
            let (cx, cy) = ((x_lo + x_hi) / 2.0, (y_lo + y_hi) / 2.0);
            let half_w = ((x_hi - x_lo) / 2.0).max((y_hi - y_lo) / 2.0 * aspect);
            let half_h = half_w / aspect;
            let mut chart = ChartBuilder::on(area)
                .caption("Path in the plane (equal axes)", ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(70)
                .build_cartesian_2d(cx - half_w..cx + half_w, cy - half_h..cy + half_h)
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc("x [m]")
                .y_desc("y [m]")
                .light_line_style(RGBColor(235, 235, 235))
                .draw()
                .map_err(plot_error)?;
            chart
                .draw_series(LineSeries::new(
                    x.iter().copied().zip(y.iter().copied()),
                    BLACK.stroke_width(2),
                ))
                .map_err(plot_error)?;
            chart
                .draw_series([
                    Circle::new((x[0], y[0]), 5, COLOURS[2].filled()),
                    Circle::new((x[x.len() - 1], y[y.len() - 1]), 5, COLOURS[3].filled()),
                ])
                .map_err(plot_error)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}
