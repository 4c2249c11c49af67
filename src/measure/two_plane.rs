//! One integration of a two-plane drop measured: each bearing plane's metrics, taken in by a
//! planar [`Accumulator`] of the machine that plane stands for, and the worst over them; and
//! the two-plane rotor as its spin-down carries it on.

use super::spindown::{Spinning, Window};
use crate::metrics::{Accumulator, BearingMetrics, LossBounds, Metrics};
use crate::model::levitated::PreDrop;
use crate::model::thermal::Thermal;
use crate::model::two_plane::levitated::LevitatedTwoPlane;
use crate::model::two_plane::{idx, State, TwoPlaneModel, N};
use crate::problem::{Problem, TwoPlane};
use crate::simulation::{integrate_drop, Sample};
use crate::Result;

/// The planes' names, in the order of the model's planes.
pub const PLANES: [&str; 2] = ["a", "b"];

/// One integration of a two-plane drop: its metrics, traces and where it left the machine.
pub(super) struct TwoPlaneRun {
    /// The worst over the planes, each plane's in `bearings`.
    pub metrics: Metrics,
    /// Each plane's samples at the output interval (empty unless asked for).
    pub traces: Vec<Vec<Sample>>,
    /// Each plane's Palmgren drag work (J).
    pub drag_j: [f64; 2],
    /// The state at the end of the drop.
    pub end_state: State,
    /// Each plane's race and sleeve temperatures at the end of the drop.
    pub thermal: [Thermal; 2],
}

impl TwoPlaneRun {
    /// Each plane's own metrics, in the order of [`PLANES`].
    pub fn plane_metrics(&self) -> [Metrics; 2] {
        [0, 1].map(|k| self.metrics.bearings[k].metrics.clone())
    }
}

/// The drop of the two-plane rotor `machine` of `problem` from `y0` (its levitated steady
/// state when `None`), the planes' races and sleeves starting at the temperatures of
/// `thermal` (ambient when `None`), with every tolerance and the step floor times `scale`,
/// ended early once either plane has lost by its `loss`.
pub(super) fn measured(
    problem: &Problem,
    machine: &TwoPlane,
    y0: Option<State>,
    thermal: Option<[Thermal; 2]>,
    record_trace: bool,
    scale: f64,
    loss: [LossBounds; 2],
) -> Result<TwoPlaneRun> {
    let model = TwoPlaneModel::new(machine, &problem.model);
    let steady = LevitatedTwoPlane::new(machine, &problem.model).steady_state();
    let y0 = y0.unwrap_or_else(|| steady.initial_state(problem.amb.drop_phase_deg.to_radians()));
    let planes = [0, 1].map(|k| machine.plane_problem(problem, k));
    let seen = [&planes[0], &planes[1]];
    let mut observers = [0, 1].map(|k| Accumulator::new(seen[k]).with_loss(loss[k]));
    let run = integrate_drop(
        &model,
        seen,
        &problem.simulation.scaled(scale),
        y0,
        record_trace,
        thermal.unwrap_or_else(|| seen.map(Thermal::new)),
        &mut observers,
    )?;
    let margins =
        steady.margins(seen.map(|p| (p.sleeve.race_clearance_m, p.buffer.rotor_clearance_m)));
    let mut bearings = Vec::with_capacity(2);
    for (k, acc) in observers.iter().enumerate() {
        let pre_drop = PreDrop {
            contact: margins[k] <= 0.0,
            margin: margins[k],
        };
        let end = model.plane_state(&run.end_state, k);
        bearings.push(BearingMetrics {
            plane: PLANES[k].to_string(),
            metrics: super::plane_metrics(&run, k, acc, &end, &pre_drop, seen[k]),
        });
    }
    Ok(TwoPlaneRun {
        metrics: Metrics::worst_of(bearings),
        traces: run.trace.into(),
        drag_j: run.plane_work.map(|w| w.drag),
        end_state: run.end_state,
        thermal: run.thermal,
    })
}

/// The two-plane rotor `machine` of `problem`, with the planar machine each plane stands
/// for, as its spin-down carries it on.
pub(super) struct Spun<'a> {
    problem: &'a Problem,
    machine: &'a TwoPlane,
    planes: [Problem; 2],
    model: TwoPlaneModel,
}

impl<'a> Spun<'a> {
    /// The rotor `machine` of `problem`.
    pub fn new(problem: &'a Problem, machine: &'a TwoPlane) -> Self {
        Spun {
            problem,
            machine,
            planes: [0, 1].map(|k| machine.plane_problem(problem, k)),
            model: TwoPlaneModel::new(machine, &problem.model),
        }
    }
}

impl Spinning<N, 2> for Spun<'_> {
    const ROTOR_SPIN: usize = idx::ROTOR_SPIN;
    const RACE_SPIN: [usize; 2] = idx::RACE_SPIN;

    fn plane(&self, k: usize) -> &Problem {
        &self.planes[k]
    }

    fn polar_inertia(&self) -> f64 {
        self.machine.rotor.polar_inertia_kg_m2
    }

    fn mechanical_energy(&self, y: &State) -> f64 {
        self.model.mechanical_energy(y)
    }

    fn window(
        &self,
        y: State,
        length: f64,
        scale: f64,
        thermal: [Thermal; 2],
    ) -> Result<Window<N, 2>> {
        let mut windowed = self.problem.clone();
        windowed.simulation.duration_s = length;
        let w = measured(
            &windowed,
            self.machine,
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
        })
    }
}
