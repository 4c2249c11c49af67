//! The model's equations as systems the integrator can step and the simulation can observe:
//! the integrator stays generic, and the model knows nothing of how it is integrated.

use nalgebra::SVector;

use super::DropSystem;
use crate::integrator::OdeSystem;
use crate::model::energy::Powers;
use crate::model::flexible::drop::{self as flexible, FlexibleDropModel};
use crate::model::levitated::LevitatedSystem;
use crate::model::two_plane::{self, TwoPlaneModel};
use crate::model::{DropModel, Observables, State, StateKind, N};

impl OdeSystem<N> for DropModel {
    #[inline]
    fn rhs(&self, _t: f64, y: &State) -> State {
        self.evaluate(y).0
    }
}

impl DropSystem<N, 1> for DropModel {
    #[inline]
    fn forces(&self, y: &State) -> (State, [Observables; 1]) {
        let (dy, obs) = self.evaluate(y);
        (dy, [obs])
    }

    #[inline]
    fn plane_state(&self, y: &State, _k: usize) -> State {
        *y
    }

    fn mechanical_energy(&self, y: &State) -> f64 {
        DropModel::mechanical_energy(self, y)
    }

    fn state_kind(i: usize) -> StateKind {
        crate::model::state_kind(i)
    }

    fn powers(&self, y: &State, dy: &State, obs: &[Observables; 1]) -> [Powers; 1] {
        [DropModel::powers(self, y, dy, &obs[0])]
    }
}

impl OdeSystem<{ two_plane::N }> for TwoPlaneModel {
    #[inline]
    fn rhs(&self, _t: f64, y: &two_plane::State) -> two_plane::State {
        self.derivative(y)
    }
}

impl DropSystem<{ two_plane::N }, 2> for TwoPlaneModel {
    #[inline]
    fn forces(&self, y: &two_plane::State) -> (two_plane::State, [Observables; 2]) {
        self.evaluate(y)
    }

    #[inline]
    fn plane_state(&self, y: &two_plane::State, k: usize) -> State {
        TwoPlaneModel::plane_state(self, y, k)
    }

    fn mechanical_energy(&self, y: &two_plane::State) -> f64 {
        TwoPlaneModel::mechanical_energy(self, y)
    }

    fn state_kind(i: usize) -> StateKind {
        two_plane::state_kind(i)
    }

    fn powers(
        &self,
        y: &two_plane::State,
        dy: &two_plane::State,
        obs: &[Observables; 2],
    ) -> [Powers; 2] {
        TwoPlaneModel::powers(self, y, dy, obs)
    }
}

impl OdeSystem<{ flexible::N }> for FlexibleDropModel {
    #[inline]
    fn rhs(&self, _t: f64, y: &flexible::State) -> flexible::State {
        self.derivative(y)
    }
}

impl DropSystem<{ flexible::N }, 2> for FlexibleDropModel {
    #[inline]
    fn forces(&self, y: &flexible::State) -> (flexible::State, [Observables; 2]) {
        self.evaluate(y)
    }

    #[inline]
    fn plane_state(&self, y: &flexible::State, k: usize) -> State {
        FlexibleDropModel::plane_state(self, y, k)
    }

    fn mechanical_energy(&self, y: &flexible::State) -> f64 {
        FlexibleDropModel::mechanical_energy(self, y)
    }

    fn state_kind(i: usize) -> StateKind {
        flexible::state_kind(i)
    }

    fn powers(
        &self,
        y: &flexible::State,
        dy: &flexible::State,
        obs: &[Observables; 2],
    ) -> [Powers; 2] {
        FlexibleDropModel::powers(self, y, dy, obs)
    }
}

impl OdeSystem<8> for LevitatedSystem {
    fn rhs(&self, t: f64, y: &SVector<f64, 8>) -> SVector<f64, 8> {
        self.derivative(t, y)
    }
}
