//! Problem files: TOML text -> overrides -> typed, validated [`Problem`].
//!
//! A problem is kept in two forms: the TOML table as written (so that any numeric key can be
//! overridden by `--set`, a design variable or a scenario, by its dotted name) and the typed
//! struct the model reads. [`ProblemDoc::resolve`] turns the first into the second and
//! validates every value.

mod flexible;
pub mod keys;
pub mod label;
mod load;
mod scenario;
mod schema;
mod thermal;
mod two_plane;
mod validate;

pub use flexible::{
    BeamEffects, Disc, Flexible, FlexiblePlane, FlexibleRotor, LinearSupport, NodeAmb,
    NodeUnbalance, ShaftElement, DEFAULT_DROP_CUTOFF_HZ,
};
pub use load::{
    compact_number, ignored_by, is_machine_key, ProblemDoc, MACHINE_SECTIONS, STUDY_SECTIONS,
};
pub use scenario::Scenario;
pub use schema::*;
pub use thermal::ThermalProperties;
pub use two_plane::{Plane, PlaneAmb, RigidRotor, TwoPlane};

use serde::{Deserialize, Serialize};

/// A complete, validated problem: the machine, the model options and the run settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Problem {
    /// Optional problem file this one extends (path relative to this file); merged key by key.
    #[serde(default, skip_serializing)]
    pub extends: Option<String>,
    /// Free-text description. Left out of the serialised form, so that rewording it does not
    /// change the hash that ties results files to the problem.
    #[serde(default, skip_serializing)]
    pub description: String,
    /// The rotor assembly.
    pub rotor: Rotor,
    /// The sleeve.
    pub sleeve: Sleeve,
    /// The elastic buffer.
    pub buffer: Buffer,
    /// The AMB.
    pub amb: Amb,
    /// The catcher bearings.
    pub catcher_bearing: CatcherBearing,
    /// Contact and friction constants.
    pub contact: Contact,
    /// Model options.
    pub model: ModelOptions,
    /// Integration settings.
    pub simulation: Simulation,
    /// Metric windows.
    pub metrics: MetricsOptions,
    /// Heat capacities and conductances of the race and sleeve (optional section).
    #[serde(default)]
    pub thermal: ThermalProperties,
    /// The two-plane rotor, resolved from the `[two_plane]` section and the shared sections
    /// when `model.rotor = "two_plane"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub two_plane: Option<TwoPlane>,
    /// The flexible rotor, resolved from the `[flexible]` section (and the ROSS file it may
    /// name) when `model.rotor = "flexible"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flexible: Option<Flexible>,
}

impl Problem {
    /// Spin speed at the drop (rad/s).
    pub fn spin_speed_rad_per_s(&self) -> f64 {
        self.rotor.speed_rpm * std::f64::consts::PI / 30.0
    }
}

/// The bundled `problems/paper.toml` with `overrides` (`--set` assignments), for unit tests.
#[cfg(test)]
pub(crate) fn bundled(overrides: &[&str]) -> Problem {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
    let mut doc = ProblemDoc::load(&path).expect("bundled problem loads");
    for set in overrides {
        doc.set_assignment(set).expect("a valid override");
    }
    doc.resolve().expect("bundled problem resolves")
}
