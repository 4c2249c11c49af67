//! Properties that must hold for any admissible input, checked on random ones.

mod common;

use nalgebra::{Complex, SVector, Vector2};
use proptest::prelude::*;
use rotordrop::integrator::OdeSystem;
use rotordrop::model::bearing::BallSet;
use rotordrop::model::contact::{ContactLaw, Gap};
use rotordrop::model::friction::FrictionModel;
use rotordrop::model::levitated::{LevitatedSystem, SteadyState};
use rotordrop::problem::{BearingForm, FrictionLaw};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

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
            prop_assert!((dy[4 + i] - expected).abs() < 1e-6 * scale + 1e-9, "entry {}: {} vs {}", i, dy[4 + i], expected);
        }
    }

    /// Contacts push and never pull, and vanish out of contact.
    #[test]
    fn contact_force_is_never_negative(penetration in -1e-4f64..1e-4, rate in -10.0f64..10.0) {
        let law = ContactLaw { stiffness: 5e8, alpha: 0.08 };
        let gap = Gap { normal: Vector2::new(1.0, 0.0), distance: 1e-4, penetration, penetration_rate: rate };
        let f = law.force(&gap);
        prop_assert!(f >= 0.0);
        if penetration <= 0.0 {
            prop_assert_eq!(f, 0.0);
        }
    }

    /// Friction never exceeds the static limit, and slides with exactly mu_d F_n.
    #[test]
    fn friction_stays_within_coulomb_limits(
        v in -1.0f64..1.0, f_n in 0.0f64..1e4, needed in -1e4f64..1e4, regularised in any::<bool>(),
    ) {
        let model = FrictionModel {
            law: if regularised { FrictionLaw::Regularised } else { FrictionLaw::StickSlip },
            mu_dynamic: 0.2,
            mu_static: 0.3,
            window: 1e-3,
            v_reg: 1e-2,
        };
        let f = model.force(v, f_n, || needed);
        prop_assert!(f.force.abs() <= 0.3 * f_n + 1e-12);
        if !f.stick && !regularised {
            prop_assert!((f.force.abs() - 0.2 * f_n).abs() < 1e-9 * f_n.max(1.0));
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
            prop_assert!((numeric - force[axis]).abs() < 1e-4 * force.norm() + 1e-3, "axis {}: {} vs {}", axis, numeric, force[axis]);
        }
    }
}
