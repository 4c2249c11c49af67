//! Cost of the bundled robust study, `problems/paper.toml`: its robust optimisation (scenario
//! generation over the ±20 % tolerance box, 10000-30000 rpm and every drop phase, the rounds'
//! designs bounded by the best of their round) from an empty results directory, as `report`
//! runs it first, with the drops it runs, the drops ended early, the seconds of drop
//! simulated and the wall time, printed once; and the robust evaluation of one design over
//! its whole box and both ranges (what each round's verification costs), timed by criterion.
//! After it, the rest of what `report` computes (`study::gather`: the sweep, the optimisation
//! replayed from its log, the analyses of the recommendation), with its drops and wall time,
//! printed once.
//! The drop itself is `benches/drop.rs`.
//!
//! Run with `cargo bench --bench study`; the figures are in docs/robustness.md.

use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use rotordrop::problem::ProblemDoc;
use rotordrop::progress::Quiet;
use rotordrop::study::{self, Study};

/// A fresh study of the bundled problem: its drop cache empty.
fn paper_study() -> Study {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
    Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap()
}

fn study_benches(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let mut study = paper_study();
    study.results_dir = dir.path().to_path_buf();
    let options = study::optimise_options(&study).unwrap();
    let start = Instant::now();
    let report = study::optimize(&study, &options, None, &Quiet).unwrap();
    let wall = start.elapsed().as_secs_f64();
    eprintln!(
        "robust optimisation of paper.toml: {} rounds ({} verified in full), {} designs, {} \
         drops simulated ({} behind the evaluations, {} of them the screens', {} of the rounds' \
         ended early, {} cases skipped), {:.1} s of drop simulated, {wall:.1} s wall on {} \
         threads; worst peak force {:.1} N ({})",
        report.rounds,
        report.verified_rounds,
        report.evaluations,
        report.drops_simulated,
        report.simulations,
        report.screen_simulations,
        report.drops_ended_early,
        report.cases_skipped,
        study.drops.simulated_seconds(),
        rayon::current_num_threads(),
        report.components["force"]
            * f64::from(study.base.catcher_bearing.count)
            * study.base.catcher_bearing.static_load_rating_n,
        if report.feasible {
            "feasible"
        } else {
            "INFEASIBLE"
        }
    );

    // The rest of `report` from here: the sweep, the optimisation replayed, and the analyses
    // of the recommendation. The drop cache counts the robust evaluations' and the speed
    // curves' drops; the sweep, the spin-downs, the nominal checks and the uncertainty samples
    // run uncached.
    let (before, seconds_before) = (study.drops.simulated(), study.drops.simulated_seconds());
    let start = Instant::now();
    study::gather(&study, &Quiet).unwrap();
    eprintln!(
        "the rest of the report of paper.toml (sweep, analyses): {} drops simulated through \
         the drop cache, {:.1} s of drop simulated there, {:.1} s wall on {} threads",
        study.drops.simulated() - before,
        study.drops.simulated_seconds() - seconds_before,
        start.elapsed().as_secs_f64(),
        rayon::current_num_threads(),
    );

    // The design just recommended, so that the bench times what a verification costs today.
    let recommended: Vec<(String, f64)> = report.best.into_iter().collect();
    c.bench_function("robust_evaluation_of_the_recommendation", |b| {
        b.iter_batched(
            paper_study,
            |study| {
                let evaluation = study.evaluate(&recommended);
                (study, evaluation)
            },
            BatchSize::PerIteration,
        )
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).measurement_time(Duration::from_secs(30));
    targets = study_benches
}
criterion_main!(benches);
