//! Line figures: rotor orbits in the clearance (the paper's Figs. 5 and 6), quantities against
//! time, and optimiser convergence.

use plotters::coord::cartesian::Cartesian2d;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use super::colour::series_colour;
use super::draw::{
    draw_legend, invalid, legend_height, padded_range, svg, thin, Area, Axis, AxisMap, Drawn,
    LegendEntry, Swatch, FONT, LABEL_SIZE, TITLE_SIZE,
};

/// Rotor (and sleeve) paths inside the catcher-bearing clearance, seen along the shaft.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitFigure {
    /// Figure title, e.g. "Orbits at the drive-end catcher bearing".
    pub title: String,
    /// One entry per design shown (recommended design, listed designs, no buffer).
    pub series: Vec<OrbitSeries>,
    /// Radial clearance of the catcher bearing, drawn as a circle (m).
    pub clearance_m: f64,
    /// Radial air gap of the magnetic bearing, drawn as a circle (m).
    pub air_gap_m: f64,
}

/// The paths of one design: rotor centre and buffer sleeve centre, as `[X, Y]` points in metres
/// with X downward (gravity) and Y horizontal. They are drawn with Y to the right and +X down.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitSeries {
    /// Legend text, e.g. "K_f 2×10⁶ N/m, C_f 4000 N s/m".
    pub label: String,
    /// Rotor centre path `[X, Y]` (m).
    pub rotor_m: Vec<[f64; 2]>,
    /// Sleeve centre path `[X, Y]` (m); empty when there is no buffer.
    pub sleeve_m: Vec<[f64; 2]>,
}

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
    /// Sample times (s); drawn in ms.
    pub t_s: Vec<f64>,
    /// Values at those times, in the unit of the panel's `y_label`; non-finite values (`null` in
    /// JSON) break the curve.
    #[serde(with = "super::nan::seq")]
    pub y: Vec<f64>,
}

/// Best objective found against the number of evaluations, for one or more optimisers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceFigure {
    /// Figure title.
    pub title: String,
    /// Vertical axis label with unit, e.g. "best peak CB force (N)".
    pub y_label: String,
    /// One trace per method.
    pub traces: Vec<ConvergenceTrace>,
}

/// One optimiser's progress.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceTrace {
    /// Legend text (method name).
    pub label: String,
    /// `best[i]`: best objective after evaluation `i + 1`; NaN (`null` in JSON) until a first
    /// valid evaluation.
    #[serde(with = "super::nan::seq")]
    pub best: Vec<f64>,
    /// 1-based evaluation numbers at which a new stage of the method begins (e.g. global search
    /// hands over to local refinement); drawn as dashed vertical lines.
    pub stage_starts: Vec<usize>,
}

const TITLE_H: u32 = 44;
const MARGIN: u32 = 12;
const Y_LABELS: u32 = 82;
const X_LABELS: u32 = 58;
const LINE_WIDTH: u32 = 900;
const PANEL_H: u32 = 300;
const ORBIT_PLOT: u32 = 600;
const GREY: RGBColor = RGBColor(90, 90, 90);

fn draw_title(root: &Area, title: &str, width: u32) -> Drawn {
    root.draw(&Text::new(
        title.to_string(),
        (width as i32 / 2, 14),
        (FONT, TITLE_SIZE)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top)),
    ))
}

/// Renders rotor and sleeve orbits with the clearance circles, axes in µm at equal scale.
pub fn render_orbit(fig: &OrbitFigure) -> crate::Result<String> {
    for (key, r) in [
        ("clearance_m", fig.clearance_m),
        ("air_gap_m", fig.air_gap_m),
    ] {
        if !(r.is_finite() && r > 0.0) {
            return Err(invalid(&fig.title, key, r, "a positive radius in metres"));
        }
    }
    // Plot coordinates in µm: horizontal = Y, vertical = X (negated by the axis so +X runs down).
    let um = |p: &[f64; 2]| (p[1] * 1e6, p[0] * 1e6);
    let reach = fig
        .series
        .iter()
        .flat_map(|s| s.rotor_m.iter().chain(&s.sleeve_m))
        .map(|p| p[0].hypot(p[1]) * 1e6)
        .filter(|r| r.is_finite())
        .fold(fig.clearance_m.max(fig.air_gap_m) * 1e6, f64::max)
        * 1.08;
    let x = Axis::new(AxisMap::Linear, -reach, reach);
    let y = Axis::new(AxisMap::Negated, -reach, reach);

    let mut legend = Vec::new();
    for (i, s) in fig.series.iter().enumerate() {
        let c = series_colour(i);
        legend.push(LegendEntry {
            swatch: Swatch::Line(c),
            label: format!("{}: rotor", s.label),
        });
        if !s.sleeve_m.is_empty() {
            legend.push(LegendEntry {
                swatch: Swatch::Dashed(c),
                label: format!("{}: sleeve", s.label),
            });
        }
    }
    let circles = [
        (fig.clearance_m, "CB clearance", false),
        (fig.air_gap_m, "AMB air gap", true),
    ];
    for (r, name, dashed) in circles {
        let swatch = if dashed {
            Swatch::Dashed(GREY)
        } else {
            Swatch::Line(GREY)
        };
        legend.push(LegendEntry {
            swatch,
            label: format!("{name} (r = {} µm)", super::format_number(r * 1e6)),
        });
    }
    // A square plotting area with equal ranges gives equal µm per pixel on both axes.
    let width = ORBIT_PLOT + Y_LABELS + 2 * MARGIN;
    let chart_h = ORBIT_PLOT + X_LABELS + 2 * MARGIN;
    let legend_h = legend_height(&legend, width);

    svg(&fig.title, (width, TITLE_H + chart_h + legend_h), |root| {
        draw_title(root, &fig.title, width)?;
        let (_, rest) = root.split_vertically(TITLE_H);
        let (chart_area, legend_area) = rest.split_vertically(chart_h);
        let mut chart = ChartBuilder::on(&chart_area)
            .margin(MARGIN)
            .x_label_area_size(X_LABELS)
            .y_label_area_size(Y_LABELS)
            .build_cartesian_2d(x.clone(), y.clone())?;
        chart
            .configure_mesh()
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(225, 225, 225))
            .x_desc("Y, horizontal (µm)")
            .y_desc("X, downward (µm)")
            .x_label_formatter(&|v| x.label(*v))
            .y_label_formatter(&|v| y.label(*v))
            .label_style((FONT, LABEL_SIZE))
            .axis_desc_style((FONT, LABEL_SIZE + 1.0))
            .draw()?;
        let px_per_um = f64::from(ORBIT_PLOT) / (2.0 * reach);
        for (r, _, dashed) in circles {
            let ring: Vec<(f64, f64)> = (0..=360)
                .map(|d| f64::from(d).to_radians())
                .map(|a| (r * 1e6 * a.cos(), r * 1e6 * a.sin()))
                .collect();
            draw_path(&mut chart, ring, GREY, dashed, 2)?;
        }
        for (i, s) in fig.series.iter().enumerate() {
            let c = series_colour(i);
            let to_plot = |path: &[[f64; 2]]| {
                let pts: Vec<(f64, f64)> = path
                    .iter()
                    .map(um)
                    .map(|(h, v)| (h, y.to_plot(v)))
                    .collect();
                thin(&pts, (px_per_um, px_per_um))
            };
            draw_path(&mut chart, to_plot(&s.sleeve_m), c, true, 2)?;
            draw_path(&mut chart, to_plot(&s.rotor_m), c, false, 2)?;
        }
        draw_legend(&legend_area, &legend)
    })
}

type Chart<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<Axis, Axis>>;

/// Draws a polyline in plot coordinates, solid or dashed, breaking it at non-finite points.
fn draw_path(
    chart: &mut Chart,
    points: Vec<(f64, f64)>,
    colour: RGBColor,
    dashed: bool,
    width: u32,
) -> Drawn {
    let style = colour.stroke_width(width);
    for run in points
        .split(|(a, b)| !(a.is_finite() && b.is_finite()))
        .filter(|r| r.len() > 1)
    {
        if dashed {
            chart.draw_series(std::iter::once(DashedPathElement::new(
                run.to_vec(),
                8,
                5,
                style,
            )))?;
        } else {
            chart.draw_series(std::iter::once(PathElement::new(run.to_vec(), style)))?;
        }
    }
    Ok(())
}

/// Renders one or more panels of quantities against time (ms), sharing the time axis.
pub fn render_time(fig: &TimeFigure) -> crate::Result<String> {
    if fig.panels.is_empty() {
        return Err(invalid(&fig.title, "panels", 0, "at least one panel"));
    }
    for s in fig.panels.iter().flat_map(|p| &p.series) {
        if s.t_s.len() != s.y.len() {
            let value = format!("{} times, {} values", s.t_s.len(), s.y.len());
            return Err(invalid(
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
    let legend: Vec<LegendEntry> = labels
        .iter()
        .map(|l| LegendEntry {
            swatch: Swatch::Line(colour(l)),
            label: l.to_string(),
        })
        .collect();
    let times = fig
        .panels
        .iter()
        .flat_map(|p| &p.series)
        .flat_map(|s| s.t_s.iter().map(|t| t * 1e3));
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
                let mut chart = line_chart(
                    &area,
                    &t_axis,
                    &y,
                    if last { "time (ms)" } else { "" },
                    &panel.y_label,
                )?;
                let scale = pixels_per_unit(&chart, (t1 - t0, hi - lo));
                for s in &panel.series {
                    let pts: Vec<(f64, f64)> =
                        s.t_s.iter().zip(&s.y).map(|(t, v)| (t * 1e3, *v)).collect();
                    draw_path(&mut chart, thin(&pts, scale), colour(&s.label), false, 2)?;
                }
            }
            draw_legend(&legend_area, &legend)
        },
    )
}

/// A chart with light grid lines and our tick labels on `area`.
fn line_chart<'a, 'b>(
    area: &'a Area<'b>,
    x: &Axis,
    y: &Axis,
    x_desc: &str,
    y_desc: &str,
) -> Result<Chart<'a, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let x_label = |v: &f64| x.label(*v);
    let y_label = |v: &f64| y.label(*v);
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(225, 225, 225))
        .y_desc(y_desc)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .label_style((FONT, LABEL_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE + 1.0));
    if !x_desc.is_empty() {
        mesh.x_desc(x_desc);
    }
    mesh.draw()?;
    Ok(chart)
}

/// Pixels per plot unit along each axis, for thinning paths to what the screen can show.
fn pixels_per_unit(chart: &Chart, (dx, dy): (f64, f64)) -> (f64, f64) {
    let (px, py) = chart.plotting_area().get_pixel_range();
    (
        f64::from(px.end - px.start) / dx.max(f64::MIN_POSITIVE),
        f64::from(py.end - py.start) / dy.max(f64::MIN_POSITIVE),
    )
}

/// Renders the best objective against evaluation number, one trace per method, with each
/// method's stage boundaries; the vertical axis is logarithmic when every value is positive.
pub fn render_convergence(fig: &ConvergenceFigure) -> crate::Result<String> {
    let finite = || {
        fig.traces
            .iter()
            .flat_map(|t| t.best.iter().copied())
            .filter(|v| v.is_finite())
    };
    if finite().next().is_none() {
        return Err(invalid(
            &fig.title,
            "traces",
            "no finite objective value",
            "at least one evaluated design",
        ));
    }
    let log = finite().all(|v| v > 0.0);
    let evaluations = fig
        .traces
        .iter()
        .map(|t| t.best.len())
        .max()
        .unwrap_or(1)
        .max(2) as f64;
    let x = Axis::new(AxisMap::Linear, 1.0, evaluations);
    let y = if log {
        let (lo, hi) = finite().fold((f64::INFINITY, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
        // Pad by a fraction of the log span (or ×1.5 for a flat trace), like linear axes get.
        let pad = if hi > lo { (hi / lo).powf(0.05) } else { 1.5 };
        Axis::new(AxisMap::Log10, lo / pad, hi * pad)
    } else {
        let (lo, hi) = padded_range(finite(), 0.05).unwrap_or((0.0, 1.0));
        Axis::new(AxisMap::Linear, lo, hi)
    };
    let mut legend = Vec::new();
    for (i, t) in fig.traces.iter().enumerate() {
        legend.push(LegendEntry {
            swatch: Swatch::Line(series_colour(i)),
            label: t.label.clone(),
        });
        if !t.stage_starts.is_empty() {
            legend.push(LegendEntry {
                swatch: Swatch::Dashed(series_colour(i)),
                label: format!("{}: stage boundary", t.label),
            });
        }
    }
    let legend_h = legend_height(&legend, LINE_WIDTH);

    svg(
        &fig.title,
        (LINE_WIDTH, TITLE_H + PANEL_H + 80 + legend_h),
        |root| {
            draw_title(root, &fig.title, LINE_WIDTH)?;
            let (_, rest) = root.split_vertically(TITLE_H);
            let (chart_area, legend_area) = rest.split_vertically(PANEL_H + 80);
            let mut chart = line_chart(&chart_area, &x, &y, "evaluation", &fig.y_label)?;
            let (ylo, yhi) = (chart.y_range().start, chart.y_range().end);
            for (i, t) in fig.traces.iter().enumerate() {
                let c = series_colour(i);
                // Best-so-far is a staircase: it holds until an evaluation improves on it.
                let mut steps: Vec<(f64, f64)> = Vec::new();
                for (k, v) in t
                    .best
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.is_finite() && (!log || **v > 0.0))
                {
                    let (e, p) = ((k + 1) as f64, y.to_plot(*v));
                    if let Some(&(_, prev)) = steps.last() {
                        steps.push((e, prev));
                    }
                    steps.push((e, p));
                }
                draw_path(&mut chart, steps, c, false, 2)?;
                for s in &t.stage_starts {
                    draw_path(
                        &mut chart,
                        vec![(*s as f64, ylo), (*s as f64, yhi)],
                        c,
                        true,
                        1,
                    )?;
                }
            }
            draw_legend(&legend_area, &legend)
        },
    )
}
