//! `report`: the design report, reusing the results already computed.

use std::path::PathBuf;

use serde::Serialize;

use super::optimize::in_order;
use super::{Plain, ProblemRequest};
use crate::problem::label;
use crate::progress::Observer;
use crate::report::{build_report, ReportOutcome};
use crate::study;
use crate::Result;

/// Write a problem's design report, running only the results that are missing.
#[derive(Debug, Clone)]
pub struct ReportRequest {
    /// The problem and its shorthand options.
    pub problem: ProblemRequest,
    /// Directory of the results files the report reuses and writes.
    pub results: PathBuf,
    /// Directory for `index.html`, `report.md` and `figures/`.
    pub out: PathBuf,
}

/// What the report wrote and recommends: `{"html", "sweep", "log", "recommended",
/// "warnings", "sweep_simulated", "designs_simulated"}`.
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct ReportResponse {
    /// The paths, the recommendation and the warnings.
    pub outcome: ReportOutcome,
    /// The design variables' keys in the problem's order, which the summary lists them in.
    #[serde(skip)]
    pub variables: Vec<String>,
}

impl ReportRequest {
    /// Builds the report, telling `observer` of its stages and runs.
    pub fn run(&self, observer: &dyn Observer) -> Result<ReportResponse> {
        let study = self.problem.study(study::Command::Report, &self.results)?;
        let outcome = build_report(&study, &self.out, observer)?;
        Ok(ReportResponse {
            outcome,
            variables: study.design.keys(),
        })
    }
}

impl Plain for ReportResponse {
    fn plain(&self) -> String {
        let outcome = &self.outcome;
        let mut out = format!("{}\n", outcome.html.display());
        for (key, value) in in_order(&self.variables, &outcome.recommended) {
            out.push_str(&format!(
                "  recommended {}\n",
                label::assignment(key, value)
            ));
        }
        for warning in &outcome.warnings {
            out.push_str(&format!("  warning: {warning}\n"));
        }
        out
    }
}
