//! The two-plane rotor's energy account (docs/model.md, "Energy accounting"): each plane's
//! powers, the spin angular momentum and the mechanical energy, which the conservation
//! checks hold the drop to.

use nalgebra::Vector2;

use super::{idx, vec, State, TwoPlaneModel};
use crate::model::energy::Powers;
use crate::model::Observables;
use crate::problem::BufferKind;

impl TwoPlaneModel {
    /// Each plane's dissipations and unstored works (W) in state `y`, with `dy` and `obs`
    /// what [`TwoPlaneModel::evaluate`] gives for it, as the planar model's (docs/model.md,
    /// "Energy accounting"); the unbalance's power, on the rotor as a whole, goes to plane A.
    pub fn powers(&self, y: &State, dy: &State, obs: &[Observables; 2]) -> [Powers; 2] {
        let [_, _, centre_v, slope_v] = self.axis(y);
        let [static_force, couple_moment] = self.unbalance(y, dy[idx::ROTOR_SPIN]);
        let unbalance = static_force.dot(&centre_v) + couple_moment.dot(&slope_v);
        let omega = y[idx::ROTOR_SPIN];
        let brake = self.brake.torque(omega) * omega;
        [0, 1].map(|k| {
            let plane = &self.planes[k];
            let o = &obs[k];
            let v_r = vec(y, idx::ROTOR[k] + idx::RATE);
            let v_s = match self.buffer {
                BufferKind::Elastic => vec(y, idx::SLEEVE[k] + idx::RATE),
                BufferKind::None => v_r,
            };
            let v_b = vec(y, idx::RACE[k] + idx::RATE);
            let omega_b = y[idx::RACE_SPIN[k]];
            let n = o.race_gap.normal;
            let t = Vector2::new(-n.y, n.x);
            let full_slip =
                plane.r_s * y[idx::ROTOR_SPIN] - plane.r_b * omega_b + (v_s - v_b).dot(&t);
            let (buffer_damping, buffer_contact) = match o.buffer_gap {
                Some(gap) => (
                    plane.c_f * (v_r - v_s).norm_squared(),
                    plane.contact.damping_power(&gap),
                ),
                None => (0.0, 0.0),
            };
            Powers {
                friction: o.friction_force * full_slip,
                contact_damping: plane.contact.damping_power(&o.race_gap) + buffer_contact,
                buffer_damping,
                drag: plane.drag.torque(o.race_force, omega_b) * omega_b,
                support_damping: plane.c_b * v_b.norm_squared(),
                brake: if k == 0 { brake } else { 0.0 },
                unbalance: if k == 0 { unbalance } else { 0.0 },
                ball_set: plane.balls.unstored_power(
                    vec(y, idx::RACE[k]),
                    v_b,
                    y[idx::RACE_ANGLE[k]],
                    omega_b,
                    o.ball_force,
                ),
            }
        })
    }

    /// Spin angular momentum about the axis (kg m^2/s): rotor assembly and both races. It
    /// changes only by the friction torques `F_t (R_b - R_s)` and the drag torques.
    pub fn axial_momentum(&self, y: &State) -> f64 {
        self.i_p * y[idx::ROTOR_SPIN]
            + self.planes[0].j_b * y[idx::RACE_SPIN[0]]
            + self.planes[1].j_b * y[idx::RACE_SPIN[1]]
    }

    /// Total mechanical energy (J): kinetic (translation, tilt, spin), buffer springs, both
    /// contacts of each plane, Hertz balls and gravity. Gyroscopic moments do no work, so it
    /// is conserved under the conservative options, as in the planar model.
    pub fn mechanical_energy(&self, y: &State) -> f64 {
        let [centre, slope, centre_v, slope_v] = self.axis(y);
        let body = &self.body;
        let mut energy = 0.5
            * (body.mass * centre_v.norm_squared()
                + 2.0 * body.moment * centre_v.dot(&slope_v)
                + body.inertia * slope_v.norm_squared()
                + self.i_p * y[idx::ROTOR_SPIN].powi(2))
            - self.g * (body.mass * centre.x + body.moment * slope.x);
        for (k, plane) in self.planes.iter().enumerate() {
            let p_r = vec(y, idx::ROTOR[k]);
            let p_b = vec(y, idx::RACE[k]);
            let p_s = match self.buffer {
                BufferKind::Elastic => {
                    let p_s = vec(y, idx::SLEEVE[k]);
                    let gap = (p_r - p_s).norm();
                    energy += 0.5 * plane.m_s * vec(y, idx::SLEEVE[k] + idx::RATE).norm_squared()
                        + 0.5 * plane.k_f * gap * gap
                        + plane.contact.potential(gap - plane.s)
                        - self.g * plane.m_s * p_s.x;
                    p_s
                }
                BufferKind::None => p_r,
            };
            energy += 0.5 * plane.m_b * vec(y, idx::RACE[k] + idx::RATE).norm_squared()
                + 0.5 * plane.j_b * y[idx::RACE_SPIN[k]].powi(2)
                + plane.contact.potential((p_s - p_b).norm() - plane.c)
                + plane.balls.hertz_potential(p_b, y[idx::RACE_ANGLE[k]]);
            if self.race_gravity {
                energy -= self.g * plane.m_b * p_b.x;
            }
        }
        energy
    }
}
