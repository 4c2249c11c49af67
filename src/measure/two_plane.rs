//! One integration of a two-plane drop measured: each bearing plane's metrics, taken in by a
//! planar [`Accumulator`] of the machine that plane stands for, and the worst over them.

use crate::metrics::{Accumulator, BearingMetrics, Metrics};
use crate::model::levitated::PreDrop;
use crate::model::thermal::Thermal;
use crate::model::two_plane::levitated::LevitatedTwoPlane;
use crate::model::two_plane::TwoPlaneModel;
use crate::problem::{Problem, TwoPlane};
use crate::simulation::{integrate_drop, Sample};
use crate::Result;

/// The planes' names, in the order of the model's planes.
pub const PLANES: [&str; 2] = ["a", "b"];

/// The drop of the two-plane rotor `machine` of `problem` from its levitated steady state,
/// with every tolerance and the step floor times `scale`: its metrics, each plane's in
/// `bearings`, and each plane's trace.
pub(super) fn measured(
    problem: &Problem,
    machine: &TwoPlane,
    record_trace: bool,
    scale: f64,
) -> Result<(Metrics, Vec<Vec<Sample>>)> {
    let model = TwoPlaneModel::new(machine, &problem.model);
    let steady = LevitatedTwoPlane::new(machine, &problem.model).steady_state();
    let y0 = steady.initial_state(problem.amb.drop_phase_deg.to_radians());
    let planes = [0, 1].map(|k| machine.plane_problem(problem, k));
    let seen = [&planes[0], &planes[1]];
    let mut observers = seen.map(Accumulator::new);
    let run = integrate_drop(
        &model,
        seen,
        &problem.simulation.scaled(scale),
        y0,
        record_trace,
        seen.map(Thermal::new),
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
        let mut m = acc.finish(&end, &pre_drop, problem.simulation.duration_s);
        m.steps_accepted = run.stats.accepted;
        m.steps_rejected = run.stats.rejected;
        m.rhs_evaluations = run.stats.rhs_evaluations;
        m.energy = run.energy;
        m.set_heating(seen[k], &run.thermal[k].heating());
        m.wall_time_s = run.wall_time_s;
        bearings.push(BearingMetrics {
            plane: PLANES[k].to_string(),
            metrics: m,
        });
    }
    Ok((Metrics::worst_of(bearings), run.trace.into()))
}
