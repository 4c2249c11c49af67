//! The catcher bearing's survival check of a design: its drop and its whole spin-down to
//! rest under every scenario, at both ends of every continuous range (docs/model.md,
//! "Spin-down").

use rayon::prelude::*;

use super::Study;
use crate::measure::{simulate, SpinDown};
use crate::metrics::Metrics;
use crate::model::energy::Energy;
use crate::Result;

/// One scenario's drop and spin-down, or why it failed.
#[derive(Debug)]
pub struct BearingRun {
    /// The scenario's label.
    pub scenario: String,
    /// The run's metrics (energy and temperatures over the whole spin-down) and its curve.
    pub result: Result<(Metrics, SpinDown)>,
}

/// Simulates `design` under every scenario of `study` until the rotor comes to rest: with a
/// speed range, from its lowest and its highest speed, where the most energy goes into the
/// bearing.
pub fn bearing_check(study: &Study, design: &[(String, f64)]) -> Vec<BearingRun> {
    study
        .bounding_scenarios()
        .par_iter()
        .map(|s| BearingRun {
            scenario: s.label.clone(),
            result: study
                .doc_at(design, s)
                .and_then(|mut doc| {
                    doc.set(
                        "simulation.until",
                        toml::Value::String("rest".into()),
                        "report",
                    )?;
                    doc.resolve()
                })
                .and_then(|p| simulate(&p, false))
                .map(|r| (r.metrics, r.spin_down.unwrap_or_default())),
        })
        .collect()
}

/// The dissipation mechanisms of an energy account.
pub const DISSIPATION_TERMS: usize = 5;

/// Each dissipation mechanism's name and its energy (J).
pub type Dissipation = [(&'static str, f64); DISSIPATION_TERMS];

/// Where a run's dissipated energy went.
pub fn dissipation(energy: &Energy) -> Dissipation {
    [
        ("sleeve - race friction", energy.friction_j),
        ("Palmgren drag", energy.drag_j),
        ("buffer damping", energy.buffer_damping_j),
        ("contact damping", energy.contact_damping_j),
        ("race support damping", energy.support_damping_j),
    ]
}
