//! Everything a design report shows, gathered from a study: the sweep and optimisation results
//! (reused where they exist), drops of the designs shown, and the analyses of the
//! recommendation.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::analyses::convergence::{convergence, Convergence};
use super::analyses::grid::SweepGrid;
use super::analyses::robustness::{robustness, Robustness};
use super::analyses::sensitivity::{sensitivity, Probe, Sensitivity};
use super::analyses::window::{design_window, WindowEdge};
use super::bearing::{bearing_check, BearingRun};
use super::optimise::{optimise_options, optimize, OptimiseReport};
use super::shown::{show, ShownDesign};
use super::sweep::{read_sweep, sweep, SweepOutcome};
use super::uncertainty::run::{uncertainty, UncertaintyOptions, UncertaintyOutcome};
use super::Study;
use crate::objective::Mode;
use crate::problem::{compact_number, is_machine_key};
use crate::progress::{Event, Observer};
use crate::sweep::Shard;
use crate::{Error, Result};

/// A design the problem file asks the report to show beside the recommendation:
/// `[[report.design]]` with a `label` and design values by key.
#[derive(Debug, Clone, Deserialize)]
pub struct ListedDesign {
    /// Name in legends and tables.
    pub label: String,
    /// Problem keys and values (SI), e.g. `"buffer.stiffness_n_per_m" = 5e4`.
    #[serde(flatten)]
    pub values: BTreeMap<String, f64>,
}

/// The `[report]` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSpec {
    /// Designs to show beside the recommendation.
    #[serde(default)]
    pub design: Vec<ListedDesign>,
    /// Also show the machine without a buffer (the paper's Fig. 6).
    #[serde(default = "yes")]
    pub no_buffer: bool,
    /// Compare with the paper's design window ([`super::PAPER_WINDOW`]).
    #[serde(default = "yes")]
    pub paper_window: bool,
}

fn yes() -> bool {
    true
}

/// What a report of a study shows, every number computed.
#[derive(Debug)]
pub struct StudyResults {
    /// The `[report]` section.
    pub spec: ReportSpec,
    /// The sweep run (or found complete).
    pub swept: SweepOutcome,
    /// The sweep as grids, when it has exactly two axes.
    pub grid: Option<SweepGrid>,
    /// The optimisation run (or replayed from its log).
    pub optimum: OptimiseReport,
    /// The recommended design, in the order of the design variables.
    pub recommended: Vec<(String, f64)>,
    /// The recommended design, the listed ones and (if asked) the machine without buffer.
    pub shown: Vec<ShownDesign>,
    /// The recommended design's drop and spin-down to rest under every scenario.
    pub bearing: Vec<BearingRun>,
    /// The design window through the recommendation.
    pub window: Vec<WindowEdge>,
    /// The recommendation's sensitivity.
    pub sensitivity: Sensitivity,
    /// The recommendation's convergence check.
    pub convergence: Convergence,
    /// The recommendation against the nominal optimum, when the study is robust.
    pub robustness: Option<Robustness>,
    /// The recommendation under the `[uncertainty]` distributions, when the file has them.
    pub uncertainty: Option<UncertaintyOutcome>,
}

/// Runs what the report of `study` needs and is not already in its results files, telling
/// `observer` of each stage.
pub fn gather(study: &Study, observer: &dyn Observer) -> Result<StudyResults> {
    let spec: ReportSpec = study.doc.deserialize_part("report")?;
    // A listed design with a bad key or value is an input error, found before any work.
    for (i, listed) in spec.design.iter().enumerate() {
        let values: Vec<(String, f64)> = listed.values.clone().into_iter().collect();
        for (key, value) in &values {
            let scenario_key = study.scenarios[0].overrides.iter().any(|(k, _)| k == key);
            if !is_machine_key(key) || scenario_key {
                return Err(Error::invalid(
                    study.doc.origin(),
                    format!("report.design[{i}].{key}"),
                    compact_number(*value),
                    "a numeric key of the machine or the run that [scenarios] does not vary: \
                     a listed design is dropped under every scenario",
                ));
            }
        }
        for scenario in &study.scenarios {
            study.problem(&values, scenario)?;
        }
    }
    let stage = |name: &str| observer.observe(&Event::Stage(name));
    stage("sweep (resumes from existing results)");
    let swept = sweep(study, None, Shard::ALL, observer)?;
    let records = read_sweep(&swept.path)?;
    let grid = study
        .sweep
        .as_ref()
        .and_then(|s| SweepGrid::new(s, &study.scenarios, &records));
    stage("optimisation (replays the existing log)");
    let optimum = optimize(study, &optimise_options(study)?, None, observer)?;
    let recommended = study.design.values_of(&optimum.best);

    if study.is_robust() {
        stage("robustness: nominal optimum, both designs over the box and ranges, speed curves");
    }
    let robustness = robustness(study, &recommended, observer)?;
    stage("drops of the designs shown");
    let mut shown = vec![show(study, "recommended", &recommended, false)];
    for listed in &spec.design {
        let values: Vec<(String, f64)> = listed.values.clone().into_iter().collect();
        shown.push(show(study, &listed.label, &values, false));
    }
    if spec.no_buffer {
        shown.push(show(study, "no buffer", &recommended, true));
    }
    stage("spin-down of the recommended design");
    let bearing = bearing_check(study, &recommended);
    stage("design window, sensitivity and convergence checks");
    let window = design_window(&study.design.variable, &recommended, |d| study.holds(d));
    let sensitivity = sensitivity(&recommended, |d| study.probe(d));
    let convergence = convergence(study, &recommended)?;
    let uncertainty = match study.doc.table().get("uncertainty") {
        Some(_) => {
            stage("uncertainty of the recommendation (resumes from existing results)");
            let options = UncertaintyOptions::default();
            Some(uncertainty(study, &recommended, &options, observer)?)
        }
        None => None,
    };
    Ok(StudyResults {
        spec,
        swept,
        grid,
        optimum,
        recommended,
        shown,
        bearing,
        window,
        sensitivity,
        convergence,
        robustness,
        uncertainty,
    })
}

impl Study {
    /// Whether `design` meets every hard constraint physically (margin >= 0, whatever margin
    /// is required) at every listed scenario, built exactly (the nominal evaluation).
    pub fn holds(&self, design: &[(String, f64)]) -> bool {
        let hard: Vec<&str> = self
            .objective
            .constraint_modes()
            .iter()
            .filter(|(_, mode, _)| *mode == Mode::Hard)
            .map(|(name, _, _)| *name)
            .collect();
        self.evaluate_listed(design).per_scenario.iter().all(|r| {
            r.failure.is_none()
                && hard
                    .iter()
                    .all(|name| r.value.constraints.get(*name).is_some_and(|m| *m >= 0.0))
        })
    }

    /// The worst-case peak force of `design` over the listed scenarios and whether it is
    /// feasible there (the nominal evaluation).
    pub fn probe(&self, design: &[(String, f64)]) -> Probe {
        let eval = self.evaluate_listed(design);
        let peak_n = eval
            .per_scenario
            .iter()
            .map(|r| {
                r.metrics
                    .as_ref()
                    .map_or(f64::NAN, |m| m.peak_contact_force_n)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        Probe {
            peak_n,
            feasible: eval.value.feasible,
        }
    }
}
