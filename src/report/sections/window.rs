//! The design-window section: the region of the sweep grid that meets every requirement, and
//! its edges.

use super::maps::{listed_conditions, maps};
use crate::problem::label;

use crate::report::{format_number, Section, Table};
use crate::study::{OptimiseReport, Study, SweepGrid, WindowEdge, EDGE_STEPS, SCAN_POINTS};
use crate::Result;

pub(in crate::report) fn window_section(
    study: &Study,
    optimum: &OptimiseReport,
    window: &[WindowEdge],
    grid: Option<&SweepGrid>,
    paper: bool,
) -> Result<Section> {
    let rows = window
        .iter()
        .map(|e| {
            let edge_text = |edge: Option<f64>, bound: f64| match edge {
                Some(x) => label::value_of(&e.key, x),
                None => format!("holds to the bound, {}", label::value_of(&e.key, bound)),
            };
            let margin = |edge: Option<f64>| {
                edge.map_or("to the bound".into(), |x| {
                    format!("{} %", format_number((x / e.value - 1.0).abs() * 100.0))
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
             least {}, the feasibility of the maps' outline) at the listed scenarios alone \
             ({}), the design built exactly, along each design variable through the \
             recommended design with the others held: it is not checked over the tolerance \
             box or the ranges, which are the design check's. Each edge is the first failing \
             design of a scan outward from the recommended design, {SCAN_POINTS} points over \
             the variable's design range, located by bisection to 1/{} of it, with full \
             simulations; a failing band narrower than the scan's spacing could lie between \
             two of its points.",
        format_number(study.objective.required_margin),
        listed_conditions(study),
        SCAN_POINTS << EDGE_STEPS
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
