//! `omnidrive plot`: the columns of a converted file against time, and the path in the plane,
//! as SVG.
//!
//! One panel per column group present (wheel speeds, torques, and with `--emit electrical` /
//! `--emit loads` currents, voltages, loads and traction), one line per wheel in its own
//! colour and dash pattern (identical curves stay visible), the robot's limits as dashed
//! lines when given (the horizontal ones labelled with their value, the traction envelope
//! ±μ·N_i of each wheel in the legend), and for `--emit state` files the path on equal axes
//! with heading ticks, a filled start and a ringed end marker (both visible on a closed path).
//! Labels and legends go where the curves are not (`layout`). Long files keep every bucket's
//! smallest and largest value ([`data`]), so no spike is lost.

pub mod data;
mod layout;
mod panel;

use std::io::Read;

use plotters::prelude::*;

use data::{Data, PathData, Series};
pub use data::{MAX_PLOTTED, MAX_POINTS, PlotLimits};
use panel::{PanelLimits, time_panel};

use crate::error::{Error, Result};
use crate::io::Columns;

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
    // The drawing library labels ticks with at most 5 decimals and 6 significant digits: over
    // a span below a thousandth of the values (or of 1) every tick would read the same
    // number. Such a line is as good as constant, and is drawn in ±5 % of its size (at least
    // ±0.01), where the ticks are round numbers.
    let size = lo.abs().max(hi.abs());
    let pad = if hi - lo < 1e-3 * size.max(1.0) {
        (0.05 * size).max(0.01)
    } else {
        (hi - lo) * 0.05
    };
    (lo - pad, hi + pad)
}

fn plot_error<E: std::fmt::Debug>(e: E) -> Error {
    Error::Internal {
        what: "cannot draw the plot",
        problem: format!("{e:?}"),
    }
}

type Area<'a> = DrawingArea<SVGBackend<'a>, plotters::coord::Shift>;

/// The legend box at `position`, alike on every panel.
fn legend<'a, X, Y>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>,
    position: SeriesLabelPosition,
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    chart
        .configure_series_labels()
        .position(position)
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
            time_panel(area, &data, panel, &PanelLimits::of(limits, &data, panel))?;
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

/// A tick's label as the drawing library writes it (at most 5 decimals, at least 1), but
/// "0.0" where a tick a rounding error below 0 would read "-0.0", and in exponent form
/// beyond a million or below 1e-4 (`2e300`, not 300 digits).
fn tick(v: &f64) -> String {
    if *v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        return crate::io::number(*v);
    }
    let text = plotters::data::float::FloatPrettyPrinter {
        allow_scientific: false,
        min_decimal: 1,
        max_decimal: 5,
    }
    .print(*v);
    match text.strip_prefix('-') {
        Some(zero) if zero.chars().all(|c| c == '0' || c == '.') => zero.to_string(),
        _ => text,
    }
}

/// A limit's value as its label shows it: six significant digits at most, without trailing
/// zeros (a free speed computed as 29.999999999999996 reads 30).
fn short(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { "0".into() } else { v.to_string() };
    }
    let trim = |t: &str| -> String {
        if t.contains('.') {
            t.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            t.to_string()
        }
    };
    if (1e-4..1e6).contains(&a) {
        let decimals = (5 - a.log10().floor() as i32).max(0) as usize;
        trim(&format!("{v:.decimals$}"))
    } else {
        let text = format!("{v:.5e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        format!("{}e{exponent}", trim(mantissa))
    }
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
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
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
    legend(&mut chart, SeriesLabelPosition::UpperRight)
}
