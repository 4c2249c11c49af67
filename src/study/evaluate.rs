//! One design evaluated: a drop per scenario, each scored, and the scores combined.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::scenarios::aggregate;
use super::Study;
use crate::error::StopCause;
use crate::measure::simulate_bounded;
use crate::metrics::Metrics;
use crate::objective::ObjectiveValue;
use crate::problem::Scenario;
use crate::Error;

/// One drop of a design under a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioResult {
    /// The scenario's label.
    pub scenario: String,
    /// The drop's metrics (absent when the simulation failed).
    pub metrics: Option<Metrics>,
    /// Why the simulation failed, as a sentence.
    pub failure: Option<String>,
    /// What stopped the drop, with its numbers, when a drop was stopped (absent in logs
    /// written before the cause was recorded).
    #[serde(default)]
    pub stop: Option<StopCause>,
    /// The objective of this drop alone.
    pub value: ObjectiveValue,
}

/// A design evaluated over every scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignEvaluation {
    /// Design values by key (SI).
    pub design: BTreeMap<String, f64>,
    /// The aggregate objective, components and constraint margins (worst over scenarios).
    pub value: ObjectiveValue,
    /// Each scenario's drop.
    pub per_scenario: Vec<ScenarioResult>,
    /// Drops simulated.
    pub simulations: usize,
    /// Drops of those ended early, proven worse than the best design so far
    /// ([`crate::metrics::Metrics::early_stop`]); 0 for a design evaluated in full.
    #[serde(default)]
    pub drops_ended_early: usize,
    /// Cases of its active set not run at all, the design proven worse than the best so far
    /// by the cases run first; 0 for a design evaluated in full.
    #[serde(default)]
    pub cases_skipped: usize,
}

impl ScenarioResult {
    /// A result with no drop behind it: the shape of a row, for naming columns.
    pub(super) fn blank() -> ScenarioResult {
        ScenarioResult {
            scenario: String::new(),
            metrics: None,
            failure: None,
            stop: None,
            value: ObjectiveValue {
                objective: 0.0,
                components: BTreeMap::new(),
                constraints: BTreeMap::new(),
                feasible: false,
            },
        }
    }
}

impl Study {
    /// Simulates one drop of a design under one scenario and scores it; a failure becomes the
    /// failure penalty with its reason.
    pub fn run(&self, assignments: &[(String, f64)], scenario: &Scenario) -> ScenarioResult {
        self.run_within(assignments, scenario, None)
    }

    /// [`Study::run`], the drop ended early once its objective is proven above `bound`
    /// ([`crate::objective::ObjectiveSpec::loss_bounds`]); its metrics then record the stop.
    pub fn run_within(
        &self,
        assignments: &[(String, f64)],
        scenario: &Scenario,
        bound: Option<f64>,
    ) -> ScenarioResult {
        let outcome = self.problem(assignments, scenario).and_then(|p| {
            let loss = bound.map(|b| self.objective.loss_bounds(&p, b));
            simulate_bounded(&p, false, loss.as_deref()).map(|r| (p, r.metrics))
        });
        match outcome {
            Ok((problem, metrics)) => ScenarioResult {
                scenario: scenario.label.clone(),
                value: self.objective.evaluate(&problem, &metrics),
                metrics: Some(metrics),
                failure: None,
                stop: None,
            },
            Err(e) => ScenarioResult {
                scenario: scenario.label.clone(),
                metrics: None,
                failure: Some(e.to_string()),
                stop: match e {
                    Error::Simulation(cause) => Some(cause),
                    _ => None,
                },
                value: self.objective.failure(),
            },
        }
    }

    /// Evaluates a design (values by key) over every scenario, in parallel, and aggregates;
    /// over its tolerance box and scenario ranges too when the study has them
    /// ([`Study::is_robust`]).
    pub fn evaluate(&self, design: &[(String, f64)]) -> DesignEvaluation {
        if self.is_robust() {
            return self.evaluate_robust(design);
        }
        self.evaluate_listed(design)
    }

    /// Evaluates a design exactly as given under the listed scenarios only, the ranged keys
    /// at the problem file's values: the nominal evaluation of a robust study.
    pub fn evaluate_listed(&self, design: &[(String, f64)]) -> DesignEvaluation {
        let per_scenario: Vec<ScenarioResult> = self
            .scenarios
            .par_iter()
            .map(|s| self.run(design, s))
            .collect();
        let values: Vec<ObjectiveValue> = per_scenario.iter().map(|r| r.value.clone()).collect();
        let value = aggregate(self.aggregate, &self.weights, &values);
        DesignEvaluation {
            design: design.iter().cloned().collect(),
            value,
            simulations: per_scenario.len(),
            drops_ended_early: 0,
            cases_skipped: 0,
            per_scenario,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_result_logged_before_stop_causes_were_recorded_still_reads() {
        let old = r#"{"scenario": "nominal", "metrics": null,
            "failure": "simulation stopped at t = 1e-3 s: diverged",
            "value": {"objective": 1e12, "components": {"failure": 1e12},
                      "constraints": {}, "feasible": false}}"#;
        let read: ScenarioResult = serde_json::from_str(old).unwrap();
        assert_eq!(read.stop, None);
        assert!(read.failure.is_some_and(|f| f.contains("diverged")));
        let cause = StopCause::Diverged {
            t: 1e-3,
            penetration_m: 2e-3,
            limit_m: 1e-3,
        };
        let new = ScenarioResult {
            stop: Some(cause),
            ..ScenarioResult::blank()
        };
        let back: ScenarioResult =
            serde_json::from_str(&serde_json::to_string(&new).unwrap()).unwrap();
        assert_eq!(back.stop, Some(cause));
    }
}
