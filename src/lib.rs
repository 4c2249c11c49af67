//! rotordrop: rotor-drop simulation on catcher bearings with an elastic buffer, and the
//! design optimisation of that buffer.
#![warn(missing_docs)]

pub mod error;
pub mod sweep;

pub use error::{Error, Result};
pub mod integrator;
pub mod metrics;
pub mod model;
pub mod problem;
pub mod simulation;
