//! The design-window section: the region of the sweep grid that meets every requirement, and
//! its edges.

use super::maps::maps;
use crate::problem::label;

use crate::report::{format_number, Section, Table};
use crate::study::{OptimiseReport, Study, SweepGrid, WindowEdge};
use crate::Result;

pub(in crate::report) fn window_section(
    study: &Study,
    optimum: &OptimiseReport,
    window: &[WindowEdge],
    grid: Option<&SweepGrid>,
    paper: bool,
) -> Result<Section> {
    let edge_text = |e: Option<f64>, bound: f64| {
        e.map_or(format!("≥ bound {}", format_number(bound)), format_number)
    };
    let rows = window
        .iter()
        .map(|e| {
            let margin = |edge: Option<f64>| {
                edge.map_or("to the bound".into(), |x| {
                    format!("{} %", format_number((x / e.value - 1.0) * 100.0))
                })
            };
            vec![
                label::name(&e.key),
                label::value_of(&e.key, e.value),
                edge_text(e.low, e.min),
                edge_text(e.high, e.max),
                margin(e.low),
                margin(e.high),
            ]
        })
        .collect();
    let figures = match grid {
        Some(g) => maps(
            study,
            optimum,
            g,
            |r| r.peak_contact_force_n,
            "Peak catcher-bearing contact force",
            "peak CB contact force F_n (N)",
            None,
            "force-map",
            paper,
        )?,
        None => vec![],
    };
    let mut paragraphs = vec![format!(
        "The window is where every hard constraint holds with the required margin (at \
             least {}, the feasibility of the maps' outline) at every listed scenario, the \
             design built exactly (nominal design), along each design variable through the \
             recommended design with the others held; its edges were located by bisection \
             with full simulations.",
        format_number(study.objective.required_margin)
    )];
    if let Some(g) = grid {
        let all = g.feasible_everywhere();
        let count = all.iter().flatten().filter(|x| **x).count();
        paragraphs.push(format!(
            "On the {} x {} sweep grid, {count} of {} designs meet every requirement (with the required margin) at every scenario.",
            g.xs.len(),
            g.ys.len(),
            g.xs.len() * g.ys.len()
        ));
    }
    Ok(Section {
        heading: "Design window and peak catcher-bearing force".into(),
        paragraphs,
        tables: vec![Table {
            full: None,
            caption: "Design window through the recommended design, with the margin to each edge."
                .into(),
            header: vec![
                "variable".into(),
                "recommended".into(),
                "lower edge".into(),
                "upper edge".into(),
                "margin down".into(),
                "margin up".into(),
            ],
            rows,
        }],
        figures,
        warnings: vec![],
    })
}
