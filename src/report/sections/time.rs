//! The time-history section: each bearing plane's contact force and whirl angle.

use super::maps::speed_label;
use super::orbit::plane_name;

use crate::report::{render_time, Figure, Section, TimeFigure, TimePanel, TimeSeries};
use crate::study::{ShownDesign, Study};
use crate::Result;

pub(in crate::report) fn time_section(study: &Study, shown: &[ShownDesign]) -> Result<Section> {
    let mut figures = Vec::new();
    for (n, scenario) in study.scenarios.iter().enumerate() {
        let mut force = Vec::new();
        let mut whirl = Vec::new();
        for design in shown {
            let Some(Ok((metrics, traces))) = design
                .runs
                .iter()
                .find(|r| r.scenario == scenario.label)
                .map(|r| &r.drop)
            else {
                continue;
            };
            for (k, trace) in traces.iter().enumerate() {
                let label = plane_name(metrics, k)
                    .map_or(design.label.clone(), |p| format!("{}, {p}", design.label));
                force.push(TimeSeries {
                    label: label.clone(),
                    t_s: trace.t_s.clone(),
                    y: trace.race_force_n.clone(),
                });
                whirl.push(TimeSeries {
                    label,
                    t_s: trace.t_s.clone(),
                    y: trace.whirl_revolutions.clone(),
                });
            }
        }
        let fig = TimeFigure {
            title: format!("Contact force and whirl, {}", speed_label(&scenario.label)),
            panels: vec![
                TimePanel {
                    y_label: "sleeve-race force F_n (N)".into(),
                    series: force,
                },
                TimePanel {
                    y_label: "whirl angle (revolutions, spin sense)".into(),
                    series: whirl,
                },
            ],
        };
        figures.push(Figure {
            id: format!("time-{}", n + 1),
            caption: format!("Sleeve-race contact force of each catcher bearing and the whirl angle of the sleeve in its race against time, {}; a falling whirl angle is backward whirl.", speed_label(&scenario.label)),
            svg: render_time(&fig)?,
        });
    }
    Ok(Section {
        heading: "Contact force and whirl against time".into(),
        paragraphs: vec![],
        tables: vec![],
        figures,
        warnings: vec![],
    })
}
