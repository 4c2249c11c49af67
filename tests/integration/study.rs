//! The design-study commands on real simulations: determinism over thread counts, resume of an
//! optimisation and of a sweep, shards plus merge, failures as penalties, scenario
//! aggregation, and the paper's study (the optimiser matches or beats its sweep grid).

use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rotordrop::error::StopCause;
use rotordrop::optimise::{Method, OptimiseOptions};
use rotordrop::problem::ProblemDoc;
use rotordrop::progress::{Event, Observer, Quiet};
use rotordrop::study::{self, OptimiseReport, Study};
use rotordrop::sweep::{self, Shard, StoredRow};

const KF: &str = "buffer.stiffness_n_per_m";
const CF: &str = "buffer.damping_n_s_per_m";

/// The study of the problem file at `path` with `--set`-style overrides.
fn study_of(path: &Path, sets: &[&str]) -> Study {
    let mut doc = ProblemDoc::load(path).expect("problem loads");
    for s in sets {
        doc.set_assignment(s).expect("override applies");
    }
    Study::from_doc(doc).expect("study is valid")
}

/// The paper's two-speed study on `problems/paper.toml` ([`common::TWO_SPEEDS`]), with
/// overrides.
fn paper_study(sets: &[&str]) -> Study {
    static DIR: std::sync::OnceLock<tempfile::TempDir> = std::sync::OnceLock::new();
    let dir = DIR.get_or_init(|| tempfile::tempdir().expect("temp dir"));
    study_of(&common::two_speed_paper(dir.path()), sets)
}

/// paper.toml's study on 0.02 s drops: cheap, and still two scenarios.
fn short_paper() -> Study {
    paper_study(&["simulation.duration_s=0.02"])
}

/// The study's own `[optimise]` options with another budget.
fn options(study: &Study, max_evals: usize) -> OptimiseOptions {
    let mut options = study::optimise_options(study).expect("[optimise] is valid");
    options.max_evals = max_evals;
    options
}

fn optimize(study: &Study, options: &OptimiseOptions, log: &Path) -> OptimiseReport {
    study::optimize(study, options, Some(log), &Quiet).expect("optimisation runs")
}

fn in_pool<T: Send>(threads: usize, job: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool builds")
        .install(job)
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

fn design_bits(design: &BTreeMap<String, f64>) -> Vec<(String, u64)> {
    design
        .iter()
        .map(|(k, v)| (k.clone(), v.to_bits()))
        .collect()
}

/// What a resumed run must reproduce bit for bit: best design, objective, history, budget.
fn outcome(report: &OptimiseReport) -> (Vec<(String, u64)>, u64, Vec<u64>, usize) {
    (
        design_bits(&report.best),
        report.objective.to_bits(),
        bits(&report.history),
        report.evaluations,
    )
}

/// The per-scenario results without the wall time, which legitimately differs between runs.
fn per_scenario_without_wall_time(report: &OptimiseReport) -> Vec<serde_json::Value> {
    report
        .per_scenario
        .iter()
        .map(|r| {
            let mut value = serde_json::to_value(r).unwrap();
            if let Some(metrics) = value["metrics"].as_object_mut() {
                metrics.remove("wall_time_s");
                for bearing in metrics
                    .get_mut("bearings")
                    .and_then(|b| b.as_array_mut())
                    .into_iter()
                    .flatten()
                {
                    bearing.as_object_mut().map(|b| b.remove("wall_time_s"));
                }
            }
            value
        })
        .collect()
}

/// The small-sweep problem (see `common::SMALL_SWEEP`) written into `dir`.
fn small_sweep(dir: &Path) -> Study {
    let path = common::extending_paper(dir, "small.toml", common::SMALL_SWEEP);
    study_of(&path, &[])
}

fn sweep_into(study: &Study, out: &Path, shard: Shard) -> study::SweepOutcome {
    study::sweep(study, Some(out), shard, &Quiet).expect("sweep runs")
}

fn rows(path: &Path) -> Vec<StoredRow> {
    sweep::load(path).expect("results load").rows
}

fn shard(index: usize, count: usize) -> Shard {
    Shard::new(index, count, "test").unwrap()
}

#[test]
fn optimisation_and_sweep_are_identical_on_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let study = short_paper();
    let options = options(&study, 12);
    let run = |threads: usize| {
        let log = dir.path().join(format!("opt-{threads}.jsonl"));
        in_pool(threads, || optimize(&study, &options, &log))
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(one.evaluations, 12);
    assert_eq!(outcome(&one), outcome(&two));
    assert_eq!(
        per_scenario_without_wall_time(&one),
        per_scenario_without_wall_time(&two)
    );
    assert_eq!(one.feasible, two.feasible);
    assert_eq!(one.constraints, two.constraints);

    let sweep_study = small_sweep(dir.path());
    let sweep_with = |threads: usize| {
        let out = dir.path().join(format!("sweep-{threads}.csv"));
        let outcome = in_pool(threads, || sweep_into(&sweep_study, &out, Shard::ALL));
        assert_eq!((outcome.cases, outcome.evaluated), (12, 12));
        rows(&out)
    };
    let (one, two) = (sweep_with(1), sweep_with(2));
    assert_eq!(one.len(), 12);
    assert_eq!(one, two);
}

#[test]
fn extended_optimisation_reuses_the_log_and_ends_like_a_fresh_run() {
    // PSO is prefix-consistent: a 6-evaluation run requests the first 6 points of the
    // 12-evaluation one, so extending the budget must reuse all 6.
    let dir = tempfile::tempdir().unwrap();
    let study = short_paper();
    let mut six = options(&study, 6);
    six.method = Method::Pso;
    let twelve = OptimiseOptions {
        max_evals: 12,
        ..six.clone()
    };
    let fresh = optimize(&study, &twelve, &dir.path().join("fresh.jsonl"));
    assert_eq!(fresh.fresh_evaluations, 12);

    let log = dir.path().join("resumed.jsonl");
    let first = optimize(&study, &six, &log);
    assert_eq!((first.evaluations, first.fresh_evaluations), (6, 6));
    let resumed = optimize(&study, &twelve, &log);
    assert_eq!(
        resumed.fresh_evaluations, 6,
        "a logged design simulated again"
    );
    assert_eq!(outcome(&resumed), outcome(&fresh));
}

/// Keeps the header and the first `keep` evaluations of a log, then half of the next line:
/// what a run killed while writing evaluation `keep + 1` leaves.
fn cut_log(log: &Path, keep: usize) {
    let text = std::fs::read_to_string(log).unwrap();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    assert!(lines.len() > keep + 1, "log too short to cut");
    let mut cut: String = lines[..=keep].concat();
    let next = lines[keep + 1];
    cut.push_str(&next[..next.len() / 2]);
    std::fs::write(log, cut).unwrap();
}

#[test]
fn interrupted_optimisation_resumes_to_the_uninterrupted_result() {
    // The paper's own method (global-local): a 12-evaluation run killed after 6 evaluations,
    // in the middle of writing the 7th line.
    let dir = tempfile::tempdir().unwrap();
    let study = short_paper();
    let twelve = options(&study, 12);
    assert_eq!(twelve.method, Method::GlobalThenLocal);
    let fresh = optimize(&study, &twelve, &dir.path().join("fresh.jsonl"));

    let log = dir.path().join("killed.jsonl");
    optimize(&study, &twelve, &log);
    cut_log(&log, 6);
    let resumed = optimize(&study, &twelve, &log);
    assert_eq!(resumed.fresh_evaluations, 6, "12 - 6 logged");
    assert_eq!(outcome(&resumed), outcome(&fresh));
    // The cut line was dropped, not kept half: the log reads back whole.
    let again = optimize(&study, &twelve, &log);
    assert_eq!(again.fresh_evaluations, 0);
    assert_eq!(outcome(&again), outcome(&fresh));
}

#[test]
fn budget_extension_of_a_global_local_run_gives_the_fresh_result() {
    // global-local splits its budget by `global_fraction`, so a 6-evaluation run's path is not
    // a prefix of the 12-evaluation one: extending it may spend a few evaluations more than
    // 12 - 6, but must end exactly where a fresh 12-evaluation run does, and never simulate a
    // logged design again.
    let dir = tempfile::tempdir().unwrap();
    let study = short_paper();
    let fresh = optimize(
        &study,
        &options(&study, 12),
        &dir.path().join("fresh.jsonl"),
    );
    let log = dir.path().join("log.jsonl");
    optimize(&study, &options(&study, 6), &log);
    let resumed = optimize(&study, &options(&study, 12), &log);
    assert_eq!(outcome(&resumed), outcome(&fresh));
    let logged = std::fs::read_to_string(&log).unwrap().lines().count() - 1;
    assert_eq!(
        logged,
        6 + resumed.fresh_evaluations,
        "every log line is a distinct design"
    );
    assert!(
        (6..=12).contains(&resumed.fresh_evaluations),
        "{}",
        resumed.fresh_evaluations
    );
    eprintln!(
        "global-local 6 -> 12 evaluations: {} fresh on resume",
        resumed.fresh_evaluations
    );
}

#[test]
fn sweep_resumes_after_a_shard_and_ends_like_an_uninterrupted_one() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_sweep(dir.path());
    let reference = dir.path().join("reference.csv");
    sweep_into(&study, &reference, Shard::ALL);

    let out = dir.path().join("resumed.csv");
    let half = sweep_into(&study, &out, shard(1, 2));
    assert_eq!((half.shard_cases, half.skipped, half.evaluated), (6, 0, 6));
    let rest = sweep_into(&study, &out, Shard::ALL);
    assert_eq!(
        (rest.cases, rest.shard_cases, rest.skipped, rest.evaluated),
        (12, 12, 6, 6)
    );
    assert_eq!(rows(&out), rows(&reference));
    let nothing = sweep_into(&study, &out, Shard::ALL);
    assert_eq!((nothing.skipped, nothing.evaluated), (12, 0));
}

#[test]
fn three_shards_merge_into_the_unsharded_sweep_and_a_missing_shard_is_listed() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_sweep(dir.path());
    let reference = dir.path().join("reference.csv");
    sweep_into(&study, &reference, Shard::ALL);

    let shards: Vec<PathBuf> = (1..=3)
        .map(|i| {
            let path = dir.path().join(format!("shard-{i}.csv"));
            assert_eq!(sweep_into(&study, &path, shard(i, 3)).evaluated, 4);
            path
        })
        .collect();
    let merged = dir.path().join("merged.csv");
    let summary = study::merge(&shards, &merged, Some(&study)).unwrap();
    assert_eq!((summary.rows, summary.duplicates), (12, 0));
    assert!(summary.missing.is_empty(), "{:?}", summary.missing);
    assert_eq!(rows(&merged), rows(&reference));

    let partial = dir.path().join("partial.csv");
    let err = study::merge(&shards[..2], &partial, Some(&study)).unwrap_err();
    assert_eq!(err.exit_code(), 2, "missing cases are incomplete inputs");
    let message = err.to_string();
    let cases = study::sweep_cases(&study).unwrap();
    let third = shard(3, 3).select(&cases);
    let listed: Vec<String> = third.iter().map(|c| format!("missing: {c}")).collect();
    let lines: Vec<&str> = message.lines().skip(1).map(str::trim).collect();
    assert_eq!(lines, listed, "{message}");
    assert!(
        message.contains("8 rows written") && message.contains("4 cases are missing"),
        "{message}"
    );
    // The partial merge is written all the same, so that it may be repeated as shards end.
    assert_eq!(rows(&partial).len(), 8);
}

#[test]
fn failed_simulation_is_a_finite_penalty_not_an_abort() {
    let dir = tempfile::tempdir().unwrap();
    let path =
        common::extending_paper(dir.path(), "starved.toml", "[simulation]\nmax_steps = 20\n");
    let study = study_of(&path, &[]);
    let penalty = study.objective.failure_penalty;
    assert!(penalty.is_finite());
    let evaluation = study.evaluate(&[(KF.to_string(), 1e6), (CF.to_string(), 2000.0)]);
    assert_eq!(evaluation.value.objective, penalty);
    assert!(!evaluation.value.feasible);
    assert_eq!(evaluation.per_scenario.len(), 2);
    for result in &evaluation.per_scenario {
        let failure = result.failure.as_deref().expect("failure recorded");
        assert!(
            failure.contains("simulation stopped") && failure.contains("max_steps"),
            "{failure}"
        );
        assert!(result.metrics.is_none());
        assert_eq!(result.value.objective, penalty);
        // The cause travels with its numbers, and the sweep row carries its sentence.
        match result.stop {
            Some(StopCause::StepBudget { t, max_steps, h }) => {
                assert_eq!(max_steps, 20);
                assert!(t > 0.0 && h > 0.0, "{t} {h}");
            }
            other => panic!("expected a step-budget stop, got {other:?}"),
        }
        let row = study::SweepRow::new(result);
        assert_eq!(row.failure.as_deref(), Some(failure));
        assert!(row.peak_contact_force_n.is_none() && !row.feasible);
    }

    let report = optimize(&study, &options(&study, 6), &dir.path().join("log.jsonl"));
    assert_eq!(report.evaluations, 6);
    assert_eq!(report.objective, penalty);
    assert!(!report.feasible);
    assert!(report.history.iter().all(|&h| h == penalty));
    assert!(report.per_scenario.iter().all(|r| r.failure.is_some()));
}

fn scenario_study(dir: &Path, scenarios: &str) -> Study {
    let body = format!("[simulation]\nduration_s = 0.02\n{scenarios}");
    study_of(&common::extending_paper(dir, "scenarios.toml", &body), &[])
}

fn relative_close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1e-300)
}

#[test]
fn scenarios_combine_and_aggregate_as_declared() {
    let dir = tempfile::tempdir().unwrap();
    let vary = "[scenarios.vary]\n\"rotor.speed_rpm\" = [20000.0, 30000.0]\n\
                \"contact.friction_dynamic\" = [0.1, 0.2]\n";
    let design = [(KF.to_string(), 1e6), (CF.to_string(), 2000.0)];
    // The base's one-value drop phase list is a setting of every scenario, not compared here.
    let overrides = |study: &Study| -> Vec<Vec<(String, f64)>> {
        study
            .scenarios
            .iter()
            .map(|s| {
                s.overrides
                    .iter()
                    .filter(|(k, _)| k != "amb.drop_phase_deg")
                    .cloned()
                    .collect()
            })
            .collect()
    };
    let pair = |mu: f64, rpm: f64| {
        vec![
            ("contact.friction_dynamic".to_string(), mu),
            ("rotor.speed_rpm".to_string(), rpm),
        ]
    };

    let product = scenario_study(dir.path(), vary);
    assert_eq!(
        overrides(&product),
        [
            pair(0.1, 20000.0),
            pair(0.1, 30000.0),
            pair(0.2, 20000.0),
            pair(0.2, 30000.0)
        ]
    );
    // Each scenario's problem carries its settings.
    let p = product.problem(&design, &product.scenarios[1]).unwrap();
    assert_eq!(
        (p.rotor.speed_rpm, p.contact.friction_dynamic),
        (30000.0, 0.1)
    );
    assert_eq!(p.buffer.stiffness_n_per_m, 1e6);

    // Worst: the max of the per-scenario objectives, each equal to a separate drop's.
    let worst = product.evaluate(&design);
    assert_eq!(worst.simulations, 4);
    let objectives: Vec<f64> = worst
        .per_scenario
        .iter()
        .map(|r| r.value.objective)
        .collect();
    for (result, scenario) in worst.per_scenario.iter().zip(&product.scenarios) {
        let alone = product.run(&design, scenario);
        assert_eq!(result.scenario, scenario.label);
        assert_eq!(result.value, alone.value);
    }
    let distinct: std::collections::HashSet<u64> = objectives.iter().map(|o| o.to_bits()).collect();
    assert!(
        distinct.len() > 1,
        "scenarios should differ: {objectives:?}"
    );
    let max = objectives.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(worst.value.objective, max);
    assert_eq!(
        worst.value.feasible,
        worst.per_scenario.iter().all(|r| r.value.feasible)
    );

    let zip = scenario_study(
        dir.path(),
        &format!("[scenarios]\ncombine = \"zip\"\n{vary}"),
    );
    assert_eq!(overrides(&zip), [pair(0.1, 20000.0), pair(0.2, 30000.0)]);

    // Mean over the same four drops.
    let mean = scenario_study(
        dir.path(),
        &format!("[scenarios]\naggregate = \"mean\"\n{vary}"),
    );
    let value = mean.evaluate(&design);
    let per: Vec<f64> = value
        .per_scenario
        .iter()
        .map(|r| r.value.objective)
        .collect();
    assert_eq!(bits(&per), bits(&objectives), "same drops, same objectives");
    let expected = per.iter().sum::<f64>() / 4.0;
    assert!(relative_close(value.value.objective, expected), "{value:?}");

    // Weighted 3:1 over the paper's two speeds.
    let weighted = scenario_study(
        dir.path(),
        "[scenarios]\naggregate = \"weighted\"\nweights = [3.0, 1.0]\n",
    );
    assert_eq!(weighted.scenarios.len(), 2);
    let value = weighted.evaluate(&design);
    let (a, b) = (
        value.per_scenario[0].value.objective,
        value.per_scenario[1].value.objective,
    );
    assert_ne!(a, b);
    assert!(
        relative_close(value.value.objective, (3.0 * a + b) / 4.0),
        "{} vs {}",
        value.value.objective,
        (3.0 * a + b) / 4.0
    );
}

#[test]
fn drop_phase_can_be_a_scenario() {
    let dir = tempfile::tempdir().unwrap();
    let study = scenario_study(
        dir.path(),
        "[scenarios.vary]\n\"amb.drop_phase_deg\" = [0.0, 90.0]\n\"rotor.speed_rpm\" = [20000.0]\n",
    );
    assert_eq!(study.scenarios.len(), 2);
    let design = [(KF.to_string(), 1e6), (CF.to_string(), 2000.0)];
    let p = study.problem(&design, &study.scenarios[1]).unwrap();
    assert_eq!(p.amb.drop_phase_deg, 90.0);
    let value = study.evaluate(&design);
    let peaks: Vec<f64> = value
        .per_scenario
        .iter()
        .map(|r| {
            r.metrics
                .as_ref()
                .expect("drop succeeds")
                .peak_contact_force_n
        })
        .collect();
    assert_ne!(peaks[0], peaks[1], "the drop phase changes the drop");
}

/// What the optimiser must do: with the paper's own options, it matches or beats the best
/// feasible point of the paper's own 13 x 9 sweep grid (worst case over both speeds).
#[test]
fn paper_optimisation_beats_the_best_feasible_grid_point() {
    let dir = tempfile::tempdir().unwrap();
    let study = paper_study(&[]);
    let out = dir.path().join("grid.csv");
    let swept = sweep_into(&study, &out, Shard::ALL);
    assert_eq!(swept.cases, 13 * 9 * 2);
    let table = sweep::load(&out).unwrap();
    let column = |name: &str| table.header.columns.iter().position(|c| c == name).unwrap();
    let (objective, feasible) = (column("objective"), column("feasible"));

    let mut points: BTreeMap<Vec<u64>, Vec<(f64, bool)>> = BTreeMap::new();
    for row in &table.rows {
        points.entry(bits(&row.values)).or_default().push((
            row.cells[objective].parse().unwrap(),
            row.cells[feasible] == "true",
        ));
    }
    assert_eq!(points.len(), 13 * 9);
    let mut grid_best: Option<(f64, Vec<u64>)> = None;
    let mut feasible_points = 0;
    for (point, scenarios) in &points {
        assert_eq!(scenarios.len(), 2);
        if !scenarios.iter().all(|&(_, ok)| ok) {
            continue;
        }
        feasible_points += 1;
        let worst = scenarios
            .iter()
            .map(|&(o, _)| o)
            .fold(f64::NEG_INFINITY, f64::max);
        if grid_best.as_ref().is_none_or(|(best, _)| worst < *best) {
            grid_best = Some((worst, point.clone()));
        }
    }
    let (grid_best, grid_point) = grid_best.expect("some grid point is feasible at both speeds");
    let grid_point: Vec<f64> = grid_point.into_iter().map(f64::from_bits).collect();

    let options = study::optimise_options(&study).unwrap();
    assert_eq!(
        (options.method, options.max_evals),
        (Method::GlobalThenLocal, 60)
    );
    let report = optimize(&study, &options, &dir.path().join("paper.jsonl"));
    eprintln!(
        "paper study: grid best {grid_best:.6} at K_f {:.4e}, C_f {:.1} ({feasible_points} of \
         117 points feasible); optimiser {:.6} at K_f {:.4e}, C_f {:.1} in {} evaluations",
        grid_point[0],
        grid_point[1],
        report.objective,
        report.best[KF],
        report.best[CF],
        report.evaluations
    );
    assert!(report.evaluations <= 60, "{}", report.evaluations);
    assert!(report.feasible, "{report:?}");
    assert!(
        report.objective <= grid_best,
        "optimiser {} worse than the grid's {grid_best}",
        report.objective
    );
    // The reported objective is the one the design really has.
    let design: Vec<(String, f64)> = report.best.clone().into_iter().collect();
    let check = study.evaluate(&design);
    assert_eq!(check.value.objective, report.objective);
    assert!(check.value.feasible);
}

/// Keeps what a run tells its observer.
#[derive(Default)]
struct Recorder(std::sync::Mutex<Vec<String>>);

impl Observer for Recorder {
    fn observe(&self, event: &Event<'_>) {
        let text = match *event {
            Event::Stage(name) => format!("stage {name}"),
            Event::Cases { done, total } => format!("cases {done}/{total}"),
            Event::Evaluations {
                requested, budget, ..
            } => format!("evaluations {requested}/{budget}"),
            Event::Finished => "finished".to_string(),
        };
        self.0.lock().unwrap().push(text);
    }
}

#[test]
fn sweep_and_optimisation_report_their_progress_to_the_observer() {
    let dir = tempfile::tempdir().unwrap();
    let study = small_sweep(dir.path());
    let recorder = Recorder::default();
    study::sweep(
        &study,
        Some(&dir.path().join("s.csv")),
        Shard::ALL,
        &recorder,
    )
    .unwrap();
    let seen = std::mem::take(&mut *recorder.0.lock().unwrap());
    assert_eq!(seen.first().map(String::as_str), Some("cases 0/12"));
    assert!(seen.contains(&"cases 12/12".to_string()), "{seen:?}");
    assert_eq!(seen.len(), 12 + 2, "{seen:?}");
    assert_eq!(seen.last().map(String::as_str), Some("finished"));

    let study = short_paper();
    let log = dir.path().join("log.jsonl");
    study::optimize(&study, &options(&study, 6), Some(&log), &recorder).unwrap();
    let seen = std::mem::take(&mut *recorder.0.lock().unwrap());
    assert_eq!(seen.last().map(String::as_str), Some("finished"));
    assert!(seen.contains(&"evaluations 6/6".to_string()), "{seen:?}");
    assert!(
        seen[..seen.len() - 1]
            .iter()
            .all(|e| e.starts_with("evaluations ")),
        "{seen:?}"
    );
}

/// A stopped drop says why with its numbers: how deep the contact went against which limit,
/// which step the controller wanted against which floor.
#[test]
fn stopped_drops_carry_their_numbers() {
    let simulate = |sets: &[&str]| {
        let mut doc = ProblemDoc::load(&common::problem_path("paper.toml")).unwrap();
        for s in sets {
            doc.set_assignment(s).unwrap();
        }
        let problem = doc.resolve().unwrap();
        let err = rotordrop::measure::simulate(&problem, false).unwrap_err();
        (problem, err)
    };
    let (problem, err) = simulate(&[
        "simulation.duration_s=0.5",
        "contact.stiffness_n_per_m10_9=1",
    ]);
    match err {
        rotordrop::Error::Simulation(StopCause::Diverged {
            t,
            penetration_m,
            limit_m,
        }) => {
            assert!(
                t > 0.0 && penetration_m > limit_m,
                "{t} {penetration_m} {limit_m}"
            );
            let race = 10.0 * problem.sleeve.race_clearance_m;
            let buffer = 10.0 * problem.buffer.rotor_clearance_m;
            assert!(limit_m == race || limit_m == buffer, "{limit_m}");
        }
        other => panic!("expected divergence, got {other:?}"),
    }
    let (_, err) = simulate(&["simulation.min_step_s=5e-5"]);
    match err {
        rotordrop::Error::Simulation(StopCause::StepCollapsed { t, h, h_min, .. }) => {
            assert_eq!(h_min, 5e-5);
            assert!(h < h_min && t > 0.0, "{t} {h}");
        }
        other => panic!("expected a step collapse, got {other:?}"),
    }
}
