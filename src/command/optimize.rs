//! `optimize`: the search of the design space for the best buffer over the scenarios.

use std::path::PathBuf;

use serde::Serialize;

use super::{Plain, ProblemRequest};
use crate::objective::constraint_in_words;
use crate::problem::label;
use crate::progress::Observer;
use crate::study::{self, OptimiseOverrides, OptimiseReport};
use crate::Result;

/// Search a problem's `[design]` space, resuming its evaluation log.
#[derive(Debug, Clone)]
pub struct OptimizeRequest {
    /// The problem and its shorthand options.
    pub problem: ProblemRequest,
    /// Directory of the results files not named explicitly.
    pub results: PathBuf,
    /// The method, seed and budget instead of the problem's `[optimise]` ones.
    pub overrides: OptimiseOverrides,
    /// The evaluation log (JSON Lines); default under `results`.
    pub log: Option<PathBuf>,
}

/// The best design and how it was found; serialised as `optimize --json` prints it.
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct OptimizeResponse {
    /// The optimisation's result.
    pub report: OptimiseReport,
    /// The design variables' keys in the problem's order, which the summary lists them in.
    #[serde(skip)]
    pub variables: Vec<String>,
}

impl OptimizeRequest {
    /// Runs (or resumes) the search, telling `observer` of its evaluations.
    pub fn run(&self, observer: &dyn Observer) -> Result<OptimizeResponse> {
        let study = self
            .problem
            .study(study::Command::Optimize, &self.results)?;
        let report = study::optimize_with(&study, &self.overrides, self.log.as_deref(), observer)?;
        Ok(OptimizeResponse {
            report,
            variables: study.design.keys(),
        })
    }
}

impl Plain for OptimizeResponse {
    fn plain(&self) -> String {
        let report = &self.report;
        let options = &report.options;
        let mut out = format!("best design ({}, seed {}):\n", options.method, options.seed);
        for (key, value) in in_order(&self.variables, &report.best) {
            out.push_str(&format!("  {}\n", label::assignment(key, value)));
        }
        out.push_str(&format!(
            "objective {} ({}), {} designs, {} drops; log {}\n",
            label::format_number(report.objective),
            if report.feasible {
                "feasible"
            } else {
                "INFEASIBLE"
            },
            report.evaluations,
            report.simulations,
            report.log.display()
        ));
        if report.active_cases > 0 {
            out.push_str(&format!(
                "scenario generation: {} rounds, {} cases in the last active set, each round's \
                 best verified over its box and ranges; {} drops simulated by this run\n",
                report.rounds, report.active_cases, report.drops_simulated
            ));
        }
        let width = report
            .constraints
            .keys()
            .map(|c| constraint_in_words(c).len())
            .max()
            .unwrap_or(0);
        for (name, margin) in &report.constraints {
            out.push_str(&format!(
                "  margin {:<width$}  {}\n",
                constraint_in_words(name),
                label::format_number(*margin)
            ));
        }
        out
    }
}

/// The values of `design` in the order of `variables` (K_f before C_f), each variable once.
pub(super) fn in_order<'a>(
    variables: &'a [String],
    design: &'a std::collections::BTreeMap<String, f64>,
) -> impl Iterator<Item = (&'a str, f64)> {
    variables
        .iter()
        .filter_map(|key| design.get(key).map(|v| (key.as_str(), *v)))
}
