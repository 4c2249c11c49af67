//! Drops of chosen designs with their sampled histories, for figures of orbits and time
//! histories.

use rayon::prelude::*;

use super::Study;
use crate::measure::simulate;
use crate::metrics::Metrics;
use crate::problem::{Problem, Scenario};
use crate::simulation::Sample;
use crate::Result;

/// Output interval of the traces drawn in the report (s).
pub const TRACE_INTERVAL_S: f64 = 2e-5;

/// One scenario's drop of a shown design: its metrics and sampled history, or why it failed.
#[derive(Debug)]
pub struct ShownRun {
    /// The scenario's label.
    pub scenario: String,
    /// The drop, or the error that stopped it: its metrics and each bearing plane's samples,
    /// in the order of `metrics.bearings`.
    pub drop: Result<(Metrics, Vec<Vec<Sample>>)>,
}

/// A design's drops under every scenario.
#[derive(Debug)]
pub struct ShownDesign {
    /// Name in legends, e.g. "recommended" or "no buffer".
    pub label: String,
    /// Whether the machine is shown without its buffer.
    pub without_buffer: bool,
    /// One run per scenario, in scenario order.
    pub runs: Vec<ShownRun>,
}

/// The problem of `design` under `scenario`, without the buffer if asked, sampled at
/// [`TRACE_INTERVAL_S`].
pub fn traced_problem(
    study: &Study,
    design: &[(String, f64)],
    scenario: &Scenario,
    without_buffer: bool,
) -> Result<Problem> {
    let mut doc = study.doc_at(design, scenario)?;
    if without_buffer {
        doc.set("model.buffer", toml::Value::String("none".into()), "report")?;
    }
    doc.set_f64("simulation.output_interval_s", TRACE_INTERVAL_S, "report")?;
    doc.resolve()
}

/// Simulates `design` under every scenario of `study`, traces recorded.
pub fn show(
    study: &Study,
    label: &str,
    design: &[(String, f64)],
    without_buffer: bool,
) -> ShownDesign {
    let runs = study
        .scenarios
        .par_iter()
        .map(|s| ShownRun {
            scenario: s.label.clone(),
            drop: traced_problem(study, design, s, without_buffer)
                .and_then(|p| simulate(&p, true))
                .map(|r| (r.metrics, r.traces)),
        })
        .collect();
    ShownDesign {
        label: label.to_string(),
        without_buffer,
        runs,
    }
}
