//! The design study of a problem file: the design space (`[design]`), the robustness
//! scenarios (`[scenarios]`) and the evaluation of one design over all of them.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::hash::content_hash;
use crate::metrics::Metrics;
use crate::objective::{ObjectiveSpec, ObjectiveValue};
use crate::problem::{Problem, ProblemDoc};
use crate::simulation::simulate;
use crate::sweep::{Scale, Scenario, SweepSpec};
use crate::Result;

/// One design variable: a numeric problem key searched between bounds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// The problem key, e.g. `buffer.stiffness_n_per_m`.
    pub key: String,
    /// Lower bound, in the key's unit.
    pub min: f64,
    /// Upper bound, in the key's unit.
    pub max: f64,
    /// Search scale; default log for keys ending in `stiffness_n_per_m`, linear otherwise.
    pub scale: Option<Scale>,
}

impl Variable {
    /// The scale the search uses.
    pub fn scale(&self) -> Scale {
        self.scale
            .unwrap_or(if self.key.ends_with("stiffness_n_per_m") {
                Scale::Log
            } else {
                Scale::Linear
            })
    }

    /// The value at unit coordinate `u` in [0, 1].
    pub fn from_unit(&self, u: f64) -> f64 {
        match self.scale() {
            Scale::Linear => self.min + (self.max - self.min) * u,
            Scale::Log => 10f64.powf(self.min.log10() + (self.max.log10() - self.min.log10()) * u),
        }
    }

    /// The unit coordinate of `value`.
    pub fn to_unit(&self, value: f64) -> f64 {
        match self.scale() {
            Scale::Linear => (value - self.min) / (self.max - self.min),
            Scale::Log => {
                (value.log10() - self.min.log10()) / (self.max.log10() - self.min.log10())
            }
        }
    }
}

/// The `[design]` section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpace {
    /// The variables, in the order of the optimiser's coordinates.
    #[serde(default)]
    pub variable: Vec<Variable>,
}

impl DesignSpace {
    /// The design values at unit coordinates `u`, by key.
    pub fn point(&self, u: &[f64]) -> Vec<(String, f64)> {
        self.variable
            .iter()
            .zip(u)
            .map(|(v, &u)| (v.key.clone(), v.from_unit(u)))
            .collect()
    }
}

/// How a design's scenarios combine into one objective.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregate {
    /// The worst scenario decides: the design must be safe at every one.
    #[default]
    Worst,
    /// The mean over scenarios.
    Mean,
    /// The mean weighted by `scenarios.weights`.
    Weighted,
}

/// How several varied quantities combine into scenarios.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    /// Every combination of the lists.
    #[default]
    Product,
    /// The lists side by side (all of one length): scenario `i` takes entry `i` of each.
    Zip,
}

/// The `[scenarios]` section: the conditions every design must survive.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Problem key -> the values it takes, e.g. `"rotor.speed_rpm" = [20000, 30000]`.
    #[serde(default)]
    pub vary: BTreeMap<String, Vec<f64>>,
    /// How several lists combine.
    #[serde(default)]
    pub combine: Combine,
    /// How the scenarios' objectives combine.
    #[serde(default)]
    pub aggregate: Aggregate,
    /// Weights of the scenarios (with `aggregate = "weighted"`), in scenario order.
    pub weights: Option<Vec<f64>>,
}

/// A problem file read as a design study: the machine, the objective, the design space,
/// the scenarios and (if present) the sweep grid, all validated.
#[derive(Debug, Clone)]
pub struct Study {
    /// The problem as written, to apply design values and scenarios to.
    pub doc: ProblemDoc,
    /// The problem as written, resolved.
    pub base: Problem,
    /// The objective.
    pub objective: ObjectiveSpec,
    /// The design space.
    pub design: DesignSpace,
    /// The scenarios, in order.
    pub scenarios: Vec<Scenario>,
    /// How scenarios combine.
    pub aggregate: Aggregate,
    /// Normalised scenario weights (equal unless weighted).
    pub weights: Vec<f64>,
    /// The sweep grid, when the file has one.
    pub sweep: Option<SweepSpec>,
    /// Where results files go unless named (`results`, relative to the working directory).
    pub results_dir: std::path::PathBuf,
}

/// One drop of a design under a scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioResult {
    /// The scenario's label.
    pub scenario: String,
    /// The drop's metrics (absent when the simulation failed).
    pub metrics: Option<Metrics>,
    /// Why the simulation failed.
    pub failure: Option<String>,
    /// The objective of this drop alone.
    pub value: ObjectiveValue,
}

/// A design evaluated over every scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DesignEvaluation {
    /// Design values by key (SI).
    pub design: BTreeMap<String, f64>,
    /// The aggregate objective, components and constraint margins (worst over scenarios).
    pub value: ObjectiveValue,
    /// Each scenario's drop.
    pub per_scenario: Vec<ScenarioResult>,
    /// Drops simulated.
    pub simulations: usize,
}

impl Study {
    /// Reads the study sections of `doc` and validates them against the problem.
    pub fn from_doc(doc: ProblemDoc) -> Result<Study> {
        let base = doc.resolve()?;
        let objective = ObjectiveSpec::from_doc(&doc)?;
        let design: DesignSpace = doc.deserialize_part("design")?;
        let spec: ScenarioSpec = doc.deserialize_part("scenarios")?;
        let scenarios = scenarios(&doc, &spec)?;
        let weights = weights(&doc, &spec, scenarios.len())?;
        let sweep = match doc.table().get("sweep") {
            Some(_) => {
                let sweep: SweepSpec = doc.deserialize_part("sweep")?;
                sweep.validate(doc.origin())?;
                Some(sweep)
            }
            None => None,
        };
        let study = Study {
            base,
            objective,
            design,
            scenarios,
            aggregate: spec.aggregate,
            weights,
            sweep,
            doc,
            results_dir: "results".into(),
        };
        study.check_design()?;
        if let Some(sweep) = &study.sweep {
            for (i, axis) in sweep.axis.iter().enumerate() {
                study.check_key(&format!("sweep.axis[{i}].key"), &axis.key, axis.min)?;
            }
        }
        for scenario in &study.scenarios {
            let mut doc = study.doc.clone();
            for (key, value) in &scenario.overrides {
                let origin = format!("{}, scenarios.vary", study.doc.origin());
                doc.set_f64(key, *value, &origin)?;
            }
            doc.resolve()?;
        }
        Ok(study)
    }

    fn check_design(&self) -> Result<()> {
        let doc = &self.doc;
        if self.design.variable.is_empty() {
            return Err(doc.invalid(
                "design.variable",
                "at least one [[design.variable]] with key, min and max",
            ));
        }
        for (i, v) in self.design.variable.iter().enumerate() {
            let at = |field: &str| format!("design.variable[{i}].{field}");
            let bad = |field: &str, value: String, allowed: &str| {
                crate::Error::invalid(doc.origin(), at(field), value, allowed)
            };
            if !v.min.is_finite() || !v.max.is_finite() || v.min >= v.max {
                return Err(bad(
                    "min",
                    format!("{} (max {})", v.min, v.max),
                    "finite bounds with min < max",
                ));
            }
            if v.scale() == Scale::Log && v.min <= 0.0 {
                return Err(bad(
                    "min",
                    v.min.to_string(),
                    "a log-scale variable needs min > 0",
                ));
            }
            if self.design.variable[..i].iter().any(|o| o.key == v.key) {
                return Err(bad(
                    "key",
                    v.key.clone(),
                    "a key not already a design variable",
                ));
            }
            self.check_key(&at("key"), &v.key, v.min)?;
            self.check_key(&at("key"), &v.key, v.max)?;
        }
        Ok(())
    }

    /// Checks that `key` is a numeric problem key and that `value` is valid for it.
    fn check_key(&self, field: &str, key: &str, value: f64) -> Result<()> {
        let section = key.split('.').next().unwrap_or_default();
        if crate::problem::STUDY_SECTIONS.contains(&section) {
            return Err(crate::Error::invalid(
                self.doc.origin(),
                field,
                key,
                "a numeric key of the machine or the run, e.g. buffer.stiffness_n_per_m",
            ));
        }
        let mut doc = self.doc.clone();
        doc.set_f64(key, value, &format!("{} ({field})", self.doc.origin()))?;
        doc.resolve().map(|_| ())
    }

    /// The problem with `assignments` (design values) under `scenario`.
    pub fn problem(&self, assignments: &[(String, f64)], scenario: &Scenario) -> Result<Problem> {
        self.doc_at(assignments, scenario)?.resolve()
    }

    /// The problem as written with `assignments` under `scenario`, not yet resolved, for
    /// callers that change more keys first.
    pub fn doc_at(&self, assignments: &[(String, f64)], scenario: &Scenario) -> Result<ProblemDoc> {
        let mut doc = self.doc.clone();
        for (key, value) in &scenario.overrides {
            doc.set_f64(
                key,
                *value,
                &format!("{}, scenario `{}`", self.doc.origin(), scenario.label),
            )?;
        }
        for (key, value) in assignments {
            doc.set_f64(key, *value, &format!("{}, design point", self.doc.origin()))?;
        }
        Ok(doc)
    }

    /// Simulates one drop of a design under one scenario and scores it; a failure becomes the
    /// failure penalty with its reason.
    pub fn run(&self, assignments: &[(String, f64)], scenario: &Scenario) -> ScenarioResult {
        let outcome = self
            .problem(assignments, scenario)
            .and_then(|p| simulate(&p, false).map(|r| (p, r.metrics)));
        match outcome {
            Ok((problem, metrics)) => ScenarioResult {
                scenario: scenario.label.clone(),
                value: self.objective.evaluate(&problem, &metrics),
                metrics: Some(metrics),
                failure: None,
            },
            Err(e) => ScenarioResult {
                scenario: scenario.label.clone(),
                metrics: None,
                failure: Some(e.to_string()),
                value: self.objective.failure(),
            },
        }
    }

    /// Evaluates a design (values by key) over every scenario, in parallel, and aggregates.
    pub fn evaluate(&self, design: &[(String, f64)]) -> DesignEvaluation {
        let per_scenario: Vec<ScenarioResult> = self
            .scenarios
            .par_iter()
            .map(|s| self.run(design, s))
            .collect();
        let value = self.aggregate(&per_scenario);
        DesignEvaluation {
            design: design.iter().cloned().collect(),
            value,
            simulations: per_scenario.len(),
            per_scenario,
        }
    }

    /// Combines the scenarios' objectives: worst, mean or weighted for the objective and its
    /// components; constraint margins are always the worst (smallest); feasible only if
    /// feasible everywhere.
    pub fn aggregate(&self, results: &[ScenarioResult]) -> ObjectiveValue {
        let combine = |values: &[f64]| match self.aggregate {
            Aggregate::Worst => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Aggregate::Mean | Aggregate::Weighted => {
                values.iter().zip(&self.weights).map(|(v, w)| v * w).sum()
            }
        };
        let objectives: Vec<f64> = results.iter().map(|r| r.value.objective).collect();
        let mut names: Vec<&String> = results
            .iter()
            .flat_map(|r| r.value.components.keys())
            .collect();
        names.sort();
        names.dedup();
        let components = names
            .into_iter()
            .map(|name| {
                let values: Vec<f64> = results
                    .iter()
                    .map(|r| r.value.components.get(name).copied().unwrap_or(0.0))
                    .collect();
                (name.clone(), combine(&values))
            })
            .collect();
        let mut constraints: BTreeMap<String, f64> = BTreeMap::new();
        for r in results {
            for (name, &margin) in &r.value.constraints {
                let entry = constraints.entry(name.clone()).or_insert(margin);
                *entry = entry.min(margin);
            }
        }
        ObjectiveValue {
            objective: combine(&objectives),
            components,
            constraints,
            feasible: results.iter().all(|r| r.value.feasible),
        }
    }

    /// Hash of everything a sweep's results depend on: the machine, the scenarios, the grid.
    pub fn sweep_hash(&self) -> String {
        let table = self.doc.table();
        content_hash(&(&self.base, table.get("scenarios"), table.get("sweep")))
    }

    /// Hash of everything an optimisation's evaluations depend on: the machine, the scenarios,
    /// the objective and the design space.
    pub fn design_hash(&self) -> String {
        let table = self.doc.table();
        content_hash(&(
            &self.base,
            table.get("scenarios"),
            table.get("objective"),
            table.get("design"),
        ))
    }
}

fn scenarios(doc: &ProblemDoc, spec: &ScenarioSpec) -> Result<Vec<Scenario>> {
    if spec.vary.is_empty() {
        return Ok(vec![Scenario::nominal()]);
    }
    for (key, values) in &spec.vary {
        if values.is_empty() {
            return Err(crate::Error::invalid(
                doc.origin(),
                format!("scenarios.vary.{key}"),
                "[]",
                "a non-empty list of values",
            ));
        }
    }
    let lists: Vec<(&String, &Vec<f64>)> = spec.vary.iter().collect();
    let combos: Vec<Vec<(String, f64)>> = match spec.combine {
        Combine::Product => lists.iter().fold(vec![Vec::new()], |acc, (key, values)| {
            acc.iter()
                .flat_map(|prefix| {
                    values.iter().map(move |v| {
                        let mut next = prefix.clone();
                        next.push(((*key).clone(), *v));
                        next
                    })
                })
                .collect()
        }),
        Combine::Zip => {
            let n = lists[0].1.len();
            if let Some((key, values)) = lists.iter().find(|(_, v)| v.len() != n) {
                return Err(crate::Error::invalid(
                    doc.origin(),
                    format!("scenarios.vary.{key}"),
                    format!("{} values", values.len()),
                    format!("{n} values, as many as the other lists (combine = \"zip\")"),
                ));
            }
            (0..n)
                .map(|i| lists.iter().map(|(k, v)| ((*k).clone(), v[i])).collect())
                .collect()
        }
    };
    Ok(combos
        .into_iter()
        .map(|overrides| Scenario {
            label: overrides
                .iter()
                .map(|(k, v)| format!("{k}={v}"))
                .collect::<Vec<_>>()
                .join(" "),
            overrides,
        })
        .collect())
}

fn weights(doc: &ProblemDoc, spec: &ScenarioSpec, count: usize) -> Result<Vec<f64>> {
    match (spec.aggregate, &spec.weights) {
        (Aggregate::Weighted, Some(w)) => {
            if w.len() != count
                || w.iter().any(|x| !x.is_finite() || *x < 0.0)
                || w.iter().sum::<f64>() <= 0.0
            {
                return Err(doc.invalid(
                    "scenarios.weights",
                    format!("{count} finite weights >= 0 (one per scenario), not all zero"),
                ));
            }
            let total: f64 = w.iter().sum();
            Ok(w.iter().map(|x| x / total).collect())
        }
        (Aggregate::Weighted, None) => Err(doc.invalid(
            "scenarios.weights",
            "aggregate = \"weighted\" needs a weight per scenario",
        )),
        (_, Some(_)) => Err(doc.invalid(
            "scenarios.weights",
            "weights are used only with aggregate = \"weighted\"",
        )),
        (_, None) => Ok(vec![1.0 / count as f64; count]),
    }
}
