//! rotordrop: rotor-drop simulation on catcher bearings with an elastic buffer, and the
//! design optimisation of that buffer.
//!
//! The modules follow the flow: [`problem`] (file, overrides, validation) -> [`model`] (the
//! equations) -> [`integrator`] -> [`simulation`] (levitated state, drop, trace) ->
//! [`metrics`] -> [`measure`] (a drop's metrics, the accuracy guard, the spin-down) ->
//! [`objective`] -> [`study`] (the design study and its analyses, driving the
//! [`sweep`] and [`optimise`] engines) -> [`report`] (rendering) -> the command line.
//! `docs/architecture.md` says which file owns what.
#![warn(missing_docs)]

pub mod command;
pub mod error;
pub mod files;
pub mod hash;
pub mod integrator;
pub mod measure;
pub mod metrics;
pub mod model;
pub mod objective;
pub mod optimise;
pub mod problem;
pub mod progress;
pub mod report;
pub mod simulation;
pub mod stats;
pub mod study;
pub mod sweep;
pub mod table;

#[cfg(feature = "python")]
mod python;

pub use error::{Error, Result};
