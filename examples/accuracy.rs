//! Accuracy of the bundled tolerances over the paper's design grid (13 K_f x 9 C_f x 2
//! speeds): every drop at the bundled `[simulation]` tolerances, at all tolerances 10x
//! tighter and at all 100x tighter, and how far the bundled result lies from the 100x one.
//!
//! Run with `cargo run --release --example accuracy [-- OPTIONS]`:
//! - `--set section.key=value` applies to every run (e.g. an integrator option);
//! - `--bench-old section.key=value` (repeatable) also times the bundled drop with these
//!   overrides against the bundled drop as it is, interleaved, and prints both;
//! - `--grid reduced` runs only the hard designs (for a quick look).
//!
//! A design is well-conditioned when it has no pre-drop contact and its 10x and 100x tighter
//! results agree within 0.2 % on the peak CB force and have the same whirl class: then the
//! 100x result is a converged reference for the bundled one. The figures are in
//! docs/accuracy.md.

use std::path::Path;
use std::time::Instant;

use rayon::prelude::*;
use rotordrop::measure::simulate;
use rotordrop::metrics::Metrics;
use rotordrop::problem::ProblemDoc;

/// How far the 10x and 100x results may differ for the 100x one to count as converged.
const CONVERGED: f64 = 2e-3;
/// The accuracy the bundled tolerances must deliver.
const TARGET: f64 = 1e-2;

/// One design of the grid.
#[derive(Debug, Clone, Copy)]
struct Design {
    stiffness: f64,
    damping: f64,
    rpm: f64,
}

impl Design {
    fn label(&self) -> String {
        format!(
            "K_f {:.3e} N/m, C_f {:.0} N s/m, {:.0} rpm",
            self.stiffness, self.damping, self.rpm
        )
    }
}

/// The paper's grid, or the hard designs only.
fn designs(reduced: bool) -> Vec<Design> {
    let mut out = Vec::new();
    for rpm in [20000.0, 30000.0] {
        for i in 0..13 {
            for j in 0..9 {
                let stiffness = 10f64.powf(4.0 + 4.0 * f64::from(i) / 12.0);
                let damping = 1250.0 * f64::from(j);
                out.push(Design {
                    stiffness,
                    damping,
                    rpm,
                });
            }
        }
    }
    if reduced {
        // K_f 1e5 and 4.64e7 at C_f 10000 and 30000 rpm were the worst misses; K_f 1e6 C_f
        // 2000 is the bundled design's neighbour.
        out.retain(|d| {
            d.rpm == 30000.0
                && d.damping == 10000.0
                && [1e5, 4.6416e7, 1e6]
                    .iter()
                    .any(|k| (d.stiffness / k - 1.0).abs() < 1e-3)
        });
    }
    out
}

/// The document of the bundled problem with the common overrides.
fn base_doc(sets: &[String]) -> ProblemDoc {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
    let mut doc = ProblemDoc::load(&path).expect("bundled problem loads");
    for s in sets {
        doc.set_assignment(s).expect("valid --set");
    }
    doc
}

/// The drop of `design` with every tolerance of `doc` multiplied by `scale`, with the
/// accuracy guard on or off.
fn run(doc: &ProblemDoc, design: Design, scale: f64, guard: bool) -> Metrics {
    let mut doc = doc.clone();
    if !guard {
        doc.set_assignment("simulation.accuracy_guard=off").unwrap();
    }
    for (key, value) in [
        ("buffer.stiffness_n_per_m", design.stiffness),
        ("buffer.damping_n_s_per_m", design.damping),
        ("rotor.speed_rpm", design.rpm),
    ] {
        doc.set_f64(key, value, "accuracy").unwrap();
    }
    // The step floor scales with the tolerances, as in the accuracy guard's re-runs: the
    // tightest runs take steps below the bundled floor in the stiffest contacts.
    let mut problem = doc.resolve().expect("valid problem");
    problem.simulation = problem.simulation.scaled(scale);
    simulate(&problem, false)
        .unwrap_or_else(|e| panic!("{}: {e}", design.label()))
        .metrics
}

fn relative(a: f64, reference: f64) -> f64 {
    (a - reference).abs() / reference.abs().max(f64::MIN_POSITIVE)
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    let i = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted[i]
}

/// Times the bundled drop with `old` overrides and with none, interleaved `rounds` times.
fn bench(sets: &[String], old: &[String], rounds: usize) {
    let new_problem = base_doc(sets).resolve().expect("valid problem");
    let mut old_sets = sets.to_vec();
    old_sets.extend_from_slice(old);
    let old_problem = base_doc(&old_sets).resolve().expect("valid problem");
    let mut times = [Vec::new(), Vec::new()];
    let mut last = [None, None];
    for _ in 0..rounds {
        for (k, problem) in [&old_problem, &new_problem].into_iter().enumerate() {
            let started = Instant::now();
            let m = simulate(problem, false).expect("bundled drop runs").metrics;
            times[k].push(started.elapsed().as_secs_f64());
            last[k] = Some(m);
        }
    }
    for (k, name) in ["old", "new"].into_iter().enumerate() {
        times[k].sort_by(f64::total_cmp);
        let m = last[k].as_ref().unwrap();
        println!(
            "bundled drop, {name}: median {:.2} ms (min {:.2} ms) over {rounds} runs, {} RHS, peak {:.3} N",
            quantile(&times[k], 0.5) * 1e3,
            times[k][0] * 1e3,
            m.rhs_evaluations,
            m.peak_contact_force_n
        );
    }
    println!(
        "bundled drop time new / old: {:.3} (median)",
        quantile(&times[1], 0.5) / quantile(&times[0], 0.5)
    );
}

/// The figures of one set of runs at the bundled tolerances against the references.
fn report(
    name: &str,
    designs: &[Design],
    runs: &[&Metrics],
    tight10: &[&Metrics],
    tight100: &[&Metrics],
) {
    let mut errors = Vec::new();
    let mut misses = Vec::new();
    // Uncertain drops among those with pre-drop contact, unsettled and well-conditioned.
    let mut uncertain = [0; 3];
    let (mut excluded_contact, mut excluded_unsettled) = (0, 0);
    for (i, d) in designs.iter().enumerate() {
        let (bundled, t10, t100) = (runs[i], tight10[i], tight100[i]);
        let flagged = usize::from(bundled.numerically_uncertain);
        if bundled.pre_drop_contact {
            excluded_contact += 1;
            uncertain[0] += flagged;
            continue;
        }
        if relative(t10.peak_contact_force_n, t100.peak_contact_force_n) > CONVERGED
            || t10.whirl_class != t100.whirl_class
        {
            excluded_unsettled += 1;
            uncertain[1] += flagged;
            continue;
        }
        uncertain[2] += flagged;
        let error = relative(bundled.peak_contact_force_n, t100.peak_contact_force_n);
        errors.push((error, *d));
        if error > TARGET || bundled.whirl_class != t100.whirl_class {
            misses.push(format!(
                "{name} miss: {}: {:.2} N {} ({:+.2} rev, contact {:.3}), 100x {:.2} N {} \
                 ({:+.2} rev, contact {:.3}), error {:.3} %",
                d.label(),
                bundled.peak_contact_force_n,
                bundled.whirl_class.as_str(),
                bundled.whirl_revolutions,
                bundled.whirl_window_contact_fraction,
                t100.peak_contact_force_n,
                t100.whirl_class.as_str(),
                t100.whirl_revolutions,
                t100.whirl_window_contact_fraction,
                error * 100.0
            ));
        }
    }
    for m in &misses {
        println!("{m}");
    }
    errors.sort_by(|a, b| a.0.total_cmp(&b.0));
    let sorted: Vec<f64> = errors.iter().map(|e| e.0).collect();
    let n = errors.len();
    println!(
        "{name}: {} designs ({excluded_contact} with pre-drop contact, {excluded_unsettled} \
         unsettled left out), {n} well-conditioned; numerically_uncertain: {} with pre-drop \
         contact, {} unsettled, {} well-conditioned",
        designs.len(),
        uncertain[0],
        uncertain[1],
        uncertain[2],
    );
    if let Some(&(worst, worst_design)) = errors.last() {
        println!(
            "{name}: within 1 % of the 100x result with the same whirl class: {}/{n}",
            n - misses.len(),
        );
        println!(
            "{name}: peak force error median {:.4} %, 90 % {:.4} %, max {:.4} % ({})",
            quantile(&sorted, 0.5) * 100.0,
            quantile(&sorted, 0.9) * 100.0,
            worst * 100.0,
            worst_design.label()
        );
    }
    let rhs: u64 = runs.iter().map(|m| m.rhs_evaluations).sum();
    let wall: f64 = runs.iter().map(|m| m.wall_time_s).sum();
    println!("{name}: {rhs} RHS evaluations, {wall:.2} s integration over the grid");
}

fn main() {
    let mut sets = Vec::new();
    let mut old = Vec::new();
    let mut reduced = false;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--set" => sets.push(args.next().expect("--set needs section.key=value")),
            "--bench-old" => old.push(args.next().expect("--bench-old needs section.key=value")),
            "--grid" => reduced = args.next().as_deref() == Some("reduced"),
            other => panic!("unknown argument {other}"),
        }
    }
    let doc = base_doc(&sets);
    let designs = designs(reduced);
    let started = Instant::now();
    // The bundled tolerances with the guard as configured, then without it (the old
    // behaviour), then the references 10x and 100x tighter without it.
    let results: Vec<[Metrics; 4]> = designs
        .par_iter()
        .map(|&d| {
            [
                run(&doc, d, 1.0, true),
                run(&doc, d, 1.0, false),
                run(&doc, d, 0.1, false),
                run(&doc, d, 0.01, false),
            ]
        })
        .collect();
    eprintln!(
        "{} designs x 4 runs in {:.1} s",
        designs.len(),
        started.elapsed().as_secs_f64()
    );
    let column = |k: usize| results.iter().map(|r| &r[k]).collect::<Vec<_>>();
    let (guarded, unguarded, t10, t100) = (column(0), column(1), column(2), column(3));
    report("unguarded", &designs, &unguarded, &t10, &t100);
    report("guarded", &designs, &guarded, &t10, &t100);
    let total = |runs: &[&Metrics]| {
        (
            runs.iter().map(|m| m.rhs_evaluations).sum::<u64>() as f64,
            runs.iter().map(|m| m.wall_time_s).sum::<f64>(),
        )
    };
    let base = total(&unguarded);
    let rerun = guarded
        .iter()
        .zip(&unguarded)
        .filter(|(g, u)| g.rhs_evaluations > u.rhs_evaluations)
        .count();
    println!("the guard re-ran {rerun} of {} drops", designs.len());
    for (name, runs) in [
        ("guarded", &guarded),
        ("10x tighter", &t10),
        ("100x tighter", &t100),
    ] {
        let (rhs, wall) = total(runs);
        println!(
            "cost of {name} over unguarded bundled: {:.2}x RHS evaluations, {:.2}x wall time",
            rhs / base.0,
            wall / base.1
        );
    }
    if !old.is_empty() {
        bench(&sets, &old, 15);
    }
}
