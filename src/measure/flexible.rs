//! One integration of a flexible rotor's drop measured, on the bearing planes of the
//! two-plane rotor: the reduced rotor's model and its levitated start, with the discs'
//! deflections and the shaft's bending stress over the drop (or over one full-dynamics
//! window of its spin-down).

use super::two_plane::{measured_on_planes, OnPlanes, PlanesRun};
use crate::metrics::LossBounds;
use crate::model::flexible::drop::{polar_inertia, State, N};
use crate::model::flexible::{FlexibleDropModel, LevitatedFlexible};
use crate::model::thermal::Thermal;
use crate::problem::{Flexible, Problem};
use crate::Result;

/// The flexible rotor `machine` and its reduced drop model.
pub(super) struct Reduced<'a> {
    machine: &'a Flexible,
    model: FlexibleDropModel,
}

impl<'a> Reduced<'a> {
    /// The rotor `machine` of `problem`.
    pub fn new(problem: &Problem, machine: &'a Flexible) -> Result<Self> {
        Ok(Reduced {
            machine,
            model: FlexibleDropModel::new(problem, machine)?,
        })
    }
}

impl OnPlanes<N> for Reduced<'_> {
    fn polar_inertia(&self) -> f64 {
        polar_inertia(&self.machine.rotor)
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
    ) -> Result<PlanesRun<N>> {
        let steady = LevitatedFlexible::of(problem)?.steady_state()?;
        let y0 = match y0 {
            Some(y) => y,
            None => self
                .model
                .initial_state(problem, problem.amb.drop_phase_deg.to_radians())?,
        };
        let margins = steady.margins(
            &planes
                .iter()
                .map(|p| (p.sleeve.race_clearance_m, p.buffer.rotor_clearance_m))
                .collect::<Vec<_>>(),
        );
        let mut shaft = self.model.shaft_start();
        let mut run = measured_on_planes(
            &self.model,
            problem,
            planes,
            y0,
            [margins[0], margins[1]],
            thermal,
            record_trace,
            scale,
            loss,
            |y| self.model.take_shaft(y, &mut shaft),
        )?;
        run.metrics.shaft = Some(shaft);
        Ok(run)
    }
}
