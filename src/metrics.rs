//! Metrics of one drop (docs/model.md "Metrics and whirl classes"), accumulated from every accepted step so that no
//! peak falls between output samples.

use std::borrow::Cow;

use serde::{Deserialize, Serialize};

use nalgebra::Vector2;

use crate::model::bearing::BallSet;
use crate::model::energy::Energy;
use crate::model::fatigue::FatigueLife;
use crate::model::flexible::ShaftFigures;
use crate::model::hertz_stress::RaceContact;
use crate::model::levitated::PreDrop;
use crate::model::thermal::Heating;
use crate::model::{idx, Observables, State};
use crate::problem::keys::{BUFFER_DAMPING, BUFFER_STIFFNESS};
use crate::problem::{label, Problem};
use crate::simulation::StepObserver;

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
    /// A flexible rotor's discs' deflections and shaft bending stress over the drop phase
    /// (docs/model.md, "Disc deflection and bending stress"); absent for a rigid rotor and
    /// inside an entry of `bearings`.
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

/// Running totals over the accepted steps of one drop.
#[derive(Debug, Clone)]
pub struct Accumulator {
    weight: f64,
    bearings: f64,
    load_rating: f64,
    air_gap: f64,
    penetration_limit: f64,
    first_impact_window: f64,
    merge_window: f64,
    free_fall: f64,
    window_start: f64,
    rocking_gap: f64,
    spin_sign: f64,
    balls: BallSet,
    race_clearance: f64,
    internal_clearance: f64,
    inner_race: RaceContact,
    outer_race: RaceContact,
    fatigue: Option<FatigueLife>,

    max_ball_load: f64,
    race_revolutions: f64,
    fatigue_damage: f64,
    peak: f64,
    peak_time: f64,
    first_full_load: Option<f64>,
    first_impact_peak: f64,
    peak_buffer: f64,
    max_rotor_radius: f64,
    max_sleeve_radius: f64,
    max_penetration: f64,
    max_buffer_penetration: f64,
    contact_time: f64,
    race: Episodes,
    buffer: Episodes,

    window_time: f64,
    window_contact_time: f64,
    window_max_flight: f64,
    window_angle: Option<f64>,
    window_whirl: f64,
    window_spin_start: Option<f64>,
    last_spin_angle: f64,
    elapsed: f64,

    loss: LossBounds,
    stopped: Option<EarlyStop>,
}

/// Counts contact episodes, merging those separated by less than the merge window.
#[derive(Debug, Clone, Default)]
struct Episodes {
    count: u32,
    in_contact: bool,
    last_end: f64,
}

impl Episodes {
    fn update(&mut self, t0: f64, t1: f64, touching: bool, merge_window: f64) {
        if touching && !self.in_contact && (self.count == 0 || t0 - self.last_end >= merge_window) {
            self.count += 1;
        }
        if touching {
            self.last_end = t1;
        }
        self.in_contact = touching;
    }
}

impl Accumulator {
    /// An empty accumulator for a drop of `problem`.
    pub fn new(problem: &Problem) -> Self {
        let duration = problem.simulation.duration_s;
        Accumulator {
            weight: (problem.rotor.mass_kg + problem.sleeve.mass_kg)
                * problem.model.gravity_m_per_s2,
            bearings: f64::from(problem.catcher_bearing.count),
            load_rating: problem.catcher_bearing.static_load_rating_n,
            air_gap: problem.amb.air_gap_m,
            penetration_limit: problem.contact.penetration_limit_m,
            first_impact_window: problem.metrics.first_impact_window_s,
            merge_window: problem.metrics.impact_merge_window_s,
            free_fall: (2.0 * problem.sleeve.race_clearance_m / problem.model.gravity_m_per_s2)
                .sqrt(),
            window_start: duration * (1.0 - problem.metrics.whirl_window_fraction),
            rocking_gap: 0.05 * problem.sleeve.race_clearance_m,
            spin_sign: if problem.rotor.speed_rpm < 0.0 {
                -1.0
            } else {
                1.0
            },
            balls: BallSet::new(&problem.catcher_bearing, problem.model.catcher_bearing),
            race_clearance: problem.sleeve.race_clearance_m,
            internal_clearance: problem.catcher_bearing.radial_clearance_m,
            inner_race: RaceContact::of(&problem.catcher_bearing, true),
            outer_race: RaceContact::of(&problem.catcher_bearing, false),
            fatigue: FatigueLife::of(&problem.catcher_bearing),
            max_ball_load: 0.0,
            race_revolutions: 0.0,
            fatigue_damage: 0.0,
            peak: 0.0,
            peak_time: 0.0,
            first_full_load: None,
            first_impact_peak: 0.0,
            peak_buffer: 0.0,
            max_rotor_radius: 0.0,
            max_sleeve_radius: 0.0,
            max_penetration: 0.0,
            max_buffer_penetration: f64::NEG_INFINITY,
            contact_time: 0.0,
            race: Episodes::default(),
            buffer: Episodes::default(),
            window_time: 0.0,
            window_contact_time: 0.0,
            window_max_flight: f64::NEG_INFINITY,
            window_angle: None,
            window_whirl: 0.0,
            window_spin_start: None,
            last_spin_angle: 0.0,
            elapsed: 0.0,
            loss: LossBounds::NONE,
            stopped: None,
        }
    }

    /// The same accumulator, asking for its drop to end once it has lost by `loss`.
    pub fn with_loss(self, loss: LossBounds) -> Self {
        Accumulator { loss, ..self }
    }

    /// The first figure past its loss limit at time `t`, if any.
    fn loss_at(&self, t: f64) -> Option<EarlyStop> {
        let gap = -self.max_buffer_penetration;
        let penetration = self.max_penetration.max(self.max_buffer_penetration);
        let l = &self.loss;
        [
            (
                LossFigure::RaceForce,
                self.peak,
                l.race_force_n,
                self.peak > l.race_force_n,
            ),
            (
                LossFigure::RotorSleeveGap,
                gap,
                l.rotor_sleeve_gap_m,
                gap < l.rotor_sleeve_gap_m,
            ),
            (
                LossFigure::RotorRadius,
                self.max_rotor_radius,
                l.rotor_radius_m,
                self.max_rotor_radius > l.rotor_radius_m,
            ),
            (
                LossFigure::Penetration,
                penetration,
                l.penetration_m,
                penetration > l.penetration_m,
            ),
        ]
        .into_iter()
        .find(|(_, _, _, lost)| *lost)
        .map(|(figure, value, limit, _)| EarlyStop {
            t_s: t,
            figure,
            value,
            limit,
        })
    }

    /// Takes in the force `F_n` at time `t`, at a step end or between step ends (where the
    /// caller has located a peak on the continuous extension), for the peaks.
    fn force_at(&mut self, t: f64, f_n: f64) {
        if f_n > self.peak {
            self.peak = f_n;
            self.peak_time = t;
        }
        if let Some(start) = self.first_full_load {
            if t <= start + self.first_impact_window {
                self.first_impact_peak = self.first_impact_peak.max(f_n);
            }
        }
    }

    /// Takes in the ball loads in state `y` with forces `obs`, at a step end or at a peak the
    /// caller has located between step ends; returns the most loaded ball's load (N).
    fn ball_load_at(&mut self, y: &State, obs: &Observables) -> f64 {
        let p_b = Vector2::new(y[idx::RACE], y[idx::RACE + 1]);
        let load =
            self.balls
                .max_ball_load(p_b, obs.race_gap.normal, y[idx::RACE_ANGLE], obs.ball_force);
        self.max_ball_load = self.max_ball_load.max(load);
        load
    }

    /// The metrics once the drop has ended in state `y`.
    pub fn finish(&self, y: &State, steady: &PreDrop, duration: f64) -> Metrics {
        let window = self.window_time.max(f64::MIN_POSITIVE);
        let window_contact = self.window_contact_time / window;
        let revolutions = self.window_whirl / std::f64::consts::TAU;
        let mean_spin = self.spin_sign
            * (self.last_spin_angle - self.window_spin_start.unwrap_or(self.last_spin_angle))
            / window;
        let whirl_rate = self.window_whirl / window;
        let whirl_ratio = if mean_spin.abs() > 1e-9 {
            whirl_rate / mean_spin
        } else {
            0.0
        };
        let whirl_class = if window_contact >= 0.5 && revolutions.abs() >= 1.0 {
            if revolutions > 0.0 {
                WhirlClass::ForwardWhirl
            } else {
                WhirlClass::BackwardWhirl
            }
        } else if window_contact >= 0.9 || self.window_max_flight <= self.rocking_gap {
            WhirlClass::Rocking
        } else {
            WhirlClass::Bouncing
        };
        let peak_load = self.peak / self.bearings;
        // The peak pressure grows with the ball load (as Q^(1/3)): the largest load gives it.
        let inner_stress = self.inner_race.ellipse(self.max_ball_load).max_pressure_pa;
        let outer_stress = self.outer_race.ellipse(self.max_ball_load).max_pressure_pa;
        let mut metrics = Metrics {
            peak_contact_force_n: self.peak,
            peak_contact_force_time_s: self.peak_time,
            first_impact_peak_n: if self.first_full_load.is_some() {
                self.first_impact_peak
            } else {
                self.peak
            },
            peak_rotor_sleeve_force_n: self.peak_buffer,
            rotor_sleeve_collisions: self.buffer.count,
            max_rotor_radius_m: self.max_rotor_radius,
            max_sleeve_radius_m: self.max_sleeve_radius,
            rotor_radius_over_air_gap: self.max_rotor_radius / self.air_gap,
            contact_fraction: self.contact_time / self.elapsed.max(f64::MIN_POSITIVE),
            impacts: self.race.count,
            max_penetration_m: self.max_penetration.max(0.0),
            max_rotor_sleeve_penetration_m: self.max_buffer_penetration.max(0.0),
            min_rotor_sleeve_gap_m: self
                .max_buffer_penetration
                .is_finite()
                .then(|| -self.max_buffer_penetration),
            contact_out_of_range: self.max_penetration.max(self.max_buffer_penetration)
                > self.penetration_limit,
            whirl_class,
            whirl_ratio,
            whirl_revolutions: revolutions,
            whirl_window_contact_fraction: window_contact,
            peak_load_per_bearing_n: peak_load,
            cb_overloaded: peak_load > self.load_rating,
            max_ball_load_n: self.max_ball_load,
            max_contact_stress_pa: inner_stress.max(outer_stress),
            max_inner_race_stress_pa: inner_stress,
            max_outer_race_stress_pa: outer_stress,
            race_revolutions: self.race_revolutions,
            fatigue_damage: self.fatigue.map(|_| self.fatigue_damage),
            drops_to_failure: None,
            pre_drop_contact: steady.contact,
            pre_drop_clearance_margin: steady.margin,
            energy: Energy::default(),
            max_race_temperature_rise_k: 0.0,
            max_sleeve_temperature_rise_k: 0.0,
            min_race_clearance_m: self.race_clearance,
            min_internal_clearance_m: self.internal_clearance,
            spin_down_time_s: None,
            whirl_onset_s: matches!(
                whirl_class,
                WhirlClass::ForwardWhirl | WhirlClass::BackwardWhirl
            )
            .then_some(self.window_start),
            final_rotor_speed_rad_per_s: y[idx::ROTOR_SPIN],
            final_race_speed_rad_per_s: y[idx::RACE_SPIN],
            duration_s: duration,
            steps_accepted: 0,
            steps_rejected: 0,
            rhs_evaluations: 0,
            wall_time_s: 0.0,
            numerically_uncertain: false,
            warnings: Vec::new(),
            early_stop: self.stopped,
            shaft: None,
            bearings: Vec::new(),
        };
        metrics.set_fatigue_damage(metrics.fatigue_damage);
        metrics.warnings = self.warnings(&metrics, duration);
        metrics
    }

    /// The validity warnings of finished metrics `m` of a drop of `duration` (s).
    fn warnings(&self, m: &Metrics, duration: f64) -> Vec<ValidityWarning> {
        let um = |v: f64| v * 1e6;
        let mut out = Vec::new();
        let mut warn = |kind, message: String| out.push(ValidityWarning { kind, message });
        if m.rotor_radius_over_air_gap >= 1.0 {
            warn(
                WarningKind::OrbitBeyondAirGap,
                format!(
                    "rotor orbit {:.1} um reaches {:.2} x the AMB air gap {:.1} um: the rotor \
                     would strike the AMB stator, which the model leaves out",
                    um(m.max_rotor_radius_m),
                    m.rotor_radius_over_air_gap,
                    um(self.air_gap)
                ),
            );
        }
        if m.contact_out_of_range {
            warn(
                WarningKind::ContactOutOfRange,
                format!(
                    "penetration {:.2} um (race) / {:.2} um (buffer) beyond the contact law's \
                     range {:.2} um (contact.penetration_limit_m): forces there are not Hertzian",
                    um(m.max_penetration_m),
                    um(m.max_rotor_sleeve_penetration_m),
                    um(self.penetration_limit)
                ),
            );
        }
        if m.cb_overloaded {
            warn(
                WarningKind::CbOverloaded,
                format!(
                    "load per bearing {:.0} N above the static rating C_0 = {:.0} N: the races \
                     would dent, which the elastic ball law leaves out",
                    m.peak_load_per_bearing_n, self.load_rating
                ),
            );
        }
        if m.pre_drop_contact {
            warn(
                WarningKind::PreDropContact,
                format!(
                    "the levitated orbit already touches (clearance margin {:.3}): the drop \
                     does not start from a free rotor",
                    m.pre_drop_clearance_margin
                ),
            );
        }
        if m.impacts == 0 {
            warn(
                WarningKind::NoImpact,
                format!(
                    "no sleeve - race contact in {:.2} ms: the drop is shorter than its first \
                     impact (a free fall through the clearance takes {:.2} ms); lengthen \
                     simulation.duration_s",
                    duration * 1e3,
                    self.free_fall * 1e3
                ),
            );
        } else if let Some(start) = self
            .first_full_load
            .filter(|start| duration < start + self.first_impact_window)
        {
            warn(
                WarningKind::FirstImpactWindowCut,
                format!(
                    "the drop ends {:.2} ms after the first full-weight contact, inside the \
                     {:.2} ms first-impact window: the first-impact peak may be cut short",
                    (duration - start) * 1e3,
                    self.first_impact_window * 1e3
                ),
            );
        }
        out
    }
}

/// The accumulator takes in every accepted step of a drop, and every peak located between
/// step ends, as the simulation hands them over.
impl StepObserver for Accumulator {
    fn step(&mut self, t0: f64, t1: f64, y: &State, obs: &Observables) {
        let dt = t1 - t0;
        let f_n = obs.race_force;
        let touching = f_n > 0.0;
        if self.first_full_load.is_none() && f_n >= self.weight {
            self.first_full_load = Some(t1);
        }
        self.force_at(t1, f_n);
        let ball_load = self.ball_load_at(y, obs);
        // Each step's revolutions at its end load: the steps resolve every contact pulse
        // (the accuracy guard sees to that), so the sum converges with the drop.
        let revolutions = dt * y[idx::RACE_SPIN].abs() / std::f64::consts::TAU;
        self.race_revolutions += revolutions;
        if let Some(life) = &self.fatigue {
            self.fatigue_damage += revolutions * life.damage_per_revolution(ball_load);
        }
        self.peak_buffer = self.peak_buffer.max(obs.buffer_contact_force);
        let radius = |i: usize| y[i].hypot(y[i + 1]);
        self.max_rotor_radius = self.max_rotor_radius.max(radius(idx::ROTOR));
        self.max_sleeve_radius = self.max_sleeve_radius.max(radius(idx::SLEEVE));
        self.max_penetration = self.max_penetration.max(obs.race_gap.penetration);
        if let Some(gap) = obs.buffer_gap {
            self.max_buffer_penetration = self.max_buffer_penetration.max(gap.penetration);
        }
        if touching {
            self.contact_time += dt;
        }
        self.race.update(t0, t1, touching, self.merge_window);
        self.buffer
            .update(t0, t1, obs.buffer_contact_force > 0.0, self.merge_window);

        if t0 >= self.window_start {
            self.window_time += dt;
            if touching {
                self.window_contact_time += dt;
            }
            self.window_max_flight = self.window_max_flight.max(-obs.race_gap.penetration);
            let angle = self.spin_sign * obs.race_gap.normal.y.atan2(obs.race_gap.normal.x);
            if let Some(last) = self.window_angle {
                self.window_whirl += angle_change(last, angle);
            }
            self.window_angle = Some(angle);
            if self.window_spin_start.is_none() {
                self.window_spin_start = Some(self.last_spin_angle);
            }
        }
        self.last_spin_angle = y[idx::ROTOR_ANGLE];
        self.elapsed = t1;
        if self.stopped.is_none() {
            self.stopped = self.loss_at(t1);
        }
    }

    fn lost(&self) -> bool {
        self.stopped.is_some()
    }

    fn holds_peak(&self, t: f64, f_n: f64) -> bool {
        let in_first_impact = self
            .first_full_load
            .is_some_and(|start| t <= start + self.first_impact_window);
        f_n >= self.peak || (in_first_impact && f_n >= self.first_impact_peak)
    }

    fn peak(&mut self, t: f64, f_n: f64, y: &State, obs: &Observables) {
        self.force_at(t, f_n);
        self.ball_load_at(y, obs);
    }
}

/// A short human-readable table of a drop's metrics, with units.
pub fn summary_table(problem: &Problem, m: &Metrics) -> String {
    let (Some(planes), Some(layout)) = (problem.plane_problems(), problem.plane_layout()) else {
        return table(problem, m, "drop");
    };
    if m.bearings.len() != 2 {
        return table(problem, m, "drop");
    }
    let mut out = table(problem, m, "worst over the bearings of the drop");
    for ((b, plane), (position, _)) in m.bearings.iter().zip(planes).zip(layout) {
        out.push_str(&table(
            &plane,
            &b.metrics,
            &format!(
                "bearing {} (catcher bearing at {} m), drop",
                b.plane.to_uppercase(),
                crate::problem::compact_number(position)
            ),
        ));
    }
    out
}

/// The summary rows of a flexible rotor's shaft: each disc's largest deflection and the
/// largest bending stress.
fn shaft_rows(shaft: &ShaftFigures) -> [(String, String); 2] {
    let discs = if shaft.discs.is_empty() {
        "no discs".to_string()
    } else {
        shaft
            .discs
            .iter()
            .map(|d| format!("node {} {:.1} um", d.node, d.max_deflection_m * 1e6))
            .collect::<Vec<_>>()
            .join(", ")
    };
    [
        ("disc deflection from CB line".into(), discs),
        (
            "shaft bending stress".into(),
            format!(
                "{:.2} MPa at node {}",
                shaft.max_bending_stress_pa * 1e-6,
                shaft.max_bending_stress_node
            ),
        ),
    ]
}

/// One summary table of figures `m` of a drop of the planar machine `problem` (or, with its
/// `two_plane`, of the worst over its bearings), under the heading `title`.
fn table(problem: &Problem, m: &Metrics, title: &str) -> String {
    let yes_no = |b: bool| if b { "YES" } else { "no" };
    let buffer = match problem.on_two_planes() {
        true => "per bearing below".into(),
        false => match problem.model.buffer {
            crate::problem::BufferKind::Elastic => format!(
                "{} / {}",
                label::value_of(BUFFER_STIFFNESS, problem.buffer.stiffness_n_per_m),
                label::value_of(BUFFER_DAMPING, problem.buffer.damping_n_s_per_m)
            ),
            crate::problem::BufferKind::None => "no buffer".into(),
        },
    };
    let mut rows: Vec<(String, String)> = vec![
        ("buffer K_f / C_f".into(), buffer),
        (
            "initial speed".into(),
            format!("{:.0} rpm", problem.rotor.speed_rpm),
        ),
        (
            "peak CB contact force".into(),
            format!(
                "{:.1} N at {:.2} ms",
                m.peak_contact_force_n,
                m.peak_contact_force_time_s * 1e3
            ),
        ),
        (
            "first-impact peak".into(),
            format!("{:.1} N", m.first_impact_peak_n),
        ),
        (
            "peak load per bearing".into(),
            format!(
                "{:.1} N (C_0 {:.0} N, overloaded: {})",
                m.peak_load_per_bearing_n,
                problem.catcher_bearing.static_load_rating_n,
                yes_no(m.cb_overloaded)
            ),
        ),
        (
            "most loaded ball, contact stress".into(),
            format!(
                "{:.1} N, {:.2} GPa inner / {:.2} GPa outer race",
                m.max_ball_load_n,
                m.max_inner_race_stress_pa * 1e-9,
                m.max_outer_race_stress_pa * 1e-9
            ),
        ),
        (
            "race fatigue (ISO 281 L10, Miner)".into(),
            match (m.fatigue_damage, m.drops_to_failure) {
                (Some(d), Some(n)) => format!(
                    "{:.0} race revolutions, {d:.3e} of the life, {}; wear, heat and whirl \
                     limit touch-down bearings first",
                    m.race_revolutions,
                    fatigue_drops_text(n)
                ),
                (Some(_), None) => format!("{:.0} race revolutions, no damage", m.race_revolutions),
                (None, _) => format!(
                    "{:.0} race revolutions; not estimated without \
                     catcher_bearing.dynamic_load_rating_n",
                    m.race_revolutions
                ),
            },
        ),
        (
            "rotor-sleeve collisions".into(),
            format!(
                "{} (peak {:.1} N)",
                m.rotor_sleeve_collisions, m.peak_rotor_sleeve_force_n
            ),
        ),
        (
            "max rotor / sleeve radius".into(),
            format!(
                "{:.1} / {:.1} um",
                m.max_rotor_radius_m * 1e6,
                m.max_sleeve_radius_m * 1e6
            ),
        ),
        (
            "rotor radius / AMB gap".into(),
            format!("{:.3}", m.rotor_radius_over_air_gap),
        ),
        (
            "impacts, contact fraction".into(),
            format!("{}, {:.3}", m.impacts, m.contact_fraction),
        ),
        (
            "max penetration race / buffer".into(),
            format!(
                "{:.2} / {:.2} um (out of range: {})",
                m.max_penetration_m * 1e6,
                m.max_rotor_sleeve_penetration_m * 1e6,
                yes_no(m.contact_out_of_range)
            ),
        ),
        (
            "whirl".into(),
            format!(
                "{} (ratio {:.3}, {:.2} rev)",
                m.whirl_class.as_str(),
                m.whirl_ratio,
                m.whirl_revolutions
            ),
        ),
        ("pre-drop contact".into(), yes_no(m.pre_drop_contact).into()),
        (
            "energy at drop / end".into(),
            format!(
                "{:.2} / {:.2} J (balance error {} J)",
                m.energy.initial_j,
                m.energy.final_j,
                label::format_number(m.energy.balance_error_j)
            ),
        ),
        (
            "temperature rise race / sleeve".into(),
            format!(
                "{:.3} / {:.3} K (clearance left c {:.2} um, internal {:.3} um)",
                m.max_race_temperature_rise_k,
                m.max_sleeve_temperature_rise_k,
                m.min_race_clearance_m * 1e6,
                m.min_internal_clearance_m * 1e6
            ),
        ),
        (
            "spin-down to rest".into(),
            m.spin_down_time_s.map_or("not simulated".into(), |t| {
                format!(
                    "{t:.2} s, whirl onset {}",
                    m.whirl_onset_s
                        .map_or("none".into(), |w| format!("at {w:.3} s"))
                )
            }),
        ),
        (
            "dissipated".into(),
            format!(
                "friction {:.3} J, contact damping {:.3} J, buffer damping {:.3} J, drag \
                 {:.3} J, support damping {:.3} J, brake {:.3} J",
                m.energy.friction_j,
                m.energy.contact_damping_j,
                m.energy.buffer_damping_j,
                m.energy.drag_j,
                m.energy.support_damping_j,
                m.energy.brake_j
            ),
        ),
        (
            "final spin rotor / race".into(),
            format!(
                "{:.0} / {:.0} rpm",
                m.final_rotor_speed_rad_per_s * 30.0 / std::f64::consts::PI,
                m.final_race_speed_rad_per_s * 30.0 / std::f64::consts::PI
            ),
        ),
        (
            "integration".into(),
            format!(
                "{} accepted, {} rejected, {} RHS, {:.1} ms",
                m.steps_accepted,
                m.steps_rejected,
                m.rhs_evaluations,
                m.wall_time_s * 1e3
            ),
        ),
    ];
    if let Some(shaft) = &m.shaft {
        rows.extend(shaft_rows(shaft));
    }
    let width = rows.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
    let mut out = format!("{title} of {:.3} s\n", m.duration_s);
    for (k, v) in rows {
        out.push_str(&format!("  {k:<width$}  {v}\n"));
    }
    if m.warnings.is_empty() {
        out.push_str(&format!("  {:<width$}  none\n", "validity warnings"));
    }
    for w in &m.warnings {
        out.push_str(&format!("  WARNING: {}\n", w.message));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::Gap;
    use nalgebra::Vector2;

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

    /// `problems/paper.toml`: a 0.1 s drop at +20000 rpm, classified over the last 50 ms.
    fn paper() -> Problem {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
        crate::problem::ProblemDoc::load(&path)
            .and_then(|doc| doc.resolve())
            .expect("bundled problem loads")
    }

    /// Replays a synthetic drop in 1 us steps: the race force `force(t)` (N, touching where
    /// positive), the sleeve's direction in the race `angle(t)` (rad) and `flight` (m) clear of
    /// the race between contacts, the rotor spinning at the bundled speed.
    /// What a step sees: race force `f_n` along `normal` at `penetration`, nothing else.
    fn observed(f_n: f64, normal: Vector2<f64>, penetration: f64) -> Observables {
        Observables {
            race_gap: Gap {
                normal,
                distance: 0.0,
                penetration,
                penetration_rate: 0.0,
            },
            buffer_gap: None,
            race_force: f_n,
            buffer_contact_force: 0.0,
            friction_force: 0.0,
            slip_velocity: 0.0,
            stick: false,
            bearing_stiffness: Vector2::zeros(),
            ball_force: Vector2::zeros(),
        }
    }

    fn replay(force: impl Fn(f64) -> f64, angle: impl Fn(f64) -> f64, flight: f64) -> Metrics {
        let problem = paper();
        let omega = problem.spin_speed_rad_per_s();
        let mut acc = Accumulator::new(&problem);
        let dt = 1e-6;
        let steps = (problem.simulation.duration_s / dt).round() as usize;
        let mut y = State::zeros();
        for i in 0..steps {
            let (t0, t1) = (i as f64 * dt, (i + 1) as f64 * dt);
            let f_n = force(t1);
            let phi = angle(t1);
            let normal = Vector2::new(phi.cos(), phi.sin());
            y[idx::ROTOR_ANGLE] = omega * t1;
            let penetration = if f_n > 0.0 { 1e-6 } else { -flight };
            acc.step(t0, t1, &y, &observed(f_n, normal, penetration));
        }
        let pre_drop = PreDrop {
            contact: false,
            margin: 1.0,
        };
        acc.finish(&y, &pre_drop, problem.simulation.duration_s)
    }

    /// Classifies a synthetic drop: the sleeve's direction in the race at `angle(t)` (rad),
    /// touching for the first `contact` of every millisecond and `flight` (m) clear of the
    /// race otherwise.
    fn classify(angle: impl Fn(f64) -> f64, contact: f64, flight: f64) -> Metrics {
        let force = move |t: f64| {
            if (t * 1e3).fract() <= contact {
                100.0
            } else {
                0.0
            }
        };
        replay(force, angle, flight)
    }

    #[test]
    fn contact_fraction_is_the_share_of_the_drop_in_contact() {
        // In contact for the first 30 ms of the 0.1 s drop only.
        let m = replay(|t| if t <= 0.03 { 100.0 } else { 0.0 }, |_| 0.0, 1e-5);
        assert!(
            (m.contact_fraction - 0.3).abs() < 2e-5,
            "{}",
            m.contact_fraction
        );
        assert_eq!(m.impacts, 1);
    }

    #[test]
    fn first_impact_peak_is_the_largest_force_within_its_window() {
        // Two triangular pulses: 1.5 kN at 2 ms (rising through the weight, about 54 N, just
        // after 1 ms) and 5 kN at 10 ms, outside the 2 ms window of the first.
        let pulse = |t: f64, at: f64, height: f64| height * (1.0 - (t - at).abs() / 1e-3).max(0.0);
        let m = replay(
            |t| pulse(t, 2e-3, 1500.0) + pulse(t, 10e-3, 5000.0),
            |_| 0.0,
            1e-5,
        );
        assert!(
            (m.first_impact_peak_n - 1500.0).abs() < 1e-6,
            "{}",
            m.first_impact_peak_n
        );
        assert!((m.peak_contact_force_n - 5000.0).abs() < 1e-6);
        assert!((m.peak_contact_force_time_s - 10e-3).abs() < 1e-9);
    }

    #[test]
    fn a_drop_without_contact_peaks_at_nothing_at_the_start() {
        let m = replay(|_| 0.0, |_| 0.0, 1e-5);
        assert_eq!(
            (
                m.peak_contact_force_n,
                m.peak_contact_force_time_s,
                m.impacts
            ),
            (0.0, 0.0, 0)
        );
        assert_eq!(m.contact_fraction, 0.0);
    }

    /// An angle turning `revolutions` times over the last 50 ms, still before.
    fn turning(revolutions: f64) -> impl Fn(f64) -> f64 {
        move |t: f64| std::f64::consts::TAU * revolutions * ((t - 0.05) / 0.05).max(0.0)
    }

    #[test]
    fn whirl_is_counted_from_one_revolution_either_way() {
        let c = 0.4e-4;
        let m = classify(turning(1.02), 1.0, c);
        assert_eq!(m.whirl_class, WhirlClass::ForwardWhirl, "{m:?}");
        // The turn within the window's first step is not counted: measured 4.0e-5 short, two
        // steps of 1 us in 50 ms.
        assert!((m.whirl_revolutions - 1.02).abs() < 1e-4, "{m:?}");
        // 1.02 turns while the rotor turns 2094.4 rad/s x 50 ms / 2 pi = 16.67 times.
        let spin_turns = paper().spin_speed_rad_per_s() * 0.05 / std::f64::consts::TAU;
        assert!(
            (m.whirl_ratio * spin_turns / 1.02 - 1.0).abs() < 1e-4,
            "{m:?}"
        );
        let m = classify(turning(-1.02), 1.0, c);
        assert_eq!(m.whirl_class, WhirlClass::BackwardWhirl, "{m:?}");
        assert!(m.whirl_ratio < 0.0);
        for revolutions in [0.98, -0.98] {
            let m = classify(turning(revolutions), 1.0, c);
            assert_eq!(m.whirl_class, WhirlClass::Rocking, "{m:?}");
        }
    }

    #[test]
    fn whirl_needs_contact_half_the_window() {
        // Flights of 0.4 c: not rocking, so below half contact a whirl is bouncing.
        let flight = 0.4 * 0.125e-3;
        let m = classify(turning(-3.0), 0.52, flight);
        assert_eq!(m.whirl_class, WhirlClass::BackwardWhirl, "{m:?}");
        assert!(
            (m.whirl_window_contact_fraction - 0.52).abs() < 2e-3,
            "{m:?}"
        );
        let m = classify(turning(-3.0), 0.48, flight);
        assert_eq!(m.whirl_class, WhirlClass::Bouncing, "{m:?}");
    }

    #[test]
    fn rocking_needs_nine_tenths_contact_or_flights_below_a_twentieth_of_c() {
        let c = 0.125e-3;
        let still = |_: f64| 0.0;
        for (contact, flight, class) in [
            (0.92, 0.06 * c, WhirlClass::Rocking),
            (0.88, 0.06 * c, WhirlClass::Bouncing),
            (0.88, 0.04 * c, WhirlClass::Rocking),
            (0.3, 0.04 * c, WhirlClass::Rocking),
            (0.3, 0.06 * c, WhirlClass::Bouncing),
        ] {
            let m = classify(still, contact, flight);
            assert_eq!(
                m.whirl_class, class,
                "contact {contact}, flight {flight}: {m:?}"
            );
        }
    }

    #[test]
    fn episodes_closer_than_the_window_merge() {
        let mut e = Episodes::default();
        let pattern = [
            (0.0, true),
            (0.1e-3, false),
            (0.5e-3, true),
            (0.6e-3, false),
            (3e-3, true),
        ];
        for (t, touching) in pattern {
            e.update(t, t + 0.1e-3, touching, 1e-3);
        }
        assert_eq!(e.count, 2);
    }

    #[test]
    fn orbit_radii_are_the_largest_distances_from_the_centre() {
        let problem = paper();
        let mut acc = Accumulator::new(&problem);
        let obs = observed(0.0, Vector2::new(1.0, 0.0), -1e-5);
        // The rotor 3 um down and 4 um across, then the sleeve 12 um across and 5 um up: the
        // radii are 5 um and 13 um, whatever the step's order.
        let mut y = State::zeros();
        y[idx::ROTOR] = 3e-6;
        y[idx::ROTOR + 1] = 4e-6;
        acc.step(0.0, 1e-6, &y, &obs);
        let mut y = State::zeros();
        y[idx::SLEEVE] = -5e-6;
        y[idx::SLEEVE + 1] = 12e-6;
        acc.step(1e-6, 2e-6, &y, &obs);
        let pre_drop = PreDrop {
            contact: false,
            margin: 1.0,
        };
        let m = acc.finish(&y, &pre_drop, 2e-6);
        assert!(
            (m.max_rotor_radius_m - 5e-6).abs() < 1e-18,
            "{}",
            m.max_rotor_radius_m
        );
        assert!(
            (m.max_sleeve_radius_m - 13e-6).abs() < 1e-18,
            "{}",
            m.max_sleeve_radius_m
        );
        // 5 um of the bundled 0.5 mm air gap.
        assert!(
            (m.rotor_radius_over_air_gap - 0.01).abs() < 1e-15,
            "{}",
            m.rotor_radius_over_air_gap
        );
    }

    #[test]
    fn the_ball_load_reads_the_race_displacement_across_as_well_as_down() {
        // The race pushed 4 um sideways (+Y) against 100 N along +Y: the most loaded ball
        // is the one nearest +Y, loaded; read as the race at the centre, no ball would be.
        let problem = paper();
        let mut acc = Accumulator::new(&problem);
        let mut y = State::zeros();
        y[idx::RACE + 1] = 4e-6;
        let mut obs = observed(100.0, Vector2::new(0.0, 1.0), 1e-6);
        obs.ball_force = Vector2::new(0.0, 100.0);
        let load = acc.ball_load_at(&y, &obs);
        let expected = acc.balls.max_ball_load(
            Vector2::new(0.0, 4e-6),
            Vector2::new(0.0, 1.0),
            0.0,
            obs.ball_force,
        );
        assert!(load > 10.0 && load == expected, "{load} N, {expected} N");
    }

    #[test]
    fn only_a_force_at_or_above_the_running_peak_is_worth_locating_after_the_first_impact() {
        let problem = paper();
        let mut acc = Accumulator::new(&problem);
        let obs = |f_n: f64| observed(f_n, Vector2::new(1.0, 0.0), 1e-6);
        let y = State::zeros();
        // The weight is reached at 1 us; the first-impact window closes 2 ms later.
        acc.step(0.0, 1e-6, &y, &obs(300.0));
        let late = 0.01;
        acc.step(late - 1e-6, late, &y, &obs(200.0));
        assert!(acc.holds_peak(late, 300.0));
        assert!(acc.holds_peak(late, 400.0));
        assert!(!acc.holds_peak(late, 250.0));
        // Inside the window, a force above the first impact's running peak counts too.
        assert!(acc.holds_peak(1e-3, 300.0));
        assert!(!acc.holds_peak(1e-3, 299.0));
    }
}
