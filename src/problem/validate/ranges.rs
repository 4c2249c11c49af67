//! Every number's allowed range, one named check per key in the order a problem file lists
//! them: the first key out of its range is the error.

use super::{
    Checker, Rule, ANGLE, DURATION_MIN_S, FRICTION_MAX, MIN_REST_SPEED_RPM, YOUNGS_MODULUS_PA,
};
use crate::problem::keys::{
    BRAKE_TORQUE, BUFFER_DAMPING, BUFFER_STIFFNESS, DROP_PHASE, RACE_CONDUCTANCE, RADIAL_CLEARANCE,
    ROTOR_SPEED, SIMULATION_DURATION,
};
use crate::problem::Problem;
use crate::Result;

use Rule::*;

/// One key's range check.
enum Check {
    /// A number within `rule`, its unit from `KEYS` and `note` added to it in the message.
    Number {
        key: &'static str,
        value: fn(&Problem) -> f64,
        rule: Rule,
        note: &'static str,
    },
    /// An optional number, within `rule` when given.
    Given {
        key: &'static str,
        value: fn(&Problem) -> Option<f64>,
        rule: Rule,
    },
    /// A whole number from `lo` to `hi`, `allowed` saying so in words.
    Whole {
        key: &'static str,
        value: fn(&Problem) -> u64,
        lo: u64,
        hi: u64,
        allowed: &'static str,
    },
    /// A range whose message says why it is there.
    Explained(fn(&Problem, &Checker) -> Result<()>),
}

const fn num(key: &'static str, value: fn(&Problem) -> f64, rule: Rule) -> Check {
    noted(key, value, rule, "")
}

const fn noted(
    key: &'static str,
    value: fn(&Problem) -> f64,
    rule: Rule,
    note: &'static str,
) -> Check {
    Check::Number {
        key,
        value,
        rule,
        note,
    }
}

impl Check {
    fn apply(&self, p: &Problem, c: &Checker) -> Result<()> {
        match *self {
            Check::Number {
                key,
                value,
                rule,
                note,
            } => c.num(key, value(p), rule, note),
            Check::Given { key, value, rule } => match value(p) {
                Some(v) => c.num(key, v, rule, ""),
                None => Ok(()),
            },
            Check::Whole {
                key,
                value,
                lo,
                hi,
                allowed,
            } => c.require(key, (lo..=hi).contains(&value(p)), allowed),
            Check::Explained(check) => check(p, c),
        }
    }

    #[cfg(test)]
    fn key(&self) -> Option<&'static str> {
        match *self {
            Check::Number { key, .. } | Check::Given { key, .. } | Check::Whole { key, .. } => {
                Some(key)
            }
            Check::Explained(_) => None,
        }
    }
}

/// The range check of the number the key `section.field` names, read from that field; a key
/// with a constant of its own in `problem::keys` is checked with [`num`] under that constant.
macro_rules! field {
    ($section:ident . $field:ident, $rule:expr) => {
        num(
            concat!(stringify!($section), ".", stringify!($field)),
            |p| p.$section.$field,
            $rule,
        )
    };
}

/// The ranges, section by section.
#[rustfmt::skip]
const RANGES: &[Check] = &[
    // Masses and inertias up to those of the largest turbomachinery on AMBs.
    field!(rotor.mass_kg, Positive(1e5)),
    field!(rotor.polar_inertia_kg_m2, Positive(1e5)),
    field!(rotor.eccentricity_m, NonNegative(1e-2)),
    num(ROTOR_SPEED, |p| p.rotor.speed_rpm, Within(-2e5, 2e5)),
    // Up to the torques of the largest AMB machines' motors.
    num(BRAKE_TORQUE, |p| p.rotor.brake_torque_n_m, NonNegative(1e6)),
    field!(sleeve.mass_kg, Positive(1e5)),
    field!(sleeve.race_clearance_m, Positive(1.0)),
    num(BUFFER_STIFFNESS, |p| p.buffer.stiffness_n_per_m, Positive(1e12)),
    num(BUFFER_DAMPING, |p| p.buffer.damping_n_s_per_m, NonNegative(1e7)),
    field!(buffer.rotor_clearance_m, Positive(1.0)),
    field!(amb.stiffness_n_per_m, Positive(1e10)),
    field!(amb.damping_n_s_per_m, NonNegative(1e7)),
    field!(amb.air_gap_m, Positive(1.0)),
    num(DROP_PHASE, |p| p.amb.drop_phase_deg, ANGLE),
    Check::Whole {
        key: "catcher_bearing.count",
        value: |p| u64::from(p.catcher_bearing.count),
        lo: 1,
        hi: 8,
        allowed: "must be a whole number of bearings from 1 to 8",
    },
    Check::Whole {
        key: "catcher_bearing.ball_count",
        value: |p| u64::from(p.catcher_bearing.ball_count),
        lo: 3,
        hi: 64,
        allowed: "must be a whole number of balls from 3 to 64",
    },
    field!(catcher_bearing.bore_diameter_m, Positive(10.0)),
    field!(catcher_bearing.outer_diameter_m, Positive(10.0)),
    field!(catcher_bearing.pitch_diameter_m, Positive(10.0)),
    field!(catcher_bearing.width_m, Positive(10.0)),
    field!(catcher_bearing.ball_diameter_m, Positive(1.0)),
    // Groove radius over ball diameter: above 0.5 (a ball fits its groove, and the Hertz
    // curvature sum stays positive); deep-groove bearings use 0.51 - 0.54.
    field!(catcher_bearing.conformity, Above(0.5, 1.0)),
    num(RADIAL_CLEARANCE, |p| p.catcher_bearing.radial_clearance_m, NonNegative(1e-2)),
    noted(
        "catcher_bearing.youngs_modulus_pa",
        |p| p.catcher_bearing.youngs_modulus_pa,
        Within(YOUNGS_MODULUS_PA.0, YOUNGS_MODULUS_PA.1),
        ", engineering polymers to diamond",
    ),
    field!(catcher_bearing.poisson_ratio, Above(0.0, 0.5)),
    Check::Given {
        key: "catcher_bearing.ball_stiffness_n_per_m1_5",
        value: |p| p.catcher_bearing.ball_stiffness_n_per_m1_5,
        rule: Positive(1e13),
    },
    field!(catcher_bearing.ball_offset_deg, ANGLE),
    field!(catcher_bearing.race_mass_kg, Positive(1e4)),
    field!(catcher_bearing.race_inertia_kg_m2, Positive(1e4)),
    field!(catcher_bearing.damping_n_s_per_m, NonNegative(1e7)),
    field!(catcher_bearing.static_load_rating_n, Positive(1e8)),
    Check::Given {
        key: "catcher_bearing.dynamic_load_rating_n",
        value: |p| p.catcher_bearing.dynamic_load_rating_n,
        rule: Positive(1e8),
    },
    // Palmgren's factors: f_l is 0.0003 - 0.003 for ball bearings, f_0 1 - 12 by
    // lubrication; the bounds leave an order of magnitude on top.
    field!(catcher_bearing.palmgren_f_l, NonNegative(0.1)),
    field!(catcher_bearing.palmgren_f_0, NonNegative(100.0)),
    field!(catcher_bearing.oil_viscosity_cst, NonNegative(1e5)),
    field!(catcher_bearing.drag_sign_speed_rad_per_s, Positive(100.0)),
    field!(contact.stiffness_n_per_m10_9, Positive(1e14)),
    // Hunt-Crossley's alpha is 0.08 - 0.5 s/m for metals; alpha times the impact speed
    // stays below 1 for any speed a drop reaches up to 10 s/m.
    field!(contact.damping_alpha_s_per_m, NonNegative(10.0)),
    field!(contact.friction_dynamic, NonNegative(FRICTION_MAX)),
    field!(contact.friction_static, NonNegative(FRICTION_MAX)),
    field!(contact.stick_window_m_per_s, Positive(1.0)),
    field!(contact.regularisation_speed_m_per_s, Positive(10.0)),
    field!(contact.penetration_limit_m, Positive(1e-2)),
    // Up to 100 g: shock-test rigs and vehicles; 0 is a drop without weight.
    field!(model.gravity_m_per_s2, NonNegative(1000.0)),
    noted(
        SIMULATION_DURATION,
        |p| p.simulation.duration_s,
        Within(DURATION_MIN_S, 100.0),
        "; a shorter drop does not resolve even one impact",
    ),
    field!(simulation.rtol, Above(1e-14, 0.1)),
    field!(simulation.atol_position_m, Positive(1e-3)),
    field!(simulation.atol_angle_rad, Positive(1.0)),
    field!(simulation.atol_velocity_m_per_s, Positive(1.0)),
    field!(simulation.atol_spin_rad_per_s, Positive(10.0)),
    field!(simulation.max_step_s, Positive(1.0)),
    field!(simulation.min_step_s, Positive(1.0)),
    field!(simulation.output_interval_s, Positive(100.0)),
    Check::Whole {
        key: "simulation.max_steps",
        value: |p| p.simulation.max_steps,
        lo: 10,
        hi: 10_000_000_000,
        allowed: "must be a whole number of steps from 10 to 1e10",
    },
    Check::Explained(rest_speed),
    // The averaged model needs a check (30 ms of full dynamics) shorter than its interval.
    field!(simulation.check_interval_s, Within(0.05, 3600.0)),
    field!(metrics.first_impact_window_s, Positive(100.0)),
    field!(metrics.impact_merge_window_s, NonNegative(100.0)),
    field!(metrics.whirl_window_fraction, Above(0.0, 1.0)),
    // Heat capacities from a gram of steel to a large machine's bearing; conductances up
    // to a water-cooled housing; expansion up to that of polymers.
    field!(thermal.race_heat_capacity_j_per_k, Positive(1e7)),
    field!(thermal.sleeve_heat_capacity_j_per_k, Positive(1e7)),
    num(RACE_CONDUCTANCE, |p| p.thermal.race_conductance_w_per_k, NonNegative(1e5)),
    field!(thermal.sleeve_conductance_w_per_k, NonNegative(1e5)),
    field!(thermal.sleeve_heat_share, Within(0.0, 1.0)),
    field!(thermal.expansion_per_k, NonNegative(2e-4)),
];

/// The rest speed a spin-down runs to. The cost of the last revolutions rises steeply: on
/// the paper's machine a spin-down to 1 rpm took 5 s, to 0.7 rpm more than 40 s and to
/// 0.3 rpm more than 60 s (release build, two loaded cores; 10 and 30 rpm took 4 to 5 s).
fn rest_speed(p: &Problem, c: &Checker) -> Result<()> {
    let rule = Within(MIN_REST_SPEED_RPM, 2e5);
    c.require(
        "simulation.rest_speed_rpm",
        rule.holds(p.simulation.rest_speed_rpm),
        format!(
            "{}; below {MIN_REST_SPEED_RPM} rpm a spin-down's cost rises steeply (to 0.7 \
             rpm it takes ten times as long as to 1 rpm) for a rotor already at rest in \
             all but name",
            rule.describe("rpm")
        ),
    )
}

impl Problem {
    /// Checks every value against its allowed range, in the order of [`RANGES`].
    pub(super) fn check_ranges(&self, c: &Checker) -> Result<()> {
        RANGES.iter().try_for_each(|check| check.apply(self, c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::keys::key_info;

    #[test]
    fn every_ranged_key_has_its_unit_in_the_key_table() {
        let missing: Vec<&str> = RANGES
            .iter()
            .filter_map(Check::key)
            .filter(|key| key_info(key).is_none())
            .collect();
        assert!(missing.is_empty(), "{missing:?}");
    }
}
