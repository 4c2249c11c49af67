//! The reliability bound of a robust study: a design's failure probability under
//! `[uncertainty]` held below the bound as one more constraint of the optimisation.

use super::section::Uncertainty;
use super::summary::{summarise, UncertaintySummary};
use std::collections::BTreeMap;

use crate::hash::content_hash;
use crate::objective::ObjectiveValue;
use crate::study::evaluate::DesignEvaluation;
use crate::study::records::SweepRow;
use crate::study::Study;
use crate::Result;

/// The reliability-based evaluation `optimize` uses when `[uncertainty]` has
/// `max_failure_probability`: every design dropped at the same samples (common random
/// numbers, the rows of A), so that two designs differ by the designs and not by sampling
/// noise.
#[derive(Debug, Clone)]
pub struct Reliability {
    /// The samples (without the indices' extra rows), checked at the design box's centre.
    uncertainty: Uncertainty,
    /// Largest upper bound of P(any failure) a feasible design may have.
    pub max_failure_probability: f64,
}

impl Reliability {
    /// The study's reliability setting, if its `[uncertainty]` asks for one.
    pub fn of(study: &Study) -> Result<Option<Reliability>> {
        let asked = study
            .doc
            .table()
            .get("uncertainty")
            .and_then(|u| u.get("max_failure_probability"))
            .is_some();
        if !asked {
            return Ok(None);
        }
        let centre = study.design.point(&vec![0.5; study.design.variable.len()]);
        let mut uncertainty = Uncertainty::new(study, &centre, None)?;
        uncertainty.spec.sensitivity_samples = Some(0);
        let max_failure_probability = uncertainty.spec.max_failure_probability.unwrap_or(1.0);
        Ok(Some(Reliability {
            uncertainty,
            max_failure_probability,
        }))
    }

    /// Hash of what a reliability-based evaluation depends on beyond the design study.
    pub fn hash(&self) -> String {
        content_hash(&self.uncertainty.spec)
    }

    /// Drops per design.
    pub fn drops(&self) -> usize {
        self.uncertainty.points() * self.uncertainty.scenarios.len()
    }

    /// `nominal` (the design under the scenarios alone) scored by reliability: feasible if
    /// the upper end of P(any failure)'s interval is at most the limit, the objective the
    /// P95 peak force per bearing over the reference force, plus the hard-constraint penalty
    /// times `1 +` the excess when infeasible. The nominal margins stay for information, with
    /// `failure_probability` (the limit less the upper end) beside them.
    pub fn evaluate(&self, study: &Study, nominal: DesignEvaluation) -> DesignEvaluation {
        let design: Vec<(String, f64)> = nominal.design.clone().into_iter().collect();
        let summary = self.summary(study, &design);
        let objective = &study.objective;
        let bearing = &study.base.catcher_bearing;
        let reference = objective
            .reference_force_n
            .unwrap_or(bearing.static_load_rating_n);
        let p95 = summary.peak_contact_force_n.p95;
        let upper = summary.failure_probability["any"].ci_high;
        let excess = upper - self.max_failure_probability;
        let mut components = BTreeMap::new();
        let feasible = excess <= 0.0 && p95.is_finite();
        if p95.is_finite() {
            let force = objective.force_weight * p95 / f64::from(bearing.count) / reference;
            components.insert("force_p95".to_string(), force);
        } else {
            components.insert("failure".to_string(), objective.failure_penalty);
        }
        if excess > 0.0 {
            let penalty = objective.infeasible_penalty * (1.0 + excess);
            components.insert("infeasibility".to_string(), penalty);
        }
        let mut constraints = nominal.value.constraints.clone();
        constraints.insert("failure_probability".to_string(), -excess);
        DesignEvaluation {
            value: ObjectiveValue {
                objective: components.values().sum(),
                components,
                constraints,
                feasible,
            },
            simulations: nominal.simulations + self.drops(),
            ..nominal
        }
    }

    /// The design's summary over the samples, its drops run in parallel (in memory: the
    /// optimiser's log keeps the result).
    pub fn summary(&self, study: &Study, design: &[(String, f64)]) -> UncertaintySummary {
        use rayon::prelude::*;
        let uncertainty = Uncertainty {
            design: design.to_vec(),
            ..self.uncertainty.clone()
        };
        let rows: Vec<(SweepRow, Vec<String>)> = uncertainty
            .cases()
            .par_iter()
            .map(|case| {
                let scenario = &uncertainty.scenarios[case.index % uncertainty.scenarios.len()];
                let values: Vec<(String, f64)> =
                    design.iter().cloned().chain(case.values.clone()).collect();
                let row = SweepRow::new(&study.run(&values, scenario));
                let cells = row.cells();
                (row, cells)
            })
            .collect();
        summarise(study, &uncertainty, &rows)
    }
}
