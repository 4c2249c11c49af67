//! Design maps over two swept quantities (the paper's Figs. 3 and 4 over the buffer's stiffness
//! and damping): a colour field with a colour bar, the feasible region outlined, the optimum
//! and a reference window. Each axis comes with its own label, unit and scale.

use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use super::chart::{chart, draw_title, Mesh, TITLE_H};
use super::colour::{viridis, ColourScale, MISSING_COLOUR, MISSING_HATCH, ZERO_COLOUR};
use super::draw::{
    broken, draw_dot, draw_legend, draw_star, format_number, legend_height, log_ticks, nice_ticks,
    svg, Area, Axis, AxisMap, Drawn, LegendEntry, Swatch, FONT, LABEL_SIZE,
};
use crate::study::PAPER_WINDOW;
use crate::sweep::Scale;

/// A colour map of one quantity over a grid of two swept quantities at one operating point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapFigure {
    /// Figure title, e.g. "Peak catcher-bearing contact force".
    pub title: String,
    /// Operating point shown after the title, e.g. "20000 rpm".
    pub speed_label: String,
    /// The horizontal axis: one grid column per value.
    pub x: MapAxis,
    /// The vertical axis: one grid row per value.
    pub y: MapAxis,
    /// The mapped quantity, `values[row][column]` for `y.values[row]`, `x.values[column]`, in the unit of
    /// `colour_label` (e.g. N). NaN marks a design with no result (drawn grey and hatched;
    /// `null` in JSON).
    #[serde(with = "crate::report::nan::grid")]
    pub values: Vec<Vec<f64>>,
    /// Linear or logarithmic colour scale.
    pub scale: ColourScale,
    /// Colour-bar label with unit, e.g. "peak CB contact force (N)".
    pub colour_label: String,
    /// When set, cells whose value is exactly 0 get their own colour outside the colour bar,
    /// with this legend text (e.g. "0: no rotor-sleeve contact"). On a log scale, values ≤ 0 are
    /// drawn in that colour whether or not this is set.
    pub zero_label: Option<String>,
    /// Which designs meet the requirements, same shape as `values`; the boundary between feasible
    /// and infeasible cells is outlined and infeasible cells carry a dot.
    pub feasible: Option<Vec<Vec<bool>>>,
    /// The optimum found, marked with a star.
    pub optimum: Option<MapMarker>,
    /// A reference design window, drawn as a dashed rectangle.
    pub reference: Option<MapWindow>,
    /// The tolerance box of the optimum, drawn as a solid rectangle.
    #[serde(default)]
    pub tolerance_box: Option<MapWindow>,
}

/// One axis of a map: what it shows, in which unit, on which scale, at which grid values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapAxis {
    /// What the axis shows, e.g. "buffer stiffness K_f".
    pub label: String,
    /// Short name in legends, e.g. "K_f".
    pub symbol: String,
    /// Unit of the values, e.g. "N/m".
    pub unit: String,
    /// Linear or logarithmic (values must then be positive).
    pub scale: Scale,
    /// The grid values: finite, strictly increasing, at least one.
    pub values: Vec<f64>,
}

impl MapAxis {
    /// The axis description under the chart, e.g. "buffer stiffness K_f (N/m, log scale)".
    fn description(&self) -> String {
        match self.scale {
            Scale::Log => format!("{} ({}, log scale)", self.label, self.unit),
            Scale::Linear => format!("{} ({})", self.label, self.unit),
        }
    }

    fn map(&self) -> AxisMap {
        match self.scale {
            Scale::Log => AxisMap::Log10,
            Scale::Linear => AxisMap::Linear,
        }
    }

    /// A value and its unit, e.g. "K_f 2×10⁶ N/m".
    fn at(&self, v: f64) -> String {
        format!("{} {} {}", self.symbol, format_number(v), self.unit)
    }

    /// Whether `v` cannot be placed on this axis.
    fn misplaced(&self, v: f64) -> bool {
        !v.is_finite() || (self.scale == Scale::Log && v <= 0.0)
    }
}

/// A single design marked on a map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapMarker {
    /// Its value on the horizontal axis.
    pub x: f64,
    /// Its value on the vertical axis.
    pub y: f64,
    /// Legend text, e.g. "optimum (Nelder–Mead)".
    pub label: String,
}

/// A rectangular window of designs drawn on a map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapWindow {
    /// Bounds `[low, high]` on the horizontal axis.
    pub x: [f64; 2],
    /// Bounds `[low, high]` on the vertical axis.
    pub y: [f64; 2],
    /// Legend text.
    pub label: String,
}

impl MapWindow {
    /// The paper's recommended window, on a map of buffer stiffness (x) against damping (y).
    pub fn paper() -> Self {
        let w = PAPER_WINDOW;
        MapWindow {
            x: w.stiffness_n_per_m,
            y: w.damping_n_s_per_m,
            label: format!(
                "paper's window (K_f {}–{} N/m, C_f {}–{} N s/m)",
                format_number(w.stiffness_n_per_m[0]),
                format_number(w.stiffness_n_per_m[1]),
                format_number(w.damping_n_s_per_m[0]),
                format_number(w.damping_n_s_per_m[1])
            ),
        }
    }
}

const WIDTH: u32 = 860;
const CHART_H: u32 = 500;
const BAR_W: u32 = 190;

/// How one cell is painted.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Fill {
    Missing,
    Zero,
    Colour(RGBColor),
}

/// Renders a design map as SVG text.
pub fn render_map(fig: &MapFigure) -> crate::Result<String> {
    validate(fig)?;
    let range = colour_range(fig);
    let (lo, hi) = range.unwrap_or((1.0, 1.0));
    let fill = |v: f64| -> Fill {
        if v.is_nan() {
            Fill::Missing
        } else if fig.zero_label.is_some() && v == 0.0 {
            Fill::Zero
        } else {
            fig.scale
                .position(v, lo, hi)
                .map_or(Fill::Zero, |t| Fill::Colour(viridis(t)))
        }
    };
    let fills: Vec<Vec<Fill>> = fig
        .values
        .iter()
        .map(|row| row.iter().map(|v| fill(*v)).collect())
        .collect();
    let plotted = |a: &MapAxis| {
        a.values
            .iter()
            .map(|v| a.map().to_plot(*v))
            .collect::<Vec<_>>()
    };
    let (xe, ye) = (edges(&plotted(&fig.x)), edges(&plotted(&fig.y)));
    let within = |v: f64, e: &[f64]| v >= e[0] && v <= e[e.len() - 1];
    let optimum_inside = fig.optimum.as_ref().is_some_and(|m| {
        within(fig.x.map().to_plot(m.x), &xe) && within(fig.y.map().to_plot(m.y), &ye)
    });
    let legend = legend_entries(fig, &fills, optimum_inside);
    let legend_h = legend_height(&legend, WIDTH);
    let axis = |a: &MapAxis, e: &[f64]| {
        let m = a.map();
        Axis::new(m, m.to_data(e[0]), m.to_data(e[e.len() - 1]))
    };
    let (x, y) = (axis(&fig.x, &xe), axis(&fig.y, &ye));
    let (x_desc, y_desc) = (fig.x.description(), fig.y.description());

    svg(&fig.title, (WIDTH, TITLE_H + CHART_H + legend_h), |root| {
        draw_title(root, &format!("{} — {}", fig.title, fig.speed_label), WIDTH)?;
        let (_, rest) = root.split_vertically(TITLE_H);
        let (row, legend_area) = rest.split_vertically(CHART_H);
        let (chart_area, bar_area) = row.split_horizontally(WIDTH - BAR_W);
        let mut chart = chart(&chart_area, (&x, &y), (&x_desc, &y_desc), Mesh::None)?;

        for (j, row) in fills.iter().enumerate() {
            for (i, f) in row.iter().enumerate() {
                let (x0, x1, y0, y1) = (xe[i], xe[i + 1], ye[j], ye[j + 1]);
                let colour = match f {
                    Fill::Missing => MISSING_COLOUR,
                    Fill::Zero => ZERO_COLOUR,
                    Fill::Colour(c) => *c,
                };
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x0, y0), (x1, y1)],
                    colour.filled(),
                )))?;
                if *f == Fill::Missing {
                    // Three parallel diagonals u + v = s across the cell, clipped to it.
                    let at = |u: f64, v: f64| (x0 + u * (x1 - x0), y0 + v * (y1 - y0));
                    for s in [0.5, 1.0, 1.5] {
                        let ends = if s <= 1.0 {
                            [at(s, 0.0), at(0.0, s)]
                        } else {
                            [at(1.0, s - 1.0), at(s - 1.0, 1.0)]
                        };
                        chart.draw_series(std::iter::once(PathElement::new(
                            ends,
                            MISSING_HATCH.stroke_width(1),
                        )))?;
                    }
                }
            }
        }

        if let Some(feasible) = &fig.feasible {
            let segments = boundary(feasible, &xe, &ye);
            for (colour, width) in [(WHITE, 5), (BLACK, 2)] {
                chart.draw_series(
                    segments
                        .iter()
                        .map(|s| PathElement::new(s.to_vec(), colour.stroke_width(width))),
                )?;
            }
            for (j, row) in feasible.iter().enumerate() {
                for (i, ok) in row.iter().enumerate() {
                    if !ok {
                        let centre = ((xe[i] + xe[i + 1]) / 2.0, (ye[j] + ye[j + 1]) / 2.0);
                        draw_dot(root, chart.backend_coord(&centre))?;
                    }
                }
            }
        }

        let (xr, yr) = (chart.x_range(), chart.y_range());
        let clip = |p: (f64, f64)| (p.0.clamp(xr.start, xr.end), p.1.clamp(yr.start, yr.end));
        for (w, dashed) in [(&fig.reference, true), (&fig.tolerance_box, false)] {
            let Some(w) = w else { continue };
            let (a, b) = (
                clip((x.to_plot(w.x[0]), y.to_plot(w.y[0]))),
                clip((x.to_plot(w.x[1]), y.to_plot(w.y[1]))),
            );
            let corners = vec![a, (b.0, a.1), b, (a.0, b.1), a];
            chart.draw_series(std::iter::once(PathElement::new(
                corners.clone(),
                WHITE.stroke_width(4),
            )))?;
            if dashed {
                chart.draw_series(std::iter::once(DashedPathElement::new(
                    corners,
                    9,
                    6,
                    BLACK.stroke_width(2),
                )))?;
            } else {
                chart.draw_series(std::iter::once(PathElement::new(
                    corners,
                    BLACK.stroke_width(2),
                )))?;
            }
        }
        if let Some(m) = fig.optimum.as_ref().filter(|_| optimum_inside) {
            draw_star(root, chart.backend_coord(&(x.to_plot(m.x), y.to_plot(m.y))))?;
        }

        let (_, plot_y) = chart.plotting_area().get_pixel_range();
        let base = bar_area.get_base_pixel().1;
        draw_colour_bar(
            &bar_area,
            fig,
            range,
            (plot_y.start - base, plot_y.end - base),
        )?;
        draw_legend(&legend_area, &legend)
    })
}

/// Draws the colour bar between pixel rows `top..bottom` of `area`, with ticks, the colour
/// label, and the data's minimum and maximum written out at the ends.
fn draw_colour_bar(
    area: &Area,
    fig: &MapFigure,
    range: Option<(f64, f64)>,
    (top, bottom): (i32, i32),
) -> Drawn {
    let (x0, x1) = (14, 40);
    let font = (FONT, LABEL_SIZE).into_font().color(&BLACK);
    let Some((lo, hi)) = range else {
        return area.draw(&Text::new("no values", (x0, (top + bottom) / 2), font));
    };
    let steps = 128;
    let height = f64::from(bottom - top);
    for s in 0..steps {
        let ya = bottom - (height * s as f64 / steps as f64).round() as i32;
        let yb = bottom - (height * (s + 1) as f64 / steps as f64).round() as i32;
        area.draw(&Rectangle::new(
            [(x0, yb), (x1, ya)],
            viridis((s as f64 + 0.5) / steps as f64).filled(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))?;
    let ticks = match fig.scale {
        ColourScale::Log => log_ticks(lo, hi),
        ColourScale::Linear => nice_ticks(lo, hi, 6),
    };
    for t in ticks.into_iter().filter(|t| *t >= lo && *t <= hi) {
        let Some(pos) = fig.scale.position(t, lo, hi) else {
            continue;
        };
        let y = bottom - (pos * height).round() as i32;
        area.draw(&PathElement::new(
            [(x1, y), (x1 + 5, y)],
            BLACK.stroke_width(1),
        ))?;
        area.draw(&Text::new(
            format_number(t),
            (x1 + 8, y),
            font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    let ends = font.clone().pos(Pos::new(HPos::Left, VPos::Bottom));
    area.draw(&Text::new(
        format!("max {}", format_number(hi)),
        (x0 - 6, top - 6),
        ends.clone(),
    ))?;
    area.draw(&Text::new(
        format!("min {}", format_number(lo)),
        (x0 - 6, bottom + 22),
        ends,
    ))?;
    let (w, _) = area.dim_in_pixel();
    area.draw(&Text::new(
        fig.colour_label.clone(),
        (w as i32 - 22, (top + bottom) / 2),
        (FONT, LABEL_SIZE + 1.0)
            .into_font()
            .color(&BLACK)
            .transform(FontTransform::Rotate90)
            .pos(Pos::new(HPos::Center, VPos::Center)),
    ))
}

/// Legend entries for what the map shows; `optimum_inside` tells whether the star was drawn.
fn legend_entries(fig: &MapFigure, fills: &[Vec<Fill>], optimum_inside: bool) -> Vec<LegendEntry> {
    let any = |f: Fill| fills.iter().flatten().any(|g| *g == f);
    let mut out = Vec::new();
    let mut push = |swatch, label: String| out.push(LegendEntry { swatch, label });
    if any(Fill::Missing) {
        push(Swatch::Hatched, "no result".into());
    }
    if any(Fill::Zero) {
        let label = fig
            .zero_label
            .clone()
            .unwrap_or_else(|| "≤ 0 (off the log scale)".into());
        push(Swatch::Fill(ZERO_COLOUR), label);
    }
    if let Some(feasible) = &fig.feasible {
        let (some_in, some_out) = (
            feasible.iter().flatten().any(|b| *b),
            feasible.iter().flatten().any(|b| !b),
        );
        if some_in && some_out {
            push(Swatch::Boundary, "feasible-region boundary".into());
        }
        if some_out {
            push(Swatch::Dot, "infeasible design".into());
        }
    }
    if let Some(w) = &fig.reference {
        push(Swatch::Dashed(BLACK), w.label.clone());
    }
    if let Some(w) = &fig.tolerance_box {
        push(Swatch::Line(BLACK), w.label.clone());
    }
    if let Some(m) = &fig.optimum {
        let at = format!("{}, {}", fig.x.at(m.x), fig.y.at(m.y));
        let label = if optimum_inside {
            format!("{}: {at}", m.label)
        } else {
            format!("{}: {at} (outside the map)", m.label)
        };
        push(Swatch::Star, label);
    }
    out
}

/// Minimum and maximum of the values that take a colour from the bar.
fn colour_range(fig: &MapFigure) -> Option<(f64, f64)> {
    fig.values
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .filter(|v| !(fig.zero_label.is_some() && *v == 0.0))
        .filter(|v| fig.scale == ColourScale::Linear || *v > 0.0)
        .fold(None, |acc, v| {
            Some(acc.map_or((v, v), |(a, b): (f64, f64)| (a.min(v), b.max(v))))
        })
}

/// Cell edges around centres `c` (plot coordinates): midpoints inside, half a step beyond the
/// ends; a single centre gets a cell of width 1 (a decade on the log axis).
fn edges(c: &[f64]) -> Vec<f64> {
    if c.len() == 1 {
        let h = if c[0] == 0.0 {
            0.5
        } else {
            (c[0].abs() * 0.1).min(0.5)
        };
        return vec![c[0] - h, c[0] + h];
    }
    let n = c.len();
    let mut e = Vec::with_capacity(n + 1);
    e.push(c[0] - (c[1] - c[0]) / 2.0);
    e.extend(c.windows(2).map(|w| (w[0] + w[1]) / 2.0));
    e.push(c[n - 1] + (c[n - 1] - c[n - 2]) / 2.0);
    e
}

/// Segments (plot coordinates) along every cell edge that separates a feasible from an
/// infeasible cell.
fn boundary(feasible: &[Vec<bool>], xe: &[f64], ye: &[f64]) -> Vec<[(f64, f64); 2]> {
    let mut out = Vec::new();
    for (j, row) in feasible.iter().enumerate() {
        for (i, ok) in row.iter().enumerate() {
            if i + 1 < row.len() && row[i + 1] != *ok {
                out.push([(xe[i + 1], ye[j]), (xe[i + 1], ye[j + 1])]);
            }
            if feasible.get(j + 1).is_some_and(|above| above[i] != *ok) {
                out.push([(xe[i], ye[j + 1]), (xe[i + 1], ye[j + 1])]);
            }
        }
    }
    out
}

fn validate(fig: &MapFigure) -> crate::Result<()> {
    let t = &fig.title;
    for (key, axis) in [("x.values", &fig.x), ("y.values", &fig.y)] {
        let v = &axis.values;
        if v.is_empty()
            || v.windows(2).any(|w| w[1] <= w[0])
            || v.iter().any(|x| axis.misplaced(*x))
        {
            return Err(broken(
                t,
                key,
                format!("{v:?}"),
                "finite, strictly increasing, at least one value (positive on a log scale)",
            ));
        }
    }
    let shape = format!(
        "{} rows (one per y value) of {} values (one per x value)",
        fig.y.values.len(),
        fig.x.values.len()
    );
    fn shaped<T>(rows: &[Vec<T>], fig: &MapFigure) -> bool {
        rows.len() == fig.y.values.len() && rows.iter().all(|r| r.len() == fig.x.values.len())
    }
    if !shaped(&fig.values, fig) {
        return Err(broken(
            t,
            "values",
            format!("{} rows", fig.values.len()),
            &shape,
        ));
    }
    if let Some(v) = fig.values.iter().flatten().find(|v| v.is_infinite()) {
        return Err(broken(
            t,
            "values",
            v,
            "finite numbers, or NaN for a missing result",
        ));
    }
    if let Some(f) = &fig.feasible {
        if !shaped(f, fig) {
            return Err(broken(t, "feasible", format!("{} rows", f.len()), &shape));
        }
    }
    if let Some(m) = &fig.optimum {
        if fig.x.misplaced(m.x) || fig.y.misplaced(m.y) {
            return Err(broken(
                t,
                "optimum",
                format!("({}, {})", m.x, m.y),
                "finite, and positive on a log axis",
            ));
        }
    }
    for (w, name) in [
        (&fig.reference, "reference"),
        (&fig.tolerance_box, "tolerance_box"),
    ] {
        let Some(w) = w else { continue };
        let bad = |a: &MapAxis, b: [f64; 2]| a.misplaced(b[0]) || a.misplaced(b[1]) || b[1] <= b[0];
        if bad(&fig.x, w.x) || bad(&fig.y, w.y) {
            return Err(broken(
                t,
                name,
                format!("{:?} × {:?}", w.x, w.y),
                "finite bounds [low, high] with low < high, positive on a log axis",
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_surround_centres() {
        assert_eq!(edges(&[1.0, 2.0, 4.0]), vec![0.5, 1.5, 3.0, 5.0]);
        assert_eq!(edges(&[6.0]).len(), 2);
    }

    #[test]
    fn boundary_separates_feasible_cells() {
        // A feasible 2×2 block in the lower left of a 3×3 grid: two vertical and two horizontal
        // segments.
        let f = vec![
            vec![true, true, false],
            vec![true, true, false],
            vec![false, false, false],
        ];
        let e = [0.0, 1.0, 2.0, 3.0];
        let segs = boundary(&f, &e, &e);
        assert_eq!(segs.len(), 4);
        assert!(segs.contains(&[(2.0, 0.0), (2.0, 1.0)]));
        assert!(segs.contains(&[(0.0, 2.0), (1.0, 2.0)]));
    }
}
