//! `omnidrive plot`: the columns of a converted file against time, and the path in the plane,
//! as SVG.
//!
//! One panel per column group present (wheel speeds, torques, and with `--emit electrical` /
//! `--emit loads` currents, voltages, loads and traction), one line per wheel in its own
//! colour and dash pattern (identical curves stay visible), the robot's limits as dashed
//! horizontal lines when given, and for `--emit state` files the path on equal axes with
//! heading ticks, a filled start and a ringed end marker (both visible on a closed path).
//! Long files keep every bucket's smallest and largest value ([`data`]), so no spike is lost.

pub mod data;

use std::io::Read;

use plotters::prelude::*;

use data::{Data, Panel, PathData, Series};
pub use data::{MAX_PLOTTED, MAX_POINTS, PlotLimits};

use crate::error::{Error, Result};
use crate::io::{Columns, WheelGroup};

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

/// Dash (length, gap) in pixels per wheel after the first (solid): so that two wheels with
/// the same curve show both colours.
const DASHES: [(u32, u32); 3] = [(10, 6), (3, 4), (16, 5)];

/// Heading ticks drawn along the path.
const TICKS: usize = 24;

/// The padded axis range of some values (within ±[`MAX_PLOTTED`], so nothing overflows).
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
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

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The legend box, upper right, on every panel alike.
fn legend<'a, X, Y>(chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(160, 160, 160))
        .draw()
        .map_err(plot_error)
}

/// Draws the converted file from `input` as an SVG document, with `limits` drawn.
pub fn plot(
    input: impl Read,
    delimiter: u8,
    columns: &Columns,
    title: &str,
    limits: &PlotLimits,
) -> Result<String> {
    let mut data = read_checked(input, delimiter, columns)?;
    // The bus voltage where the battery sags: by the robot's word, or by the file's bus
    // (a battery map without resistance writes a level bus, which says nothing).
    data.panels.retain(|p| {
        let level = |s: &Series| s.points.iter().all(|q| q.1 == s.points[0].1);
        p.group.is_some() || limits.sags || !p.series.iter().all(level)
    });
    let panels = data.panels.len() + usize::from(data.path.is_some());
    let (width, panel_height) = (1000u32, 340u32);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, panel_height * panels as u32 + 40))
            .into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 22)).map_err(plot_error)?;
        let areas = root.split_evenly((panels, 1));
        for (area, panel) in areas.iter().zip(&data.panels) {
            let lines: Vec<&(WheelGroup, String, f64)> = limits
                .lines
                .iter()
                .filter(|(group, _, _)| Some(*group) == panel.group)
                .collect();
            let brownout = limits.brownout.filter(|_| panel.group.is_none());
            time_panel(area, &data, panel, (&lines, brownout))?;
        }
        if let Some(path) = &data.path {
            path_panel(&areas[panels - 1], path)?;
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

fn read_checked(input: impl Read, delimiter: u8, columns: &Columns) -> Result<Data> {
    data::read(input, delimiter, columns)
}

/// One panel against time, with its limits at ± their value and, on the bus voltage's, the
/// brownout as one line.
fn time_panel(
    area: &Area<'_>,
    data: &Data,
    panel: &Panel,
    (limits, brownout): (&[&(WheelGroup, String, f64)], Option<f64>),
) -> Result<()> {
    let values = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .chain(limits.iter().flat_map(|(_, _, v)| [*v, -*v]))
        .chain(brownout);
    let (lo, hi) = range(values);
    let (t0, t1) = data.t;
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, lo..hi)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("time t [s]")
        .y_desc(panel.axis)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(plot_error)?;
    for (i, Series { name, points }) in panel.series.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let style = colour.stroke_width(2);
        if i % (DASHES.len() + 1) == 0 {
            chart
                .draw_series(LineSeries::new(points.iter().copied(), style))
                .map_err(plot_error)?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        } else {
            let dash = DASHES[i % (DASHES.len() + 1) - 1];
            chart
                .draw_series(DashedLineSeries::new(
                    points.iter().copied(),
                    dash.0,
                    dash.1,
                    style,
                ))
                .map_err(plot_error)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    // Three dashes of the line's own pattern (shortened to fit 20 px).
                    let (on, off) = ((dash.0 as i32).min(6), (dash.1 as i32).min(3));
                    EmptyElement::at((x, y))
                        + PathElement::new(vec![(0, 0), (on, 0)], style)
                        + PathElement::new(vec![(on + off, 0), (2 * on + off, 0)], style)
                        + PathElement::new(vec![(2 * (on + off), 0), (3 * on + 2 * off, 0)], style)
                });
        }
    }
    let grey = (RGBColor(90, 90, 90), RGBColor(60, 60, 60));
    for (_, label, value) in limits {
        let text = format!("{label} ±{value}");
        level(&mut chart, data.t, (&[*value, -*value], text), grey)?;
    }
    if let Some(v) = brownout {
        let red = (RGBColor(200, 30, 30), RGBColor(160, 20, 20));
        level(&mut chart, data.t, (&[v], format!("brownout {v} V")), red)?;
    }
    legend(&mut chart)
}

/// Dashed horizontal lines at `values` across the times `(t0, t1)`, labelled `label` at the
/// first one's start; `(line, text)` colours.
fn level<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    (t0, t1): (f64, f64),
    (values, label): (&[f64], String),
    (line, text): (RGBColor, RGBColor),
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    for &v in values {
        chart
            .draw_series(DashedLineSeries::new(
                [(t0, v), (t1, v)],
                6,
                4,
                line.stroke_width(1),
            ))
            .map_err(plot_error)?;
    }
    chart
        .draw_series(std::iter::once(Text::new(
            label,
            (t0, values[0]),
            ("sans-serif", 12).into_font().color(&text),
        )))
        .map_err(plot_error)?;
    Ok(())
}

fn path_panel(area: &Area<'_>, path: &PathData) -> Result<()> {
    let (x, y) = (&path.x, &path.y);
    let (x_lo, x_hi) = range(x.iter().copied());
    let (y_lo, y_hi) = range(y.iter().copied());
    // Equal scales on both axes: widen the narrower range to the panel's aspect.
    let (w, h) = area.dim_in_pixel();
    let aspect = (w as f64 - 90.0) / (h as f64 - 90.0);
    let (cx, cy) = ((x_lo + x_hi) / 2.0, (y_lo + y_hi) / 2.0);
    let half_w = ((x_hi - x_lo) / 2.0).max((y_hi - y_lo) / 2.0 * aspect);
    let half_h = half_w / aspect;
    let mut chart = ChartBuilder::on(area)
        .caption(
            "Path in the plane (equal axes; ticks show the heading)",
            ("sans-serif", 18),
        )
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
    if let Some(phi) = &path.phi {
        let length = 0.06 * half_w;
        let step = (x.len() / TICKS).max(1);
        let ticks = (0..x.len()).step_by(step).map(|k| {
            let (s, c) = phi[k].sin_cos();
            PathElement::new(
                vec![(x[k], y[k]), (x[k] + length * c, y[k] + length * s)],
                COLOURS[0].stroke_width(2),
            )
        });
        chart.draw_series(ticks).map_err(plot_error)?;
    }
    let (n, green, red) = (x.len(), COLOURS[2], COLOURS[3]);
    chart
        .draw_series([
            Circle::new((x[n - 1], y[n - 1]), 10, red.stroke_width(3)),
            Circle::new((x[0], y[0]), 5, green.filled()),
        ])
        .map_err(plot_error)?
        .label("start (filled), end (ring)")
        .legend(move |(x, y)| Circle::new((x + 10, y), 5, green.filled()));
    legend(&mut chart)
}
