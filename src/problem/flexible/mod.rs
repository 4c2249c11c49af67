//! The flexible rotor's `[flexible]` section (docs/model.md, "Flexible rotor"): a shaft of
//! beam elements with discs, AMBs and unbalances at its nodes, written inline or read from a
//! rotor saved by ROSS.

mod rotor;

pub use rotor::{BeamEffects, Disc, FlexibleRotor, NodeAmb, NodeUnbalance, ShaftElement};
