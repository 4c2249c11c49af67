//! The Optimisation section: the optimiser's runs, its history figure and its budget.

use crate::report::{
    format_number, render_convergence, ConvergenceFigure, ConvergenceTrace, Figure, Section, Table,
};
use crate::study::{OptimiseReport, SweepGrid};
use crate::Result;

pub(in crate::report) fn optimisation_section(
    optimum: &OptimiseReport,
    grid: Option<&SweepGrid>,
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
    let grid_best = grid.and_then(|g| g.best(false));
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
    if let Some(b) = grid_best {
        rows.push(vec![
            "best feasible sweep-grid point".into(),
            format!(
                "{} at ({}, {})",
                format_number(b.objective),
                format_number(b.x),
                format_number(b.y)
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
