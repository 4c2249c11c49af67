//! The optimisation of a study: its `[design]` space searched by the optimise engine, every
//! evaluation a typed record in a resumable log, and the summary `optimize --json` prints.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

use super::evaluate::{DesignEvaluation, ScenarioResult};
use super::setup::create_parent;
use super::uncertainty::Reliability;
use super::Study;
use crate::hash::content_hash;
use crate::objective::ObjectiveValue;
use crate::optimise::{optimise, Bounds, Evaluation, Evaluator, Method, OptimiseOptions};
use crate::problem::compact_number;
use crate::progress::{Event, Observer};
use crate::{Error, Result};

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

/// Command-line changes to the `[optimise]` section.
#[derive(Debug, Clone, Default)]
pub struct OptimiseOverrides {
    /// `pso`, `nelder-mead` or `global-local`, as typed.
    pub method: Option<String>,
    /// Random seed of the swarm.
    pub seed: Option<u64>,
    /// Most designs to evaluate.
    pub max_evals: Option<usize>,
}

/// The `[optimise]` section of the study's problem file, validated.
pub fn optimise_options(study: &Study) -> Result<OptimiseOptions> {
    let options: OptimiseOptions = study.doc.deserialize_part("optimise")?;
    options.validate(&|key| study.doc.origin_of(key))?;
    Ok(options)
}

/// Optimises `study` with its `[optimise]` section changed by `overrides`: what the `optimize`
/// command does. The options are checked once changed, each key blamed on the option or the
/// line it came from.
pub fn optimize_with(
    study: &Study,
    overrides: &OptimiseOverrides,
    log: Option<&Path>,
    observer: &dyn Observer,
) -> Result<OptimiseReport> {
    let mut options: OptimiseOptions = study.doc.deserialize_part("optimise")?;
    if let Some(method) = &overrides.method {
        options.method = method.parse::<Method>().map_err(|_| {
            Error::invalid(
                "--method",
                "method",
                method,
                "one of pso, nelder-mead, global-local",
            )
        })?;
    }
    if let Some(seed) = overrides.seed {
        options.seed = seed;
    }
    if let Some(max_evals) = overrides.max_evals {
        options.max_evals = max_evals;
    }
    let origin_of = |key: &str| {
        let option = match key {
            "optimise.method" => overrides.method.as_ref().map(|_| "--method"),
            "optimise.seed" => overrides.seed.map(|_| "--seed"),
            "optimise.max_evals" => overrides.max_evals.map(|_| "--max-evals"),
            _ => None,
        };
        option.map_or_else(|| study.doc.origin_of(key), str::to_string)
    };
    options.validate(&origin_of)?;
    check_budget(study, &options, &origin_of("optimise.max_evals"))?;
    optimize(study, &options, log, observer)
}

/// Most drops one optimisation may ask for: `max_evals` designs times the drops of one
/// design ([`Study::drops_per_design`]).
///
/// At about 10 ms a drop, a million drops are some 3 core-hours; the evaluator keeps every
/// design's metrics of every scenario in memory, about 1 kB a drop, so this is also about
/// 1 GB. Both leave real studies (the paper's: 60 designs x 2 speeds) far inside.
pub const MAX_DROPS: usize = 1_000_000;

/// Refuses a budget that asks for more than [`MAX_DROPS`] drops; `origin` names where
/// `max_evals` came from.
fn check_budget(study: &Study, options: &OptimiseOptions, origin: &str) -> Result<()> {
    let scenarios = study.drops_per_design();
    match options.max_evals.checked_mul(scenarios) {
        Some(drops) if drops <= MAX_DROPS => Ok(()),
        _ => Err(Error::invalid(
            origin,
            "optimise.max_evals",
            options.max_evals,
            format!(
                "at most {} designs with the {scenarios} drops per design of [scenarios] and \
                 the tolerances: the input \
                 asks for {} x {scenarios} = {} drops, and an optimisation may ask for at \
                 most {MAX_DROPS}",
                MAX_DROPS / scenarios,
                options.max_evals,
                options.max_evals as u128 * scenarios as u128
            ),
        )),
    }
}

/// `optimise.start`, written in the design variables' units (one value per variable, in
/// `[design]` order), as the optimiser's unit-cube coordinates; refused outside the bounds,
/// which the message gives in the user's units.
fn unit_start(study: &Study, options: &OptimiseOptions) -> Result<Option<Vec<f64>>> {
    let Some(start) = &options.start else {
        return Ok(None);
    };
    let variables = &study.design.variable;
    let inside = start.len() == variables.len()
        && start
            .iter()
            .zip(variables)
            .all(|(x, v)| v.min <= *x && *x <= v.max);
    if !inside {
        let bounds: Vec<String> = variables
            .iter()
            .map(|v| {
                format!(
                    "{} in [{}, {}]",
                    v.key,
                    compact_number(v.min),
                    compact_number(v.max)
                )
            })
            .collect();
        return Err(Error::invalid(
            study.doc.origin_of("optimise.start"),
            "optimise.start",
            study.doc.value_text("optimise.start"),
            format!(
                "{} values, one per design variable in [design] order, each within its bounds \
                 in the key's unit: {}",
                variables.len(),
                bounds.join(", ")
            ),
        ));
    }
    Ok(Some(
        start
            .iter()
            .zip(variables)
            .map(|(x, v)| v.to_unit(*x))
            .collect(),
    ))
}

/// Optimises the design of `study`, logging every evaluation to `log` (default under the
/// results directory) so that an interrupted run resumes where it stopped, and telling
/// `observer` of each batch of evaluations.
pub fn optimize(
    study: &Study,
    options: &OptimiseOptions,
    log: Option<&Path>,
    observer: &dyn Observer,
) -> Result<OptimiseReport> {
    check_budget(study, options, study.doc.origin())?;
    let unit_options = OptimiseOptions {
        start: unit_start(study, options)?,
        ..options.clone()
    };
    let reliability = Reliability::of(study)?;
    let hash = match &reliability {
        Some(r) => content_hash(&(study.design_hash(), r.hash())),
        None => study.design_hash(),
    };
    let log = log.map_or_else(
        || study.results_path(&hash, "evals.jsonl"),
        Path::to_path_buf,
    );
    create_parent(&log)?;
    let design = &study.design;
    let penalty = study.objective.failure_penalty;
    let budget = options.max_evals;
    let evaluator = Evaluator::new(|u: &[f64]| {
        let mut evaluation = study.evaluate(&design.point(u));
        if let Some(reliability) = &reliability {
            evaluation = reliability.evaluate(study, evaluation);
        }
        let failures: Vec<String> = evaluation
            .per_scenario
            .iter()
            .filter_map(|r| r.failure.as_ref().map(|f| format!("{}: {f}", r.scenario)))
            .collect();
        if failures.is_empty() {
            Evaluation::success(evaluation.value.objective, evaluation)
        } else {
            Evaluation::failure(penalty, failures.join("; "), evaluation)
        }
    })
    .with_penalty(penalty)?
    .with_log(&log, &hash)?
    .with_progress(|p| {
        observer.observe(&Event::Evaluations {
            requested: p.requested,
            budget,
            best: p.best,
        })
    });
    let dim = design.variable.len();
    let bounds = Bounds::new(vec![0.0; dim], vec![1.0; dim])?;
    let outcome = optimise(&evaluator, &bounds, &unit_options);
    observer.observe(&Event::Finished);
    let outcome = outcome?;
    let best: DesignEvaluation = outcome.best.record;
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
        simulations: evaluator.sum_requested(|r| r.simulations),
        fresh_evaluations: evaluator.fresh_evaluations(),
        history: outcome.history,
        options: options.clone(),
        log,
    })
}
