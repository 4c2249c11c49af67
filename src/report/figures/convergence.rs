//! Optimiser convergence: the best objective against the number of evaluations.

use serde::{Deserialize, Serialize};

use super::chart::{chart, draw_path, draw_title, Mesh, TITLE_H};
use super::colour::series_colour;
use super::draw::{
    broken, draw_legend, legend_height, padded_range, svg, Axis, AxisMap, LegendEntry, Swatch,
    FONT, LABEL_SIZE,
};
use super::time::{LINE_WIDTH, PANEL_H};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Best objective found against the number of evaluations, for one or more optimisers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceFigure {
    /// Figure title.
    pub title: String,
    /// Vertical axis label with unit, e.g. "best peak CB force (N)".
    pub y_label: String,
    /// One trace per method.
    pub traces: Vec<ConvergenceTrace>,
    /// What a stage boundary is, for the legend (e.g. "new round of scenario generation");
    /// empty for "stage boundary".
    #[serde(default)]
    pub stage_label: String,
}

/// One optimiser's progress.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvergenceTrace {
    /// Legend text (method name).
    pub label: String,
    /// `best[i]`: best objective after evaluation `i + 1`; NaN (`null` in JSON) until a first
    /// valid evaluation.
    #[serde(with = "crate::report::nan::seq")]
    pub best: Vec<f64>,
    /// 1-based evaluation numbers at which a new stage of the method begins (e.g. global search
    /// hands over to local refinement); drawn as dashed vertical lines.
    pub stage_starts: Vec<usize>,
}

/// What a stage with no shown value says across its span.
const BLANK_TEXT: &str = "none feasible";
/// The width below which [`BLANK_TEXT`] is written upwards (px).
const BLANK_TEXT_PX: i32 = 130;

/// The stages of `trace` (first and last evaluation number) in which no value is drawn: none
/// finite, or (on a logarithmic axis) none positive.
fn blank_stages(trace: &ConvergenceTrace, log: bool) -> Vec<(usize, usize)> {
    let n = trace.best.len();
    let mut starts: Vec<usize> = std::iter::once(1)
        .chain(trace.stage_starts.iter().copied())
        .filter(|s| (1..=n).contains(s))
        .collect();
    starts.sort_unstable();
    starts.dedup();
    let ends = starts.iter().skip(1).map(|s| s - 1).chain([n]);
    starts
        .iter()
        .zip(ends)
        .map(|(&from, to)| (from, to))
        .filter(|&(from, to)| {
            trace.best[from - 1..to]
                .iter()
                .all(|v| !v.is_finite() || (log && *v <= 0.0))
        })
        .collect()
}

/// Renders the best objective against evaluation number, one trace per method, with each
/// method's stage boundaries, and "none feasible" across a stage with no value; the vertical
/// axis is logarithmic when every value is positive.
pub fn render_convergence(fig: &ConvergenceFigure) -> crate::Result<String> {
    let finite = || {
        fig.traces
            .iter()
            .flat_map(|t| t.best.iter().copied())
            .filter(|v| v.is_finite())
    };
    if finite().next().is_none() {
        return Err(broken(
            &fig.title,
            "traces",
            "no finite objective value",
            "at least one evaluated design",
        ));
    }
    // Logarithmic only over a decade or more: a narrower span would carry too few ticks.
    let log = finite().all(|v| v > 0.0) && {
        let (lo, hi) = finite().fold((f64::INFINITY, 0.0_f64), |(a, b), v| (a.min(v), b.max(v)));
        hi >= 10.0 * lo
    };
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
                label: format!(
                    "{}: {}",
                    t.label,
                    if fig.stage_label.is_empty() {
                        "stage boundary"
                    } else {
                        &fig.stage_label
                    }
                ),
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
            let mut chart = chart(
                &chart_area,
                (&x, &y),
                ("evaluation", &fig.y_label),
                Mesh::Grid,
            )?;
            let (ylo, yhi) = (chart.y_range().start, chart.y_range().end);
            for (i, t) in fig.traces.iter().enumerate() {
                let c = series_colour(i);
                // Best-so-far is a staircase: it holds until an evaluation improves on it. It
                // breaks where there is no value (NaN) and where a new stage starts afresh.
                let mut steps: Vec<(f64, f64)> = Vec::new();
                for (k, v) in t.best.iter().enumerate() {
                    let e = (k + 1) as f64;
                    let shown = v.is_finite() && (!log || *v > 0.0);
                    if !shown || t.stage_starts.contains(&(k + 1)) {
                        steps.push((e, f64::NAN));
                    }
                    if !shown {
                        continue;
                    }
                    let p = y.to_plot(*v);
                    if let Some(&(_, prev)) = steps.last().filter(|(_, q)| q.is_finite()) {
                        steps.push((e, prev));
                    }
                    steps.push((e, p));
                }
                draw_path(&mut chart, steps, c, false, 2)?;
                for (from, to) in blank_stages(t, log) {
                    // A whole stage without a line would read as a stage not run.
                    let at = chart.backend_coord(&(0.5 * (from + to) as f64, 0.5 * (ylo + yhi)));
                    let (left, _) = chart.backend_coord(&(from as f64, ylo));
                    let (right, _) = chart.backend_coord(&(to as f64, ylo));
                    let font = (FONT, LABEL_SIZE).into_font().color(&c);
                    let font = if right - left < BLANK_TEXT_PX {
                        font.transform(FontTransform::Rotate270)
                    } else {
                        font
                    };
                    root.draw(&Text::new(
                        BLANK_TEXT,
                        at,
                        font.pos(Pos::new(HPos::Center, VPos::Center)),
                    ))?;
                }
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
