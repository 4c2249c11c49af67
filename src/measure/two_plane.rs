//! One integration of a two-plane drop measured: each bearing plane's metrics, taken in by a
//! planar [`Accumulator`] of the machine that plane stands for, and the worst over them; and
//! the two-plane rotor as its spin-down carries it on.

use nalgebra::SVector;

use super::spindown::{Spinning, Window};
use crate::metrics::{Accumulator, BearingMetrics, LossBounds, Metrics};
use crate::model::levitated::PreDrop;
use crate::model::thermal::Thermal;
use crate::model::two_plane::levitated::LevitatedTwoPlane;
use crate::model::two_plane::{idx, State, TwoPlaneModel, N};
use crate::problem::{Problem, TwoPlane};
use crate::simulation::{integrate_drop, DropSystem, Sample};
use crate::Result;

/// The planes' names, in the order of the model's planes.
pub const PLANES: [&str; 2] = ["a", "b"];

/// One integration of a drop on two bearing planes (a state of `M` entries): its metrics,
/// traces and where it left the machine.
pub(super) struct PlanesRun<const M: usize> {
    /// The worst over the planes, each plane's in `bearings`.
    pub metrics: Metrics,
    /// Each plane's samples at the output interval (empty unless asked for).
    pub traces: Vec<Vec<Sample>>,
    /// Each plane's Palmgren drag work (J).
    pub drag_j: [f64; 2],
    /// The state at the end of the drop.
    pub end_state: SVector<f64, M>,
    /// Each plane's race and sleeve temperatures at the end of the drop.
    pub thermal: [Thermal; 2],
}

/// One integration of a two-plane drop.
pub(super) type TwoPlaneRun = PlanesRun<N>;

impl<const M: usize> PlanesRun<M> {
    /// Each plane's own metrics, in the order of [`PLANES`].
    pub fn plane_metrics(&self) -> [Metrics; 2] {
        [0, 1].map(|k| self.metrics.bearings[k].metrics.clone())
    }
}

/// The drop of `system`, the rotor of `problem` on the bearing planes that stand for the
/// planar machines `planes`, from `y0`, the planes' races and sleeves starting at the
/// temperatures of `thermal` (ambient when `None`), with every tolerance and the step floor
/// times `scale`, ended early once either plane has lost by its `loss`; `margins` are the
/// levitated orbit's free clearance fractions at each plane, and `watch` is shown the whole
/// state at every step end.
#[allow(clippy::too_many_arguments)]
pub(super) fn measured_on_planes<const M: usize, S: DropSystem<M, 2>>(
    system: &S,
    problem: &Problem,
    planes: &[Problem; 2],
    y0: SVector<f64, M>,
    margins: [f64; 2],
    thermal: Option<[Thermal; 2]>,
    record_trace: bool,
    scale: f64,
    loss: [LossBounds; 2],
    watch: impl FnMut(&SVector<f64, M>),
) -> Result<PlanesRun<M>> {
    let seen = [&planes[0], &planes[1]];
    let mut observers = [0, 1].map(|k| Accumulator::new(seen[k]).with_loss(loss[k]));
    let run = integrate_drop(
        system,
        seen,
        &problem.simulation.scaled(scale),
        y0,
        record_trace,
        thermal.unwrap_or_else(|| seen.map(Thermal::new)),
        &mut observers,
        watch,
    )?;
    let mut bearings = Vec::with_capacity(2);
    for (k, acc) in observers.iter().enumerate() {
        let pre_drop = PreDrop {
            contact: margins[k] <= 0.0,
            margin: margins[k],
        };
        let end = system.plane_state(&run.end_state, k);
        bearings.push(BearingMetrics {
            plane: PLANES[k].to_string(),
            metrics: super::plane_metrics(&run, k, acc, &end, &pre_drop, seen[k]),
        });
    }
    Ok(PlanesRun {
        metrics: Metrics::worst_of(bearings),
        traces: run.trace.into(),
        drag_j: run.plane_work.map(|w| w.drag),
        end_state: run.end_state,
        thermal: run.thermal,
    })
}

/// A rotor carried on two bearing planes, in a state of `M` entries whose head is the
/// two-plane state: how one integration of its drop is measured.
pub(super) trait OnPlanes<const M: usize> {
    /// The rotor's polar moment of inertia (kg m^2).
    fn polar_inertia(&self) -> f64;

    /// Total mechanical energy of state `y` (J).
    fn mechanical_energy(&self, y: &SVector<f64, M>) -> f64;

    /// The drop of `problem` (this rotor's problem, perhaps with another duration) from `y0`
    /// (its levitated steady state when `None`), as [`measured_on_planes`] runs it.
    #[allow(clippy::too_many_arguments)]
    fn measured(
        &self,
        problem: &Problem,
        planes: &[Problem; 2],
        y0: Option<SVector<f64, M>>,
        thermal: Option<[Thermal; 2]>,
        record_trace: bool,
        scale: f64,
        loss: [LossBounds; 2],
    ) -> Result<PlanesRun<M>>;
}

/// The rigid two-plane rotor `machine` and its drop model.
pub(super) struct Rigid<'a> {
    machine: &'a TwoPlane,
    model: TwoPlaneModel,
}

impl<'a> Rigid<'a> {
    /// The rotor `machine` of `problem`.
    pub fn new(problem: &Problem, machine: &'a TwoPlane) -> Self {
        Rigid {
            machine,
            model: TwoPlaneModel::new(machine, &problem.model),
        }
    }
}

impl OnPlanes<N> for Rigid<'_> {
    fn polar_inertia(&self) -> f64 {
        self.machine.rotor.polar_inertia_kg_m2
    }

    fn mechanical_energy(&self, y: &State) -> f64 {
        self.model.mechanical_energy(y)
    }

    fn measured(
        &self,
        problem: &Problem,
        planes: &[Problem; 2],
        y0: Option<State>,
        thermal: Option<[Thermal; 2]>,
        record_trace: bool,
        scale: f64,
        loss: [LossBounds; 2],
    ) -> Result<TwoPlaneRun> {
        let steady = LevitatedTwoPlane::new(self.machine, &problem.model).steady_state();
        let y0 =
            y0.unwrap_or_else(|| steady.initial_state(problem.amb.drop_phase_deg.to_radians()));
        let margins = steady.margins(
            [&planes[0], &planes[1]]
                .map(|p| (p.sleeve.race_clearance_m, p.buffer.rotor_clearance_m)),
        );
        measured_on_planes(
            &self.model,
            problem,
            planes,
            y0,
            margins,
            thermal,
            record_trace,
            scale,
            loss,
            |_| {},
        )
    }
}

/// A rotor on two bearing planes of `problem`, with the planar machine each plane stands
/// for, as its spin-down carries it on.
pub(super) struct Spun<'a, T> {
    problem: &'a Problem,
    planes: [Problem; 2],
    rotor: T,
}

impl<'a, T> Spun<'a, T> {
    /// The rotor `rotor` of `problem`, whose planes stand for `planes`.
    pub fn new(problem: &'a Problem, planes: [Problem; 2], rotor: T) -> Self {
        Spun {
            problem,
            planes,
            rotor,
        }
    }

    /// The planar machines the planes stand for.
    pub fn planes(&self) -> &[Problem; 2] {
        &self.planes
    }

    /// The rotor.
    pub fn rotor(&self) -> &T {
        &self.rotor
    }
}

impl<const M: usize, T: OnPlanes<M>> Spinning<M, 2> for Spun<'_, T> {
    const ROTOR_SPIN: usize = idx::ROTOR_SPIN;
    const RACE_SPIN: [usize; 2] = idx::RACE_SPIN;

    fn plane(&self, k: usize) -> &Problem {
        &self.planes[k]
    }

    fn polar_inertia(&self) -> f64 {
        self.rotor.polar_inertia()
    }

    fn mechanical_energy(&self, y: &SVector<f64, M>) -> f64 {
        self.rotor.mechanical_energy(y)
    }

    fn window(
        &self,
        y: SVector<f64, M>,
        length: f64,
        scale: f64,
        thermal: [Thermal; 2],
    ) -> Result<Window<M, 2>> {
        let mut windowed = self.problem.clone();
        windowed.simulation.duration_s = length;
        let w = self.rotor.measured(
            &windowed,
            &self.planes,
            Some(y),
            Some(thermal),
            false,
            scale,
            [LossBounds::NONE; 2],
        )?;
        Ok(Window {
            metrics: w.plane_metrics(),
            drag_j: w.drag_j,
            end_state: w.end_state,
            thermal: w.thermal,
            shaft: w.metrics.shaft,
        })
    }
}
