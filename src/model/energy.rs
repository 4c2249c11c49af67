//! Where the drop's energy goes: the power of every dissipation and of every force the
//! mechanical energy has no potential for, and their integrals over a drop (docs/model.md,
//! "Energy accounting").

use serde::{Deserialize, Serialize};

/// The powers (W) at one instant, or their integrals (J) over a step. Dissipations are
/// positive when they take energy out; `unbalance`, `ball_set` and `seals` are the power the
/// unbalance, the ball set and a flexible rotor's seals put in.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Powers {
    /// `F_t` times the full slip velocity: sleeve - race friction.
    pub friction: f64,
    /// Damping of both penalty contacts (sleeve - race and rotor - sleeve).
    pub contact_damping: f64,
    /// `C_f |p_r' - p_s'|^2`.
    pub buffer_damping: f64,
    /// `T_b sgn(theta_b') theta_b'`: Palmgren drag.
    pub drag: f64,
    /// `C_b |p_b'|^2`: race support damping.
    pub support_damping: f64,
    /// `T_br sgn(theta_r') theta_r'`: the rotor's brake.
    pub brake: f64,
    /// `u . p_r'`: the unbalance force on the rotor centre.
    pub unbalance: f64,
    /// Ball-set power the Hertz ball potential does not store: the paper-linearised force's
    /// excess over the Hertz force, and the cage turning the loaded set.
    pub ball_set: f64,
    /// `f . u'` over a flexible rotor's seals: the work of forces the mechanical energy has
    /// no potential for (they depend on the spin and are cross-coupled).
    pub seals: f64,
}

impl Powers {
    /// `a * self + b * other`, term by term.
    fn combine(&self, a: f64, other: &Powers, b: f64) -> Powers {
        Powers {
            friction: a * self.friction + b * other.friction,
            contact_damping: a * self.contact_damping + b * other.contact_damping,
            buffer_damping: a * self.buffer_damping + b * other.buffer_damping,
            drag: a * self.drag + b * other.drag,
            support_damping: a * self.support_damping + b * other.support_damping,
            brake: a * self.brake + b * other.brake,
            unbalance: a * self.unbalance + b * other.unbalance,
            ball_set: a * self.ball_set + b * other.ball_set,
            seals: a * self.seals + b * other.seals,
        }
    }

    /// The dissipated part.
    pub fn dissipated(&self) -> f64 {
        self.friction
            + self.contact_damping
            + self.buffer_damping
            + self.drag
            + self.support_damping
            + self.brake
    }
}

/// The energy account of one drop (J), the JSON `energy` object.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Energy {
    /// Mechanical energy at the drop (`DropModel::mechanical_energy`).
    pub initial_j: f64,
    /// Mechanical energy at the end.
    pub final_j: f64,
    /// Dissipated by sleeve - race friction.
    pub friction_j: f64,
    /// Dissipated by the damping of both contacts.
    pub contact_damping_j: f64,
    /// Dissipated by the buffer damping `C_f`.
    pub buffer_damping_j: f64,
    /// Dissipated by the Palmgren drag torque.
    pub drag_j: f64,
    /// Dissipated by the race support damping `C_b`.
    pub support_damping_j: f64,
    /// Taken out by the rotor's brake `rotor.brake_torque_n_m`.
    #[serde(default)]
    pub brake_j: f64,
    /// Work the unbalance force did on the rotor centre (may be either sign).
    pub unbalance_work_j: f64,
    /// Work of the ball set the Hertz potential does not store (may be either sign).
    pub ball_set_work_j: f64,
    /// Work of a flexible rotor's seals on the shaft (may be either sign; 0 without seals).
    #[serde(default)]
    pub seal_work_j: f64,
    /// `initial + unbalance work + ball-set work + seal work - final - dissipated`: zero but
    /// for the integration and quadrature errors.
    pub balance_error_j: f64,
}

impl Energy {
    /// Everything dissipated (J).
    pub fn dissipated_j(&self) -> f64 {
        self.friction_j
            + self.contact_damping_j
            + self.buffer_damping_j
            + self.drag_j
            + self.support_damping_j
            + self.brake_j
    }
}

/// Integrates the powers over the accepted steps by Simpson's rule on each step (its ends
/// and its midpoint on the integrator's continuous extension).
#[derive(Debug, Clone, Copy)]
pub struct Ledger {
    initial: f64,
    work: Powers,
    last: Powers,
}

impl Ledger {
    /// A ledger starting at mechanical energy `initial` (J) with powers `at_start`.
    pub fn new(initial: f64, at_start: Powers) -> Self {
        Ledger {
            initial,
            work: Powers::default(),
            last: at_start,
        }
    }

    /// Takes in a step of length `h` (s) with powers `middle` at its midpoint and `end` at
    /// its end; its start is the previous step's end. Returns the step's own account (J).
    pub fn step(&mut self, h: f64, middle: &Powers, end: &Powers) -> Powers {
        let ends = self.last.combine(1.0, end, 1.0);
        let simpson = ends.combine(h / 6.0, middle, 4.0 * h / 6.0);
        self.work = self.work.combine(1.0, &simpson, 1.0);
        self.last = *end;
        simpson
    }

    /// The works integrated so far (J).
    pub fn work(&self) -> Powers {
        self.work
    }

    /// Takes in the works `other` integrated: another bearing plane's, over the same steps.
    pub fn absorb(&mut self, other: &Ledger) {
        self.work = self.work.combine(1.0, &other.work, 1.0);
    }

    /// The account once the drop ends with mechanical energy `final_j` (J).
    pub fn finish(&self, final_j: f64) -> Energy {
        let w = &self.work;
        Energy {
            initial_j: self.initial,
            final_j,
            friction_j: w.friction,
            contact_damping_j: w.contact_damping,
            buffer_damping_j: w.buffer_damping,
            drag_j: w.drag,
            support_damping_j: w.support_damping,
            brake_j: w.brake,
            unbalance_work_j: w.unbalance,
            ball_set_work_j: w.ball_set,
            seal_work_j: w.seals,
            balance_error_j: self.initial + w.unbalance + w.ball_set + w.seals
                - final_j
                - w.dissipated(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simpson_steps_integrate_a_cubic_power_exactly() {
        // P(t) = 1 + t + t^2 + t^3 in every term, over [0, 2] in uneven steps: 2 + 2 + 8/3 + 4.
        let at = |t: f64| {
            let p = 1.0 + t + t * t + t * t * t;
            Powers {
                friction: p,
                contact_damping: p,
                buffer_damping: p,
                drag: p,
                support_damping: p,
                brake: p,
                unbalance: p,
                ball_set: p,
                seals: 0.0,
            }
        };
        let mut ledger = Ledger::new(100.0, at(0.0));
        let mut t = 0.0;
        for h in [0.1, 0.7, 0.45, 0.75] {
            ledger.step(h, &at(t + h / 2.0), &at(t + h));
            t += h;
        }
        let exact = 2.0 + 2.0 + 8.0 / 3.0 + 4.0;
        let e = ledger.finish(90.0);
        assert!((e.friction_j - exact).abs() < 1e-12, "{e:?}");
        assert!((e.dissipated_j() - 6.0 * exact).abs() < 1e-11, "{e:?}");
        // 100 + 2 x exact in, 90 + 6 x exact out.
        assert!(
            (e.balance_error_j - (10.0 - 4.0 * exact)).abs() < 1e-11,
            "{e:?}"
        );
    }
}
