//! Circle-in-circle penalty contacts: sleeve in inner race (paper eqs. 10-11) and rotor in
//! sleeve (eqs. 12-13), docs/model.md "Contacts".

use nalgebra::Vector2;

/// Exponent of the penetration in eq. 10.
const EXPONENT: f64 = 10.0 / 9.0;

/// Geometry of one circle-in-circle contact at an instant.
#[derive(Debug, Clone, Copy)]
pub struct Gap {
    /// Unit vector from the outer body's centre to the inner body's centre.
    pub normal: Vector2<f64>,
    /// Centre distance (m).
    pub distance: f64,
    /// Penetration `|d| - clearance` (m): positive in contact.
    pub penetration: f64,
    /// Penetration rate `(v_inner - v_outer) . n` (m/s).
    pub penetration_rate: f64,
}

impl Gap {
    /// The gap of an inner body at `p_in` (velocity `v_in`) inside an outer one at `p_out`.
    pub fn between(
        p_in: Vector2<f64>,
        v_in: Vector2<f64>,
        p_out: Vector2<f64>,
        v_out: Vector2<f64>,
        clearance: f64,
    ) -> Gap {
        let d = p_in - p_out;
        let distance = d.norm();
        // Concentric bodies have no contact direction; any unit vector serves (the force is 0).
        let normal = if distance > 1e-300 {
            d / distance
        } else {
            Vector2::new(1.0, 0.0)
        };
        Gap {
            normal,
            distance,
            penetration: distance - clearance,
            penetration_rate: (v_in - v_out).dot(&normal),
        }
    }
}

/// The Hertz-type contact law `K_c delta^(10/9) (1 + 1.5 alpha delta')` of eqs. 10 and 12.
#[derive(Debug, Clone, Copy)]
pub struct ContactLaw {
    /// `K_c` (N/m^(10/9)).
    pub stiffness: f64,
    /// `alpha` (s/m).
    pub alpha: f64,
}

impl ContactLaw {
    /// Normal force (N) for penetration `delta` and its rate; never negative (a separating
    /// contact does not pull).
    #[inline]
    pub fn force(&self, gap: &Gap) -> f64 {
        if gap.penetration <= 0.0 {
            return 0.0;
        }
        self.damped(self.elastic(gap.penetration), gap.penetration_rate)
    }

    /// The undamped force `K_c delta^(10/9)` (N) at a positive penetration.
    #[inline]
    fn elastic(&self, penetration: f64) -> f64 {
        self.stiffness * penetration.powf(EXPONENT)
    }

    /// The force with its damping factor, from its elastic part and the penetration rate.
    #[inline]
    fn damped(&self, elastic: f64, penetration_rate: f64) -> f64 {
        (elastic * (1.0 + 1.5 * self.alpha * penetration_rate)).max(0.0)
    }

    /// Power (W) the contact's damping dissipates, given `force`, what [`ContactLaw::force`]
    /// gave for `gap`: the force beyond its elastic part times the penetration rate. Never
    /// negative: `1.5 alpha F_el delta'^2` while the force is positive, `-F_el delta'` (with
    /// `delta' < 0`) where the clamp holds it at zero.
    pub fn damping_power(&self, gap: &Gap, force: f64) -> f64 {
        if gap.penetration <= 0.0 {
            return 0.0;
        }
        // The elastic part from the force where it is not clamped: the energy account takes
        // this power twice a step, and the power of the penetration is the costly part.
        let elastic = if force > 0.0 {
            force / (1.0 + 1.5 * self.alpha * gap.penetration_rate)
        } else {
            self.elastic(gap.penetration)
        };
        (force - elastic) * gap.penetration_rate
    }

    /// Elastic energy stored at penetration `delta` (J): the integral of the undamped force.
    pub fn potential(&self, penetration: f64) -> f64 {
        if penetration <= 0.0 {
            0.0
        } else {
            self.stiffness * penetration.powf(EXPONENT + 1.0) / (EXPONENT + 1.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn force_is_zero_out_of_contact_and_never_pulls() {
        let law = ContactLaw {
            stiffness: 5e8,
            alpha: 0.08,
        };
        let gap = |penetration, penetration_rate| Gap {
            normal: Vector2::new(1.0, 0.0),
            distance: 0.0,
            penetration,
            penetration_rate,
        };
        assert_eq!(law.force(&gap(-1e-6, 0.0)), 0.0);
        assert_eq!(law.force(&gap(1e-6, -100.0)), 0.0);
        let f = law.force(&gap(1e-5, 0.0));
        assert!((f - 5e8 * 1e-5f64.powf(10.0 / 9.0)).abs() < 1e-9 * f);
    }

    #[test]
    fn damping_power_is_the_force_beyond_elastic_times_the_rate_and_never_negative() {
        let law = ContactLaw {
            stiffness: 5e8,
            alpha: 0.08,
        };
        let gap = |penetration_rate| Gap {
            normal: Vector2::new(1.0, 0.0),
            distance: 0.0,
            penetration: 1e-6,
            penetration_rate,
        };
        let elastic = 5e8 * 1e-6f64.powf(10.0 / 9.0);
        for rate in [0.5, -0.5] {
            let p = law.damping_power(&gap(rate), law.force(&gap(rate)));
            let expected = 1.5 * 0.08 * elastic * rate * rate;
            assert!((p - expected).abs() < 1e-12 * expected, "{p} vs {expected}");
        }
        // Separating faster than 1 / (1.5 alpha): the force is clamped at zero and the whole
        // elastic force's power is lost.
        let p = law.damping_power(&gap(-20.0), law.force(&gap(-20.0)));
        assert!((p - elastic * 20.0).abs() < 1e-12 * p, "{p}");
        assert_eq!(
            law.damping_power(
                &Gap {
                    penetration: -1e-6,
                    ..gap(1.0)
                },
                0.0
            ),
            0.0
        );
    }

    #[test]
    fn potential_is_the_integral_of_the_force() {
        let law = ContactLaw {
            stiffness: 5e8,
            alpha: 0.0,
        };
        let (d, h) = (2e-5, 1e-10);
        let numeric = (law.potential(d + h) - law.potential(d - h)) / (2.0 * h);
        let force = law.stiffness * d.powf(10.0 / 9.0);
        assert!((numeric - force).abs() < 1e-5 * force);
    }
}
