//! Speed of one drop: `problems/paper.toml` (K_f 1e6 N/m, C_f 2000 N s/m, 20000 rpm, 0.1 s)
//! on one thread at the bundled tolerance, and the cost of one right-hand-side evaluation;
//! and the same drop simulated end to end by the planar and by the two-plane model
//! (`problems/two-plane-paper.toml`, the paper's rotor as a symmetric two-plane rotor), side by
//! side, for the cost per simulated second; and the two-plane machine
//! (`problems/two-plane.toml`) beside the flexible one (`problems/flexible.toml`, its modes
//! below the default cutoff retained), each a 0.1 s drop.
//!
//! Run with `cargo bench --bench drop`; the figures are in docs/validation.md.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use rotordrop::integrator::OdeSystem;
use rotordrop::measure::simulate;
use rotordrop::model::DropModel;
use rotordrop::problem::{Problem, ProblemDoc};

fn bundled(file: &str) -> Problem {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("problems")
        .join(file);
    ProblemDoc::load(&path).unwrap().resolve().unwrap()
}

fn paper() -> Problem {
    bundled("paper.toml")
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
        .trace()
        .iter()
        .find(|s| s.race_force > 100.0)
        .expect("the drop reaches the race")
        .y;
    c.bench_function("rhs_in_contact", |b| {
        b.iter(|| model.rhs(0.0, black_box(&state)))
    });
}

fn two_plane_benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("paper_drop_simulated_0.1s");
    for (name, file) in [
        ("planar", "paper.toml"),
        ("two_plane", "two-plane-paper.toml"),
    ] {
        let problem = bundled(file);
        let m = simulate(&problem, false).unwrap().metrics;
        eprintln!(
            "{file}: {} accepted + {} rejected steps, {} RHS evaluations, peak {:.2} N",
            m.steps_accepted, m.steps_rejected, m.rhs_evaluations, m.peak_contact_force_n
        );
        group.bench_function(name, |b| {
            b.iter(|| simulate(black_box(&problem), false).unwrap())
        });
    }
    group.finish();
}

fn flexible_benches(c: &mut Criterion) {
    let mut group = c.benchmark_group("machine_drop_simulated_0.1s");
    for (name, file) in [
        ("two_plane", "two-plane.toml"),
        ("flexible", "flexible.toml"),
    ] {
        let problem = bundled(file);
        let m = simulate(&problem, false).unwrap().metrics;
        eprintln!(
            "{file}: {} accepted + {} rejected steps, {} RHS evaluations, peak {:.2} N",
            m.steps_accepted, m.steps_rejected, m.rhs_evaluations, m.peak_contact_force_n
        );
        group.bench_function(name, |b| {
            b.iter(|| simulate(black_box(&problem), false).unwrap())
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = drop_benches, two_plane_benches, flexible_benches
}
criterion_main!(benches);
