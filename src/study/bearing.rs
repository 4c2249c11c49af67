//! The catcher bearing's survival check of a design: its drop and its whole spin-down to
//! rest under every scenario, at both ends of every continuous range (docs/model.md,
//! "Spin-down").

use rayon::prelude::*;

use super::Study;
use crate::measure::{simulate, SpinDown};
use crate::metrics::{bearing_planes, Metrics};
use crate::model::energy::Energy;
use crate::problem::keys::{BRAKE_TORQUE, RACE_CONDUCTANCE, RADIAL_CLEARANCE};
use crate::problem::{Problem, Scenario};
use crate::Result;

/// One scenario's drop and spin-down, or why it failed.
#[derive(Debug)]
pub struct BearingRun {
    /// The scenario's label.
    pub scenario: String,
    /// The run's metrics (energy and temperatures over the whole spin-down) and its curve.
    pub result: Result<(Metrics, SpinDown)>,
}

/// Simulates `design` under every scenario of `study` until the rotor comes to rest: with a
/// speed range, from its lowest and its highest speed, where the most energy goes into the
/// bearing.
pub fn bearing_check(study: &Study, design: &[(String, f64)]) -> Vec<BearingRun> {
    study
        .bounding_scenarios()
        .par_iter()
        .map(|s| BearingRun {
            scenario: s.label.clone(),
            result: to_rest(study, design, s, None).map(|(_, m, spin)| (m, spin)),
        })
        .collect()
}

/// `design` of `study` under `scenario`, with `changed` (a key and its value) set on top,
/// dropped and spun down to rest: the machine run and its figures.
fn to_rest(
    study: &Study,
    design: &[(String, f64)],
    scenario: &Scenario,
    changed: Option<(&str, f64)>,
) -> Result<(Problem, Metrics, SpinDown)> {
    let mut doc = study.doc_at(design, scenario)?;
    doc.set(
        "simulation.until",
        toml::Value::String("rest".into()),
        "report",
    )?;
    if let Some((key, value)) = changed {
        doc.set_f64(key, value, "report")?;
    }
    let p = doc.resolve()?;
    let r = simulate(&p, false)?;
    Ok((p, r.metrics, r.spin_down.unwrap_or_default()))
}

/// A criterion of the spin-down that the machine rather than the buffer decides: the heat a
/// spin-down puts into the catcher bearing comes from the rotor's spin energy, whatever
/// cushions the impact (docs/model.md, "What it takes to pass").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpinCriterion {
    /// Race and sleeve temperature rise below `objective.temperature_rise_limit_k`.
    TemperatureRise,
    /// The bearing's radial internal clearance stays open as the inner race grows.
    InternalClearance,
    /// The sleeve - race clearance stays open as race and sleeve grow.
    RaceClearance,
}

impl SpinCriterion {
    /// Every spin-down criterion, in the compliance table's order.
    pub const ALL: [SpinCriterion; 3] = [
        SpinCriterion::TemperatureRise,
        SpinCriterion::InternalClearance,
        SpinCriterion::RaceClearance,
    ];

    /// Its row in the compliance table.
    pub fn name(self) -> &'static str {
        match self {
            SpinCriterion::TemperatureRise => "temperature rise (race or sleeve)",
            SpinCriterion::InternalClearance => "internal clearance after thermal growth",
            SpinCriterion::RaceClearance => "sleeve - race clearance after thermal growth",
        }
    }

    /// Its margin in a run of `study`'s machine with figures `m`, the smallest over the
    /// bearing planes, each against its own limits: a fraction of the limit (of the cold
    /// clearance for a clearance), positive when the criterion holds.
    pub fn margin(self, study: &Study, m: &Metrics) -> f64 {
        let limit = study.objective.temperature_rise_limit_k;
        bearing_planes(&study.base, m)
            .iter()
            .map(|b| {
                let (p, m) = (&b.machine, b.metrics);
                match self {
                    SpinCriterion::TemperatureRise => {
                        1.0 - m
                            .max_race_temperature_rise_k
                            .max(m.max_sleeve_temperature_rise_k)
                            / limit
                    }
                    SpinCriterion::InternalClearance => {
                        m.min_internal_clearance_m / p.catcher_bearing.radial_clearance_m
                    }
                    SpinCriterion::RaceClearance => {
                        m.min_race_clearance_m / p.sleeve.race_clearance_m
                    }
                }
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// A machine input that decides the spin-down criteria: raising it helps each of them.
#[derive(Debug, Clone, Copy)]
pub struct DecidingInput {
    /// Its problem key.
    pub key: &'static str,
    /// What it is, in words.
    pub name: &'static str,
    /// The unit it is shown in, and the factor from SI to it.
    pub unit: (&'static str, f64),
    /// Its value in a machine.
    value: fn(&Problem) -> f64,
    /// How far the search takes it in a machine: beyond, the answer is "not within".
    bound: fn(&Problem) -> f64,
}

/// The race-to-housing conductance, the bearing's radial internal clearance and a brake on the
/// rotor after the drop, each searched up to a value a machine can have: a hundred times the
/// conductance (at least 100 W/K, oil cooling of a small bearing), 0.1 mm of clearance (twice
/// ISO 5753's largest group at this size), and the torque that stops the rotor within 1 s.
pub const DECIDING_INPUTS: [DecidingInput; 3] = [
    DecidingInput {
        key: RACE_CONDUCTANCE,
        name: "race-to-housing conductance",
        unit: ("W/K", 1.0),
        value: |p| p.thermal.race_conductance_w_per_k,
        bound: |p| (100.0 * p.thermal.race_conductance_w_per_k).max(100.0),
    },
    DecidingInput {
        key: RADIAL_CLEARANCE,
        name: "radial internal clearance",
        unit: ("um", 1e6),
        value: |p| p.catcher_bearing.radial_clearance_m,
        bound: |_| 1e-4,
    },
    DecidingInput {
        key: BRAKE_TORQUE,
        name: "braking torque on the rotor",
        unit: ("N m", 1.0),
        value: |p| p.rotor.brake_torque_n_m,
        bound: |p| {
            p.rotor.polar_inertia_kg_m2 * (p.rotor.speed_rpm * std::f64::consts::PI / 30.0).abs()
        },
    },
];

/// What it takes for one failing spin-down criterion to pass by one deciding input.
#[derive(Debug, Clone)]
pub struct PassingValue {
    /// The criterion.
    pub criterion: SpinCriterion,
    /// The scenario whose run fails it by the most, where the search ran.
    pub scenario: String,
    /// The input.
    pub input: DecidingInput,
    /// The input's value in the recommended machine.
    pub current: f64,
    /// The smallest value found at which the criterion passes, a run there having shown it,
    /// within the search's precision above the threshold; `None` when it fails still at
    /// `bound`.
    pub passes_from: Option<f64>,
    /// Where the search stopped looking.
    pub bound: f64,
}

/// Runs after which a search stops whatever its bracket.
const MAX_PROBES: usize = 12;

/// For each spin-down criterion that `runs` (the [`bearing_check`] of `design`) fail, and
/// each deciding input, the value at which the criterion passes: bisection of the input
/// (geometric, between its value and its bound), on whole spin-downs to rest under the
/// scenario that fails it by the most, until the passing value is known to `precision`
/// (relative). The criteria failing under one scenario share their runs.
pub fn passing_values(
    study: &Study,
    design: &[(String, f64)],
    runs: &[BearingRun],
    precision: f64,
) -> Vec<PassingValue> {
    // Each failing criterion and the scenario of its worst run.
    let failing: Vec<(SpinCriterion, &str)> = SpinCriterion::ALL
        .into_iter()
        .filter_map(|c| {
            runs.iter()
                .filter_map(|r| r.result.as_ref().ok().map(|(m, _)| (r, c.margin(study, m))))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .filter(|(_, margin)| *margin < 0.0)
                .map(|(r, _)| (c, r.scenario.as_str()))
        })
        .collect();
    let mut jobs: Vec<(&str, DecidingInput)> = Vec::new();
    for (_, scenario) in &failing {
        for input in DECIDING_INPUTS {
            if !jobs
                .iter()
                .any(|(s, i)| s == scenario && i.key == input.key)
            {
                jobs.push((scenario, input));
            }
        }
    }
    jobs.par_iter()
        .flat_map_iter(|(label, input)| {
            let criteria: Vec<SpinCriterion> = failing
                .iter()
                .filter(|(_, s)| s == label)
                .map(|(c, _)| *c)
                .collect();
            search(
                study,
                design,
                study_scenario(study, label),
                *input,
                &criteria,
                precision,
            )
        })
        .collect()
}

/// The bounding scenario of `study` labelled `label`.
fn study_scenario(study: &Study, label: &str) -> Scenario {
    study
        .bounding_scenarios()
        .into_iter()
        .find(|s| s.label == label)
        .expect("a bearing run's scenario is a bounding one")
}

/// The bisection of `input` for `criteria`, failing under `scenario`.
fn search(
    study: &Study,
    design: &[(String, f64)],
    scenario: Scenario,
    input: DecidingInput,
    criteria: &[SpinCriterion],
    precision: f64,
) -> Vec<PassingValue> {
    // Margins of every criterion with the input at `value`; a run that fails or a value the
    // machine refuses passes nothing.
    let margins = |value: f64| -> Vec<f64> {
        match to_rest(study, design, &scenario, Some((input.key, value))) {
            Ok((_, m, _)) => criteria.iter().map(|c| c.margin(study, &m)).collect(),
            Err(_) => vec![f64::NEG_INFINITY; criteria.len()],
        }
    };
    let machine = study.problem(design, &scenario).ok();
    let current = machine.as_ref().map_or(0.0, input.value);
    let bound = machine.as_ref().map_or(0.0, input.bound);
    let at_bound = margins(bound);
    // Each criterion's bracket: fails at `lo`, passes at `hi`.
    let mut brackets: Vec<Option<(f64, f64)>> = at_bound
        .iter()
        .map(|m| (*m >= 0.0 && bound > current).then_some((current, bound)))
        .collect();
    let width = |(lo, hi): (f64, f64)| if lo > 0.0 { hi / lo } else { f64::INFINITY };
    for _ in 0..MAX_PROBES {
        let widest = brackets
            .iter()
            .flatten()
            .copied()
            .max_by(|a, b| width(*a).total_cmp(&width(*b)));
        let Some((lo, hi)) = widest.filter(|b| width(*b) > 1.0 + precision) else {
            break;
        };
        // From no brake at all, a tenth of the bound first, then geometric.
        let mid = if lo > 0.0 {
            (lo * hi).sqrt()
        } else {
            hi / 10.0
        };
        for (bracket, margin) in brackets.iter_mut().zip(margins(mid)) {
            match bracket {
                Some((lo, hi)) if *lo < mid && mid < *hi => {
                    if margin >= 0.0 {
                        *hi = mid;
                    } else {
                        *lo = mid;
                    }
                }
                _ => {}
            }
        }
    }
    criteria
        .iter()
        .zip(brackets)
        .map(|(criterion, bracket)| PassingValue {
            criterion: *criterion,
            scenario: scenario.label.clone(),
            input,
            current,
            passes_from: bracket.map(|(_, hi)| hi),
            bound,
        })
        .collect()
}

/// The dissipation mechanisms of an energy account.
pub const DISSIPATION_TERMS: usize = 6;

/// Each dissipation mechanism's name and its energy (J).
pub type Dissipation = [(&'static str, f64); DISSIPATION_TERMS];

/// Where a run's dissipated energy went.
pub fn dissipation(energy: &Energy) -> Dissipation {
    [
        ("sleeve - race friction", energy.friction_j),
        ("Palmgren drag", energy.drag_j),
        ("buffer damping", energy.buffer_damping_j),
        ("contact damping", energy.contact_damping_j),
        ("race support damping", energy.support_damping_j),
        ("rotor brake", energy.brake_j),
    ]
}
