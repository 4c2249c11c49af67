//! The drop phase (paper eqs. 2-4 as corrected in docs/model.md "Drop phase"): rotor, sleeve and
//! inner race after the AMBs fail, with both contacts, friction, ball forces and drag.

use nalgebra::Vector2;

use super::bearing::{BallSet, Drag};
use super::brake::Brake;
use super::contact::{ContactLaw, Gap};
use super::energy::Powers;
use super::friction::FrictionModel;
use super::{idx, State};
use crate::problem::{BufferKind, Problem, SlipKinematics};

/// Everything the drop's right-hand side computes besides the derivative, for metrics and
/// traces.
#[derive(Debug, Clone, Copy)]
pub struct Observables {
    /// Sleeve - inner race contact geometry.
    pub race_gap: Gap,
    /// Rotor - sleeve contact geometry (`None` without a buffer).
    pub buffer_gap: Option<Gap>,
    /// `F_n` (N), sleeve on race.
    pub race_force: f64,
    /// `F_nr` (N), rotor on sleeve.
    pub buffer_contact_force: f64,
    /// `F_t` (N).
    pub friction_force: f64,
    /// Slip velocity (m/s).
    pub slip_velocity: f64,
    /// Rolling without slip.
    pub stick: bool,
    /// CB support stiffness along X and Y (N/m).
    pub bearing_stiffness: Vector2<f64>,
    /// Ball-set reaction on the race (N).
    pub ball_force: Vector2<f64>,
    /// Palmgren drag torque on the race, `T_b sgn(theta_b')` (N m).
    pub drag_torque: f64,
}

/// The drop-phase model of one problem: constants resolved once, evaluated per stage.
#[derive(Debug, Clone)]
pub struct DropModel {
    buffer: BufferKind,
    slip: SlipKinematics,
    m_r: f64,
    m_s: f64,
    m_b: f64,
    j_r: f64,
    j_b: f64,
    r_s: f64,
    r_b: f64,
    e_r: f64,
    k_f: f64,
    c_f: f64,
    c_b: f64,
    c: f64,
    s: f64,
    g: f64,
    race_gravity: bool,
    contact: ContactLaw,
    friction: FrictionModel,
    balls: BallSet,
    drag: Drag,
    brake: Brake,
}

fn vec(y: &State, i: usize) -> Vector2<f64> {
    Vector2::new(y[i], y[i + 1])
}

impl DropModel {
    /// The drop model of a validated problem.
    pub fn new(problem: &Problem) -> Self {
        let cb = &problem.catcher_bearing;
        let r_b = cb.bore_diameter_m / 2.0;
        DropModel {
            buffer: problem.model.buffer,
            slip: problem.model.slip,
            m_r: problem.rotor.mass_kg,
            m_s: problem.sleeve.mass_kg,
            m_b: cb.race_mass_kg,
            j_r: problem.rotor.polar_inertia_kg_m2,
            j_b: cb.race_inertia_kg_m2,
            r_s: r_b - problem.sleeve.race_clearance_m,
            r_b,
            e_r: problem.rotor.eccentricity_m,
            k_f: problem.buffer.stiffness_n_per_m,
            c_f: problem.buffer.damping_n_s_per_m,
            c_b: cb.damping_n_s_per_m,
            c: problem.sleeve.race_clearance_m,
            s: problem.buffer.rotor_clearance_m,
            g: problem.model.gravity_m_per_s2,
            race_gravity: problem.model.race_gravity,
            contact: ContactLaw {
                stiffness: problem.contact.stiffness_n_per_m10_9,
                alpha: problem.contact.damping_alpha_s_per_m,
            },
            friction: FrictionModel {
                law: problem.model.friction,
                mu_dynamic: problem.contact.friction_dynamic,
                mu_static: problem.contact.friction_static,
                window: problem.contact.stick_window_m_per_s,
                v_reg: problem.contact.regularisation_speed_m_per_s,
            },
            balls: BallSet::new(cb, problem.model.catcher_bearing),
            drag: Drag::new(cb),
            brake: Brake::new(problem.rotor.brake_torque_n_m, cb.drag_sign_speed_rad_per_s),
        }
    }

    /// The state derivative and the forces behind it.
    pub fn evaluate(&self, y: &State) -> (State, Observables) {
        let p_r = vec(y, idx::ROTOR);
        let p_s = vec(y, idx::SLEEVE);
        let p_b = vec(y, idx::RACE);
        let v_r = vec(y, idx::ROTOR_V);
        let v_s = vec(y, idx::SLEEVE_V);
        let v_b = vec(y, idx::RACE_V);
        let (theta_r, theta_b) = (y[idx::ROTOR_ANGLE], y[idx::RACE_ANGLE]);
        let (omega_r, omega_b) = (y[idx::ROTOR_SPIN], y[idx::RACE_SPIN]);
        let down = Vector2::new(self.g, 0.0);

        // Sleeve - inner race contact, eqs. 10-11.
        let race_gap = Gap::between(p_s, v_s, p_b, v_b, self.c);
        let n = race_gap.normal;
        let t = Vector2::new(-n.y, n.x);
        let f_n = self.contact.force(&race_gap);
        let balls = self.balls.reaction(p_b, n, theta_b);
        let torque_b = self.drag.torque(f_n, omega_b);
        let torque_r = self.brake.torque(omega_r);

        // Unbalance (docs/model.md "Drop phase"): u = u0 + theta_r'' m_r e_r (sin, -cos).
        let (sin_r, cos_r) = theta_r.sin_cos();
        let u0 = Vector2::new(cos_r, sin_r) * (self.m_r * self.e_r * omega_r * omega_r);
        let u_arm = Vector2::new(sin_r, -cos_r) * (self.m_r * self.e_r);

        // Known (friction-free) forces on the sleeve body and the rotor.
        let (buffer_gap, f_nr, rotor_known, sleeve_known, sleeve_mass) = match self.buffer {
            BufferKind::Elastic => {
                let gap = Gap::between(p_r, v_r, p_s, v_s, self.s);
                let f_nr = self.contact.force(&gap);
                let spring = -(p_r - p_s) * self.k_f - (v_r - v_s) * self.c_f;
                let rotor = spring - gap.normal * f_nr + down * self.m_r + u0;
                let sleeve = -spring + gap.normal * f_nr - n * f_n + down * self.m_s;
                (Some(gap), f_nr, rotor, sleeve, self.m_s)
            }
            BufferKind::None => {
                let m = self.m_r + self.m_s;
                let body = -n * f_n + down * m + u0;
                (None, 0.0, body, body, m)
            }
        };
        let mut race_known = -balls.force - v_b * self.c_b;
        if self.race_gravity {
            race_known += down * self.m_b;
        }

        // Friction (eqs. 14-16). v_slip = R_s w_r - R_b w_b (+ whirl term for full slip).
        let dv = v_s - v_b;
        let v_slip = self.r_s * omega_r - self.r_b * omega_b
            + match self.slip {
                SlipKinematics::SpinOnly => 0.0,
                SlipKinematics::Full => dv.dot(&t),
            };
        let friction = self.friction.force(v_slip, f_n, || {
            // d(v_slip)/dt = A + B F_t; the rolling force is its root. Spin-only: eq. 16.
            let mut a = self.r_b * torque_b / self.j_b - self.r_s * torque_r / self.j_r;
            let mut b = -(self.r_s * self.r_s / self.j_r + self.r_b * self.r_b / self.j_b);
            if self.slip == SlipKinematics::Full {
                // Tangential accelerations of sleeve and race, and the turning of t
                // (t' = -(d'.t / |d|) n).
                let unbalance_share = match self.buffer {
                    BufferKind::Elastic => 0.0,
                    BufferKind::None => self.r_s / self.j_r * u_arm.dot(&t),
                };
                // Without a buffer the brake's spin deceleration moves the unbalance too.
                a += (sleeve_known.dot(&t) - unbalance_share * torque_r / self.r_s) / sleeve_mass
                    - race_known.dot(&t) / self.m_b
                    - dv.dot(&t) * dv.dot(&n) / race_gap.distance.max(1e-300);
                b -= (1.0 + unbalance_share) / sleeve_mass + 1.0 / self.m_b;
            }
            -a / b
        });
        let f_t = friction.force;

        let alpha_r = -(f_t * self.r_s + torque_r) / self.j_r;
        let alpha_b = (f_t * self.r_b - torque_b) / self.j_b;
        let a_s = (sleeve_known - t * f_t
            + match self.buffer {
                BufferKind::Elastic => Vector2::zeros(),
                BufferKind::None => u_arm * alpha_r,
            })
            / sleeve_mass;
        let a_r = match self.buffer {
            BufferKind::Elastic => (rotor_known + u_arm * alpha_r) / self.m_r,
            BufferKind::None => a_s,
        };
        let a_b = (race_known + n * f_n + t * f_t) / self.m_b;

        let mut dy = State::zeros();
        for (i, v) in [
            (idx::ROTOR, v_r),
            (idx::SLEEVE, v_s),
            (idx::RACE, v_b),
            (idx::ROTOR_V, a_r),
            (idx::SLEEVE_V, a_s),
            (idx::RACE_V, a_b),
        ] {
            dy[i] = v.x;
            dy[i + 1] = v.y;
        }
        dy[idx::ROTOR_ANGLE] = omega_r;
        dy[idx::RACE_ANGLE] = omega_b;
        dy[idx::ROTOR_SPIN] = alpha_r;
        dy[idx::RACE_SPIN] = alpha_b;

        let obs = Observables {
            race_gap,
            buffer_gap,
            race_force: f_n,
            buffer_contact_force: f_nr,
            friction_force: f_t,
            slip_velocity: v_slip,
            stick: friction.stick,
            bearing_stiffness: balls.stiffness,
            ball_force: balls.force,
            drag_torque: torque_b,
        };
        (dy, obs)
    }

    /// The power of every dissipation and of every force without a potential in state `y`,
    /// with `dy` and `obs` what [`DropModel::evaluate`] gives for it (docs/model.md, "Energy
    /// accounting").
    pub fn powers(&self, y: &State, dy: &State, obs: &Observables) -> Powers {
        let v_r = vec(y, idx::ROTOR_V);
        let v_s = vec(y, idx::SLEEVE_V);
        let v_b = vec(y, idx::RACE_V);
        let (omega_r, omega_b) = (y[idx::ROTOR_SPIN], y[idx::RACE_SPIN]);
        let n = obs.race_gap.normal;
        let t = Vector2::new(-n.y, n.x);
        let full_slip = self.r_s * omega_r - self.r_b * omega_b + (v_s - v_b).dot(&t);
        let (sin_r, cos_r) = y[idx::ROTOR_ANGLE].sin_cos();
        let u = (Vector2::new(cos_r, sin_r) * (omega_r * omega_r)
            + Vector2::new(sin_r, -cos_r) * dy[idx::ROTOR_SPIN])
            * (self.m_r * self.e_r);
        let (buffer_damping, buffer_contact, carrier) = match (self.buffer, obs.buffer_gap) {
            (BufferKind::Elastic, Some(gap)) => (
                self.c_f * (v_r - v_s).norm_squared(),
                self.contact.damping_power(&gap, obs.buffer_contact_force),
                v_r,
            ),
            _ => (0.0, 0.0, v_s),
        };
        Powers {
            friction: obs.friction_force * full_slip,
            contact_damping: self.contact.damping_power(&obs.race_gap, obs.race_force)
                + buffer_contact,
            buffer_damping,
            drag: obs.drag_torque * omega_b,
            support_damping: self.c_b * v_b.norm_squared(),
            brake: self.brake.torque(omega_r) * omega_r,
            unbalance: u.dot(&carrier),
            ball_set: self.balls.unstored_power(
                vec(y, idx::RACE),
                v_b,
                y[idx::RACE_ANGLE],
                omega_b,
                obs.ball_force,
            ),
            seals: 0.0,
        }
    }

    /// Total mechanical energy (J): kinetic, buffer spring, both contacts, Hertz balls and
    /// gravity. It is conserved when damping, friction, drag and unbalance are off and the
    /// catcher bearing has the Hertz form, which is what checks the integration.
    pub fn mechanical_energy(&self, y: &State) -> f64 {
        let p_r = vec(y, idx::ROTOR);
        let p_s = vec(y, idx::SLEEVE);
        let p_b = vec(y, idx::RACE);
        let kinetic = 0.5
            * (self.m_r * vec(y, idx::ROTOR_V).norm_squared()
                + self.m_s * vec(y, idx::SLEEVE_V).norm_squared()
                + self.m_b * vec(y, idx::RACE_V).norm_squared()
                + self.j_r * y[idx::ROTOR_SPIN].powi(2)
                + self.j_b * y[idx::RACE_SPIN].powi(2));
        let race = self.contact.potential((p_s - p_b).norm() - self.c);
        let balls = self.balls.hertz_potential(p_b, y[idx::RACE_ANGLE]);
        let race_weight = if self.race_gravity {
            self.m_b * p_b.x
        } else {
            0.0
        };
        // Without a buffer the rotor entries move with the sleeve: the sums still count the
        // merged body's mass once, as m_r + m_s.
        let buffer = match self.buffer {
            BufferKind::Elastic => {
                0.5 * self.k_f * (p_r - p_s).norm_squared()
                    + self.contact.potential((p_r - p_s).norm() - self.s)
            }
            BufferKind::None => 0.0,
        };
        let weight = self.m_r * p_r.x + self.m_s * p_s.x;
        kinetic + race + balls + buffer - self.g * (weight + race_weight)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bundled problem with full slip kinematics and no unbalance.
    fn full_slip() -> Problem {
        crate::problem::bundled(&["model.slip=\"full\"", "rotor.eccentricity_m=0"])
    }

    /// `v_slip` from its definition: the surface speeds plus the sleeve's motion along the
    /// contact's tangent, `t` a quarter turn from `n = (p_s - p_b) / |p_s - p_b|`.
    fn slip(problem: &Problem, y: &State) -> f64 {
        let r_b = problem.catcher_bearing.bore_diameter_m / 2.0;
        let r_s = r_b - problem.sleeve.race_clearance_m;
        let d = vec(y, idx::SLEEVE) - vec(y, idx::RACE);
        let n = d / d.norm();
        let t = Vector2::new(-n.y, n.x);
        let dv = vec(y, idx::SLEEVE_V) - vec(y, idx::RACE_V);
        r_s * y[idx::ROTOR_SPIN] - r_b * y[idx::RACE_SPIN] + dv.dot(&t)
    }

    #[test]
    fn in_stick_under_full_slip_the_slip_stays_zero_while_the_contact_turns() {
        // The sleeve pressed 1 um into the race at the bottom and moving across it, both
        // along and into the contact, so that the contact direction turns; the spins are set
        // so that the surfaces roll. The stick force must hold the slip at zero: its rate
        // along the trajectory, by central differences, vanishes.
        let problem = full_slip();
        let model = DropModel::new(&problem);
        let c = problem.sleeve.race_clearance_m;
        let mut y = State::zeros();
        y[idx::SLEEVE] = c + 1e-6;
        y[idx::ROTOR] = c + 1e-6;
        y[idx::SLEEVE_V] = 2e-3;
        y[idx::SLEEVE_V + 1] = 0.01;
        y[idx::ROTOR_V] = 2e-3;
        y[idx::ROTOR_V + 1] = 0.01;
        y[idx::ROTOR_SPIN] = 2000.0;
        let r_b = problem.catcher_bearing.bore_diameter_m / 2.0;
        y[idx::RACE_SPIN] = (slip(&problem, &y) + r_b * y[idx::RACE_SPIN]) / r_b;
        assert!(slip(&problem, &y).abs() < 1e-12);
        let (dy, obs) = model.evaluate(&y);
        assert!(obs.stick, "{obs:?}");
        let h = 1e-9;
        let rate = (slip(&problem, &(y + dy * h)) - slip(&problem, &(y - dy * h))) / (2.0 * h);
        // The contact's turning alone would change the slip at (dv.t)(dv.n) / |d| =
        // 0.16 m/s^2; measured: 2.3e-6 m/s^2, the differences' rounding.
        let turning = 0.01 * 2e-3 / (c + 1e-6);
        assert!(
            rate.abs() < 1e-4 * turning,
            "{rate} m/s^2 against {turning}"
        );
    }
}
