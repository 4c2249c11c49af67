//! The drop phase of a two-plane rotor (docs/model.md, "Two bearing planes"): a rigid rotor
//! with gyroscopic coupling, carried on two catcher-bearing planes A and B, each with its own
//! sleeve, buffer, inner race and ball set. The contacts, friction, balls and drag of each
//! plane are those of the planar model.

mod account;
pub mod levitated;

use nalgebra::{SVector, Vector2};

use super::bearing::{BallSet, Drag};
use super::brake::Brake;
use super::contact::{ContactLaw, Gap};
use super::friction::{Friction, FrictionModel};
use super::{Observables, State as PlanarState, StateKind};
use crate::problem::{BufferKind, ModelOptions, Plane, SlipKinematics, TwoPlane};

/// Number of first-order states of the two-plane drop.
pub const N: usize = 30;

/// The two-plane drop state: positions and angles, then their rates in the same order (SI).
pub type State = SVector<f64, N>;

/// Positions of the entries of [`State`]; vectors take two entries (X then Y), and `[A, B]`
/// pairs name the planes.
pub mod idx {
    /// Rotor axis at the catcher-bearing plane (m). Two points fix the rigid rotor's axis, and
    /// as displacements they share one tolerance with the other positions.
    pub const ROTOR: [usize; 2] = [0, 2];
    /// Sleeve centres (m).
    pub const SLEEVE: [usize; 2] = [4, 6];
    /// Inner-race centres (m).
    pub const RACE: [usize; 2] = [8, 10];
    /// Rotor spin angle (rad).
    pub const ROTOR_ANGLE: usize = 12;
    /// Race spin angles (rad).
    pub const RACE_ANGLE: [usize; 2] = [13, 14];
    /// Offset from a position or angle to its rate.
    pub const RATE: usize = 15;
    /// Rotor spin speed (rad/s).
    pub const ROTOR_SPIN: usize = ROTOR_ANGLE + RATE;
    /// Race spin speeds (rad/s).
    pub const RACE_SPIN: [usize; 2] = [RACE_ANGLE[0] + RATE, RACE_ANGLE[1] + RATE];
}

/// The kind of state entry `i`, for per-kind absolute tolerances.
pub fn state_kind(i: usize) -> StateKind {
    match (i < idx::RATE, i % idx::RATE < idx::ROTOR_ANGLE) {
        (true, true) => StateKind::Position,
        (true, false) => StateKind::Angle,
        (false, true) => StateKind::Velocity,
        (false, false) => StateKind::Spin,
    }
}

/// One bearing plane's constants.
#[derive(Debug, Clone)]
struct PlaneModel {
    /// Axial position of the catcher bearing from the mass centre (m).
    z: f64,
    m_s: f64,
    m_b: f64,
    j_b: f64,
    r_s: f64,
    r_b: f64,
    k_f: f64,
    c_f: f64,
    c_b: f64,
    c: f64,
    s: f64,
    contact: ContactLaw,
    friction: FrictionModel,
    balls: BallSet,
    drag: Drag,
}

impl PlaneModel {
    fn new(plane: &Plane, mass_centre: f64, options: &ModelOptions) -> Self {
        let cb = &plane.catcher_bearing;
        let r_b = cb.bore_diameter_m / 2.0;
        PlaneModel {
            z: plane.cb_position_m - mass_centre,
            m_s: plane.sleeve.mass_kg,
            m_b: cb.race_mass_kg,
            j_b: cb.race_inertia_kg_m2,
            r_s: r_b - plane.sleeve.race_clearance_m,
            r_b,
            k_f: plane.buffer.stiffness_n_per_m,
            c_f: plane.buffer.damping_n_s_per_m,
            c_b: cb.damping_n_s_per_m,
            c: plane.sleeve.race_clearance_m,
            s: plane.buffer.rotor_clearance_m,
            contact: ContactLaw {
                stiffness: plane.contact.stiffness_n_per_m10_9,
                alpha: plane.contact.damping_alpha_s_per_m,
            },
            friction: FrictionModel {
                law: options.friction,
                mu_dynamic: plane.contact.friction_dynamic,
                mu_static: plane.contact.friction_static,
                window: plane.contact.stick_window_m_per_s,
                v_reg: plane.contact.regularisation_speed_m_per_s,
            },
            balls: BallSet::new(cb, options.catcher_bearing),
            drag: Drag::new(cb),
        }
    }
}

/// The rigid body that moves with the rotor axis: the rotor, plus the sleeves when there is
/// no buffer. About the rotor's mass centre, per transverse direction, its mass matrix is
/// `[[mass, moment], [moment, inertia]]` on (centre displacement, slope).
#[derive(Debug, Clone, Copy)]
struct AxisBody {
    mass: f64,
    moment: f64,
    inertia: f64,
}

impl AxisBody {
    /// Centre and slope accelerations under generalised force `force` and moment `moment`.
    fn accelerate(&self, force: Vector2<f64>, moment: Vector2<f64>) -> [Vector2<f64>; 2] {
        let det = self.mass * self.inertia - self.moment * self.moment;
        [
            (force * self.inertia - moment * self.moment) / det,
            (moment * self.mass - force * self.moment) / det,
        ]
    }
}

/// The two-plane drop model of a validated problem: constants resolved once, evaluated per
/// stage.
#[derive(Debug, Clone)]
pub struct TwoPlaneModel {
    buffer: BufferKind,
    slip: SlipKinematics,
    g: f64,
    race_gravity: bool,
    body: AxisBody,
    /// `I_p` (kg m^2) of the rotor assembly.
    i_p: f64,
    /// The rotor's brake, its sign ramped as plane A's drag.
    brake: Brake,
    /// `m e` (kg m), static unbalance.
    static_unbalance: f64,
    /// `(sin, cos)` of the static unbalance's angle from the spin reference.
    static_phase: (f64, f64),
    /// `(I_t - I_p) tau` (kg m^2), couple unbalance.
    couple_unbalance: f64,
    /// `(sin, cos)` of the couple unbalance's angle from the spin reference.
    couple_phase: (f64, f64),
    planes: [PlaneModel; 2],
}

fn vec(y: &State, i: usize) -> Vector2<f64> {
    Vector2::new(y[i], y[i + 1])
}

/// Everything in a plane that does not depend on the friction forces.
#[derive(Debug, Clone, Copy)]
struct PlaneForces {
    race_gap: Gap,
    buffer_gap: Option<Gap>,
    race_force: f64,
    buffer_contact_force: f64,
    tangent: Vector2<f64>,
    drag_torque: f64,
    /// Friction-free force on the rotor axis at this plane (N).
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
struct Accelerations {
    rotor: [Vector2<f64>; 2],
    sleeve: [Vector2<f64>; 2],
    race: [Vector2<f64>; 2],
    rotor_spin: f64,
    race_spin: [f64; 2],
}

impl TwoPlaneModel {
    /// The drop model of a validated two-plane machine under `options`.
    pub fn new(machine: &TwoPlane, options: &ModelOptions) -> Self {
        let rotor = &machine.rotor;
        let planes = machine
            .planes()
            .map(|plane| PlaneModel::new(plane, rotor.mass_centre_m, options));
        let merged = |f: &dyn Fn(&PlaneModel) -> f64| match options.buffer {
            BufferKind::Elastic => 0.0,
            BufferKind::None => planes.iter().map(f).sum(),
        };
        let body = AxisBody {
            mass: rotor.mass_kg + merged(&|p| p.m_s),
            moment: merged(&|p| p.m_s * p.z),
            inertia: rotor.transverse_inertia_kg_m2 + merged(&|p| p.m_s * p.z * p.z),
        };
        TwoPlaneModel {
            buffer: options.buffer,
            slip: options.slip,
            g: options.gravity_m_per_s2,
            race_gravity: options.race_gravity,
            body,
            i_p: rotor.polar_inertia_kg_m2,
            brake: Brake::new(
                rotor.brake_torque_n_m,
                machine.a.catcher_bearing.drag_sign_speed_rad_per_s,
            ),
            static_unbalance: rotor.mass_kg * rotor.eccentricity_m,
            static_phase: rotor.unbalance_angles_rad().0.sin_cos(),
            couple_unbalance: (rotor.transverse_inertia_kg_m2 - rotor.polar_inertia_kg_m2)
                * rotor.couple_unbalance_rad,
            couple_phase: rotor.unbalance_angles_rad().1.sin_cos(),
            planes,
        }
    }

    /// Axial positions of the catcher bearings from the mass centre (m).
    pub fn plane_positions(&self) -> [f64; 2] {
        [self.planes[0].z, self.planes[1].z]
    }

    /// Centre displacement, slope and their rates of the rotor axis from its two plane
    /// points.
    fn axis(&self, y: &State) -> [Vector2<f64>; 4] {
        let [za, zb] = self.plane_positions();
        let at = |i: usize| {
            let (pa, pb) = (vec(y, idx::ROTOR[0] + i), vec(y, idx::ROTOR[1] + i));
            let slope = (pb - pa) / (zb - za);
            (pa - slope * za, slope)
        };
        let (centre, slope) = at(0);
        let (centre_v, slope_v) = at(idx::RATE);
        [centre, slope, centre_v, slope_v]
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

    /// The static unbalance's force and the couple unbalance's moment on the rotor (N, N m)
    /// in state `y` at spin acceleration `spin_rate` (rad/s^2): both turn with the spin as
    /// `(omega^2 - i omega') e^(i (theta + phase))` (docs/model.md "Drop phase"), the phase added by rotation
    /// so that one sine serves both.
    fn unbalance(&self, y: &State, spin_rate: f64) -> [Vector2<f64>; 2] {
        let omega = y[idx::ROTOR_SPIN];
        let (sin, cos) = y[idx::ROTOR_ANGLE].sin_cos();
        let rotating = |amount: f64, (sin_p, cos_p): (f64, f64)| {
            let (sin, cos) = (sin * cos_p + cos * sin_p, cos * cos_p - sin * sin_p);
            (Vector2::new(cos, sin) * (omega * omega) + Vector2::new(sin, -cos) * spin_rate)
                * amount
        };
        [
            rotating(self.static_unbalance, self.static_phase),
            rotating(self.couple_unbalance, self.couple_phase),
        ]
    }

    /// Every acceleration, for friction forces `f_t` (N) at the two sleeve - race contacts.
    fn accelerations(
        &self,
        y: &State,
        slope_v: Vector2<f64>,
        forces: &[PlaneForces; 2],
        f_t: [f64; 2],
    ) -> Accelerations {
        let [a, b] = &self.planes;
        let omega = y[idx::ROTOR_SPIN];
        let rotor_spin = -(f_t[0] * a.r_s + f_t[1] * b.r_s + self.brake.torque(omega)) / self.i_p;
        let [static_force, couple_moment] = self.unbalance(y, rotor_spin);
        let mut force = Vector2::new(self.g * self.body.mass, 0.0) + static_force;
        // Gyroscopic moments on the slope equations: I_t a'' + I_p w b' = M_a and
        // I_t b'' - I_p w a' = M_b (docs/model.md).
        let mut moment = Vector2::new(self.g * self.body.moment, 0.0)
            + couple_moment
            + Vector2::new(-slope_v.y, slope_v.x) * (self.i_p * omega);
        let mut sleeve = [Vector2::zeros(); 2];
        let mut race = [Vector2::zeros(); 2];
        let mut race_spin = [0.0; 2];
        for (k, plane) in self.planes.iter().enumerate() {
            let friction = forces[k].tangent * f_t[k];
            let on_rotor = match self.buffer {
                BufferKind::Elastic => {
                    sleeve[k] = (forces[k].sleeve - friction) / plane.m_s;
                    forces[k].rotor
                }
                BufferKind::None => forces[k].rotor - friction,
            };
            force += on_rotor;
            moment += on_rotor * plane.z;
            race[k] = (forces[k].race + friction) / plane.m_b;
            race_spin[k] = (f_t[k] * plane.r_b - forces[k].drag_torque) / plane.j_b;
        }
        let [centre, slope] = self.body.accelerate(force, moment);
        let rotor = [centre + slope * a.z, centre + slope * b.z];
        if self.buffer == BufferKind::None {
            sleeve = rotor;
        }
        Accelerations {
            rotor,
            sleeve,
            race,
            rotor_spin,
            race_spin,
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

    /// The friction forces of both contacts. Contacts inside the stick window roll when the
    /// forces that hold both slip rates at zero stay below their static limits; the rotor's
    /// spin couples the two, so the rolling forces solve one affine system
    /// `rates(f) = base + B f` (B from unit forces, exact since every acceleration is affine
    /// in `f`), and a contact that breaks away slides while the other is solved again.
    fn friction(
        &self,
        y: &State,
        slope_v: Vector2<f64>,
        forces: &[PlaneForces; 2],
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
        let rates =
            |f: [f64; 2]| self.slip_rates(forces, &self.accelerations(y, slope_v, forces, f));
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

    /// The state derivative and each plane's forces.
    pub fn evaluate(&self, y: &State) -> (State, [Observables; 2]) {
        let (dy, forces, friction) = self.solve(y);
        let observe = |k: usize| Observables {
            race_gap: forces[k].race_gap,
            buffer_gap: forces[k].buffer_gap,
            race_force: forces[k].race_force,
            buffer_contact_force: forces[k].buffer_contact_force,
            friction_force: friction[k].force,
            slip_velocity: forces[k].slip_velocity,
            stick: friction[k].stick,
            bearing_stiffness: forces[k].ball_stiffness,
            ball_force: forces[k].ball_force,
        };
        (dy, [observe(0), observe(1)])
    }

    /// The state derivative alone.
    #[inline]
    pub fn derivative(&self, y: &State) -> State {
        self.solve(y).0
    }

    /// Plane `k` of state `y` as a planar drop state ([`crate::model::idx`]): the rotor
    /// axis, sleeve and race at that plane, the rotor's spin and the plane's race spin.
    pub fn plane_state(&self, y: &State, k: usize) -> PlanarState {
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

    #[inline]
    fn solve(&self, y: &State) -> (State, [PlaneForces; 2], [Friction; 2]) {
        let slope_v = (vec(y, idx::ROTOR[1] + idx::RATE) - vec(y, idx::ROTOR[0] + idx::RATE))
            / (self.planes[1].z - self.planes[0].z);
        let forces = [self.plane_forces(y, 0), self.plane_forces(y, 1)];
        let friction = self.friction(y, slope_v, &forces);
        let acc = self.accelerations(y, slope_v, &forces, friction.map(|f| f.force));
        let mut dy = State::zeros();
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
        }
        if self.buffer == BufferKind::None {
            // The sleeves ride on the rotor: their entries follow the rotor's.
            for k in 0..2 {
                for j in 0..2 {
                    dy[idx::SLEEVE[k] + j] = dy[idx::ROTOR[k] + j];
                }
            }
        }
        dy[idx::ROTOR_SPIN] = acc.rotor_spin;
        (dy, forces, friction)
    }
}

#[cfg(test)]
mod tests;
