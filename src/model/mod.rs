//! The equations of the rotor-drop model (docs/model.md): contacts, friction, the catcher
//! bearing, the levitated phase and the drop phase.

pub mod bearing;
pub mod brake;
pub mod contact;
mod cube_root;
mod drop;
pub mod energy;
pub mod fatigue;
pub mod flexible;
pub mod friction;
pub mod hertz_stress;
pub mod levitated;
pub mod thermal;
pub mod two_plane;

pub use drop::{DropModel, Observables};

/// Number of first-order states of the drop phase.
pub const N: usize = 16;

/// The drop-phase state: positions, spin angles, velocities, spin speeds (SI).
pub type State = nalgebra::SVector<f64, N>;

/// Positions of the entries of [`State`]; vectors take two entries (X then Y).
pub mod idx {
    /// Rotor centre `p_r` (m).
    pub const ROTOR: usize = 0;
    /// Sleeve centre `p_s` (m).
    pub const SLEEVE: usize = 2;
    /// Inner-race centre `p_b` (m).
    pub const RACE: usize = 4;
    /// Rotor spin angle `theta_r` (rad).
    pub const ROTOR_ANGLE: usize = 6;
    /// Race spin angle `theta_b` (rad).
    pub const RACE_ANGLE: usize = 7;
    /// Rotor velocity (m/s).
    pub const ROTOR_V: usize = 8;
    /// Sleeve velocity (m/s).
    pub const SLEEVE_V: usize = 10;
    /// Race velocity (m/s).
    pub const RACE_V: usize = 12;
    /// Rotor spin speed `theta_r'` (rad/s).
    pub const ROTOR_SPIN: usize = 14;
    /// Race spin speed `theta_b'` (rad/s).
    pub const RACE_SPIN: usize = 15;
}

/// The kind of each state entry, for per-kind absolute tolerances.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateKind {
    /// A position (m).
    Position,
    /// A spin angle (rad).
    Angle,
    /// A velocity (m/s).
    Velocity,
    /// A spin speed (rad/s).
    Spin,
}

/// The kind of state entry `i`.
pub fn state_kind(i: usize) -> StateKind {
    match i {
        0..=5 => StateKind::Position,
        6 | 7 => StateKind::Angle,
        8..=13 => StateKind::Velocity,
        _ => StateKind::Spin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_state_entry_has_the_kind_of_its_quantity() {
        for (start, len, kind) in [
            (idx::ROTOR, 2, StateKind::Position),
            (idx::SLEEVE, 2, StateKind::Position),
            (idx::RACE, 2, StateKind::Position),
            (idx::ROTOR_ANGLE, 1, StateKind::Angle),
            (idx::RACE_ANGLE, 1, StateKind::Angle),
            (idx::ROTOR_V, 2, StateKind::Velocity),
            (idx::SLEEVE_V, 2, StateKind::Velocity),
            (idx::RACE_V, 2, StateKind::Velocity),
            (idx::ROTOR_SPIN, 1, StateKind::Spin),
            (idx::RACE_SPIN, 1, StateKind::Spin),
        ] {
            for i in start..start + len {
                assert_eq!(state_kind(i), kind, "entry {i}");
            }
        }
    }
}
