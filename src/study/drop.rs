//! One drop of a problem file as written: what the `simulate` command does.

use std::path::Path;

use super::command::{refuse_unread_overrides, Command};
use super::setup::create_parent;
use crate::measure::{check_levitation, simulate};
use crate::metrics::Metrics;
use crate::problem::{Problem, ProblemDoc};
use crate::simulation::{begin_trace, write_trace, Sample};
use crate::Result;

/// The resolved problem and the metrics of its drop.
#[derive(Debug, Clone)]
pub struct SingleDrop {
    /// The problem simulated.
    pub problem: Problem,
    /// Its drop's metrics.
    pub metrics: Metrics,
}

/// Resolves `doc` (refusing overrides of study keys, which one drop would ignore), simulates
/// its drop and, with `trace`, writes the sampled time history there.
pub fn single_drop(doc: &ProblemDoc, trace: Option<&Path>) -> Result<SingleDrop> {
    refuse_unread_overrides(doc, Command::Simulate)?;
    let problem = doc.resolve()?;
    doc.refuse_idle_overrides(&problem)?;
    check_levitation(&problem, doc)?;
    // Before the drop, so that a trace that may not be written is refused at once; its
    // directory is made as a results file's is.
    let trace = trace
        .map(|path| create_parent(path).and_then(|()| begin_trace(path)))
        .transpose()?;
    let result = simulate(&problem, trace.is_some())?;
    if let Some(out) = trace {
        let planes: Vec<(&str, &[Sample])> = result
            .metrics
            .bearings
            .iter()
            .zip(&result.traces)
            .map(|(b, t)| (b.plane.as_str(), t.as_slice()))
            .collect();
        write_trace(out, &planes)?;
    }
    Ok(SingleDrop {
        problem,
        metrics: result.metrics,
    })
}
