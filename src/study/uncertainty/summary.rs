//! The summary of an uncertainty study's drops: failure probabilities with Clopper-Pearson
//! intervals, peak-force quantiles and Sobol indices (`docs/uncertainty.md`).

use super::section::Uncertainty;
use std::collections::BTreeMap;

use serde::Serialize;

use crate::objective::Mode;
use crate::stats::probability::{clopper_pearson, quantile, Proportion};
use crate::stats::sobol::{self, SaltelliOutputs};
use crate::stats::Distribution;
use crate::study::records::SweepRow;
use crate::study::scenarios::Aggregate;
use crate::study::Study;

/// Statistics of the peak CB contact force over the samples (N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ForceQuantiles {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

/// Sobol indices of the peak force by key, with their bootstrap intervals.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SobolIndices {
    /// First-order index of each key.
    pub first_order: BTreeMap<String, f64>,
    /// Total index of each key.
    pub total: BTreeMap<String, f64>,
    /// 95 % percentile bootstrap interval `[low, high]` of each first-order index.
    pub first_order_interval: BTreeMap<String, [f64; 2]>,
    /// 95 % percentile bootstrap interval `[low, high]` of each total index.
    pub total_interval: BTreeMap<String, [f64; 2]>,
    /// Rows of A and B behind them.
    pub samples: usize,
    /// Bootstrap resamples behind the intervals.
    pub bootstrap: usize,
}

/// The result of an uncertainty study, as `uncertainty --json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UncertaintySummary {
    /// Samples the probabilities and quantiles are over.
    pub samples: usize,
    /// Probability of failure of each constraint, and of `any`, with 95 % Clopper-Pearson
    /// intervals.
    pub failure_probability: BTreeMap<String, Proportion>,
    /// The peak CB contact force's statistics (N), over the samples whose drops all ran.
    pub peak_contact_force_n: ForceQuantiles,
    /// Sobol indices of the peak force (absent with `sensitivity_samples = 0`; NaN where a
    /// drop behind them failed).
    pub sensitivity: Option<SobolIndices>,
    /// The constraints `any` counts: the hard and soft ones.
    pub counted_constraints: Vec<String>,
    /// Margin every constraint must keep, from `[objective]`.
    pub required_margin: f64,
    /// Samples with a drop that could not be finished (failures of every constraint).
    pub failed_samples: usize,
    /// Samples whose drop the accuracy guard could not settle (failures of `any`).
    pub uncertain_samples: usize,
    /// The interval method of `failure_probability`.
    pub interval: String,
    /// The design, by key.
    pub design: BTreeMap<String, f64>,
    /// The distributions, by key.
    pub distributions: BTreeMap<String, Distribution>,
    /// The scenario points each sample was dropped under.
    pub scenarios: Vec<String>,
    /// How a sample's scenario points were combined.
    pub aggregate: Aggregate,
}

/// One sample's result: the aggregate of its drops over the scenario points.
#[derive(Debug, Clone, PartialEq)]
struct SampleResult {
    /// Peak force combined over the scenario points (the study's aggregate); None if a drop
    /// failed.
    peak_force_n: Option<f64>,
    /// Each constraint's worst margin, in the order of the summary's constraints; None if a
    /// drop failed.
    margins: Vec<Option<f64>>,
    /// A drop could not be finished.
    failed: bool,
    /// A drop the accuracy guard could not settle.
    uncertain: bool,
}

/// The summary of a complete set of drops (`rows` by case index, each with its cells).
pub(super) fn summarise(
    study: &Study,
    uncertainty: &Uncertainty,
    rows: &[(SweepRow, Vec<String>)],
) -> UncertaintySummary {
    let columns = SweepRow::columns();
    let constraints: Vec<(&'static str, Mode, Option<usize>)> = study
        .objective
        .constraint_modes()
        .into_iter()
        .map(|(name, mode, _)| {
            let column = columns.iter().position(|c| *c == format!("margin_{name}"));
            (name, mode, column)
        })
        .collect();
    let per_point = uncertainty.scenarios.len();
    let samples: Vec<SampleResult> = rows
        .chunks(per_point)
        .map(|drops| sample_result(uncertainty, &constraints, drops))
        .collect();
    let required = study.objective.required_margin;
    let a = &samples[..uncertainty.spec.samples];
    let fails = |s: &SampleResult, i: usize| s.margins[i].is_none_or(|m| m < required);
    let mut failure_probability = BTreeMap::new();
    let mut counted = Vec::new();
    for (i, (name, mode, _)) in constraints.iter().enumerate() {
        let failures = a.iter().filter(|s| fails(s, i)).count();
        failure_probability.insert(name.to_string(), clopper_pearson(failures, a.len()));
        if *mode != Mode::Off {
            counted.push(i);
        }
    }
    let any = a
        .iter()
        .filter(|s| s.failed || s.uncertain || counted.iter().any(|&i| fails(s, i)))
        .count();
    failure_probability.insert("any".to_string(), clopper_pearson(any, a.len()));
    let mut forces: Vec<f64> = a.iter().filter_map(|s| s.peak_force_n).collect();
    forces.sort_by(f64::total_cmp);
    let peak_contact_force_n = ForceQuantiles {
        mean: forces.iter().sum::<f64>() / forces.len() as f64,
        p50: quantile(&forces, 0.5),
        p95: quantile(&forces, 0.95),
        p99: quantile(&forces, 0.99),
        max: forces.last().copied().unwrap_or(f64::NAN),
    };
    UncertaintySummary {
        samples: a.len(),
        failure_probability,
        peak_contact_force_n,
        sensitivity: sensitivity(uncertainty, &samples),
        counted_constraints: counted
            .iter()
            .map(|&i| constraints[i].0.to_string())
            .collect(),
        required_margin: required,
        failed_samples: a.iter().filter(|s| s.failed).count(),
        uncertain_samples: a.iter().filter(|s| s.uncertain).count(),
        interval: "95 % Clopper-Pearson".to_string(),
        design: uncertainty.design.iter().cloned().collect(),
        distributions: uncertainty.spec.vary.clone(),
        scenarios: uncertainty
            .scenarios
            .iter()
            .map(|s| s.label.clone())
            .collect(),
        aggregate: uncertainty.aggregate,
    }
}

/// One sample from its drops, one per scenario point.
fn sample_result(
    uncertainty: &Uncertainty,
    constraints: &[(&'static str, Mode, Option<usize>)],
    drops: &[(SweepRow, Vec<String>)],
) -> SampleResult {
    let failed = drops.iter().any(|(row, _)| row.failure.is_some());
    let uncertain = drops
        .iter()
        .any(|(row, _)| row.numerically_uncertain == Some(true));
    let margins = constraints
        .iter()
        .map(|(_, _, column)| {
            let per_drop: Option<Vec<f64>> = drops
                .iter()
                .map(|(_, cells)| column.and_then(|c| cells[c].parse::<f64>().ok()))
                .collect();
            per_drop
                .filter(|_| !failed)
                .map(|m| m.into_iter().fold(f64::INFINITY, f64::min))
        })
        .collect();
    let forces: Option<Vec<f64>> = drops
        .iter()
        .map(|(row, _)| row.peak_contact_force_n)
        .collect();
    let peak_force_n = forces
        .filter(|_| !failed)
        .map(|f| match uncertainty.aggregate {
            Aggregate::Worst => f.into_iter().fold(f64::NEG_INFINITY, f64::max),
            Aggregate::Mean | Aggregate::Weighted => {
                f.iter().zip(&uncertainty.weights).map(|(f, w)| f * w).sum()
            }
        });
    SampleResult {
        peak_force_n,
        margins,
        failed,
        uncertain,
    }
}

/// The Sobol indices of the peak force from the samples of every matrix.
fn sensitivity(uncertainty: &Uncertainty, samples: &[SampleResult]) -> Option<SobolIndices> {
    let ns = uncertainty.sensitivity_samples();
    if ns == 0 {
        return None;
    }
    let n = uncertainty.spec.samples;
    let force = |s: &SampleResult| s.peak_force_n.unwrap_or(f64::NAN);
    let block = |b: usize| -> Vec<f64> {
        samples[n + b * ns..n + (b + 1) * ns]
            .iter()
            .map(force)
            .collect()
    };
    let keys = uncertainty.keys();
    let outputs = SaltelliOutputs {
        a: samples[..ns].iter().map(force).collect(),
        b: block(0),
        ab: (1..=keys.len()).map(block).collect(),
    };
    let indices = sobol::indices(
        &outputs,
        uncertainty.spec.bootstrap,
        u64::from(uncertainty.spec.seed),
    );
    let by_key = |values: &[sobol::Index]| -> BTreeMap<String, f64> {
        keys.iter()
            .cloned()
            .zip(values.iter().map(|i| i.estimate))
            .collect()
    };
    let intervals = |values: &[sobol::Index]| -> BTreeMap<String, [f64; 2]> {
        keys.iter()
            .cloned()
            .zip(values.iter().map(|i| [i.ci_low, i.ci_high]))
            .collect()
    };
    Some(SobolIndices {
        first_order: by_key(&indices.first_order),
        total: by_key(&indices.total),
        first_order_interval: intervals(&indices.first_order),
        total_interval: intervals(&indices.total),
        samples: ns,
        bootstrap: uncertainty.spec.bootstrap,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::ProblemDoc;
    use crate::study::records::SweepRow;
    use crate::study::Study;

    /// The paper's own study: its two speeds, the drop phase fixed at 0.
    fn paper() -> Study {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper-sweep.toml");
        Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap()
    }

    /// A drop's row with every margin `margin` and peak force `force`.
    fn row(force: f64, margin: f64) -> (SweepRow, Vec<String>) {
        let mut row = SweepRow::new(&crate::study::evaluate::ScenarioResult::blank());
        row.peak_contact_force_n = Some(force);
        row.numerically_uncertain = Some(false);
        row.margin_collision = Some(margin);
        row.margin_orbit = Some(margin);
        row.margin_backward_whirl = Some(margin);
        row.margin_pre_drop_contact = Some(margin);
        row.margin_contact_out_of_range = Some(margin);
        row.margin_cb_overload = Some(margin);
        let cells = row.cells();
        (row, cells)
    }

    #[test]
    fn a_sample_takes_its_worst_drop_and_a_failed_drop_fails_everything() {
        let study = paper();
        let mut u = Uncertainty::new(&study, &[], Some((4, "test"))).unwrap();
        u.spec.sensitivity_samples = Some(0);
        let failed = {
            let (mut r, _) = row(0.0, 0.5);
            r.failure = Some("stopped".into());
            r.peak_contact_force_n = None;
            let cells = r.cells();
            (r, cells)
        };
        let mut close = row(200.0, 0.5);
        close.0.margin_collision = Some(0.05);
        close.1 = close.0.cells();
        // Two drops (20000 and 30000 rpm) per sample.
        let rows = vec![
            row(100.0, 0.5),
            row(150.0, 0.4),
            close,
            row(120.0, 0.5),
            failed,
            row(130.0, 0.5),
            row(100.0, 0.5),
            row(300.0, 0.5),
        ];
        let summary = summarise(&study, &u, &rows);
        let p = |name: &str| summary.failure_probability[name].estimate;
        assert_eq!(summary.samples, 4);
        assert_eq!(p("collision"), 0.5, "the close one and the failed one");
        assert_eq!(p("orbit"), 0.25, "the failed one");
        assert_eq!(p("any"), 0.5);
        assert_eq!(summary.failed_samples, 1);
        // Worst over the speeds: 150, 200 and 300 N; the failed sample has no force.
        assert_eq!(summary.peak_contact_force_n.max, 300.0);
        assert_eq!(summary.peak_contact_force_n.p50, 200.0);
        assert!((summary.peak_contact_force_n.mean - 650.0 / 3.0).abs() < 1e-12);
        assert!(summary.sensitivity.is_none());
    }
}
