//! The catcher bearing's survival check of a design: its drop and its whole spin-down to
//! rest under every scenario, at both ends of every continuous range (docs/model.md,
//! "Spin-down").

use rayon::prelude::*;

use super::analyses::window::WindowEdge;
use super::Study;
use crate::measure::{simulate, SpinDown};
use crate::metrics::{bearing_planes, Metrics};
use crate::model::energy::{Energy, Powers};
use crate::model::thermal::{heat_of_step, Thermal};
use crate::objective::{internal_clearance_margin, race_clearance_margin};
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

    /// Its value in a run with figures `m`, worst over the bearing planes, and the unit:
    /// the larger rise (K), or the clearance left (µm).
    pub fn value(self, m: &Metrics) -> (f64, &'static str) {
        match self {
            SpinCriterion::TemperatureRise => (
                m.max_race_temperature_rise_k
                    .max(m.max_sleeve_temperature_rise_k),
                "K",
            ),
            SpinCriterion::InternalClearance => (m.min_internal_clearance_m * 1e6, "µm"),
            SpinCriterion::RaceClearance => (m.min_race_clearance_m * 1e6, "µm"),
        }
    }

    /// Its margin in a run of `study`'s machine with figures `m`, the smallest over the
    /// bearing planes, each against its own limits: a fraction of the limit (of the cold
    /// clearance for a clearance), positive when the criterion holds.
    pub fn margin(self, study: &Study, m: &Metrics) -> f64 {
        bearing_planes(&study.base, m)
            .iter()
            .map(|b| self.plane_margin(study, &b.machine, b.metrics))
            .fold(f64::INFINITY, f64::min)
    }

    /// Its margin in bearing plane `p` (a planar machine) with figures `m`.
    fn plane_margin(self, study: &Study, p: &Problem, m: &Metrics) -> f64 {
        match self {
            SpinCriterion::TemperatureRise => study.objective.temperature_margin(m),
            SpinCriterion::InternalClearance => internal_clearance_margin(p, m),
            SpinCriterion::RaceClearance => race_clearance_margin(p, m),
        }
    }

    /// The `[objective]` constraint that checks it in the design loop.
    pub fn constraint(self) -> &'static str {
        match self {
            SpinCriterion::TemperatureRise => "temperature_rise",
            SpinCriterion::InternalClearance => "internal_clearance",
            SpinCriterion::RaceClearance => "race_clearance",
        }
    }
}

/// A design, by key, and its run's figures.
pub type ComparedRun = (Vec<(String, f64)>, Result<Metrics>);

/// The same drop and spin-down of the recommended design and of other buffers, to measure
/// whether the buffer decides a spin-down criterion.
#[derive(Debug)]
pub struct BufferComparison {
    /// The scenario every run is of: the one the bearing check found hottest.
    pub scenario: String,
    /// Each design and its run's figures: the recommended design first, then the design
    /// window's corners with every variable at its lower, then at its upper edge.
    pub runs: Vec<ComparedRun>,
}

/// The recommended `design`'s hottest run of `runs` (its [`bearing_check`]) beside the same
/// scenario's spin-down at the two extreme corners of its design `window`: the buffers that
/// meet every requirement, whose spin-downs an engineer could choose between. (The design
/// space's own corners hold buffers that let the rotor bottom out on the sleeve, whose
/// spin-downs to rest cost minutes and answer nothing a design could use.)
pub fn buffer_comparison(
    study: &Study,
    design: &[(String, f64)],
    runs: &[BearingRun],
    window: &[WindowEdge],
) -> Option<BufferComparison> {
    let (run, m) = runs
        .iter()
        .filter_map(|r| r.result.as_ref().ok().map(|(m, _)| (r, m)))
        .min_by(|a, b| {
            let margin = |m| SpinCriterion::TemperatureRise.margin(study, m);
            margin(a.1).total_cmp(&margin(b.1))
        })?;
    let scenario = study_scenario(study, &run.scenario);
    let corners: Vec<Vec<(String, f64)>> = [false, true]
        .iter()
        .map(|&upper| {
            window
                .iter()
                .map(|w| {
                    let edge = if upper {
                        w.high.unwrap_or(w.max)
                    } else {
                        w.low.unwrap_or(w.min)
                    };
                    (w.key.clone(), edge)
                })
                .collect()
        })
        .collect();
    let mut compared = vec![(design.to_vec(), Ok(m.clone()))];
    compared.par_extend(corners.into_par_iter().map(|corner| {
        let result = to_rest(study, &corner, &scenario, None).map(|(_, m, _)| m);
        (corner, result)
    }));
    Some(BufferComparison {
        scenario: run.scenario.clone(),
        runs: compared,
    })
}

/// A machine input that decides the spin-down criteria: raising it helps each of them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DecidingInput {
    /// `thermal.race_conductance_w_per_k`: the race's heat goes to the housing faster.
    RaceConductance,
    /// `catcher_bearing.radial_clearance_m`: more room for the race's growth.
    RadialClearance,
    /// `rotor.brake_torque_n_m`: the brake takes spin energy the bearing would turn to heat.
    Brake,
}

impl DecidingInput {
    /// Every deciding input.
    pub const ALL: [DecidingInput; 3] = [
        DecidingInput::RaceConductance,
        DecidingInput::RadialClearance,
        DecidingInput::Brake,
    ];

    /// Its problem key.
    pub fn key(self) -> &'static str {
        match self {
            DecidingInput::RaceConductance => RACE_CONDUCTANCE,
            DecidingInput::RadialClearance => RADIAL_CLEARANCE,
            DecidingInput::Brake => BRAKE_TORQUE,
        }
    }

    /// What it is, in words.
    pub fn name(self) -> &'static str {
        match self {
            DecidingInput::RaceConductance => "race-to-housing conductance",
            DecidingInput::RadialClearance => "radial internal clearance",
            DecidingInput::Brake => "braking torque on the rotor",
        }
    }

    /// The unit it is shown in, and the factor from SI to it.
    pub fn unit(self) -> (&'static str, f64) {
        match self {
            DecidingInput::RaceConductance => ("W/K", 1.0),
            DecidingInput::RadialClearance => ("µm", 1e6),
            DecidingInput::Brake => ("N m", 1.0),
        }
    }

    /// Its value in machine `p`.
    fn value(self, p: &Problem) -> f64 {
        match self {
            DecidingInput::RaceConductance => p.thermal.race_conductance_w_per_k,
            DecidingInput::RadialClearance => p.catcher_bearing.radial_clearance_m,
            DecidingInput::Brake => p.rotor.brake_torque_n_m,
        }
    }

    /// How far the search takes it in machine `p`: a hundred times the conductance (at least
    /// 100 W/K, oil cooling of a small bearing), 0.1 mm of clearance (twice ISO 5753's
    /// largest group at this size), the torque that stops the rotor within 1 s.
    fn bound(self, p: &Problem) -> f64 {
        match self {
            DecidingInput::RaceConductance => {
                (100.0 * p.thermal.race_conductance_w_per_k).max(100.0)
            }
            DecidingInput::RadialClearance => 1e-4,
            DecidingInput::Brake => {
                crate::measure::polar_inertia(p)
                    * (p.rotor.speed_rpm * std::f64::consts::PI / 30.0).abs()
            }
        }
    }
}

/// What one deciding input does for one failing criterion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Passing {
    /// The criterion passes from this value on (within the search's precision above the
    /// threshold).
    From(f64),
    /// It fails still at this value, where the search stopped.
    NotWithin(f64),
    /// The input does not change the criterion (docs/model.md, "What it takes to pass").
    DoesNotDecide,
}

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
    /// What the search found.
    pub passing: Passing,
    /// Whether a run of the whole spin-down at the value found confirmed it (the brake's
    /// value, searched on the replay, is).
    pub confirmed: Option<bool>,
}

/// Runs after which a search stops whatever its bracket.
const MAX_PROBES: usize = 40;

/// A spin-down's race and sleeve heat, stretch by stretch, reconstructed from its curve: the
/// heat each node took in between curve points, and the bearing's mean torque on the rotor
/// there. The nodes are linear and feed nothing back into the motion, so another
/// conductance replays them exactly; a brake shortens each stretch by the share of the
/// torque it adds, at the same heat power (the averaged spin-down's own assumption: the
/// bearing's torque and heat follow the speed).
struct HeatHistory {
    /// Stretch lengths (s), the drop first.
    h: Vec<f64>,
    /// Race heat over each stretch (J).
    race_j: Vec<f64>,
    /// Sleeve heat over each stretch (J).
    sleeve_j: Vec<f64>,
    /// The bearing's mean torque on the rotor over each stretch (N m); 0 for the drop,
    /// whose window is fixed.
    torque: Vec<f64>,
}

impl HeatHistory {
    /// The history of plane `k` of spin-down `spin` of machine `p` (whose plane is `plane`).
    fn of(p: &Problem, plane: &Problem, spin: &SpinDown, k: usize) -> Option<HeatHistory> {
        let th = &plane.thermal;
        let j = crate::measure::polar_inertia(p);
        let brake = p.rotor.brake_torque_n_m;
        let mut history = HeatHistory {
            h: Vec::new(),
            race_j: Vec::new(),
            sleeve_j: Vec::new(),
            torque: Vec::new(),
        };
        let (mut t, mut race, mut sleeve) = (0.0, 0.0, 0.0);
        let mut speed: Option<f64> = None;
        for point in &spin.curve {
            let r = point.races.get(k)?;
            let h = point.t_s - t;
            let w = point.rotor_rad_per_s.abs();
            if h > 0.0 {
                history.h.push(h);
                history.race_j.push(heat_of_step(
                    th.race_heat_capacity_j_per_k,
                    th.race_conductance_w_per_k,
                    race,
                    r.race_rise_k,
                    h,
                ));
                history.sleeve_j.push(heat_of_step(
                    th.sleeve_heat_capacity_j_per_k,
                    th.sleeve_conductance_w_per_k,
                    sleeve,
                    r.sleeve_rise_k,
                    h,
                ));
                history
                    .torque
                    .push(speed.map_or(0.0, |w0| (j * (w0 - w) / h - brake).max(0.0)));
            }
            (t, race, sleeve) = (point.t_s, r.race_rise_k, r.sleeve_rise_k);
            speed = Some(w);
        }
        (!history.h.is_empty()).then_some(history)
    }

    /// Plane `plane`'s figures `m` with their temperatures and clearances replayed at race
    /// conductance `g` (W/K) under a brake of `brake` (N m).
    fn replay(&self, plane: &Problem, m: &Metrics, g: f64, brake: f64) -> Metrics {
        let mut p = plane.clone();
        p.thermal.race_conductance_w_per_k = g;
        let share = p.thermal.sleeve_heat_share;
        let mut thermal = Thermal::new(&p);
        for i in 0..self.h.len() {
            let torque = self.torque[i];
            let scale = if torque > 0.0 {
                torque / (torque + brake)
            } else {
                1.0
            };
            let (race, sleeve) = (self.race_j[i] * scale, self.sleeve_j[i] * scale);
            // The node takes `(1 - share) friction + drag`, the sleeve `share friction`.
            let friction = if share > 0.0 { sleeve / share } else { 0.0 };
            let work = Powers {
                friction,
                drag: race - (1.0 - share) * friction,
                ..Powers::default()
            };
            thermal.step(self.h[i] * scale, &work);
        }
        let mut replayed = m.clone();
        replayed.set_heating(&p, &thermal.heating());
        replayed
    }
}

/// Plane `k` (the planar machine `plane`, with figures `m`) of spin-down `spin` of machine
/// `machine`, its temperatures and clearances replayed from the run's heat at race
/// conductance `conductance` (W/K) under a brake of `brake` (N m) (docs/model.md, "What it
/// takes to pass"); `None` when the curve has no such plane.
pub fn replay_plane(
    machine: &Problem,
    plane: &Problem,
    m: &Metrics,
    spin: &SpinDown,
    k: usize,
    conductance: f64,
    brake: f64,
) -> Option<Metrics> {
    HeatHistory::of(machine, plane, spin, k).map(|h| h.replay(plane, m, conductance, brake))
}

/// For each spin-down criterion that `runs` (the [`bearing_check`] of `design`) fail, and
/// each deciding input, what passes it, searched under the scenario that fails it by the
/// most (docs/model.md, "What it takes to pass"): the conductance and the brake by bisection
/// (geometric, between the input's value and its bound, to `precision` relative) on the
/// run's heat history replayed, the brake's value then confirmed by one more run of the
/// whole spin-down; the clearance from the thermal growth the run measured, which it does
/// not change.
pub fn passing_values(
    study: &Study,
    design: &[(String, f64)],
    runs: &[BearingRun],
    precision: f64,
) -> Vec<PassingValue> {
    let mut out = Vec::new();
    for criterion in SpinCriterion::ALL {
        let worst = runs
            .iter()
            .filter_map(|r| {
                r.result
                    .as_ref()
                    .ok()
                    .map(|(m, s)| (r, m, s, criterion.margin(study, m)))
            })
            .min_by(|a, b| a.3.total_cmp(&b.3));
        let Some((run, m, spin, margin)) = worst else {
            continue;
        };
        if margin >= 0.0 {
            continue;
        }
        let Ok(machine) = study.problem(design, &study_scenario(study, &run.scenario)) else {
            continue;
        };
        let planes = bearing_planes(&machine, m);
        // The criterion's margin, the smallest over the planes, with the race conductance
        // and the brake at `g`, `brake`.
        let replayed = |g: f64, brake: f64| -> f64 {
            planes
                .iter()
                .enumerate()
                .map(|(k, b)| {
                    replay_plane(&machine, &b.machine, b.metrics, spin, k, g, brake)
                        .map_or(f64::NEG_INFINITY, |m| {
                            criterion.plane_margin(study, &b.machine, &m)
                        })
                })
                .fold(f64::INFINITY, f64::min)
        };
        for input in DecidingInput::ALL {
            let current = input.value(&machine);
            let bound = input.bound(&machine);
            let (passing, confirmed) = match (input, criterion) {
                (DecidingInput::RadialClearance, SpinCriterion::InternalClearance) => {
                    // The clearance the race's growth takes, plus what the run lacked.
                    let needed = planes
                        .iter()
                        .map(|b| {
                            b.machine.catcher_bearing.radial_clearance_m
                                - b.metrics.min_internal_clearance_m
                        })
                        .fold(0.0, f64::max);
                    (
                        if needed <= bound {
                            Passing::From(needed)
                        } else {
                            Passing::NotWithin(bound)
                        },
                        None,
                    )
                }
                (DecidingInput::RadialClearance, _) => (Passing::DoesNotDecide, None),
                (DecidingInput::RaceConductance, _) => {
                    let brake = machine.rotor.brake_torque_n_m;
                    let found = bisect(current, bound, precision, |g| replayed(g, brake));
                    (found, None)
                }
                (DecidingInput::Brake, _) => {
                    let g = machine.thermal.race_conductance_w_per_k;
                    let found = bisect(current, bound, precision, |t| replayed(g, t));
                    let confirmed = match found {
                        Passing::From(t) => Some(
                            to_rest(
                                study,
                                design,
                                &study_scenario(study, &run.scenario),
                                Some((BRAKE_TORQUE, t)),
                            )
                            .is_ok_and(|(_, m, _)| criterion.margin(study, &m) >= 0.0),
                        ),
                        _ => None,
                    };
                    (found, confirmed)
                }
            };
            out.push(PassingValue {
                criterion,
                scenario: run.scenario.clone(),
                input,
                current,
                passing,
                confirmed,
            });
        }
    }
    out
}

/// The bounding scenario of `study` labelled `label`.
fn study_scenario(study: &Study, label: &str) -> Scenario {
    study
        .bounding_scenarios()
        .into_iter()
        .find(|s| s.label == label)
        .expect("a bearing run's scenario is a bounding one")
}

/// The smallest value between `current` (where the criterion fails) and `bound` at which
/// `margin` (rising with it) is at least 0, bisected geometrically until known to
/// `precision` (relative); from zero, a tenth of the bracket at a time first.
fn bisect(current: f64, bound: f64, precision: f64, margin: impl Fn(f64) -> f64) -> Passing {
    if bound <= current || margin(bound) < 0.0 {
        return Passing::NotWithin(bound);
    }
    let (mut lo, mut hi) = (current, bound);
    for _ in 0..MAX_PROBES {
        if lo > 0.0 && hi / lo <= 1.0 + precision {
            break;
        }
        let mid = if lo > 0.0 {
            (lo * hi).sqrt()
        } else {
            hi / 10.0
        };
        if margin(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Passing::From(hi)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bisection_brackets_the_threshold_from_above_within_the_precision() {
        // Conductances that pass the bundled machine's temperature and internal clearance.
        for threshold in [4.0, 24.0] {
            let Passing::From(v) = bisect(1.0, 100.0, 0.05, |x| x - threshold) else {
                panic!("no value found for {threshold}");
            };
            assert!(
                v >= threshold && v <= threshold * 1.05,
                "{v} for {threshold}"
            );
        }
        assert_eq!(
            bisect(1.0, 100.0, 0.05, |_| -1.0),
            Passing::NotWithin(100.0)
        );
        // From no brake at all: down by tens, then geometric.
        let Passing::From(v) = bisect(0.0, 15.7, 0.05, |x| x - 0.02) else {
            panic!("no brake found");
        };
        assert!((0.02..=0.02 * 1.05).contains(&v), "{v}");
    }
}
