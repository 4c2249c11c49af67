//! The paper's statements about its Figs. 5 and 6, and the convergence of a drop's peak
//! force with the tolerance.

mod common;

use common::{paper, problem, rel};
use rotordrop::metrics::WhirlClass;
use rotordrop::model::idx;
use rotordrop::simulation::{simulate, Sample};

fn radius(s: &Sample, body: usize) -> f64 {
    s.y[body].hypot(s.y[body + 1])
}

#[test]
fn fig5b_buffer_settles_and_rocks_at_the_bottom_without_collision() {
    // K_f 1e6 N/m, C_f 2000 N s/m, 20000 rpm: the paper's good design.
    let result = simulate(&paper(&[]), true).unwrap();
    let m = &result.metrics;
    assert_eq!(m.whirl_class, WhirlClass::Rocking, "{m:?}");
    assert_eq!(m.rotor_sleeve_collisions, 0);
    assert_eq!(m.peak_rotor_sleeve_force_n, 0.0);
    assert!(!m.pre_drop_contact && !m.cb_overloaded && !m.contact_out_of_range);
    // Settled: in the last 20 ms the sleeve stays in the bottom quarter of the race.
    for s in result.trace.iter().filter(|s| s.t > 0.08) {
        let (dx, dy) = (
            s.y[idx::SLEEVE] - s.y[idx::RACE],
            s.y[idx::SLEEVE + 1] - s.y[idx::RACE + 1],
        );
        assert!(
            dx > 0.0 && dy.abs() < dx,
            "sleeve off the bottom at t = {}",
            s.t
        );
    }
}

#[test]
fn fig5a_soft_undamped_buffer_does_not_settle() {
    let result = simulate(
        &paper(&["buffer.stiffness_n_per_m=5e4", "buffer.damping_n_s_per_m=0"]),
        false,
    )
    .unwrap();
    let m = &result.metrics;
    assert_ne!(m.whirl_class, WhirlClass::Rocking, "{m:?}");
    assert!(m.impacts >= 5, "{} impacts", m.impacts);
    // MODEL.md 2: K_f = 5e4 N/m sits on the border where the levitated sleeve rests on the race.
    assert!(m.pre_drop_contact);
}

#[test]
fn fig6_without_buffer_whirls_backward_with_growing_displacement() {
    let result = simulate(&problem("no-buffer.toml", &[]), true).unwrap();
    let m = &result.metrics;
    assert_eq!(m.whirl_class, WhirlClass::BackwardWhirl, "{m:?}");
    assert!(m.whirl_ratio < 0.0 && m.whirl_revolutions <= -1.0);
    let peak_in = |from: f64, to: f64| {
        result
            .trace
            .iter()
            .filter(|s| s.t >= from && s.t < to)
            .map(|s| radius(s, idx::ROTOR))
            .fold(0.0, f64::max)
    };
    let (first, second, last) = (peak_in(0.0, 0.04), peak_in(0.04, 0.07), peak_in(0.07, 0.1));
    assert!(
        first < second && second < last,
        "radius peaks {first:e}, {second:e}, {last:e}"
    );
    assert!(m.cb_overloaded);
}

#[test]
fn peak_force_converges_as_the_tolerance_tightens() {
    let peak = |rtol: f64| {
        let overrides = [
            format!("simulation.rtol={rtol}"),
            format!("simulation.atol_position_m={}", rtol * 1e-5),
            format!("simulation.atol_velocity_m_per_s={}", rtol * 0.1),
        ];
        let refs: Vec<&str> = overrides.iter().map(String::as_str).collect();
        simulate(&paper(&refs), false).unwrap().metrics
    };
    let reference = peak(1e-9);
    for (rtol, within) in [(1e-6, 5e-3), (1e-7, 1e-3), (1e-8, 5e-4)] {
        let m = peak(rtol);
        let e = rel(m.peak_contact_force_n, reference.peak_contact_force_n);
        eprintln!(
            "rtol {rtol:e}: peak {} N ({e:e} from the 1e-9 reference {} N), {} steps",
            m.peak_contact_force_n, reference.peak_contact_force_n, m.steps_accepted
        );
        assert!(
            e < within,
            "rtol {rtol}: peak {} vs {} ({e:e})",
            m.peak_contact_force_n,
            reference.peak_contact_force_n
        );
        assert!(rel(m.first_impact_peak_n, reference.first_impact_peak_n) < within);
    }
    // The bundled tolerance is the one the peak has converged at (0.5 %).
    let default = simulate(&paper(&[]), false).unwrap().metrics;
    assert!(rel(default.peak_contact_force_n, reference.peak_contact_force_n) < 5e-3);
}
