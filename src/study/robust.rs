//! A design evaluated robustly: at every point of its tolerance box, under every listed
//! scenario, over every scenario range, the ranges sampled coarsely and then refined around
//! the worst sample of the peak force and of each constraint margin (docs/robustness.md).
//! Every drop is simulated once, whichever design or analysis asks for it.

use std::collections::HashMap;
use std::sync::Mutex;

use rayon::prelude::*;

use super::evaluate::{DesignEvaluation, ScenarioResult};
use super::range::{coarse_grid, refine, REFINE_PASSES, REFINE_TOLERANCE};
use super::scenarios::{aggregate, Aggregate};
use super::tolerance::{box_points, point_text};
use super::Study;
use crate::hash::content_hash;
use crate::objective::{Mode, ObjectiveValue};
use crate::problem::{compact_number, Scenario};

/// Drops already simulated, keyed by the hash of their exact problem: a box point two
/// designs share, or a sample a later analysis asks for again, is simulated once.
#[derive(Debug, Default)]
pub struct DropCache {
    drops: Mutex<HashMap<String, ScenarioResult>>,
}

impl DropCache {
    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<String, ScenarioResult>> {
        // A panic elsewhere cannot leave a half-written entry: inserts are whole.
        self.drops.lock().unwrap_or_else(|e| e.into_inner())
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

    /// Every listed scenario at every combination of the ranges' ends (a periodic range's one
    /// end, its max being its min again): with the problem's monotone cross-key rules, these
    /// bound every point a robust evaluation may run.
    pub(super) fn bounding_scenarios(&self) -> Vec<Scenario> {
        let ends: Vec<Vec<f64>> = self.ranges.iter().fold(vec![Vec::new()], |acc, axis| {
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
        });
        self.scenarios
            .iter()
            .flat_map(|s| ends.iter().map(move |e| self.range_scenario(s, e)))
            .collect()
    }

    /// Most drops one robust design evaluation may run: every box point under every listed
    /// scenario at every coarse sample, and a refinement per quantity per listed scenario.
    pub fn drops_per_design(&self) -> usize {
        if !self.is_robust() {
            return self.scenarios.len();
        }
        let design: Vec<(String, f64)> = self
            .design
            .variable
            .iter()
            .map(|v| (v.key.clone(), 1.0))
            .collect();
        let boxes = box_points(
            &design,
            &self.design.tolerances(),
            self.design.tolerance_points,
        )
        .len();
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
        let Ok(problem) = self.problem(assignments, scenario) else {
            return self.run(assignments, scenario);
        };
        let key = content_hash(&problem);
        if let Some(hit) = self.drops.lock().get(&key) {
            return ScenarioResult {
                scenario: scenario.label.clone(),
                ..hit.clone()
            };
        }
        let result = self.run(assignments, scenario);
        self.drops.lock().insert(key, result.clone());
        result
    }

    /// Evaluates `design` over its tolerance box, every listed scenario and every range: the
    /// worst objective and the smallest margin of every drop, feasible only if every drop is.
    /// The per-scenario results are the worst drop of each quantity under each listed
    /// scenario, labelled with its range point and box point. A margin that cannot bind
    /// ([`Study::may_bind`]) is its worst coarse sample, not refined. An infeasible design
    /// stops at the first stage (centre, corners, refinement) that shows it: its objective
    /// and margins are then the worst of the drops run, bounds that the rest could only make
    /// worse.
    pub(super) fn evaluate_robust(&self, design: &[(String, f64)]) -> DesignEvaluation {
        // By key: a design may list its values in any order.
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
        let points = box_points(design, &tolerances, self.design.tolerance_points);
        let grid = coarse_grid(&self.ranges);
        let at = |s: usize, b: usize, range_point: &[f64]| {
            let mut scenario = self.range_scenario(&self.scenarios[s], range_point);
            if self.design.toleranced() {
                scenario.label = format!("{} | {}", scenario.label, point_text(design, &points[b]));
            }
            self.cached_run(&points[b], &scenario)
        };
        let (boxes, samples) = (points.len(), grid.len());
        // The centre first, then the corners, then the refinement: once a drop breaks a hard
        // constraint the design is infeasible whatever the rest would show, and the rest is
        // not run.
        let stage = |corners: bool| -> Vec<(usize, usize, usize)> {
            (0..self.scenarios.len())
                .flat_map(|s| {
                    (0..boxes)
                        .filter(move |b| (*b > 0) == corners)
                        .flat_map(move |b| (0..samples).map(move |g| (s, b, g)))
                })
                .collect()
        };
        let run = |tasks: &[(usize, usize, usize)]| -> Vec<ScenarioResult> {
            tasks
                .par_iter()
                .map(|&(s, b, g)| at(s, b, &grid[g]))
                .collect()
        };
        let mut tasks = stage(false);
        let mut coarse = run(&tasks);
        let holds = |results: &[ScenarioResult]| results.iter().all(|r| r.value.feasible);
        if holds(&coarse) {
            let corners = stage(true);
            coarse.extend(run(&corners));
            tasks.extend(corners);
        }
        let refining = holds(&coarse);
        let quantities = self.quantities();
        let mut jobs = Vec::new();
        for s in 0..self.scenarios.len() {
            for &q in &quantities {
                let values: Vec<(usize, f64)> = tasks
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| t.0 == s)
                    .map(|(i, _)| (i, q.badness(&coarse[i])))
                    .collect();
                let (worst, bad) = values.iter().copied().fold((0, f64::NEG_INFINITY), |a, b| {
                    if b.1 > a.1 {
                        b
                    } else {
                        a
                    }
                });
                let best = values.iter().map(|(_, v)| *v).fold(f64::INFINITY, f64::min);
                if refining
                    && !self.ranges.is_empty()
                    && bad.is_finite()
                    && best < bad
                    && self.may_bind(q, bad, bad - best)
                {
                    jobs.push((tasks[worst], q, bad));
                }
            }
        }
        let refined: Vec<Vec<(usize, ScenarioResult)>> = jobs
            .par_iter()
            .map(|&((s, b, g), q, bad)| {
                let mut drops = Vec::new();
                refine(&self.ranges, &grid[g], bad, |p| {
                    let result = at(s, b, p);
                    let value = q.badness(&result);
                    drops.push((s, result));
                    value
                });
                drops
            })
            .collect();
        let all: Vec<(usize, ScenarioResult)> = tasks
            .iter()
            .map(|t| t.0)
            .zip(coarse)
            .chain(refined.into_iter().flatten())
            .collect();
        let values: Vec<ObjectiveValue> = all.iter().map(|(_, r)| r.value.clone()).collect();
        let mut per_scenario: Vec<ScenarioResult> = Vec::new();
        for s in 0..self.scenarios.len() {
            for &q in &quantities {
                let worst = all.iter().filter(|(i, _)| *i == s).map(|(_, r)| r).fold(
                    None::<&ScenarioResult>,
                    |a, r| match a {
                        Some(a) if q.badness(a) >= q.badness(r) => Some(a),
                        _ => Some(r),
                    },
                );
                if let Some(r) = worst {
                    if !per_scenario.iter().any(|p| p.scenario == r.scenario) {
                        per_scenario.push(r.clone());
                    }
                }
            }
        }
        DesignEvaluation {
            design: design.iter().cloned().collect(),
            value: aggregate(Aggregate::Worst, &[], &values),
            simulations: all.len(),
            per_scenario,
        }
    }
}
