//! Metrics of one drop (docs/model.md "Metrics and whirl classes"), accumulated from every accepted step so that no
//! peak falls between output samples: the figures and their warnings here, the
//! [`Accumulator`] that gathers them in `accumulator.rs`, and the command line's summary of
//! them in `summary.rs`.

mod accumulator;
mod summary;

pub use accumulator::Accumulator;
pub use summary::summary_table;

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use crate::model::energy::Energy;
use crate::model::flexible::ShaftFigures;
use crate::model::thermal::Heating;
use crate::problem::Problem;

/// How the sleeve moves in the race over the classification window (docs/model.md "Metrics and whirl classes").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WhirlClass {
    /// Repeated flights and impacts.
    Bouncing,
    /// Settled at the bottom, rocking back and forth.
    Rocking,
    /// Whirling around the race in the spin sense.
    ForwardWhirl,
    /// Whirling against the spin sense: the destructive case.
    BackwardWhirl,
}

impl WhirlClass {
    /// The class's name as written in JSON and CSV.
    pub fn as_str(self) -> &'static str {
        match self {
            WhirlClass::Bouncing => "bouncing",
            WhirlClass::Rocking => "rocking",
            WhirlClass::ForwardWhirl => "forward_whirl",
            WhirlClass::BackwardWhirl => "backward_whirl",
        }
    }

    /// The class in words, for plain text.
    pub fn words(self) -> &'static str {
        match self {
            WhirlClass::Bouncing => "bouncing",
            WhirlClass::Rocking => "rocking",
            WhirlClass::ForwardWhirl => "forward whirl",
            WhirlClass::BackwardWhirl => "backward whirl",
        }
    }
}

/// Which limit of the model a drop went beyond.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WarningKind {
    /// The rotor's orbit reached the AMB air gap: it would touch the stator, which the model
    /// does not contain.
    OrbitBeyondAirGap,
    /// A penetration beyond `contact.penetration_limit_m`, where the contact law is not valid.
    ContactOutOfRange,
    /// A load per bearing above its static rating `C_0`: the races dent permanently, which
    /// the elastic ball law leaves out.
    CbOverloaded,
    /// The levitated orbit already reached a contact: the drop does not start free.
    PreDropContact,
    /// The drop ended before the sleeve first touched the race: there is no impact to judge.
    NoImpact,
    /// The drop ended inside the first-impact window: the first-impact peak may be cut short.
    FirstImpactWindowCut,
    /// Runs 10x and 100x tighter disagree on the peak force or the whirl class: the result is
    /// inside its numerical noise (docs/accuracy.md).
    NumericallyUncertain,
}

impl WarningKind {
    /// Every kind, in the order the checks run.
    pub const ALL: [WarningKind; 7] = [
        WarningKind::OrbitBeyondAirGap,
        WarningKind::ContactOutOfRange,
        WarningKind::CbOverloaded,
        WarningKind::PreDropContact,
        WarningKind::NoImpact,
        WarningKind::FirstImpactWindowCut,
        WarningKind::NumericallyUncertain,
    ];

    /// The kind's name as written in JSON, and for a CSV cell of kinds joined by `;`.
    pub fn as_str(self) -> &'static str {
        match self {
            WarningKind::OrbitBeyondAirGap => "orbit_beyond_air_gap",
            WarningKind::ContactOutOfRange => "contact_out_of_range",
            WarningKind::CbOverloaded => "cb_overloaded",
            WarningKind::PreDropContact => "pre_drop_contact",
            WarningKind::NoImpact => "no_impact",
            WarningKind::FirstImpactWindowCut => "first_impact_window_cut",
            WarningKind::NumericallyUncertain => "numerically_uncertain",
        }
    }
}

/// A result outside the model's validity: what went beyond which limit, in words with numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ValidityWarning {
    /// Which limit.
    pub kind: WarningKind,
    /// The limit and the value that passed it, for people.
    pub message: String,
}

/// The figures of one drop, SI units throughout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    /// Peak sleeve - inner race normal force `F_n` (N), all bearings together.
    pub peak_contact_force_n: f64,
    /// Time of that peak after the drop (s).
    pub peak_contact_force_time_s: f64,
    /// Largest `F_n` within the first-impact window after `F_n` first reaches the weight (N).
    pub first_impact_peak_n: f64,
    /// Peak rotor - sleeve contact force (N); 0 when they never touch.
    pub peak_rotor_sleeve_force_n: f64,
    /// Rotor - sleeve contact episodes (merged like impacts).
    pub rotor_sleeve_collisions: u32,
    /// Largest distance of the rotor centre from the bearing centre (m).
    pub max_rotor_radius_m: f64,
    /// Largest distance of the sleeve centre from the bearing centre (m).
    pub max_sleeve_radius_m: f64,
    /// `max_rotor_radius_m` over the AMB air gap (1 = the rotor reaches the stator).
    pub rotor_radius_over_air_gap: f64,
    /// Fraction of the drop with the sleeve in contact with the race.
    pub contact_fraction: f64,
    /// Sleeve - race impacts (contact episodes closer than the merge window count once).
    pub impacts: u32,
    /// Deepest sleeve - race penetration (m).
    pub max_penetration_m: f64,
    /// Deepest rotor - sleeve penetration (m).
    pub max_rotor_sleeve_penetration_m: f64,
    /// Smallest rotor - sleeve gap left over the drop (m; negative in contact); `None` without
    /// a buffer. A continuous margin for the no-collision constraint.
    pub min_rotor_sleeve_gap_m: Option<f64>,
    /// A penetration exceeded `contact.penetration_limit_m`: the contact law is out of range.
    pub contact_out_of_range: bool,
    /// Whirl class over the trailing window.
    pub whirl_class: WhirlClass,
    /// Whirl rate over mean spin rate in the window (negative: backward).
    pub whirl_ratio: f64,
    /// Net whirl revolutions in the window, in the spin sense.
    pub whirl_revolutions: f64,
    /// Contact fraction within the whirl window.
    pub whirl_window_contact_fraction: f64,
    /// Largest load per bearing (N): peak `F_n / n_cb`.
    pub peak_load_per_bearing_n: f64,
    /// The load per bearing exceeded the static load rating `C_0`.
    pub cb_overloaded: bool,
    /// Largest load on one ball of one bearing (N), from the ball-load distribution.
    pub max_ball_load_n: f64,
    /// Largest Hertz peak pressure of the most loaded ball on either race (Pa).
    pub max_contact_stress_pa: f64,
    /// Largest Hertz peak pressure of the most loaded ball on the inner race (Pa).
    pub max_inner_race_stress_pa: f64,
    /// Largest Hertz peak pressure of the most loaded ball on the outer race (Pa).
    pub max_outer_race_stress_pa: f64,
    /// Revolutions of the catcher bearings' inner races over the drop.
    #[serde(default)]
    pub race_revolutions: f64,
    /// Fraction of the catcher bearing's L10 fatigue life the drop uses: the Palmgren-Miner
    /// sum of the most loaded ball's Lundberg-Palmgren damage (docs/model.md, "Drops
    /// survived"); `None` without `catcher_bearing.dynamic_load_rating_n`.
    #[serde(default)]
    pub fatigue_damage: Option<f64>,
    /// Drops like this one the bearing survives at 90 % reliability by fatigue alone:
    /// `1 / fatigue_damage`; `None` when not estimated or when the race never turns.
    #[serde(default)]
    pub drops_to_failure: Option<f64>,
    /// The levitated orbit already reached a contact (docs/model.md "Levitated phase").
    pub pre_drop_contact: bool,
    /// Smallest fraction of a clearance (`c`, or `s` with a buffer) the levitated orbit
    /// leaves free; negative when it reaches a contact.
    pub pre_drop_clearance_margin: f64,
    /// Where the energy went: at the drop, at the end and per mechanism (J).
    #[serde(default)]
    pub energy: Energy,
    /// Largest temperature rise of the catcher bearings' inner races (K).
    #[serde(default)]
    pub max_race_temperature_rise_k: f64,
    /// Largest temperature rise of the sleeve (K).
    #[serde(default)]
    pub max_sleeve_temperature_rise_k: f64,
    /// Smallest sleeve - race clearance `c` left after thermal growth (m).
    #[serde(default)]
    pub min_race_clearance_m: f64,
    /// Smallest radial internal clearance of the bearing left after the inner race's thermal
    /// growth (m; negative: the balls would be pinched).
    #[serde(default)]
    pub min_internal_clearance_m: f64,
    /// Time from the drop until the rotor fell to `simulation.rest_speed_rpm` (s); only with
    /// `simulation.until = "rest"`.
    #[serde(default)]
    pub spin_down_time_s: Option<f64>,
    /// When forward or backward whirl first set in (s): the start of the first window that
    /// classified it; `None` when it never did.
    #[serde(default)]
    pub whirl_onset_s: Option<f64>,
    /// Rotor spin speed at the end (rad/s).
    pub final_rotor_speed_rad_per_s: f64,
    /// Inner-race spin speed at the end (rad/s).
    pub final_race_speed_rad_per_s: f64,
    /// Simulated duration (s).
    pub duration_s: f64,
    /// Accepted integration steps.
    pub steps_accepted: u64,
    /// Rejected integration steps.
    pub steps_rejected: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Wall-clock time of the integration (s); the only figure that varies between runs.
    pub wall_time_s: f64,
    /// The accuracy guard's tighter runs could not settle the peak force or the whirl class
    /// (docs/accuracy.md): the figures are inside their numerical noise.
    #[serde(default)]
    pub numerically_uncertain: bool,
    /// Every way this result lies outside the model's validity; empty for a trustworthy drop.
    #[serde(default)]
    pub warnings: Vec<ValidityWarning>,
    /// The drop was ended before `simulation.duration_s` because it had already lost
    /// ([`LossBounds`]): its figures are those of the drop so far, bounds that the rest could
    /// only make worse. Absent for a drop run to its end.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub early_stop: Option<EarlyStop>,
    /// A flexible rotor's discs' deflections and shaft bending stress over the drop phase and,
    /// in a spin-down to rest, every full-dynamics window after it (docs/model.md, "Disc
    /// deflection and bending stress"); absent for a rigid rotor and inside an entry of
    /// `bearings`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shaft: Option<ShaftFigures>,
    /// Each bearing plane's figures (one entry for the planar model); the figures above are
    /// the worst over them. Empty inside an entry.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bearings: Vec<BearingMetrics>,
}

/// One bearing plane's figures of a drop: its contact, orbit, whirl, load, heat and fatigue
/// as the planar metrics define them, with the whole drop's energy and cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingMetrics {
    /// The plane: `a` or `b`, or `planar` for the paper's one lumped plane.
    pub plane: String,
    /// Its figures.
    #[serde(flatten)]
    pub metrics: Metrics,
}

/// The figures of one bearing plane past which its drop has already lost, whatever the rest
/// of it would show: the caller (a design study bounding a candidate by the best design
/// found so far) needs no more of it. Each figure only grows, or only shrinks, as the drop
/// goes on, so once past its limit it stays past. `LossBounds::NONE` never stops a drop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LossBounds {
    /// Peak sleeve - race force `F_n` (N) above which the drop has lost.
    pub race_force_n: f64,
    /// Smallest rotor - sleeve gap (m) below which it has lost (`-inf`: none).
    pub rotor_sleeve_gap_m: f64,
    /// Largest rotor orbit radius (m) above which it has lost.
    pub rotor_radius_m: f64,
    /// Deepest penetration of either contact (m) beyond which it has lost.
    pub penetration_m: f64,
}

impl LossBounds {
    /// No bound: the drop runs to its end.
    pub const NONE: LossBounds = LossBounds {
        race_force_n: f64::INFINITY,
        rotor_sleeve_gap_m: f64::NEG_INFINITY,
        rotor_radius_m: f64::INFINITY,
        penetration_m: f64::INFINITY,
    };
}

/// Which figure passed its [`LossBounds`] limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LossFigure {
    /// The peak sleeve - race force.
    RaceForce,
    /// The rotor - sleeve gap.
    RotorSleeveGap,
    /// The rotor orbit radius.
    RotorRadius,
    /// A contact penetration.
    Penetration,
}

/// Why and when a drop was ended before its duration: the figure that passed its limit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EarlyStop {
    /// Time after the drop at which it was ended (s).
    pub t_s: f64,
    /// The figure that passed its limit.
    pub figure: LossFigure,
    /// Its value then, in SI units (N or m).
    pub value: f64,
    /// The limit it passed.
    pub limit: f64,
}

/// A bearing plane a drop's figures are judged on: its name (`None` for the planar rotor's
/// one plane), the planar machine it stands for and its figures.
#[derive(Debug)]
pub struct JudgedPlane<'p, 'm> {
    /// `a` or `b` of a two-plane rotor.
    pub name: Option<&'m str>,
    /// The machine whose limits the plane's figures are held to.
    pub machine: Cow<'p, Problem>,
    /// The plane's figures.
    pub metrics: &'m Metrics,
}

/// The bearing planes of a drop of `problem` with figures `m`: the problem and its figures
/// themselves, or each plane of a two-plane rotor with its own machine
/// (`TwoPlane::plane_problem`) and figures.
pub fn bearing_planes<'p, 'm>(problem: &'p Problem, m: &'m Metrics) -> Vec<JudgedPlane<'p, 'm>> {
    match problem.plane_problems() {
        Some(planes) if m.bearings.len() == 2 => m
            .bearings
            .iter()
            .zip(planes)
            .map(|(b, plane)| JudgedPlane {
                name: Some(b.plane.as_str()),
                machine: Cow::Owned(plane),
                metrics: &b.metrics,
            })
            .collect(),
        _ => vec![JudgedPlane {
            name: None,
            machine: Cow::Borrowed(problem),
            metrics: m,
        }],
    }
}

impl WhirlClass {
    /// How much worse than the others the class is for the machine: backward whirl most,
    /// then forward whirl, repeated impacts and rocking.
    pub fn severity(self) -> u8 {
        match self {
            WhirlClass::Rocking => 0,
            WhirlClass::Bouncing => 1,
            WhirlClass::ForwardWhirl => 2,
            WhirlClass::BackwardWhirl => 3,
        }
    }
}

impl Metrics {
    /// The drop's figures from its bearing planes' (at least one): each figure the worst
    /// over them (largest force, orbit, penetration, heat, damage; smallest margin, gap and
    /// clearance; the most severe whirl with its window), the warnings of every plane named
    /// by it, and the planes kept in `bearings`. The energy and the cost are the whole drop's,
    /// which every plane holds.
    pub fn worst_of(bearings: Vec<BearingMetrics>) -> Metrics {
        let planes: Vec<&Metrics> = bearings.iter().map(|b| &b.metrics).collect();
        let max = |f: fn(&Metrics) -> f64| planes.iter().map(|m| f(m)).fold(f64::MIN, f64::max);
        let min = |f: fn(&Metrics) -> f64| planes.iter().map(|m| f(m)).fold(f64::MAX, f64::min);
        let any = |f: fn(&Metrics) -> bool| planes.iter().any(|m| f(m));
        let most = |f: fn(&Metrics) -> u32| planes.iter().map(|m| f(m)).max().unwrap_or(0);
        let least_of =
            |f: fn(&Metrics) -> Option<f64>| planes.iter().filter_map(|m| f(m)).reduce(f64::min);
        let peak = planes
            .iter()
            .max_by(|a, b| a.peak_contact_force_n.total_cmp(&b.peak_contact_force_n))
            .expect("a drop has a bearing plane");
        // The plane whose whirl is worst, the one turning most on a tie, gives the window.
        let whirl = planes
            .iter()
            .max_by(|a, b| {
                (a.whirl_class.severity(), a.whirl_revolutions.abs())
                    .partial_cmp(&(b.whirl_class.severity(), b.whirl_revolutions.abs()))
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
            .expect("a drop has a bearing plane");
        let named = bearings.len() > 1;
        let warnings = bearings
            .iter()
            .flat_map(|b| {
                b.metrics.warnings.iter().map(|w| ValidityWarning {
                    kind: w.kind,
                    message: if named {
                        format!("bearing {}: {}", b.plane.to_uppercase(), w.message)
                    } else {
                        w.message.clone()
                    },
                })
            })
            .collect();
        Metrics {
            peak_contact_force_n: peak.peak_contact_force_n,
            peak_contact_force_time_s: peak.peak_contact_force_time_s,
            first_impact_peak_n: max(|m| m.first_impact_peak_n),
            peak_rotor_sleeve_force_n: max(|m| m.peak_rotor_sleeve_force_n),
            rotor_sleeve_collisions: most(|m| m.rotor_sleeve_collisions),
            max_rotor_radius_m: max(|m| m.max_rotor_radius_m),
            max_sleeve_radius_m: max(|m| m.max_sleeve_radius_m),
            rotor_radius_over_air_gap: max(|m| m.rotor_radius_over_air_gap),
            contact_fraction: max(|m| m.contact_fraction),
            impacts: most(|m| m.impacts),
            max_penetration_m: max(|m| m.max_penetration_m),
            max_rotor_sleeve_penetration_m: max(|m| m.max_rotor_sleeve_penetration_m),
            min_rotor_sleeve_gap_m: least_of(|m| m.min_rotor_sleeve_gap_m),
            contact_out_of_range: any(|m| m.contact_out_of_range),
            whirl_class: whirl.whirl_class,
            whirl_ratio: whirl.whirl_ratio,
            whirl_revolutions: whirl.whirl_revolutions,
            whirl_window_contact_fraction: whirl.whirl_window_contact_fraction,
            peak_load_per_bearing_n: max(|m| m.peak_load_per_bearing_n),
            cb_overloaded: any(|m| m.cb_overloaded),
            max_ball_load_n: max(|m| m.max_ball_load_n),
            max_contact_stress_pa: max(|m| m.max_contact_stress_pa),
            max_inner_race_stress_pa: max(|m| m.max_inner_race_stress_pa),
            max_outer_race_stress_pa: max(|m| m.max_outer_race_stress_pa),
            race_revolutions: max(|m| m.race_revolutions),
            fatigue_damage: planes
                .iter()
                .filter_map(|m| m.fatigue_damage)
                .reduce(f64::max),
            drops_to_failure: least_of(|m| m.drops_to_failure),
            pre_drop_contact: any(|m| m.pre_drop_contact),
            pre_drop_clearance_margin: min(|m| m.pre_drop_clearance_margin),
            energy: peak.energy,
            max_race_temperature_rise_k: max(|m| m.max_race_temperature_rise_k),
            max_sleeve_temperature_rise_k: max(|m| m.max_sleeve_temperature_rise_k),
            min_race_clearance_m: min(|m| m.min_race_clearance_m),
            min_internal_clearance_m: min(|m| m.min_internal_clearance_m),
            spin_down_time_s: peak.spin_down_time_s,
            whirl_onset_s: least_of(|m| m.whirl_onset_s),
            final_rotor_speed_rad_per_s: peak.final_rotor_speed_rad_per_s,
            final_race_speed_rad_per_s: whirl.final_race_speed_rad_per_s,
            duration_s: peak.duration_s,
            steps_accepted: peak.steps_accepted,
            steps_rejected: peak.steps_rejected,
            rhs_evaluations: peak.rhs_evaluations,
            wall_time_s: peak.wall_time_s,
            numerically_uncertain: any(|m| m.numerically_uncertain),
            warnings,
            early_stop: planes.iter().find_map(|m| m.early_stop),
            shaft: None,
            bearings,
        }
    }

    /// Takes in the fatigue damage of the whole run, and the drops to failure it implies.
    pub fn set_fatigue_damage(&mut self, damage: Option<f64>) {
        self.fatigue_damage = damage;
        self.drops_to_failure = damage.filter(|d| *d > 0.0).map(|d| 1.0 / d);
    }

    /// Takes in the temperature figures of the drop of `problem`.
    pub fn set_heating(&mut self, problem: &Problem, heating: &Heating) {
        self.max_race_temperature_rise_k = heating.max_race_rise_k;
        self.max_sleeve_temperature_rise_k = heating.max_sleeve_rise_k;
        self.min_race_clearance_m =
            problem.sleeve.race_clearance_m + heating.min_race_clearance_change_m;
        self.min_internal_clearance_m =
            problem.catcher_bearing.radial_clearance_m - heating.max_internal_clearance_loss_m;
    }
}

/// Drops to failure by fatigue above which fatigue is not what limits a catcher bearing:
/// touch-down bearings are designed for a handful to a few hundred drops, ended by wear, heat
/// and whirl long before rolling-contact fatigue (docs/model.md, "Drops survived").
pub const FATIGUE_NOT_LIMITING_DROPS: f64 = 1.0e4;

/// Drops to failure by fatigue `drops` as a reader should take them: the count up to
/// [`FATIGUE_NOT_LIMITING_DROPS`], "fatigue not limiting" above it (the exact value stays in
/// the JSON `drops_to_failure`).
pub fn fatigue_drops_text(drops: f64) -> String {
    if drops > FATIGUE_NOT_LIMITING_DROPS {
        format!("fatigue not limiting (> {FATIGUE_NOT_LIMITING_DROPS:.0} drops)")
    } else {
        format!("{drops:.0} drops to failure")
    }
}

/// The turn from angle `from` to angle `to` (rad), taken the short way round: unwraps a
/// sampled angle, provided it turns by less than half a revolution between samples.
pub fn angle_change(from: f64, to: f64) -> f64 {
    let change = to - from;
    change - std::f64::consts::TAU * (change / std::f64::consts::TAU).round()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_as_text_are_the_json_names() {
        use WhirlClass::*;
        for class in [Bouncing, Rocking, ForwardWhirl, BackwardWhirl] {
            assert_eq!(serde_json::to_value(class).unwrap(), class.as_str());
        }
        for kind in WarningKind::ALL {
            assert_eq!(serde_json::to_value(kind).unwrap(), kind.as_str());
        }
    }
}
