//! The drop phase of a two-plane rotor (docs/model.md, "Two bearing planes"): a rigid rotor
//! with gyroscopic coupling, carried on two catcher-bearing planes A and B, each with its own
//! sleeve, buffer, inner race and ball set. The contacts, friction, balls and drag of each
//! plane are those of the planar model.

pub mod levitated;
pub mod planes;

use nalgebra::{SVector, Vector2};

use super::brake::Brake;
use super::energy::Powers;
use super::friction::Friction;
use super::{Observables, State as PlanarState, StateKind};
use crate::problem::{ModelOptions, Plane, TwoPlane};
use planes::{Accelerations, PlaneForces, PlaneParts, Planes};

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
    /// Axial positions of the catcher bearings from the mass centre (m).
    z: [f64; 2],
    g: f64,
    planes: Planes,
}

fn vec(y: &State, i: usize) -> Vector2<f64> {
    Vector2::new(y[i], y[i + 1])
}

/// A plane of a two-plane machine as its sections are written.
pub fn parts(plane: &Plane) -> PlaneParts<'_> {
    PlaneParts {
        sleeve: &plane.sleeve,
        buffer: &plane.buffer,
        catcher_bearing: &plane.catcher_bearing,
        contact: &plane.contact,
    }
}

impl TwoPlaneModel {
    /// The drop model of a validated two-plane machine under `options`.
    pub fn new(machine: &TwoPlane, options: &ModelOptions) -> Self {
        let rotor = &machine.rotor;
        let planes = Planes::new(machine.planes().map(parts), options);
        let z = machine
            .planes()
            .map(|plane| plane.cb_position_m - rotor.mass_centre_m);
        let m_s = planes.sleeve_masses();
        // Without a buffer the sleeves ride on the rotor axis and move with its body.
        let merged = |f: &dyn Fn(usize) -> f64| {
            if planes.buffered() {
                0.0
            } else {
                f(0) + f(1)
            }
        };
        let body = AxisBody {
            mass: rotor.mass_kg + merged(&|k| m_s[k]),
            moment: merged(&|k| m_s[k] * z[k]),
            inertia: rotor.transverse_inertia_kg_m2 + merged(&|k| m_s[k] * z[k] * z[k]),
        };
        TwoPlaneModel {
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
            z,
            g: options.gravity_m_per_s2,
            planes,
        }
    }

    /// Axial positions of the catcher bearings from the mass centre (m).
    pub fn plane_positions(&self) -> [f64; 2] {
        self.z
    }

    /// Centre displacement, slope and their rates of the rotor axis from its two plane
    /// points.
    fn axis(&self, y: &State) -> [Vector2<f64>; 4] {
        let [za, zb] = self.z;
        let at = |i: usize| {
            let (pa, pb) = (vec(y, idx::ROTOR[0] + i), vec(y, idx::ROTOR[1] + i));
            let slope = (pb - pa) / (zb - za);
            (pa - slope * za, slope)
        };
        let (centre, slope) = at(0);
        let (centre_v, slope_v) = at(idx::RATE);
        [centre, slope, centre_v, slope_v]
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
        let omega = y[idx::ROTOR_SPIN];
        let rotor_spin = self
            .planes
            .rotor_spin(f_t, self.brake.torque(omega), self.i_p);
        let [static_force, couple_moment] = self.unbalance(y, rotor_spin);
        let mut force = Vector2::new(self.g * self.body.mass, 0.0) + static_force;
        // Gyroscopic moments on the slope equations: I_t a'' + I_p w b' = M_a and
        // I_t b'' - I_p w a' = M_b (docs/model.md).
        let mut moment = Vector2::new(self.g * self.body.moment, 0.0)
            + couple_moment
            + Vector2::new(-slope_v.y, slope_v.x) * (self.i_p * omega);
        for (on_rotor, z) in self.planes.on_rotor(forces, f_t).iter().zip(self.z) {
            force += on_rotor;
            moment += on_rotor * z;
        }
        let [centre, slope] = self.body.accelerate(force, moment);
        let mut acc = Accelerations {
            rotor: self.z.map(|z| centre + slope * z),
            sleeve: [Vector2::zeros(); 2],
            race: [Vector2::zeros(); 2],
            rotor_spin,
            race_spin: [0.0; 2],
        };
        self.planes.accelerate(forces, f_t, &mut acc);
        acc
    }

    /// The state derivative and each plane's forces.
    pub fn evaluate(&self, y: &State) -> (State, [Observables; 2]) {
        let (dy, forces, friction) = self.solve(y);
        (dy, Planes::observables(&forces, &friction))
    }

    /// The state derivative alone.
    #[inline]
    pub fn derivative(&self, y: &State) -> State {
        self.solve(y).0
    }

    /// Plane `k` of state `y` as a planar drop state ([`crate::model::idx`]): the rotor
    /// axis, sleeve and race at that plane, the rotor's spin and the plane's race spin.
    pub fn plane_state(&self, y: &State, k: usize) -> PlanarState {
        planes::plane_state(y, k)
    }

    /// Each plane's dissipations and unstored works (W) in state `y`, with `dy` and `obs`
    /// what [`TwoPlaneModel::evaluate`] gives for it, as the planar model's (docs/model.md,
    /// "Energy accounting"); the unbalance's power, on the rotor as a whole, goes to plane A.
    pub fn powers(&self, y: &State, dy: &State, obs: &[Observables; 2]) -> [Powers; 2] {
        let [_, _, centre_v, slope_v] = self.axis(y);
        let [static_force, couple_moment] = self.unbalance(y, dy[idx::ROTOR_SPIN]);
        let unbalance = static_force.dot(&centre_v) + couple_moment.dot(&slope_v);
        let omega = y[idx::ROTOR_SPIN];
        self.planes
            .powers(y, obs, self.brake.torque(omega) * omega, unbalance)
    }

    #[inline]
    fn solve(&self, y: &State) -> (State, [PlaneForces; 2], [Friction; 2]) {
        let slope_v = (vec(y, idx::ROTOR[1] + idx::RATE) - vec(y, idx::ROTOR[0] + idx::RATE))
            / (self.z[1] - self.z[0]);
        let forces = self.planes.forces(y);
        let friction = self
            .planes
            .friction(&forces, |f| self.accelerations(y, slope_v, &forces, f));
        let acc = self.accelerations(y, slope_v, &forces, friction.map(|f| f.force));
        let mut dy = State::zeros();
        self.planes.derivative(y, &acc, &mut dy);
        (dy, forces, friction)
    }

    /// Spin angular momentum about the axis (kg m^2/s): rotor assembly and both races. It
    /// changes only by the friction torques `F_t (R_b - R_s)` and the drag torques.
    pub fn axial_momentum(&self, y: &State) -> f64 {
        self.i_p * y[idx::ROTOR_SPIN] + self.planes.race_momentum(y)
    }

    /// Total mechanical energy (J): kinetic (translation, tilt, spin), buffer springs, both
    /// contacts of each plane, Hertz balls and gravity. Gyroscopic moments do no work, so it
    /// is conserved under the conservative options, as in the planar model.
    pub fn mechanical_energy(&self, y: &State) -> f64 {
        let [centre, slope, centre_v, slope_v] = self.axis(y);
        let body = &self.body;
        0.5 * (body.mass * centre_v.norm_squared()
            + 2.0 * body.moment * centre_v.dot(&slope_v)
            + body.inertia * slope_v.norm_squared()
            + self.i_p * y[idx::ROTOR_SPIN].powi(2))
            - self.g * (body.mass * centre.x + body.moment * slope.x)
            + self.planes.energy(y)
    }
}

#[cfg(test)]
mod tests;
