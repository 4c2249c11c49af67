//! Friction at the sleeve - inner race contact: sliding (eq. 14), rolling (eqs. 15-16) as a
//! Karnopp stick-slip law, and the regularised alternative (docs/model.md "Friction").

use crate::problem::FrictionLaw;

/// The friction state at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction {
    /// `F_t` (N): positive when it brakes the sleeve's positive slip.
    pub force: f64,
    /// Whether sleeve and race roll together (stick).
    pub stick: bool,
}

/// Friction constants.
#[derive(Debug, Clone, Copy)]
pub struct FrictionModel {
    /// Which law.
    pub law: FrictionLaw,
    /// `mu_d`.
    pub mu_dynamic: f64,
    /// `mu_s`.
    pub mu_static: f64,
    /// Half-width of the stick window (m/s).
    pub window: f64,
    /// `v_reg` of the tanh law (m/s).
    pub v_reg: f64,
}

impl FrictionModel {
    /// Friction force for slip velocity `v_slip` and normal force `f_n`.
    ///
    /// `stick_force` gives the force that holds the slip acceleration at zero (eq. 16 for
    /// spin-only slip, the root of `A + B F_t = 0` for full slip); it is evaluated only inside
    /// the stick window.
    #[inline]
    pub fn force(&self, v_slip: f64, f_n: f64, stick_force: impl FnOnce() -> f64) -> Friction {
        self.without_stick(v_slip, f_n)
            .unwrap_or_else(|| self.limit(stick_force(), f_n))
    }

    /// The friction force when it does not depend on the rolling force: no contact, the
    /// regularised law, or a slip outside the stick window. `None` inside the window, where
    /// [`FrictionModel::limit`] decides on the force needed to roll.
    #[inline]
    pub fn without_stick(&self, v_slip: f64, f_n: f64) -> Option<Friction> {
        if f_n <= 0.0 {
            return Some(Friction {
                force: 0.0,
                stick: false,
            });
        }
        match self.law {
            FrictionLaw::Regularised => Some(Friction {
                force: self.mu_dynamic * f_n * (v_slip / self.v_reg).tanh(),
                stick: false,
            }),
            FrictionLaw::StickSlip if v_slip.abs() > self.window => Some(Friction {
                force: self.mu_dynamic * f_n * v_slip.signum(),
                stick: false,
            }),
            FrictionLaw::StickSlip => None,
        }
    }

    /// Karnopp inside the stick window: the surfaces roll together while the force `needed`
    /// for that stays below the static limit; past it they break away with the sliding force
    /// in the direction the slip will take.
    #[inline]
    pub fn limit(&self, needed: f64, f_n: f64) -> Friction {
        if needed.abs() <= self.mu_static * f_n {
            Friction {
                force: needed,
                stick: true,
            }
        } else {
            Friction {
                force: self.mu_dynamic * f_n * needed.signum(),
                stick: false,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(law: FrictionLaw) -> FrictionModel {
        FrictionModel {
            law,
            mu_dynamic: 0.2,
            mu_static: 0.3,
            window: 1e-3,
            v_reg: 1e-2,
        }
    }

    #[test]
    fn sliding_force_opposes_slip() {
        let m = model(FrictionLaw::StickSlip);
        assert_eq!(m.force(1.0, 100.0, || unreachable!()).force, 20.0);
        assert_eq!(m.force(-1.0, 100.0, || unreachable!()).force, -20.0);
        assert_eq!(m.force(1.0, 0.0, || unreachable!()).force, 0.0);
    }

    #[test]
    fn stick_holds_up_to_the_static_limit() {
        let m = model(FrictionLaw::StickSlip);
        let f = m.force(1e-4, 100.0, || 25.0);
        assert_eq!(
            f,
            Friction {
                force: 25.0,
                stick: true
            }
        );
        let f = m.force(1e-4, 100.0, || -35.0);
        assert_eq!(
            f,
            Friction {
                force: -20.0,
                stick: false
            }
        );
    }

    #[test]
    fn regularised_law_tends_to_coulomb() {
        let m = model(FrictionLaw::Regularised);
        assert!((m.force(1.0, 100.0, || 0.0).force - 20.0).abs() < 1e-9);
        assert_eq!(m.force(0.0, 100.0, || 0.0).force, 0.0);
    }
}
