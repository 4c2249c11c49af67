//! The `[thermal]` section: the lumped heat capacities and conductances of the catcher
//! bearing's inner races and the sleeve (docs/model.md, "Heat"). Optional: absent, it takes
//! the defaults below, each with its source.

use serde::{Deserialize, Serialize};

/// Heat capacities, conductances and expansion of the race and sleeve nodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThermalProperties {
    /// Heat capacity of the inner races of all `n_cb` bearings (J/K). Default 18.4: 2 x
    /// 0.02 kg (Table 1's race mass) x 460 J/(kg K), AISI 52100 bearing steel.
    pub race_heat_capacity_j_per_k: f64,
    /// Heat capacity of the sleeve (J/K). Default 230: Table 1's 0.5 kg x 460 J/(kg K), steel.
    pub sleeve_heat_capacity_j_per_k: f64,
    /// Conductance from the inner races through balls and outer races to the housing (W/K).
    /// Default 1.0: an assumption, about 0.5 W/K per small deep-groove bearing.
    pub race_conductance_w_per_k: f64,
    /// Conductance from the sleeve through the buffer to the rotor (W/K). Default 0.5: an
    /// assumption; an elastomer or spring buffer conducts less than the bearing.
    pub sleeve_conductance_w_per_k: f64,
    /// Share of the sleeve - race friction heat that enters the sleeve. Default 0.5: Blok's
    /// partition between two bodies of one material.
    pub sleeve_heat_share: f64,
    /// Linear thermal expansion of sleeve and races (1/K). Default 11.5e-6: AISI 52100.
    pub expansion_per_k: f64,
}

impl Default for ThermalProperties {
    fn default() -> Self {
        ThermalProperties {
            race_heat_capacity_j_per_k: 18.4,
            sleeve_heat_capacity_j_per_k: 230.0,
            race_conductance_w_per_k: 1.0,
            sleeve_conductance_w_per_k: 0.5,
            sleeve_heat_share: 0.5,
            expansion_per_k: 11.5e-6,
        }
    }
}
