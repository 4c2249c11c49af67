//! Throughput of the design study on `problems/paper.toml`: drops per second of a sweep-like
//! batch (16 feasible designs x the 2 speeds, full 0.1 s drops, `Study::run` under `par_iter`)
//! on 1 and 2 rayon threads, and the wall time of the default optimisation (global-local,
//! 60 evaluations).
//!
//! Run with `cargo bench --bench sweep`; the figures are printed once before criterion runs.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use rayon::prelude::*;
use rotordrop::problem::{ProblemDoc, Scenario};
use rotordrop::progress::Quiet;
use rotordrop::study::{self, ScenarioResult, Study};

fn paper_study() -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
    Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap()
}

/// 4 K_f (log, 3e5 - 5e6 N/m) x 4 C_f (1000 - 8000 N s/m): drops that all succeed, nearly all
/// feasible (the count is printed): the region an optimiser or a sweep spends its time in.
fn designs() -> Vec<Vec<(String, f64)>> {
    let stiffness = [3.0e5, 7.6e5, 1.95e6, 5.0e6];
    let damping = [1000.0, 3300.0, 5700.0, 8000.0];
    stiffness
        .iter()
        .flat_map(|&k| {
            damping.iter().map(move |&c| {
                vec![
                    ("buffer.stiffness_n_per_m".to_string(), k),
                    ("buffer.damping_n_s_per_m".to_string(), c),
                ]
            })
        })
        .collect()
}

/// Every design under every scenario, in parallel on the current pool.
fn run_all(study: &Study, jobs: &[(Vec<(String, f64)>, &Scenario)]) -> Vec<ScenarioResult> {
    jobs.par_iter()
        .map(|(design, scenario)| study.run(design, scenario))
        .collect()
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

fn sweep_benches(c: &mut Criterion) {
    let study = paper_study();
    let designs = designs();
    let jobs: Vec<(Vec<(String, f64)>, &Scenario)> = designs
        .iter()
        .flat_map(|d| study.scenarios.iter().map(move |s| (d.clone(), s)))
        .collect();
    let drops = jobs.len();
    let (one, two) = (pool(1), pool(2));

    let timed = |pool: &rayon::ThreadPool| {
        let start = Instant::now();
        let results = pool.install(|| run_all(&study, &jobs));
        let elapsed = start.elapsed().as_secs_f64();
        let failed = results.iter().filter(|r| r.failure.is_some()).count();
        let infeasible = results.iter().filter(|r| !r.value.feasible).count();
        assert_eq!(failed, 0, "a benchmark drop failed");
        (elapsed, infeasible)
    };
    let (t1, infeasible) = timed(&one);
    let (t2, _) = timed(&two);
    eprintln!(
        "sweep of {drops} drops (paper.toml, 0.1 s, {} designs x {} speeds, {infeasible} \
         infeasible): 1 thread {:.1} drops/s ({t1:.3} s), 2 threads {:.1} drops/s ({t2:.3} s), \
         speed-up {:.2}",
        designs.len(),
        study.scenarios.len(),
        drops as f64 / t1,
        drops as f64 / t2,
        t1 / t2
    );

    c.bench_function("sweep_1_thread", |b| {
        b.iter(|| one.install(|| run_all(black_box(&study), &jobs)))
    });
    c.bench_function("sweep_2_threads", |b| {
        b.iter(|| two.install(|| run_all(black_box(&study), &jobs)))
    });
}

fn optimise_bench(c: &mut Criterion) {
    let study = paper_study();
    let options = study::optimise_options(&study).unwrap();
    let optimise = |dir: &tempfile::TempDir| {
        study::optimize(
            &study,
            &options,
            Some(&dir.path().join("log.jsonl")),
            &Quiet,
        )
        .unwrap()
    };
    let dir = tempfile::tempdir().unwrap();
    let start = Instant::now();
    let report = optimise(&dir);
    eprintln!(
        "optimise paper.toml ({}, seed {}, max {}): {} evaluations, {} drops, {:.3} s, \
         objective {:.6} ({})",
        options.method,
        options.seed,
        options.max_evals,
        report.evaluations,
        report.simulations,
        start.elapsed().as_secs_f64(),
        report.objective,
        if report.feasible {
            "feasible"
        } else {
            "INFEASIBLE"
        }
    );
    c.bench_function("optimise_paper_default", |b| {
        b.iter_batched(
            || tempfile::tempdir().unwrap(),
            |dir| {
                // Returning the dir keeps its removal out of the timed part.
                let report = optimise(&dir);
                (dir, report)
            },
            BatchSize::PerIteration,
        )
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(10));
    targets = sweep_benches, optimise_bench
}
criterion_main!(benches);
