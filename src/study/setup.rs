//! The [`Study`]: a problem file read as a design study, validated, with the hashes and
//! results paths that tie results files to it.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::command::{refuse_unread_overrides, Command};
use super::design::DesignSpace;
use super::robust::cases::DropCache;
use super::robust::range::{self, RangeAxis};
use super::robust::tolerance::MAX_TOLERANCED;
use super::scenarios::{self, Aggregate, ScenarioSpec};
use crate::hash::content_hash;
use crate::measure::check_levitation;
use crate::objective::ObjectiveSpec;
use crate::problem::{
    compact_number, ignored_by, is_machine_key, Problem, ProblemDoc, Scenario, MACHINE_SECTIONS,
};
use crate::sweep::{Case, Scale, SweepSpec};
use crate::{Error, Result};

/// Sweeps up to this many cases have every case checked before they run: 3.5 s of one core
/// at most, against the hours such a sweep simulates.
const EXHAUSTIVE_CASES: usize = 100_000;

/// Design variables up to which every corner of the design box is checked (1024 corners).
const CORNER_VARIABLES: usize = 10;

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
    /// The listed scenarios, in order (from `[scenarios.vary]` lists; one when none).
    pub scenarios: Vec<Scenario>,
    /// The continuous ranges of `[scenarios.vary]`, every listed scenario run over all of
    /// them.
    pub ranges: Vec<RangeAxis>,
    /// Drops already simulated by robust evaluations, by the hash of their problem.
    pub drops: Arc<DropCache>,
    /// This study is another's nominal twin ([`Study::nominal`]): its results files differ.
    pub nominal_twin: bool,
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
    /// Reads `doc` as the study `command` runs: refuses first an override of a section the
    /// command does not read, which would be ignored ([`refuse_unread_overrides`]).
    pub fn for_command(doc: ProblemDoc, command: Command) -> Result<Study> {
        refuse_unread_overrides(&doc, command)?;
        Study::from_doc(doc)
    }

    /// Reads the study sections of `doc` and validates them against the problem.
    pub fn from_doc(doc: ProblemDoc) -> Result<Study> {
        let base = doc.resolve()?;
        check_levitation(&base, &doc)?;
        let objective = ObjectiveSpec::from_doc(&doc)?;
        let design: DesignSpace = doc.deserialize_part("design")?;
        let spec: ScenarioSpec = doc.deserialize_part("scenarios")?;
        let scenarios = scenarios::expand(&doc, &spec)?;
        let weights = scenarios::weights(&doc, &spec, scenarios.len())?;
        let ranges = range::axes(
            &doc,
            &spec.vary,
            &base,
            scenarios.len(),
            scenarios::MAX_SCENARIOS,
        )?;
        let sweep = match doc.table().get("sweep") {
            Some(_) => {
                let sweep: SweepSpec = doc.deserialize_part("sweep")?;
                // Each refusal is named at its own axis's line, not the first axis's.
                sweep
                    .validate(doc.origin())
                    .map_err(|e| e.amend_invalid(|origin, key, _| *origin = doc.origin_of(key)))?;
                Some(sweep)
            }
            None => None,
        };
        let study = Study {
            base,
            objective,
            design,
            scenarios,
            ranges,
            drops: Arc::default(),
            nominal_twin: false,
            aggregate: spec.aggregate,
            weights,
            sweep,
            doc,
            results_dir: "results".into(),
        };
        study.refuse_idle_keys(&spec)?;
        study.check_design()?;
        study.check_robust()?;
        if let Some(sweep) = &study.sweep {
            sweep.check_size(&study.doc.origin_of("sweep.axis"), study.scenarios.len())?;
            for (i, axis) in sweep.axis.iter().enumerate() {
                for bound in [axis.min, axis.max] {
                    study.check_key(&format!("sweep.axis[{i}].key"), &axis.key, bound)?;
                }
                study.check_count_axis(i, axis)?;
            }
        }
        study.check_scenario_keys(&spec)?;
        for scenario in &study.scenarios {
            let mut doc = study.doc.clone();
            for (key, value) in &scenario.overrides {
                let entry = format!("scenarios.vary.{key}");
                let origin = match study.doc.origin_of(&entry) {
                    // Named in the file: which entry set the value.
                    file if file == study.doc.origin() => format!("{file}, scenarios.vary"),
                    option => format!("{option} ({entry})"),
                };
                doc.set_f64(key, *value, &origin)?;
            }
            check_levitation(&doc.resolve()?, &doc)?;
        }
        // After each scenario alone, so that a bad scenario value is blamed on itself.
        study.check_design_corners()?;
        Ok(study)
    }

    /// Refuses overrides, design variables, sweep axes and scenario keys that change nothing
    /// of this machine ([`ignored_by`]).
    fn refuse_idle_keys(&self, spec: &ScenarioSpec) -> Result<()> {
        self.doc.refuse_idle_overrides(&self.base)?;
        let design = self.design.variable.iter().enumerate();
        let design = design.map(|(i, v)| (format!("design.variable[{i}].key"), v.key.as_str()));
        let axes = self.sweep.iter().flat_map(|s| s.axis.iter().enumerate());
        let axes = axes.map(|(i, a)| (format!("sweep.axis[{i}].key"), a.key.as_str()));
        let varied = spec
            .vary
            .keys()
            .map(|k| (format!("scenarios.vary.{k}"), k.as_str()));
        match design
            .chain(axes)
            .chain(varied)
            .find_map(|(field, key)| ignored_by(&self.base, key).map(|why| (field, key, why)))
        {
            Some((field, key, why)) => Err(Error::invalid(
                self.doc.origin_of(&field),
                field,
                key.to_string(),
                why,
            )),
            None => Ok(()),
        }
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
                Error::invalid(doc.origin_of(&at(field)), at(field), value, allowed)
            };
            if !v.min.is_finite() || !v.max.is_finite() || v.min >= v.max {
                return Err(bad(
                    "min",
                    format!("{} (max {})", compact_number(v.min), compact_number(v.max)),
                    "finite bounds with min < max",
                ));
            }
            if v.scale() == Scale::Log && v.min <= 0.0 {
                return Err(bad(
                    "min",
                    compact_number(v.min),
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
            self.doc
                .check_continuous(&at("key"), &v.key, &v.key, "a design variable")?;
            self.check_key(&at("key"), &v.key, v.min)?;
            self.check_key(&at("key"), &v.key, v.max)?;
        }
        Ok(())
    }

    /// Checks the tolerances and that a robust study takes the worst over its points.
    fn check_robust(&self) -> Result<()> {
        let doc = &self.doc;
        let mut toleranced = 0;
        for (i, v) in self.design.variable.iter().enumerate() {
            let Some(t) = v.tolerance else { continue };
            toleranced += 1;
            if !(t.is_finite() && t > 0.0 && t < 1.0) {
                let key = format!("design.variable[{i}].tolerance");
                return Err(Error::invalid(
                    doc.origin_of(&key),
                    key,
                    compact_number(t),
                    "a relative tolerance in (0, 1): 0.2 means the built value lies within \
                     ±20 % of the design",
                ));
            }
        }
        if toleranced > MAX_TOLERANCED {
            return Err(doc.invalid(
                "design.variable",
                format!(
                    "at most {MAX_TOLERANCED} variables with a tolerance: {toleranced} make a box \
                     of 2^{toleranced} corners"
                ),
            ));
        }
        if self.is_robust() && self.aggregate != Aggregate::Worst {
            return Err(doc.invalid(
                "scenarios.aggregate",
                "\"worst\" when a [scenarios.vary] key is a range or a design variable has a \
                     tolerance: a range and a tolerance box have no weights, only a worst point",
            ));
        }
        Ok(())
    }

    /// Refuses a scenario key that a design variable or a sweep axis also sets, and an option
    /// (`--set`, `--kf`, ...) of a key that any of them sets: a case would take two values for
    /// it, and one would silently win.
    fn check_scenario_keys(&self, spec: &ScenarioSpec) -> Result<()> {
        let axes = self.sweep.iter().flat_map(|s| &s.axis);
        let setters: Vec<(String, &String)> = self
            .design
            .variable
            .iter()
            .enumerate()
            .map(|(i, v)| (format!("design.variable[{i}]"), &v.key))
            .chain(
                axes.enumerate()
                    .map(|(i, a)| (format!("sweep.axis[{i}]"), &a.key)),
            )
            .collect();
        let scenario_keys = spec.vary.keys().map(|k| (format!("scenarios.vary.{k}"), k));
        let every_setter = setters.iter().cloned().chain(scenario_keys);
        for (setter, key) in every_setter {
            if let Some((_, option)) = self.doc.overridden().find(|(k, _)| *k == key.as_str()) {
                return Err(Error::invalid(
                    option,
                    key,
                    self.doc.value_text(key),
                    format!(
                        "a key that no design variable, sweep axis or scenario sets: {setter} \
                         in {} sets `{key}` for every case, so this value would be ignored; \
                         change that entry instead",
                        self.doc.origin()
                    ),
                ));
            }
        }
        for (setter, key) in setters {
            if let Some(varied) = spec.vary.get(key) {
                return Err(Error::invalid(
                    self.doc.origin(),
                    format!("scenarios.vary.{key}"),
                    varied.text(),
                    format!(
                        "a key that no design variable or sweep axis sets: {setter} sets \
                         `{key}` too, and a case cannot take two values for it; vary it in one \
                         place only"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Checks the cases a sweep would run (`cases`, from [`crate::sweep::SweepSpec::cases`])
    /// against the problem's rules before any is simulated; the error names the first bad case.
    ///
    /// Up to [`EXHAUSTIVE_CASES`] every case is checked (about 35 us each). Beyond, only the
    /// cases with at most one axis off its ends: every corner and every axis value, under
    /// every scenario. The cross-key rules compare keys monotonically, so these bound the rest.
    pub fn check_cases(&self, cases: &[Case]) -> Result<()> {
        use rayon::prelude::*;
        let axes = self.sweep.iter().flat_map(|s| &s.axis);
        let ends: Vec<(f64, f64)> = axes.map(|a| (a.min, a.max)).collect();
        let bounding = |case: &&Case| {
            let inner = case.values.iter().zip(&ends);
            inner
                .filter(|((_, v), (lo, hi))| v != lo && v != hi)
                .count()
                <= 1
        };
        let checked: Vec<&Case> = if cases.len() <= EXHAUSTIVE_CASES {
            cases.iter().collect()
        } else {
            cases.iter().filter(bounding).collect()
        };
        let first_bad = checked.par_iter().find_map_first(|case| {
            let scenario = self.scenario(&case.scenario);
            self.check_point(
                &case.values,
                scenario,
                &format!("[sweep] {case}"),
                "[sweep] axes",
            )
            .err()
        });
        first_bad.map_or(Ok(()), Err)
    }

    /// Checks every corner of the design box under every scenario (the two extreme corners
    /// only beyond [`CORNER_VARIABLES`] variables): the problem's cross-key rules compare keys
    /// monotonically, so a box whose corners are valid problems holds no invalid design.
    fn check_design_corners(&self) -> Result<()> {
        let bounds: Vec<(String, f64, f64)> = self
            .design
            .variable
            .iter()
            .map(|v| {
                // A built design may lie up to its tolerance beyond the bounds.
                let t = v.tolerance.unwrap_or(0.0);
                (v.key.clone(), v.min * (1.0 - t), v.max * (1.0 + t))
            })
            .collect();
        let scenarios = self.bounding_scenarios();
        self.check_box_corners(&bounds, &[], &scenarios, "design", "[design] bounds")
    }

    /// Checks every corner of a box of keys, `(key, low, high)`, with the `fixed` values beside
    /// it, under each of `scenarios` (the two extreme corners only beyond
    /// [`CORNER_VARIABLES`] keys); a bad one is named `<what> corner (...)` and the message asks
    /// to narrow `narrow`.
    pub(super) fn check_box_corners(
        &self,
        bounds: &[(String, f64, f64)],
        fixed: &[(String, f64)],
        scenarios: &[Scenario],
        what: &str,
        narrow: &str,
    ) -> Result<()> {
        let corners: Vec<u64> = if bounds.len() <= CORNER_VARIABLES {
            (0..1u64 << bounds.len()).collect()
        } else {
            vec![0, u64::MAX]
        };
        for scenario in scenarios {
            for &corner in &corners {
                let values: Vec<(String, f64)> = bounds
                    .iter()
                    .enumerate()
                    .map(|(i, (key, low, high))| {
                        let high_end = (corner >> i.min(63)) & 1 == 1;
                        (key.clone(), if high_end { *high } else { *low })
                    })
                    .collect();
                let text: Vec<String> = values
                    .iter()
                    .map(|(k, v)| format!("{k} = {}", compact_number(*v)))
                    .collect();
                let named = format!(
                    "{what} corner ({}, scenario {})",
                    text.join(", "),
                    scenario.label
                );
                let point: Vec<(String, f64)> = fixed.iter().cloned().chain(values).collect();
                self.check_point(&point, scenario, &named, narrow)?;
            }
        }
        Ok(())
    }

    /// Resolves `values` under `scenario`; an invalid result names the point as `what` and
    /// asks to narrow `narrow`.
    pub(super) fn check_point(
        &self,
        values: &[(String, f64)],
        scenario: &Scenario,
        what: &str,
        narrow: &str,
    ) -> Result<()> {
        self.check_levitated(values, scenario, what).map_err(|e| {
            e.amend_invalid(|origin, _, allowed| {
                // A key the point does not set is blamed on its line in the file.
                if !origin.contains(what) {
                    *origin = format!("{origin}, in {what}");
                }
                *allowed = format!(
                    "{allowed}; narrow the {narrow} or the [scenarios] so that every point is a \
                     valid problem"
                );
            })
        })
    }

    /// The scenario labelled `label`, which must be one of the study's.
    pub fn scenario(&self, label: &str) -> &Scenario {
        self.scenarios
            .iter()
            .find(|s| s.label == label)
            .expect("labels come from the study's scenarios")
    }

    /// Refuses sweep axis `i` over a count ([`ProblemDoc::is_count`]) unless every point of
    /// it is a whole number.
    fn check_count_axis(&self, i: usize, axis: &crate::sweep::Axis) -> Result<()> {
        let values = axis.values();
        if values.iter().all(|v| v.fract() == 0.0) || !self.doc.is_count(&axis.key) {
            return Ok(());
        }
        let field = format!("sweep.axis[{i}].points");
        let shown: Vec<String> = values.iter().map(|v| compact_number(*v)).collect();
        Err(Error::invalid(
            self.doc.origin_of(&field),
            field,
            axis.points,
            format!(
                "points that land on whole numbers: `{}` is a count (whole numbers alone), \
                 and this axis puts it at {}; on a linear axis choose points so that \
                 (max - min) / (points - 1) is whole",
                axis.key,
                shown.join(", ")
            ),
        ))
    }

    /// Checks that `key` is a numeric problem key and that `value` is valid for it.
    pub(super) fn check_key(&self, field: &str, key: &str, value: f64) -> Result<()> {
        if !is_machine_key(key) {
            return Err(Error::invalid(
                self.doc.origin_of(field),
                field,
                key,
                format!(
                    "a numeric key of the machine or the run (in {}), e.g. \
                     buffer.stiffness_n_per_m; a study key changes no drop",
                    MACHINE_SECTIONS.join(", ")
                ),
            ));
        }
        let mut doc = self.doc.clone();
        let at = format!("{} ({field})", self.doc.origin_of(field));
        let resolved = doc.set_f64(key, value, &at).and_then(|()| doc.resolve());
        let resolved = resolved.map_err(|e| self.doc.key_at_fault(e, field, key))?;
        check_levitation(&resolved, &doc)
    }

    /// Whether `values` under `scenario` resolve to a valid problem whose AMBs can levitate
    /// the rotor; an error names the values as `what`.
    pub(super) fn check_levitated(
        &self,
        values: &[(String, f64)],
        scenario: &Scenario,
        what: &str,
    ) -> Result<()> {
        let doc = self.doc_named(values, scenario, what)?;
        doc.resolve().and_then(|p| check_levitation(&p, &doc))
    }

    /// The problem with `assignments` (design values) under `scenario`.
    pub fn problem(&self, assignments: &[(String, f64)], scenario: &Scenario) -> Result<Problem> {
        self.doc_at(assignments, scenario)?.resolve()
    }

    /// The problem as written with `assignments` under `scenario`, not yet resolved, for
    /// callers that change more keys first.
    pub fn doc_at(&self, assignments: &[(String, f64)], scenario: &Scenario) -> Result<ProblemDoc> {
        self.doc_named(assignments, scenario, "design point")
    }

    /// [`Study::doc_at`] with the assignments named `what` in messages.
    fn doc_named(
        &self,
        assignments: &[(String, f64)],
        scenario: &Scenario,
        what: &str,
    ) -> Result<ProblemDoc> {
        let mut doc = self.doc.clone();
        for (key, value) in &scenario.overrides {
            doc.set_f64(
                key,
                *value,
                &format!("{}, scenario `{}`", self.doc.origin(), scenario.label),
            )?;
        }
        for (key, value) in assignments {
            doc.set_f64(key, *value, &format!("{}, {what}", self.doc.origin()))?;
        }
        Ok(doc)
    }

    /// Hash of everything a sweep's results depend on: the machine, the scenarios, the grid
    /// and the objective, which scores every row.
    pub fn sweep_hash(&self) -> String {
        let table = self.doc.table();
        content_hash(&(
            &self.base,
            table.get("scenarios"),
            table.get("sweep"),
            table.get("objective"),
        ))
    }

    /// Hash of everything an optimisation's evaluations depend on: the machine, the scenarios,
    /// the objective and the design space.
    pub fn design_hash(&self) -> String {
        let table = self.doc.table();
        let inputs = (
            &self.base,
            table.get("scenarios"),
            table.get("objective"),
            table.get("design"),
        );
        if self.nominal_twin {
            content_hash(&(inputs, "nominal"))
        } else {
            content_hash(&inputs)
        }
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
        Some(dir) if !dir.as_os_str().is_empty() => crate::files::create_dir(dir),
        _ => Ok(()),
    }
}
