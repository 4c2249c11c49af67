//! The time-history section: each bearing plane's contact force and whirl angle.

use super::maps::drop_label;
use super::orbit::plane_name;

use crate::report::{render_time, Figure, Section, TimeFigure, TimePanel, TimeSeries};
use crate::study::{ShownDesign, Study};
use crate::Result;

pub(in crate::report) fn time_section(study: &Study, shown: &[ShownDesign]) -> Result<Section> {
    let mut figures = Vec::new();
    for (n, scenario) in study.scenarios.iter().enumerate() {
        // One force panel per design, each on its own scale: a buffered design's few hundred
        // newtons would lie flat beside the 100 kN of a drop without a buffer.
        let mut force: Vec<TimePanel> = Vec::new();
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
            let mut panel = TimePanel {
                // The design's short name (`Fig. 5(b)`); the legend gives it in full.
                y_label: format!(
                    "F_n (N), {}",
                    design.label.split(':').next().unwrap_or(&design.label)
                ),
                series: Vec::new(),
            };
            for (k, trace) in traces.iter().enumerate() {
                let label = plane_name(metrics, k)
                    .map_or(design.label.clone(), |p| format!("{}, {p}", design.label));
                panel.series.push(TimeSeries {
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
            force.push(panel);
        }
        let fig = TimeFigure {
            title: format!("Contact force and whirl, {}", drop_label(&scenario.label)),
            panels: force
                .into_iter()
                .chain([TimePanel {
                    y_label: "whirl angle (rev)".into(),
                    series: whirl,
                }])
                .collect(),
        };
        figures.push(Figure {
            id: format!("time-{}", n + 1),
            caption: format!("Sleeve-race contact force F_n of each catcher bearing against time, one panel per design on its own scale, and the whirl angle of the sleeve in its race (revolutions in the spin sense), {}; a falling whirl angle is backward whirl.", drop_label(&scenario.label)),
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
