//! A flexible rotor's Campbell diagram (natural frequencies against spin speed, with the
//! running-speed line and the critical speeds it crosses) and its mode shapes along the shaft.

use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::chart::{chart, draw_path, draw_title, Mesh, TITLE_H};
use super::colour::series_colour;
use super::draw::{
    broken, draw_legend, draw_star, legend_height, padded_range, svg, Axis, AxisMap, LegendEntry,
    Swatch, FONT, LABEL_SIZE,
};
use super::time::{LINE_WIDTH, PANEL_H};
use crate::study::{Campbell, StationKind};

/// Height of the Campbell diagram's and the mode shapes' plots (px).
const PLOT_H: u32 = PANEL_H + 160;

const FORWARD: RGBColor = RGBColor(0xc0, 0x30, 0x20);
const BACKWARD: RGBColor = RGBColor(0x20, 0x50, 0xb0);
const OTHER: RGBColor = RGBColor(0x70, 0x70, 0x70);
const DROP_BAND: RGBColor = RGBColor(0xe4, 0xee, 0xd8);

/// Renders the Campbell diagram of `c`: forward modes solid, backward dashed, the
/// once-per-revolution line, the running speed, the drop-speed band and each critical speed
/// as a numbered star.
pub fn render_campbell(c: &Campbell) -> crate::Result<String> {
    let title = "Campbell diagram: the rotor on its AMBs";
    let top_rpm = c.speeds_rpm.last().copied().unwrap_or(0.0);
    if !(top_rpm > 0.0 && c.top_frequency_hz > 0.0) {
        return Err(broken(title, "speeds_rpm", top_rpm, "speeds above 0"));
    }
    // The axis starts a little below standstill, so that the markers of the modes at rest are
    // drawn whole rather than cut by the plot's edge.
    let x = Axis::new(AxisMap::Linear, -0.02 * top_rpm, top_rpm);
    let y = Axis::new(AxisMap::Linear, 0.0, c.top_frequency_hz);
    let mut legend = vec![
        LegendEntry {
            swatch: Swatch::Line(FORWARD),
            label: "forward whirl".into(),
        },
        LegendEntry {
            swatch: Swatch::Dashed(BACKWARD),
            label: "backward whirl".into(),
        },
    ];
    if !c.other.is_empty() {
        legend.push(LegendEntry {
            swatch: Swatch::Fill(OTHER),
            label: "planar or mixed whirl".into(),
        });
    }
    legend.extend([
        LegendEntry {
            swatch: Swatch::Line(BLACK),
            label: "1x: spin frequency".into(),
        },
        LegendEntry {
            swatch: Swatch::Dashed(BLACK),
            label: "running speed".into(),
        },
        LegendEntry {
            swatch: Swatch::Fill(DROP_BAND),
            label: "drop speeds".into(),
        },
        LegendEntry {
            swatch: Swatch::Star,
            label: "critical speed (numbered as in the table)".into(),
        },
    ]);
    let legend_h = legend_height(&legend, LINE_WIDTH);
    svg(title, (LINE_WIDTH, TITLE_H + PLOT_H + legend_h), |root| {
        draw_title(root, title, LINE_WIDTH)?;
        let (_, rest) = root.split_vertically(TITLE_H);
        let (plot, legend_area) = rest.split_vertically(PLOT_H);
        let mut chart = chart(
            &plot,
            (&x, &y),
            ("spin speed (rpm)", "natural frequency (Hz)"),
            Mesh::Grid,
        )?;
        let (lo, hi) = c.drop_rpm;
        // A single drop speed is a band a pixel or two wide, still visible.
        let half = (0.004 * top_rpm).max(0.5 * (hi - lo));
        let middle = 0.5 * (lo + hi);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(middle - half, 0.0), (middle + half, c.top_frequency_hz)],
            DROP_BAND.filled(),
        )))?;
        draw_path(
            &mut chart,
            vec![(c.running_rpm, 0.0), (c.running_rpm, c.top_frequency_hz)],
            BLACK,
            true,
            1,
        )?;
        let clip = |curve: &[f64]| -> Vec<(f64, f64)> {
            c.speeds_rpm
                .iter()
                .zip(curve)
                .map(|(&s, &f)| (s, if f <= c.top_frequency_hz { f } else { f64::NAN }))
                .collect()
        };
        for curve in &c.forward_hz {
            draw_path(&mut chart, clip(curve), FORWARD, false, 2)?;
        }
        for curve in &c.backward_hz {
            draw_path(&mut chart, clip(curve), BACKWARD, true, 2)?;
        }
        chart.draw_series(
            c.other
                .iter()
                .map(|&(s, f)| Circle::new((s, f), 3, OTHER.filled())),
        )?;
        let one_x_end = top_rpm.min(60.0 * c.top_frequency_hz);
        draw_path(
            &mut chart,
            vec![(0.0, 0.0), (one_x_end, one_x_end / 60.0)],
            BLACK,
            false,
            1,
        )?;
        let font = (FONT, LABEL_SIZE).into_font().color(&BLACK);
        let stars: Vec<(i32, i32)> = c
            .critical
            .iter()
            .map(|k| chart.backend_coord(&(k.speed_rpm, k.speed_rpm / 60.0)))
            .collect();
        for &star in &stars {
            draw_star(root, star)?;
        }
        // The number sits left of and above its star, inside the plot whatever the speed;
        // stars too close for a number each share one, "1, 2", at the first of them.
        for (first, numbers) in label_groups(&stars) {
            let (px, py) = stars[first];
            root.draw(&Text::new(
                numbers,
                (px - 10, py - 10),
                font.clone().pos(Pos::new(HPos::Right, VPos::Bottom)),
            ))?;
        }
        draw_legend(&legend_area, &legend)
    })
}

/// Stars of critical speeds closer than this (pixels) share one label.
const STAR_LABEL_PX: i32 = 24;

/// The labels of the critical speeds' `stars` (pixel positions, in the table's order): each
/// run of stars within [`STAR_LABEL_PX`] of the one before shares a label, placed at the
/// run's first star, `(that star's index, "1, 2")`.
fn label_groups(stars: &[(i32, i32)]) -> Vec<(usize, String)> {
    let mut groups: Vec<(usize, Vec<usize>)> = Vec::new();
    for (i, &(x, y)) in stars.iter().enumerate() {
        let near = i > 0 && {
            let (px, py) = stars[i - 1];
            (x - px).abs().max((y - py).abs()) < STAR_LABEL_PX
        };
        match groups.last_mut() {
            Some((_, members)) if near => members.push(i),
            _ => groups.push((i, vec![i])),
        }
    }
    groups
        .into_iter()
        .map(|(first, members)| {
            let numbers: Vec<String> = members.iter().map(|m| (m + 1).to_string()).collect();
            (first, numbers.join(", "))
        })
        .collect()
}

/// Stations closer than this share of the shaft's length are drawn as one position.
const SAME_STATION: f64 = 0.005;

/// Pixels between the lines of stations at one position.
const STATION_GAP_PX: f64 = 4.0;

/// Renders the mode shapes of `c`: each mode's lateral deflection along the shaft, with the
/// catcher bearings, AMBs and discs as vertical lines.
pub fn render_mode_shapes(c: &Campbell) -> crate::Result<String> {
    let title = "Mode shapes at the running speed: the rotor on its AMBs";
    if c.shapes.is_empty() || c.positions_m.len() < 2 {
        return Err(broken(
            title,
            "shapes",
            c.shapes.len(),
            "at least one mode on two nodes",
        ));
    }
    for shape in &c.shapes {
        if shape.deflection.len() != c.positions_m.len() {
            let value = format!(
                "{} values on {} nodes",
                shape.deflection.len(),
                c.positions_m.len()
            );
            return Err(broken(
                title,
                &format!("mode {}", shape.number),
                value,
                "one value per node",
            ));
        }
    }
    let (z0, z1) =
        padded_range(c.positions_m.iter().copied(), 0.02).expect("two node positions checked");
    let x = Axis::new(AxisMap::Linear, z0, z1);
    let y = Axis::new(AxisMap::Linear, -1.1, 1.1);
    let station = |kind: StationKind| match kind {
        StationKind::CatcherBearing => (RGBColor(0x20, 0x20, 0x20), "catcher bearing", 2),
        StationKind::Amb => (RGBColor(0x9a, 0x5a, 0x00), "AMB", 1),
        StationKind::Disc => (RGBColor(0x2a, 0x8a, 0x4a), "disc", 1),
        StationKind::Seal => (RGBColor(0x6a, 0x4a, 0xa0), "seal", 1),
    };
    let mut legend: Vec<LegendEntry> = c
        .shapes
        .iter()
        .enumerate()
        .map(|(i, s)| LegendEntry {
            swatch: Swatch::Line(series_colour(i)),
            label: format!(
                "mode {}: {} Hz, {}",
                s.number,
                super::draw::format_number(s.frequency_hz),
                s.whirl
            ),
        })
        .collect();
    for kind in [
        StationKind::CatcherBearing,
        StationKind::Amb,
        StationKind::Disc,
        StationKind::Seal,
    ] {
        if c.stations.iter().any(|s| s.kind == kind) {
            let (colour, label, _) = station(kind);
            legend.push(LegendEntry {
                swatch: Swatch::Dashed(colour),
                label: label.into(),
            });
        }
    }
    let legend_h = legend_height(&legend, LINE_WIDTH);
    svg(title, (LINE_WIDTH, TITLE_H + PLOT_H + legend_h), |root| {
        draw_title(root, title, LINE_WIDTH)?;
        let (_, rest) = root.split_vertically(TITLE_H);
        let (plot, legend_area) = rest.split_vertically(PLOT_H);
        let mut chart = chart(
            &plot,
            (&x, &y),
            ("position along the shaft (m)", "lateral deflection (-)"),
            Mesh::Grid,
        )?;
        // Stations at one position (a catcher bearing inside its AMB, as ROSS's rotors place
        // them) are drawn side by side, so that no line hides another.
        let mut groups: Vec<(f64, Vec<StationKind>)> = Vec::new();
        for s in &c.stations {
            let near = groups
                .iter_mut()
                .find(|(z, _)| (z - s.position_m).abs() <= SAME_STATION * (z1 - z0));
            match near {
                Some((_, kinds)) if kinds.contains(&s.kind) => {}
                Some((_, kinds)) => kinds.push(s.kind),
                None => groups.push((s.position_m, vec![s.kind])),
            }
        }
        let (left, _) = chart.backend_coord(&(z0, 0.0));
        let (right, _) = chart.backend_coord(&(z1, 0.0));
        let per_pixel = (z1 - z0) / f64::from((right - left).max(1));
        for (z, kinds) in &groups {
            let middle = (kinds.len() as f64 - 1.0) / 2.0;
            for (i, kind) in kinds.iter().enumerate() {
                let at = z + (i as f64 - middle) * STATION_GAP_PX * per_pixel;
                let (colour, _, width) = station(*kind);
                draw_path(&mut chart, vec![(at, -1.1), (at, 1.1)], colour, true, width)?;
            }
        }
        draw_path(&mut chart, vec![(z0, 0.0), (z1, 0.0)], OTHER, false, 1)?;
        for (i, s) in c.shapes.iter().enumerate() {
            let points = c
                .positions_m
                .iter()
                .copied()
                .zip(s.deflection.iter().copied());
            draw_path(&mut chart, points.collect(), series_colour(i), false, 2)?;
            chart.draw_series(
                c.positions_m
                    .iter()
                    .zip(&s.deflection)
                    .map(|(&z, &d)| Circle::new((z, d), 3, series_colour(i).filled())),
            )?;
        }
        draw_legend(&legend_area, &legend)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{ModeShape, Station};

    /// The x pixel columns of the vertical lines drawn in `colour` (`#RRGGBB`) in `svg` (the
    /// legend's swatches are horizontal).
    fn columns(svg: &str, colour: &str) -> Vec<i32> {
        let mut xs: Vec<i32> = svg
            .lines()
            .filter(|l| l.contains(&format!("stroke=\"{colour}\"")))
            .filter_map(|l| l.split("points=\"").nth(1)?.split('"').next())
            .filter_map(|p| {
                let xy: Vec<i32> = p.split([',', ' ']).filter_map(|v| v.parse().ok()).collect();
                match xy[..] {
                    [x0, y0, x1, y1] if x0 == x1 && y0 != y1 => Some(x0),
                    _ => None,
                }
            })
            .collect();
        xs.sort_unstable();
        xs.dedup();
        xs
    }

    #[test]
    fn stars_too_close_for_a_number_each_share_one_label() {
        let groups = label_groups(&[(100, 300), (110, 296), (300, 200), (330, 190), (600, 50)]);
        assert_eq!(
            groups,
            vec![
                (0, "1, 2".to_string()),
                (2, "3".to_string()),
                (3, "4".to_string()),
                (4, "5".to_string())
            ]
        );
        assert!(label_groups(&[]).is_empty());
    }

    /// A catcher bearing inside its AMB at each shaft end, as ROSS's rotors place them: both
    /// lines are drawn, side by side, neither under the other.
    #[test]
    fn stations_at_one_position_are_drawn_side_by_side() {
        let at = |position_m, kind| Station { position_m, kind };
        let campbell = Campbell {
            speeds_rpm: vec![0.0, 1000.0],
            forward_hz: Vec::new(),
            backward_hz: Vec::new(),
            other: Vec::new(),
            top_frequency_hz: 100.0,
            critical: Vec::new(),
            unequal_supports: false,
            running_rpm: 1000.0,
            drop_rpm: (500.0, 1000.0),
            positions_m: vec![0.0, 0.5, 1.0],
            stations: vec![
                at(0.0, StationKind::CatcherBearing),
                at(0.0, StationKind::Amb),
                at(0.5, StationKind::Disc),
                at(1.0, StationKind::Amb),
                at(1.0, StationKind::CatcherBearing),
            ],
            shapes: vec![ModeShape {
                number: 1,
                frequency_hz: 20.0,
                whirl: "forward",
                deflection: vec![0.5, 1.0, 0.5],
            }],
        };
        let svg = render_mode_shapes(&campbell).unwrap();
        let bearings = columns(&svg, "#202020");
        let ambs = columns(&svg, "#9A5A00");
        let discs = columns(&svg, "#2A8A4A");
        assert_eq!(
            (bearings.len(), ambs.len(), discs.len()),
            (2, 2, 1),
            "{svg}"
        );
        for (b, a) in bearings.iter().zip(&ambs) {
            assert!((b - a).abs() >= 3, "bearing at x {b}, AMB at x {a}");
            assert!((b - a).abs() <= 5, "bearing at x {b}, AMB at x {a}");
        }
        // The disc alone sits on its position, midway between the ends.
        let middle = f64::from(bearings[0] + ambs[0] + bearings[1] + ambs[1]) / 4.0;
        assert!(
            (f64::from(discs[0]) - middle).abs() <= 1.0,
            "{discs:?} vs {middle}"
        );
    }
}
