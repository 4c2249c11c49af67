//! Speed of one drop: `problems/paper.toml` (K_f 1e6 N/m, C_f 2000 N s/m, 20000 rpm, 0.1 s)
//! on one thread at the bundled tolerance, and the cost of one right-hand-side evaluation.
//!
//! Run with `cargo bench --bench drop`; the figures are in docs/validation.md.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use rotordrop::integrator::OdeSystem;
use rotordrop::measure::simulate;
use rotordrop::model::DropModel;
use rotordrop::problem::{Problem, ProblemDoc};

fn paper() -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
    ProblemDoc::load(&path).unwrap().resolve().unwrap()
}

fn drop_benches(c: &mut Criterion) {
    let problem = paper();
    let once = simulate(&problem, true).unwrap();
    let m = &once.metrics;
    eprintln!(
        "paper.toml drop: {} accepted + {} rejected steps, {} RHS evaluations, peak {:.2} N",
        m.steps_accepted, m.steps_rejected, m.rhs_evaluations, m.peak_contact_force_n
    );
    c.bench_function("drop_paper_fig5b_0.1s", |b| {
        b.iter(|| simulate(black_box(&problem), false).unwrap())
    });

    // A state in contact (mid-drop), so that both contact laws and the ball sum are active.
    let model = DropModel::new(&problem);
    let state = once
        .trace
        .iter()
        .find(|s| s.race_force > 100.0)
        .expect("the drop reaches the race")
        .y;
    c.bench_function("rhs_in_contact", |b| {
        b.iter(|| model.rhs(0.0, black_box(&state)))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = drop_benches
}
criterion_main!(benches);
