//! Checks of the two-plane model against what is known without it: the planar model it must
//! reduce to, the lever rule, the whirl frequencies of a gyroscopic rotor on two springs, free
//! nutation, energy and axial angular momentum, and mirror symmetry.

use nalgebra::{Complex, SVector};

use super::levitated::LevitatedTwoPlane;
use super::{idx, state_kind, State, TwoPlaneModel, N};
use crate::integrator::{integrate, OdeSystem};
use crate::model::{DropModel, StateKind};
use crate::problem::{BearingForm, Problem, ProblemDoc, Simulation, TwoPlane};
use crate::simulation::{step_limits, tolerances};

fn paper(rpm: f64) -> Problem {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
    let mut doc = ProblemDoc::load(&path).expect("bundled problem loads");
    doc.set_assignment(&format!("rotor.speed_rpm={rpm}"))
        .expect("speed override applies");
    doc.resolve().expect("bundled problem is valid")
}

/// The planar problem as a symmetric two-plane rotor, planes 0.1 m either side of the mass
/// centre, with a slender rotor's transverse inertia.
fn symmetric(problem: &Problem, half_span: f64) -> TwoPlane {
    let transverse = problem.rotor.mass_kg * (4.0 * half_span).powi(2) / 12.0;
    TwoPlane::symmetric(problem, half_span, transverse)
}

/// Integrates `system` to `t_end`, calling `sample(t, y)` at the end of every accepted step
/// and at `between` points inside it.
fn run<const M: usize, S: OdeSystem<M>>(
    system: &S,
    y0: SVector<f64, M>,
    t_end: f64,
    sim: &Simulation,
    kind: impl Fn(usize) -> StateKind,
    between: usize,
    mut sample: impl FnMut(f64, &SVector<f64, M>),
) -> SVector<f64, M> {
    let tol = tolerances(sim, kind);
    integrate(system, 0.0, y0, t_end, step_limits(sim), &tol, |step| {
        for j in 1..=between {
            let t = step.t0 + (step.t1 - step.t0) * j as f64 / (between + 1) as f64;
            sample(t, &step.interpolate(t));
        }
        sample(step.t1, step.y1);
        Ok(())
    })
    .expect("the drop integrates")
    .0
}

/// Integrates the two-plane `model` from `y0` to `t_end` with the settings of `sim`: the end
/// state.
fn run_to(model: &TwoPlaneModel, y0: State, t_end: f64, sim: &Simulation) -> State {
    run(model, y0, t_end, sim, state_kind, 0, |_, _| {})
}

#[test]
fn symmetric_rotor_reproduces_the_planar_drop_with_half_the_force_on_each_bearing() {
    for rpm in [20000.0, 30000.0] {
        let problem = paper(rpm);
        let planar = DropModel::new(&problem);
        let steady = crate::model::levitated::SteadyState::of(&problem);
        let y0 = crate::simulation::initial_state(&problem, &steady);
        let sim = &problem.simulation;
        let mut planar_peak = 0.0f64;
        run(
            &planar,
            y0,
            0.1,
            sim,
            crate::model::state_kind,
            4,
            |_, y| {
                planar_peak = planar_peak.max(planar.evaluate(y).1.race_force);
            },
        );

        let machine = symmetric(&problem, 0.1);
        let two = TwoPlaneModel::new(&machine, &problem.model);
        let y0 = LevitatedTwoPlane::new(&machine, &problem.model)
            .steady_state()
            .initial_state(0.0);
        let mut peaks = [0.0f64; 2];
        let mut max_slope = 0.0f64;
        run(&two, y0, 0.1, sim, state_kind, 4, |_, y| {
            let obs = two.evaluate(y).1;
            for k in 0..2 {
                peaks[k] = peaks[k].max(obs[k].race_force);
            }
            max_slope = max_slope.max((y[idx::ROTOR[1]] - y[idx::ROTOR[0]]).abs());
        });
        // Measured: 417.361 N planar against 2 x 208.674 N at 20000 rpm (3.2e-5), 224.909 N
        // against 2 x 112.469 N at 30000 rpm (1.3e-4); the planes stay level to 5e-19 m.
        eprintln!("{rpm} rpm: planar {planar_peak} N, planes {peaks:?} N, tilt {max_slope:e} m");
        for peak in peaks {
            let error = (2.0 * peak - planar_peak).abs() / planar_peak;
            assert!(
                error < 5e-3,
                "{rpm} rpm: {peak} N per plane, planar {planar_peak} N"
            );
        }
    }
}

#[test]
fn levitated_sag_and_orbit_of_the_symmetric_rotor_are_the_planar_ones() {
    let problem = paper(20000.0);
    let planar = crate::model::levitated::SteadyState::of(&problem);
    let steady = LevitatedTwoPlane::new(&symmetric(&problem, 0.1), &problem.model).steady_state();
    for k in 0..2 {
        let (rotor_sag, rotor_orbit) = steady.rotor_at(k);
        let (sleeve_sag, sleeve_orbit) = steady.sleeve_at(k);
        assert!((rotor_sag - planar.rotor_sag_m).abs() < 1e-12 * planar.rotor_sag_m);
        assert!((sleeve_sag - planar.sleeve_sag_m).abs() < 1e-12 * planar.sleeve_sag_m);
        assert!((rotor_orbit - planar.rotor_orbit).norm() < 1e-12 * planar.rotor_orbit.norm());
        assert!((sleeve_orbit - planar.sleeve_orbit).norm() < 1e-12 * planar.sleeve_orbit.norm());
    }
}

/// A two-plane machine whose mass centre sits `offset` (m) from midway between planes `span`
/// apart, with the paper's planes.
fn offset_machine(offset: f64, span: f64) -> (Problem, TwoPlane) {
    let problem = paper(20000.0);
    let mut machine = symmetric(&problem, span / 2.0);
    machine.rotor.mass_centre_m = offset;
    (problem, machine)
}

#[test]
fn rest_loads_split_between_the_bearings_by_the_lever_rule() {
    let (mut problem, mut machine) = offset_machine(0.07, 0.4);
    machine.rotor.speed_rpm = 0.0;
    machine.rotor.eccentricity_m = 0.0;
    for plane in [&mut machine.a, &mut machine.b] {
        plane.contact.damping_alpha_s_per_m = 1.0;
        plane.buffer.damping_n_s_per_m = 3000.0;
    }
    problem.model.catcher_bearing = BearingForm::Hertz;
    let model = TwoPlaneModel::new(&machine, &problem.model);
    let y = run(
        &model,
        State::zeros(),
        1.0,
        &problem.simulation,
        state_kind,
        0,
        |_, _| {},
    );
    let obs = model.evaluate(&y).1;
    let g = problem.model.gravity_m_per_s2;
    let [za, zb] = model.plane_positions();
    let weight = machine.rotor.mass_kg * g;
    let expected = [
        weight * zb / (zb - za) + machine.a.sleeve.mass_kg * g,
        weight * -za / (zb - za) + machine.b.sleeve.mass_kg * g,
    ];
    eprintln!(
        "rest loads {:?} N, lever rule {expected:?} N",
        obs.map(|o| o.race_force)
    );
    for k in 0..2 {
        let error = (obs[k].race_force - expected[k]).abs() / expected[k];
        assert!(
            error < 1e-4,
            "plane {k}: {} N against {} N",
            obs[k].race_force,
            expected[k]
        );
    }
}

/// Real roots of `f` in `[lo, hi]` by bisection on a sign change.
fn root(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(f(lo) * f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn conical_whirl_frequencies_follow_the_gyroscopic_closed_form() {
    // A rotor on two equal undamped AMB springs k at +-l, no buffer, massless sleeves: the
    // cylindrical mode is sqrt(2 k / m) at any speed, and the conical whirl nu solves
    // -I_t nu^2 + I_p Omega nu + 2 k l^2 = 0: forward rising, backward falling with speed.
    let (mut problem, mut machine) = offset_machine(0.0, 0.4);
    problem.model.buffer = crate::problem::BufferKind::None;
    let l = 0.2;
    let k = 1.0e6;
    for plane in [&mut machine.a, &mut machine.b] {
        plane.amb.stiffness_n_per_m = k;
        plane.amb.damping_n_s_per_m = 0.0;
        plane.sleeve.mass_kg = 0.0;
    }
    machine.rotor.transverse_inertia_kg_m2 = 0.05;
    machine.rotor.polar_inertia_kg_m2 = 0.02;
    let (m, i_t, i_p) = (5.0, 0.05, 0.02);
    for rpm in [0.0, 10000.0, 30000.0, -30000.0] {
        machine.rotor.speed_rpm = rpm;
        let omega: f64 = rpm * std::f64::consts::PI / 30.0;
        let levitated = LevitatedTwoPlane::new(&machine, &problem.model);
        let det = |nu: f64| {
            let d = levitated.dynamic_stiffness(nu, omega);
            let det: Complex<f64> = d.determinant();
            assert!(det.im.abs() <= 1e-9 * det.re.abs().max(1.0));
            det.re
        };
        let root_of = |expected: f64| root(det, expected * 0.97, expected * 1.03);
        let cylindrical = (2.0 * k / m).sqrt();
        let disc = (i_p * omega).powi(2) + 8.0 * i_t * k * l * l;
        let forward = (i_p * omega + disc.sqrt()) / (2.0 * i_t);
        let backward = (i_p * omega - disc.sqrt()) / (2.0 * i_t);
        for expected in [cylindrical, -cylindrical, forward, backward] {
            let found = root_of(expected);
            assert!(
                (found - expected).abs() < 1e-9 * expected.abs(),
                "{rpm} rpm: root {found} rad/s, closed form {expected} rad/s"
            );
        }
    }
}

#[test]
fn a_free_spinning_rotor_nutates_forward_at_ip_omega_over_it() {
    // In free flight, I_t q'' - i I_p Omega q' = 0: the slope rate turns forward at
    // I_p Omega / I_t. A wrong gyroscopic sign turns it backward.
    let (mut problem, mut machine) = offset_machine(0.0, 0.4);
    problem.model.buffer = crate::problem::BufferKind::None;
    problem.model.gravity_m_per_s2 = 0.0;
    for plane in [&mut machine.a, &mut machine.b] {
        plane.sleeve.mass_kg = 0.0;
    }
    machine.rotor.eccentricity_m = 0.0;
    machine.rotor.transverse_inertia_kg_m2 = 0.04;
    machine.rotor.polar_inertia_kg_m2 = 0.02;
    let model = TwoPlaneModel::new(&machine, &problem.model);
    let omega = 2000.0;
    let [za, zb] = model.plane_positions();
    let slope_rate = 1e-3;
    let mut y = State::zeros();
    // Slope rate along X only: the plane points move apart along X.
    y[idx::ROTOR[0] + idx::RATE] = slope_rate * za;
    y[idx::ROTOR[1] + idx::RATE] = slope_rate * zb;
    y[idx::ROTOR_SPIN] = omega;
    let t_end = 2e-3;
    let y1 = run_to(&model, y, t_end, &problem.simulation);
    let rate = |i: usize| {
        (y1[idx::ROTOR[1] + idx::RATE + i] - y1[idx::ROTOR[0] + idx::RATE + i]) / (zb - za)
    };
    let found = Complex::new(rate(0), rate(1));
    let expected = Complex::from_polar(slope_rate, 0.02 * omega / 0.04 * t_end);
    assert!(
        (found - expected).norm() < 1e-6 * slope_rate,
        "slope rate {found} against {expected}"
    );
}

/// The paper's machine with the mass centre off midway, under the conservative options:
/// Hertz balls, no damping, friction, drag or unbalance.
fn conservative() -> (Problem, TwoPlane) {
    let (mut problem, mut machine) = offset_machine(0.05, 0.4);
    problem.model.catcher_bearing = BearingForm::Hertz;
    machine.rotor.eccentricity_m = 0.0;
    for plane in [&mut machine.a, &mut machine.b] {
        plane.contact.damping_alpha_s_per_m = 0.0;
        plane.contact.friction_dynamic = 0.0;
        plane.contact.friction_static = 0.0;
        plane.buffer.damping_n_s_per_m = 0.0;
        plane.catcher_bearing.damping_n_s_per_m = 0.0;
        plane.catcher_bearing.palmgren_f_l = 0.0;
        plane.catcher_bearing.palmgren_f_0 = 0.0;
    }
    (problem, machine)
}

/// A drop that starts tilted and whirling, so that both planes and the conical motion work.
fn tilted_start(model: &TwoPlaneModel) -> State {
    let mut y = State::zeros();
    let [za, zb] = model.plane_positions();
    for (k, z) in [za, zb].into_iter().enumerate() {
        y[idx::ROTOR[k] + idx::RATE] = 0.02 + 0.05 * z;
        y[idx::ROTOR[k] + idx::RATE + 1] = 0.03 - 0.1 * z;
        y[idx::SLEEVE[k] + idx::RATE] = 0.02 + 0.05 * z;
        y[idx::SLEEVE[k] + idx::RATE + 1] = 0.03 - 0.1 * z;
    }
    y[idx::ROTOR_SPIN] = 2000.0;
    y
}

#[test]
fn conservative_options_conserve_energy() {
    let (problem, machine) = conservative();
    let model = TwoPlaneModel::new(&machine, &problem.model);
    let y0 = tilted_start(&model);
    let e0 = model.mechanical_energy(&y0);
    let mut impacts = [0usize; 2];
    let mut touching = [false; 2];
    let mut drift = 0.0f64;
    let translational = 0.5 * 5.0 * (0.02f64.powi(2) + 0.03f64.powi(2));
    let mut sim = problem.simulation.clone();
    sim.rtol = 1e-9;
    sim.atol_position_m = 1e-14;
    sim.atol_velocity_m_per_s = 1e-10;
    run(&model, y0, 0.05, &sim, state_kind, 0, |_, y| {
        drift = drift.max((model.mechanical_energy(y) - e0).abs());
        let obs = model.evaluate(y).1;
        for k in 0..2 {
            let now = obs[k].race_force > 0.0;
            impacts[k] += usize::from(now && !touching[k]);
            touching[k] = now;
        }
    });
    // Measured at rtol 1e-9: 6.9e-8 J of 3.25e-3 J (2.1e-5) over 181 and 164 impacts.
    eprintln!("energy drift {drift:e} J of {translational:e} J kinetic, impacts {impacts:?}");
    assert!(impacts[0] >= 3 && impacts[1] >= 3, "{impacts:?}");
    assert!(drift < 1e-4 * translational, "drift {drift:e} J");
}

#[test]
fn axial_angular_momentum_changes_by_the_friction_and_drag_torques() {
    let (problem, mut machine) = conservative();
    for plane in [&mut machine.a, &mut machine.b] {
        plane.contact.friction_dynamic = 0.2;
        plane.contact.friction_static = 0.3;
        plane.catcher_bearing.palmgren_f_l = 0.001;
        plane.catcher_bearing.palmgren_f_0 = 2.0;
    }
    let model = TwoPlaneModel::new(&machine, &problem.model);
    let y0 = tilted_start(&model);
    let h0 = model.axial_momentum(&y0);
    let torque = |y: &State| {
        let obs = model.evaluate(y).1;
        (0..2)
            .map(|k| {
                let plane = &model.planes.planes[k];
                obs[k].friction_force * (plane.r_b - plane.r_s)
                    - plane.drag.torque(obs[k].race_force, y[idx::RACE_SPIN[k]])
            })
            .sum::<f64>()
    };
    // The trapezoidal rule on each step's ends and midpoint (dense output).
    let mut impulse = 0.0;
    let mut last = (0.0, torque(&y0));
    let y1 = run(
        &model,
        y0,
        0.05,
        &problem.simulation,
        state_kind,
        1,
        |t, y| {
            let now = (t, torque(y));
            impulse += 0.5 * (now.0 - last.0) * (now.1 + last.1);
            last = now;
        },
    );
    let change = model.axial_momentum(&y1) - h0;
    let error = (change - impulse).abs();
    eprintln!("momentum change {change:e} kg m^2/s, torque impulse {impulse:e}, error {error:e}");
    // Measured: 1.2e-8 of a 4.5e-4 change (2.7e-5), the quadrature's error over the
    // stick-slip switches.
    assert!(error < 1e-3 * change.abs(), "error {error:e} of {change:e}");
}

#[test]
fn mirror_image_of_a_drop_is_a_drop() {
    let (problem, machine) = offset_machine(0.05, 0.4);
    let mut mirrored = machine.clone();
    mirrored.rotor.speed_rpm = -machine.rotor.speed_rpm;
    let run_of = |m: &TwoPlane| {
        let model = TwoPlaneModel::new(m, &problem.model);
        let y0 = LevitatedTwoPlane::new(m, &problem.model)
            .steady_state()
            .initial_state(0.3);
        run_to(&model, y0, 0.02, &problem.simulation)
    };
    let (y, ym) = (run_of(&machine), run_of(&mirrored));
    // Exact: every force is summed in an order that mirrors with the drop (see
    // BallSet::sum_balls), so the mirror image carries no rounding difference to grow.
    for i in 0..N {
        // Y entries, spin angles and spin speeds change sign; X entries do not.
        let sign = match state_kind(i) {
            StateKind::Angle | StateKind::Spin => -1.0,
            _ if (i % idx::RATE) % 2 == 1 => -1.0,
            _ => 1.0,
        };
        assert_eq!(ym[i], sign * y[i], "entry {i}");
    }
}

#[test]
fn a_free_rotor_spins_about_its_principal_axes() {
    // A free rigid body spins about its mass centre and its principal axis: with static
    // unbalance e and couple unbalance tau (phases 0), its geometric axis circles the fixed
    // mass centre at -e e^(i theta) with slope -tau e^(i theta). Started on that motion, it
    // must stay on it; a wrong sign or size of either unbalance term sets it nutating.
    let (mut problem, mut machine) = offset_machine(0.0, 0.4);
    problem.model.buffer = crate::problem::BufferKind::None;
    problem.model.gravity_m_per_s2 = 0.0;
    for plane in [&mut machine.a, &mut machine.b] {
        plane.sleeve.mass_kg = 0.0;
    }
    let (e, tau, omega) = (10e-6, 1e-4, 2000.0);
    machine.rotor.eccentricity_m = e;
    machine.rotor.couple_unbalance_rad = tau;
    machine.rotor.transverse_inertia_kg_m2 = 0.04;
    machine.rotor.polar_inertia_kg_m2 = 0.02;
    let model = TwoPlaneModel::new(&machine, &problem.model);
    let [za, zb] = model.plane_positions();
    let axis = |theta: f64, z: f64| {
        let p = -Complex::from_polar(e + tau * z, theta);
        (p, Complex::new(0.0, omega) * p)
    };
    let mut y = State::zeros();
    for (k, z) in [za, zb].into_iter().enumerate() {
        let (p, v) = axis(0.0, z);
        y[idx::ROTOR[k]] = p.re;
        y[idx::ROTOR[k] + 1] = p.im;
        y[idx::ROTOR[k] + idx::RATE] = v.re;
        y[idx::ROTOR[k] + idx::RATE + 1] = v.im;
    }
    y[idx::ROTOR_SPIN] = omega;
    let t_end = 5e-3;
    let y1 = run_to(&model, y, t_end, &problem.simulation);
    for (k, z) in [za, zb].into_iter().enumerate() {
        let (p, _) = axis(omega * t_end, z);
        let found = Complex::new(y1[idx::ROTOR[k]], y1[idx::ROTOR[k] + 1]);
        assert!(
            (found - p).norm() < 1e-6 * p.norm(),
            "plane {k}: {found} against {p}"
        );
    }
}
