//! Properties that must hold for any admissible input, checked on random ones.

use crate::common;

use nalgebra::{Complex, SVector, Vector2};
use std::cell::RefCell;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRng, TestRunner};
use rotordrop::integrator::OdeSystem;
use rotordrop::model::bearing::BallSet;
use rotordrop::model::contact::{ContactLaw, Gap};
use rotordrop::model::friction::Friction;
use rotordrop::model::friction::FrictionModel;
use rotordrop::model::levitated::{LevitatedSystem, SteadyState};
use rotordrop::model::DropModel;
use rotordrop::problem::{BearingForm, FrictionLaw};

proptest! {
    // A fixed seed, as for `every_branch`: the same inputs on every run.
    #![proptest_config(ProptestConfig {
        rng_seed: RngSeed::Fixed(1),
        failure_persistence: None,
        ..ProptestConfig::with_cases(64)
    })]

    /// The closed-form steady state satisfies eq. 1 at every instant: its second derivative
    /// equals what eq. 1 gives at its position and velocity.
    #[test]
    fn levitated_closed_form_satisfies_eq1(
        log_kf in 4.0f64..8.0, cf in 0.0f64..10000.0, rpm in -40000.0f64..40000.0, t in 0.0f64..0.01,
    ) {
        let kf = format!("buffer.stiffness_n_per_m={}", 10f64.powf(log_kf));
        let cf = format!("buffer.damping_n_s_per_m={cf}");
        let rpm = format!("rotor.speed_rpm={rpm}");
        let problem = common::paper(&[&kf, &cf, &rpm]);
        let s = SteadyState::of(&problem);
        let w = Complex::new(0.0, s.omega);
        let phase = Complex::from_polar(1.0, s.omega * t);
        let (zr, zs) = (s.rotor_orbit * phase, s.sleeve_orbit * phase);
        let (vr, vs) = (w * zr, w * zs);
        let (ar, a_s) = (w * vr, w * vs);
        let y = SVector::<f64, 8>::from_column_slice(&[
            s.rotor_sag_m + zr.re, zr.im, s.sleeve_sag_m + zs.re, zs.im, vr.re, vr.im, vs.re, vs.im,
        ]);
        let dy = LevitatedSystem::new(&problem).rhs(t, &y);
        let scale = (s.omega * s.omega * s.rotor_orbit.norm()).max(1e-9);
        for (i, expected) in [ar.re, ar.im, a_s.re, a_s.im].iter().enumerate() {
            // Measured: at most 1.2e-13 of the unbalance acceleration, and up to 1.7e-13 m/s^2
            // at speeds near 0: the rounding of spring forces K_f p (K_f up to 1e8 N/m on
            // positions of 1e-4 m) beside gravity's 9.81 m/s^2.
            prop_assert!((dy[4 + i] - expected).abs() < 1e-12 * scale + 1e-11, "entry {}: {} vs {}", i, dy[4 + i], expected);
        }
    }

    /// The Hertz ball force is the gradient of its potential wherever the race is.
    #[test]
    fn hertz_ball_force_has_a_potential(
        x in -2e-5f64..2e-5, y in -2e-5f64..2e-5, theta in 0.0f64..10.0,
    ) {
        let problem = common::paper(&[]);
        let balls = BallSet::new(&problem.catcher_bearing, BearingForm::Hertz);
        let p = Vector2::new(x, y);
        let h = 1e-12;
        let force = balls.reaction(p, Vector2::new(1.0, 0.0), theta).force;
        for (axis, e) in [(0, Vector2::new(h, 0.0)), (1, Vector2::new(0.0, h))] {
            let numeric = (balls.hertz_potential(p + e, theta) - balls.hertz_potential(p - e, theta)) / (2.0 * h);
            // Measured: at most 1.0e-5 N on forces up to 4.5 kN, the rounding of the potential
            // difference over h = 1e-12 m.
            prop_assert!((numeric - force[axis]).abs() < 1e-8 * force.norm() + 5e-5, "axis {}: {} vs {}", axis, numeric, force[axis]);
        }
    }
}

/// Runs `property` on `cases` random inputs from `strategy`; `property` returns which branch
/// of the code under test the input reached, and every one of the `branches` must be reached.
fn every_branch<S: Strategy>(
    cases: u32,
    strategy: S,
    branches: &[&'static str],
    property: impl Fn(S::Value) -> Result<&'static str, TestCaseError>,
) {
    let reached = RefCell::new(vec![0usize; branches.len()]);
    let config = Config {
        failure_persistence: None,
        ..Config::with_cases(cases)
    };
    // A fixed seed: the branch counts, and so the test, do not change from run to run.
    let rng = TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
        .run(&strategy, |input| {
            let branch = property(input)?;
            let i = branches
                .iter()
                .position(|b| *b == branch)
                .expect("known branch");
            reached.borrow_mut()[i] += 1;
            Ok(())
        })
        .unwrap();
    let reached = reached.into_inner();
    eprintln!(
        "branches reached: {:?}",
        branches.iter().zip(&reached).collect::<Vec<_>>()
    );
    for (branch, count) in branches.iter().zip(&reached) {
        assert!(*count > 0, "branch `{branch}` never reached: {reached:?}");
    }
}

/// Contacts push and never pull, vanish out of contact and follow eq. 10 in it; rates down to
/// -10 m/s reach the clamp where the damping term would pull.
#[test]
fn contact_force_follows_eq10_in_contact_and_vanishes_in_separation() {
    let law = ContactLaw {
        stiffness: 5e8,
        alpha: 0.08,
    };
    every_branch(
        512,
        (-1e-5f64..1e-5, -10.0f64..10.0),
        &["separated", "pushing", "clamped"],
        |(penetration, rate)| {
            let gap = Gap {
                normal: Vector2::new(1.0, 0.0),
                distance: 1e-4,
                penetration,
                penetration_rate: rate,
            };
            let f = law.force(&gap);
            prop_assert!(f >= 0.0);
            if penetration <= 0.0 {
                prop_assert_eq!(f, 0.0);
                return Ok("separated");
            }
            let eq10 = 5e8 * penetration.powf(10.0 / 9.0) * (1.0 + 1.5 * 0.08 * rate);
            if eq10 < 0.0 {
                prop_assert_eq!(f, 0.0);
                Ok("clamped")
            } else {
                prop_assert!((f - eq10).abs() <= 1e-12 * eq10, "{} vs {}", f, eq10);
                Ok("pushing")
            }
        },
    );
}

/// Friction never exceeds the static limit, slides with exactly mu_d F_n against the slip,
/// sticks with the force that rolling needs up to mu_s F_n, and breaks away past it. Slip
/// speeds are drawn within 3 windows, so a third of them fall inside the stick window.
#[test]
fn friction_stays_within_coulomb_limits_in_every_branch() {
    let (mu_d, mu_s, window) = (0.2, 0.3, 1e-3);
    every_branch(
        1024,
        (
            -3.0f64..3.0,
            prop_oneof![1 => Just(0.0), 9 => 0.0f64..1e4],
            -1.5f64..1.5,
            any::<bool>(),
        ),
        &[
            "unloaded",
            "sliding",
            "sticking",
            "breaking away",
            "regularised",
        ],
        |(slip_windows, f_n, needed_share, regularised)| {
            let model = FrictionModel {
                law: if regularised {
                    FrictionLaw::Regularised
                } else {
                    FrictionLaw::StickSlip
                },
                mu_dynamic: mu_d,
                mu_static: mu_s,
                window,
                v_reg: 1e-2,
            };
            let v = slip_windows * window;
            let needed = needed_share * mu_s * f_n;
            let Friction { force, stick } = model.force(v, f_n, || needed);
            prop_assert!(force.abs() <= mu_s * f_n + 1e-12);
            let sliding = mu_d * f_n;
            if f_n <= 0.0 {
                prop_assert_eq!(force, 0.0);
                return Ok("unloaded");
            }
            if regularised {
                prop_assert!(!stick && force.abs() <= sliding && force * v >= 0.0);
                return Ok("regularised");
            }
            if v.abs() > window {
                prop_assert!(!stick);
                prop_assert!((force - sliding * v.signum()).abs() < 1e-12 * sliding);
                Ok("sliding")
            } else if needed.abs() <= mu_s * f_n {
                prop_assert!(stick);
                prop_assert_eq!(force, needed);
                Ok("sticking")
            } else {
                prop_assert!(!stick);
                prop_assert!((force - sliding * needed.signum()).abs() < 1e-12 * sliding);
                Ok("breaking away")
            }
        },
    );
}

/// Both catcher-bearing forms: nothing within the radial clearance; beyond it the balls push
/// the race back (the force on the race opposes its displacement), with a positive support
/// stiffness; and a mirrored race position gives the exactly mirrored force.
#[test]
fn both_ball_forms_push_back_beyond_the_clearance_and_mirror_exactly() {
    let problem = common::paper(&[]);
    let cb = &problem.catcher_bearing;
    let gamma = cb.radial_clearance_m;
    let forms = [
        BallSet::new(cb, BearingForm::PaperLinearised),
        BallSet::new(cb, BearingForm::Hertz),
    ];
    every_branch(
        512,
        (
            0.0f64..4.0,
            0.0f64..std::f64::consts::TAU,
            -10.0f64..10.0,
            any::<bool>(),
        ),
        &[
            "paper_linearised free",
            "paper_linearised loaded",
            "hertz free",
            "hertz loaded",
        ],
        |(reach, direction, theta_b, hertz)| {
            let balls = &forms[usize::from(hertz)];
            let n = Vector2::new(direction.cos(), direction.sin());
            let p_b = n * (reach * gamma);
            let r = balls.reaction(p_b, n, theta_b);
            let mirrored = balls.reaction(
                Vector2::new(p_b.x, -p_b.y),
                Vector2::new(n.x, -n.y),
                -theta_b,
            );
            prop_assert_eq!(mirrored.force, Vector2::new(r.force.x, -r.force.y));
            prop_assert_eq!(mirrored.stiffness, r.stiffness);
            let name = if hertz { "hertz" } else { "paper_linearised" };
            if reach <= 1.0 {
                prop_assert_eq!(r.force, Vector2::zeros());
                prop_assert_eq!(r.stiffness, Vector2::zeros());
                return Ok(if hertz {
                    "hertz free"
                } else {
                    "paper_linearised free"
                });
            }
            // Displaced by 1.05 gamma or more, at least one ball is loaded whatever the cage
            // angle (the balls are 30 degrees apart: cos 15 degrees = 0.966).
            if reach >= 1.05 {
                prop_assert!(
                    r.force.dot(&p_b) > 0.0,
                    "{}: {:?} at {:?}",
                    name,
                    r.force,
                    p_b
                );
                prop_assert!(r.stiffness.x >= 0.0 && r.stiffness.y >= 0.0);
                prop_assert!(r.stiffness.x + r.stiffness.y > 0.0);
            }
            Ok(if hertz {
                "hertz loaded"
            } else {
                "paper_linearised loaded"
            })
        },
    );
}

/// A random drop-phase state near both contacts: race displaced by up to 2 gamma per axis,
/// sleeve and rotor each within 5 um of their clearance either way, velocities up to 0.1 m/s,
/// the rotor spinning (slip 0.25 m/s) and the race at rest (so the cage does not turn the ball set, whose
/// Hertz potential then has no torque to account for it).
fn state_near_contact(
    problem: &rotordrop::problem::Problem,
    race: (f64, f64),
    sleeve: (f64, f64),
    rotor: (f64, f64),
    velocities: [f64; 6],
) -> rotordrop::model::State {
    use rotordrop::model::idx;
    let gamma = problem.catcher_bearing.radial_clearance_m;
    let (c, s) = (
        problem.sleeve.race_clearance_m,
        problem.buffer.rotor_clearance_m,
    );
    let p_b = Vector2::new(race.0, race.1) * (2.0 * gamma);
    let at =
        |(angle, off): (f64, f64), gap: f64| Vector2::new(angle.cos(), angle.sin()) * (gap + off);
    let p_s = p_b + at(sleeve, c);
    let p_r = p_s + at(rotor, s);
    let mut y = rotordrop::model::State::zeros();
    for (i, v) in [(idx::RACE, p_b), (idx::SLEEVE, p_s), (idx::ROTOR, p_r)] {
        y[i] = v.x;
        y[i + 1] = v.y;
    }
    for (k, v) in velocities.iter().enumerate() {
        y[idx::ROTOR_V + k] = *v;
    }
    // Slow enough that the spin energy (1 J) leaves the energy's rounding below 1e-7 W in
    // the difference quotient below.
    y[idx::ROTOR_SPIN] = 20.0;
    y[idx::RACE_ANGLE] = 0.7;
    y
}

/// Which contacts a state has: sleeve on race, rotor on buffer stop, balls loaded.
fn contacts(model: &DropModel, y: &rotordrop::model::State) -> &'static str {
    let (_, obs) = model.evaluate(y);
    let race = obs.race_gap.penetration > 0.0;
    let stop = obs.buffer_gap.is_some_and(|g| g.penetration > 0.0);
    let balls = obs.ball_force.norm() > 0.0;
    match (race, stop, balls) {
        (false, false, false) => "free",
        (false, false, true) => "balls",
        (false, true, false) => "stop",
        (false, true, true) => "stop and balls",
        (true, false, false) => "race",
        (true, false, true) => "race and balls",
        (true, true, false) => "race and stop",
        (true, true, true) => "all",
    }
}

const CONTACT_SETS: [&str; 8] = [
    "free",
    "balls",
    "stop",
    "stop and balls",
    "race",
    "race and balls",
    "race and stop",
    "all",
];

/// The rate of change of the mechanical energy along the model's own derivative (W), by a
/// central difference, and the scale of the powers in it (sum of |F . v| over the bodies).
fn energy_rate(model: &DropModel, y: &rotordrop::model::State, masses: [f64; 3]) -> (f64, f64) {
    use rotordrop::model::idx;
    let (dy, _) = model.evaluate(y);
    let h = 1e-8;
    let rate = (model.mechanical_energy(&(y + dy * h)) - model.mechanical_energy(&(y - dy * h)))
        / (2.0 * h);
    let scale: f64 = [idx::ROTOR_V, idx::SLEEVE_V, idx::RACE_V]
        .iter()
        .zip(masses)
        .map(|(&i, m)| m * (dy[i] * y[i]).abs() + m * (dy[i + 1] * y[i + 1]).abs())
        .sum();
    (rate, scale)
}

fn velocity() -> impl Strategy<Value = [f64; 6]> {
    prop::array::uniform6(-0.1f64..0.1)
}

/// A direction and a distance off the clearance, at least 0.1 um from it. The difference
/// quotient moves a penetration by up to v h = 1e-9 m; its truncation error relative to the
/// contact's power grows as (1e-9 m / penetration)^2, and a contact that opens or closes
/// within that reach has a kink.
fn placement() -> impl Strategy<Value = (f64, f64)> {
    (
        0.0f64..std::f64::consts::TAU,
        prop_oneof![-5e-6f64..-1e-7, 1e-7f64..5e-6],
    )
}

/// Checks `holds(rate, scale)` for the energy's rate of change (W) against the power scale at
/// random states near contact of `problem`, reaching every contact combination; returns the
/// largest of `rate / scale` and `-rate / scale`.
fn energy_rates_at_random_states(
    problem: &rotordrop::problem::Problem,
    holds: impl Fn(f64, f64) -> bool,
) -> (f64, f64) {
    let model = DropModel::new(problem);
    let masses = [
        problem.rotor.mass_kg,
        problem.sleeve.mass_kg,
        problem.catcher_bearing.race_mass_kg,
    ];
    let worst = std::cell::Cell::new((f64::NEG_INFINITY, f64::NEG_INFINITY));
    every_branch(
        2048,
        (
            (-1.0f64..1.0, -1.0f64..1.0),
            placement(),
            placement(),
            velocity(),
        ),
        &CONTACT_SETS,
        |(race, sleeve, rotor, v)| {
            let y = state_near_contact(problem, race, sleeve, rotor, v);
            let (rate, scale) = energy_rate(&model, &y, masses);
            let (up, down) = worst.get();
            worst.set((up.max(rate / scale), down.max(-rate / scale)));
            prop_assert!(holds(rate, scale), "dE/dt {} W of {} W", rate, scale);
            Ok(contacts(&model, &y))
        },
    );
    worst.get()
}

/// Without damping, friction, drag or unbalance and with the Hertz balls, the drop equations
/// conserve the energy the model reports, in every combination of contacts.
#[test]
fn conservative_drop_equations_keep_the_energy_in_every_contact_state() {
    let mut overrides = common::CONSERVATIVE.to_vec();
    overrides.push("rotor.speed_rpm=0");
    // Measured: at most 1.2e-7 of the power scale with the fixed seed, 9e-7 over other
    // seeds: the difference quotient's truncation near the shallowest contacts.
    let (up, down) = energy_rates_at_random_states(&common::paper(&overrides), |rate, scale| {
        rate.abs() <= 5e-6 * scale + 1e-9
    });
    eprintln!("largest dE/dt over the power scale: {up:e} up, {down:e} down");
}

/// With every dissipation on (damping, contact damping, the regularised friction with full
/// slip kinematics, so that it opposes the true sliding of the surfaces) the energy never
/// grows: friction and damping take energy out, never in.
#[test]
fn dissipative_drop_equations_never_create_energy() {
    let problem = common::paper(&[
        "rotor.speed_rpm=0",
        "rotor.eccentricity_m=0",
        "model.catcher_bearing=\"hertz\"",
        "model.friction=\"regularised\"",
        "model.slip=\"full\"",
    ]);
    // Allowed the conservative check's numerical error; measured: the largest rate is
    // -4.7e-3 of the power scale with the fixed seed (-2e-3 to -1e-2 over other seeds):
    // every state dissipates.
    let (up, _) =
        energy_rates_at_random_states(&problem, |rate, scale| rate <= 5e-6 * scale + 1e-9);
    eprintln!("largest dE/dt over the power scale: {up:e}");
}
