//! One panel against time: its curves, the robot's limits on it (horizontal lines labelled
//! with their value, the traction envelope ±μ·N_i), the legend in the corner its curves cross
//! least and each label where no curve is ([`super::layout`]).

use plotters::chart::SeriesAnno;
use plotters::coord::types::RangedCoordf64;
use plotters::element::MultiLineText;
use plotters::prelude::*;

use super::data::{Data, Panel, Series};
use super::layout::{LABEL_FONT, Occupied, Rect, label_size};
use super::{Area, COLOURS, DASHES, PlotLimits, legend, plot_error, range, short, tick};
use crate::error::Result;
use crate::io::WheelGroup;

/// The label of the traction envelope in the legend.
const GRIP_LABEL: &str = "±μ·N";

/// The limits drawn on one panel.
pub(super) struct PanelLimits<'a> {
    /// (label, value) of the limits drawn at ± their value.
    lines: Vec<(&'a str, f64)>,
    /// The brownout voltage, on the bus voltage's panel.
    brownout: Option<f64>,
    /// μ·N_i against time of the wheels whose traction the panel shows (drawn at ±, in the
    /// wheel's colour when they differ), each distinct one once.
    envelopes: Vec<(RGBColor, Vec<(f64, f64)>)>,
}

impl<'a> PanelLimits<'a> {
    pub(super) fn of(limits: &'a PlotLimits, data: &Data, panel: &Panel) -> PanelLimits<'a> {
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
pub(super) fn time_panel(
    area: &Area<'_>,
    data: &Data,
    panel: &Panel,
    limits: &PanelLimits,
) -> Result<()> {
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
