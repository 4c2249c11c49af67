//! The Optimisation section: the optimiser's runs, its history figure and its budget.

use crate::problem::label;
use crate::report::{
    format_number, render_convergence, ConvergenceFigure, ConvergenceTrace, Figure, Section, Table,
};
use crate::study::{DesignSpace, GridAlternative, OptimiseReport, SCREEN_FRACTION};
use crate::Result;

pub(in crate::report) fn optimisation_section(
    optimum: &OptimiseReport,
    grid_best: Option<&GridAlternative>,
    design: &DesignSpace,
    infeasible_penalty: f64,
) -> Result<Section> {
    // A hard constraint that fails adds at least the infeasible penalty, so a best so far
    // that high means no design of the round so far was feasible: it is left blank rather
    // than drawn as a jump to the penalty.
    let feasible_best: Vec<f64> = optimum
        .history
        .iter()
        .map(|v| {
            if *v < infeasible_penalty {
                *v
            } else {
                f64::NAN
            }
        })
        .collect();
    let penalised = feasible_best.iter().filter(|v| v.is_nan()).count();
    let fig = ConvergenceFigure {
        title: format!(
            "Optimiser convergence ({}, seed {})",
            optimum.options.method, optimum.options.seed
        ),
        y_label: "best feasible objective so far".into(),
        traces: vec![ConvergenceTrace {
            label: optimum.options.method.to_string(),
            best: feasible_best,
            stage_starts: optimum.round_starts.clone(),
        }],
        stage_label: "new round of scenario generation".into(),
    };
    let caption = format!(
        "Best feasible objective after each design evaluation. Each round of scenario \
         generation searches a larger active set of drops, so its best starts afresh and may \
         be higher than the last round's. {}",
        if penalised == 0 {
            "Every evaluation had a feasible design behind it.".to_string()
        } else {
            format!(
                "At {penalised} evaluations no design of the round so far was feasible: a \
                 design that breaks a hard constraint scores its objective plus at least {} \
                 (objective.infeasible_penalty), and those stretches have no line; a round \
                 with no feasible design at all says \"none feasible\".",
                format_number(infeasible_penalty)
            )
        }
    );
    let mut rows = vec![
        vec![
            "method, seed".into(),
            format!("{}, {}", optimum.options.method, optimum.options.seed),
        ],
        vec!["designs evaluated".into(), optimum.evaluations.to_string()],
        vec![
            "drops simulated".into(),
            if optimum.screen_simulations > 0 {
                format!(
                    "{}, {} of them the screens'",
                    optimum.simulations, optimum.screen_simulations
                )
            } else {
                optimum.simulations.to_string()
            },
        ],
        vec!["best objective".into(), format_number(optimum.objective)],
    ];
    if optimum.active_cases > 0 {
        let mut generation = vec![
            vec![
                "rounds of scenario generation".into(),
                match optimum.verified_rounds {
                    1 => format!("{}, the last verified in full", optimum.rounds),
                    n => format!("{}, {n} of them verified in full", optimum.rounds),
                },
            ],
            vec![
                "cases in the last active set".into(),
                optimum.active_cases.to_string(),
            ],
        ];
        if optimum.screen_simulations > 0 {
            generation.push(vec![
                "screen of each round's best".into(),
                format!(
                    "over its whole box and ranges with drops cut to {} % of their duration, \
                     the worst samples refined with whole drops",
                    SCREEN_FRACTION * 100.0
                ),
            ]);
        }
        rows.splice(2..2, generation);
    }
    if let Some(c) = &optimum.challenger {
        let values = |d| {
            let values = design.values_of(d);
            label::assignments(values.iter().map(|(k, v)| (k, v)))
        };
        let verdict = if !c.feasible {
            "breaks a requirement over the box and ranges: not taken".to_string()
        } else {
            format!(
                "holds over the box and ranges with objective {} against {} at the scenario \
                 generation's best ({}): {}",
                format_number(c.objective),
                format_number(c.searched_objective),
                values(&c.searched),
                if c.taken {
                    "taken as the recommendation"
                } else {
                    "not taken"
                }
            )
        };
        rows.push(vec![
            "nominal optimum as challenger".into(),
            format!(
                "{} ({} designs of the nominal study) {verdict}",
                values(&c.design),
                c.evaluations
            ),
        ]);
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
            full: None,
            caption: "The search that found the recommendation.".into(),
            header: vec!["".into(), "".into()],
            rows,
        }],
        figures: vec![Figure {
            id: "convergence".into(),
            caption,
            svg: render_convergence(&fig)?,
        }],
        warnings: vec![],
    })
}
