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
/// The race-to-housing conductance (W/K).
pub const RACE_CONDUCTANCE: &str = "thermal.race_conductance_w_per_k";
/// The catcher bearing's radial internal clearance (m).
pub const RADIAL_CLEARANCE: &str = "catcher_bearing.radial_clearance_m";
/// The braking torque on the rotor after the drop (N m).
pub const BRAKE_TORQUE: &str = "rotor.brake_torque_n_m";
