//! The paper's statements about its Figs. 5 and 6, and the convergence of a drop's peak
//! force with the tolerance. The figures come from `common::measure`.

use crate::common;

use common::measure;
use common::rel;
use rotordrop::metrics::WhirlClass;

#[test]
fn fig5b_buffer_settles_and_rocks_at_the_bottom_without_collision() {
    // K_f 1e6 N/m, C_f 2000 N s/m, 20000 rpm: the paper's good design.
    let f = measure::fig5b();
    let m = &f.metrics;
    eprintln!("{m:?}\nside over depth {}", f.max_side_over_depth);
    assert_eq!(m.whirl_class, WhirlClass::Rocking, "{m:?}");
    // Measured: whole last half in contact, -0.001 revolutions.
    assert!(m.whirl_window_contact_fraction > 0.99 && m.whirl_revolutions.abs() < 0.01);
    // One impact: the sleeve lands and stays (the race's chatter merges into it).
    assert_eq!(m.impacts, 1, "{m:?}");
    assert_eq!(m.first_impact_peak_n, m.peak_contact_force_n);
    // The converged peak is 417.44 N (`peak_force_converges_as_the_tolerance_tightens`); at
    // the bundled tolerance it is 416.59 N, 2.05e-3 below: allowed 3 times that.
    assert!(rel(m.peak_contact_force_n, 417.44) < 6e-3, "{m:?}");
    assert_eq!(m.rotor_sleeve_collisions, 0);
    assert_eq!(m.peak_rotor_sleeve_force_n, 0.0);
    assert!(!m.pre_drop_contact && !m.cb_overloaded && !m.contact_out_of_range);
    // Measured: |Y| / X at most 0.33 over the last 20 ms.
    assert!(
        f.max_side_over_depth < 1.0,
        "sleeve off the bottom quadrant"
    );
}

#[test]
fn fig5a_soft_undamped_buffer_bounces_then_whirls_backward() {
    let m = measure::fig5a();
    eprintln!("{m:?}");
    // With C_f = 0 the drop is chaotic (docs/model.md "Metrics and whirl classes"): the counts change with the tolerance,
    // so they are checked in bands. Measured at the bundled tolerance: 15 to 16 impacts and
    // as many rotor-sleeve collisions, backward whirl with -7.9 to -8.0 revolutions in the
    // last 50 ms (contact 68-70 % of it), the spread from rounding-level changes to the
    // model; with rtol 3e-7 to 1e-8: 10 impacts, -29 to -31 revolutions.
    assert_eq!(m.whirl_class, WhirlClass::BackwardWhirl, "{m:?}");
    assert!((8..=20).contains(&m.impacts), "{m:?}");
    assert!((-40.0..=-4.0).contains(&m.whirl_revolutions), "{m:?}");
    assert!(m.rotor_sleeve_collisions >= 5, "{m:?}");
    // docs/model.md "Levitated phase": K_f = 5e4 N/m sits on the border where the levitated sleeve rests on the race.
    assert!(m.pre_drop_contact);
    // It bounces first (docs/model.md "What the paper reports": "for some tens of milliseconds, then whirls"): over
    // 20-40 ms it is bouncing (measured: 10 impacts by 40 ms, in contact 35 % of the window,
    // 0.14 revolutions).
    let early = measure::fig5a_first_40ms();
    eprintln!("first 40 ms: {early:?}");
    assert_eq!(early.whirl_class, WhirlClass::Bouncing, "{early:?}");
    assert!(early.impacts >= 5, "{early:?}");
}

#[test]
fn fig6_without_buffer_whirls_backward_with_growing_displacement() {
    let f = measure::fig6();
    let m = &f.metrics;
    eprintln!("{m:?}\nradius peaks {:?}", f.radius_peaks_m);
    assert_eq!(m.whirl_class, WhirlClass::BackwardWhirl, "{m:?}");
    assert!(m.whirl_ratio < 0.0 && m.whirl_revolutions <= -1.0);
    let [first, second, last] = f.radius_peaks_m;
    assert!(first < second && second < last, "{:?}", f.radius_peaks_m);
    assert!(m.cb_overloaded);
}

#[test]
fn peak_force_converges_as_the_tolerance_tightens() {
    let c = measure::peak_force_convergence();
    eprintln!("{c:#?}");
    // The peak is the largest F_n at accepted step ends, so where the steps fall moves it:
    // rounding-level changes to the model (same equations) moved the rtol 1e-8 peak by
    // 2.2e-4 and the reference by 1.2e-5, and a mirror pair at rtol 1e-8 differed by 9.2e-4.
    // Measured: reference 417.44 N; rtol 1e-6 (the bundled tolerance): 2.0e-3; 1e-7: 3.0e-5
    // to 3.3e-5; 1e-8: 1.7e-5 to 2.3e-4. Below about 1e-3 the figures are that noise, so
    // the tighter rows are held to 2e-3 and the bundled one to 3 times its error.
    assert!(rel(c.reference_peak_n, 417.44) < 2e-3, "{c:?}");
    for (row, within) in c.rows.iter().zip([6e-3, 2e-3, 2e-3]) {
        assert!(row.peak_error < within, "{row:?}");
        assert!(row.first_impact_error < within, "{row:?}");
    }
    assert!(c.bundled_peak_error < 6e-3, "{c:?}");
}

#[test]
fn sleeve_keeps_bouncing_when_nothing_dissipates_the_fall() {
    let m = measure::bouncing_without_dissipation();
    eprintln!("{m:?}");
    // Measured: 9 to 18 impacts (chaotic without damping), in contact 11-18 % of the last
    // half; no net whirl (0 revolutions: balanced and frictionless, it bounces straight).
    assert_eq!(m.whirl_class, WhirlClass::Bouncing, "{m:?}");
    assert!(m.impacts >= 5, "{m:?}");
    assert!(m.whirl_window_contact_fraction < 0.5, "{m:?}");
    assert!(m.whirl_revolutions.abs() < 0.1, "{m:?}");
}

#[test]
fn heavy_unbalance_without_friction_whirls_forward_in_step_with_the_spin() {
    // Without friction nothing drives a backward whirl; an unbalance force m_r e_r omega^2
    // (658 N, 12 times the weight) turns with the spin and carries the rotor round the race
    // at the spin rate: a synchronous forward whirl, whirl ratio 1.
    let m = measure::forward_whirl_from_heavy_unbalance();
    eprintln!("{m:?}");
    // Measured: ratio 0.980, 16.33 revolutions in the last 50 ms (16.67 at the spin rate), in
    // contact 98 % of it.
    assert_eq!(m.whirl_class, WhirlClass::ForwardWhirl, "{m:?}");
    assert!(rel(m.whirl_ratio, 1.0) < 0.05, "{m:?}");
    assert!(m.whirl_window_contact_fraction > 0.9, "{m:?}");
}
