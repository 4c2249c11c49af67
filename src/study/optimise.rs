//! The optimisation of a study: its `[design]` space searched by the optimise engine, every
//! evaluation a typed record in a resumable log, and the summary `optimize --json` prints.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use serde::{Deserialize, Serialize};

use super::evaluate::{DesignEvaluation, ScenarioResult};
use super::robust::cases::Case;
use super::setup::create_parent;
use super::uncertainty::reliability::Reliability;
use super::Study;
use crate::hash::content_hash;
use crate::objective::ObjectiveValue;
use crate::optimise::{generate, local_round, RoundBest, Verified};
use crate::optimise::{
    optimise, Bounds, Evaluation, Evaluator, Incumbent, Method, OptimiseOptions,
};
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
    /// Designs simulated (including those replayed from the log), over every round.
    pub evaluations: usize,
    /// Drops behind those designs (a drop two designs share counted twice), and behind a
    /// robust study's verifications.
    pub simulations: usize,
    /// Designs simulated by this run (the rest came from the log).
    pub fresh_evaluations: usize,
    /// Drops this run simulated: a robust study's each once whichever design or round asked
    /// for it (the rest came from the drop cache or the logs).
    pub drops_simulated: usize,
    /// Drops behind the evaluations that were ended early, their design already proven worse
    /// than the best of its round (branch and bound, docs/robustness.md); never a
    /// verification's.
    pub drops_ended_early: usize,
    /// Cases of the active sets not run at all for the same reason.
    pub cases_skipped: usize,
    /// Optimiser runs: a robust study's rounds of scenario generation, 1 otherwise.
    pub rounds: usize,
    /// Drops behind a robust study's screens: a round's best dropped over its box and ranges
    /// for a fraction ([`crate::study::SCREEN_FRACTION`]) of the duration,
    /// the worst samples refined in full; counted in `simulations` too.
    #[serde(default)]
    pub screen_simulations: usize,
    /// A robust study's rounds whose best was verified in full (the rest were screened
    /// only, their screens finding new cases).
    #[serde(default)]
    pub verified_rounds: usize,
    /// Cases in a robust study's last active set (0 for another study).
    pub active_cases: usize,
    /// Best objective after each evaluation; a robust study's rounds one after the other,
    /// each on its own active set.
    pub history: Vec<f64>,
    /// 1-based evaluation numbers in `history` at which a robust study's later rounds of
    /// scenario generation begin (empty for one round).
    #[serde(default)]
    pub round_starts: Vec<usize>,
    /// The method, seed and budget used.
    pub options: OptimiseOptions,
    /// The evaluation log (a robust study's first round; the later rounds' beside it).
    pub log: PathBuf,
    /// A robust study's nominal optimum, tried against the scenario generation's answer
    /// (absent for another study).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub challenger: Option<Challenger>,
}

/// A robust study's nominal optimum (its nominal twin, [`Study::nominal`], optimised with the
/// same options) evaluated over the full robust set, and taken as the answer when it meets
/// every requirement and scores better than the scenario generation's verified best: a
/// search on the active set can settle in another basin than the one the nominal optimum
/// lies in, and a design at hand that holds everywhere and scores better is the one to build.
#[derive(Debug, Clone, Serialize)]
pub struct Challenger {
    /// The nominal optimum, each variable by its key (SI).
    pub design: BTreeMap<String, f64>,
    /// Its objective over the full robust set; where it is infeasible, the worst of the drops
    /// run before one broke a requirement.
    pub objective: f64,
    /// It meets every hard constraint at every drop of the full robust set.
    pub feasible: bool,
    /// The objective of the scenario generation's verified best.
    pub searched_objective: f64,
    /// The scenario generation's verified best, each variable by its key (SI).
    pub searched: BTreeMap<String, f64>,
    /// The nominal optimum is the answer (`best`): feasible, and better than the searched best.
    pub taken: bool,
    /// Designs the nominal twin's optimisation evaluated.
    pub evaluations: usize,
    /// Drops behind the twin's optimisation and the robust evaluation of its optimum (counted
    /// in the report's `simulations` too).
    pub simulations: usize,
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
        // Nelder-Mead starts from a fixed simplex and draws nothing: a seed given for it alone
        // would be accepted and change nothing.
        if options.method == Method::NelderMead {
            return Err(Error::invalid(
                "--seed",
                "optimise.seed",
                seed,
                "no seed with the method nelder-mead, which is deterministic and draws no \
                 random numbers: leave --seed out, or choose --method pso or global-local, \
                 whose swarm it seeds",
            ));
        }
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
/// `observer` of each batch of evaluations. A robust study (without a reliability target) is
/// optimised by scenario generation ([`optimize_robust`]).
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
    if study.is_robust() && reliability.is_none() {
        return optimize_robust(study, options, &unit_options, log, observer);
    }
    optimize_each(study, (options, &unit_options), reliability, log, observer)
        .map(|(report, _)| report)
}

/// The optimisation of a study whose every design is evaluated in full (not robust, or with a
/// reliability target), with its best design's point in the optimiser's unit cube, by which
/// a logged evaluation of it replays.
fn optimize_each(
    study: &Study,
    (options, unit_options): (&OptimiseOptions, &OptimiseOptions),
    reliability: Option<Reliability>,
    log: Option<&Path>,
    observer: &dyn Observer,
) -> Result<(OptimiseReport, Vec<f64>)> {
    let hash = match &reliability {
        Some(r) => content_hash(&(study.design_hash(), r.hash())),
        None => study.design_hash(),
    };
    let log = log.map_or_else(
        || study.results_path(&hash, "evals.jsonl"),
        Path::to_path_buf,
    );
    let search = search(
        study,
        unit_options,
        &log,
        &hash,
        (observer, 0),
        |design, _| {
            let evaluation = study.evaluate(design);
            match &reliability {
                Some(reliability) => reliability.evaluate(study, evaluation),
                None => evaluation,
            }
        },
    );
    observer.observe(&Event::Finished);
    let search = search?;
    let report = summary(
        search.best,
        Tally {
            evaluations: search.outcome.evaluations,
            simulations: search.simulations,
            fresh_evaluations: search.fresh_evaluations,
            drops_simulated: search.drops_simulated,
            drops_ended_early: search.drops_ended_early,
            cases_skipped: search.cases_skipped,
            rounds: 1,
            ..Tally::default()
        },
        (search.outcome.history, Vec::new()),
        options,
        log,
        None,
    );
    Ok((report, search.outcome.best_x))
}

/// What one optimiser run over a study found, with its counts.
struct Search {
    /// The run's best design, as the run's objective evaluated it.
    best: DesignEvaluation,
    outcome: crate::optimise::OptimiseOutcome<DesignEvaluation>,
    simulations: usize,
    fresh_evaluations: usize,
    drops_simulated: usize,
    drops_ended_early: usize,
    cases_skipped: usize,
}

/// The counts an [`OptimiseReport`] gives.
#[derive(Default)]
struct Tally {
    evaluations: usize,
    simulations: usize,
    fresh_evaluations: usize,
    drops_simulated: usize,
    drops_ended_early: usize,
    cases_skipped: usize,
    rounds: usize,
    screen_simulations: usize,
    verified_rounds: usize,
    active_cases: usize,
}

/// Runs the optimiser of `options` (in the unit cube) on `evaluate`, logged to `log` under
/// `identity`; `evaluate` is given each design with the best objective found before its
/// batch, for a branch and bound.
fn search(
    study: &Study,
    options: &OptimiseOptions,
    log: &Path,
    identity: &str,
    (observer, round): (&dyn Observer, usize),
    evaluate: impl Fn(&[(String, f64)], f64) -> DesignEvaluation + Sync,
) -> Result<Search> {
    create_parent(log)?;
    let design = &study.design;
    let penalty = study.objective.failure_penalty;
    let budget = options.max_evals;
    let drops = AtomicUsize::new(0);
    let incumbent = Incumbent::default();
    let evaluator = Evaluator::new(|u: &[f64]| {
        let evaluation = evaluate(&design.point(u), incumbent.get());
        drops.fetch_add(evaluation.simulations, Ordering::Relaxed);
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
    // The objective is a load ratio plus non-negative penalties.
    .with_least_objective(0.0)
    .with_replay_check(|u, logged: &Evaluation<DesignEvaluation>| {
        logged_disagreement(design, u, logged)
    })
    .with_log(log, identity)?
    .with_incumbent(&incumbent)
    .with_progress(|p| {
        observer.observe(&Event::Evaluations {
            requested: p.requested,
            budget,
            best: p.best,
            round,
        })
    })
    .with_stop(|| observer.should_stop());
    let dim = design.variable.len();
    let bounds = Bounds::new(vec![0.0; dim], vec![1.0; dim])?;
    let outcome = optimise(&evaluator, &bounds, options)?;
    Ok(Search {
        best: outcome.best.record.clone(),
        simulations: evaluator.sum_requested(|r| r.simulations),
        drops_ended_early: evaluator.sum_requested(|r| r.drops_ended_early),
        cases_skipped: evaluator.sum_requested(|r| r.cases_skipped),
        fresh_evaluations: evaluator.fresh_evaluations(),
        drops_simulated: drops.load(Ordering::Relaxed),
        outcome,
    })
}

/// Why a logged evaluation cannot be this study's: its point outside the unit cube of the
/// design, or its record naming another design or objective than the line's own numbers, which
/// the optimiser replays (the report shows the record).
fn logged_disagreement(
    design: &super::design::DesignSpace,
    u: &[f64],
    logged: &Evaluation<DesignEvaluation>,
) -> Option<String> {
    if u.len() != design.variable.len() || !u.iter().all(|v| (0.0..=1.0).contains(v)) {
        return Some(format!(
            "its point {u:?} is not in this design's space ({} variables, each scaled to 0..1)",
            design.variable.len()
        ));
    }
    let record = &logged.record;
    let same_design = design.point(u).iter().all(|(key, value)| {
        record
            .design
            .get(key)
            .is_some_and(|v| v.to_bits() == value.to_bits())
    }) && record.design.len() == u.len();
    if !same_design {
        return Some("its record's design differs from its point `x`".into());
    }
    if logged.failed.is_none() && record.value.objective.to_bits() != logged.objective.to_bits() {
        return Some(format!(
            "its record's objective {} differs from its objective",
            record.value.objective
        ));
    }
    None
}

/// The report of `best` with the run's counts.
fn summary(
    best: DesignEvaluation,
    tally: Tally,
    (history, round_starts): (Vec<f64>, Vec<usize>),
    options: &OptimiseOptions,
    log: PathBuf,
    challenger: Option<Challenger>,
) -> OptimiseReport {
    let ObjectiveValue {
        objective,
        components,
        constraints,
        feasible,
    } = best.value;
    OptimiseReport {
        best: best.design,
        objective,
        components,
        constraints,
        feasible,
        per_scenario: best.per_scenario,
        evaluations: tally.evaluations,
        simulations: tally.simulations,
        fresh_evaluations: tally.fresh_evaluations,
        drops_simulated: tally.drops_simulated,
        drops_ended_early: tally.drops_ended_early,
        cases_skipped: tally.cases_skipped,
        rounds: tally.rounds,
        screen_simulations: tally.screen_simulations,
        verified_rounds: tally.verified_rounds,
        active_cases: tally.active_cases,
        history,
        round_starts,
        options: options.clone(),
        log,
        challenger,
    }
}

/// Robust optimisation by scenario generation ([`generate`], docs/robustness.md): the
/// optimiser runs against an active set of cases (box point, listed scenario, range point),
/// first every box point at the ranges' ends; its best design is screened over the full
/// robust evaluation with short drops ([`Study::screening`]), the worst samples refined in
/// full, and verified in full only once the screen brings no case that changes its verdict;
/// the deciding cases join the set, and later rounds run Nelder-Mead from the last best with
/// the local share of the budget and a smaller simplex ([`local_round`]). The answer is
/// always a fully verified design. Each round has its own log, named by the study and its
/// active set, and the screens and verifications theirs, so an interrupted run replays every
/// finished round and resumes.
fn optimize_robust(
    study: &Study,
    options: &OptimiseOptions,
    unit_options: &OptimiseOptions,
    log: Option<&Path>,
    observer: &dyn Observer,
) -> Result<OptimiseReport> {
    let drops_before = study.drops.simulated();
    let mut logs = Vec::new();
    let mut history = Vec::new();
    let mut round_starts = Vec::new();
    let mut tally = Tally::default();
    // The three closures count drops; the screens' and the verifications' go through atomics,
    // which the nominal twin's optimisation beside them leaves alone.
    let screening_drops = AtomicUsize::new(0);
    let verifying = AtomicUsize::new(0);
    let verified_rounds = AtomicUsize::new(0);
    // The verifications and the screens are logged too, so that a resumed or repeated run
    // replays them.
    let verifier = robust_evaluator(study, study, log, "verified")?;
    let screening = study.screening();
    let screener = match &screening {
        Some(twin) => Some(robust_evaluator(study, twin, log, "screened")?),
        None => None,
    };
    // The nominal twin's optimisation (the challenger's, below) runs beside the scenario
    // generation, whose verifications and screens leave cores idle; its progress is not shown
    // over the generation's.
    let twin = study.nominal();
    let twin_options = OptimiseOptions {
        start: unit_start(&twin, options)?,
        ..options.clone()
    };
    let (generated, nominal) = rayon::join(
        || {
            let generated = generate(
                study.starting_cases(),
                |round, cases: &[Case], start| {
                    let identity = content_hash(&(study.design_hash(), cases));
                    let path = match log {
                        Some(path) if round == 1 => path.to_path_buf(),
                        Some(path) => path.with_extension(format!("round{round}.jsonl")),
                        None => study.results_path(&identity, "evals.jsonl"),
                    };
                    let round_options = match start {
                        None => unit_options.clone(),
                        Some(x) => local_round(unit_options, x, local_budget(options)),
                    };
                    // A design proven worse than the round's best so far by one drop is not run
                    // further: the round's best, which the verification takes, is exact.
                    let search = search(
                        study,
                        &round_options,
                        &path,
                        &identity,
                        (observer, round),
                        |d, best| study.evaluate_cases(d, cases, Some(best)),
                    )?;
                    logs.push(path);
                    tally.active_cases = cases.len();
                    tally.evaluations += search.outcome.evaluations;
                    tally.fresh_evaluations += search.fresh_evaluations;
                    tally.simulations += search.simulations;
                    tally.drops_ended_early += search.drops_ended_early;
                    tally.cases_skipped += search.cases_skipped;
                    if round > 1 {
                        round_starts.push(history.len() + 1);
                    }
                    history.extend(search.outcome.history);
                    Ok(RoundBest {
                        x: search.outcome.best_x,
                        objective: search.outcome.best.objective,
                    })
                },
                |found| {
                    let Some(screener) = &screener else {
                        return Ok(None);
                    };
                    evaluate_over_all(screener, &found.x, &screening_drops).map(Some)
                },
                |found| {
                    verified_rounds.fetch_add(1, Ordering::Relaxed);
                    evaluate_over_all(&verifier, &found.x, &verifying)
                },
            );
            observer.observe(&Event::Finished);
            generated
        },
        || {
            optimize_each(
                &twin,
                (options, &twin_options),
                None,
                None,
                &Silenced(observer),
            )
        },
    );
    let generated = generated?;
    let (best, challenger) = challenge(&verifier, generated.best.record, nominal?)?;
    tally.rounds = generated.rounds;
    let (screens, verifications) = (screening_drops.into_inner(), verifying.into_inner());
    tally.simulations += verifications + screens + challenger.simulations;
    tally.screen_simulations = screens;
    tally.verified_rounds = verified_rounds.into_inner();
    tally.drops_simulated = study.drops.simulated() - drops_before;
    Ok(summary(
        best,
        tally,
        (history, round_starts),
        options,
        logs.swap_remove(0),
        Some(challenger),
    ))
}

/// Passes on a caller's request to stop and none of a run's events: for a run beside another
/// whose progress is shown.
struct Silenced<'a>(&'a dyn Observer);

impl Observer for Silenced<'_> {
    fn observe(&self, _: &Event<'_>) {}

    fn should_stop(&self) -> bool {
        self.0.should_stop()
    }
}

/// The answer of a robust study's optimisation: the scenario generation's verified best
/// `searched`, or the nominal optimum (the nominal twin's optimisation `nominal`, with its
/// point in the unit cube) when it does better over the full robust set ([`Challenger`]).
/// The twin's optimisation has its own log and the nominal optimum's evaluation goes to the
/// `verifier`'s, so that a later run replays both without a drop.
fn challenge(
    verifier: &Evaluator<'_, RobustFunction<'_>, Verification>,
    searched: DesignEvaluation,
    (nominal, x): (OptimiseReport, Vec<f64>),
) -> Result<(DesignEvaluation, Challenger)> {
    let drops = AtomicUsize::new(0);
    let evaluation = evaluate_over_all(verifier, &x, &drops)?.record;
    // Only a feasible evaluation ran every drop: an infeasible one's objective is a bound.
    let taken = evaluation.value.feasible && evaluation.value.objective < searched.value.objective;
    let challenger = Challenger {
        design: evaluation.design.clone(),
        objective: evaluation.value.objective,
        feasible: evaluation.value.feasible,
        searched_objective: searched.value.objective,
        searched: searched.design.clone(),
        taken,
        evaluations: nominal.evaluations,
        simulations: nominal.simulations + drops.into_inner(),
    };
    Ok((if taken { evaluation } else { searched }, challenger))
}

/// The design `x` evaluated over the full robust set by `evaluator` (a screen's or a
/// verification's), its drops added to `drops`: its verdict, deciding cases and evaluation.
fn evaluate_over_all(
    evaluator: &Evaluator<'_, RobustFunction<'_>, Verification>,
    x: &[f64],
    drops: &AtomicUsize,
) -> Result<Verified<Case, DesignEvaluation>> {
    let mut done = evaluator.evaluate_batch(&[x.to_vec()])?;
    let Verification {
        evaluation,
        deciding,
    } = done.remove(0).record;
    drops.fetch_add(evaluation.simulations, Ordering::Relaxed);
    Ok(Verified {
        objective: evaluation.value.objective,
        feasible: evaluation.value.feasible,
        deciding,
        record: evaluation,
    })
}

/// The function of a [`robust_evaluator`]: a design's evaluation over the full robust set.
type RobustFunction<'a> = Box<dyn Fn(&[f64]) -> Evaluation<Verification> + Sync + 'a>;

/// The logged evaluator of designs over the full robust set of `study`, its coarse samples
/// dropped by `coarse_from` (`study` itself, or its screening twin), named `kind` (the log
/// beside `log`, or in the results directory, by the study and `kind`): each design's
/// evaluation and the cases that decided it.
fn robust_evaluator<'a>(
    study: &'a Study,
    coarse_from: &'a Study,
    log: Option<&Path>,
    kind: &str,
) -> Result<Evaluator<'a, RobustFunction<'a>, Verification>> {
    // The screen's drops are its twin's, whose hash holds their cut duration.
    let identity = content_hash(&(coarse_from.design_hash(), kind));
    let extension = format!("{kind}.jsonl");
    let path = match log {
        Some(path) => path.with_extension(&extension),
        None => study.results_path(&identity, &extension),
    };
    create_parent(&path)?;
    Evaluator::new(Box::new(move |x: &[f64]| {
        let design = study.design.point(x);
        let drops = study.robust_drops_with(&design, coarse_from);
        let evaluation = study.summarise(&design, &drops);
        let objective = evaluation.value.objective;
        let deciding = study.deciding_cases(&drops);
        Evaluation::success(
            objective,
            Verification {
                evaluation,
                deciding,
            },
        )
    }) as RobustFunction<'a>)
    .with_penalty(study.objective.failure_penalty)?
    .with_least_objective(0.0)
    .with_log(&path, &identity)
}

/// A design's full robust evaluation and the cases that decided it, as the verification log
/// keeps them.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Verification {
    evaluation: DesignEvaluation,
    deciding: Vec<Case>,
}

/// The budget of a scenario-generation round after the first: the local share of
/// global-local (and of a swarm's budget), all of a Nelder-Mead's.
fn local_budget(options: &OptimiseOptions) -> usize {
    match options.method {
        Method::NelderMead => options.max_evals,
        Method::Pso | Method::GlobalThenLocal => {
            let global = (options.max_evals as f64 * options.global_fraction).round() as usize;
            options.max_evals.saturating_sub(global).max(1)
        }
    }
}
