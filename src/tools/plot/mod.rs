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

use std::io::Read;

use plotters::chart::SeriesAnno;
use plotters::coord::types::RangedCoordf64;
use plotters::element::MultiLineText;
use plotters::prelude::*;

use data::{Data, Panel, PathData, Series};
pub use data::{MAX_PLOTTED, MAX_POINTS, PlotLimits};
use layout::{LABEL_FONT, Occupied, Rect, label_size};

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

/// The label of the traction envelope in the legend.
const GRIP_LABEL: &str = "±μ·N";

/// The limits drawn on one panel.
struct PanelLimits<'a> {
    /// (label, value) of the limits drawn at ± their value.
    lines: Vec<(&'a str, f64)>,
    /// The brownout voltage, on the bus voltage's panel.
    brownout: Option<f64>,
    /// μ·N_i against time of the wheels whose traction the panel shows (drawn at ±, in the
    /// wheel's colour when they differ), each distinct one once.
    envelopes: Vec<(RGBColor, Vec<(f64, f64)>)>,
}

impl<'a> PanelLimits<'a> {
    fn of(limits: &'a PlotLimits, data: &Data, panel: &Panel) -> PanelLimits<'a> {
        let lines = limits
            .lines
            .iter()
            .filter(|(group, _, _)| Some(*group) == panel.group)
            .map(|(_, label, v)| (label.as_str(), *v))
            .collect();
        let mut envelopes: Vec<(RGBColor, Vec<(f64, f64)>)> = Vec::new();
        if panel.group == Some(WheelGroup::Traction) {
            for (i, series) in panel.series.iter().enumerate() {
                let wheel = limits.grip.iter().find(|(name, _)| *name == series.name);
                let Some(points) = wheel.and_then(|(name, l)| data.grip(name, l)) else {
                    continue;
                };
                if !envelopes.iter().any(|(_, p)| *p == points) {
                    envelopes.push((COLOURS[i % COLOURS.len()], points));
                }
            }
        }
        if let [(colour, _)] = envelopes.as_mut_slice() {
            // One envelope for every wheel: a limit like the others.
            *colour = LIMIT_GREY.0;
        }
        PanelLimits {
            lines,
            brownout: limits.brownout.filter(|_| panel.group.is_none()),
            envelopes,
        }
    }

    /// Every value the panel's axis must show.
    fn values(&self) -> impl Iterator<Item = f64> + '_ {
        let lines = self.lines.iter().flat_map(|(_, v)| [*v, -*v]);
        let envelopes = self
            .envelopes
            .iter()
            .flat_map(|(_, p)| p.iter().flat_map(|q| [q.1, -q.1]));
        lines.chain(self.brownout).chain(envelopes)
    }

    /// Whether a label is drawn beside a line.
    fn labelled(&self) -> bool {
        !self.lines.is_empty() || self.brownout.is_some()
    }
}

/// Limit lines and their labels.
const LIMIT_GREY: (RGBColor, RGBColor) = (RGBColor(90, 90, 90), RGBColor(60, 60, 60));
/// The brownout line and its label.
const BROWNOUT_RED: (RGBColor, RGBColor) = (RGBColor(200, 30, 30), RGBColor(160, 20, 20));

/// The share of the value span added above and below a panel with labelled limits: room for a
/// label outside the outermost lines (about 16 px of a panel's 252).
const LABEL_ROOM: f64 = 0.06;

type TimeChart<'a> = ChartContext<'a, SVGBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One panel against time, with its limits at ± their value, the traction envelope, and on
/// the bus voltage's the brownout as one line; the legend where its curves are not, and each
/// limit's label where no curve is.
fn time_panel(area: &Area<'_>, data: &Data, panel: &Panel, limits: &PanelLimits) -> Result<()> {
    let values = panel
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1));
    let (mut lo, mut hi) = range(values.chain(limits.values()));
    if limits.labelled() {
        let room = LABEL_ROOM * (hi - lo);
        (lo, hi) = (lo - room, hi + room);
    }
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
        .y_label_formatter(&tick)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(plot_error)?;
    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let mut occupied = Occupied::new(Rect {
        x0: xs.start,
        y0: ys.start,
        x1: xs.end,
        y1: ys.end,
    });
    for (i, series) in panel.series.iter().enumerate() {
        curve(&mut chart, i, series)?;
        occupied.add_line(series.points.iter().map(|p| chart.backend_coord(p)));
    }
    envelopes(&mut chart, &limits.envelopes, &mut occupied)?;
    let mut names: Vec<&str> = panel.series.iter().map(|s| s.name.as_str()).collect();
    if !limits.envelopes.is_empty() {
        names.push(GRIP_LABEL);
    }
    let position = legend_position(&chart, &names, &mut occupied)?;
    let mut levels: Vec<(Vec<f64>, String, (RGBColor, RGBColor))> = limits
        .lines
        .iter()
        .map(|(label, v)| (vec![*v, -*v], format!("{label} ±{}", short(*v)), LIMIT_GREY))
        .collect();
    levels.extend(
        limits
            .brownout
            .map(|v| (vec![v], format!("brownout {} V", short(v)), BROWNOUT_RED)),
    );
    // Every line first, so that no label covers a line drawn after it.
    for (values, _, (line, _)) in &levels {
        for &v in values {
            let ends = [(t0, v), (t1, v)];
            dashed(&mut chart, &ends, line.stroke_width(1))?;
            occupied.add_line(ends.iter().map(|p| chart.backend_coord(p)));
        }
    }
    for (values, text, (_, colour)) in levels {
        let rows: Vec<i32> = values
            .iter()
            .map(|v| chart.backend_coord(&(t0, *v)).1)
            .collect();
        label(&chart, &mut occupied, &rows, &text, colour)?;
    }
    legend(&mut chart, position)
}

/// Series `i` of a panel: solid for the first, then in a dash pattern per wheel, labelled.
fn curve(chart: &mut TimeChart<'_>, i: usize, series: &Series) -> Result<()> {
    let Series { name, points } = series;
    let colour = COLOURS[i % COLOURS.len()];
    let style = colour.stroke_width(2);
    if i.is_multiple_of(DASHES.len() + 1) {
        chart
            .draw_series(LineSeries::new(points.iter().copied(), style))
            .map_err(plot_error)?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    } else {
        let dash = DASHES[i % (DASHES.len() + 1) - 1];
        let anno = chart
            .draw_series(DashedLineSeries::new(
                points.iter().copied(),
                dash.0,
                dash.1,
                style,
            ))
            .map_err(plot_error)?
            .label(name.as_str());
        dashes(anno, dash, style);
    }
    Ok(())
}

/// A legend's sample of a dashed line: three dashes of its pattern (shortened to fit 20 px).
fn dashes<'a>(anno: &mut SeriesAnno<'a, SVGBackend<'a>>, dash: (u32, u32), style: ShapeStyle) {
    let (on, off) = ((dash.0 as i32).min(6), (dash.1 as i32).min(3));
    anno.legend(move |(x, y)| {
        EmptyElement::at((x, y))
            + PathElement::new(vec![(0, 0), (on, 0)], style)
            + PathElement::new(vec![(on + off, 0), (2 * on + off, 0)], style)
            + PathElement::new(vec![(2 * (on + off), 0), (3 * on + 2 * off, 0)], style)
    });
}

/// The dash pattern of the limits' lines.
const LIMIT_DASH: (u32, u32) = (6, 4);

fn dashed(chart: &mut TimeChart<'_>, points: &[(f64, f64)], style: ShapeStyle) -> Result<()> {
    chart
        .draw_series(DashedLineSeries::new(
            points.iter().copied(),
            LIMIT_DASH.0,
            LIMIT_DASH.1,
            style,
        ))
        .map_err(plot_error)?;
    Ok(())
}

/// The traction envelopes at ±μ·N_i, one legend entry for all.
fn envelopes(
    chart: &mut TimeChart<'_>,
    envelopes: &[(RGBColor, Vec<(f64, f64)>)],
    occupied: &mut Occupied,
) -> Result<()> {
    for (k, (colour, points)) in envelopes.iter().enumerate() {
        let below: Vec<(f64, f64)> = points.iter().map(|&(t, v)| (t, -v)).collect();
        for line in [points, &below] {
            dashed(chart, line, colour.stroke_width(1))?;
            occupied.add_line(line.iter().map(|p| chart.backend_coord(p)));
        }
        if k == 0 {
            // The legend's entry, on an empty series so that it is there once.
            let anno = chart
                .draw_series(std::iter::empty::<EmptyElement<(f64, f64), SVGBackend>>())
                .map_err(plot_error)?
                .label(GRIP_LABEL);
            dashes(anno, LIMIT_DASH, LIMIT_GREY.0.stroke_width(1));
        }
    }
    Ok(())
}

/// `text` beside one of the lines at pixel rows `rows`, where nothing else is.
fn label(
    chart: &TimeChart<'_>,
    occupied: &mut Occupied,
    rows: &[i32],
    text: &str,
    colour: RGBColor,
) -> Result<()> {
    let plot = chart.plotting_area().strip_coord_spec();
    let (x0, y0) = plot.get_base_pixel();
    let size = label_size(text);
    // A panel too small for the label anywhere: at the start of its first line.
    let at = occupied
        .place_label(rows, size)
        .map_or((x0, rows[0]), |r| (r.x0, r.y0));
    plot.draw(&Text::new(
        text.to_string(),
        (at.0 - x0, at.1 - y0),
        ("sans-serif", LABEL_FONT).into_font().color(&colour),
    ))
    .map_err(plot_error)
}

/// The corner of the legend of `names`: the first of upper right, upper left, lower right and
/// lower left that no curve crosses (or else the one crossed least), in the drawing library's
/// own layout of the box.
fn legend_position(
    chart: &TimeChart<'_>,
    names: &[&str],
    occupied: &mut Occupied,
) -> Result<SeriesLabelPosition> {
    let font: TextStyle = ("sans-serif", 12).into_font().into();
    let mut text = MultiLineText::<_, &str>::new((0, 0), &font);
    for name in names {
        text.push_line(*name);
    }
    let (w, h) = text.estimate_dimension().map_err(plot_error)?;
    // The library's legend: 30 px of sample and 10 px of margin on each side.
    let (w, h) = (w + 30 + 2 * 10, h + 2 * 10);
    let plot = chart.plotting_area();
    let (x0, y0) = plot.get_base_pixel();
    let (area_w, area_h) = plot.dim_in_pixel();
    let (right, bottom) = (area_w as i32 - w - 5, area_h as i32 - h - 5);
    let corners = [
        (SeriesLabelPosition::UpperRight, right, 5),
        (SeriesLabelPosition::UpperLeft, 5, 5),
        (SeriesLabelPosition::LowerRight, right, bottom),
        (SeriesLabelPosition::LowerLeft, 5, bottom),
    ];
    let boxes: Vec<Rect> = corners
        .iter()
        .map(|&(_, x, y)| Rect {
            x0: x0 + x,
            y0: y0 + y,
            x1: x0 + x + w,
            y1: y0 + y + h,
        })
        .collect();
    let k = occupied.place_legend(&boxes);
    Ok(corners
        .into_iter()
        .nth(k)
        .map_or(SeriesLabelPosition::UpperRight, |c| c.0))
}

/// A tick's label as the drawing library writes it (at most 5 decimals, at least 1), but
/// "0.0" where a tick a rounding error below 0 would read "-0.0".
fn tick(v: &f64) -> String {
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
