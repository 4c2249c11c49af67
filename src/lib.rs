//! rotordrop: rotor-drop simulation on catcher bearings with an elastic buffer, and the
//! design optimisation of that buffer.
#![warn(missing_docs)]

pub mod error;
pub mod optimise;

pub use error::{Error, Result};
