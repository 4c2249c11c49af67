//! A measured drop that starts with the levitated sleeve already in the race: its peak is the
//! contact force at the start.

use std::path::Path;

use nalgebra::Vector2;

use super::*;
use crate::problem::ProblemDoc;

/// A buffer so soft that the levitated sleeve sags 0.39 mm into a 0.125 mm race clearance.
fn sagging_sleeve() -> Problem {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/problems/paper.toml");
    let mut doc = ProblemDoc::load(Path::new(path)).expect("bundled problem loads");
    for (key, value) in [
        ("buffer.stiffness_n_per_m", 1e4),
        ("buffer.damping_n_s_per_m", 500.0),
        ("rotor.speed_rpm", 20000.0),
        ("simulation.duration_s", 0.01),
    ] {
        doc.set_f64(key, value, "test").expect("valid override");
    }
    doc.resolve().expect("valid problem")
}

#[test]
fn a_drop_that_starts_in_contact_peaks_at_the_initial_contact_force() {
    let problem = sagging_sleeve();
    let steady = SteadyState::of(&problem);
    let y0 = initial_state(&problem, &steady);
    // Eq. 10 written out afresh: K_c delta^(10/9) (1 + 1.5 alpha delta').
    let d = Vector2::new(y0[idx::SLEEVE], y0[idx::SLEEVE + 1]);
    let v = Vector2::new(y0[idx::SLEEVE_V], y0[idx::SLEEVE_V + 1]);
    let delta = d.norm() - problem.sleeve.race_clearance_m;
    let rate = v.dot(&d) / d.norm();
    let contact = &problem.contact;
    let f0 = contact.stiffness_n_per_m10_9
        * delta.powf(10.0 / 9.0)
        * (1.0 + 1.5 * contact.damping_alpha_s_per_m * rate);
    assert!(delta > 3e-4, "the sleeve starts {delta:.3e} m deep");
    let metrics = simulate(&problem, false).expect("drop runs").metrics;
    assert!(metrics.pre_drop_contact);
    // The peak is the force at t = 0 (82.39 kN), whatever the tolerance: without the
    // initial state it was the force at the end of the first step, 78.1 kN.
    assert!(
        (metrics.peak_contact_force_n - f0).abs() <= 1e-9 * f0,
        "peak {} N against F_n(0) = {f0} N",
        metrics.peak_contact_force_n
    );
    assert_eq!(metrics.peak_contact_force_time_s, 0.0);
    assert_eq!(metrics.first_impact_peak_n, metrics.peak_contact_force_n);
}
