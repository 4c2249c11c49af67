//! Rotor orbits in the clearance, seen along the shaft (the paper's Figs. 5 and 6).

use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::chart::{
    chart, draw_path, draw_title, Mesh, MARGIN, RIGHT_OVERHANG, TITLE_H, X_LABELS, Y_LABELS,
};
use super::colour::series_colour;
use super::draw::{
    broken, draw_legend, legend_height, svg, thin, Axis, AxisMap, LegendEntry, Swatch,
};

/// Side of the square plotting area (px).
const ORBIT_PLOT: u32 = 600;
/// Colour of the clearance circles.
const GREY: RGBColor = RGBColor(90, 90, 90);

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

/// Renders rotor and sleeve orbits with the clearance circles, axes in µm at equal scale.
pub fn render_orbit(fig: &OrbitFigure) -> crate::Result<String> {
    for (key, r) in [
        ("clearance_m", fig.clearance_m),
        ("air_gap_m", fig.air_gap_m),
    ] {
        if !(r.is_finite() && r > 0.0) {
            return Err(broken(&fig.title, key, r, "a positive radius in metres"));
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
            label: format!("{name} (r = {} µm)", crate::report::format_number(r * 1e6)),
        });
    }
    // A square plotting area with equal ranges gives equal µm per pixel on both axes.
    let width = ORBIT_PLOT + Y_LABELS + 2 * MARGIN + RIGHT_OVERHANG;
    let chart_h = ORBIT_PLOT + X_LABELS + 2 * MARGIN;
    let legend_h = legend_height(&legend, width);

    svg(&fig.title, (width, TITLE_H + chart_h + legend_h), |root| {
        draw_title(root, &fig.title, width)?;
        let (_, rest) = root.split_vertically(TITLE_H);
        let (chart_area, legend_area) = rest.split_vertically(chart_h);
        let mut chart = chart(
            &chart_area,
            (&x, &y),
            ("Y, horizontal (µm)", "X, downward (µm)"),
            Mesh::Grid,
        )?;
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
