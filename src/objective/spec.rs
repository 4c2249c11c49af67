//! The `[objective]` section: how each constraint enters the objective, its weights and
//! limits, and their defaults.

use serde::{Deserialize, Serialize};

/// Default limit of the race and sleeve temperature rise (K): bearing steel with the standard
/// heat treatment (the manufacturers' stabilisation class SN) keeps its dimensions to
/// 120 deg C, 80 K above a 40 deg C machine.
pub const TEMPERATURE_RISE_LIMIT_K: f64 = 80.0;

/// Default number of drops the catcher bearing must survive by fatigue: no standard sets
/// one, so a machine's specification should.
pub const REQUIRED_DROPS: f64 = 10.0;

/// ISO 76's static-capacity contact stress of ball bearings (Pa): the Hertz pressure at the
/// most loaded ball under the static load rating `C_0`.
pub const ISO_76_BALL_STRESS_PA: f64 = 4.2e9;
/// How a constraint enters the objective.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Violation makes the design infeasible.
    Hard,
    /// Violation adds a weighted penalty; the design stays feasible.
    Soft,
    /// Reported, never penalised.
    Off,
}

/// Which force figure the force term uses.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceMetric {
    /// Peak `F_n` over the whole drop (the paper's Fig. 3).
    #[default]
    Peak,
    /// Peak of the first impact: well conditioned where the 0.1 s peak is chaotic.
    FirstImpact,
}
/// The `[objective]` section. Defaults: force by the CB load rating, no collision, no
/// backward whirl, orbit inside the AMB gap, no pre-drop contact and contact law in range as
/// hard constraints; CB overload reported only (the force term already carries it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ObjectiveSpec {
    /// Reference load per bearing (N) the peak load is divided by; default the static load
    /// rating `C_0`.
    pub reference_force_n: Option<f64>,
    /// Which force figure.
    pub force_metric: ForceMetric,
    /// Weight of the force term.
    pub force_weight: f64,
    /// Rotor - sleeve collision (margin: smallest gap / `s`).
    pub collision: Mode,
    /// Weight of a soft collision violation.
    pub collision_weight: f64,
    /// Rotor orbit inside `orbit_limit_m` (margin: `1 - max radius / limit`).
    pub orbit: Mode,
    /// Orbit limit (m); default the AMB air gap.
    pub orbit_limit_m: Option<f64>,
    /// Weight of a soft orbit violation.
    pub orbit_weight: f64,
    /// No backward whirl (margin: 1 less the backward revolutions, negative in whirl).
    pub backward_whirl: Mode,
    /// Weight of a soft whirl violation.
    pub backward_whirl_weight: f64,
    /// No contact while levitated (margin: the orbit's free clearance fraction).
    pub pre_drop_contact: Mode,
    /// Weight of a soft pre-drop violation.
    pub pre_drop_contact_weight: f64,
    /// Penetrations inside the contact law's range (margin: `1 - max penetration / limit`).
    pub contact_out_of_range: Mode,
    /// Weight of a soft out-of-range violation.
    pub contact_out_of_range_weight: f64,
    /// Peak load per bearing below `C_0` (margin: `1 - load / C_0`).
    pub cb_overload: Mode,
    /// Weight of a soft overload violation.
    pub cb_overload_weight: f64,
    /// Hertz pressure of the most loaded ball below `contact_stress_limit_pa` (margin:
    /// `1 - stress / limit`).
    pub contact_stress: Mode,
    /// Contact stress limit (Pa); default ISO 76's 4.2 GPa for ball bearings.
    pub contact_stress_limit_pa: f64,
    /// Weight of a soft contact-stress violation.
    pub contact_stress_weight: f64,
    /// Race and sleeve temperature rise below `temperature_rise_limit_k` (margin:
    /// `1 - largest rise / limit`).
    pub temperature_rise: Mode,
    /// Temperature rise limit (K); default 80.
    pub temperature_rise_limit_k: f64,
    /// Weight of a soft temperature-rise violation.
    pub temperature_rise_weight: f64,
    /// The bearing survives `required_drops` such drops by fatigue (margin: `1 - required
    /// drops x fatigue damage`, 1 when the problem gives no dynamic load rating and no damage
    /// is counted). Needs `catcher_bearing.dynamic_load_rating_n` unless off.
    pub drops_survived: Mode,
    /// Drops the bearing must survive; default 10.
    pub required_drops: f64,
    /// Weight of a soft drops-survived violation.
    pub drops_survived_weight: f64,
    /// The bearing's radial internal clearance stays open as the inner race grows over the
    /// spin-down (margin: smallest internal clearance / cold radial clearance). Not off
    /// needs `simulation.until = "rest"`.
    pub internal_clearance: Mode,
    /// Weight of a soft internal-clearance violation.
    pub internal_clearance_weight: f64,
    /// The sleeve - race clearance stays open as race and sleeve grow over the spin-down
    /// (margin: smallest sleeve - race clearance / cold clearance). Not off needs
    /// `simulation.until = "rest"`.
    pub race_clearance: Mode,
    /// Weight of a soft race-clearance violation.
    pub race_clearance_weight: f64,
    /// Every disc of a flexible rotor clears its seal or stator: its largest deflection from
    /// the line through the catcher-bearing nodes below `disc_clearance_m` (margin:
    /// `1 - largest deflection / clearance`, reported as `disc_clearance` whenever the
    /// clearance is given). Needs `disc_clearance_m` unless off; flexible rotors only.
    pub disc_clearance: Mode,
    /// Radial clearance of every disc to its seal or stator (m); no default.
    pub disc_clearance_m: Option<f64>,
    /// Weight of a soft disc-clearance violation.
    pub disc_clearance_weight: f64,
    /// Margin every hard and soft constraint must keep (fraction of its limit): 0 accepts a
    /// design on the edge; 0.1 asks for 10 % to spare.
    pub required_margin: f64,
    /// Added per violated hard constraint, times `1 + violation`.
    pub infeasible_penalty: f64,
    /// The objective of a design whose simulation failed: large, finite.
    pub failure_penalty: f64,
}

impl Default for ObjectiveSpec {
    fn default() -> Self {
        ObjectiveSpec {
            reference_force_n: None,
            force_metric: ForceMetric::Peak,
            force_weight: 1.0,
            collision: Mode::Hard,
            collision_weight: 1.0,
            orbit: Mode::Hard,
            orbit_limit_m: None,
            orbit_weight: 1.0,
            backward_whirl: Mode::Hard,
            backward_whirl_weight: 1.0,
            pre_drop_contact: Mode::Hard,
            pre_drop_contact_weight: 1.0,
            contact_out_of_range: Mode::Hard,
            contact_out_of_range_weight: 1.0,
            cb_overload: Mode::Off,
            cb_overload_weight: 1.0,
            contact_stress: Mode::Off,
            contact_stress_limit_pa: ISO_76_BALL_STRESS_PA,
            contact_stress_weight: 1.0,
            temperature_rise: Mode::Off,
            temperature_rise_limit_k: TEMPERATURE_RISE_LIMIT_K,
            temperature_rise_weight: 1.0,
            drops_survived: Mode::Off,
            required_drops: REQUIRED_DROPS,
            drops_survived_weight: 1.0,
            internal_clearance: Mode::Off,
            internal_clearance_weight: 1.0,
            race_clearance: Mode::Off,
            race_clearance_weight: 1.0,
            disc_clearance: Mode::Off,
            disc_clearance_m: None,
            disc_clearance_weight: 1.0,
            required_margin: 0.0,
            infeasible_penalty: 10.0,
            failure_penalty: 1e6,
        }
    }
}
