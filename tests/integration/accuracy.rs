//! The bundled tolerances' accuracy, against the same drops with every tolerance 100x
//! tighter (docs/accuracy.md): on the designs of the paper's grid they used to miss worst.

use std::path::Path;

use rotordrop::measure::simulate;
use rotordrop::metrics::{Metrics, WarningKind};
use rotordrop::problem::ProblemDoc;

/// The drop of the bundled problem at `(K_f, C_f, rpm)`, its tolerances times `scale`, the
/// accuracy guard on or off.
fn drop(stiffness: f64, damping: f64, rpm: f64, scale: f64, guard: bool) -> Metrics {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
    let mut doc = ProblemDoc::load(&path).expect("bundled problem loads");
    for (key, value) in [
        ("buffer.stiffness_n_per_m", stiffness),
        ("buffer.damping_n_s_per_m", damping),
        ("rotor.speed_rpm", rpm),
    ] {
        doc.set_f64(key, value, "test").unwrap();
    }
    if !guard {
        doc.set_assignment("simulation.accuracy_guard=off").unwrap();
    }
    let mut problem = doc.resolve().expect("valid problem");
    problem.simulation = problem.simulation.scaled(scale);
    simulate(&problem, false).expect("drop runs").metrics
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn bundled_tolerances_are_within_one_percent_where_the_result_is_converged() {
    // K_f on the grid's log spacing (10^(4 + i/3) N/m), exactly: these bouncing drops are
    // so sensitive that K_f 4.6416e7 in place of 4.64159e7 moves the 100x result by 30 %.
    // (K_f index, C_f, rpm, error of the unguarded bundled run against the 100x result).
    let grid = |i: i32| 10f64.powf(4.0 + f64::from(i) / 3.0);
    let hard = [
        (
            grid(11),
            7500.0,
            20000.0,
            "34.8 %, bouncing instead of backward whirl",
        ),
        (grid(10), 6250.0, 30000.0, "12.5 %"),
        (grid(5), 0.0, 20000.0, "6.2 %"),
        (grid(10), 7500.0, 30000.0, "2.2 %"),
        (grid(3), 6250.0, 30000.0, "1.1 %"),
        (1.0e6, 2000.0, 20000.0, "0.01 %: the bundled design"),
    ];
    for (k, c, rpm, before) in hard {
        let tight10 = drop(k, c, rpm, 0.1, false);
        let tight100 = drop(k, c, rpm, 0.01, false);
        let m = drop(k, c, rpm, 1.0, true);
        let error = relative(m.peak_contact_force_n, tight100.peak_contact_force_n);
        // Well-conditioned, the rule of docs/accuracy.md: else the 100x run is no reference.
        // The undamped drop (C_f 0) bounces for its whole 0.1 s and sits on that rule's edge:
        // its 10x and 100x peaks lie 0.19-0.23 % apart as the last bits of a step sequence
        // move. Off the rule, the guard must say the result is uncertain unless it is within
        // 1 % of the 100x run with its class all the same.
        let conditioned = relative(tight10.peak_contact_force_n, tight100.peak_contact_force_n)
            <= 2e-3
            && tight10.whirl_class == tight100.whirl_class;
        if !conditioned {
            assert!(
                m.numerically_uncertain || (error <= 1e-2 && m.whirl_class == tight100.whirl_class),
                "K_f {k}, C_f {c}, {rpm} rpm, not converged (10x {:.2} N, 100x {:.2} N): \
                 {:.2} N {:?}, not said to be uncertain",
                tight10.peak_contact_force_n,
                tight100.peak_contact_force_n,
                m.peak_contact_force_n,
                m.whirl_class
            );
            assert!(
                c == 0.0,
                "K_f {k}, C_f {c}, {rpm} rpm: a damped drop is not converged"
            );
            continue;
        }
        // Measured: at most 0.15 % over the whole grid (worst K_f 2.15e7, C_f 0, 20000 rpm).
        assert!(
            error <= 1e-2 && m.whirl_class == tight100.whirl_class && !m.numerically_uncertain,
            "K_f {k}, C_f {c}, {rpm} rpm (unguarded: {before}): {:.2} N {:?} against {:.2} N \
             {:?}, error {:.3} %",
            m.peak_contact_force_n,
            m.whirl_class,
            tight100.peak_contact_force_n,
            tight100.whirl_class,
            error * 100.0
        );
    }
}

#[test]
fn the_peak_between_step_ends_is_located_on_the_dense_output() {
    // The bundled drop peaks in its first impact, which the guard does not re-run: sampled at
    // step ends its peak was 416.59 N, 0.2 % below the 100x result (417.43 N); located on
    // the continuous extension it is 417.39 N, 0.011 % below.
    let m = drop(1.0e6, 2000.0, 20000.0, 1.0, true);
    let reference = drop(1.0e6, 2000.0, 20000.0, 0.01, false);
    assert_eq!(
        m.rhs_evaluations,
        drop(1.0e6, 2000.0, 20000.0, 1.0, false).rhs_evaluations
    );
    let error = relative(m.peak_contact_force_n, reference.peak_contact_force_n);
    assert!(
        error < 5e-4,
        "{} N against {} N",
        m.peak_contact_force_n,
        reference.peak_contact_force_n
    );
}

#[test]
fn a_drop_the_tight_runs_cannot_settle_is_numerically_uncertain() {
    // No buffer damping at 30000 rpm: the 10x run whirls backwards at 159 kN, the 100x one
    // bounces at 1.67 kN (measured): no tolerance within reach settles this drop.
    let m = drop(10f64.powf(4.0 + 7.0 / 3.0), 0.0, 30000.0, 1.0, true);
    assert!(m.numerically_uncertain, "{m:?}");
    assert!(
        m.warnings
            .iter()
            .any(|w| w.kind == WarningKind::NumericallyUncertain),
        "{:?}",
        m.warnings
    );
    let json = serde_json::to_value(&m).unwrap();
    assert_eq!(json["numerically_uncertain"], serde_json::Value::Bool(true));
}

#[test]
fn the_designs_the_bundled_tolerances_once_called_wrong_are_now_reported_right() {
    let grid = |i: i32| 10f64.powf(4.0 + f64::from(i) / 3.0);
    // K_f 4.64e7, C_f 10000, 30000 rpm: one run at the bundled tolerances said 2098 N,
    // bouncing; tight runs whirl backwards at about 5.1 kN (measured: 10x 5100.8 N, 100x
    // 5036.1 N, 1.3 % apart, so not settled). It must never pass as whirl-free.
    let m = drop(grid(11), 10000.0, 30000.0, 1.0, true);
    let tight100 = drop(grid(11), 10000.0, 30000.0, 0.01, false);
    assert_eq!(
        tight100.whirl_class,
        rotordrop::metrics::WhirlClass::BackwardWhirl
    );
    assert_eq!(m.whirl_class, tight100.whirl_class, "{m:?}");
    assert!(
        m.numerically_uncertain
            || relative(m.peak_contact_force_n, tight100.peak_contact_force_n) <= 1e-2,
        "{} N against {} N",
        m.peak_contact_force_n,
        tight100.peak_contact_force_n
    );
    // K_f 1e5, C_f 10000, 30000 rpm, a collision: 772 N against 746 N once; measured now
    // 746.47 N against 746.47 N.
    let m = drop(1.0e5, 10000.0, 30000.0, 1.0, true);
    let tight100 = drop(1.0e5, 10000.0, 30000.0, 0.01, false);
    let error = relative(m.peak_contact_force_n, tight100.peak_contact_force_n);
    assert!(
        error < 1e-3 && m.whirl_class == tight100.whirl_class,
        "{} N against {} N",
        m.peak_contact_force_n,
        tight100.peak_contact_force_n
    );
}

#[test]
fn a_two_plane_drop_at_the_bundled_tolerances_is_the_drop_at_100x_tighter() {
    // The overhung compressor at its file's design, whose heavier plane B peaks after its
    // first impact (so the guard re-runs it), and the paper's symmetric rotor. Measured
    // against 100x tighter: peaks within 1.8e-5 (compressor, plane A's first-impact peak) and
    // 2.1e-4 (symmetric, a first-impact peak the guard trusts), the same whirl and collisions.
    for file in ["two-plane.toml", "two-plane-paper.toml"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("problems")
            .join(file);
        let doc = ProblemDoc::load(&path).expect("bundled problem loads");
        let problem = doc.resolve().expect("valid problem");
        let bundled = simulate(&problem, false).expect("drop runs").metrics;
        let mut tight = problem.clone();
        tight.simulation = tight.simulation.scaled(0.01);
        let tight = simulate(&tight, false).expect("tight drop runs").metrics;
        assert_eq!(bundled.bearings.len(), 2);
        for (b, t) in bundled.bearings.iter().zip(&tight.bearings) {
            let (b, t) = (&b.metrics, &t.metrics);
            let error = relative(b.peak_contact_force_n, t.peak_contact_force_n);
            assert!(
                error < 1e-3,
                "{file}: {} N against {} N",
                b.peak_contact_force_n,
                t.peak_contact_force_n
            );
            assert_eq!(b.whirl_class, t.whirl_class, "{file}");
            assert_eq!(
                b.rotor_sleeve_collisions, t.rotor_sleeve_collisions,
                "{file}"
            );
        }
    }
}
