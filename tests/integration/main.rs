//! rotordrop's integration tests, one module per concern, built as one test binary: one
//! build of the shared helpers and one link instead of one per file, and one pool of test
//! threads over the whole suite. `cargo test --test integration physics::` runs one module.

#[path = "../common/mod.rs"]
mod common;

mod accuracy;
mod catcher_bearing;
mod cli;
mod faults;
mod flexible;
mod inputs;
mod optimise;
mod paper;
mod physics;
mod properties;
mod report_render;
mod report_study;
mod robust;
mod study;
mod study_cli;
mod study_inputs;
mod sweep;
mod two_plane;
mod two_plane_spindown;
mod uncertainty;
mod validation_doc;
