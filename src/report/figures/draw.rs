//! What every figure shares: the SVG canvas, axes with explicit ticks, number formatting and the
//! legend strip.
//!
//! Fonts: plotters is built without `ttf` and `ab_glyph`, so it falls back to its "naive" font
//! module, which needs no font file and estimates a text's width from its length. The SVG
//! backend writes every label as a `<text>` element naming the generic `sans-serif` family, and
//! the browser that opens the report lays the text out with whatever fonts it has. Nothing here
//! depends on the estimate beyond the legend's column width, which has a wide margin, and label
//! areas are sized explicitly, so rendering works on a machine with no fonts at all.

use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use crate::problem::label::format_number;
use crate::Error;

/// The font family every label asks for; see the module comment.
pub(crate) const FONT: &str = "sans-serif";
/// Size of tick labels, legend entries and axis descriptions, in plotters' units (the SVG
/// backend writes a font-size of this / 1.24 px).
pub(crate) const LABEL_SIZE: f64 = 17.0;
/// Size of figure titles, in the same units.
pub(crate) const TITLE_SIZE: f64 = 23.0;

/// A drawing area on the SVG string backend.
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// What plotters' drawing calls return on that backend.
pub(crate) type Drawn = Result<(), DrawingAreaErrorKind<std::io::Error>>;

/// Draws a figure of `size` pixels with `draw` and returns the SVG text.
pub(crate) fn svg(
    title: &str,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Drawn,
) -> crate::Result<String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE)
            .and_then(|()| draw(&root))
            .and_then(|()| root.present())
            .map_err(|e| {
                Error::internal(format!("figure `{title}`"), "svg", e, "a drawn figure")
            })?;
    }
    // Heat-map cells and colour-bar steps are rectangles that share edges; anti-aliasing both
    // edges of a shared pixel boundary shows faint seams, which crisp edges remove. Every
    // rectangle drawn here is axis-aligned, so none loses anything by it.
    Ok(out.replace("<rect ", "<rect shape-rendering=\"crispEdges\" "))
}

/// A figure handed data it cannot show: the study gathers every figure's data checked, so
/// this is a fault of rotordrop; the origin names the figure.
pub(crate) fn broken(
    figure: &str,
    key: &str,
    value: impl std::fmt::Display,
    expected: &str,
) -> Error {
    Error::internal(format!("figure `{figure}`"), key, value, expected)
}

/// How data values map onto a chart axis. Plotting happens in the mapped space so that every
/// chart has the same coordinate type and straight lines stay straight on screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum AxisMap {
    /// Plot the value itself.
    Linear,
    /// Plot log10 of the value (values must be positive).
    Log10,
    /// Plot minus the value, so that positive values run downward on a vertical axis.
    Negated,
}

impl AxisMap {
    /// Data value to plot coordinate.
    pub(crate) fn to_plot(self, v: f64) -> f64 {
        match self {
            AxisMap::Linear => v,
            AxisMap::Log10 => v.log10(),
            AxisMap::Negated => -v,
        }
    }

    /// Plot coordinate back to the data value (for tick labels).
    pub(crate) fn to_data(self, p: f64) -> f64 {
        match self {
            AxisMap::Linear => p,
            AxisMap::Log10 => 10f64.powf(p),
            AxisMap::Negated => -p,
        }
    }
}

/// An axis over a data range, with ticks chosen here rather than by plotters so that log axes
/// get 1-2-5 decades and every label goes through [`format_number`]. Its values, as plotters
/// sees them, are plot coordinates (see [`AxisMap`]).
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    map: AxisMap,
    range: Range<f64>,
    ticks: Vec<f64>,
}

impl Axis {
    /// An axis spanning `lo..hi` in data units (`lo < hi`; positive for [`AxisMap::Log10`]).
    pub(crate) fn new(map: AxisMap, lo: f64, hi: f64) -> Self {
        let (a, b) = (map.to_plot(lo), map.to_plot(hi));
        let ticks = match map {
            AxisMap::Log10 => log_ticks(lo, hi),
            AxisMap::Linear | AxisMap::Negated => nice_ticks(lo, hi, 6),
        };
        Axis {
            map,
            range: a.min(b)..a.max(b),
            ticks: ticks.into_iter().map(|t| map.to_plot(t)).collect(),
        }
    }

    /// Tick label for a plot coordinate.
    pub(crate) fn label(&self, p: f64) -> String {
        format_number(self.map.to_data(p))
    }

    /// Data value to plot coordinate.
    pub(crate) fn to_plot(&self, v: f64) -> f64 {
        self.map.to_plot(v)
    }
}

impl Ranged for Axis {
    // Labels always come from `label` through the mesh's label formatter; plotters only needs
    // some formatter to exist, and f64's Debug is it.
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let span = self.range.end - self.range.start;
        let f = if span > 0.0 {
            (value - self.range.start) / span
        } else {
            0.5
        };
        limit.0 + (f * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        // A chart that asks for no labels on an axis (rows of bars, not values) gets none.
        if hint.max_num_points() == 0 {
            return Vec::new();
        }
        self.ticks.clone()
    }

    fn range(&self) -> Range<f64> {
        self.range.clone()
    }
}

/// Range of finite values, padded by `pad` of the span on both sides; a single value gets a span
/// of its own magnitude so the axis is never empty.
pub(crate) fn padded_range(values: impl IntoIterator<Item = f64>, pad: f64) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc: Option<(f64, f64)>, v| {
            Some(acc.map_or((v, v), |(a, b)| (a.min(v), b.max(v))))
        })?;
    if hi > lo {
        let d = (hi - lo) * pad;
        Some((lo - d, hi + d))
    } else {
        let d = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        Some((lo - d, hi + d))
    }
}

/// Drops points that would land within half a pixel, on both axes, of the last point kept, so
/// that a long simulated path does not bloat the SVG with invisible detail. `scale` is pixels per
/// plot unit on each axis. The last point and every non-finite point (a break) are kept, and so
/// is any excursion of half a pixel or more, such as a contact-force spike.
pub(crate) fn thin(points: &[(f64, f64)], (sx, sy): (f64, f64)) -> Vec<(f64, f64)> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len().min(4096));
    for (i, p) in points.iter().enumerate() {
        let keep = match out.last() {
            None => true,
            Some(q) => {
                i + 1 == points.len()
                    || !finite(p)
                    || !finite(q)
                    || ((p.0 - q.0) * sx).abs() >= 0.5
                    || ((p.1 - q.1) * sy).abs() >= 0.5
            }
        };
        if keep {
            out.push(*p);
        }
    }
    out
}

/// Round-number ticks covering `lo..hi`, about `target` of them, steps of 1, 2, 2.5 or 5 × 10^k.
pub(crate) fn nice_ticks(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        return vec![lo];
    }
    let raw = (hi - lo) / target.max(1) as f64;
    let k = raw.log10().floor() as i32;
    let mantissa = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .find(|m| m * 10f64.powi(k) >= raw)
        .unwrap_or(10.0);
    // A tick is (i × mantissa) × 10^k. With k < 0, dividing the exact product by the exact
    // power of ten rounds once, so 3 × 0.1 comes out as 0.3, not 0.30000000000000004.
    let scale = |units: f64| {
        if k < 0 {
            units / 10f64.powi(-k)
        } else {
            units * 10f64.powi(k)
        }
    };
    let step = scale(mantissa);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    // `+ 0.0` turns -0 into 0.
    (first..=last)
        .map(|i| scale(i as f64 * mantissa) + 0.0)
        .collect()
}

/// Ticks for a log axis over `lo..hi` (both positive): 1-2-5 per decade when that gives a
/// readable number, whole decades (thinned) when the range is wide, every integer multiple when
/// it is narrow, and linear ticks when even that gives fewer than two.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let (d0, d1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let within = |mults: &[f64], every: usize| -> Vec<f64> {
        (d0..=d1)
            .filter(|d| ((d - d0) as usize).is_multiple_of(every))
            .flat_map(|d| mults.iter().map(move |m| m * 10f64.powi(d)))
            .filter(|v| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9))
            .collect()
    };
    let one_two_five = within(&[1.0, 2.0, 5.0], 1);
    if one_two_five.len() > 9 {
        let decades = (d1 - d0) as usize;
        return within(&[1.0], decades.div_ceil(8).max(1));
    }
    if one_two_five.len() >= 3 {
        return one_two_five;
    }
    let all = within(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], 1);
    if all.len() >= 2 {
        all
    } else {
        nice_ticks(lo, hi, 4)
    }
}

/// What a legend entry shows before its label.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Swatch {
    /// A solid line.
    Line(RGBColor),
    /// A dashed line.
    Dashed(RGBColor),
    /// A filled square.
    Fill(RGBColor),
    /// A grey square with hatching (missing data).
    Hatched,
    /// The feasible-region outline: a black line on a white halo.
    Boundary,
    /// The optimum marker.
    Star,
    /// The infeasible-cell dot.
    Dot,
}

/// One legend entry.
#[derive(Debug, Clone)]
pub(crate) struct LegendEntry {
    /// What is drawn.
    pub(crate) swatch: Swatch,
    /// The text beside it.
    pub(crate) label: String,
}

const LEGEND_ROW: u32 = 24;
const SWATCH_W: i32 = 30;

/// Column width for the legend: the naive font estimate is about 0.6 em per character, and a
/// wide margin keeps real fonts from running into the next column.
fn legend_column(entries: &[LegendEntry]) -> u32 {
    let chars = entries
        .iter()
        .map(|e| e.label.chars().count())
        .max()
        .unwrap_or(0);
    SWATCH_W as u32 + 20 + (chars as f64 * LABEL_SIZE * 0.6) as u32
}

/// Height a legend strip of `width` pixels needs for `entries`.
pub(crate) fn legend_height(entries: &[LegendEntry], width: u32) -> u32 {
    if entries.is_empty() {
        return 0;
    }
    let cols = (width.saturating_sub(20) / legend_column(entries)).max(1) as usize;
    entries.len().div_ceil(cols) as u32 * LEGEND_ROW + 12
}

/// Draws the legend in rows of equal columns, filling `area` from its top left.
pub(crate) fn draw_legend(area: &Area, entries: &[LegendEntry]) -> Drawn {
    let (w, _) = area.dim_in_pixel();
    let col = legend_column(entries) as i32;
    let cols = ((w.saturating_sub(20) as i32) / col).max(1);
    let font = (FONT, LABEL_SIZE).into_font().color(&BLACK);
    for (i, e) in entries.iter().enumerate() {
        let x = 20 + (i as i32 % cols) * col;
        let y = 6 + (i as i32 / cols) * LEGEND_ROW as i32 + LEGEND_ROW as i32 / 2;
        draw_swatch(area, e.swatch, (x, y))?;
        area.draw(&Text::new(
            e.label.clone(),
            (x + SWATCH_W + 8, y),
            font.clone().pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    Ok(())
}

fn draw_swatch(area: &Area, swatch: Swatch, (x, y): (i32, i32)) -> Drawn {
    let line = [(x, y), (x + SWATCH_W, y)];
    let square = [(x + 7, y - 8), (x + 23, y + 8)];
    match swatch {
        Swatch::Line(c) => area.draw(&PathElement::new(line, c.stroke_width(2))),
        Swatch::Dashed(c) => area.draw(&DashedPathElement::new(line, 6, 4, c.stroke_width(2))),
        Swatch::Fill(c) => {
            area.draw(&Rectangle::new(square, c.filled()))?;
            area.draw(&Rectangle::new(square, BLACK.stroke_width(1)))
        }
        Swatch::Hatched => {
            area.draw(&Rectangle::new(
                square,
                super::colour::MISSING_COLOUR.filled(),
            ))?;
            for k in [0, 8] {
                area.draw(&PathElement::new(
                    [(x + 7 + k, y + 8), (x + 15 + k, y - 8)],
                    super::colour::MISSING_HATCH.stroke_width(1),
                ))?;
            }
            area.draw(&Rectangle::new(square, BLACK.stroke_width(1)))
        }
        Swatch::Boundary => {
            area.draw(&Rectangle::new(square, viridis_mid().filled()))?;
            area.draw(&PathElement::new(line, WHITE.stroke_width(5)))?;
            area.draw(&PathElement::new(line, BLACK.stroke_width(2)))
        }
        Swatch::Star => draw_star(area, (x + SWATCH_W / 2, y)),
        Swatch::Dot => {
            area.draw(&Rectangle::new(square, viridis_mid().filled()))?;
            draw_dot(area, (x + SWATCH_W / 2, y))
        }
    }
}

fn viridis_mid() -> RGBColor {
    super::colour::viridis(0.4)
}

/// Draws the optimum marker centred on pixel `at` of `area`: a red star with a white edge,
/// visible on every colour of the map.
pub(crate) fn draw_star(area: &Area, (x, y): (i32, i32)) -> Drawn {
    let pts: Vec<(i32, i32)> = (0..10)
        .map(|i| {
            let r = if i % 2 == 0 { 11.0 } else { 4.6 };
            let a = std::f64::consts::PI * (i as f64 / 5.0 - 0.5);
            (
                x + (r * a.cos()).round() as i32,
                y + (r * a.sin()).round() as i32,
            )
        })
        .collect();
    let mut outline = pts.clone();
    outline.push(pts[0]);
    area.draw(&Polygon::new(pts, RGBColor(0xd0, 0x10, 0x10).filled()))?;
    area.draw(&PathElement::new(outline, WHITE.stroke_width(1)))
}

/// Draws the infeasible-cell marker centred on pixel `at` of `area`: a small white dot with a
/// dark edge, so it shows on both ends of the colour map.
pub(crate) fn draw_dot(area: &Area, at: (i32, i32)) -> Drawn {
    area.draw(&Circle::new(at, 2, WHITE.filled()))?;
    area.draw(&Circle::new(at, 2, BLACK.stroke_width(1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_ends_spikes_and_breaks() {
        let mut pts: Vec<(f64, f64)> = (0..1000).map(|i| (i as f64 * 1e-3, 0.0)).collect();
        pts[500].1 = 10.0;
        pts[700].1 = f64::NAN;
        let kept = thin(&pts, (100.0, 1.0));
        assert!(kept.len() < 300, "{}", kept.len());
        assert_eq!(kept.first(), pts.first());
        assert_eq!(kept.last(), pts.last());
        assert!(kept.contains(&(0.5, 10.0)));
        assert!(kept.iter().any(|p| p.1.is_nan()));
    }

    #[test]
    fn linear_ticks_are_round_and_inside() {
        assert_eq!(
            nice_ticks(0.0, 10.0, 5),
            vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]
        );
        assert_eq!(
            nice_ticks(1500.0, 8500.0, 6),
            vec![2000.0, 4000.0, 6000.0, 8000.0]
        );
        let t = nice_ticks(-0.3, 0.3, 6);
        assert!(
            t.contains(&0.0) && t.iter().all(|v| (-0.3..=0.3).contains(v)),
            "{t:?}"
        );
    }

    #[test]
    fn log_ticks_adapt_to_the_span() {
        assert_eq!(log_ticks(1e5, 1e7), vec![1e5, 2e5, 5e5, 1e6, 2e6, 5e6, 1e7]);
        assert_eq!(log_ticks(1e0, 1e12).len(), 7);
        let narrow = log_ticks(3e5, 8e5);
        assert_eq!(narrow.len(), 6, "{narrow:?}");
    }
}
