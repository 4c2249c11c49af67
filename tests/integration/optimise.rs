//! The optimisers through the public API: known minima of standard test functions, budgets,
//! determinism across thread counts, the cache, failures, and resuming from the evaluation log.

use std::collections::HashSet;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use rotordrop::optimise::{
    optimise, Bounds, Evaluation, Evaluator, Method, OptimiseOptions, OptimiseOutcome,
};
use rotordrop::{Error, Result};
use serde_json::json;

/// The record each test evaluation carries: free-form JSON.
type Record = serde_json::Value;

const METHODS: [Method; 3] = [Method::Pso, Method::NelderMead, Method::GlobalThenLocal];

/// Wraps a plain objective as the caller's function.
fn plain(f: fn(&[f64]) -> f64) -> impl Fn(&[f64]) -> Evaluation<Record> + Sync {
    move |x| Evaluation::success(f(x), json!({ "x0": x[0] }))
}

/// Minimum 0 at (0.3, -0.2).
fn shifted_sphere(x: &[f64]) -> f64 {
    (x[0] - 0.3).powi(2) + (x[1] + 0.2).powi(2)
}

/// Minimum 0 at (1, 1), at the end of a curved valley.
fn rosenbrock(x: &[f64]) -> f64 {
    (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
}

/// Four minima of 0.
fn himmelblau(x: &[f64]) -> f64 {
    (x[0] * x[0] + x[1] - 11.0).powi(2) + (x[0] + x[1] * x[1] - 7.0).powi(2)
}

const HIMMELBLAU_MINIMA: [[f64; 2]; 4] = [
    [3.0, 2.0],
    [-2.805118, 3.131312],
    [-3.779310, -3.283186],
    [3.584428, -1.848126],
];

/// Three minima of 5/(4π) on x in [-5, 10], y in [0, 15].
fn branin(x: &[f64]) -> f64 {
    let (a, b, c) = (1.0, 5.1 / (4.0 * PI * PI), 5.0 / PI);
    let (r, s, t) = (6.0, 10.0, 1.0 / (8.0 * PI));
    a * (x[1] - b * x[0] * x[0] + c * x[0] - r).powi(2) + s * (1.0 - t) * x[0].cos() + s
}

const BRANIN_MINIMUM: f64 = 0.397_887_357_729_738_2;
const BRANIN_MINIMA: [[f64; 2]; 3] = [[-PI, 12.275], [PI, 2.275], [9.424_78, 2.475]];

/// Minimum 1 on the bound x = 1 of [-1, 1]^2, at (1, 0).
fn beyond_bound(x: &[f64]) -> f64 {
    (x[0] - 2.0).powi(2) + x[1] * x[1]
}

fn square(half: f64) -> Bounds {
    Bounds::new(vec![-half, -half], vec![half, half]).unwrap()
}

fn options(method: Method, max_evals: usize) -> OptimiseOptions {
    OptimiseOptions {
        method,
        seed: 7,
        max_evals,
        ..Default::default()
    }
}

fn run(
    f: fn(&[f64]) -> f64,
    bounds: &Bounds,
    options: &OptimiseOptions,
) -> OptimiseOutcome<Record> {
    optimise(&Evaluator::new(plain(f)), bounds, options).unwrap()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Serialised text distinguishes every bit pattern (including -0.0), so equal text is bitwise
/// equality of the outcomes.
fn fingerprint(outcome: &OptimiseOutcome<Record>) -> String {
    serde_json::to_string(outcome).unwrap()
}

fn temp_log() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("evaluations.jsonl");
    (dir, path)
}

fn log_lines(path: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|line| serde_json::from_str(line).unwrap())
        .collect()
}

#[test]
fn pso_finds_the_shifted_sphere_minimum() {
    let outcome = run(shifted_sphere, &square(1.0), &options(Method::Pso, 300));
    assert!(
        distance(&outcome.best_x, &[0.3, -0.2]) < 1e-2,
        "{outcome:?}"
    );
    assert!(outcome.best.objective < 1e-4, "{outcome:?}");
}

#[test]
fn pso_finds_a_himmelblau_minimum() {
    let outcome = run(himmelblau, &square(5.0), &options(Method::Pso, 400));
    let nearest = HIMMELBLAU_MINIMA
        .iter()
        .map(|m| distance(&outcome.best_x, m))
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 0.05, "{outcome:?}");
    assert!(outcome.best.objective < 1e-2, "{outcome:?}");
}

#[test]
fn nelder_mead_finds_the_rosenbrock_minimum() {
    let outcome = run(rosenbrock, &square(2.0), &options(Method::NelderMead, 400));
    assert!(distance(&outcome.best_x, &[1.0, 1.0]) < 1e-4, "{outcome:?}");
    assert!(outcome.best.objective < 1e-8, "{outcome:?}");
}

#[test]
fn nelder_mead_finds_the_shifted_sphere_minimum_from_a_given_start() {
    let options = OptimiseOptions {
        start: Some(vec![-0.9, 0.9]),
        ..options(Method::NelderMead, 200)
    };
    let outcome = run(shifted_sphere, &square(1.0), &options);
    assert!(
        distance(&outcome.best_x, &[0.3, -0.2]) < 1e-6,
        "{outcome:?}"
    );
}

#[test]
fn global_then_local_finds_the_branin_minimum() {
    let bounds = Bounds::new(vec![-5.0, 0.0], vec![10.0, 15.0]).unwrap();
    let outcome = run(branin, &bounds, &options(Method::GlobalThenLocal, 200));
    assert!(
        outcome.best.objective - BRANIN_MINIMUM < 1e-8,
        "{outcome:?}"
    );
    let nearest = BRANIN_MINIMA
        .iter()
        .map(|m| distance(&outcome.best_x, m))
        .fold(f64::INFINITY, f64::min);
    assert!(nearest < 1e-3, "{outcome:?}");
}

#[test]
fn global_then_local_finds_a_himmelblau_minimum_precisely() {
    let outcome = run(
        himmelblau,
        &square(5.0),
        &options(Method::GlobalThenLocal, 250),
    );
    assert!(outcome.best.objective < 1e-10, "{outcome:?}");
}

#[test]
fn every_method_reaches_a_minimum_on_a_bound() {
    for method in METHODS {
        let outcome = run(beyond_bound, &square(1.0), &options(method, 300));
        assert!(outcome.best.objective - 1.0 < 1e-8, "{method}: {outcome:?}");
        // Exactly on the bound: clamped swarm positions, and the sine transform saturating.
        assert_eq!(outcome.best_x[0], 1.0, "{method}: {outcome:?}");
        assert!(outcome.best_x[1].abs() < 1e-4, "{method}: {outcome:?}");
    }
}

#[test]
fn budget_is_never_exceeded() {
    for method in METHODS {
        for max_evals in [1, 2, 3, 7, 9, 20, 61] {
            let calls = AtomicUsize::new(0);
            let f = |x: &[f64]| {
                calls.fetch_add(1, Ordering::Relaxed);
                Evaluation::success(rosenbrock(x), json!(null))
            };
            let evaluator = Evaluator::new(f);
            let outcome = optimise(&evaluator, &square(2.0), &options(method, max_evals)).unwrap();
            let calls = calls.load(Ordering::Relaxed);
            assert!(
                outcome.evaluations <= max_evals,
                "{method} {max_evals}: {outcome:?}"
            );
            assert!(outcome.evaluations >= 1, "{method} {max_evals}");
            assert_eq!(calls, outcome.evaluations, "{method} {max_evals}");
            assert_eq!(outcome.history.len(), outcome.evaluations);
        }
    }
}

#[test]
fn pso_spends_its_whole_budget() {
    let outcome = run(rosenbrock, &square(2.0), &options(Method::Pso, 61));
    assert_eq!(outcome.evaluations, 61);
}

#[test]
fn same_seed_gives_the_same_outcome_on_one_and_two_threads() {
    let in_pool = |threads, method| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| run(himmelblau, &square(5.0), &options(method, 120)))
    };
    for method in METHODS {
        let one = in_pool(1, method);
        let two = in_pool(2, method);
        assert_eq!(fingerprint(&one), fingerprint(&two), "{method}");
    }
    let other_seed = OptimiseOptions {
        seed: 8,
        ..options(Method::Pso, 120)
    };
    let seven = run(himmelblau, &square(5.0), &options(Method::Pso, 120));
    assert_ne!(
        fingerprint(&seven),
        fingerprint(&run(himmelblau, &square(5.0), &other_seed))
    );
}

#[test]
fn history_is_the_running_best() {
    let outcome = run(
        rosenbrock,
        &square(2.0),
        &options(Method::GlobalThenLocal, 100),
    );
    assert!(outcome.history.windows(2).all(|w| w[1] <= w[0]));
    assert_eq!(outcome.history.last(), Some(&outcome.best.objective));
}

#[test]
fn no_design_point_is_evaluated_twice() {
    let seen = Mutex::new(Vec::new());
    let f = |x: &[f64]| {
        seen.lock()
            .unwrap()
            .push(x.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        Evaluation::success(beyond_bound(x), json!(null))
    };
    let evaluator = Evaluator::new(f);
    // Minimum on a bound: the clamped swarm and the simplex keep asking for the same points.
    let outcome = optimise(
        &evaluator,
        &square(1.0),
        &options(Method::GlobalThenLocal, 300),
    )
    .unwrap();
    let fresh = evaluator.fresh_evaluations();
    drop(evaluator);
    let seen = seen.into_inner().unwrap();
    let distinct: HashSet<_> = seen.iter().collect();
    assert_eq!(distinct.len(), seen.len());
    assert_eq!(seen.len(), outcome.evaluations);
    assert_eq!(fresh, seen.len());
}

#[test]
fn failures_on_part_of_the_domain_leave_a_finite_best_and_are_recorded() {
    let (_dir, path) = temp_log();
    let f = |x: &[f64]| {
        if x[0] < -0.5 {
            Evaluation::success(f64::NAN, json!({ "why": "nan region" }))
        } else if x[1] > 0.5 {
            Evaluation::failure(
                1e9,
                "contact solver failed",
                json!({ "why": "failure region" }),
            )
        } else {
            Evaluation::success(shifted_sphere(x), json!({}))
        }
    };
    let evaluator = Evaluator::new(f)
        .with_penalty(1e10)
        .unwrap()
        .with_log(&path, "failing")
        .unwrap();
    let outcome = optimise(
        &evaluator,
        &square(1.0),
        &options(Method::GlobalThenLocal, 150),
    )
    .unwrap();
    assert!(outcome.best.objective < 1e-8, "{outcome:?}");
    assert_eq!(outcome.best.failed, None);
    assert!(outcome.history.iter().all(|v| v.is_finite()));

    let lines = log_lines(&path);
    assert_eq!(lines.len(), outcome.evaluations);
    let failed = |needle: &str| {
        lines
            .iter()
            .filter(|l| l["failed"].as_str().is_some_and(|f| f.contains(needle)))
            .count()
    };
    assert!(failed("replaced by the penalty") > 0);
    assert!(failed("contact solver failed") > 0);
    for line in &lines {
        assert!(
            line["objective"].as_f64().is_some_and(f64::is_finite),
            "{line}"
        );
    }
}

/// Runs global-then-local on Himmelblau with a log, counting the calls of the function.
fn logged_run(path: &Path, panic_after: Option<usize>) -> (Result<OptimiseOutcome<Record>>, usize) {
    let calls = AtomicUsize::new(0);
    let f = |x: &[f64]| {
        let call = calls.fetch_add(1, Ordering::SeqCst);
        if panic_after.is_some_and(|n| call >= n) {
            panic!("simulated kill");
        }
        // The last number is one serde_json's default parser reads back one ulp off: the
        // outcome of a resumed run must still be bit for bit the original one.
        let objective = himmelblau(x);
        let record = json!({ "x": x, "third": objective / 3.0, "tricky": 2.1406715801922348e-13 });
        Evaluation::success(objective, record)
    };
    let outcome = Evaluator::new(f)
        .with_log(path, "himmelblau-v1")
        .and_then(|evaluator| {
            optimise(
                &evaluator,
                &square(5.0),
                &options(Method::GlobalThenLocal, 150),
            )
        });
    (outcome, calls.load(Ordering::SeqCst))
}

#[test]
fn resume_after_a_truncated_log_replays_and_completes_the_run() {
    let (_dir, path) = temp_log();
    let (uninterrupted, calls) = logged_run(&path, None);
    let uninterrupted = uninterrupted.unwrap();
    assert_eq!(calls, uninterrupted.evaluations);

    // Keep the header, 40 evaluations and half of the 41st, as a kill mid-write would.
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.split_inclusive('\n').collect();
    let mut cut: String = lines[..41].concat();
    cut.push_str(&lines[41][..lines[41].len() / 2]);
    std::fs::write(&path, cut).unwrap();

    let (resumed, calls) = logged_run(&path, None);
    let resumed = resumed.unwrap();
    assert_eq!(fingerprint(&resumed), fingerprint(&uninterrupted));
    assert_eq!(calls, uninterrupted.evaluations - 40);
    assert_eq!(log_lines(&path).len(), uninterrupted.evaluations);

    // A third run finds everything in the log.
    let (again, calls) = logged_run(&path, None);
    assert_eq!(fingerprint(&again.unwrap()), fingerprint(&uninterrupted));
    assert_eq!(calls, 0);
}

#[test]
fn resume_after_a_crash_mid_batch_loses_no_evaluation() {
    let (_dir, reference) = temp_log();
    let uninterrupted = logged_run(&reference, None).0.unwrap();

    let (_dir2, path) = temp_log();
    let crashed = std::panic::catch_unwind(|| logged_run(&path, Some(37)));
    assert!(crashed.is_err());
    let kept = log_lines(&path).len();
    assert_eq!(kept, 37);

    let (resumed, calls) = logged_run(&path, None);
    assert_eq!(fingerprint(&resumed.unwrap()), fingerprint(&uninterrupted));
    assert_eq!(calls + kept, uninterrupted.evaluations);
}

#[test]
fn log_of_another_problem_is_refused_naming_the_file() {
    let (_dir, path) = temp_log();
    logged_run(&path, None).0.unwrap();
    let err = Evaluator::new(plain(himmelblau))
        .with_log(&path, "branin-v1")
        .unwrap_err();
    assert!(matches!(err, Error::Results { .. }), "{err:?}");
    let message = err.to_string();
    assert!(message.contains("evaluations.jsonl"), "{message}");
    assert!(message.contains("himmelblau-v1"), "{message}");
}
