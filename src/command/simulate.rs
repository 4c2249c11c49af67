//! `simulate`: one drop and its metrics.

use std::path::PathBuf;

use serde::Serialize;

use super::{Plain, ProblemRequest};
use crate::metrics::{summary_table, Metrics};
use crate::problem::Problem;
use crate::study;
use crate::Result;

/// Simulate one drop of a problem.
#[derive(Debug, Clone)]
pub struct SimulateRequest {
    /// The problem and its shorthand options.
    pub problem: ProblemRequest,
    /// Where to write the sampled time history (CSV), if anywhere.
    pub trace: Option<PathBuf>,
}

/// The drop's metrics; serialised as `simulate --json` prints them.
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct SimulateResponse {
    /// The metrics (SI units).
    pub metrics: Metrics,
    /// The problem simulated, which the table reads its settings from.
    #[serde(skip)]
    pub problem: Problem,
}

impl SimulateRequest {
    /// Simulates the drop, writing its trace when one was asked for.
    pub fn run(&self) -> Result<SimulateResponse> {
        let drop = study::single_drop(&self.problem.resolved_doc()?, self.trace.as_deref())?;
        Ok(SimulateResponse {
            metrics: drop.metrics,
            problem: drop.problem,
        })
    }
}

impl Plain for SimulateResponse {
    fn plain(&self) -> String {
        summary_table(&self.problem, &self.metrics)
    }
}
