//! The design objective: from one drop's metrics to a scalar, its named components, and the
//! margin of every constraint (the problem file's `[objective]`).
//!
//! Every constraint has a continuous margin, positive when it holds and negative by how far
//! it is violated, so that an optimiser is drawn back to the feasible region rather than
//! seeing a cliff. A hard constraint that fails makes the design infeasible and adds
//! `infeasible_penalty * (1 + violation)`; a soft one adds `weight * violation`.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::metrics::{bearing_planes, LossBounds, Metrics, WhirlClass};
use crate::problem::{Problem, ProblemDoc};
use crate::Result;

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
    /// Reads and validates `[objective]` (all keys optional).
    pub fn from_doc(doc: &ProblemDoc) -> Result<Self> {
        let spec: ObjectiveSpec = doc.deserialize_part("objective")?;
        let positive = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(doc.invalid(key, "must be a finite number > 0"))
            }
        };
        let non_negative = |key: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(doc.invalid(key, "must be a finite number >= 0"))
            }
        };
        if let Some(f) = spec.reference_force_n {
            positive("objective.reference_force_n", f)?;
        }
        if let Some(l) = spec.orbit_limit_m {
            positive("objective.orbit_limit_m", l)?;
        }
        for (key, w) in [
            ("objective.force_weight", spec.force_weight),
            ("objective.collision_weight", spec.collision_weight),
            ("objective.orbit_weight", spec.orbit_weight),
            (
                "objective.backward_whirl_weight",
                spec.backward_whirl_weight,
            ),
            (
                "objective.pre_drop_contact_weight",
                spec.pre_drop_contact_weight,
            ),
            (
                "objective.contact_out_of_range_weight",
                spec.contact_out_of_range_weight,
            ),
            ("objective.cb_overload_weight", spec.cb_overload_weight),
            (
                "objective.contact_stress_weight",
                spec.contact_stress_weight,
            ),
            (
                "objective.temperature_rise_weight",
                spec.temperature_rise_weight,
            ),
            (
                "objective.drops_survived_weight",
                spec.drops_survived_weight,
            ),
            (
                "objective.internal_clearance_weight",
                spec.internal_clearance_weight,
            ),
            (
                "objective.race_clearance_weight",
                spec.race_clearance_weight,
            ),
            ("objective.infeasible_penalty", spec.infeasible_penalty),
            (
                "objective.disc_clearance_weight",
                spec.disc_clearance_weight,
            ),
        ] {
            non_negative(key, w)?;
        }
        positive("objective.failure_penalty", spec.failure_penalty)?;
        positive(
            "objective.contact_stress_limit_pa",
            spec.contact_stress_limit_pa,
        )?;
        positive(
            "objective.temperature_rise_limit_k",
            spec.temperature_rise_limit_k,
        )?;
        if !(spec.required_drops.is_finite() && spec.required_drops >= 1.0) {
            return Err(doc.invalid("objective.required_drops", "must be a finite number >= 1"));
        }
        if spec.drops_survived != Mode::Off
            && doc
                .table()
                .get("catcher_bearing")
                .and_then(|cb| cb.get("dynamic_load_rating_n"))
                .is_none()
        {
            return Err(doc.invalid(
                "objective.drops_survived",
                "needs catcher_bearing.dynamic_load_rating_n (N), the bearing's basic dynamic \
                 load rating, to estimate the drops the bearing survives",
            ));
        }
        let to_rest = doc
            .table()
            .get("simulation")
            .and_then(|sim| sim.get("until"))
            .and_then(|until| until.as_str())
            == Some("rest");
        for (name, mode, _) in spec.constraint_modes() {
            if SPIN_DOWN_CONSTRAINTS.contains(&name) && mode != Mode::Off && !to_rest {
                return Err(doc.invalid(
                    &format!("objective.{name}"),
                    "is judged over the spin-down: set simulation.until = \"rest\" so that \
                     every evaluation runs to rest (docs/model.md, \"Spin-down criteria in the \
                     design loop\"), or set it \"off\"",
                ));
            }
        }
        spec.check_disc_clearance(doc)?;
        if !(0.0..1.0).contains(&spec.required_margin) {
            return Err(doc.invalid("objective.required_margin", "must be in [0, 1)"));
        }
        Ok(spec)
    }

    /// Refuses a disc clearance that is not a length, one on a rigid rotor, and the
    /// constraint on without a clearance or without a disc.
    fn check_disc_clearance(&self, doc: &ProblemDoc) -> Result<()> {
        let given = self.disc_clearance_m.is_some();
        if self.disc_clearance == Mode::Off && !given {
            return Ok(());
        }
        let table = doc.table();
        let flexible = table
            .get("model")
            .and_then(|m| m.get("rotor"))
            .and_then(|r| r.as_str())
            == Some("flexible");
        let key = if given {
            "objective.disc_clearance_m"
        } else {
            "objective.disc_clearance"
        };
        if !flexible {
            return Err(doc.invalid(
                key,
                "applies to a flexible rotor only ([model] rotor = \"flexible\"): a rigid \
                 rotor does not bend, so its discs have no deflection of their own",
            ));
        }
        match self.disc_clearance_m {
            None => Err(doc.invalid(
                "objective.disc_clearance",
                "needs objective.disc_clearance_m (m), the radial clearance of the discs to \
                 their seals or stators",
            )),
            Some(c) if !(c.is_finite() && c > 0.0) => Err(doc.invalid(
                "objective.disc_clearance_m",
                "must be a finite number > 0 (m)",
            )),
            Some(_) => Ok(()),
        }
    }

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

    /// The figures past which a drop of `problem` has an objective above `bound`, one per
    /// bearing plane (as [`ObjectiveSpec::margins`] judges them): its force term above
    /// `bound` (the peak force; not the first-impact peak, which a later peak does not
    /// raise), and, when a violated hard constraint's penalty alone exceeds `bound`, a
    /// collision, orbit, penetration or overload short of the required margin. Each of these
    /// figures only worsens as the drop goes on, so a drop past one can end there: the branch
    /// and bound of a design study whose best design so far has objective `bound`.
    pub fn loss_bounds(&self, problem: &Problem, bound: f64) -> Vec<LossBounds> {
        let planes: Vec<Problem> = match problem.plane_problems() {
            Some(planes) => planes.into(),
            None => vec![problem.clone()],
        };
        let hard = |mode: Mode| mode == Mode::Hard && bound < self.infeasible_penalty;
        let keep = 1.0 - self.required_margin;
        planes
            .iter()
            .map(|plane| {
                let cb = &plane.catcher_bearing;
                let bearings = f64::from(cb.count);
                let reference = self.reference_force_n.unwrap_or(cb.static_load_rating_n);
                let mut race_force_n = match self.force_metric {
                    ForceMetric::Peak if self.force_weight > 0.0 => {
                        bound / self.force_weight * bearings * reference
                    }
                    _ => f64::INFINITY,
                };
                if hard(self.cb_overload) {
                    race_force_n = race_force_n.min(keep * cb.static_load_rating_n * bearings);
                }
                let limit =
                    |mode: Mode, value: f64, none: f64| if hard(mode) { value } else { none };
                LossBounds {
                    race_force_n,
                    rotor_sleeve_gap_m: limit(
                        self.collision,
                        self.required_margin * plane.buffer.rotor_clearance_m,
                        f64::NEG_INFINITY,
                    ),
                    rotor_radius_m: limit(
                        self.orbit,
                        keep * self.orbit_limit_m.unwrap_or(plane.amb.air_gap_m),
                        f64::INFINITY,
                    ),
                    penetration_m: limit(
                        self.contact_out_of_range,
                        keep * plane.contact.penetration_limit_m,
                        f64::INFINITY,
                    ),
                }
            })
            .collect()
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
