//! The problem keys the code itself names (shorthand options, the paper's window, scenario
//! ranges), each defined once here, and what every machine key reads as to an engineer: its
//! symbol and unit, as the schema documents them, in [`KEYS`].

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
/// Angle of the orbit at which the AMBs are cut (deg).
pub const DROP_PHASE: &str = "amb.drop_phase_deg";

/// The unit a key's value is written in, as the schema documents it. A unit that takes SI
/// prefixes (`N/m` as `MN/m`, `m` as `µm`) says so, so that a value reads `0.91 MN/m`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Unit {
    /// The SI symbol, e.g. `N s/m`; empty for a pure number.
    pub symbol: &'static str,
    /// Whether the value is shown with an SI prefix (k, M, G, m, µ) rather than as written.
    pub prefixed: bool,
}

impl Unit {
    const fn si(symbol: &'static str) -> Unit {
        Unit {
            symbol,
            prefixed: true,
        }
    }

    const fn plain(symbol: &'static str) -> Unit {
        Unit {
            symbol,
            prefixed: false,
        }
    }

    /// A pure number (a ratio, a count, a coefficient).
    pub const NONE: Unit = Unit::plain("");

    /// The unit as a message about a problem file writes it, in ASCII: `kg m^2`, `m/s^2`,
    /// `deg`.
    pub fn ascii(self) -> String {
        self.symbol.replace('²', "^2").replace('°', "deg")
    }
}

/// What a problem key reads as: its symbol (the paper's, where it has one) and a short name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyInfo {
    /// The dotted key, as in a problem file.
    pub key: &'static str,
    /// The symbol in text, e.g. `K_f`; empty where the quantity has none, and its value then
    /// stands alone (`30000 rpm`, `179°`).
    pub symbol: &'static str,
    /// A short name, e.g. `buffer stiffness`.
    pub name: &'static str,
    /// The unit of the key's value.
    pub unit: Unit,
}

const fn info(key: &'static str, symbol: &'static str, name: &'static str, unit: Unit) -> KeyInfo {
    KeyInfo {
        key,
        symbol,
        name,
        unit,
    }
}

/// Every numeric key of the machine sections, with the symbol and unit its field in
/// `schema.rs`, `thermal.rs` or `two_plane.rs` documents. A bearing plane's own key
/// (`two_plane.a.buffer.stiffness_n_per_m`) reads as the shared key of its plane.
#[rustfmt::skip]
pub const KEYS: &[KeyInfo] = &[
    info("rotor.mass_kg", "m_r", "rotor mass", Unit::plain("kg")),
    info("rotor.polar_inertia_kg_m2", "J_r", "rotor polar inertia", Unit::plain("kg m²")),
    info("rotor.eccentricity_m", "e_r", "mass-centre eccentricity", Unit::si("m")),
    info(ROTOR_SPEED, "", "spin speed", Unit::plain("rpm")),
    info(BRAKE_TORQUE, "T_b", "braking torque", Unit::plain("N m")),
    info("sleeve.mass_kg", "m_s", "sleeve mass", Unit::plain("kg")),
    info("sleeve.race_clearance_m", "c", "sleeve-race clearance", Unit::si("m")),
    info(BUFFER_STIFFNESS, "K_f", "buffer stiffness", Unit::si("N/m")),
    info(BUFFER_DAMPING, "C_f", "buffer damping", Unit::si("N s/m")),
    info("buffer.rotor_clearance_m", "s", "rotor-sleeve clearance", Unit::si("m")),
    info("amb.stiffness_n_per_m", "K_mb", "AMB stiffness", Unit::si("N/m")),
    info("amb.damping_n_s_per_m", "C_mb", "AMB damping", Unit::si("N s/m")),
    info("amb.air_gap_m", "", "AMB air gap", Unit::si("m")),
    info(DROP_PHASE, "", "drop phase", Unit::plain("°")),
    info("catcher_bearing.count", "n_cb", "catcher bearings", Unit::NONE),
    info("catcher_bearing.bore_diameter_m", "d_i", "bore diameter", Unit::si("m")),
    info("catcher_bearing.outer_diameter_m", "d_e", "outer diameter", Unit::si("m")),
    info("catcher_bearing.width_m", "B", "bearing width", Unit::si("m")),
    info("catcher_bearing.pitch_diameter_m", "d_m", "pitch diameter", Unit::si("m")),
    info("catcher_bearing.ball_count", "Z", "balls", Unit::NONE),
    info("catcher_bearing.ball_diameter_m", "D_b", "ball diameter", Unit::si("m")),
    info("catcher_bearing.conformity", "f", "race conformity", Unit::NONE),
    info(RADIAL_CLEARANCE, "γ_r", "radial internal clearance", Unit::si("m")),
    info("catcher_bearing.youngs_modulus_pa", "E", "Young's modulus", Unit::si("Pa")),
    info("catcher_bearing.poisson_ratio", "ν", "Poisson's ratio", Unit::NONE),
    info("catcher_bearing.ball_stiffness_n_per_m1_5", "K_n", "ball-race stiffness", Unit::plain("N/m^1.5")),
    info("catcher_bearing.ball_offset_deg", "", "first ball's angle", Unit::plain("°")),
    info("catcher_bearing.race_mass_kg", "m_b", "inner-race mass", Unit::plain("kg")),
    info("catcher_bearing.race_inertia_kg_m2", "J_b", "inner-race inertia", Unit::plain("kg m²")),
    info("catcher_bearing.damping_n_s_per_m", "C_b", "race support damping", Unit::si("N s/m")),
    info("catcher_bearing.static_load_rating_n", "C_0", "static load rating", Unit::si("N")),
    info("catcher_bearing.dynamic_load_rating_n", "C", "dynamic load rating", Unit::si("N")),
    info("catcher_bearing.palmgren_f_l", "f_l", "Palmgren load factor", Unit::NONE),
    info("catcher_bearing.palmgren_f_0", "f_0", "Palmgren lubrication factor", Unit::NONE),
    info("catcher_bearing.oil_viscosity_cst", "ν_0", "oil viscosity", Unit::plain("cSt")),
    info("catcher_bearing.drag_sign_speed_rad_per_s", "", "drag sign ramp", Unit::plain("rad/s")),
    info("contact.stiffness_n_per_m10_9", "K_c", "contact stiffness", Unit::plain("N/m^(10/9)")),
    info("contact.damping_alpha_s_per_m", "α", "contact damping", Unit::plain("s/m")),
    info("contact.friction_dynamic", "μ_d", "dynamic friction", Unit::NONE),
    info("contact.friction_static", "μ_s", "static friction", Unit::NONE),
    info("contact.stick_window_m_per_s", "", "stick window", Unit::si("m/s")),
    info("contact.regularisation_speed_m_per_s", "v_reg", "friction regularisation", Unit::si("m/s")),
    info("contact.penetration_limit_m", "", "penetration limit", Unit::si("m")),
    info("thermal.race_heat_capacity_j_per_k", "", "race heat capacity", Unit::si("J/K")),
    info("thermal.sleeve_heat_capacity_j_per_k", "", "sleeve heat capacity", Unit::si("J/K")),
    info(RACE_CONDUCTANCE, "G_b", "race-housing conductance", Unit::si("W/K")),
    info("thermal.sleeve_conductance_w_per_k", "G_s", "sleeve-rotor conductance", Unit::si("W/K")),
    info("thermal.sleeve_heat_share", "", "sleeve's share of the heat", Unit::NONE),
    info("thermal.expansion_per_k", "α_T", "thermal expansion", Unit::plain("1/K")),
    info("two_plane.transverse_inertia_kg_m2", "I_t", "transverse inertia", Unit::plain("kg m²")),
    info("two_plane.mass_centre_m", "", "mass-centre position", Unit::si("m")),
    info("two_plane.eccentricity_phase_deg", "", "unbalance angle", Unit::plain("°")),
    info("two_plane.couple_unbalance_rad", "", "couple unbalance", Unit::plain("rad")),
    info("two_plane.couple_unbalance_phase_deg", "", "couple unbalance angle", Unit::plain("°")),
    info("flexible.drop_cutoff_hz", "f_c", "drop reduction cutoff", Unit::plain("Hz")),
    info("model.gravity_m_per_s2", "g", "gravity", Unit::plain("m/s²")),
    info(SIMULATION_DURATION, "", "simulated time", Unit::si("s")),
    info("simulation.rtol", "", "relative tolerance", Unit::NONE),
    info("simulation.atol_position_m", "", "position tolerance", Unit::si("m")),
    info("simulation.atol_angle_rad", "", "angle tolerance", Unit::plain("rad")),
    info("simulation.atol_velocity_m_per_s", "", "velocity tolerance", Unit::si("m/s")),
    info("simulation.atol_spin_rad_per_s", "", "spin tolerance", Unit::plain("rad/s")),
    info("simulation.max_step_s", "", "largest step", Unit::si("s")),
    info("simulation.min_step_s", "", "step floor", Unit::si("s")),
    info("simulation.output_interval_s", "", "output interval", Unit::si("s")),
    info("simulation.max_steps", "", "step budget", Unit::NONE),
    info("simulation.rest_speed_rpm", "", "rest speed", Unit::plain("rpm")),
    info("simulation.check_interval_s", "", "spin-down check interval", Unit::si("s")),
    info("metrics.first_impact_window_s", "", "first-impact window", Unit::si("s")),
    info("metrics.impact_merge_window_s", "", "impact merge window", Unit::si("s")),
    info("metrics.whirl_window_fraction", "", "whirl window", Unit::NONE),
];

/// What `key` reads as, and the bearing plane it belongs to (`"A"` for `two_plane.a.…` or
/// `flexible.a.…`);
/// `None` for a key [`KEYS`] does not list.
pub fn key_info(key: &str) -> Option<(KeyInfo, Option<String>)> {
    let plane = key
        .strip_prefix("two_plane.")
        .or_else(|| key.strip_prefix("flexible."))
        .and_then(|rest| rest.split_once('.'))
        .filter(|(plane, _)| plane.len() == 1);
    let (shared, plane) = match plane {
        Some((plane, shared)) => (shared, Some(plane.to_uppercase())),
        None => (key, None),
    };
    KEYS.iter()
        .chain(if plane.is_some() { PLANE_KEYS } else { &[] })
        .find(|i| i.key == shared)
        .map(|i| (*i, plane))
}

/// The unit of `key`'s value in ASCII ([`Unit::ascii`]); empty for a pure number and for a
/// key [`KEYS`] does not list.
pub fn ascii_unit(key: &str) -> String {
    key_info(key).map_or_else(String::new, |(info, _)| info.unit.ascii())
}

/// The keys a bearing plane has of its own, after `two_plane.X.`.
#[rustfmt::skip]
const PLANE_KEYS: &[KeyInfo] = &[
    info("cb_position_m", "", "catcher-bearing position", Unit::si("m")),
    info("amb_position_m", "", "AMB position", Unit::si("m")),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::{ProblemDoc, MACHINE_SECTIONS};

    /// The numeric leaves of `table` under `prefix`, as dotted keys.
    fn numeric_keys(prefix: &str, table: &toml::Table, out: &mut Vec<String>) {
        for (k, v) in table {
            let key = format!("{prefix}{k}");
            match v {
                toml::Value::Table(t) => numeric_keys(&format!("{key}."), t, out),
                toml::Value::Integer(_) | toml::Value::Float(_) => out.push(key),
                _ => {}
            }
        }
    }

    #[test]
    fn every_machine_key_of_the_bundled_problems_has_a_symbol_and_unit() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems");
        for name in ["paper.toml", "two-plane.toml", "no-buffer.toml"] {
            let problem = ProblemDoc::load(&dir.join(name))
                .unwrap()
                .resolve()
                .unwrap();
            let toml::Value::Table(table) = toml::Value::try_from(&problem).unwrap() else {
                panic!("a problem serialises to a table");
            };
            let mut keys = Vec::new();
            for section in MACHINE_SECTIONS.iter().chain(&["model"]) {
                if let Some(toml::Value::Table(t)) = table.get(*section) {
                    numeric_keys(&format!("{section}."), t, &mut keys);
                }
            }
            // `[two_plane]` as written, not as resolved into its rotor and planes.
            let text = std::fs::read_to_string(dir.join(name)).unwrap();
            let written: toml::Table = text.parse().unwrap();
            keys.retain(|k| !k.starts_with("two_plane."));
            if let Some(toml::Value::Table(t)) = written.get("two_plane") {
                numeric_keys("two_plane.", t, &mut keys);
            }
            assert!(keys.len() > 40, "{name}: {keys:?}");
            let missing: Vec<&String> = keys.iter().filter(|k| key_info(k).is_none()).collect();
            assert!(missing.is_empty(), "{name}: {missing:?}");
        }
    }
}
