//! The [`Study`]: a problem file read as a design study, validated, with the hashes and
//! results paths that tie results files to it.

use std::path::{Path, PathBuf};

use super::design::DesignSpace;
use super::scenarios::{self, Aggregate, ScenarioSpec};
use crate::hash::content_hash;
use crate::objective::ObjectiveSpec;
use crate::problem::{Problem, ProblemDoc, Scenario, STUDY_SECTIONS};
use crate::sweep::{Scale, SweepSpec};
use crate::{Error, Result};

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
    pub results_dir: PathBuf,
}

impl Study {
    /// Reads the study sections of `doc` and validates them against the problem.
    pub fn from_doc(doc: ProblemDoc) -> Result<Study> {
        let base = doc.resolve()?;
        let objective = ObjectiveSpec::from_doc(&doc)?;
        let design: DesignSpace = doc.deserialize_part("design")?;
        let spec: ScenarioSpec = doc.deserialize_part("scenarios")?;
        let scenarios = scenarios::expand(&doc, &spec)?;
        let weights = scenarios::weights(&doc, &spec, scenarios.len())?;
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
                Error::invalid(doc.origin(), at(field), value, allowed)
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
        if STUDY_SECTIONS.contains(&section) {
            return Err(Error::invalid(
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

    /// Where results of this study go by default: `<results_dir>/<stem>-<hash>.<kind>`, the
    /// hash tying the file to everything its numbers depend on.
    pub fn results_path(&self, hash: &str, kind: &str) -> PathBuf {
        let stem = Path::new(self.doc.origin())
            .file_stem()
            .map_or_else(|| "problem".into(), |s| s.to_string_lossy().into_owned());
        self.results_dir.join(format!("{stem}-{hash}.{kind}"))
    }
}

/// Creates the directory a results file goes in.
pub(super) fn create_parent(path: &Path) -> Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|source| Error::Io {
                path: dir.to_path_buf(),
                source,
            })
        }
        _ => Ok(()),
    }
}
