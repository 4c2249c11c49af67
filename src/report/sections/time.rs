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
                // The design's short name (`paper Fig. 5(b)`); the legend gives it in full.
                y_label: format!(
                    "F_n (N), {}",
                    design.label.split(':').next().unwrap_or(&design.label)
                ),
                series: Vec::new(),
            };
            for (k, trace) in traces.iter().enumerate() {
                let label = plane_name(metrics, k)
                    .map_or(design.label.clone(), |p| format!("{}, {p}", design.label));
                let own = metrics.bearings.get(k).map_or(metrics, |b| &b.metrics);
                let (t_s, y) = through_peak(
                    &trace.t_s,
                    &trace.race_force_n,
                    own.peak_contact_force_time_s,
                    own.peak_contact_force_n,
                );
                panel.series.push(TimeSeries {
                    label: label.clone(),
                    t_s,
                    y,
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
            caption: format!("Sleeve-race contact force F_n of each catcher bearing against time, one panel per design on its own scale, each curve through its drop's located peak, and the whirl angle of the sleeve in its race (revolutions in the spin sense), {}; a falling whirl angle is backward whirl.", drop_label(&scenario.label)),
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

/// The samples `(t_s, y)` of a force with the located peak `(t_peak, peak)` among them. The
/// trace is sampled every `simulation.output_interval_s`, which can fall either side of an
/// impact's short pulse: the curve drawn through the samples alone would stop short of the
/// peak the tables report (by 5 % on the bundled drop).
fn through_peak(t_s: &[f64], y: &[f64], t_peak: f64, peak: f64) -> (Vec<f64>, Vec<f64>) {
    let (mut t_s, mut y) = (t_s.to_vec(), y.to_vec());
    let inside =
        matches!((t_s.first(), t_s.last()), (Some(&a), Some(&b)) if a <= t_peak && t_peak <= b);
    if inside && peak.is_finite() {
        let i = t_s.partition_point(|&t| t < t_peak);
        if t_s[i] == t_peak {
            y[i] = y[i].max(peak);
        } else {
            t_s.insert(i, t_peak);
            y.insert(i, peak);
        }
    }
    (t_s, y)
}

#[cfg(test)]
mod tests {
    use super::through_peak;

    #[test]
    fn the_located_peak_joins_the_samples_in_time_order() {
        let (t, y) = through_peak(&[0.0, 1.0, 2.0], &[0.0, 9.0, 1.0], 1.2, 10.0);
        assert_eq!(
            (t, y),
            (vec![0.0, 1.0, 1.2, 2.0], vec![0.0, 9.0, 10.0, 1.0])
        );
        // At a sample's own time it raises that sample; outside the trace it is left out.
        let (t, y) = through_peak(&[0.0, 1.0], &[3.0, 1.0], 0.0, 4.0);
        assert_eq!((t, y), (vec![0.0, 1.0], vec![4.0, 1.0]));
        let (t, _) = through_peak(&[0.0, 1.0], &[3.0, 1.0], 1.5, 4.0);
        assert_eq!(t, vec![0.0, 1.0]);
    }
}
