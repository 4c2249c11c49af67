//! The model against what is known independently of this code: closed forms, conservation
//! laws, symmetry and the catcher bearing's Hertz stiffness.

mod common;

use common::{paper, rel, CONSERVATIVE};
use nalgebra::SVector;
use rotordrop::integrator::{integrate, StepLimits, Tolerances};
use rotordrop::model::bearing::ball_stiffness;
use rotordrop::model::levitated::{LevitatedSystem, SteadyState};
use rotordrop::model::{idx, DropModel};
use rotordrop::simulation::{initial_state, simulate, simulate_from};

#[test]
fn levitated_closed_form_matches_integrated_eq1_after_transients() {
    let problem = paper(&[]);
    let steady = SteadyState::of(&problem);
    let system = LevitatedSystem::new(&problem);
    let tolerances = Tolerances {
        rtol: 1e-10,
        atol: SVector::<f64, 8>::repeat(1e-15),
    };
    let limits = StepLimits {
        initial: 1e-7,
        max: 1e-5,
        min: 1e-16,
        max_steps: 10_000_000,
    };
    // From rest at the origin; the slowest mode decays within a few ms, so 0.2 s leaves
    // nothing of the transient.
    let t_end = 0.2;
    let (y, _) = integrate(
        &system,
        0.0,
        SVector::zeros(),
        t_end,
        limits,
        &tolerances,
        |_| Ok(()),
    )
    .unwrap();
    let omega = problem.spin_speed_rad_per_s();
    let phase = nalgebra::Complex::from_polar(1.0, omega * t_end);
    let rotor = steady.rotor_orbit * phase;
    let sleeve = steady.sleeve_orbit * phase;
    let expected = [
        steady.rotor_sag_m + rotor.re,
        rotor.im,
        steady.sleeve_sag_m + sleeve.re,
        sleeve.im,
    ];
    let scale = steady.rotor_orbit.norm();
    let worst = (0..4)
        .map(|i| (y[i] - expected[i]).abs())
        .fold(0.0, f64::max);
    eprintln!("levitated: orbit radius {scale:e} m, integrated vs closed form {worst:e} m");
    for (i, e) in expected.iter().enumerate() {
        assert!(
            (y[i] - e).abs() < 1e-4 * scale,
            "entry {i}: {} vs {e}",
            y[i]
        );
    }
    // The drop instant is the orbit's lowest point: Y_r = 0 and X_r at its largest.
    let instant = steady.drop_instant(0.0);
    assert!(instant.rotor_position.y.abs() < 1e-12 * scale);
    assert!(rel(instant.rotor_position.x, steady.rotor_sag_m + scale) < 1e-12);
    // A quarter turn later the rotor is at the side of its orbit, moving up.
    let later = steady.drop_instant(std::f64::consts::FRAC_PI_2);
    assert!(rel(later.rotor_position.y, scale) < 1e-12);
    assert!((later.rotor_position.x - steady.rotor_sag_m).abs() < 1e-12 * scale);
    assert!(later.rotor_velocity.x < 0.0);
}

/// Settles rotor and sleeve, not spinning and balanced, in the bearing and returns the end
/// state.
fn settle(form: &str) -> (rotordrop::problem::Problem, rotordrop::model::State) {
    let problem = paper(&[
        "rotor.speed_rpm=0",
        "rotor.eccentricity_m=0",
        "simulation.duration_s=0.4",
        &format!("model.catcher_bearing=\"{form}\""),
    ]);
    let result = simulate(&problem, true).unwrap();
    (problem, result.trace.last().unwrap().y)
}

#[test]
fn static_rest_matches_hertz_contact_and_ball_loads() {
    for form in ["paper_linearised", "hertz"] {
        let (problem, y) = settle(form);
        let weight =
            (problem.rotor.mass_kg + problem.sleeve.mass_kg) * problem.model.gravity_m_per_s2;
        let model = DropModel::new(&problem);
        let (dy, obs) = model.evaluate(&y);
        // K_c delta^(10/9) = (m_r + m_s) g.
        let k_c = problem.contact.stiffness_n_per_m10_9;
        let delta = (weight / k_c).powf(0.9);
        assert!(
            rel(obs.race_gap.penetration, delta) < 1e-3,
            "{form}: {} vs {delta}",
            obs.race_gap.penetration
        );
        assert!(
            rel(obs.race_force, weight) < 1e-3,
            "{form}: F_n {}",
            obs.race_force
        );
        // The balls carry the same load, straight down.
        assert!(
            rel(obs.ball_force.x, weight) < 1e-3,
            "{form}: balls {}",
            obs.ball_force.x
        );
        assert!(obs.ball_force.y.abs() < 1e-3 * weight);
        let speed = dy.fixed_rows::<6>(0).norm();
        assert!(speed < 1e-5, "{form}: not at rest, |v| = {speed:e} m/s");
    }
}

#[test]
fn static_race_deflection_matches_independent_ball_sums() {
    // Under the weight W, ball i (at psi_i from the bottom) is compressed by
    // X_b cos(psi_i) - gamma. Hertz: sum n_cb K_n zeta^1.5 cos psi = W. Paper eq. 7:
    // X_b * n_cb 1.5 K_n sum zeta^0.5 cos^2 psi = W. Each solved here by bisection.
    let problem = paper(&[]);
    let cb = &problem.catcher_bearing;
    let weight = (problem.rotor.mass_kg + problem.sleeve.mass_kg) * problem.model.gravity_m_per_s2;
    let k = f64::from(cb.count) * ball_stiffness(cb);
    let gamma = cb.radial_clearance_m;
    let balls: Vec<f64> = (0..cb.ball_count)
        .map(|i| 2.0 * std::f64::consts::PI * f64::from(i) / f64::from(cb.ball_count))
        .collect();
    let zeta = |x: f64, psi: f64| (x * psi.cos() - gamma).max(0.0);
    let hertz = |x: f64| {
        balls
            .iter()
            .map(|&p| k * zeta(x, p).powf(1.5) * p.cos())
            .sum::<f64>()
    };
    let linear = |x: f64| {
        x * balls
            .iter()
            .map(|&p| 1.5 * k * zeta(x, p).sqrt() * p.cos().powi(2))
            .sum::<f64>()
    };
    let solve = |f: &dyn Fn(f64) -> f64| {
        let (mut lo, mut hi) = (gamma, 1e-4);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < weight {
                lo = mid
            } else {
                hi = mid
            }
        }
        lo
    };
    let expected = [
        ("paper_linearised", solve(&linear)),
        ("hertz", solve(&hertz)),
    ];
    // MODEL.md 5 quotes 2.9 um and 4.1 um.
    assert!((expected[0].1 - 2.9e-6).abs() < 0.1e-6, "{}", expected[0].1);
    assert!((expected[1].1 - 4.1e-6).abs() < 0.1e-6, "{}", expected[1].1);
    for (form, x_b) in expected {
        let (_, y) = settle(form);
        eprintln!(
            "{form}: X_b settled {:e} m, ball sum {x_b:e} m",
            y[idx::RACE]
        );
        assert!(
            rel(y[idx::RACE], x_b) < 2e-3,
            "{form}: X_b {} vs {x_b}",
            y[idx::RACE]
        );
        assert!(y[idx::RACE + 1].abs() < 1e-9);
    }
}

#[test]
fn ball_stiffness_of_the_model_md_ball_is_7_26e9() {
    let problem = paper(&[]);
    let k_n = ball_stiffness(&problem.catcher_bearing);
    eprintln!("K_n = {k_n:e} N/m^1.5");
    assert!(rel(k_n, 7.26e9) < 0.01, "K_n = {k_n:e}");
}

/// Maximum energy error over a conservative drop with oblique impacts, relative to the
/// initial kinetic energy, and the number of impacts.
fn energy_drift(rtol: f64, atol_position: f64) -> (f64, u32) {
    let mut overrides = CONSERVATIVE.to_vec();
    let rtol_s = format!("simulation.rtol={rtol}");
    let atol_s = format!("simulation.atol_position_m={atol_position}");
    let atol_v = format!("simulation.atol_velocity_m_per_s={}", atol_position * 1e4);
    overrides.extend([
        "rotor.speed_rpm=0",
        "simulation.duration_s=0.05",
        "simulation.output_interval_s=2e-6",
        rtol_s.as_str(),
        atol_s.as_str(),
        atol_v.as_str(),
    ]);
    let problem = paper(&overrides);
    let mut y0 = initial_state(&problem, &SteadyState::of(&problem));
    // Throw the rotor assembly sideways and down: impacts everywhere around the race.
    for i in [idx::ROTOR_V, idx::SLEEVE_V] {
        y0[i] = 0.04;
        y0[i + 1] = 0.09;
    }
    let kinetic = 0.5
        * (problem.rotor.mass_kg + problem.sleeve.mass_kg)
        * (0.04f64.powi(2) + 0.09f64.powi(2));
    let model = DropModel::new(&problem);
    let e0 = model.mechanical_energy(&y0);
    let result = simulate_from(&problem, y0, true).unwrap();
    let drift = result
        .trace
        .iter()
        .map(|s| (model.mechanical_energy(&s.y) - e0).abs())
        .fold(0.0, f64::max);
    (drift / kinetic, result.metrics.impacts)
}

#[test]
fn energy_is_conserved_without_damping_and_error_falls_with_tolerance() {
    let (loose, impacts) = energy_drift(1e-6, 1e-11);
    let (tight, _) = energy_drift(1e-9, 1e-14);
    eprintln!("energy drift: {loose:e} at rtol 1e-6, {tight:e} at rtol 1e-9; {impacts} impacts");
    assert!(impacts >= 5, "only {impacts} impacts");
    assert!(loose < 1e-2, "energy drift {loose:e} of the kinetic energy");
    assert!(
        tight < loose / 10.0,
        "drift {tight:e} at tight tolerance vs {loose:e}"
    );
}

/// Palmgren drag of the catcher bearings, eqs. 5-6 with the corrections of MODEL.md 5, written
/// out afresh (N m).
fn palmgren(cb: &rotordrop::problem::CatcherBearing, f_n: f64, omega: f64) -> f64 {
    let n = omega.abs() * 60.0 / (2.0 * std::f64::consts::PI);
    let d_m_mm = cb.pitch_diameter_m * 1000.0;
    let t_v = if cb.oil_viscosity_cst * n >= 2000.0 {
        2.0 * 1e-7 * cb.palmgren_f_0 * (cb.oil_viscosity_cst * n).powf(2.0 / 3.0) * d_m_mm.powi(3)
    } else {
        2.0 * 160e-7 * cb.palmgren_f_0 * d_m_mm.powi(3)
    };
    2.0 * cb.palmgren_f_l * (f_n / 2.0) * cb.pitch_diameter_m + t_v / 1000.0
}

/// The machine at rest in the bearing, then spinning at 3000 rpm on the race at rest, for
/// 0.5 s; `extra` overrides select the friction variant.
fn spin_up(
    extra: &[&str],
) -> (
    rotordrop::problem::Problem,
    rotordrop::simulation::DropResult,
) {
    let (problem_rest, mut y) = settle("paper_linearised");
    let mut overrides = vec![
        "rotor.speed_rpm=3000",
        "rotor.eccentricity_m=0",
        "simulation.duration_s=0.5",
        "simulation.output_interval_s=2e-6",
    ];
    overrides.extend(extra);
    let problem = paper(&overrides);
    assert_eq!(problem.catcher_bearing, problem_rest.catcher_bearing);
    y[idx::ROTOR_SPIN] = problem.spin_speed_rad_per_s();
    let result = simulate_from(&problem, y, true).unwrap();
    (problem, result)
}

/// Eq. 16's rolling force at a sample (N).
fn eq16(problem: &rotordrop::problem::Problem, s: &rotordrop::simulation::Sample) -> f64 {
    let cb = &problem.catcher_bearing;
    let (j_b, j_r) = (cb.race_inertia_kg_m2, problem.rotor.polar_inertia_kg_m2);
    let r_b = cb.bore_diameter_m / 2.0;
    let r_s = r_b - problem.sleeve.race_clearance_m;
    let t_b = palmgren(cb, s.race_force, s.y[idx::RACE_SPIN]);
    j_r * r_b * t_b / (j_r * r_b * r_b + j_b * r_s * r_s)
}

#[test]
fn race_spins_up_by_sliding_then_rolls_with_eq16_force() {
    let (problem, result) = spin_up(&[]);
    let cb = &problem.catcher_bearing;
    let (mu_d, j_b) = (problem.contact.friction_dynamic, cb.race_inertia_kg_m2);
    let r_b = cb.bore_diameter_m / 2.0;
    let r_s = r_b - problem.sleeve.race_clearance_m;
    let drag = |f_n: f64, omega: f64| palmgren(cb, f_n, omega);
    let trace = &result.trace;
    let matched = trace
        .iter()
        .position(|s| s.stick)
        .expect("surface speeds match");
    assert!(matched > 20, "rolls too early, sample {matched}");
    let mut slides = 0;
    // J_b theta_b'' = mu_d F_n R_b - T_b while sliding: the race's speed gain over each pair
    // of sample intervals against Simpson's rule on that acceleration.
    let accel = |s: &rotordrop::simulation::Sample| {
        (mu_d * s.race_force * r_b - drag(s.race_force, s.y[idx::RACE_SPIN])) / j_b
    };
    for w in trace[1..matched - 1].chunks_exact(3) {
        let (a, b, c) = (&w[0], &w[1], &w[2]);
        if a.y[idx::RACE_SPIN] < 1.0 {
            continue;
        }
        let gain = c.y[idx::RACE_SPIN] - a.y[idx::RACE_SPIN];
        let expected = (c.t - a.t) / 6.0 * (accel(a) + 4.0 * accel(b) + accel(c));
        assert!(
            rel(gain, expected) < 0.01,
            "t = {}: race speed gain {gain} vs {expected}",
            b.t
        );
        slides += 1;
    }
    assert!(slides > 100, "{slides} sliding intervals");
    eprintln!(
        "spin-up: {slides} sliding intervals checked, rolling from t = {} s",
        trace[matched].t
    );
    for s in &trace[matched + 5..] {
        assert!(s.stick, "slips again at t = {}", s.t);
        assert!((r_s * s.y[idx::ROTOR_SPIN] - r_b * s.y[idx::RACE_SPIN]).abs() < 2e-3);
        let eq16 = eq16(&problem, s);
        assert!(
            rel(s.friction_force, eq16) < 1e-6,
            "t = {}: F_t {} vs eq. 16 {eq16}",
            s.t,
            s.friction_force
        );
    }
}

#[test]
fn friction_variants_reach_the_same_rolling_state() {
    // The sleeve rests in the race, so the whirl terms of full slip are nearly zero, and the
    // tanh law approaches Coulomb's: all three must roll at about the same time with eq. 16's
    // force.
    let (problem, base) = spin_up(&[]);
    let rolls_at = |r: &rotordrop::simulation::DropResult, limit: f64| {
        r.trace
            .iter()
            .find(|s| s.slip_velocity.abs() < limit)
            .map(|s| s.t)
            .expect("surface speeds match")
    };
    let window = problem.contact.stick_window_m_per_s;
    let t_base = rolls_at(&base, window);
    let (full_problem, full) = spin_up(&["model.slip=\"full\""]);
    let (tanh_problem, tanh) = spin_up(&["model.friction=\"regularised\""]);
    let t_full = rolls_at(&full, window);
    let v_reg = tanh_problem.contact.regularisation_speed_m_per_s;
    let t_tanh = rolls_at(&tanh, 3.0 * v_reg);
    eprintln!("rolling from t = {t_base} s (spin-only), {t_full} s (full slip), {t_tanh} s (tanh, |v| < 3 v_reg)");
    assert!(
        rel(t_full, t_base) < 0.02,
        "full slip rolls at {t_full} s, spin-only at {t_base} s"
    );
    assert!(
        rel(t_tanh, t_base) < 0.05,
        "tanh rolls at {t_tanh} s, stick-slip at {t_base} s"
    );
    let last = |r: &rotordrop::simulation::DropResult| *r.trace.last().unwrap();
    let (f, t) = (last(&full), last(&tanh));
    assert!(f.stick && f.slip_velocity.abs() <= window);
    assert!(
        rel(f.friction_force, eq16(&full_problem, &f)) < 0.02,
        "full slip F_t {} vs eq. 16 {}",
        f.friction_force,
        eq16(&full_problem, &f)
    );
    assert!(
        rel(t.friction_force, eq16(&tanh_problem, &t)) < 0.02,
        "tanh F_t {} vs eq. 16 {}",
        t.friction_force,
        eq16(&tanh_problem, &t)
    );
}

#[test]
fn reversing_the_spin_mirrors_the_orbit() {
    let run = |rpm: &str| {
        let problem = paper(&[
            rpm,
            "simulation.duration_s=0.03",
            "simulation.rtol=1e-8",
            "simulation.atol_position_m=1e-13",
        ]);
        simulate(&problem, true).unwrap()
    };
    let forward = run("rotor.speed_rpm=20000");
    let backward = run("rotor.speed_rpm=-20000");
    let scale = forward.metrics.max_rotor_radius_m;
    let mut worst: f64 = 0.0;
    for (f, b) in forward.trace.iter().zip(&backward.trace) {
        for i in [idx::ROTOR, idx::SLEEVE] {
            worst = worst
                .max((f.y[i] - b.y[i]).abs())
                .max((f.y[i + 1] + b.y[i + 1]).abs());
        }
    }
    eprintln!("mirror: worst mismatch {worst:e} m of {scale:e} m");
    assert!(
        worst < 1e-4 * scale,
        "mirror mismatch {worst:e} m of {scale:e} m"
    );
    assert!(
        rel(
            backward.metrics.peak_contact_force_n,
            forward.metrics.peak_contact_force_n
        ) < 1e-3
    );
    assert_eq!(forward.metrics.whirl_class, backward.metrics.whirl_class);
}
