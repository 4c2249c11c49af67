//! The flexible rotor (docs/model.md, "Flexible rotor"): a finite-element shaft of Timoshenko
//! beam elements with rigid discs, AMBs and seals at its nodes, assembled into mass, damping,
//! stiffness and gyroscopic matrices, and the damped modes of that linear system.

pub mod assembly;
pub mod beam;
pub mod drop;
pub mod levitated;
pub mod machine;
pub mod modes;
pub mod reduction;
pub mod shaft;
pub mod support;

pub use assembly::{Assembly, LinearSystem};
pub use drop::FlexibleDropModel;
pub use levitated::{LevitatedFlexible, PlaneSleeve, SteadyFlexible};
pub use machine::{problem_modes, ProblemModes, MODES_NEED_FLEXIBLE};
pub use modes::{damped_modes, lateral_deflection, shaped_modes, Mode, Whirl};
pub use reduction::{craig_bampton, Reduced};
pub use shaft::{DiscDeflection, ShaftFigures, ShaftGauge};
pub use support::{rotor_system, spin_supports, supports_of, with_supports, Support};

#[cfg(test)]
mod tests;
