//! Speed of one drop: `problems/paper.toml` (K_f 1e6 N/m, C_f 2000 N s/m, 20000 rpm, 0.1 s)
//! on one thread at the bundled tolerance, and the cost of one right-hand-side evaluation;
//! and the same drop integrated by the planar and by the two-plane model (the paper's rotor
//! as a symmetric two-plane rotor), side by side, for the cost per simulated second.
//!
//! Run with `cargo bench --bench drop`; the figures are in docs/validation.md.

use std::hint::black_box;
use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use rotordrop::integrator::{integrate, OdeSystem};
use rotordrop::model::levitated::SteadyState;
use rotordrop::model::two_plane::levitated::LevitatedTwoPlane;
use rotordrop::model::two_plane::{self, TwoPlaneModel};
use rotordrop::model::{state_kind, DropModel};
use rotordrop::problem::{Problem, ProblemDoc, TwoPlane};
use rotordrop::simulation::{initial_state, simulate, step_limits, tolerances};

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

fn two_plane_benches(c: &mut Criterion) {
    let problem = paper();
    let sim = &problem.simulation;
    let duration = sim.duration_s;
    let planar = DropModel::new(&problem);
    let y0 = initial_state(&problem, &SteadyState::of(&problem));
    let machine = TwoPlane::symmetric(&problem, 0.1, 0.0667);
    let two = TwoPlaneModel::new(&machine, &problem.model);
    let y0_two = LevitatedTwoPlane::new(&machine, &problem.model)
        .steady_state()
        .initial_state(0.0);
    let mut group = c.benchmark_group("paper_drop_integration_0.1s");
    group.bench_function("planar", |b| {
        let tol = tolerances(sim, state_kind);
        b.iter(|| {
            integrate(&planar, 0.0, y0, duration, step_limits(sim), &tol, |_| {
                Ok(())
            })
            .unwrap()
        })
    });
    group.bench_function("two_plane", |b| {
        let tol = tolerances(sim, two_plane::state_kind);
        b.iter(|| {
            integrate(&two, 0.0, y0_two, duration, step_limits(sim), &tol, |_| {
                Ok(())
            })
            .unwrap()
        })
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = drop_benches, two_plane_benches
}
criterion_main!(benches);
