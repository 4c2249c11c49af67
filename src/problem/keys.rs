//! The problem keys the code itself names (shorthand options, the paper's window, scenario
//! ranges), each defined once here, next to the schema that gives its unit.

/// Buffer stiffness `K_f` (N/m).
pub const BUFFER_STIFFNESS: &str = "buffer.stiffness_n_per_m";
/// Buffer damping `C_f` (N s/m).
pub const BUFFER_DAMPING: &str = "buffer.damping_n_s_per_m";
/// Rotor spin speed at the drop (rpm).
pub const ROTOR_SPEED: &str = "rotor.speed_rpm";
/// Simulated time after the drop (s).
pub const SIMULATION_DURATION: &str = "simulation.duration_s";
