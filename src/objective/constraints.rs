//! The constraints: their names, their margins for a drop, and their names in words.

use super::spec::{Mode, ObjectiveSpec};
use crate::metrics::{bearing_planes, Metrics, WhirlClass};
use crate::problem::Problem;

/// The constraints, by the names their margins are reported under.
pub const CONSTRAINTS: [&str; 11] = [
    "collision",
    "orbit",
    "backward_whirl",
    "pre_drop_contact",
    "contact_out_of_range",
    "cb_overload",
    "contact_stress",
    "temperature_rise",
    "drops_survived",
    "internal_clearance",
    "race_clearance",
];

/// The constraints judged over the spin-down to rest: one that is not off needs
/// `simulation.until = "rest"`, so that every evaluation runs the drop to rest.
pub const SPIN_DOWN_CONSTRAINTS: [&str; 2] = ["internal_clearance", "race_clearance"];
/// The constraint on a flexible rotor's discs, reported beside [`CONSTRAINTS`] only where it
/// applies.
pub const DISC_CLEARANCE: &str = "disc_clearance";
/// A constraint of [`CONSTRAINTS`] or [`DISC_CLEARANCE`] as an engineer names it in plain
/// text; its identifier stays the JSON key and CSV column.
pub fn constraint_in_words(constraint: &str) -> String {
    let name = match constraint {
        "collision" => "rotor-sleeve collision",
        "orbit" => "orbit amplitude",
        "pre_drop_contact" => "pre-drop contact",
        "contact_out_of_range" => "contact model range",
        "cb_overload" => "CB static load (C_0)",
        "contact_stress" => "ball contact stress",
        "drops_survived" => "drops survived (fatigue)",
        other => return other.replace('_', " "),
    };
    name.to_string()
}

/// The internal-clearance margin of bearing plane `p` (a planar machine) with figures `m`: the
/// smallest radial internal clearance over the run, a fraction of the cold one.
pub fn internal_clearance_margin(p: &Problem, m: &Metrics) -> f64 {
    m.min_internal_clearance_m / p.catcher_bearing.radial_clearance_m
}

/// The sleeve - race clearance margin of bearing plane `p` with figures `m`: the smallest
/// clearance over the run, a fraction of the cold one.
pub fn race_clearance_margin(p: &Problem, m: &Metrics) -> f64 {
    m.min_race_clearance_m / p.sleeve.race_clearance_m
}
impl ObjectiveSpec {
    /// The disc-clearance constraint's name, mode, weight and margin for metrics `m`, when
    /// the rotor is flexible and the clearance is given.
    fn disc_clearance_margin(&self, m: &Metrics) -> Option<(&'static str, Mode, f64, f64)> {
        let clearance = self.disc_clearance_m?;
        let shaft = m.shaft.as_ref()?;
        Some((
            DISC_CLEARANCE,
            self.disc_clearance,
            self.disc_clearance_weight,
            1.0 - shaft.max_disc_deflection_m() / clearance,
        ))
    }

    /// Each constraint's name, mode and soft weight, in the order of [`CONSTRAINTS`].
    pub fn constraint_modes(&self) -> [(&'static str, Mode, f64); 11] {
        [
            (CONSTRAINTS[0], self.collision, self.collision_weight),
            (CONSTRAINTS[1], self.orbit, self.orbit_weight),
            (
                CONSTRAINTS[2],
                self.backward_whirl,
                self.backward_whirl_weight,
            ),
            (
                CONSTRAINTS[3],
                self.pre_drop_contact,
                self.pre_drop_contact_weight,
            ),
            (
                CONSTRAINTS[4],
                self.contact_out_of_range,
                self.contact_out_of_range_weight,
            ),
            (CONSTRAINTS[5], self.cb_overload, self.cb_overload_weight),
            (
                CONSTRAINTS[6],
                self.contact_stress,
                self.contact_stress_weight,
            ),
            (
                CONSTRAINTS[7],
                self.temperature_rise,
                self.temperature_rise_weight,
            ),
            (
                CONSTRAINTS[8],
                self.drops_survived,
                self.drops_survived_weight,
            ),
            (
                CONSTRAINTS[9],
                self.internal_clearance,
                self.internal_clearance_weight,
            ),
            (
                CONSTRAINTS[10],
                self.race_clearance,
                self.race_clearance_weight,
            ),
        ]
    }

    /// The constraints' margins for a drop of `problem` with metrics `m`, with each one's mode
    /// and weight, in the order of [`CONSTRAINTS`], then [`DISC_CLEARANCE`] where it applies;
    /// of a two-plane rotor, the smallest over its bearings, each judged against its own
    /// plane's limits.
    pub fn margins(&self, problem: &Problem, m: &Metrics) -> Vec<(&'static str, Mode, f64, f64)> {
        let values = bearing_planes(problem, m)
            .iter()
            .map(|b| self.plane_margins(&b.machine, b.metrics))
            .reduce(|a, b| std::array::from_fn(|i| a[i].min(b[i])))
            .expect("a drop has a bearing plane");
        self.constraint_modes()
            .into_iter()
            .zip(values)
            .map(|((name, mode, weight), margin)| (name, mode, weight, margin))
            .chain(self.disc_clearance_margin(m))
            .collect()
    }

    /// The margins of one bearing plane, the planar machine `problem`, with figures `m`.
    fn plane_margins(&self, problem: &Problem, m: &Metrics) -> [f64; 11] {
        let orbit_limit = self.orbit_limit_m.unwrap_or(problem.amb.air_gap_m);
        let collision = m
            .min_rotor_sleeve_gap_m
            .map_or(1.0, |gap| gap / problem.buffer.rotor_clearance_m);
        let whirl = if m.whirl_class == WhirlClass::BackwardWhirl {
            -m.whirl_revolutions.abs()
        } else {
            1.0 - (-m.whirl_revolutions).clamp(0.0, 1.0)
        };
        let penetration = m.max_penetration_m.max(m.max_rotor_sleeve_penetration_m);
        [
            collision,
            1.0 - m.max_rotor_radius_m / orbit_limit,
            whirl,
            m.pre_drop_clearance_margin,
            1.0 - penetration / problem.contact.penetration_limit_m,
            1.0 - m.peak_load_per_bearing_n / problem.catcher_bearing.static_load_rating_n,
            1.0 - m.max_contact_stress_pa / self.contact_stress_limit_pa,
            self.temperature_margin(m),
            1.0 - self.required_drops * m.fatigue_damage.unwrap_or(0.0),
            internal_clearance_margin(problem, m),
            race_clearance_margin(problem, m),
        ]
    }

    /// The temperature-rise margin of one bearing plane with figures `m`.
    pub fn temperature_margin(&self, m: &Metrics) -> f64 {
        1.0 - m
            .max_race_temperature_rise_k
            .max(m.max_sleeve_temperature_rise_k)
            / self.temperature_rise_limit_k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_constraint_has_a_name_in_words_not_its_identifier() {
        for constraint in CONSTRAINTS.into_iter().chain([DISC_CLEARANCE]) {
            let name = constraint_in_words(constraint);
            assert!(
                !name.contains('_') || name.contains("C_0"),
                "{constraint}: {name}"
            );
        }
    }
}
