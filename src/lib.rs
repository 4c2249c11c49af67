//! rotordrop: rotor-drop simulation on catcher bearings with an elastic buffer, and the
//! design optimisation of that buffer.
//!
//! The modules follow the flow: [`problem`] (file, overrides, validation) -> [`model`] (the
//! equations) -> [`integrator`] -> [`simulation`] (levitated state, drop, trace) ->
//! [`metrics`] -> objective -> optimise / [`sweep`] -> report.
#![warn(missing_docs)]

pub mod commands;
pub mod design;
pub mod error;
pub mod hash;
pub mod integrator;
pub mod lock;
pub mod metrics;
pub mod model;
pub mod objective;
pub mod optimise;
pub mod problem;
pub mod report;
pub mod simulation;
pub mod sweep;

pub use error::{Error, Result};
