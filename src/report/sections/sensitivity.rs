//! The Sensitivity section: the objective's response to each design variable.

use crate::problem::label;
use crate::report::{format_number, Section, Table};
use crate::study::{Sensitivity, SENSITIVITY_STEP};

pub(in crate::report) fn sensitivity_section(s: &Sensitivity) -> Section {
    let pct = |x: f64| format!("{:+.1} %", (x / s.base.peak_n - 1.0) * 100.0);
    let ok = |f: bool| if f { "yes" } else { "NO" }.to_string();
    let rows = s
        .rows
        .iter()
        .map(|r| {
            vec![
                label::name(&r.key),
                label::value_of(&r.key, r.value),
                format_number(r.down.peak_n),
                pct(r.down.peak_n),
                ok(r.down.feasible),
                format_number(r.up.peak_n),
                pct(r.up.peak_n),
                ok(r.up.feasible),
            ]
        })
        .collect();
    Section {
        heading: "Sensitivity".into(),
        paragraphs: vec![format!(
            "Peak CB contact force of the nominal design (the recommendation built exactly, at each listed scenario with the ranged keys at the problem file's values; a subset of the design check's drops, whose worst is the Recommendation's): {} N at the worst of them. Each design variable moved by ±{} % with the others held.",
            format_number(s.base.peak_n),
            SENSITIVITY_STEP * 100.0
        )],
        tables: vec![Table {
            full: None,
            caption: "Change in the nominal design's peak force for ±20 % in each design variable, and whether it is still feasible at the listed scenarios.".into(),
            header: vec!["variable".into(), "value".into(), "-20 %: peak (N)".into(), "change".into(), "feasible".into(), "+20 %: peak (N)".into(), "change".into(), "feasible".into()],
            rows,
        }],
        figures: vec![],
        warnings: vec![],
    }
}
