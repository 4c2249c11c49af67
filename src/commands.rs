//! The library side of the `sweep`, `merge` and `optimize` commands: one function each, from
//! a validated study to results on disk and a summary to print.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::design::{DesignEvaluation, ScenarioResult, Study};
use crate::objective::{ObjectiveValue, CONSTRAINTS};
use crate::optimise::{optimise, progress_bar, Bounds, Evaluation, Evaluator, OptimiseOptions};
use crate::sweep::{self, Case, Row, Shard, Store, TableHeader};
use crate::{Error, Result};

/// Metric columns of a sweep's results file, by their JSON names.
pub const METRIC_COLUMNS: [&str; 22] = [
    "peak_contact_force_n",
    "peak_contact_force_time_s",
    "first_impact_peak_n",
    "peak_rotor_sleeve_force_n",
    "rotor_sleeve_collisions",
    "max_rotor_radius_m",
    "max_sleeve_radius_m",
    "rotor_radius_over_air_gap",
    "contact_fraction",
    "impacts",
    "max_penetration_m",
    "min_rotor_sleeve_gap_m",
    "contact_out_of_range",
    "whirl_class",
    "whirl_ratio",
    "whirl_revolutions",
    "peak_load_per_bearing_n",
    "cb_overloaded",
    "pre_drop_contact",
    "steps_accepted",
    "steps_rejected",
    "rhs_evaluations",
];

/// Where results of `study` go by default: `<results_dir>/<stem>-<hash>.<kind>`, the hash
/// tying the file to everything its numbers depend on.
pub fn default_results_path(study: &Study, hash: &str, kind: &str) -> PathBuf {
    let stem = Path::new(study.doc.origin())
        .file_stem()
        .map_or_else(|| "problem".into(), |s| s.to_string_lossy().into_owned());
    study.results_dir.join(format!("{stem}-{hash}.{kind}"))
}

/// The columns of a sweep file after the case id, axis values and scenario.
pub fn sweep_columns() -> Vec<String> {
    let mut columns = vec![
        "objective".to_string(),
        "feasible".to_string(),
        "failure".to_string(),
    ];
    columns.extend(METRIC_COLUMNS.iter().map(|c| c.to_string()));
    columns.extend(CONSTRAINTS.iter().map(|c| format!("margin_{c}")));
    columns
}

fn row(result: &ScenarioResult) -> Row {
    let mut cells = vec![
        result.value.objective.to_string(),
        result.value.feasible.to_string(),
        result
            .failure
            .clone()
            .unwrap_or_default()
            .replace(['\n', '\r'], " "),
    ];
    let metrics = result
        .metrics
        .as_ref()
        .map(|m| serde_json::to_value(m).expect("metrics serialise"));
    for column in METRIC_COLUMNS {
        cells.push(match metrics.as_ref().map(|m| &m[column]) {
            Some(serde_json::Value::String(s)) => s.clone(),
            Some(serde_json::Value::Null) | None => String::new(),
            Some(v) => v.to_string(),
        });
    }
    for name in CONSTRAINTS {
        cells.push(
            result
                .value
                .constraints
                .get(name)
                .map_or_else(String::new, f64::to_string),
        );
    }
    cells
}

/// What a sweep did.
#[derive(Debug, Clone, Serialize)]
pub struct SweepOutcome {
    /// The results file.
    pub path: PathBuf,
    /// Cases in the whole sweep.
    pub cases: usize,
    /// Cases of this shard.
    pub shard_cases: usize,
    /// Cases found done in the file and skipped.
    pub skipped: usize,
    /// Cases simulated now.
    pub evaluated: usize,
}

/// The cases of a study's sweep: its `[sweep]` grid times its scenarios.
pub fn sweep_cases(study: &Study) -> Result<Vec<Case>> {
    let spec = study.sweep.as_ref().ok_or_else(|| {
        Error::invalid(
            study.doc.origin(),
            "sweep",
            "(missing)",
            "a [sweep] section with [[sweep.axis]] tables (key, min, max, points, scale)",
        )
    })?;
    spec.cases(study.doc.origin(), &study.scenarios)
}

/// Runs (or resumes) the sweep of `study` into `out` (default under `results/`).
pub fn sweep(
    study: &Study,
    out: Option<&Path>,
    shard: Shard,
    progress: bool,
) -> Result<SweepOutcome> {
    let cases = sweep_cases(study)?;
    let hash = study.sweep_hash();
    let path = out.map_or_else(
        || default_results_path(study, &hash, "sweep.csv"),
        Path::to_path_buf,
    );
    create_parent(&path)?;
    let axis_keys = study.sweep.as_ref().map(|s| s.keys()).unwrap_or_default();
    let header = TableHeader::new(&hash, study.doc.origin(), axis_keys, sweep_columns())?;
    let store = Store::open(&path, header)?;
    let summary = sweep::run_sweep(
        &cases,
        shard,
        &store,
        |case| {
            let design: Vec<(String, f64)> = case.values.clone();
            let scenario = study
                .scenarios
                .iter()
                .find(|s| s.label == case.scenario)
                .expect("cases come from the study's scenarios");
            row(&study.run(&design, scenario))
        },
        progress,
    )?;
    Ok(SweepOutcome {
        path,
        cases: cases.len(),
        shard_cases: summary.shard_cases,
        skipped: summary.skipped,
        evaluated: summary.evaluated,
    })
}

/// Joins shard files into `out`; with a study, checks them against its cases and lists the
/// missing ones.
pub fn merge(inputs: &[PathBuf], out: &Path, study: Option<&Study>) -> Result<sweep::MergeSummary> {
    let cases = study.map(sweep_cases).transpose()?;
    if let (Some(study), Some(first)) = (study, inputs.first()) {
        let table = sweep::load(first)?;
        if table.header.problem_hash != study.sweep_hash() {
            return Err(Error::Results {
                origin: first.display().to_string(),
                message: format!(
                    "results of problem hash {}, but {} now has hash {}",
                    table.header.problem_hash,
                    study.doc.origin(),
                    study.sweep_hash()
                ),
            });
        }
    }
    create_parent(out)?;
    sweep::merge(inputs, out, cases.as_deref())
}

/// The result of an optimisation, as `optimize --json` prints it.
#[derive(Debug, Clone, Serialize)]
pub struct OptimiseReport {
    /// The best design, each variable by its key (SI).
    pub best: BTreeMap<String, f64>,
    /// Its aggregate objective.
    pub objective: f64,
    /// The objective's components.
    pub components: BTreeMap<String, f64>,
    /// Each constraint's worst margin over the scenarios.
    pub constraints: BTreeMap<String, f64>,
    /// Every hard constraint holds at every scenario.
    pub feasible: bool,
    /// The metrics of each scenario at the best design.
    pub per_scenario: Vec<ScenarioResult>,
    /// Designs simulated (including those replayed from the log).
    pub evaluations: usize,
    /// Drops behind those designs.
    pub simulations: usize,
    /// Designs simulated by this run (the rest came from the log).
    pub fresh_evaluations: usize,
    /// Best objective after each evaluation.
    pub history: Vec<f64>,
    /// The method, seed and budget used.
    pub options: OptimiseOptions,
    /// The evaluation log.
    pub log: PathBuf,
}

/// The `[optimise]` section, overridden by command-line options where given.
pub fn optimise_options(study: &Study) -> Result<OptimiseOptions> {
    let options: OptimiseOptions = study.doc.deserialize_part("optimise")?;
    options.validate(study.doc.origin())?;
    Ok(options)
}

/// Optimises the design of `study`, logging every evaluation to `log` (default under
/// `results/`) so that an interrupted run resumes where it stopped.
pub fn optimize(
    study: &Study,
    options: &OptimiseOptions,
    log: Option<&Path>,
    progress: bool,
) -> Result<OptimiseReport> {
    let hash = study.design_hash();
    let log = log.map_or_else(
        || default_results_path(study, &hash, "evals.jsonl"),
        Path::to_path_buf,
    );
    create_parent(&log)?;
    let design = &study.design;
    let penalty = study.objective.failure_penalty;
    let mut evaluator = Evaluator::new(|u: &[f64]| {
        let evaluation = study.evaluate(&design.point(u));
        let failures: Vec<String> = evaluation
            .per_scenario
            .iter()
            .filter_map(|r| r.failure.as_ref().map(|f| format!("{}: {f}", r.scenario)))
            .collect();
        let record = serde_json::to_value(&evaluation).expect("evaluations serialise");
        if failures.is_empty() {
            Evaluation::success(evaluation.value.objective, record)
        } else {
            Evaluation::failure(penalty, failures.join("; "), record)
        }
    })
    .with_penalty(penalty)?
    .with_log(&log, &hash)?;
    if progress {
        evaluator = evaluator.with_progress(progress_bar(options.max_evals as u64));
    }
    let dim = design.variable.len();
    let bounds = Bounds::new(vec![0.0; dim], vec![1.0; dim])?;
    let outcome = optimise(&evaluator, &bounds, options)?;
    let best: DesignEvaluation =
        serde_json::from_value(outcome.best.record.clone()).map_err(|e| Error::Results {
            origin: log.display().to_string(),
            message: format!("the best evaluation's record cannot be read back: {e}"),
        })?;
    let ObjectiveValue {
        objective,
        components,
        constraints,
        feasible,
    } = best.value;
    Ok(OptimiseReport {
        best: best.design,
        objective,
        components,
        constraints,
        feasible,
        per_scenario: best.per_scenario,
        evaluations: outcome.evaluations,
        simulations: outcome.evaluations * study.scenarios.len(),
        fresh_evaluations: evaluator.fresh_evaluations(),
        history: outcome.history,
        options: options.clone(),
        log,
    })
}

fn create_parent(path: &Path) -> Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|source| Error::Io {
                path: dir.to_path_buf(),
                source,
            })
        }
        _ => Ok(()),
    }
}
