//! The scaffolding every chart shares: layout sizes, the title, a chart with our axes and
//! tick labels, and polylines that break at missing values.

use plotters::coord::cartesian::Cartesian2d;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::draw::{Area, Axis, Drawn, FONT, LABEL_SIZE, TITLE_SIZE};

/// Height of the title strip (px).
pub(in crate::report) const TITLE_H: u32 = 44;
/// Margin around a chart (px).
pub(in crate::report) const MARGIN: u32 = 12;
/// Extra right margin for the half of the last horizontal tick label that passes the edge (px).
pub(in crate::report) const RIGHT_OVERHANG: u32 = 30;
/// Width of the vertical axis's labels and description (px).
pub(in crate::report) const Y_LABELS: u32 = 82;
/// Height of the horizontal axis's labels and description (px).
pub(in crate::report) const X_LABELS: u32 = 58;

/// A chart on the SVG backend, both axes ours.
pub(in crate::report) type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<Axis, Axis>>;

/// What is drawn behind the data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(in crate::report) enum Mesh {
    /// Light grid lines at the ticks.
    Grid,
    /// No grid lines: the data fill the chart (maps).
    None,
    /// Grid lines and labels along the horizontal axis only: horizontal bars, whose vertical
    /// positions are rows rather than values.
    Bars,
}

/// Draws `title` centred at the top of a figure `width` pixels wide.
pub(in crate::report) fn draw_title(root: &Area, title: &str, width: u32) -> Drawn {
    root.draw(&Text::new(
        title.to_string(),
        (width as i32 / 2, 14),
        (FONT, TITLE_SIZE)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top)),
    ))
}

/// A chart on `area` with our tick labels and axis descriptions (an empty `x_desc` leaves
/// the horizontal axis undescribed, for stacked panels).
pub(in crate::report) fn chart<'a, 'b>(
    area: &'a Area<'b>,
    (x, y): (&Axis, &Axis),
    (x_desc, y_desc): (&str, &str),
    mesh: Mesh,
) -> Result<Chart<'a, 'b>, DrawingAreaErrorKind<std::io::Error>> {
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        // Room for half of the last tick label, centred on the right edge (`30000`).
        .margin_right(MARGIN + RIGHT_OVERHANG)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x.clone(), y.clone())?;
    let x_label = |v: &f64| x.label(*v);
    let y_label = |v: &f64| y.label(*v);
    let mut style = chart.configure_mesh();
    match mesh {
        Mesh::Grid => style
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(225, 225, 225)),
        Mesh::None => style.disable_mesh(),
        Mesh::Bars => style
            .light_line_style(TRANSPARENT)
            .bold_line_style(RGBColor(225, 225, 225))
            .disable_y_mesh()
            .y_labels(0),
    };
    style
        .y_desc(y_desc)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .label_style((FONT, LABEL_SIZE))
        .axis_desc_style((FONT, LABEL_SIZE + 1.0));
    if !x_desc.is_empty() {
        style.x_desc(x_desc);
    }
    style.draw()?;
    Ok(chart)
}

/// Draws a polyline in plot coordinates, solid or dashed, breaking it at non-finite points.
pub(in crate::report) fn draw_path(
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

/// Pixels per plot unit along each axis, for thinning paths to what the screen can show.
pub(in crate::report) fn pixels_per_unit(chart: &Chart, (dx, dy): (f64, f64)) -> (f64, f64) {
    let (px, py) = chart.plotting_area().get_pixel_range();
    (
        f64::from(px.end - px.start) / dx.max(f64::MIN_POSITIVE),
        f64::from(py.end - py.start) / dy.max(f64::MIN_POSITIVE),
    )
}
