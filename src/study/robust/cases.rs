//! A design evaluated robustly: at every point of its tolerance box, under every listed
//! scenario, over every scenario range, the ranges sampled coarsely and then refined around
//! the worst sample of the peak force and of each constraint margin (docs/robustness.md).
//! Every drop is simulated once, whichever design or analysis asks for it.

use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex, MutexGuard};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::range::{coarse_grid, refine, REFINE_PASSES, REFINE_TOLERANCE};
use super::tolerance::{box_points, point_text};
use crate::hash::content_hash;
use crate::objective::{Mode, ObjectiveValue};
use crate::problem::keys::SIMULATION_DURATION;
use crate::problem::{compact_number, Scenario};
use crate::study::evaluate::{DesignEvaluation, ScenarioResult};
use crate::study::scenarios::{aggregate, Aggregate};
use crate::study::Study;

/// The share of a drop's duration that the screen of scenario generation runs
/// ([`Study::screening`]). The peaks that decide a robust study come at the first impacts,
/// 3-8 ms into the bundled 0.1 s drop; over the recommendation and the three designs before it
/// on the bundled problem (1200 drops, docs/robustness.md) the first 20 ms found the same worst
/// case of the force and of the collision margin as the whole drop, at a sixth of its cost.
pub const SCREEN_FRACTION: f64 = 0.2;

/// Drops already simulated, keyed by the hash of their exact problem: a box point two
/// designs share, or a sample a later analysis asks for again, is simulated once, even when
/// two stages running side by side ask for it at the same moment.
#[derive(Debug, Default)]
pub struct DropCache {
    drops: Mutex<Drops>,
    finished: Condvar,
    simulated: AtomicUsize,
}

/// The cache's drops: those finished, and the keys of those being simulated now.
#[derive(Debug, Default)]
struct Drops {
    done: HashMap<String, ScenarioResult>,
    running: HashSet<String>,
}

impl DropCache {
    /// Drops simulated through the cache so far (each a miss).
    pub fn simulated(&self) -> usize {
        self.simulated.load(Ordering::Relaxed)
    }

    /// Seconds of drop simulated through the cache so far: the drops' durations, each ended
    /// early drop's to its stop (the accuracy guard's re-runs not counted).
    pub fn simulated_seconds(&self) -> f64 {
        self.lock()
            .done
            .values()
            .filter_map(|r| r.metrics.as_ref())
            .map(|m| m.duration_s)
            .sum()
    }

    fn lock(&self) -> MutexGuard<'_, Drops> {
        // A panic elsewhere cannot leave a half-written entry: inserts are whole.
        self.drops.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The drop kept under `whole` (its problem) or `bounded` (its problem and bound), or,
    /// when neither is kept nor being simulated, the claim to simulate it, `claim` marked as
    /// being simulated: the caller simulates it and [`Claim::finish`]es it. A drop another thread
    /// is simulating is waited for, so that no drop is simulated twice.
    fn get_or_claim(&self, whole: &str, bounded: Option<&str>, claim: &str) -> Lookup<'_> {
        let mut drops = self.lock();
        loop {
            let kept = drops
                .done
                .get(whole)
                .or_else(|| bounded.and_then(|k| drops.done.get(k)));
            if let Some(kept) = kept {
                return Lookup::Kept(Box::new(kept.clone()));
            }
            let running =
                drops.running.contains(whole) || bounded.is_some_and(|k| drops.running.contains(k));
            if !running {
                drops.running.insert(claim.to_string());
                return Lookup::Claimed(Claim {
                    cache: self,
                    key: claim.to_string(),
                });
            }
            // Drops are simulated without rayon, so the thread being waited for never waits
            // on this one.
            drops = self.finished.wait(drops).unwrap_or_else(|e| e.into_inner());
        }
    }
}

/// What [`DropCache::get_or_claim`] found: the drop kept, or the claim to simulate it.
enum Lookup<'a> {
    Kept(Box<ScenarioResult>),
    Claimed(Claim<'a>),
}

/// A drop being simulated by this thread: released, with or without its result, when
/// dropped, so that a thread waiting for it never waits for ever.
struct Claim<'a> {
    cache: &'a DropCache,
    key: String,
}

impl Claim<'_> {
    /// Keeps `result` under `key` (the claimed key, or the whole problem's when a bounded
    /// drop ran to its end).
    fn finish(self, key: String, result: ScenarioResult) {
        self.cache.simulated.fetch_add(1, Ordering::Relaxed);
        self.cache.lock().done.insert(key, result);
    }
}

impl Drop for Claim<'_> {
    fn drop(&mut self) {
        self.cache.lock().running.remove(&self.key);
        self.cache.finished.notify_all();
    }
}

/// What the refinement looks for the worst of: the force term, or one constraint's margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Quantity {
    /// The force term of the objective (peak CB load over its reference).
    Force,
    /// A constraint's margin, by name.
    Margin(&'static str),
}

impl Quantity {
    /// How bad `result` is for this quantity: larger is worse; a failed drop is the worst.
    pub fn badness(self, result: &ScenarioResult) -> f64 {
        if result.metrics.is_none() {
            return f64::INFINITY;
        }
        let value = &result.value;
        match self {
            Quantity::Force => value.components.get("force").copied(),
            Quantity::Margin(name) => value.constraints.get(name).map(|m| -m),
        }
        .unwrap_or(f64::INFINITY)
    }
}

/// Cases of an active set run together when a design is bounded by the best so far
/// ([`Study::evaluate_cases`]): two, one per core of a small machine, so that a design proven
/// worse by its first drops spends little on the rest.
pub const CASE_GROUP: usize = 2;

/// Golden-section evaluations of one axis in one pass at most: two to start, then one per
/// bracket shrink by the golden ratio from two spacings down to [`REFINE_TOLERANCE`] of one.
fn golden_evaluations() -> usize {
    2 + ((2.0 / REFINE_TOLERANCE).ln() / 1.618_033_988_749_895_f64.ln()).ceil() as usize
}

impl Study {
    /// Whether designs are evaluated robustly: a scenario range or a design tolerance.
    pub fn is_robust(&self) -> bool {
        !self.ranges.is_empty() || self.design.toleranced()
    }

    /// The quantities refined: the force term and every constraint that is not off.
    pub fn quantities(&self) -> Vec<Quantity> {
        let margins = self
            .objective
            .constraint_modes()
            .into_iter()
            .filter(|(_, mode, _)| *mode != Mode::Off)
            .map(|(name, _, _)| Quantity::Margin(name));
        std::iter::once(Quantity::Force).chain(margins).collect()
    }

    /// This study with every drop cut to [`SCREEN_FRACTION`] of its duration, and no
    /// spin-down: the screen of scenario generation's rounds, which finds the cases a round's
    /// best design loses at for a fraction of a full verification's cost. Its drops are other
    /// problems than the study's, kept apart in the shared drop cache. `None` when the
    /// problem refuses so short a drop: its rounds are then verified in full.
    pub fn screening(&self) -> Option<Study> {
        let mut twin = self.clone();
        let origin = "the screen of scenario generation";
        let duration = self.base.simulation.duration_s * SCREEN_FRACTION;
        twin.doc
            .set_f64(SIMULATION_DURATION, duration, origin)
            .ok()?;
        twin.doc
            .set(
                "simulation.until",
                toml::Value::String("duration".into()),
                origin,
            )
            .ok()?;
        twin.base = twin.doc.resolve().ok()?;
        Some(twin)
    }

    /// The same study with no tolerance and no range: the ranged keys at the values the
    /// problem file gives them. Its results files are its own.
    pub fn nominal(&self) -> Study {
        let mut twin = self.clone();
        twin.ranges.clear();
        for v in &mut twin.design.variable {
            v.tolerance = None;
        }
        twin.nominal_twin = true;
        twin
    }

    /// `listed` with each range at `point` (one value per range, in order).
    pub fn range_scenario(&self, listed: &Scenario, point: &[f64]) -> Scenario {
        let mut overrides = listed.overrides.clone();
        let mut parts: Vec<String> = if listed.overrides.is_empty() {
            Vec::new()
        } else {
            vec![listed.label.clone()]
        };
        for (axis, value) in self.ranges.iter().zip(point) {
            overrides.push((axis.key.clone(), *value));
            // Labels name the point to 0.01 of the key's unit; the overrides are exact.
            let shown = compact_number((value * 100.0).round() / 100.0);
            parts.push(format!("{}={shown}", axis.key));
        }
        Scenario {
            label: if parts.is_empty() {
                listed.label.clone()
            } else {
                parts.join(" ")
            },
            overrides,
        }
    }

    /// Every combination of the ranges' ends (a periodic range's one end, its max being its
    /// min again), the first range slowest.
    fn range_ends(&self) -> Vec<Vec<f64>> {
        self.ranges.iter().fold(vec![Vec::new()], |acc, axis| {
            let ends: &[f64] = if axis.periodic {
                &[axis.min]
            } else {
                &[axis.min, axis.max]
            };
            acc.iter()
                .flat_map(|p| {
                    ends.iter().map(|&end| {
                        let mut next = p.clone();
                        next.push(end);
                        next
                    })
                })
                .collect()
        })
    }

    /// Every listed scenario at every combination of the ranges' ends: with the problem's
    /// monotone cross-key rules, these bound every point a robust evaluation may run.
    pub(in crate::study) fn bounding_scenarios(&self) -> Vec<Scenario> {
        let ends = self.range_ends();
        self.scenarios
            .iter()
            .flat_map(|s| ends.iter().map(move |e| self.range_scenario(s, e)))
            .collect()
    }

    /// Points of a design's tolerance box.
    fn box_count(&self) -> usize {
        let design: Vec<(String, f64)> = self
            .design
            .variable
            .iter()
            .map(|v| (v.key.clone(), 1.0))
            .collect();
        box_points(
            &design,
            &self.design.tolerances(),
            self.design.tolerance_points,
        )
        .len()
    }

    /// The scenario generation's first active set: every box point under every listed
    /// scenario at every combination of the ranges' ends.
    pub(in crate::study) fn starting_cases(&self) -> Vec<Case> {
        let ends = self.range_ends();
        (0..self.scenarios.len())
            .flat_map(|scenario| {
                let ends = &ends;
                (0..self.box_count()).flat_map(move |corner| {
                    ends.iter().map(move |range| Case {
                        scenario,
                        corner,
                        range: range.clone(),
                    })
                })
            })
            .collect()
    }

    /// The cases of `drops` (a robust evaluation's) that decide its verdict: the drops of the
    /// worst objective and of the worst force term, and for each margin that falls short of
    /// the required margin the drop of its smallest value.
    pub(in crate::study) fn deciding_cases(&self, drops: &[(Case, ScenarioResult)]) -> Vec<Case> {
        let mut cases: Vec<Case> = Vec::new();
        let mut add = |found: Option<&(Case, ScenarioResult)>| {
            if let Some((case, _)) = found {
                if !cases.contains(case) {
                    cases.push(case.clone());
                }
            }
        };
        add(worst_of(drops.iter(), |r| r.value.objective));
        for q in self.quantities() {
            let worst = worst_of(drops.iter(), |r| q.badness(r));
            let short = |(_, r): &&(Case, ScenarioResult)| {
                q == Quantity::Force || -q.badness(r) < self.objective.required_margin
            };
            add(worst.filter(short));
        }
        cases
    }

    /// Most drops one robust design evaluation may run: every box point under every listed
    /// scenario at every coarse sample, and a refinement per quantity per listed scenario.
    pub fn drops_per_design(&self) -> usize {
        if !self.is_robust() {
            return self.scenarios.len();
        }
        let boxes = self.box_count();
        let coarse: usize = self.ranges.iter().map(|a| a.samples).product();
        let refinement = if self.ranges.is_empty() {
            0
        } else {
            self.quantities().len() * golden_evaluations() * self.ranges.len() * REFINE_PASSES
        };
        self.scenarios.len() * (boxes * coarse + refinement)
    }

    /// Whether refining quantity `q` could change the verdict: always for the force (it is
    /// the objective); for a margin whose worst sample is `-bad`, only if the true worst could
    /// fall below the required margin. With at least [`super::range::SAMPLES_PER_PERIOD`]
    /// samples to a period, an oscillation's true extreme lies within `1 - cos 45°` (0.29) of
    /// its sampled spread `spread` beyond the worst sample; a margin that clears the
    /// requirement by the whole spread cannot bind, and its refinement would be spent for
    /// nothing.
    fn may_bind(&self, q: Quantity, bad: f64, spread: f64) -> bool {
        match q {
            Quantity::Force => true,
            Quantity::Margin(_) => -bad - spread < self.objective.required_margin,
        }
    }

    /// One drop of `assignments` under `scenario`, from the cache when the same problem was
    /// dropped before.
    pub fn cached_run(&self, assignments: &[(String, f64)], scenario: &Scenario) -> ScenarioResult {
        self.cached_run_within(assignments, scenario, None)
    }

    /// [`Study::cached_run`], the drop ended early once proven above `bound`
    /// ([`Study::run_within`]). A drop run to its end is kept by its problem alone and serves
    /// every bound; one ended early is kept with its bound, since another bound ends it
    /// elsewhere.
    fn cached_run_within(
        &self,
        assignments: &[(String, f64)],
        scenario: &Scenario,
        bound: Option<f64>,
    ) -> ScenarioResult {
        let Ok(problem) = self.problem(assignments, scenario) else {
            return self.run_within(assignments, scenario, bound);
        };
        let whole = content_hash(&problem);
        let bounded = bound.map(|b| content_hash(&(&problem, b.to_bits())));
        let claim_key = bounded.clone().unwrap_or_else(|| whole.clone());
        let claim = match self
            .drops
            .get_or_claim(&whole, bounded.as_deref(), &claim_key)
        {
            Lookup::Kept(kept) => {
                return ScenarioResult {
                    scenario: scenario.label.clone(),
                    ..*kept
                }
            }
            Lookup::Claimed(claim) => claim,
        };
        let result = self.run_within(assignments, scenario, bound);
        let stopped = result
            .metrics
            .as_ref()
            .is_some_and(|m| m.early_stop.is_some());
        let key = match bounded {
            Some(key) if stopped => key,
            _ => whole,
        };
        claim.finish(key, result.clone());
        result
    }

    /// The tolerance box of `design`, the centre first, each variable's tolerance found by key
    /// (a design may list its values in any order).
    fn box_of(&self, design: &[(String, f64)]) -> Vec<Vec<(String, f64)>> {
        let tolerances: Vec<Option<f64>> = design
            .iter()
            .map(|(k, _)| {
                self.design
                    .variable
                    .iter()
                    .find(|v| v.key == *k)
                    .and_then(|v| v.tolerance)
            })
            .collect();
        box_points(design, &tolerances, self.design.tolerance_points)
    }

    /// The drop of `case` for a design whose box is `points`, labelled with its range point
    /// and box point.
    fn case_run(
        &self,
        design: &[(String, f64)],
        points: &[Vec<(String, f64)>],
        case: &Case,
    ) -> ScenarioResult {
        self.case_run_within(design, points, case, None)
    }

    /// [`Study::case_run`], the drop ended early once proven above `bound`.
    fn case_run_within(
        &self,
        design: &[(String, f64)],
        points: &[Vec<(String, f64)>],
        case: &Case,
        bound: Option<f64>,
    ) -> ScenarioResult {
        let mut scenario = self.range_scenario(&self.scenarios[case.scenario], &case.range);
        if self.design.toleranced() {
            scenario.label = format!(
                "{} | {}",
                scenario.label,
                point_text(design, &points[case.corner])
            );
        }
        self.cached_run_within(&points[case.corner], &scenario, bound)
    }

    /// Evaluates `design` over its tolerance box, every listed scenario and every range: the
    /// worst objective and the smallest margin of every drop, feasible only if every drop is.
    /// The per-scenario results are the worst drop of each quantity under each listed
    /// scenario, labelled with its range point and box point. A margin that cannot bind
    /// ([`Study::may_bind`]) is its worst coarse sample, not refined. An infeasible design
    /// stops at the first stage (centre, corners, refinement) that shows it: its objective
    /// and margins are then the worst of the drops run, bounds that the rest could only make
    /// worse.
    pub(in crate::study) fn evaluate_robust(&self, design: &[(String, f64)]) -> DesignEvaluation {
        self.summarise(design, &self.robust_drops(design))
    }

    /// Every drop of the robust evaluation of `design` ([`Study::evaluate_robust`]), each with
    /// its case, in a fixed order.
    pub(in crate::study) fn robust_drops(
        &self,
        design: &[(String, f64)],
    ) -> Vec<(Case, ScenarioResult)> {
        self.robust_drops_with(design, self)
    }

    /// [`Study::robust_drops`] with the coarse samples dropped by `coarse` (this study or its
    /// [`Study::screening`] twin) and the refinement by this study, from the full drop of each
    /// worst coarse sample: where the screen finds the same worst samples as the full drops,
    /// it refines to the same cases.
    pub(in crate::study) fn robust_drops_with(
        &self,
        design: &[(String, f64)],
        coarse_from: &Study,
    ) -> Vec<(Case, ScenarioResult)> {
        let screened = !std::ptr::eq(coarse_from, self);
        let points = self.box_of(design);
        let grid = coarse_grid(&self.ranges);
        let (boxes, samples) = (points.len(), grid.len());
        // The centre first, then the corners, then the refinement: once a drop breaks a hard
        // constraint the design is infeasible whatever the rest would show, and the rest is
        // not run.
        let grid = &grid;
        let stage = |corners: bool| -> Vec<Case> {
            (0..self.scenarios.len())
                .flat_map(|scenario| {
                    (0..boxes)
                        .filter(move |b| (*b > 0) == corners)
                        .flat_map(move |corner| {
                            grid.iter().map(move |range| Case {
                                scenario,
                                corner,
                                range: range.clone(),
                            })
                        })
                })
                .collect()
        };
        let run = |cases: Vec<Case>| -> Vec<(Case, ScenarioResult)> {
            cases
                .into_par_iter()
                .map(|case| {
                    let result = coarse_from.case_run(design, &points, &case);
                    (case, result)
                })
                .collect()
        };
        let holds = |drops: &[(Case, ScenarioResult)]| drops.iter().all(|(_, r)| r.value.feasible);
        let mut coarse = run(stage(false));
        if holds(&coarse) {
            coarse.extend(run(stage(true)));
        }
        debug_assert!(coarse.len() <= self.scenarios.len() * boxes * samples);
        if !holds(&coarse) || self.ranges.is_empty() {
            return coarse;
        }
        let mut jobs = Vec::new();
        for s in 0..self.scenarios.len() {
            for q in self.quantities() {
                let values: Vec<(&Case, f64)> = coarse
                    .iter()
                    .filter(|(c, _)| c.scenario == s)
                    .map(|(c, r)| (c, q.badness(r)))
                    .collect();
                let Some(&(worst, bad)) =
                    values
                        .iter()
                        .fold(None, |a: Option<&(&Case, f64)>, b| match a {
                            Some(a) if a.1 >= b.1 => Some(a),
                            _ => Some(b),
                        })
                else {
                    continue;
                };
                let best = values.iter().map(|(_, v)| *v).fold(f64::INFINITY, f64::min);
                if bad.is_finite() && best < bad && self.may_bind(q, bad, bad - best) {
                    jobs.push((worst.clone(), q));
                }
            }
        }
        let refined: Vec<Vec<(Case, ScenarioResult)>> = jobs
            .par_iter()
            .map(|(start, q)| {
                let mut drops = Vec::new();
                // From the cache unless the coarse sample was a screen's.
                let from = self.case_run(design, &points, start);
                let bad = q.badness(&from);
                if screened {
                    drops.push((start.clone(), from));
                }
                refine(&self.ranges, &start.range, bad, |p| {
                    let case = Case {
                        range: p.to_vec(),
                        ..start.clone()
                    };
                    let result = self.case_run(design, &points, &case);
                    let value = q.badness(&result);
                    drops.push((case, result));
                    value
                });
                drops
            })
            .collect();
        coarse.extend(refined.into_iter().flatten());
        coarse
    }

    /// Evaluates `design` at `cases` alone (an active set of the scenario generation,
    /// docs/robustness.md): the worst over those drops, as [`Study::evaluate_robust`] gives it
    /// over all of its own.
    ///
    /// With a `bound` (the objective of the best design found so far), branch and bound: the
    /// cases run in groups of [`CASE_GROUP`], the last cases added first (they decided the
    /// latest verification, so they are the likeliest to be the worst), each drop ending once
    /// its objective is proven above the bound, and no further group runs once one drop is
    /// above it: the design is then worse than the best, and its objective the worst of the
    /// drops run, a bound that the rest could only make worse. The groups are fixed, so the
    /// result does not depend on the number of threads.
    pub(in crate::study) fn evaluate_cases(
        &self,
        design: &[(String, f64)],
        cases: &[Case],
        bound: Option<f64>,
    ) -> DesignEvaluation {
        let points = self.box_of(design);
        let Some(bound) = bound.filter(|b| b.is_finite()) else {
            let drops: Vec<(Case, ScenarioResult)> = cases
                .par_iter()
                .map(|case| (case.clone(), self.case_run(design, &points, case)))
                .collect();
            return self.summarise(design, &drops);
        };
        let mut drops: Vec<(Case, ScenarioResult)> = Vec::with_capacity(cases.len());
        let order: Vec<&Case> = cases.iter().rev().collect();
        for group in order.chunks(CASE_GROUP) {
            let run: Vec<(Case, ScenarioResult)> = group
                .par_iter()
                .map(|case| {
                    let result = self.case_run_within(design, &points, case, Some(bound));
                    ((*case).clone(), result)
                })
                .collect();
            let lost = run.iter().any(|(_, r)| r.value.objective > bound);
            drops.extend(run);
            if lost {
                break;
            }
        }
        DesignEvaluation {
            cases_skipped: cases.len() - drops.len(),
            ..self.summarise(design, &drops)
        }
    }

    /// The worst of `drops` of `design`: the aggregate over every drop, and as per-scenario
    /// results the worst drop of each quantity under each listed scenario.
    pub(in crate::study) fn summarise(
        &self,
        design: &[(String, f64)],
        drops: &[(Case, ScenarioResult)],
    ) -> DesignEvaluation {
        let values: Vec<ObjectiveValue> = drops.iter().map(|(_, r)| r.value.clone()).collect();
        let mut per_scenario: Vec<ScenarioResult> = Vec::new();
        for s in 0..self.scenarios.len() {
            for q in self.quantities() {
                let listed = drops.iter().filter(|(c, _)| c.scenario == s);
                if let Some((_, r)) = worst_of(listed, |r| q.badness(r)) {
                    if !per_scenario.iter().any(|p| p.scenario == r.scenario) {
                        per_scenario.push(r.clone());
                    }
                }
            }
        }
        DesignEvaluation {
            design: design.iter().cloned().collect(),
            value: aggregate(Aggregate::Worst, &[], &values),
            simulations: drops.len(),
            drops_ended_early: drops
                .iter()
                .filter(|(_, r)| r.metrics.as_ref().is_some_and(|m| m.early_stop.is_some()))
                .count(),
            cases_skipped: 0,
            per_scenario,
        }
    }
}

/// One drop of a robust evaluation, relative to its design: a listed scenario, a point of the
/// tolerance box (0 the centre) and a point of the ranges (one value per range, in order).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// Index of the listed scenario.
    pub scenario: usize,
    /// Index of the box point ([`box_points`]' order).
    pub corner: usize,
    /// The ranges' values, in the keys' units.
    pub range: Vec<f64>,
}

/// The first of `drops` with the largest `badness` (ties keep the first).
pub(in crate::study) fn worst_of<'a>(
    drops: impl Iterator<Item = &'a (Case, ScenarioResult)>,
    badness: impl Fn(&ScenarioResult) -> f64,
) -> Option<&'a (Case, ScenarioResult)> {
    drops.fold(None, |a, d| match a {
        Some(a) if badness(&a.1) >= badness(&d.1) => Some(a),
        _ => Some(d),
    })
}
