//! The two catcher-bearing planes a rotor drops onto (docs/model.md, "Two bearing planes"):
//! each plane's sleeve, buffer, inner race and ball set, with their contacts, friction and
//! drag, whatever carries the rotor's axis between them: the rigid two-plane rotor, or the
//! flexible rotor's catcher-bearing nodes. They read and write the entries of the two-plane
//! [`State`] that are theirs, and see the rotor only as its axis at each plane.

use nalgebra::Vector2;

use super::{idx, State};
use crate::model::bearing::{BallSet, Drag};
use crate::model::contact::{ContactLaw, Gap};
use crate::model::energy::Powers;
use crate::model::friction::{Friction, FrictionModel};
use crate::model::{Observables, State as PlanarState};
use crate::problem::{
    Buffer, BufferKind, CatcherBearing, Contact, ModelOptions, Sleeve, SlipKinematics,
};

/// One plane's sections as written: what its sleeve, buffer, catcher bearing and contact are.
#[derive(Debug, Clone, Copy)]
pub struct PlaneParts<'a> {
    /// The plane's sleeve.
    pub sleeve: &'a Sleeve,
    /// The plane's buffer.
    pub buffer: &'a Buffer,
    /// The plane's catcher bearings.
    pub catcher_bearing: &'a CatcherBearing,
    /// The plane's contacts.
    pub contact: &'a Contact,
}

/// One plane's constants.
#[derive(Debug, Clone)]
pub(super) struct PlaneModel {
    pub(super) m_s: f64,
    pub(super) m_b: f64,
    pub(super) j_b: f64,
    pub(super) r_s: f64,
    pub(super) r_b: f64,
    k_f: f64,
    c_f: f64,
    c_b: f64,
    c: f64,
    s: f64,
    contact: ContactLaw,
    friction: FrictionModel,
    balls: BallSet,
    pub(super) drag: Drag,
}

impl PlaneModel {
    fn new(parts: PlaneParts<'_>, options: &ModelOptions) -> Self {
        let cb = parts.catcher_bearing;
        let r_b = cb.bore_diameter_m / 2.0;
        let contact = parts.contact;
        PlaneModel {
            m_s: parts.sleeve.mass_kg,
            m_b: cb.race_mass_kg,
            j_b: cb.race_inertia_kg_m2,
            r_s: r_b - parts.sleeve.race_clearance_m,
            r_b,
            k_f: parts.buffer.stiffness_n_per_m,
            c_f: parts.buffer.damping_n_s_per_m,
            c_b: cb.damping_n_s_per_m,
            c: parts.sleeve.race_clearance_m,
            s: parts.buffer.rotor_clearance_m,
            contact: ContactLaw {
                stiffness: contact.stiffness_n_per_m10_9,
                alpha: contact.damping_alpha_s_per_m,
            },
            friction: FrictionModel {
                law: options.friction,
                mu_dynamic: contact.friction_dynamic,
                mu_static: contact.friction_static,
                window: contact.stick_window_m_per_s,
                v_reg: contact.regularisation_speed_m_per_s,
            },
            balls: BallSet::new(cb, options.catcher_bearing),
            drag: Drag::new(cb),
        }
    }
}

/// Everything in a plane that does not depend on the friction forces.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PlaneForces {
    race_gap: Gap,
    buffer_gap: Option<Gap>,
    race_force: f64,
    buffer_contact_force: f64,
    tangent: Vector2<f64>,
    drag_torque: f64,
    /// Friction-free force on the rotor axis at this plane (N), gravity left out.
    rotor: Vector2<f64>,
    /// Friction-free force on the sleeve (N); unused without a buffer.
    sleeve: Vector2<f64>,
    /// Friction-free force on the race (N).
    race: Vector2<f64>,
    ball_stiffness: Vector2<f64>,
    ball_force: Vector2<f64>,
    slip_velocity: f64,
    /// `(v_s - v_b) . t (v_s - v_b) . n / |d|`: the turning of `t` in the full slip rate
    /// (0 for spin-only slip).
    turning: f64,
}

/// Accelerations for given friction forces.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Accelerations {
    /// The rotor axis at each plane (m/s^2).
    pub rotor: [Vector2<f64>; 2],
    /// Each sleeve (m/s^2): the rotor axis's without a buffer.
    pub sleeve: [Vector2<f64>; 2],
    /// Each race (m/s^2).
    pub race: [Vector2<f64>; 2],
    /// The rotor's spin (rad/s^2).
    pub rotor_spin: f64,
    /// Each race's spin (rad/s^2).
    pub race_spin: [f64; 2],
}

/// The planes A and B of a machine and the options they are modelled under.
#[derive(Debug, Clone)]
pub struct Planes {
    pub(super) buffer: BufferKind,
    slip: SlipKinematics,
    g: f64,
    race_gravity: bool,
    pub(super) planes: [PlaneModel; 2],
}

fn vec(y: &State, i: usize) -> Vector2<f64> {
    Vector2::new(y[i], y[i + 1])
}

impl Planes {
    /// Planes A and B of `parts` under `options`.
    pub fn new(parts: [PlaneParts<'_>; 2], options: &ModelOptions) -> Self {
        Planes {
            buffer: options.buffer,
            slip: options.slip,
            g: options.gravity_m_per_s2,
            race_gravity: options.race_gravity,
            planes: parts.map(|p| PlaneModel::new(p, options)),
        }
    }

    /// Whether each sleeve sits on an elastic buffer (else it rides on the rotor).
    pub fn buffered(&self) -> bool {
        self.buffer == BufferKind::Elastic
    }

    /// Each sleeve's mass (kg).
    pub fn sleeve_masses(&self) -> [f64; 2] {
        [self.planes[0].m_s, self.planes[1].m_s]
    }

    /// Each plane's friction-free forces in `y`.
    pub(crate) fn forces(&self, y: &State) -> [PlaneForces; 2] {
        [self.plane_forces(y, 0), self.plane_forces(y, 1)]
    }

    fn plane_forces(&self, y: &State, k: usize) -> PlaneForces {
        let plane = &self.planes[k];
        let p_r = vec(y, idx::ROTOR[k]);
        let v_r = vec(y, idx::ROTOR[k] + idx::RATE);
        let p_b = vec(y, idx::RACE[k]);
        let v_b = vec(y, idx::RACE[k] + idx::RATE);
        let (p_s, v_s) = match self.buffer {
            BufferKind::Elastic => (vec(y, idx::SLEEVE[k]), vec(y, idx::SLEEVE[k] + idx::RATE)),
            BufferKind::None => (p_r, v_r),
        };
        let race_gap = Gap::between(p_s, v_s, p_b, v_b, plane.c);
        let n = race_gap.normal;
        let t = Vector2::new(-n.y, n.x);
        let f_n = plane.contact.force(&race_gap);
        let balls = plane.balls.reaction(p_b, n, y[idx::RACE_ANGLE[k]]);
        let omega_b = y[idx::RACE_SPIN[k]];
        let down = Vector2::new(self.g, 0.0);
        let (buffer_gap, f_nr, rotor, sleeve) = match self.buffer {
            BufferKind::Elastic => {
                let gap = Gap::between(p_r, v_r, p_s, v_s, plane.s);
                let f_nr = plane.contact.force(&gap);
                let spring = -(p_r - p_s) * plane.k_f - (v_r - v_s) * plane.c_f;
                let on_rotor = spring - gap.normal * f_nr;
                let on_sleeve = -on_rotor - n * f_n + down * plane.m_s;
                (Some(gap), f_nr, on_rotor, on_sleeve)
            }
            BufferKind::None => (None, 0.0, -n * f_n, Vector2::zeros()),
        };
        let mut race = -balls.force - v_b * plane.c_b + n * f_n;
        if self.race_gravity {
            race += down * plane.m_b;
        }
        let dv = v_s - v_b;
        let (whirl, turning) = match self.slip {
            SlipKinematics::SpinOnly => (0.0, 0.0),
            SlipKinematics::Full => (
                dv.dot(&t),
                dv.dot(&t) * dv.dot(&n) / race_gap.distance.max(1e-300),
            ),
        };
        PlaneForces {
            race_gap,
            buffer_gap,
            race_force: f_n,
            buffer_contact_force: f_nr,
            tangent: t,
            drag_torque: plane.drag.torque(f_n, omega_b),
            rotor,
            sleeve,
            race,
            ball_stiffness: balls.stiffness,
            ball_force: balls.force,
            slip_velocity: plane.r_s * y[idx::ROTOR_SPIN] - plane.r_b * omega_b + whirl,
            turning,
        }
    }

    /// The rotor's spin acceleration (rad/s^2) under friction forces `f_t` (N) and the
    /// rotor's own braking torque `brake` (N m), its polar inertia `i_p` (kg m^2).
    pub(crate) fn rotor_spin(&self, f_t: [f64; 2], brake: f64, i_p: f64) -> f64 {
        let [a, b] = &self.planes;
        -(f_t[0] * a.r_s + f_t[1] * b.r_s + brake) / i_p
    }

    /// The force each plane puts on the rotor axis (N), friction included when the sleeve
    /// rides on the rotor.
    pub(crate) fn on_rotor(&self, forces: &[PlaneForces; 2], f_t: [f64; 2]) -> [Vector2<f64>; 2] {
        [0, 1].map(|k| match self.buffer {
            BufferKind::Elastic => forces[k].rotor,
            BufferKind::None => forces[k].rotor - forces[k].tangent * f_t[k],
        })
    }

    /// The sleeves', races' and races' spin accelerations under friction forces `f_t`, into
    /// `acc`, whose rotor entries are already set (a sleeve without a buffer takes them).
    pub(crate) fn accelerate(
        &self,
        forces: &[PlaneForces; 2],
        f_t: [f64; 2],
        acc: &mut Accelerations,
    ) {
        for (k, plane) in self.planes.iter().enumerate() {
            let friction = forces[k].tangent * f_t[k];
            acc.sleeve[k] = match self.buffer {
                BufferKind::Elastic => (forces[k].sleeve - friction) / plane.m_s,
                BufferKind::None => acc.rotor[k],
            };
            acc.race[k] = (forces[k].race + friction) / plane.m_b;
            acc.race_spin[k] = (f_t[k] * plane.r_b - forces[k].drag_torque) / plane.j_b;
        }
    }

    /// `d(v_slip)/dt` of both contacts under the accelerations `acc`.
    fn slip_rates(&self, forces: &[PlaneForces; 2], acc: &Accelerations) -> [f64; 2] {
        let rate = |k: usize| {
            let plane = &self.planes[k];
            let spin = plane.r_s * acc.rotor_spin - plane.r_b * acc.race_spin[k];
            match self.slip {
                SlipKinematics::SpinOnly => spin,
                SlipKinematics::Full => {
                    spin + (acc.sleeve[k] - acc.race[k]).dot(&forces[k].tangent) - forces[k].turning
                }
            }
        };
        [rate(0), rate(1)]
    }

    /// The friction forces of both contacts, `accelerations(f_t)` the machine's accelerations
    /// under friction forces `f_t`. Contacts inside the stick window roll when the forces
    /// that hold both slip rates at zero stay below their static limits; the rotor's spin
    /// couples the two, so the rolling forces solve one affine system `rates(f) = base + B f`
    /// (B from unit forces, exact since every acceleration is affine in `f`), and a contact
    /// that breaks away slides while the other is solved again.
    pub(crate) fn friction(
        &self,
        forces: &[PlaneForces; 2],
        accelerations: impl Fn([f64; 2]) -> Accelerations,
    ) -> [Friction; 2] {
        let mut result = [Friction {
            force: 0.0,
            stick: false,
        }; 2];
        let mut open = [false; 2];
        for (k, plane) in self.planes.iter().enumerate() {
            match plane
                .friction
                .without_stick(forces[k].slip_velocity, forces[k].race_force)
            {
                Some(friction) => result[k] = friction,
                None => open[k] = true,
            }
        }
        if !open.contains(&true) {
            return result;
        }
        let rates = |f: [f64; 2]| self.slip_rates(forces, &accelerations(f));
        loop {
            let fixed = result.map(|f| f.force);
            let base = rates(fixed);
            let column = |j: usize| {
                let mut unit = fixed;
                unit[j] += 1.0;
                let r = rates(unit);
                [r[0] - base[0], r[1] - base[1]]
            };
            let needed = match open {
                [true, true] => {
                    let (c0, c1) = (column(0), column(1));
                    let det = c0[0] * c1[1] - c1[0] * c0[1];
                    [
                        (-base[0] * c1[1] + c1[0] * base[1]) / det,
                        (-c0[0] * base[1] + base[0] * c0[1]) / det,
                    ]
                }
                [true, false] => [-base[0] / column(0)[0], 0.0],
                [false, true] => [0.0, -base[1] / column(1)[1]],
                [false, false] => return result,
            };
            let mut broke = false;
            for k in 0..2 {
                if open[k] {
                    let friction = self.planes[k]
                        .friction
                        .limit(needed[k], forces[k].race_force);
                    if !friction.stick {
                        result[k] = friction;
                        open[k] = false;
                        broke = true;
                    }
                }
            }
            if !broke {
                for k in 0..2 {
                    if open[k] {
                        result[k] = Friction {
                            force: needed[k],
                            stick: true,
                        };
                    }
                }
                return result;
            }
        }
    }

    /// Each plane's observables from its forces and friction.
    pub(crate) fn observables(
        forces: &[PlaneForces; 2],
        friction: &[Friction; 2],
    ) -> [Observables; 2] {
        [0, 1].map(|k| Observables {
            race_gap: forces[k].race_gap,
            buffer_gap: forces[k].buffer_gap,
            race_force: forces[k].race_force,
            buffer_contact_force: forces[k].buffer_contact_force,
            friction_force: friction[k].force,
            slip_velocity: forces[k].slip_velocity,
            stick: friction[k].stick,
            bearing_stiffness: forces[k].ball_stiffness,
            ball_force: forces[k].ball_force,
            drag_torque: forces[k].drag_torque,
        })
    }

    /// Writes the rates of `y`'s position entries and the accelerations `acc` into `dy`.
    pub(crate) fn derivative(&self, y: &State, acc: &Accelerations, dy: &mut State) {
        for i in 0..idx::RATE {
            dy[i] = y[i + idx::RATE];
        }
        for k in 0..2 {
            for (i, v) in [
                (idx::ROTOR[k], acc.rotor[k]),
                (idx::SLEEVE[k], acc.sleeve[k]),
                (idx::RACE[k], acc.race[k]),
            ] {
                dy[i + idx::RATE] = v.x;
                dy[i + idx::RATE + 1] = v.y;
            }
            dy[idx::RACE_SPIN[k]] = acc.race_spin[k];
            if self.buffer == BufferKind::None {
                // The sleeves ride on the rotor: their entries follow the rotor's.
                for j in 0..2 {
                    dy[idx::SLEEVE[k] + j] = dy[idx::ROTOR[k] + j];
                }
            }
        }
        dy[idx::ROTOR_SPIN] = acc.rotor_spin;
    }

    /// Each plane's dissipations and unstored works (W) in state `y` with forces `obs`, as the
    /// planar model's (docs/model.md, "Energy accounting"); the rotor's brake power `brake`
    /// and unbalance power `unbalance`, on the rotor as a whole, go to plane A.
    pub(crate) fn powers(
        &self,
        y: &State,
        obs: &[Observables; 2],
        brake: f64,
        unbalance: f64,
    ) -> [Powers; 2] {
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
                    plane.contact.damping_power(&gap, o.buffer_contact_force),
                ),
                None => (0.0, 0.0),
            };
            Powers {
                friction: o.friction_force * full_slip,
                contact_damping: plane.contact.damping_power(&o.race_gap, o.race_force)
                    + buffer_contact,
                buffer_damping,
                drag: o.drag_torque * omega_b,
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
                seals: 0.0,
            }
        })
    }

    /// The planes' share of the mechanical energy (J): sleeves on their buffers (kinetic,
    /// spring, contact, gravity), races (kinetic, spin, gravity), the sleeve - race contacts
    /// and the Hertz balls. The sleeves that ride on the rotor are the rotor's.
    pub(crate) fn energy(&self, y: &State) -> f64 {
        let mut energy = 0.0;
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

    /// The races' spin angular momentum (kg m^2/s).
    pub(crate) fn race_momentum(&self, y: &State) -> f64 {
        self.planes[0].j_b * y[idx::RACE_SPIN[0]] + self.planes[1].j_b * y[idx::RACE_SPIN[1]]
    }
}

/// Plane `k` of state `y` as a planar drop state ([`crate::model::idx`]): the rotor axis,
/// sleeve and race at that plane, the rotor's spin and the plane's race spin.
pub fn plane_state(y: &State, k: usize) -> PlanarState {
    use crate::model::idx as planar;
    let mut p = PlanarState::zeros();
    for (to, from) in [
        (planar::ROTOR, idx::ROTOR[k]),
        (planar::SLEEVE, idx::SLEEVE[k]),
        (planar::RACE, idx::RACE[k]),
    ] {
        for j in 0..2 {
            p[to + j] = y[from + j];
            p[to + planar::ROTOR_V + j] = y[from + idx::RATE + j];
        }
    }
    p[planar::ROTOR_ANGLE] = y[idx::ROTOR_ANGLE];
    p[planar::RACE_ANGLE] = y[idx::RACE_ANGLE[k]];
    p[planar::ROTOR_SPIN] = y[idx::ROTOR_SPIN];
    p[planar::RACE_SPIN] = y[idx::RACE_SPIN[k]];
    p
}
