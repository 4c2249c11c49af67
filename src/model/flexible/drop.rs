//! The drop of a flexible rotor (docs/model.md, "Flexible rotor", "Drop"): the free rotor
//! (its AMBs cut) reduced by Craig-Bampton onto its catcher-bearing nodes' displacements and
//! its fixed-interface modes below `flexible.drop_cutoff_hz`, spinning, falling under gravity
//! and pulled by its unbalances and its seals, on the two catcher-bearing planes of the
//! two-plane rotor ([`Planes`]). The state is the two-plane state, the catcher-bearing nodes
//! standing for the rigid rotor's axis points, followed by the retained modes' amplitudes and
//! their rates.

use nalgebra::{DMatrix, DVector, SMatrix, SVector, Vector2};

use super::assembly::{Assembly, NODE_DOF};
use super::levitated::{with_sleeves, LevitatedFlexible, PlaneSleeve};
use super::reduction::craig_bampton;
use super::shaft::{ShaftFigures, ShaftGauge};
use super::support::{supports_of, Support};
use crate::model::brake::Brake;
use crate::model::energy::Powers;
use crate::model::friction::Friction;
use crate::model::two_plane::planes::{self, Accelerations, PlaneForces, PlaneParts, Planes};
use crate::model::two_plane::{self, idx as plane_idx};
use crate::model::{Observables, State as PlanarState, StateKind};
use crate::problem::{Flexible, FlexiblePlane, FlexibleRotor, Problem};
use crate::{Error, Result};

/// The most fixed-interface modes a drop retains: eight bending pairs.
pub const MODES_MAX: usize = 16;

/// Reduced coordinates: the modes (unused ones idle), then the catcher-bearing nodes' `X`
/// and `Y` at planes A and B.
const R: usize = MODES_MAX + 4;

/// Number of first-order states of the flexible drop.
pub const N: usize = two_plane::N + 2 * MODES_MAX;

/// The flexible drop state: the two-plane state, then the modes' amplitudes (m, each mode
/// scaled to a largest nodal displacement of 1) and their rates.
pub type State = SVector<f64, N>;

/// Positions of the entries of [`State`] beyond the two-plane ones.
pub mod idx {
    /// The first mode's amplitude (m).
    pub const MODES: usize = super::two_plane::N;
    /// The first mode's rate (m/s).
    pub const MODE_RATES: usize = MODES + super::MODES_MAX;
}

/// The kind of state entry `i`, for per-kind absolute tolerances.
pub fn state_kind(i: usize) -> StateKind {
    match i {
        i if i < idx::MODES => two_plane::state_kind(i),
        i if i < idx::MODE_RATES => StateKind::Position,
        _ => StateKind::Velocity,
    }
}

type Square = SMatrix<f64, R, R>;
type Reduced = SVector<f64, R>;

/// A plane of a flexible machine as its sections are written.
fn parts(plane: &FlexiblePlane) -> PlaneParts<'_> {
    PlaneParts {
        sleeve: &plane.sleeve,
        buffer: &plane.buffer,
        catcher_bearing: &plane.catcher_bearing,
        contact: &plane.contact,
    }
}

/// The rotor's polar moment of inertia (kg m^2): shaft (`rho J L` per element) and discs.
pub fn polar_inertia(rotor: &FlexibleRotor) -> f64 {
    let shaft: f64 = rotor
        .all_elements()
        .map(|(_, e)| e.density_kg_per_m3 * 2.0 * e.second_moment_m4() * e.length_m)
        .sum();
    shaft
        + rotor
            .discs
            .iter()
            .map(|d| d.polar_inertia_kg_m2)
            .sum::<f64>()
}

/// The flexible drop model of a validated problem: the reduced rotor's matrices resolved
/// once, evaluated per stage.
#[derive(Debug, Clone)]
pub struct FlexibleDropModel {
    planes: Planes,
    /// Fixed-interface modes retained (at most [`MODES_MAX`]).
    retained: usize,
    /// Reduced `M` and `K` (idle modes: `M = 1`, `K = 0`).
    mass: Square,
    stiffness: Square,
    /// `M^-1 K`, `M^-1 G`.
    mass_stiffness: Square,
    mass_gyroscopic: Square,
    /// `M^-1` on the catcher-bearing nodes' forces.
    boundary_compliance: SMatrix<f64, R, 4>,
    /// Gravity's generalised force and `M^-1` of it.
    weight: Reduced,
    weight_acceleration: Reduced,
    /// The unbalances' generalised forces per unit `Re` and `Im` of `e^(i theta) (omega^2 -
    /// i omega')`, and `M^-1` of them.
    unbalance: [Reduced; 2],
    unbalance_acceleration: [Reduced; 2],
    /// The seals, each with its node's `(X, Y)` rows of the basis and `M^-1` of their
    /// transpose, the reduced accelerations per unit force there.
    seals: Vec<ReducedSeal>,
    /// `n x R`: physical entries of the rotor (four per node) from the reduced coordinates.
    basis: DMatrix<f64>,
    /// The free rotor's full mass matrix, for projecting a shape onto the modes.
    full_mass: DMatrix<f64>,
    /// The discs' deflections and the shaft's bending stresses from the reduced coordinates.
    gauge: ShaftGauge,
    i_p: f64,
    brake: Brake,
}

/// A seal acting on the reduced rotor.
#[derive(Debug, Clone)]
struct ReducedSeal {
    seal: Support,
    /// The seal node's `X` and `Y` from the reduced coordinates.
    rows: SMatrix<f64, 2, R>,
    /// `M^-1 rows^T`.
    compliance: SMatrix<f64, R, 2>,
}

/// The reduced coordinates of state `y` and their rates.
fn reduced(y: &State) -> (Reduced, Reduced) {
    let at = |offset_mode: usize, offset_plane: usize| {
        Reduced::from_fn(|i, _| {
            if i < MODES_MAX {
                y[offset_mode + i]
            } else {
                let b = i - MODES_MAX;
                y[plane_idx::ROTOR[b / 2] + b % 2 + offset_plane]
            }
        })
    };
    (at(idx::MODES, 0), at(idx::MODE_RATES, plane_idx::RATE))
}

/// The two-plane part of `y`.
fn planes_of(y: &State) -> two_plane::State {
    y.fixed_rows::<{ two_plane::N }>(0).into_owned()
}

impl FlexibleDropModel {
    /// The drop model of `problem`'s flexible machine `machine`.
    pub fn new(problem: &Problem, machine: &Flexible) -> Result<Self> {
        let options = &problem.model;
        let planes = Planes::new(machine.planes().map(parts), options);
        let mut free = machine.rotor.clone();
        free.ambs.clear();
        free.coupled_ambs.clear();
        let nodes = machine.planes().map(|p| p.node);
        // Without a buffer the sleeves ride on the shaft at their nodes; on a buffer they are
        // the planes' own bodies.
        let riding: Vec<PlaneSleeve> = if planes.buffered() {
            Vec::new()
        } else {
            (0..2)
                .map(|k| PlaneSleeve {
                    node: nodes[k],
                    mass_kg: planes.sleeve_masses()[k],
                    buffer: None,
                })
                .collect()
        };
        let system = with_sleeves(&Assembly::new(&free).system, &riding);
        let boundary: Vec<usize> = nodes
            .iter()
            .flat_map(|&n| [NODE_DOF * n, NODE_DOF * n + 1])
            .collect();
        let cutoff = std::f64::consts::TAU * machine.drop_cutoff_hz;
        // The seals act as forces at the current spin and stay out of the basis: in it they
        // would hold the interior still against the boundary, and the rigid rotor's motion
        // on them would no longer be in its span.
        let cb = craig_bampton(&system, &boundary, cutoff)?;
        let retained = cb.retained_modes;
        if retained > MODES_MAX {
            return Err(Error::invalid(
                "the problem",
                "flexible.drop_cutoff_hz",
                machine.drop_cutoff_hz,
                format!(
                    "a cutoff below which at most {MODES_MAX} fixed-interface modes lie: {} \
                     Hz keeps {retained}",
                    machine.drop_cutoff_hz
                ),
            ));
        }
        // Columns in our order: the modes, each scaled to a largest nodal displacement of 1
        // so that its amplitude is in metres, then the boundary.
        let n = system.mass.nrows();
        let mut basis = DMatrix::zeros(n, R);
        for c in 0..retained {
            let column = cb.basis.column(c);
            let largest = (0..n)
                .filter(|i| i % NODE_DOF < 2)
                .map(|i| column[i].abs())
                .fold(0.0, f64::max);
            basis.set_column(c, &(column / largest));
        }
        for b in 0..4 {
            basis.set_column(MODES_MAX + b, &cb.basis.column(retained + b));
        }
        let project = |m: &DMatrix<f64>| {
            Square::from_fn(|r, c| (basis.column(r).transpose() * m * basis.column(c))[(0, 0)])
        };
        let mut mass = project(&system.mass);
        for c in retained..MODES_MAX {
            mass[(c, c)] = 1.0;
        }
        let stiffness = project(&system.stiffness);
        let gyroscopic = project(&system.gyroscopic);
        let inverse = mass.try_inverse().ok_or_else(|| Error::Internal {
            origin: "flexible drop".into(),
            key: "mass".into(),
            value: format!("{retained} modes"),
            expected: "a regular reduced mass matrix".into(),
        })?;
        let translation = DVector::from_fn(n, |i, _| if i % NODE_DOF == 0 { 1.0 } else { 0.0 });
        let full_weight = &system.mass * translation * options.gravity_m_per_s2;
        let generalised = |full: &DVector<f64>| Reduced::from_fn(|r, _| basis.column(r).dot(full));
        let weight = generalised(&full_weight);
        // Unbalance `U e^(i phi)` at a node pulls with `U e^(i (theta + phi)) (omega^2 -
        // i omega')` on its `X + i Y` (docs/model.md "Drop phase"): per unit real and
        // imaginary part of `e^(i theta) (omega^2 - i omega')`, `(p, q)` and `(-q, p)` on
        // `(X, Y)`, `p + i q = U e^(i phi)`.
        let sense = problem.spin_speed_rad_per_s().signum();
        let mut unbalance = [DVector::zeros(n), DVector::zeros(n)];
        for u in &machine.rotor.unbalances {
            let (q, p) = (sense * u.phase_deg.to_radians()).sin_cos();
            let (p, q) = (p * u.magnitude_kg_m, q * u.magnitude_kg_m);
            let x = NODE_DOF * u.node;
            unbalance[0][x] += p;
            unbalance[0][x + 1] += q;
            unbalance[1][x] -= q;
            unbalance[1][x + 1] += p;
        }
        let unbalance = unbalance.map(|u| generalised(&u));
        let gauge = ShaftGauge::new(&machine.rotor, nodes).through(&basis);
        let seals = supports_of(&machine.rotor.seals)
            .into_iter()
            .map(|seal| {
                let x = NODE_DOF * seal.node;
                let rows = SMatrix::<f64, 2, R>::from_fn(|j, c| basis[(x + j, c)]);
                ReducedSeal {
                    compliance: inverse * rows.transpose(),
                    rows,
                    seal,
                }
            })
            .collect();
        Ok(FlexibleDropModel {
            planes,
            retained,
            mass,
            stiffness,
            mass_stiffness: inverse * stiffness,
            mass_gyroscopic: inverse * gyroscopic,
            boundary_compliance: inverse.fixed_columns::<4>(MODES_MAX).into_owned(),
            weight,
            weight_acceleration: inverse * weight,
            unbalance,
            unbalance_acceleration: unbalance.map(|u| inverse * u),
            seals,
            basis,
            gauge,
            full_mass: system.mass,
            i_p: polar_inertia(&machine.rotor),
            brake: Brake::new(
                problem.rotor.brake_torque_n_m,
                machine.a.catcher_bearing.drag_sign_speed_rad_per_s,
            ),
        })
    }

    /// Fixed-interface modes retained below the cutoff.
    pub fn retained_modes(&self) -> usize {
        self.retained
    }

    /// Every physical entry of the rotor (four per node: `X`, `Y`, `a`, `b`) in state `y`.
    pub fn rotor_entries(&self, y: &State) -> DVector<f64> {
        let (r, _) = reduced(y);
        &self.basis * DVector::from_column_slice(r.as_slice())
    }

    /// A record of the shaft's figures before the drop, for [`FlexibleDropModel::take_shaft`].
    pub fn shaft_start(&self) -> ShaftFigures {
        self.gauge.start()
    }

    /// Takes the discs' deflections and the shaft's bending stresses of state `y` into
    /// `figures`.
    pub fn take_shaft(&self, y: &State, figures: &mut ShaftFigures) {
        self.gauge.take(reduced(y).0.as_slice(), figures);
    }

    /// `Re` and `Im` of `e^(i theta) (omega^2 - i omega')` in `y` at spin acceleration
    /// `spin_rate`.
    fn turning(y: &State, spin_rate: f64) -> (f64, f64) {
        let omega = y[plane_idx::ROTOR_SPIN];
        let (sin, cos) = y[plane_idx::ROTOR_ANGLE].sin_cos();
        (
            cos * omega * omega + sin * spin_rate,
            sin * omega * omega - cos * spin_rate,
        )
    }

    /// The force (N) of `seal` on the shaft at its node, `-K u - C u'` at the spin of `y`,
    /// with `r` and `r_d` the reduced coordinates and their rates.
    fn seal_force(seal: &ReducedSeal, y: &State, r: &Reduced, r_d: &Reduced) -> Vector2<f64> {
        let (k, c) = seal.seal.at(y[plane_idx::ROTOR_SPIN]);
        -(k * (seal.rows * r) + c * (seal.rows * r_d))
    }

    /// Every acceleration for friction forces `f_t` (N), `free` the reduced accelerations
    /// without the planes' forces and the unbalance (the seals' forces in them).
    fn accelerations(
        &self,
        y: &State,
        free: &Reduced,
        forces: &[PlaneForces; 2],
        f_t: [f64; 2],
    ) -> (Accelerations, Reduced) {
        let omega = y[plane_idx::ROTOR_SPIN];
        let rotor_spin = self
            .planes
            .rotor_spin(f_t, self.brake.torque(omega), self.i_p);
        let (re, im) = Self::turning(y, rotor_spin);
        let on = self.planes.on_rotor(forces, f_t);
        let contact = SVector::<f64, 4>::new(on[0].x, on[0].y, on[1].x, on[1].y);
        let r_dd = free
            + self.unbalance_acceleration[0] * re
            + self.unbalance_acceleration[1] * im
            + self.boundary_compliance * contact;
        let at = |k: usize| Vector2::new(r_dd[MODES_MAX + 2 * k], r_dd[MODES_MAX + 2 * k + 1]);
        let mut acc = Accelerations {
            rotor: [at(0), at(1)],
            sleeve: [Vector2::zeros(); 2],
            race: [Vector2::zeros(); 2],
            rotor_spin,
            race_spin: [0.0; 2],
        };
        self.planes.accelerate(forces, f_t, &mut acc);
        (acc, r_dd)
    }

    fn solve(&self, y: &State) -> (State, [PlaneForces; 2], [Friction; 2]) {
        let view = planes_of(y);
        let (r, r_d) = reduced(y);
        // M r'' + omega G r' + K r = weight + unbalance + seals + the planes' forces (the
        // AMBs cut).
        let mut free = self.weight_acceleration
            - self.mass_stiffness * r
            - self.mass_gyroscopic * r_d * y[plane_idx::ROTOR_SPIN];
        for seal in &self.seals {
            free += seal.compliance * Self::seal_force(seal, y, &r, &r_d);
        }
        let forces = self.planes.forces(&view);
        let friction = self
            .planes
            .friction(&forces, |f| self.accelerations(y, &free, &forces, f).0);
        let (acc, r_dd) = self.accelerations(y, &free, &forces, friction.map(|f| f.force));
        let mut dy_view = two_plane::State::zeros();
        self.planes.derivative(&view, &acc, &mut dy_view);
        let mut dy = State::zeros();
        dy.fixed_rows_mut::<{ two_plane::N }>(0).copy_from(&dy_view);
        for j in 0..self.retained {
            dy[idx::MODES + j] = y[idx::MODE_RATES + j];
            dy[idx::MODE_RATES + j] = r_dd[j];
        }
        (dy, forces, friction)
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

    /// Plane `k` of state `y` as a planar drop state: the shaft at its catcher-bearing node,
    /// the plane's sleeve and race, the rotor's spin and the race's.
    pub fn plane_state(&self, y: &State, k: usize) -> PlanarState {
        planes::plane_state(&planes_of(y), k)
    }

    /// Each plane's dissipations and unstored works (W) in `y`, with `dy` and `obs` what
    /// [`FlexibleDropModel::evaluate`] gives for it; the unbalance's and the seals' powers go
    /// to plane A.
    pub fn powers(&self, y: &State, dy: &State, obs: &[Observables; 2]) -> [Powers; 2] {
        let (_, r_d) = reduced(y);
        let (re, im) = Self::turning(y, dy[plane_idx::ROTOR_SPIN]);
        let unbalance = (self.unbalance[0] * re + self.unbalance[1] * im).dot(&r_d);
        let omega = y[plane_idx::ROTOR_SPIN];
        let mut powers = self.planes.powers(
            &planes_of(y),
            obs,
            self.brake.torque(omega) * omega,
            unbalance,
        );
        let (r, _) = reduced(y);
        powers[0].seals = self
            .seals
            .iter()
            .map(|seal| Self::seal_force(seal, y, &r, &r_d).dot(&(seal.rows * r_d)))
            .sum();
        powers
    }

    /// Total mechanical energy (J): the rotor's kinetic (lateral and spin), strain and
    /// gravity energy, and the planes'. Gyroscopic forces do no work.
    pub fn mechanical_energy(&self, y: &State) -> f64 {
        let (r, r_d) = reduced(y);
        0.5 * (r_d.dot(&(self.mass * r_d)) + r.dot(&(self.stiffness * r)))
            + 0.5 * self.i_p * y[plane_idx::ROTOR_SPIN].powi(2)
            - self.weight.dot(&r)
            + self.planes.energy(&planes_of(y))
    }

    /// The drop's initial state from the levitated machine of `problem` at the instant its
    /// AMBs are cut, `phase_offset` (rad) past the mass centre's lowest point: the catcher-
    /// bearing nodes where they are, the modes' amplitudes the mass-weighted projection of
    /// the rest of the shaft's shape onto them.
    pub fn initial_state(&self, problem: &Problem, phase_offset: f64) -> Result<State> {
        let levitated = LevitatedFlexible::of(problem)?;
        let instant = levitated.steady_state()?.drop_instant(phase_offset);
        let machine = problem.flexible.as_ref().expect("a flexible problem");
        let n = self.basis.nrows();
        let nodes = machine.planes().map(|p| p.node);
        let mut y = State::zeros();
        for (offset, values) in [
            (0, &instant.positions),
            (plane_idx::RATE, &instant.velocities),
        ] {
            let q = values.rows(0, n).into_owned();
            let mut boundary = DVector::zeros(R);
            for k in 0..2 {
                for j in 0..2 {
                    let value = q[NODE_DOF * nodes[k] + j];
                    boundary[MODES_MAX + 2 * k + j] = value;
                    y[plane_idx::ROTOR[k] + j + offset] = value;
                    // A sleeve on its buffer is the levitated system's own pair of entries,
                    // after the rotor's; one riding on the shaft follows its node.
                    let sleeve = if self.planes.buffered() {
                        values[n + 2 * k + j]
                    } else {
                        value
                    };
                    y[plane_idx::SLEEVE[k] + j + offset] = sleeve;
                }
            }
            if self.retained > 0 {
                let modes = self.basis.columns(0, self.retained);
                let rest = q - &self.basis * boundary;
                let m = &self.full_mass;
                let gram = modes.transpose() * m * modes;
                let amplitudes = gram
                    .lu()
                    .solve(&(modes.transpose() * m * rest))
                    .expect("mass-orthogonal modes");
                let first = if offset == 0 {
                    idx::MODES
                } else {
                    idx::MODE_RATES
                };
                for j in 0..self.retained {
                    y[first + j] = amplitudes[j];
                }
            }
        }
        y[plane_idx::ROTOR_ANGLE] = instant.spin_angle;
        y[plane_idx::ROTOR_SPIN] = problem.spin_speed_rad_per_s();
        Ok(y)
    }
}
