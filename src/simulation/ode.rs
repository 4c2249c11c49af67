//! The model's equations as systems the integrator can step: the integrator stays generic,
//! and the model knows nothing of how it is integrated.

use nalgebra::SVector;

use crate::integrator::OdeSystem;
use crate::model::levitated::LevitatedSystem;
use crate::model::{DropModel, State, N};

impl OdeSystem<N> for DropModel {
    #[inline]
    fn rhs(&self, _t: f64, y: &State) -> State {
        self.evaluate(y).0
    }
}

impl OdeSystem<8> for LevitatedSystem {
    fn rhs(&self, t: f64, y: &SVector<f64, 8>) -> SVector<f64, 8> {
        self.derivative(t, y)
    }
}
