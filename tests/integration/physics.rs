//! The model against what is known independently of this code: closed forms, conservation
//! laws, symmetry and the catcher bearing's Hertz stiffness. The figures come from
//! `common::measure`, which the validation document is generated from.

use crate::common;

use common::measure;
use common::rel;

#[test]
fn levitated_closed_form_matches_integrated_eq1_after_transients() {
    let m = measure::levitated_vs_integrated();
    eprintln!("{m:?}");
    // Measured: 2.4e-17 m on a 5.6e-6 m orbit (4e-12 of it), the integration's own error
    // at rtol 1e-10.
    assert!(
        m.max_error_m < 2e-11 * m.orbit_radius_m,
        "{:e} m of {:e} m",
        m.max_error_m,
        m.orbit_radius_m
    );
    // The drop instant is the orbit's lowest point: Y_r = 0 and X_r at its largest.
    let steady = rotordrop::model::levitated::SteadyState::of(&common::paper(&[]));
    let scale = steady.rotor_orbit.norm();
    let instant = steady.drop_instant(0.0);
    assert!(instant.rotor_position.y.abs() < 1e-12 * scale);
    assert!(rel(instant.rotor_position.x, steady.rotor_sag_m + scale) < 1e-12);
    // A quarter turn later the rotor is at the side of its orbit, moving up.
    let later = steady.drop_instant(std::f64::consts::FRAC_PI_2);
    assert!(rel(later.rotor_position.y, scale) < 1e-12);
    assert!((later.rotor_position.x - steady.rotor_sag_m).abs() < 1e-12 * scale);
    assert!(later.rotor_velocity.x < 0.0);
}

#[test]
fn static_rest_matches_hertz_contact_and_ball_loads() {
    for r in measure::rest_in_bearing() {
        eprintln!("{r:?}");
        // K_c delta^(10/9) = (m_r + m_s) g, and the balls carry the same load straight down.
        // Measured after 1 s of settling (paper-linearised, Hertz): penetration 1.4e-5 and
        // 2.1e-6, F_n 1.6e-5 and 2.1e-6, ball force 4.9e-5 and 1.2e-6, sideways exactly 0,
        // speeds 4.0e-6 and 2.2e-6 m/s. The paper-linearised force has no potential and its
        // race keeps a small oscillation (after 0.4 s the ball force was 1.8e-4 off).
        assert!(r.penetration_error < 1e-4, "{r:?}");
        assert!(r.contact_force_error < 1e-4, "{r:?}");
        assert!(r.ball_force_error < 3e-4, "{r:?}");
        assert!(r.ball_force_sideways < 1e-9, "{r:?}");
        assert!(r.speed_m_per_s < 2e-5, "{r:?}");
    }
}

#[test]
fn static_race_deflection_matches_independent_ball_sums() {
    let d = measure::race_deflection();
    // docs/model.md "Catcher bearing" quotes 2.9 um and 4.1 um.
    assert!((d[0].ball_sum_m - 2.9e-6).abs() < 0.1e-6, "{:?}", d[0]);
    assert!((d[1].ball_sum_m - 4.1e-6).abs() < 0.1e-6, "{:?}", d[1]);
    for r in d {
        eprintln!("{r:?}");
        // Measured: 2.5e-6 (paper-linearised) and 2.7e-7 (Hertz) apart; the settled Y_b is
        // 0.
        assert!(rel(r.settled_m, r.ball_sum_m) < 1e-5, "{r:?}");
        assert!(r.settled_y_m.abs() < 1e-15, "{r:?}");
    }
}

#[test]
fn ball_stiffness_of_the_model_md_ball_is_7_26e9() {
    let k_n = measure::ball_stiffness();
    eprintln!("K_n = {k_n:e} N/m^1.5");
    // docs/model.md "Assumed values" quotes 7.26e9 to three digits (half a unit of the last: 7e-4); measured
    // 7.2590e9, 1.4e-4 from it.
    assert!(rel(k_n, 7.26e9) < 5e-4, "K_n = {k_n:e}");
}

#[test]
fn energy_is_conserved_without_damping_and_error_falls_with_tolerance() {
    let loose = measure::energy_drift(1e-6, 1e-11);
    let tight = measure::energy_drift(1e-9, 1e-14);
    eprintln!("energy drift: {loose:?} at rtol 1e-6, {tight:?} at rtol 1e-9");
    // Measured over rounding-level changes to the model: 8 to 11 and 12 to 17 impacts; drift
    // 2.7e-3 to 3.1e-3 at rtol 1e-6 and 2.3e-5 to 3.8e-5 at rtol 1e-9, 71x to 133x smaller
    // for 1000x the tolerance.
    assert!(loose.impacts >= 5, "{loose:?}");
    assert!(loose.drift < 1e-2, "{loose:?}");
    assert!(tight.drift < 1e-4, "{tight:?}");
    assert!(tight.drift < loose.drift / 30.0, "{tight:?} vs {loose:?}");
}

#[test]
fn race_spins_up_by_sliding_then_rolls_with_eq16_force() {
    let s = measure::spin_up();
    eprintln!("{s:?}");
    // Measured: sliding until t = 0.2656 s (sample 132 812), 44 145 interval pairs checked.
    assert!(s.rolls_at_sample > 20, "{s:?}");
    assert!(s.sliding_intervals > 100, "{s:?}");
    // Measured: Simpson's rule within 2.0e-5 to 7.5e-5 (depending on the residual vibration
    // the spin-up starts from); the Palmgren load term is at least 1.38 % of the net torque,
    // so leaving it out of the model would show as 46 times the tolerance.
    assert!(s.max_simpson_error < 3e-4, "{s:?}");
    assert!(s.max_simpson_error < s.min_load_term_share / 30.0, "{s:?}");
    assert_eq!(s.slipping_after_rolling, 0, "{s:?}");
    // The slip stays inside the 1e-3 m/s stick window (measured 9.998e-4 m/s at most).
    let window = common::paper(&[]).contact.stick_window_m_per_s;
    assert!(s.max_rolling_slip_m_per_s <= window, "{s:?}");
    // Measured: eq. 16 to 1.0e-15, rounding.
    assert!(s.max_eq16_error < 1e-12, "{s:?}");
}

#[test]
fn friction_variants_reach_the_same_rolling_state() {
    // The sleeve rests in the race, so the whirl terms of full slip are nearly zero, and the
    // tanh law approaches Coulomb's: all three must roll at about the same time with eq. 16's
    // force.
    let f = measure::friction_variants();
    eprintln!("{f:?}");
    // Measured: full slip rolls 1e-5 s (5 samples, 3.8e-5) after spin-only; tanh 2.2 ms
    // (8.2e-3) earlier, since it counts |v| < 3 v_reg as rolling.
    assert!(
        rel(f.rolls_full_slip_s, f.rolls_spin_only_s) < 2e-4,
        "{f:?}"
    );
    assert!(rel(f.rolls_tanh_s, f.rolls_spin_only_s) < 0.025, "{f:?}");
    assert!(f.full_slip_sticks_at_end, "{f:?}");
    // Measured: 2.5e-5 for tanh. Full slip: 1.8e-2 at the last sample and 2.5e-3 averaged
    // over the last 0.1 s; its stick force also cancels the tangential accelerations of the
    // rocking sleeve and race, which eq. 16 leaves out.
    assert!(f.full_slip_eq16_error < 0.05, "{f:?}");
    assert!(f.full_slip_mean_eq16_error < 1e-2, "{f:?}");
    assert!(f.tanh_eq16_error < 1e-4, "{f:?}");
}

#[test]
fn reversing_the_spin_mirrors_the_orbit_exactly() {
    // Reversing the spin maps Y -> -Y. Floating-point arithmetic is sign-symmetric, so the
    // mirror image is exact to the last bit unless the model itself breaks the symmetry
    // (measured: 0 for every variant below; before the drop instant's spin angle and the ball
    // sums were made mirror-exact, rounding differences seeded different step sequences and
    // the sampled peak force differed by 9.2e-4).
    for extra in [
        &[][..],
        &["model.catcher_bearing=\"hertz\""],
        &["model.slip=\"full\"", "model.friction=\"regularised\""],
        &["model.buffer=\"none\""],
    ] {
        let m = measure::mirror(extra);
        eprintln!(
            "mirror {extra:?}: worst mismatch {:e} m of {:e} m, peak force difference {:e}",
            m.max_position_mismatch_m, m.orbit_radius_m, m.peak_force_difference
        );
        assert_eq!(m.max_position_mismatch_m, 0.0, "{extra:?}: {m:?}");
        assert_eq!(m.peak_force_difference, 0.0, "{extra:?}: {m:?}");
        assert_eq!(m.forward.whirl_class, m.backward.whirl_class);
        assert_eq!(m.forward.impacts, m.backward.impacts);
    }
}

#[test]
fn pre_drop_flag_flips_at_the_static_border_from_both_sides() {
    // docs/model.md "Levitated phase": the levitated sleeve rests on the race when its static sag, rotor sag
    // (m_r + m_s) g / K_mb plus buffer sag m_s g / K_f, exceeds c.
    let p = common::paper(&[]);
    let g = p.model.gravity_m_per_s2;
    let (m_r, m_s, c) = (p.rotor.mass_kg, p.sleeve.mass_kg, p.sleeve.race_clearance_m);
    let rotor_sag = (m_r + m_s) * g / p.amb.stiffness_n_per_m;
    let border = m_s * g / (c - rotor_sag);
    let m = measure::pre_drop_border();
    eprintln!("{m:?}; border {border:e} N/m");
    assert!(rel(m.border_n_per_m, border) < 1e-12, "{m:?}");
    assert!(
        rel(border, 5.0e4) < 2e-3,
        "docs/model.md, Levitated phase, quotes about 5.0e4 N/m: {border}"
    );
    // Balanced, the margin is the statics alone: 1 - (rotor sag + m_s g / K_f) / c.
    let statics = |k_f: f64| 1.0 - (rotor_sag + m_s * g / k_f) / c;
    let (below, above) = (
        statics(border * (1.0 - 1e-3)),
        statics(border * (1.0 + 1e-3)),
    );
    assert!(below < 0.0 && above > 0.0);
    assert!(
        (m.balanced_margin_below - below).abs() < 1e-12,
        "{m:?} vs {below}"
    );
    assert!(
        (m.balanced_margin_above - above).abs() < 1e-12,
        "{m:?} vs {above}"
    );
    // The Fig. 5(a) design sits 0.08 % below the border (measured 7.9e-4), so it is flagged,
    // the unbalance orbit adding to the sag (measured margin -1.7e-3); 1 % above the border
    // the unbalanced orbit is clear (measured margin +6.7e-3).
    assert!((5e-4..1e-3).contains(&m.fig5a_below_border), "{m:?}");
    assert!(m.fig5a_margin < 0.0, "{m:?}");
    assert!(m.unbalanced_margin_above > 0.0, "{m:?}");
}

#[test]
fn rotor_rests_on_the_buffer_stop_below_the_static_collision_border_only() {
    // docs/model.md "Levitated phase": the buffer spring alone holds the rotor's weight off the stop when
    // K_f s > m_r g.
    let p = common::paper(&[]);
    let (m_r, g, s) = (
        p.rotor.mass_kg,
        p.model.gravity_m_per_s2,
        p.buffer.rotor_clearance_m,
    );
    let border = m_r * g / s;
    let m = measure::collision_border();
    eprintln!("{m:#?}; border {border:e} N/m");
    assert!(rel(m.border_n_per_m, border) < 1e-12, "{m:?}");
    // Above: hangs on the spring, gap s - m_r g / K_f, and never touched the stop.
    let hanging = s - m_r * g / m.above.k_f;
    assert!(m.above.collisions == 0 && m.above.min_gap_m > 0.0, "{m:?}");
    // Measured: 5e-8 of the gap (2e-13 m), the residual of the creep after 1 s.
    assert!(
        (m.above.final_gap_m - hanging).abs() < 5e-7 * hanging,
        "{m:?} vs {hanging:e}"
    );
    // Below: on the stop, where K_f (s + delta) + K_c delta^(10/9) = m_r g.
    let k_c = p.contact.stiffness_n_per_m10_9;
    let excess = |d: f64| m.below.k_f * (s + d) + k_c * d.powf(10.0 / 9.0) - m_r * g;
    let (mut lo, mut hi) = (0.0, s);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if excess(mid) < 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    assert!(
        m.below.collisions >= 1 && m.below.final_gap_m < 0.0,
        "{m:?}"
    );
    eprintln!(
        "on the stop: penetration {:e} m against {lo:e} m ({:e})",
        -m.below.final_gap_m,
        rel(-m.below.final_gap_m, lo)
    );
    // Measured: 1.2e-5 of the 1.45e-8 m penetration.
    assert!(
        rel(-m.below.final_gap_m, lo) < 1e-4,
        "{m:?} vs penetration {lo:e}"
    );
    // And a real drop at 20000 rpm below the border collides.
    assert!(m.drop_below_collisions >= 1, "{m:?}");
}

#[test]
fn undamped_buffer_resonance_near_ms_omega_squared_is_flagged_pre_drop() {
    let p = common::paper(&[]);
    let omega = p.spin_speed_rad_per_s();
    let k_r = p.sleeve.mass_kg * omega * omega;
    let m = measure::buffer_resonance();
    eprintln!("{m:?}; m_s omega^2 = {k_r:e} N/m");
    assert!(rel(m.k_resonance_n_per_m, k_r) < 1e-12);
    assert!(
        rel(k_r, 2.2e6) < 0.01,
        "docs/model.md, Levitated phase, quotes 2.2e6 N/m: {k_r}"
    );
    // The sleeve orbit peaks near m_s omega^2: measured 2.126e6 N/m, 3.1 % below it, since
    // the sleeve drives the rotor on its AMB (the rotor is not fixed).
    assert!(rel(m.orbit_peak_k_n_per_m, k_r) < 0.05, "{m:?}");
    // Measured margins: -0.034 at m_s omega^2, 0.70 at half and 0.69 at twice it; with the
    // bundled C_f = 2000 N s/m 0.72 at m_s omega^2.
    let [half, at, double] = m.margins;
    assert!(at < 0.0, "{m:?}");
    assert!(half > 0.5 && double > 0.5, "{m:?}");
    assert!(m.damped_margin > 0.5, "{m:?}");
}
