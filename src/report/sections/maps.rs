//! The maps over the sweep grid that several sections show, and the helpers they share: axes with
//! their units, the optimum's marker and tolerance box, speed labels.

use std::collections::BTreeMap;

use crate::problem::keys::{DROP_PHASE, ROTOR_SPEED};
use crate::problem::{label, Scenario};
use crate::report::{
    format_number, render_map, ColourScale, Figure, MapAxis, MapFigure, MapMarker, MapWindow,
};
use crate::study::{OptimiseReport, Study, SweepGrid, SweepRow, DAMPING_KEY, STIFFNESS_KEY};
use crate::sweep::Axis;
use crate::Result;

/// Whether the grid's axes are the buffer's stiffness and damping, as in the paper's maps.
pub(super) fn is_buffer_grid(grid: &SweepGrid) -> bool {
    grid.x.key == STIFFNESS_KEY && grid.y.key == DAMPING_KEY
}

fn optimum_marker(optimum: &OptimiseReport, grid: &SweepGrid) -> Option<MapMarker> {
    Some(MapMarker {
        x: *optimum.best.get(&grid.x.key)?,
        y: *optimum.best.get(&grid.y.key)?,
        label: "recommended design".into(),
    })
}

/// The tolerance box of the optimum on a map whose two axes both carry a tolerance.
fn tolerance_box(study: &Study, optimum: &OptimiseReport, grid: &SweepGrid) -> Option<MapWindow> {
    let tolerance = |key: &str| {
        study
            .design
            .variable
            .iter()
            .find(|v| v.key == key)
            .and_then(|v| v.tolerance)
    };
    let (tx, ty) = (tolerance(&grid.x.key)?, tolerance(&grid.y.key)?);
    let m = optimum_marker(optimum, grid)?;
    Some(MapWindow {
        x: [m.x * (1.0 - tx), m.x * (1.0 + tx)],
        y: [m.y * (1.0 - ty), m.y * (1.0 + ty)],
        label: format!(
            "tolerance box of the recommended design (±{} %, ±{} %)",
            format_number(tx * 100.0),
            format_number(ty * 100.0)
        ),
    })
    .filter(|w| w.y[0] < w.y[1])
}

/// A map axis for a swept key: its name, symbol and unit from the problem's key table, the
/// scale from the sweep.
fn map_axis(axis: &Axis, values: &[f64]) -> MapAxis {
    MapAxis {
        label: label::name(&axis.key),
        symbol: label::symbol(&axis.key),
        unit: label::unit_of(&axis.key),
        scale: axis.scale,
        values: values.to_vec(),
    }
}

/// A scenario's name for legends and headings: `20000 rpm`, `10000 rpm, 0°`.
pub(super) fn drop_label(label: &str) -> String {
    label::scenario(label, &BTreeMap::new())
}

/// The speed and drop phase `scenario` drops at, with its other settings, as an engineer names
/// them ("nominal: 20000 rpm, 0°"): the scenario's own values over the problem file's.
pub(super) fn conditions(study: &Study, scenario: &Scenario) -> String {
    let value = |key: &str, file: f64| {
        let v = scenario
            .overrides
            .iter()
            .find(|(k, _)| k == key)
            .map_or(file, |(_, v)| *v);
        label::value_of(key, v)
    };
    let mut parts = vec![
        value(ROTOR_SPEED, study.base.rotor.speed_rpm),
        value(DROP_PHASE, study.base.amb.drop_phase_deg),
    ];
    parts.extend(
        scenario
            .overrides
            .iter()
            .filter(|(k, _)| k != ROTOR_SPEED && k != DROP_PHASE)
            .map(|(k, v)| label::assignment(k, *v)),
    );
    format!("{}: {}", drop_label(&scenario.label), parts.join(", "))
}

/// [`conditions`] of every listed scenario of `study`, joined.
pub(super) fn listed_conditions(study: &Study) -> String {
    study
        .scenarios
        .iter()
        .map(|s| conditions(study, s))
        .collect::<Vec<_>>()
        .join("; ")
}

#[allow(clippy::too_many_arguments)]
pub(super) fn maps(
    study: &Study,
    optimum: &OptimiseReport,
    grid: &SweepGrid,
    quantity: fn(&SweepRow) -> Option<f64>,
    title: &str,
    colour_label: &str,
    zero_label: Option<&str>,
    id: &str,
    paper_window: bool,
) -> Result<Vec<Figure>> {
    study
        .scenarios
        .iter()
        .enumerate()
        .map(|(n, s)| {
            let fig = MapFigure {
                title: title.into(),
                speed_label: drop_label(&s.label),
                x: map_axis(&grid.x, &grid.xs),
                y: map_axis(&grid.y, &grid.ys),
                values: grid.values(&s.label, quantity),
                scale: ColourScale::Log,
                colour_label: colour_label.into(),
                zero_label: zero_label.map(String::from),
                feasible: Some(grid.feasible(&s.label)),
                optimum: optimum_marker(optimum, grid),
                reference: (paper_window && is_buffer_grid(grid)).then(MapWindow::paper),
                tolerance_box: tolerance_box(study, optimum, grid),
            };
            Ok(Figure {
                id: format!("{id}-{}", n + 1),
                caption: format!(
                    "{title} over the sweep grid at {}, each design built exactly; the outline \
                     encloses the designs that meet every requirement in this drop, the star is \
                     the recommended design. {}",
                    conditions(study, s),
                    validity_text(grid, &s.label)
                ),
                svg: render_map(&fig)?,
            })
        })
        .collect()
}

/// How many of a map's drops lie outside the model's validity, by warning kind.
fn validity_text(grid: &SweepGrid, scenario: &str) -> String {
    let counts = grid.warning_counts(scenario);
    if counts.is_empty() {
        return "No drop of this map carries a validity warning.".into();
    }
    let drops = grid.xs.len() * grid.ys.len();
    let kinds: Vec<String> = counts
        .iter()
        .map(|(kind, n)| format!("{} in {n}", kind.as_str()))
        .collect();
    format!(
        "Validity warnings among its {drops} drops (kind in how many): {}.",
        kinds.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Scale;

    fn axis(key: &str, scale: Scale) -> Axis {
        Axis {
            key: key.into(),
            min: 1.0,
            max: 3.0,
            points: 3,
            scale,
        }
    }

    #[test]
    fn map_axes_take_label_unit_and_scale_from_the_swept_key() {
        let speed = map_axis(&axis("rotor.speed_rpm", Scale::Linear), &[1.0, 2.0, 3.0]);
        assert_eq!(
            (speed.label.as_str(), speed.unit.as_str(), speed.scale),
            ("spin speed", "rpm", Scale::Linear)
        );
        let damping = map_axis(&axis(DAMPING_KEY, Scale::Log), &[1.0, 2.0, 3.0]);
        assert_eq!(
            (
                damping.label.as_str(),
                damping.symbol.as_str(),
                damping.unit.as_str(),
                damping.scale
            ),
            ("buffer damping C_f", "C_f", "N s/m", Scale::Log)
        );
        let phase = map_axis(&axis("amb.drop_phase_deg", Scale::Linear), &[1.0]);
        assert_eq!(
            (phase.label.as_str(), phase.unit.as_str()),
            ("drop phase", "°")
        );
    }
}
