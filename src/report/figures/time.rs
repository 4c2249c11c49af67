//! Quantities against time in stacked panels sharing the time axis.

use serde::{Deserialize, Serialize};

use super::chart::{chart, draw_path, draw_title, pixels_per_unit, Mesh, TITLE_H};
use super::colour::series_colour;
use super::draw::{
    broken, draw_legend, legend_height, padded_range, svg, thin, Axis, AxisMap, LegendEntry,
    Swatch, FONT, LABEL_SIZE,
};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Width of line figures (px).
pub(in crate::report) const LINE_WIDTH: u32 = 900;
/// Height of one panel (px).
pub(in crate::report) const PANEL_H: u32 = 300;

/// One or more stacked panels of quantities against time, sharing the time axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeFigure {
    /// Figure title.
    pub title: String,
    /// Panels from top to bottom.
    pub panels: Vec<TimePanel>,
}

/// One panel of a [`TimeFigure`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimePanel {
    /// Vertical axis label with unit, e.g. "CB contact force (N)" or "whirl angle (rev)".
    pub y_label: String,
    /// The curves; a label used in several panels keeps its colour.
    pub series: Vec<TimeSeries>,
}

/// One curve of a [`TimePanel`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeSeries {
    /// Legend text.
    pub label: String,
    /// Sample times (s); drawn in ms. In a figure against another abscissa
    /// ([`render_lines`]), its values in that abscissa's unit.
    pub t_s: Vec<f64>,
    /// Values at those times, in the unit of the panel's `y_label`; non-finite values (`null` in
    /// JSON) break the curve.
    #[serde(with = "crate::report::nan::seq")]
    pub y: Vec<f64>,
}

/// A horizontal reference line across the first panel of a figure, numbered at its left end.
#[derive(Debug, Clone, PartialEq)]
pub(in crate::report) struct Levels {
    /// Legend text for all the lines.
    pub label: String,
    /// The lines' values, in the unit of the first panel's `y_label`.
    pub values: Vec<f64>,
}

/// The width of the last series drawn in a panel (pixels).
const LINE_PX: u32 = 2;
/// How much wider a series is drawn than the next one in its panel (pixels).
const LINE_STEP: u32 = 2;
/// The width of a panel's first series at most (pixels), however many follow it.
const WIDEST_LINE: u32 = 8;

const LEVEL_COLOUR: RGBColor = RGBColor(0x60, 0x60, 0x60);

/// Renders one or more panels of quantities against time (ms), sharing the time axis.
pub fn render_time(fig: &TimeFigure) -> crate::Result<String> {
    render_lines(fig, "time (ms)", 1e3, None)
}

/// Renders `fig`'s panels against a shared horizontal axis labelled `x_label`, each series'
/// `t_s` times `x_factor`: time in ms, or (factor 1) any other abscissa such as a speed;
/// `levels` are drawn dashed across the first panel.
pub(in crate::report) fn render_lines(
    fig: &TimeFigure,
    x_label: &str,
    x_factor: f64,
    levels: Option<&Levels>,
) -> crate::Result<String> {
    if fig.panels.is_empty() {
        return Err(broken(&fig.title, "panels", 0, "at least one panel"));
    }
    for s in fig.panels.iter().flat_map(|p| &p.series) {
        if s.t_s.len() != s.y.len() {
            let value = format!("{} times, {} values", s.t_s.len(), s.y.len());
            return Err(broken(
                &fig.title,
                &format!("series `{}`", s.label),
                value,
                "as many values as times",
            ));
        }
    }
    // Colours follow labels, so the same design has the same colour in every panel.
    let mut labels: Vec<&str> = Vec::new();
    for s in fig.panels.iter().flat_map(|p| &p.series) {
        if !labels.contains(&s.label.as_str()) {
            labels.push(&s.label);
        }
    }
    let colour = |label: &str| series_colour(labels.iter().position(|l| *l == label).unwrap_or(0));
    let mut legend: Vec<LegendEntry> = labels
        .iter()
        .map(|l| LegendEntry {
            swatch: Swatch::Line(colour(l)),
            label: l.to_string(),
        })
        .collect();
    if let Some(levels) = levels.filter(|l| !l.values.is_empty()) {
        legend.push(LegendEntry {
            swatch: Swatch::Dashed(LEVEL_COLOUR),
            label: levels.label.clone(),
        });
    }
    let times = fig
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| s.t_s.iter().map(|t| t * x_factor));
    let (t0, t1) = padded_range(times, 0.0).unwrap_or((0.0, 1.0));
    let t_axis = Axis::new(AxisMap::Linear, t0, t1);
    let n = fig.panels.len() as u32;
    let legend_h = legend_height(&legend, LINE_WIDTH);

    svg(
        &fig.title,
        (LINE_WIDTH, TITLE_H + n * PANEL_H + legend_h),
        |root| {
            draw_title(root, &fig.title, LINE_WIDTH)?;
            let (_, rest) = root.split_vertically(TITLE_H);
            let (panels_area, legend_area) = rest.split_vertically(n * PANEL_H);
            for (k, (panel, area)) in fig
                .panels
                .iter()
                .zip(panels_area.split_evenly((fig.panels.len(), 1)))
                .enumerate()
            {
                let values = panel.series.iter().flat_map(|s| s.y.iter().copied());
                let (lo, hi) = padded_range(values, 0.05).unwrap_or((0.0, 1.0));
                let y = Axis::new(AxisMap::Linear, lo, hi);
                let last = k + 1 == fig.panels.len();
                let x_desc = if last { x_label } else { "" };
                let mut chart = chart(&area, (&t_axis, &y), (x_desc, &panel.y_label), Mesh::Grid)?;
                let scale = pixels_per_unit(&chart, (t1 - t0, hi - lo));
                // Each series is drawn `LINE_STEP` pixels wider than the one after it (up to
                // `WIDEST_LINE`), so that a curve lying on a later one still shows as its
                // border: two designs' whirl angles often coincide.
                let count = panel.series.len();
                for (i, s) in panel.series.iter().enumerate() {
                    let width = (LINE_PX + LINE_STEP * (count - 1 - i) as u32).min(WIDEST_LINE);
                    let pts: Vec<(f64, f64)> = s
                        .t_s
                        .iter()
                        .zip(&s.y)
                        .map(|(t, v)| (t * x_factor, *v))
                        .collect();
                    draw_path(
                        &mut chart,
                        thin(&pts, scale),
                        colour(&s.label),
                        false,
                        width,
                    )?;
                }
                let font = (FONT, LABEL_SIZE).into_font().color(&LEVEL_COLOUR);
                for (i, v) in levels
                    .filter(|_| k == 0)
                    .iter()
                    .flat_map(|l| l.values.iter().enumerate())
                {
                    draw_path(&mut chart, vec![(t0, *v), (t1, *v)], LEVEL_COLOUR, true, 1)?;
                    let (px, py) = chart.backend_coord(&(t0, *v));
                    root.draw(&Text::new(
                        format!("{}", i + 1),
                        (px + 6, py - 3),
                        font.clone().pos(Pos::new(HPos::Left, VPos::Bottom)),
                    ))?;
                }
            }
            draw_legend(&legend_area, &legend)
        },
    )
}
