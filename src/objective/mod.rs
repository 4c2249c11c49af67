//! The design objective: from one drop's metrics to a scalar, its named components, and the
//! margin of every constraint (the problem file's `[objective]`).
//!
//! Every constraint has a continuous margin, positive when it holds and negative by how far
//! it is violated, so that an optimiser is drawn back to the feasible region rather than
//! seeing a cliff. A hard constraint that fails makes the design infeasible and adds
//! `infeasible_penalty * (1 + violation)`; a soft one adds `weight * violation`.
//!
//! `spec.rs` holds the `[objective]` section and its defaults, `validate.rs` its checks
//! against the problem, `constraints.rs` the constraints and their margins, and `bounds.rs`
//! the figures past which a drop's objective is above a bound.

mod bounds;
mod constraints;
mod spec;
mod validate;

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::metrics::{bearing_planes, Metrics};
use crate::problem::Problem;

pub use constraints::{
    constraint_in_words, internal_clearance_margin, race_clearance_margin, CONSTRAINTS,
    DISC_CLEARANCE, SPIN_DOWN_CONSTRAINTS,
};
pub use spec::{
    ForceMetric, Mode, ObjectiveSpec, ISO_76_BALL_STRESS_PA, REQUIRED_DROPS,
    TEMPERATURE_RISE_LIMIT_K,
};

/// The objective of one drop (or of a design over its scenarios).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectiveValue {
    /// The scalar to minimise.
    pub objective: f64,
    /// Its parts by name (`force`, soft penalties, `infeasibility`); they add up to it.
    pub components: BTreeMap<String, f64>,
    /// Each constraint's margin (it holds when at least `required_margin`).
    pub constraints: BTreeMap<String, f64>,
    /// Every hard constraint holds.
    pub feasible: bool,
}
impl ObjectiveSpec {
    /// The objective of one drop.
    pub fn evaluate(&self, problem: &Problem, m: &Metrics) -> ObjectiveValue {
        // The load per bearing over the reference, the worst over the bearing planes.
        let force = bearing_planes(problem, m)
            .iter()
            .map(|b| {
                let cb = &b.machine.catcher_bearing;
                let reference = self.reference_force_n.unwrap_or(cb.static_load_rating_n);
                let force = match self.force_metric {
                    ForceMetric::Peak => b.metrics.peak_contact_force_n,
                    ForceMetric::FirstImpact => b.metrics.first_impact_peak_n,
                };
                force / f64::from(cb.count) / reference
            })
            .fold(f64::NEG_INFINITY, f64::max);
        let mut components = BTreeMap::new();
        components.insert("force".to_string(), self.force_weight * force);
        let mut constraints = BTreeMap::new();
        let mut feasible = true;
        let mut infeasibility = 0.0;
        for (name, mode, weight, margin) in self.margins(problem, m) {
            constraints.insert(name.to_string(), margin);
            let violation = (self.required_margin - margin).max(0.0);
            match mode {
                Mode::Hard if violation > 0.0 => {
                    feasible = false;
                    infeasibility += self.infeasible_penalty * (1.0 + violation);
                }
                Mode::Soft if violation > 0.0 => {
                    components.insert(name.to_string(), weight * violation);
                }
                _ => {}
            }
        }
        // The accuracy guard has already re-run such a drop tighter without settling it: its
        // margins are noise, so no constraint can be said to hold.
        if m.numerically_uncertain {
            feasible = false;
            infeasibility += self.infeasible_penalty;
        }
        if infeasibility > 0.0 {
            components.insert("infeasibility".to_string(), infeasibility);
        }
        ObjectiveValue {
            objective: components.values().sum(),
            components,
            constraints,
            feasible,
        }
    }

    /// The objective of a design whose simulation failed.
    pub fn failure(&self) -> ObjectiveValue {
        ObjectiveValue {
            objective: self.failure_penalty,
            components: BTreeMap::from([("failure".to_string(), self.failure_penalty)]),
            constraints: BTreeMap::new(),
            feasible: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::WhirlClass;
    use crate::problem::ProblemDoc;

    fn paper() -> Problem {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
        ProblemDoc::load(&path).unwrap().resolve().unwrap()
    }

    /// Metrics of a calm drop: 460 N peak (230 N per bearing), no contact beyond the race.
    fn calm() -> Metrics {
        Metrics {
            peak_contact_force_n: 460.0,
            peak_contact_force_time_s: 0.006,
            first_impact_peak_n: 400.0,
            peak_rotor_sleeve_force_n: 0.0,
            rotor_sleeve_collisions: 0,
            max_rotor_radius_m: 250e-6,
            max_sleeve_radius_m: 130e-6,
            rotor_radius_over_air_gap: 0.5,
            contact_fraction: 0.9,
            impacts: 1,
            max_penetration_m: 4e-6,
            max_rotor_sleeve_penetration_m: 0.0,
            min_rotor_sleeve_gap_m: Some(100e-6),
            contact_out_of_range: false,
            whirl_class: WhirlClass::Rocking,
            whirl_ratio: 0.0,
            whirl_revolutions: 0.0,
            whirl_window_contact_fraction: 1.0,
            peak_load_per_bearing_n: 230.0,
            cb_overloaded: false,
            max_ball_load_n: 80.0,
            max_contact_stress_pa: 2.1e9,
            max_inner_race_stress_pa: 2.1e9,
            max_outer_race_stress_pa: 1.7e9,
            race_revolutions: 30.0,
            fatigue_damage: Some(2e-3),
            drops_to_failure: Some(500.0),
            pre_drop_contact: false,
            pre_drop_clearance_margin: 0.2,
            energy: Default::default(),
            max_race_temperature_rise_k: 2.0,
            max_sleeve_temperature_rise_k: 0.5,
            min_race_clearance_m: 124.9e-6,
            min_internal_clearance_m: 2.2e-6,
            spin_down_time_s: None,
            whirl_onset_s: None,
            final_rotor_speed_rad_per_s: 2000.0,
            final_race_speed_rad_per_s: 1900.0,
            duration_s: 0.1,
            steps_accepted: 1,
            steps_rejected: 0,
            rhs_evaluations: 7,
            wall_time_s: 0.0,
            numerically_uncertain: false,
            warnings: Vec::new(),
            early_stop: None,
            shaft: None,
            bearings: Vec::new(),
        }
    }

    #[test]
    fn a_numerically_uncertain_drop_is_never_feasible() {
        let m = Metrics {
            numerically_uncertain: true,
            ..calm()
        };
        let spec = ObjectiveSpec::default();
        let v = spec.evaluate(&paper(), &m);
        assert!(!v.feasible, "{v:?}");
        assert!((v.components["infeasibility"] - spec.infeasible_penalty).abs() < 1e-12);
    }

    #[test]
    fn each_bearing_of_a_two_plane_rotor_is_judged_against_its_own_limits() {
        // problems/two-plane.toml with plane B's bearings rated at half of A's C_0 and B's
        // buffer stop at 180 um against A's 150 um, both planes dropping the same calm figures
        // (460 N on two bearings, 50 um of rotor - sleeve gap left): B decides both margins
        // it has its own limit for, and the force term.
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/two-plane.toml");
        let mut doc = ProblemDoc::load(&path).unwrap();
        doc.set_assignment("two_plane.b.catcher_bearing.static_load_rating_n=8000")
            .unwrap();
        doc.set_assignment("two_plane.b.buffer.rotor_clearance_m=1.8e-4")
            .unwrap();
        let problem = doc.resolve().unwrap();
        let plane = |name: &str| crate::metrics::BearingMetrics {
            plane: name.into(),
            metrics: Metrics {
                min_rotor_sleeve_gap_m: Some(50e-6),
                ..calm()
            },
        };
        let m = Metrics::worst_of(vec![plane("a"), plane("b")]);
        let v = ObjectiveSpec::default().evaluate(&problem, &m);
        // 230 N per bearing over B's C_0 = 8000 N, not A's (or the shared) 16000 N.
        assert!((v.objective - 230.0 / 8000.0).abs() < 1e-12, "{v:?}");
        assert!((v.constraints["cb_overload"] - (1.0 - 230.0 / 8000.0)).abs() < 1e-12);
        // 50 um of B's 180 um stop, not of the shared 150 um.
        assert!(
            (v.constraints["collision"] - 50.0 / 180.0).abs() < 1e-12,
            "{v:?}"
        );
    }

    #[test]
    fn calm_drop_scores_its_normalised_force_and_is_feasible() {
        let v = ObjectiveSpec::default().evaluate(&paper(), &calm());
        // 230 N per bearing over C_0 = 4300 N.
        assert!((v.objective - 230.0 / 4300.0).abs() < 1e-12, "{v:?}");
        assert!(v.feasible);
        assert!((v.constraints["collision"] - 0.5).abs() < 1e-12);
        assert!((v.constraints["orbit"] - 0.5).abs() < 1e-12);
        assert!((v.constraints["contact_out_of_range"] - 0.6).abs() < 1e-12);
        assert!((v.constraints["cb_overload"] - (1.0 - 230.0 / 4300.0)).abs() < 1e-12);
        assert!((v.constraints["contact_stress"] - 0.5).abs() < 1e-12);
        // 2 K of the race against 80 K.
        assert!((v.constraints["temperature_rise"] - 0.975).abs() < 1e-12);
        // 10 required drops of 500.
        assert!((v.constraints["drops_survived"] - 0.98).abs() < 1e-12);
        assert_eq!(v.components.len(), 1);
    }

    #[test]
    fn hard_violation_makes_the_design_infeasible_with_a_graded_penalty() {
        let mut m = calm();
        m.min_rotor_sleeve_gap_m = Some(-20e-6);
        m.whirl_class = WhirlClass::BackwardWhirl;
        m.whirl_revolutions = -3.0;
        let v = ObjectiveSpec::default().evaluate(&paper(), &m);
        assert!(!v.feasible);
        // Collision: margin -0.1, penalty 10 (1 + 0.1); whirl: margin -3, penalty 10 (1 + 3).
        assert!((v.components["infeasibility"] - 51.0).abs() < 1e-9, "{v:?}");
        assert!((v.objective - (51.0 + 230.0 / 4300.0)).abs() < 1e-9);
        let sum: f64 = v.components.values().sum();
        assert_eq!(sum, v.objective);
    }

    #[test]
    fn contact_stress_counts_against_its_limit_hard_or_soft() {
        let mut m = calm();
        m.max_contact_stress_pa = 4.62e9;
        // Off by default: reported, never penalised.
        let v = ObjectiveSpec::default().evaluate(&paper(), &m);
        assert!(v.feasible);
        assert!(
            (v.constraints["contact_stress"] + 0.1).abs() < 1e-12,
            "{v:?}"
        );
        let hard = ObjectiveSpec {
            contact_stress: Mode::Hard,
            ..ObjectiveSpec::default()
        };
        let v = hard.evaluate(&paper(), &m);
        assert!(!v.feasible);
        assert!(
            (v.components["infeasibility"] - 10.0 * 1.1).abs() < 1e-9,
            "{v:?}"
        );
        let soft = ObjectiveSpec {
            contact_stress: Mode::Soft,
            contact_stress_weight: 3.0,
            contact_stress_limit_pa: 5.0e9,
            required_margin: 0.1,
            ..ObjectiveSpec::default()
        };
        // 4.62 GPa against 5 GPa: margin 0.076, 0.024 short of the 0.1 required.
        let v = soft.evaluate(&paper(), &m);
        assert!(v.feasible);
        assert!(
            (v.components["contact_stress"] - 3.0 * 0.024).abs() < 1e-9,
            "{v:?}"
        );
    }

    #[test]
    fn soft_violation_adds_its_weight_and_stays_feasible() {
        let spec = ObjectiveSpec {
            orbit: Mode::Soft,
            orbit_weight: 4.0,
            ..ObjectiveSpec::default()
        };
        let mut m = calm();
        m.max_rotor_radius_m = 600e-6;
        let v = spec.evaluate(&paper(), &m);
        assert!(v.feasible);
        assert!((v.components["orbit"] - 4.0 * 0.2).abs() < 1e-12, "{v:?}");
        let off = ObjectiveSpec {
            orbit: Mode::Off,
            ..spec
        };
        let force = 230.0 / 4300.0;
        assert!((off.evaluate(&paper(), &m).objective - force).abs() < 1e-12);
    }

    #[test]
    fn a_closed_clearance_counts_only_where_its_constraint_is_on() {
        // The inner race grew 5 um past the paper's 2.5 um radial internal clearance, and the
        // sleeve 2 um past its 125 um sleeve - race clearance.
        let p = paper();
        let mut closed = calm();
        closed.min_internal_clearance_m = -5e-6;
        closed.min_race_clearance_m = -2e-6;
        let internal = -5e-6 / p.catcher_bearing.radial_clearance_m;
        let race = -2e-6 / p.sleeve.race_clearance_m;
        // Off (the default), the drop scores bit for bit as one whose clearances stay open.
        let off = ObjectiveSpec::default();
        let (open, shut) = (off.evaluate(&p, &calm()), off.evaluate(&p, &closed));
        assert_eq!(open.objective.to_bits(), shut.objective.to_bits());
        assert_eq!(
            (open.components, open.feasible),
            (shut.components, shut.feasible)
        );
        assert_eq!(shut.constraints["internal_clearance"], internal);
        assert_eq!(shut.constraints["race_clearance"], race);
        let hard = ObjectiveSpec {
            internal_clearance: Mode::Hard,
            ..ObjectiveSpec::default()
        };
        let v = hard.evaluate(&p, &closed);
        assert!(!v.feasible, "{v:?}");
        assert!((v.components["infeasibility"] - 10.0 * (1.0 - internal)).abs() < 1e-12);
        let soft = ObjectiveSpec {
            race_clearance: Mode::Soft,
            race_clearance_weight: 3.0,
            ..ObjectiveSpec::default()
        };
        let v = soft.evaluate(&p, &closed);
        assert!(v.feasible, "{v:?}");
        assert!(
            (v.components["race_clearance"] + 3.0 * race).abs() < 1e-12,
            "{v:?}"
        );
    }

    #[test]
    fn required_margin_rejects_designs_on_the_edge() {
        let mut m = calm();
        m.min_rotor_sleeve_gap_m = Some(10e-6);
        let spec = ObjectiveSpec::default();
        assert!(spec.evaluate(&paper(), &m).feasible);
        let strict = ObjectiveSpec {
            required_margin: 0.1,
            ..spec
        };
        let v = strict.evaluate(&paper(), &m);
        // Collision margin 0.05 against 0.1 required: violation 0.05.
        assert!(!v.feasible);
        assert!(
            (v.components["infeasibility"] - 10.0 * 1.05).abs() < 1e-9,
            "{v:?}"
        );
    }

    #[test]
    fn first_impact_metric_and_reference_force_are_used() {
        let spec = ObjectiveSpec {
            force_metric: ForceMetric::FirstImpact,
            reference_force_n: Some(100.0),
            ..ObjectiveSpec::default()
        };
        let v = spec.evaluate(&paper(), &calm());
        assert!((v.objective - 2.0).abs() < 1e-12, "{v:?}");
    }
}
