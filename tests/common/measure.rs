//! The measured figures of every physics check, computed in one place: the tests in
//! `tests/integration/physics.rs` and `tests/integration/paper.rs` assert on them, and the validation document is
//! generated from them, so a documented number and its test cannot come from different code.
//!
//! It depends only on the `rotordrop` crate and std, so that it can be included by path from
//! outside `tests/` (`#[path = "../tests/common/measure.rs"] mod measure;`).
#![allow(dead_code)]

use std::f64::consts::TAU;
use std::path::PathBuf;

use nalgebra::SVector;
use rotordrop::integrator::{integrate, StepLimits, Tolerances};
use rotordrop::measure::{simulate, simulate_from, DropResult};
use rotordrop::metrics::Metrics;
use rotordrop::model::bearing::ball_stiffness as k_n_of;
use rotordrop::model::levitated::{LevitatedSystem, SteadyState};
use rotordrop::model::{idx, DropModel, State};
use rotordrop::problem::{CatcherBearing, Problem, ProblemDoc};
use rotordrop::simulation::{initial_state, Sample};

/// Path of a bundled problem file.
pub fn problem_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("problems")
        .join(name)
}

/// A bundled problem with `--set`-style overrides (`section.key=value`).
pub fn problem(name: &str, overrides: &[&str]) -> Problem {
    let mut doc = ProblemDoc::load(&problem_path(name)).expect("bundled problem loads");
    for o in overrides {
        doc.set_assignment(o).expect("override applies");
    }
    doc.resolve()
        .expect("bundled problem with overrides is valid")
}

/// `problems/paper.toml` with overrides.
pub fn paper(overrides: &[&str]) -> Problem {
    problem("paper.toml", overrides)
}

/// Overrides that remove every dissipation and drive from the model: buffer, race and
/// contact damping, friction, drag and unbalance; the Hertz ball law, which has a potential.
pub const CONSERVATIVE: &[&str] = &[
    "buffer.damping_n_s_per_m=0",
    "catcher_bearing.damping_n_s_per_m=0",
    "contact.damping_alpha_s_per_m=0",
    "contact.friction_dynamic=0",
    "contact.friction_static=0",
    "catcher_bearing.palmgren_f_l=0",
    "catcher_bearing.palmgren_f_0=0",
    "rotor.eccentricity_m=0",
    "model.catcher_bearing=\"hertz\"",
];

/// The first time the rotor speed of `trace` falls to `rest` (rad/s), between samples by
/// linear interpolation.
pub fn crossing(trace: &[Sample], rest: f64) -> f64 {
    let spin = |s: &Sample| s.y[idx::ROTOR_SPIN];
    let i = trace
        .iter()
        .position(|s| spin(s) <= rest)
        .expect("the rotor reaches the rest speed");
    let (a, b) = (&trace[i - 1], &trace[i]);
    a.t + (b.t - a.t) * (spin(a) - rest) / (spin(a) - spin(b))
}

/// Relative difference `|a - b| / |b|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Weight of rotor and sleeve (N).
fn weight(problem: &Problem) -> f64 {
    (problem.rotor.mass_kg + problem.sleeve.mass_kg) * problem.model.gravity_m_per_s2
}

/// Distance of a body's centre from the bearing centre (m).
pub fn radius(s: &Sample, body: usize) -> f64 {
    s.y[body].hypot(s.y[body + 1])
}

/// Closed-form levitated orbit against eq. 1 integrated from rest.
#[derive(Debug, Clone, Copy)]
pub struct LevitatedCheck {
    /// Largest difference of a rotor or sleeve coordinate after 0.2 s (m).
    pub max_error_m: f64,
    /// Radius of the rotor's synchronous orbit (m).
    pub orbit_radius_m: f64,
}

/// Integrates eq. 1 from rest for 0.2 s (rtol 1e-10) and compares with the closed form.
pub fn levitated_vs_integrated() -> LevitatedCheck {
    let problem = paper(&[]);
    let steady = SteadyState::of(&problem);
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
    // The slowest mode decays within a few ms, so 0.2 s leaves nothing of the transient.
    let t_end = 0.2;
    let (y, _) = integrate(
        &LevitatedSystem::new(&problem),
        0.0,
        SVector::zeros(),
        t_end,
        limits,
        &tolerances,
        |_| Ok(()),
    )
    .expect("eq. 1 integrates");
    let phase = nalgebra::Complex::from_polar(1.0, steady.omega * t_end);
    let rotor = steady.rotor_orbit * phase;
    let sleeve = steady.sleeve_orbit * phase;
    let expected = [
        steady.rotor_sag_m + rotor.re,
        rotor.im,
        steady.sleeve_sag_m + sleeve.re,
        sleeve.im,
    ];
    LevitatedCheck {
        max_error_m: (0..4)
            .map(|i| (y[i] - expected[i]).abs())
            .fold(0.0, f64::max),
        orbit_radius_m: steady.rotor_orbit.norm(),
    }
}

/// Rotor and sleeve, not spinning and balanced, settled in the bearing for 1 s.
pub fn settle(form: &str) -> (Problem, State) {
    let problem = paper(&[
        "rotor.speed_rpm=0",
        "rotor.eccentricity_m=0",
        "simulation.duration_s=1.0",
        &format!("model.catcher_bearing=\"{form}\""),
    ]);
    let result = simulate(&problem, true).expect("rest drop runs");
    let y = result.trace().last().expect("trace recorded").y;
    (problem, y)
}

/// The rest state of one catcher-bearing form against the Hertz contact law and the weight.
#[derive(Debug, Clone, Copy)]
pub struct RestCheck {
    /// `"paper_linearised"` or `"hertz"`.
    pub form: &'static str,
    /// Weight of rotor and sleeve (N).
    pub weight_n: f64,
    /// Relative error of the penetration against `((m_r + m_s) g / K_c)^0.9`.
    pub penetration_error: f64,
    /// Relative error of `F_n` against the weight.
    pub contact_force_error: f64,
    /// Relative error of the ball force's X component against the weight.
    pub ball_force_error: f64,
    /// Ball force's Y component over the weight.
    pub ball_force_sideways: f64,
    /// Largest speed left in the body velocities (m/s).
    pub speed_m_per_s: f64,
}

/// Rest in the bearing for both catcher-bearing forms.
pub fn rest_in_bearing() -> Vec<RestCheck> {
    ["paper_linearised", "hertz"]
        .into_iter()
        .map(|form| {
            let (problem, y) = settle(form);
            let weight = weight(&problem);
            let (dy, obs) = DropModel::new(&problem).evaluate(&y);
            let delta = (weight / problem.contact.stiffness_n_per_m10_9).powf(0.9);
            RestCheck {
                form,
                weight_n: weight,
                penetration_error: rel(obs.race_gap.penetration, delta),
                contact_force_error: rel(obs.race_force, weight),
                ball_force_error: rel(obs.ball_force.x, weight),
                ball_force_sideways: obs.ball_force.y.abs() / weight,
                speed_m_per_s: dy.fixed_rows::<6>(0).norm(),
            }
        })
        .collect()
}

/// The settled race deflection of one form against ball sums solved independently.
#[derive(Debug, Clone, Copy)]
pub struct RaceDeflection {
    /// `"paper_linearised"` or `"hertz"`.
    pub form: &'static str,
    /// `X_b` of the settled drop (m).
    pub settled_m: f64,
    /// `Y_b` of the settled drop (m).
    pub settled_y_m: f64,
    /// `X_b` that balances the weight in the ball sums, by bisection (m).
    pub ball_sum_m: f64,
}

/// Race deflection under the weight: Hertz `sum n_cb K_n zeta^1.5 cos psi = W` and paper eq. 7
/// `X_b n_cb 1.5 K_n sum zeta^0.5 cos^2 psi = W`, each solved by bisection, against the drop.
pub fn race_deflection() -> Vec<RaceDeflection> {
    let problem = paper(&[]);
    let cb = &problem.catcher_bearing;
    let weight = weight(&problem);
    let k = f64::from(cb.count) * k_n_of(cb);
    let gamma = cb.radial_clearance_m;
    let balls: Vec<f64> = (0..cb.ball_count)
        .map(|i| TAU * f64::from(i) / f64::from(cb.ball_count))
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
    [
        ("paper_linearised", solve(&linear)),
        ("hertz", solve(&hertz)),
    ]
    .into_iter()
    .map(|(form, ball_sum_m)| {
        let (_, y) = settle(form);
        RaceDeflection {
            form,
            settled_m: y[idx::RACE],
            settled_y_m: y[idx::RACE + 1],
            ball_sum_m,
        }
    })
    .collect()
}

/// `K_n` of the bundled catcher bearing's ball (N/m^1.5), from the Hamrock-Brewe formulas.
pub fn ball_stiffness() -> f64 {
    k_n_of(&paper(&[]).catcher_bearing)
}

/// Energy error of a conservative drop.
#[derive(Debug, Clone, Copy)]
pub struct EnergyDrift {
    /// Largest `|E(t) - E(0)|` over the initial kinetic energy.
    pub drift: f64,
    /// Sleeve - race impacts in the drop.
    pub impacts: u32,
}

/// A conservative 0.05 s drop with oblique impacts at `rtol` and position tolerance
/// `atol_position` (m): the largest energy error relative to the initial kinetic energy.
pub fn energy_drift(rtol: f64, atol_position: f64) -> EnergyDrift {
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
    let result = simulate_from(&problem, y0, true).expect("conservative drop runs");
    let drift = result
        .trace()
        .iter()
        .map(|s| (model.mechanical_energy(&s.y) - e0).abs())
        .fold(0.0, f64::max);
    EnergyDrift {
        drift: drift / kinetic,
        impacts: result.metrics.impacts,
    }
}

/// Palmgren's load and viscous drag terms of the catcher bearings, eqs. 5-6 with the
/// corrections of docs/model.md "Catcher bearing", written out afresh (N m each).
pub fn palmgren_terms(cb: &CatcherBearing, f_n: f64, omega: f64) -> (f64, f64) {
    let n = omega.abs() * 60.0 / TAU;
    let d_m_mm = cb.pitch_diameter_m * 1000.0;
    let t_v = if cb.oil_viscosity_cst * n >= 2000.0 {
        2.0 * 1e-7 * cb.palmgren_f_0 * (cb.oil_viscosity_cst * n).powf(2.0 / 3.0) * d_m_mm.powi(3)
    } else {
        2.0 * 160e-7 * cb.palmgren_f_0 * d_m_mm.powi(3)
    };
    (
        2.0 * cb.palmgren_f_l * (f_n / 2.0) * cb.pitch_diameter_m,
        t_v / 1000.0,
    )
}

/// Palmgren's drag torque `T_b` (N m).
pub fn palmgren(cb: &CatcherBearing, f_n: f64, omega: f64) -> f64 {
    let (load, viscous) = palmgren_terms(cb, f_n, omega);
    load + viscous
}

/// The machine at rest in the bearing, then spinning at 3000 rpm on the race at rest, for
/// 0.5 s; `extra` overrides select the friction variant.
pub fn spin_up_drop(extra: &[&str]) -> (Problem, DropResult) {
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
    let result = simulate_from(&problem, y, true).expect("spin-up runs");
    (problem, result)
}

/// Eq. 16's rolling force at a sample (N).
pub fn eq16(problem: &Problem, s: &Sample) -> f64 {
    let cb = &problem.catcher_bearing;
    let (j_b, j_r) = (cb.race_inertia_kg_m2, problem.rotor.polar_inertia_kg_m2);
    let r_b = cb.bore_diameter_m / 2.0;
    let r_s = r_b - problem.sleeve.race_clearance_m;
    let t_b = palmgren(cb, s.race_force, s.y[idx::RACE_SPIN]);
    j_r * r_b * t_b / (j_r * r_b * r_b + j_b * r_s * r_s)
}

/// The race's spin-up by sliding, then rolling, against eqs. 4 and 16.
#[derive(Debug, Clone, Copy)]
pub struct SpinUp {
    /// Pairs of sample intervals checked while sliding (race faster than 1 rad/s).
    pub sliding_intervals: usize,
    /// Largest relative error of the race's speed gain over a pair of intervals against
    /// Simpson's rule on `(mu_d F_n R_b - T_b) / J_b`.
    pub max_simpson_error: f64,
    /// Smallest share of the Palmgren load term in that net torque over the checked
    /// intervals: the Simpson check must be finer than this to see it.
    pub min_load_term_share: f64,
    /// Sample index at which the surfaces first stick.
    pub rolls_at_sample: usize,
    /// Time at which they first stick (s).
    pub rolls_at_s: f64,
    /// Samples, from 5 after the first stick on, that slip.
    pub slipping_after_rolling: usize,
    /// Largest `|R_s theta_r' - R_b theta_b'|` while rolling (m/s).
    pub max_rolling_slip_m_per_s: f64,
    /// Largest relative error of `F_t` against eq. 16 while rolling.
    pub max_eq16_error: f64,
}

/// Spin-up at 3000 rpm with the default (spin-only, stick-slip) friction.
pub fn spin_up() -> SpinUp {
    let (problem, result) = spin_up_drop(&[]);
    let cb = &problem.catcher_bearing;
    let (mu_d, j_b) = (problem.contact.friction_dynamic, cb.race_inertia_kg_m2);
    let r_b = cb.bore_diameter_m / 2.0;
    let r_s = r_b - problem.sleeve.race_clearance_m;
    let trace = result.trace();
    let rolls_at_sample = trace
        .iter()
        .position(|s| s.stick)
        .expect("surface speeds match");
    // J_b theta_b'' = mu_d F_n R_b - T_b while sliding.
    let accel = |s: &Sample| {
        (mu_d * s.race_force * r_b - palmgren(cb, s.race_force, s.y[idx::RACE_SPIN])) / j_b
    };
    let (mut sliding_intervals, mut max_simpson_error) = (0, 0.0f64);
    let mut min_load_term_share = f64::INFINITY;
    for w in trace[1..rolls_at_sample - 1].chunks_exact(3) {
        let (a, b, c) = (&w[0], &w[1], &w[2]);
        // Below 1 rad/s the drag's sign ramp (docs/model.md "Friction") is not Palmgren's law.
        if a.y[idx::RACE_SPIN] < 1.0 {
            continue;
        }
        let gain = c.y[idx::RACE_SPIN] - a.y[idx::RACE_SPIN];
        let expected = (c.t - a.t) / 6.0 * (accel(a) + 4.0 * accel(b) + accel(c));
        max_simpson_error = max_simpson_error.max(rel(gain, expected));
        let load = palmgren_terms(cb, b.race_force, b.y[idx::RACE_SPIN]).0;
        min_load_term_share = min_load_term_share.min(load / (accel(b) * j_b));
        sliding_intervals += 1;
    }
    let rolling = &trace[rolls_at_sample + 5..];
    SpinUp {
        sliding_intervals,
        max_simpson_error,
        min_load_term_share,
        rolls_at_sample,
        rolls_at_s: trace[rolls_at_sample].t,
        slipping_after_rolling: rolling.iter().filter(|s| !s.stick).count(),
        max_rolling_slip_m_per_s: rolling
            .iter()
            .map(|s| (r_s * s.y[idx::ROTOR_SPIN] - r_b * s.y[idx::RACE_SPIN]).abs())
            .fold(0.0, f64::max),
        max_eq16_error: rolling
            .iter()
            .map(|s| rel(s.friction_force, eq16(&problem, s)))
            .fold(0.0, f64::max),
    }
}

/// The same spin-up with the three friction variants.
#[derive(Debug, Clone, Copy)]
pub struct FrictionVariants {
    /// Stick-slip, spin-only slip: first time the slip falls inside the stick window (s).
    pub rolls_spin_only_s: f64,
    /// Stick-slip, full slip: same (s).
    pub rolls_full_slip_s: f64,
    /// Regularised `tanh` law: first time the slip falls below 3 `v_reg` (s).
    pub rolls_tanh_s: f64,
    /// Full slip sticks at the end, with its slip inside the window.
    pub full_slip_sticks_at_end: bool,
    /// Relative error of the full-slip rolling force against eq. 16 at the end.
    pub full_slip_eq16_error: f64,
    /// Relative error of the full-slip rolling force against eq. 16, both averaged over the
    /// last 0.1 s.
    pub full_slip_mean_eq16_error: f64,
    /// Relative error of the `tanh` law's force against eq. 16 at the end.
    pub tanh_eq16_error: f64,
}

/// Spin-up with spin-only and full slip (stick-slip) and with the regularised law.
pub fn friction_variants() -> FrictionVariants {
    let rolls_at = |r: &DropResult, limit: f64| {
        r.trace()
            .iter()
            .find(|s| s.slip_velocity.abs() < limit)
            .map(|s| s.t)
            .expect("surface speeds match")
    };
    let (problem, base) = spin_up_drop(&[]);
    let window = problem.contact.stick_window_m_per_s;
    let (full_problem, full) = spin_up_drop(&["model.slip=\"full\""]);
    let (tanh_problem, tanh) = spin_up_drop(&["model.friction=\"regularised\""]);
    let v_reg = tanh_problem.contact.regularisation_speed_m_per_s;
    let last = |r: &DropResult| *r.trace().last().expect("trace recorded");
    let (f, t) = (last(&full), last(&tanh));
    FrictionVariants {
        rolls_spin_only_s: rolls_at(&base, window),
        rolls_full_slip_s: rolls_at(&full, window),
        rolls_tanh_s: rolls_at(&tanh, 3.0 * v_reg),
        full_slip_sticks_at_end: f.stick && f.slip_velocity.abs() <= window,
        full_slip_eq16_error: rel(f.friction_force, eq16(&full_problem, &f)),
        full_slip_mean_eq16_error: {
            let late = full.trace().iter().filter(|s| s.t >= 0.4);
            let (force, rolling) = late.fold((0.0, 0.0), |(a, b), s| {
                (a + s.friction_force, b + eq16(&full_problem, s))
            });
            rel(force, rolling)
        },
        tanh_eq16_error: rel(t.friction_force, eq16(&tanh_problem, &t)),
    }
}

/// A drop against its mirror image (spin reversed).
#[derive(Debug, Clone)]
pub struct Mirror {
    /// Largest mismatch of a rotor or sleeve coordinate, `Y` negated (m).
    pub max_position_mismatch_m: f64,
    /// Largest rotor radius of the forward drop (m).
    pub orbit_radius_m: f64,
    /// Relative difference of the peak contact forces.
    pub peak_force_difference: f64,
    /// Metrics of the forward and the reversed drop.
    pub forward: Metrics,
    /// Metrics of the drop with the spin reversed.
    pub backward: Metrics,
}

/// The bundled drop with `extra` overrides over 0.03 s (rtol 1e-8) at +20000 and -20000 rpm.
pub fn mirror(extra: &[&str]) -> Mirror {
    let run = |rpm: &str| {
        let mut overrides = vec![
            rpm,
            "simulation.duration_s=0.03",
            "simulation.rtol=1e-8",
            "simulation.atol_position_m=1e-13",
        ];
        overrides.extend(extra);
        let problem = paper(&overrides);
        simulate(&problem, true).expect("mirror drop runs")
    };
    let forward = run("rotor.speed_rpm=20000");
    let backward = run("rotor.speed_rpm=-20000");
    let mut worst: f64 = 0.0;
    for (f, b) in forward.trace().iter().zip(backward.trace()) {
        for i in [idx::ROTOR, idx::SLEEVE] {
            worst = worst
                .max((f.y[i] - b.y[i]).abs())
                .max((f.y[i + 1] + b.y[i + 1]).abs());
        }
    }
    Mirror {
        max_position_mismatch_m: worst,
        orbit_radius_m: forward.metrics.max_rotor_radius_m,
        peak_force_difference: rel(
            backward.metrics.peak_contact_force_n,
            forward.metrics.peak_contact_force_n,
        ),
        forward: forward.metrics,
        backward: backward.metrics,
    }
}

/// The paper's Fig. 5(a) design: `K_f` 5e4 N/m, `C_f` 0, 20000 rpm, 0.1 s.
pub fn fig5a() -> Metrics {
    simulate(
        &paper(&["buffer.stiffness_n_per_m=5e4", "buffer.damping_n_s_per_m=0"]),
        false,
    )
    .expect("Fig. 5(a) drop runs")
    .metrics
}

/// The Fig. 5(a) drop cut at 40 ms, so that its classification window is 20-40 ms.
pub fn fig5a_first_40ms() -> Metrics {
    simulate(
        &paper(&[
            "buffer.stiffness_n_per_m=5e4",
            "buffer.damping_n_s_per_m=0",
            "simulation.duration_s=0.04",
        ]),
        false,
    )
    .expect("Fig. 5(a) drop runs")
    .metrics
}

/// The paper's Fig. 5(b) design and where the sleeve stays at the end.
#[derive(Debug, Clone)]
pub struct Fig5b {
    /// The drop's metrics.
    pub metrics: Metrics,
    /// Largest `|Y_s - Y_b| / (X_s - X_b)` over the last 20 ms: below 1 the sleeve stays in
    /// the bottom quadrant of the race (negative if it ever leaves the lower half).
    pub max_side_over_depth: f64,
}

/// `problems/paper.toml` as bundled: `K_f` 1e6 N/m, `C_f` 2000 N s/m, 20000 rpm, 0.1 s.
pub fn fig5b() -> Fig5b {
    let result = simulate(&paper(&[]), true).expect("Fig. 5(b) drop runs");
    let max_side_over_depth = result
        .trace()
        .iter()
        .filter(|s| s.t > 0.08)
        .map(|s| {
            let dx = s.y[idx::SLEEVE] - s.y[idx::RACE];
            let dy = s.y[idx::SLEEVE + 1] - s.y[idx::RACE + 1];
            if dx > 0.0 {
                dy.abs() / dx
            } else {
                f64::INFINITY
            }
        })
        .fold(0.0, f64::max);
    Fig5b {
        metrics: result.metrics,
        max_side_over_depth,
    }
}

/// The machine without buffer (Fig. 6).
#[derive(Debug, Clone)]
pub struct Fig6 {
    /// The drop's metrics.
    pub metrics: Metrics,
    /// Largest rotor radius in 0-40, 40-70 and 70-100 ms (m).
    pub radius_peaks_m: [f64; 3],
}

/// `problems/no-buffer.toml`: 20000 rpm, 0.1 s.
pub fn fig6() -> Fig6 {
    let result = simulate(&problem("no-buffer.toml", &[]), true).expect("Fig. 6 drop runs");
    let peak_in = |from: f64, to: f64| {
        result
            .trace()
            .iter()
            .filter(|s| s.t >= from && s.t < to)
            .map(|s| radius(s, idx::ROTOR))
            .fold(0.0, f64::max)
    };
    Fig6 {
        radius_peaks_m: [peak_in(0.0, 0.04), peak_in(0.04, 0.07), peak_in(0.07, 0.1)],
        metrics: result.metrics,
    }
}

/// The bundled drop at one tolerance against the reference.
#[derive(Debug, Clone, Copy)]
pub struct ConvergenceRow {
    /// `simulation.rtol` (positions at 1e-5 of it in m, velocities at 0.1 of it in m/s).
    pub rtol: f64,
    /// Peak contact force (N).
    pub peak_n: f64,
    /// Relative difference of the peak from the reference.
    pub peak_error: f64,
    /// Relative difference of the first-impact peak from the reference.
    pub first_impact_error: f64,
    /// Accepted steps.
    pub steps: u64,
}

/// Convergence of the bundled drop's peak force with the tolerance.
#[derive(Debug, Clone)]
pub struct Convergence {
    /// Peak contact force at rtol 1e-9 (N).
    pub reference_peak_n: f64,
    /// First-impact peak at rtol 1e-9 (N).
    pub reference_first_impact_n: f64,
    /// rtol 1e-6, 1e-7 and 1e-8 against the reference.
    pub rows: Vec<ConvergenceRow>,
    /// Relative difference of the bundled problem's peak (its own tolerances) from the
    /// reference.
    pub bundled_peak_error: f64,
}

/// The bundled drop at rtol 1e-6 to 1e-9.
pub fn peak_force_convergence() -> Convergence {
    let at = |rtol: f64| {
        let overrides = [
            format!("simulation.rtol={rtol}"),
            format!("simulation.atol_position_m={}", rtol * 1e-5),
            format!("simulation.atol_velocity_m_per_s={}", rtol * 0.1),
        ];
        let refs: Vec<&str> = overrides.iter().map(String::as_str).collect();
        simulate(&paper(&refs), false)
            .expect("convergence drop runs")
            .metrics
    };
    let reference = at(1e-9);
    let rows = [1e-6, 1e-7, 1e-8]
        .into_iter()
        .map(|rtol| {
            let m = at(rtol);
            ConvergenceRow {
                rtol,
                peak_n: m.peak_contact_force_n,
                peak_error: rel(m.peak_contact_force_n, reference.peak_contact_force_n),
                first_impact_error: rel(m.first_impact_peak_n, reference.first_impact_peak_n),
                steps: m.steps_accepted,
            }
        })
        .collect();
    let bundled = simulate(&paper(&[]), false)
        .expect("bundled drop runs")
        .metrics;
    Convergence {
        reference_peak_n: reference.peak_contact_force_n,
        reference_first_impact_n: reference.first_impact_peak_n,
        rows,
        bundled_peak_error: rel(bundled.peak_contact_force_n, reference.peak_contact_force_n),
    }
}

/// The pre-drop border `K_f = m_s g / (c - (m_r + m_s) g / K_mb)` of docs/model.md "Levitated phase", and the
/// levitated orbit's clearance margin either side of it.
#[derive(Debug, Clone, Copy)]
pub struct PreDropBorder {
    /// The border (N/m) from the bundled problem's parameters.
    pub border_n_per_m: f64,
    /// How far the Fig. 5(a) design's 5e4 N/m lies below it, relative.
    pub fig5a_below_border: f64,
    /// Margin of the balanced rotor (`e_r` = 0) at 0.1 % below the border.
    pub balanced_margin_below: f64,
    /// Margin of the balanced rotor at 0.1 % above the border.
    pub balanced_margin_above: f64,
    /// Margin of the Fig. 5(a) design, with the bundled unbalance.
    pub fig5a_margin: f64,
    /// Margin with the bundled unbalance and `C_f` = 0 at 1 % above the border.
    pub unbalanced_margin_above: f64,
}

/// The pre-drop margin (`pre_drop_clearance_margin`) of the bundled problem with overrides.
pub fn pre_drop_margin(overrides: &[&str]) -> f64 {
    let problem = paper(overrides);
    SteadyState::of(&problem).pre_drop(&problem).margin
}

/// `K_f` (N/m) and `C_f` (N s/m) overrides.
fn buffer(k_f: f64, c_f: f64) -> [String; 2] {
    [
        format!("buffer.stiffness_n_per_m={k_f}"),
        format!("buffer.damping_n_s_per_m={c_f}"),
    ]
}

/// The bundled problem's pre-drop margins around the border, balanced and unbalanced.
pub fn pre_drop_border() -> PreDropBorder {
    let p = paper(&[]);
    let g = p.model.gravity_m_per_s2;
    let (m_r, m_s) = (p.rotor.mass_kg, p.sleeve.mass_kg);
    let border = m_s * g / (p.sleeve.race_clearance_m - (m_r + m_s) * g / p.amb.stiffness_n_per_m);
    let margin = |k_f: f64, balanced: bool| {
        let [k, c] = buffer(k_f, 0.0);
        let mut o = vec![k.as_str(), c.as_str()];
        if balanced {
            o.push("rotor.eccentricity_m=0");
        }
        pre_drop_margin(&o)
    };
    PreDropBorder {
        border_n_per_m: border,
        fig5a_below_border: (border - 5e4) / border,
        balanced_margin_below: margin(border * (1.0 - 1e-3), true),
        balanced_margin_above: margin(border * (1.0 + 1e-3), true),
        fig5a_margin: margin(5e4, false),
        unbalanced_margin_above: margin(border * 1.01, false),
    }
}

/// A machine at rest (no spin, balanced) with an overdamped buffer, settled for 1 s.
#[derive(Debug, Clone, Copy)]
pub struct BufferRest {
    /// `K_f` (N/m).
    pub k_f: f64,
    /// Rotor - sleeve contact episodes.
    pub collisions: u32,
    /// Rotor - sleeve gap `s - |p_r - p_s|` at the end (m; negative in contact).
    pub final_gap_m: f64,
    /// Smallest gap over the drop (m).
    pub min_gap_m: f64,
}

/// The static collision border `K_f = m_r g / s` of docs/model.md "Levitated phase" and rest either side of it.
#[derive(Debug, Clone, Copy)]
pub struct CollisionBorder {
    /// The border (N/m) from the bundled problem's parameters.
    pub border_n_per_m: f64,
    /// At rest with `K_f` 2 % below the border.
    pub below: BufferRest,
    /// At rest with `K_f` 2 % above the border.
    pub above: BufferRest,
    /// Rotor - sleeve collisions of the bundled 20000 rpm drop with `K_f` 10 % below the
    /// border (`C_f` 2000 N s/m).
    pub drop_below_collisions: u32,
}

/// Rest on an overdamped buffer (`C_f` 1e4 N s/m: damping ratio 4.5 at the border).
pub fn buffer_rest(k_f: f64) -> BufferRest {
    let [k, c] = buffer(k_f, 1e4);
    let problem = paper(&[
        &k,
        &c,
        "rotor.speed_rpm=0",
        "rotor.eccentricity_m=0",
        "simulation.duration_s=1.0",
    ]);
    let result = simulate(&problem, true).expect("rest drop runs");
    let y = result.trace().last().expect("trace recorded").y;
    let d = (y[idx::ROTOR] - y[idx::SLEEVE]).hypot(y[idx::ROTOR + 1] - y[idx::SLEEVE + 1]);
    BufferRest {
        k_f,
        collisions: result.metrics.rotor_sleeve_collisions,
        final_gap_m: problem.buffer.rotor_clearance_m - d,
        min_gap_m: result.metrics.min_rotor_sleeve_gap_m.expect("has a buffer"),
    }
}

/// Rest either side of the static collision border, and a real drop below it.
pub fn collision_border() -> CollisionBorder {
    let p = paper(&[]);
    let border = p.rotor.mass_kg * p.model.gravity_m_per_s2 / p.buffer.rotor_clearance_m;
    let [k, c] = buffer(0.9 * border, 2000.0);
    let drop = simulate(&paper(&[&k, &c]), false).expect("drop runs");
    CollisionBorder {
        border_n_per_m: border,
        below: buffer_rest(0.98 * border),
        above: buffer_rest(1.02 * border),
        drop_below_collisions: drop.metrics.rotor_sleeve_collisions,
    }
}

/// The levitated sleeve mode's resonance near `K_f = m_s omega^2` with `C_f` = 0 (docs/model.md "Levitated phase").
#[derive(Debug, Clone, Copy)]
pub struct BufferResonance {
    /// `m_s omega^2` at the bundled 20000 rpm (N/m).
    pub k_resonance_n_per_m: f64,
    /// `K_f` of the largest levitated sleeve orbit with `C_f` = 0, searched over 0.5-2 times
    /// `m_s omega^2` (N/m).
    pub orbit_peak_k_n_per_m: f64,
    /// Pre-drop margins at 0.5, 1 and 2 times `m_s omega^2`, `C_f` = 0.
    pub margins: [f64; 3],
    /// Pre-drop margin at `m_s omega^2` with the bundled `C_f` = 2000 N s/m.
    pub damped_margin: f64,
}

/// The levitated orbit around the buffer resonance.
pub fn buffer_resonance() -> BufferResonance {
    let p = paper(&[]);
    let omega = p.spin_speed_rad_per_s();
    let k_r = p.sleeve.mass_kg * omega * omega;
    let orbit = |k_f: f64| {
        let [k, c] = buffer(k_f, 0.0);
        SteadyState::of(&paper(&[&k, &c])).sleeve_orbit.norm()
    };
    // Golden-section search of the orbit's peak in ln K_f.
    let (mut lo, mut hi) = ((0.5 * k_r).ln(), (2.0 * k_r).ln());
    let r = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let (a, b) = (hi - r * (hi - lo), lo + r * (hi - lo));
        if orbit(a.exp()) > orbit(b.exp()) {
            hi = b
        } else {
            lo = a
        }
    }
    let margin = |scale: f64, c_f: f64| {
        let [k, c] = buffer(scale * k_r, c_f);
        pre_drop_margin(&[&k, &c])
    };
    BufferResonance {
        k_resonance_n_per_m: k_r,
        orbit_peak_k_n_per_m: (0.5 * (lo + hi)).exp(),
        margins: [margin(0.5, 0.0), margin(1.0, 0.0), margin(2.0, 0.0)],
        damped_margin: margin(1.0, 2000.0),
    }
}

/// The bundled drop without any dissipation or drive (`CONSERVATIVE`): nothing takes the
/// energy of the fall away, so the sleeve keeps bouncing.
pub fn bouncing_without_dissipation() -> Metrics {
    simulate(&paper(CONSERVATIVE), false)
        .expect("conservative drop runs")
        .metrics
}

/// The machine without buffer, frictionless, with `e_r` = 30 um at 20000 rpm: the unbalance
/// force (12 times the weight) turns with the spin and carries the rotor round the race.
pub fn forward_whirl_from_heavy_unbalance() -> Metrics {
    simulate(
        &problem(
            "no-buffer.toml",
            &[
                "contact.friction_dynamic=0",
                "contact.friction_static=0",
                "rotor.eccentricity_m=30e-6",
            ],
        ),
        false,
    )
    .expect("unbalanced drop runs")
    .metrics
}
