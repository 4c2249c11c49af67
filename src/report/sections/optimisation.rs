//! The Optimisation section: the optimiser's runs, its history figure and its budget.

use crate::report::{
    format_number, render_convergence, ConvergenceFigure, ConvergenceTrace, Figure, Section, Table,
};
use crate::study::{GridAlternative, OptimiseReport};
use crate::Result;

pub(in crate::report) fn optimisation_section(
    optimum: &OptimiseReport,
    grid_best: Option<&GridAlternative>,
) -> Result<Section> {
    let fig = ConvergenceFigure {
        title: format!(
            "Optimiser convergence ({}, seed {})",
            optimum.options.method, optimum.options.seed
        ),
        y_label: "best objective so far".into(),
        traces: vec![ConvergenceTrace {
            label: optimum.options.method.to_string(),
            best: optimum.history.clone(),
            stage_starts: vec![],
        }],
    };
    let mut rows = vec![
        vec![
            "method, seed".into(),
            format!("{}, {}", optimum.options.method, optimum.options.seed),
        ],
        vec!["designs evaluated".into(), optimum.evaluations.to_string()],
        vec!["drops simulated".into(), optimum.simulations.to_string()],
        vec!["best objective".into(), format_number(optimum.objective)],
    ];
    if optimum.active_cases > 0 {
        rows.insert(
            2,
            vec![
                "rounds of scenario generation".into(),
                format!(
                    "{} ({} cases in the last active set; each round's best evaluated over \
                     its whole box and ranges)",
                    optimum.rounds, optimum.active_cases
                ),
            ],
        );
    }
    if let Some(a) = grid_best {
        let b = &a.point;
        rows.push(vec![
            "best feasible sweep-grid point".into(),
            format!(
                "({}, {}): {} at the sweep's scenarios; {} over the recommendation's own drops \
                 ({}), against {} at the recommendation",
                format_number(b.x),
                format_number(b.y),
                format_number(b.objective),
                format_number(a.verified.value.objective),
                if a.verified.value.feasible {
                    "feasible"
                } else {
                    "NOT feasible"
                },
                format_number(optimum.objective)
            ),
        ]);
    }
    Ok(Section {
        heading: "Optimisation".into(),
        paragraphs: vec![],
        tables: vec![Table {
            caption: "The search that found the recommendation.".into(),
            header: vec!["".into(), "".into()],
            rows,
        }],
        figures: vec![Figure {
            id: "convergence".into(),
            caption: "Best objective after each design evaluation.".into(),
            svg: render_convergence(&fig)?,
        }],
        warnings: vec![],
    })
}
