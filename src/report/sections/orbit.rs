//! The Orbits section: each shown design's rotor and sleeve orbits at every bearing plane.

use super::maps::drop_label;

use crate::metrics::Metrics;
use crate::report::{render_orbit, Figure, OrbitFigure, OrbitSeries, Section};
use crate::study::{planes, ShownDesign, Study};
use crate::Result;

/// The name of bearing plane `k` of a drop with metrics `m` in figure titles and legends:
/// nothing for the planar model's one plane, else "bearing A" and "bearing B".
pub(super) fn plane_name(m: &Metrics, k: usize) -> Option<String> {
    match m.bearings.get(k).map(|b| b.plane.as_str()) {
        Some(crate::measure::PLANAR) | None => None,
        Some(plane) => Some(format!("bearing {}", plane.to_uppercase())),
    }
}

pub(in crate::report) fn orbit_section(study: &Study, shown: &[ShownDesign]) -> Result<Section> {
    let mut figures = Vec::new();
    let mut warnings = Vec::new();
    for (n, design) in shown.iter().enumerate() {
        for run in &design.runs {
            match &run.drop {
                Ok((metrics, _)) => warnings.extend(metrics.warnings.iter().map(|w| {
                    format!(
                        "{} at {}: outside the model's validity ({}): {}",
                        design.label,
                        drop_label(&run.scenario),
                        w.kind.as_str(),
                        w.message
                    )
                })),
                Err(e) => warnings.push(format!(
                    "{} at {}: {e}",
                    design.label,
                    drop_label(&run.scenario)
                )),
            }
        }
        for (k, limits) in planes(study).iter().enumerate() {
            let mut series = Vec::new();
            let mut plane = None;
            for run in &design.runs {
                let Ok((metrics, traces)) = &run.drop else {
                    continue;
                };
                plane = plane_name(metrics, k);
                let trace = &traces[k];
                series.push(OrbitSeries {
                    label: drop_label(&run.scenario),
                    rotor_m: trace.rotor_m.clone(),
                    sleeve_m: if design.without_buffer {
                        vec![]
                    } else {
                        trace.sleeve_m.clone()
                    },
                });
            }
            let named = plane.map_or(design.label.clone(), |p| format!("{}, {p}", design.label));
            let fig = OrbitFigure {
                title: format!("Orbits: {named}"),
                series,
                clearance_m: limits.race_clearance_m,
                air_gap_m: limits.air_gap_m,
            };
            figures.push(Figure {
                id: format!("orbit-{}{}", n + 1, ["", "-b"][k.min(1)]),
                caption: format!("Rotor and sleeve orbits over the drop, {named}, with the CB clearance circle and the AMB air-gap circle."),
                svg: render_orbit(&fig)?,
            });
        }
    }
    Ok(Section {
        heading: "Orbits".into(),
        paragraphs: vec!["X points down (gravity), Y to the side; the circles are the catcher-bearing clearance c and the AMB air gap. A two-plane rotor's orbits are drawn at each catcher-bearing plane.".into()],
        tables: vec![],
        figures,
        warnings,
    })
}
