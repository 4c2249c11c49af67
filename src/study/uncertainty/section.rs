//! The `[uncertainty]` section and the uncertainty study of one design: its keys drawn from
//! their distributions on scrambled Sobol points, every sample dropped under the scenarios
//! into a resumable, shardable results file (the sweep engine's store), and the summary:
//! failure probabilities with Clopper-Pearson intervals, peak-force quantiles and Sobol
//! indices. `docs/uncertainty.md` gives the method.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::hash::content_hash;
use crate::objective::{Mode, ObjectiveValue};
use crate::problem::{compact_number, is_machine_key, Scenario, MACHINE_SECTIONS};
use crate::progress::Observer;
use crate::stats::probability::{clopper_pearson, quantile, Proportion};
use crate::stats::sobol::{self, SaltelliOutputs, MAX_INPUTS, MAX_POINTS};
use crate::stats::Distribution;
use crate::study::evaluate::DesignEvaluation;
use crate::study::records::SweepRow;
use crate::study::scenarios::{label, Aggregate};
use crate::study::setup::create_parent;
use crate::study::Study;
use crate::sweep::{self, Case, Shard, Store, TableHeader, MAX_CASES};
use crate::{Error, Result};

/// Most bootstrap resamples: each costs a pass over the rows, and 1e4 already pins a 95 %
/// percentile interval's ends to a few parts in a thousand.
pub const MAX_BOOTSTRAP: usize = 10_000;

/// The `[uncertainty]` section: distributions of problem keys and how many samples to draw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Samples of the distribution (rows of the Saltelli matrix A), each dropped under every
    /// scenario: the failure probabilities and force quantiles are over these. Powers of two
    /// keep the Sobol points balanced.
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Rows of A and B the Sobol indices use (the first ones of each): `(inputs + 1)` times
    /// this many samples more are dropped for them; 0 leaves the indices out. Default
    /// `samples`.
    pub sensitivity_samples: Option<usize>,
    /// Seed of the Owen scrambling (and of the bootstrap).
    #[serde(default = "default_seed")]
    pub seed: u32,
    /// Bootstrap resamples behind the Sobol indices' intervals.
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
    /// With it, `optimize` (and so `report`) is reliability-based: a design is feasible only
    /// if the upper end of the 95 % interval of P(any failure) is at most this, and the
    /// objective is its P95 peak force. Every design is dropped at the same samples.
    pub max_failure_probability: Option<f64>,
    /// Problem key -> its distribution, e.g.
    /// `"contact.friction_dynamic" = { distribution = "uniform", min = 0.15, max = 0.25 }`.
    #[serde(default)]
    pub vary: BTreeMap<String, Distribution>,
}

fn default_samples() -> usize {
    256
}

fn default_seed() -> u32 {
    1
}

fn default_bootstrap() -> usize {
    1000
}

/// Which matrix of the Saltelli design a sample belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Matrix {
    /// The samples proper.
    A,
    /// The second, independent set.
    B,
    /// A with the column of input `i` taken from B.
    Ab(usize),
}

/// A study's `[uncertainty]` around one design, validated: what to draw and where to drop it.
#[derive(Debug, Clone)]
pub struct Uncertainty {
    /// The section, `samples` as asked for (the option wins over the file).
    pub spec: UncertaintySpec,
    /// The design the samples are dropped at, by key.
    pub design: Vec<(String, f64)>,
    /// The scenario points every sample is dropped under (see [`uncertainty_scenarios`]).
    pub scenarios: Vec<Scenario>,
    /// Their weights, summing to 1.
    pub weights: Vec<f64>,
    /// How a sample's drops combine (the study's aggregate).
    pub aggregate: Aggregate,
}

/// The scenario points each sample is dropped under: the study's scenarios with every key the
/// `[uncertainty]` section draws taken out (the drawn value overrides that axis), the points
/// that become the same merged and their weights added. A sample's result is then the study's
/// aggregate over these points, exactly as for a design's scenarios.
///
/// This is the one place that says how `[scenarios]` and `[uncertainty]` combine.
pub fn uncertainty_scenarios(study: &Study, drawn: &[&str]) -> (Vec<Scenario>, Vec<f64>) {
    let mut points: Vec<Scenario> = Vec::new();
    let mut weights: Vec<f64> = Vec::new();
    for (scenario, weight) in study.scenarios.iter().zip(&study.weights) {
        let overrides: Vec<(String, f64)> = scenario
            .overrides
            .iter()
            .filter(|(key, _)| !drawn.contains(&key.as_str()))
            .cloned()
            .collect();
        match points.iter().position(|p| p.overrides == overrides) {
            Some(i) => weights[i] += weight,
            None => {
                points.push(if overrides.is_empty() {
                    Scenario::nominal()
                } else if overrides == scenario.overrides {
                    // Nothing drawn out of it: it keeps its own label.
                    scenario.clone()
                } else {
                    Scenario {
                        label: label(&overrides, &[]),
                        overrides,
                    }
                });
                weights.push(*weight);
            }
        }
    }
    (points, weights)
}

impl Uncertainty {
    /// Reads and checks the study's `[uncertainty]` around `design` (values by key); `samples`
    /// (with the option's name) replaces the file's count.
    pub fn new(
        study: &Study,
        design: &[(String, f64)],
        samples: Option<(usize, &str)>,
    ) -> Result<Uncertainty> {
        let doc = &study.doc;
        if doc.table().get("uncertainty").is_none() {
            return Err(Error::invalid(
                doc.origin(),
                "uncertainty",
                "(missing)",
                "an [uncertainty] section with [uncertainty.vary] distributions, e.g. \
                 \"contact.friction_dynamic\" = { distribution = \"uniform\", min = 0.15, \
                 max = 0.25 }",
            ));
        }
        let mut spec: UncertaintySpec = doc.deserialize_part("uncertainty")?;
        let mut samples_origin = doc.origin_of("uncertainty.samples");
        if let Some((n, option)) = samples {
            spec.samples = n;
            samples_origin = option.to_string();
            // Fewer samples asked for on the command line take the indices' rows down too.
            spec.sensitivity_samples = spec.sensitivity_samples.map(|ns| ns.min(n));
        }
        // A machine drops at one speed and phase, not at the worst of a range: a continuous
        // scenario range the section does not draw is drawn uniformly over the range, so a
        // probability is that of one drop anywhere in the operating range.
        for axis in &study.ranges {
            spec.vary
                .entry(axis.key.clone())
                .or_insert(Distribution::Uniform {
                    min: axis.min,
                    max: axis.max,
                });
        }
        let keys: Vec<&str> = spec.vary.keys().map(String::as_str).collect();
        let (scenarios, weights) = uncertainty_scenarios(study, &keys);
        let uncertainty = Uncertainty {
            design: design.to_vec(),
            scenarios,
            weights,
            aggregate: study.aggregate,
            spec,
        };
        uncertainty.check_counts(study, &samples_origin)?;
        uncertainty.check_keys(study)?;
        uncertainty.check_corners(study)?;
        Ok(uncertainty)
    }

    fn check_counts(&self, study: &Study, samples_origin: &str) -> Result<()> {
        let doc = &study.doc;
        let spec = &self.spec;
        if spec.vary.is_empty() {
            return Err(doc.invalid("uncertainty.vary", "at least one key with its distribution"));
        }
        if spec.vary.len() > MAX_INPUTS {
            return Err(Error::invalid(
                doc.origin(),
                "uncertainty.vary",
                format!("{} keys", spec.vary.len()),
                format!("at most {MAX_INPUTS} keys (the Sobol sequence has 256 dimensions)"),
            ));
        }
        if !(2..=MAX_POINTS).contains(&spec.samples) {
            return Err(Error::invalid(
                samples_origin,
                "uncertainty.samples",
                spec.samples,
                format!("from 2 to {MAX_POINTS} samples (the scrambled Sobol sequence's length)"),
            ));
        }
        let sensitivity = self.sensitivity_samples();
        if sensitivity == 1 || sensitivity > spec.samples {
            return Err(Error::invalid(
                doc.origin_of("uncertainty.sensitivity_samples"),
                "uncertainty.sensitivity_samples",
                sensitivity,
                format!(
                    "0 (no Sobol indices) or from 2 to samples ({}): the indices use the \
                     first rows of the samples",
                    spec.samples
                ),
            ));
        }
        if let Some(p) = spec.max_failure_probability {
            // With no failure at all the bound is 1 - 0.025^(1/n): it must be able to pass.
            let best = clopper_pearson(0, spec.samples).ci_high;
            if !(p > 0.0 && p < 1.0) || best > p {
                return Err(Error::invalid(
                    doc.origin_of("uncertainty.max_failure_probability"),
                    "uncertainty.max_failure_probability",
                    compact_number(p),
                    format!(
                        "a probability in (0, 1) that {} samples can show: with no failure at \
                         all the 95 % upper bound is {}, so ask for at least {} samples",
                        spec.samples,
                        compact_number(best),
                        (0.025f64.ln() / (1.0 - p).ln()).ceil()
                    ),
                ));
            }
        }
        if spec.bootstrap > MAX_BOOTSTRAP {
            return Err(doc.invalid(
                "uncertainty.bootstrap",
                format!("at most {MAX_BOOTSTRAP} resamples"),
            ));
        }
        let drops = self.points().checked_mul(self.scenarios.len());
        if drops.is_none_or(|n| n > MAX_CASES) {
            return Err(Error::invalid(
                samples_origin,
                "uncertainty.samples",
                spec.samples,
                format!(
                    "at most {MAX_CASES} drops: {} samples (with the indices' extra rows) x {} \
                     scenario points asks for more",
                    self.points(),
                    self.scenarios.len()
                ),
            ));
        }
        Ok(())
    }

    fn check_keys(&self, study: &Study) -> Result<()> {
        let doc = &study.doc;
        for (key, distribution) in &self.spec.vary {
            let field = format!("uncertainty.vary.{key}");
            let origin = doc.origin_of(&field);
            let text = distribution_text(distribution);
            let bad = |allowed: String| Error::invalid(&origin, &field, &text, allowed);
            if !is_machine_key(key) {
                return Err(bad(format!(
                    "a numeric key of the machine or the run (in {}): `{key}` changes no drop",
                    MACHINE_SECTIONS.join(", ")
                )));
            }
            if let Some(i) = study.design.variable.iter().position(|v| &v.key == key) {
                return Err(bad(format!(
                    "a key that is not a design variable: design.variable[{i}] sets `{key}`, \
                     and the uncertainty study runs one design; give the design's tolerance \
                     there instead"
                )));
            }
            if let Some((_, option)) = doc.overridden().find(|(k, _)| k == key) {
                return Err(Error::invalid(
                    option,
                    key,
                    doc.value_text(key),
                    format!(
                        "a key that [uncertainty] does not draw: {field} sets `{key}` for \
                         every sample, so this value would be ignored"
                    ),
                ));
            }
            if let Some((parameter, value, allowed)) = distribution.check() {
                return Err(Error::invalid(
                    &origin,
                    format!("{field}.{parameter}"),
                    value,
                    allowed,
                ));
            }
            // An unknown key or a median the problem refuses, in the problem's own words.
            study.check_key(&field, key, distribution.median())?;
            if let Distribution::Lognormal { median, .. } = distribution {
                if study.check_key(&field, key, -median).is_ok() {
                    return Err(bad(format!(
                        "a distribution that can take the key's negative values too: \
                         `{key}` = {} is a valid problem, but a lognormal draws only \
                         positive values; use uniform, normal or truncated_normal",
                        compact_number(-median)
                    )));
                }
            }
            let (low, high) = distribution.reach();
            for end in [low, high] {
                study.check_key(&field, key, end).map_err(|e| match e {
                    Error::Invalid {
                        origin, allowed, ..
                    } => Error::Invalid {
                        origin,
                        key: field.clone(),
                        value: text.clone(),
                        allowed: format!(
                            "a distribution whose samples are valid values: it reaches {}, \
                             where {allowed}; narrow it or use truncated_normal",
                            compact_number(end)
                        ),
                    },
                    other => other,
                })?;
            }
        }
        Ok(())
    }

    /// Checks the corners of the box the samples span, at the design, under every scenario
    /// point: the problem's cross-key rules compare keys monotonically, so valid corners bound
    /// every sample.
    fn check_corners(&self, study: &Study) -> Result<()> {
        let reach: Vec<(String, f64, f64)> = self
            .spec
            .vary
            .iter()
            .map(|(key, d)| {
                let (low, high) = d.reach();
                (key.clone(), low, high)
            })
            .collect();
        study.check_box_corners(
            &reach,
            &self.design,
            &self.scenarios,
            "uncertainty",
            "[uncertainty] distributions",
        )
    }

    /// Rows of A and B the Sobol indices use.
    pub fn sensitivity_samples(&self) -> usize {
        self.spec.sensitivity_samples.unwrap_or(self.spec.samples)
    }

    /// The keys drawn, in order.
    pub fn keys(&self) -> Vec<String> {
        self.spec.vary.keys().cloned().collect()
    }

    /// Samples drawn: A, then (for the indices) B and every `A_B^i`.
    pub fn points(&self) -> usize {
        let ns = self.sensitivity_samples();
        let blocks = if ns == 0 { 0 } else { self.spec.vary.len() + 1 };
        self.spec.samples + blocks * ns
    }

    fn matrix(&self, point: usize) -> (Matrix, usize) {
        let n = self.spec.samples;
        if point < n {
            return (Matrix::A, point);
        }
        let ns = self.sensitivity_samples();
        let (block, row) = ((point - n) / ns, (point - n) % ns);
        (
            if block == 0 {
                Matrix::B
            } else {
                Matrix::Ab(block - 1)
            },
            row,
        )
    }

    /// The drawn values of sample `point`, in key order.
    fn values(&self, point: usize) -> Vec<(String, f64)> {
        let d = self.spec.vary.len();
        let seed = self.spec.seed;
        let (matrix, row) = self.matrix(point);
        let unit = match matrix {
            Matrix::A => sobol::unit_point(row, d, false, seed),
            Matrix::B => sobol::unit_point(row, d, true, seed),
            Matrix::Ab(i) => {
                let mut u = sobol::unit_point(row, d, false, seed);
                u[i] = sobol::unit_point(row, d, true, seed)[i];
                u
            }
        };
        self.spec
            .vary
            .iter()
            .zip(unit)
            .map(|((key, distribution), u)| (key.clone(), distribution.sample(u)))
            .collect()
    }

    /// Every drop: each sample under each scenario point, scenarios fastest.
    pub fn cases(&self) -> Vec<Case> {
        let mut cases = Vec::with_capacity(self.points() * self.scenarios.len());
        for point in 0..self.points() {
            let values = self.values(point);
            for scenario in &self.scenarios {
                cases.push(Case::new(cases.len(), values.clone(), scenario));
            }
        }
        cases
    }

    /// The cells a drop's row starts with: its matrix and row in the Saltelli design.
    fn design_cells(&self, index: usize) -> Vec<String> {
        let keys = self.keys();
        let (matrix, row) = self.matrix(index / self.scenarios.len());
        let name = match matrix {
            Matrix::A => "A".to_string(),
            Matrix::B => "B".to_string(),
            Matrix::Ab(i) => format!("AB:{}", keys[i]),
        };
        vec![name, row.to_string()]
    }

    /// Hash of everything the samples' results depend on: the machine, the scenarios, the
    /// objective (the rows hold margins and objectives), the design and the section as used.
    pub fn hash(&self, study: &Study) -> String {
        let table = study.doc.table();
        content_hash(&(
            &study.base,
            table.get("scenarios"),
            table.get("objective"),
            &self.spec,
            &self.design,
        ))
    }
}

/// A value as it reads in the file, for messages.
fn distribution_text(d: &Distribution) -> String {
    toml::Value::try_from(d)
        .map(|v| match v {
            toml::Value::Table(t) => {
                let fields: Vec<String> = t.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                format!("{{ {} }}", fields.join(", "))
            }
            other => other.to_string(),
        })
        .unwrap_or_else(|_| format!("{d:?}"))
}

/// Columns of an uncertainty results file before the drop's own: the sample's matrix (`A`,
/// `B` or `AB:<key>`) and row in the Saltelli design.
const DESIGN_COLUMNS: [&str; 2] = ["matrix", "row"];

/// The [`crate::sweep::CellCheck`] of uncertainty files.
fn check_cells(columns: &[String], cells: &[String]) -> std::result::Result<(), String> {
    let n = DESIGN_COLUMNS.len();
    if columns.len() < n || cells.len() < n {
        return Err("a row without its matrix and row cells".to_string());
    }
    if cells[1].parse::<usize>().is_err() {
        return Err(format!("column `row` = `{}`: not a row number", cells[1]));
    }
    SweepRow::check(&columns[n..], &cells[n..])
}

/// Where the samples go and which of them to run.
#[derive(Debug, Clone)]
pub struct UncertaintyOptions {
    /// Samples instead of the file's `uncertainty.samples` (from `--samples`).
    pub samples: Option<usize>,
    /// Results file; default `<results>/<stem>-<hash>.uncertainty.csv`.
    pub out: Option<PathBuf>,
    /// The shard of the drops to run.
    pub shard: Shard,
}

impl Default for UncertaintyOptions {
    fn default() -> Self {
        UncertaintyOptions {
            samples: None,
            out: None,
            shard: Shard::ALL,
        }
    }
}

/// The design to verify: every design variable at its value in `given` (`--kf`, `--cf`, ...)
/// or else at the problem's own value, and every other given key as well.
fn design_at(study: &Study, given: &[(&str, Option<f64>)]) -> Result<Vec<(String, f64)>> {
    let mut design = Vec::new();
    for variable in &study.design.variable {
        let key = variable.key.as_str();
        let value = match given.iter().find(|(k, _)| *k == key).and_then(|(_, v)| *v) {
            Some(v) => v,
            None => study.doc.value_text(key).parse::<f64>().map_err(|_| {
                Error::invalid(
                    study.doc.origin(),
                    key,
                    study.doc.value_text(key),
                    "a number: the design variable's value is the design verified",
                )
            })?,
        };
        design.push((key.to_string(), value));
    }
    for (key, value) in given {
        if let (Some(v), false) = (value, design.iter().any(|(k, _)| k == key)) {
            design.push((key.to_string(), *v));
        }
    }
    Ok(design)
}

/// What an uncertainty run did, and its summary once every drop is in the file.
#[derive(Debug, Clone, Serialize)]
pub struct UncertaintyOutcome {
    /// The results file.
    pub path: PathBuf,
    /// Drops of the whole study (samples x scenario points).
    pub cases: usize,
    /// Drops of this shard.
    pub shard_cases: usize,
    /// Drops found done in the file.
    pub skipped: usize,
    /// Drops simulated now.
    pub evaluated: usize,
    /// The summary; absent while drops of other shards are missing from the file.
    pub summary: Option<UncertaintySummary>,
}

/// The object `uncertainty --json` prints: the summary's keys, then the results file, the
/// drops of the study and how many were simulated now.
#[derive(Debug, Serialize)]
pub struct UncertaintyJson<'a> {
    /// The summary.
    #[serde(flatten)]
    pub summary: &'a UncertaintySummary,
    /// The results file.
    pub results: &'a std::path::Path,
    /// Drops of the whole study.
    pub drops: usize,
    /// Drops simulated now.
    pub simulated: usize,
}

impl UncertaintyOutcome {
    /// What `uncertainty --json` prints; none while drops of other shards are missing.
    pub fn json(&self) -> Option<UncertaintyJson<'_>> {
        self.summary.as_ref().map(|summary| UncertaintyJson {
            summary,
            results: &self.path,
            drops: self.cases,
            simulated: self.evaluated,
        })
    }
}

/// Statistics of the peak CB contact force over the samples (N).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ForceQuantiles {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

/// Sobol indices of the peak force by key, with their bootstrap intervals.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SobolIndices {
    /// First-order index of each key.
    pub first_order: BTreeMap<String, f64>,
    /// Total index of each key.
    pub total: BTreeMap<String, f64>,
    /// 95 % percentile bootstrap interval `[low, high]` of each first-order index.
    pub first_order_interval: BTreeMap<String, [f64; 2]>,
    /// 95 % percentile bootstrap interval `[low, high]` of each total index.
    pub total_interval: BTreeMap<String, [f64; 2]>,
    /// Rows of A and B behind them.
    pub samples: usize,
    /// Bootstrap resamples behind the intervals.
    pub bootstrap: usize,
}

/// The result of an uncertainty study, as `uncertainty --json` prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UncertaintySummary {
    /// Samples the probabilities and quantiles are over.
    pub samples: usize,
    /// Probability of failure of each constraint, and of `any`, with 95 % Clopper-Pearson
    /// intervals.
    pub failure_probability: BTreeMap<String, Proportion>,
    /// The peak CB contact force's statistics (N), over the samples whose drops all ran.
    pub peak_contact_force_n: ForceQuantiles,
    /// Sobol indices of the peak force (absent with `sensitivity_samples = 0`; NaN where a
    /// drop behind them failed).
    pub sensitivity: Option<SobolIndices>,
    /// The constraints `any` counts: the hard and soft ones.
    pub counted_constraints: Vec<String>,
    /// Margin every constraint must keep, from `[objective]`.
    pub required_margin: f64,
    /// Samples with a drop that could not be finished (failures of every constraint).
    pub failed_samples: usize,
    /// Samples whose drop the accuracy guard could not settle (failures of `any`).
    pub uncertain_samples: usize,
    /// The interval method of `failure_probability`.
    pub interval: String,
    /// The design, by key.
    pub design: BTreeMap<String, f64>,
    /// The distributions, by key.
    pub distributions: BTreeMap<String, Distribution>,
    /// The scenario points each sample was dropped under.
    pub scenarios: Vec<String>,
    /// How a sample's scenario points were combined.
    pub aggregate: Aggregate,
}

/// One sample's result: the aggregate of its drops over the scenario points.
#[derive(Debug, Clone, PartialEq)]
struct SampleResult {
    /// Peak force combined over the scenario points (the study's aggregate); None if a drop
    /// failed.
    peak_force_n: Option<f64>,
    /// Each constraint's worst margin, in the order of the summary's constraints; None if a
    /// drop failed.
    margins: Vec<Option<f64>>,
    /// A drop could not be finished.
    failed: bool,
    /// A drop the accuracy guard could not settle.
    uncertain: bool,
}

/// The `uncertainty` command: runs (or resumes) the uncertainty study of `study` at the
/// design `given` by key (`--kf`, `--cf`, ...), the problem's own values for the design
/// variables not given.
pub fn uncertainty_at(
    study: &Study,
    given: &[(&str, Option<f64>)],
    options: &UncertaintyOptions,
    observer: &dyn Observer,
) -> Result<UncertaintyOutcome> {
    uncertainty(study, &design_at(study, given)?, options, observer)
}

/// Runs (or resumes) the uncertainty study of `study` at `design` (values by key). The
/// summary comes once every drop is in the file.
pub fn uncertainty(
    study: &Study,
    design: &[(String, f64)],
    options: &UncertaintyOptions,
    observer: &dyn Observer,
) -> Result<UncertaintyOutcome> {
    let uncertainty = Uncertainty::new(study, design, options.samples.map(|n| (n, "--samples")))?;
    let hash = uncertainty.hash(study);
    let path = options
        .out
        .clone()
        .unwrap_or_else(|| study.results_path(&hash, "uncertainty.csv"));
    create_parent(&path)?;
    let columns: Vec<String> = DESIGN_COLUMNS
        .iter()
        .map(|c| c.to_string())
        .chain(SweepRow::columns())
        .collect();
    let header = TableHeader::new(&hash, study.doc.origin(), uncertainty.keys(), columns)?;
    let cases = uncertainty.cases();
    let summary = {
        let store = Store::open(&path, header, Some(check_cells), Some(&cases[..]))?;
        sweep::run_sweep(
            &cases,
            options.shard,
            &store,
            |case| {
                let scenario = &uncertainty.scenarios[case.index % uncertainty.scenarios.len()];
                let values: Vec<(String, f64)> =
                    design.iter().cloned().chain(case.values.clone()).collect();
                let mut cells = uncertainty.design_cells(case.index);
                cells.extend(SweepRow::new(&study.run(&values, scenario)).cells());
                cells
            },
            observer,
        )?
    };
    let rows = read_rows(&path, &cases)?;
    let summary_result = rows.map(|rows| summarise(study, &uncertainty, &rows));
    Ok(UncertaintyOutcome {
        path,
        cases: cases.len(),
        shard_cases: summary.shard_cases,
        skipped: summary.skipped,
        evaluated: summary.evaluated,
        summary: summary_result,
    })
}

/// A stored sample: its typed row and its cells as written.
type StoredRow = (SweepRow, Vec<String>);

/// The typed rows of a results file by case index, when every one of `cases` is there.
fn read_rows(path: &Path, cases: &[Case]) -> Result<Option<Vec<StoredRow>>> {
    let table = sweep::load_checked(path, Some(check_cells), Some(cases))?;
    let columns = &table.header.columns[DESIGN_COLUMNS.len()..];
    let mut rows: Vec<Option<StoredRow>> = vec![None; cases.len()];
    for stored in table.rows {
        let cells = &stored.cells[DESIGN_COLUMNS.len()..];
        let row = SweepRow::from_cells(columns, cells).map_err(|what| Error::Parse {
            origin: path.display().to_string(),
            message: format!("case {}: {what}", stored.case_id),
        })?;
        if let Some(slot) = rows.get_mut(stored.index) {
            *slot = Some((row, cells.to_vec()));
        }
    }
    Ok(rows.into_iter().collect())
}

/// The summary of a complete set of drops (`rows` by case index, each with its cells).
fn summarise(
    study: &Study,
    uncertainty: &Uncertainty,
    rows: &[(SweepRow, Vec<String>)],
) -> UncertaintySummary {
    let columns = SweepRow::columns();
    let constraints: Vec<(&'static str, Mode, Option<usize>)> = study
        .objective
        .constraint_modes()
        .into_iter()
        .map(|(name, mode, _)| {
            let column = columns.iter().position(|c| *c == format!("margin_{name}"));
            (name, mode, column)
        })
        .collect();
    let per_point = uncertainty.scenarios.len();
    let samples: Vec<SampleResult> = rows
        .chunks(per_point)
        .map(|drops| sample_result(uncertainty, &constraints, drops))
        .collect();
    let required = study.objective.required_margin;
    let a = &samples[..uncertainty.spec.samples];
    let fails = |s: &SampleResult, i: usize| s.margins[i].is_none_or(|m| m < required);
    let mut failure_probability = BTreeMap::new();
    let mut counted = Vec::new();
    for (i, (name, mode, _)) in constraints.iter().enumerate() {
        let failures = a.iter().filter(|s| fails(s, i)).count();
        failure_probability.insert(name.to_string(), clopper_pearson(failures, a.len()));
        if *mode != Mode::Off {
            counted.push(i);
        }
    }
    let any = a
        .iter()
        .filter(|s| s.failed || s.uncertain || counted.iter().any(|&i| fails(s, i)))
        .count();
    failure_probability.insert("any".to_string(), clopper_pearson(any, a.len()));
    let mut forces: Vec<f64> = a.iter().filter_map(|s| s.peak_force_n).collect();
    forces.sort_by(f64::total_cmp);
    let peak_contact_force_n = ForceQuantiles {
        mean: forces.iter().sum::<f64>() / forces.len() as f64,
        p50: quantile(&forces, 0.5),
        p95: quantile(&forces, 0.95),
        p99: quantile(&forces, 0.99),
        max: forces.last().copied().unwrap_or(f64::NAN),
    };
    UncertaintySummary {
        samples: a.len(),
        failure_probability,
        peak_contact_force_n,
        sensitivity: sensitivity(uncertainty, &samples),
        counted_constraints: counted
            .iter()
            .map(|&i| constraints[i].0.to_string())
            .collect(),
        required_margin: required,
        failed_samples: a.iter().filter(|s| s.failed).count(),
        uncertain_samples: a.iter().filter(|s| s.uncertain).count(),
        interval: "95 % Clopper-Pearson".to_string(),
        design: uncertainty.design.iter().cloned().collect(),
        distributions: uncertainty.spec.vary.clone(),
        scenarios: uncertainty
            .scenarios
            .iter()
            .map(|s| s.label.clone())
            .collect(),
        aggregate: uncertainty.aggregate,
    }
}

/// One sample from its drops, one per scenario point.
fn sample_result(
    uncertainty: &Uncertainty,
    constraints: &[(&'static str, Mode, Option<usize>)],
    drops: &[(SweepRow, Vec<String>)],
) -> SampleResult {
    let failed = drops.iter().any(|(row, _)| row.failure.is_some());
    let uncertain = drops
        .iter()
        .any(|(row, _)| row.numerically_uncertain == Some(true));
    let margins = constraints
        .iter()
        .map(|(_, _, column)| {
            let per_drop: Option<Vec<f64>> = drops
                .iter()
                .map(|(_, cells)| column.and_then(|c| cells[c].parse::<f64>().ok()))
                .collect();
            per_drop
                .filter(|_| !failed)
                .map(|m| m.into_iter().fold(f64::INFINITY, f64::min))
        })
        .collect();
    let forces: Option<Vec<f64>> = drops
        .iter()
        .map(|(row, _)| row.peak_contact_force_n)
        .collect();
    let peak_force_n = forces
        .filter(|_| !failed)
        .map(|f| match uncertainty.aggregate {
            Aggregate::Worst => f.into_iter().fold(f64::NEG_INFINITY, f64::max),
            Aggregate::Mean | Aggregate::Weighted => {
                f.iter().zip(&uncertainty.weights).map(|(f, w)| f * w).sum()
            }
        });
    SampleResult {
        peak_force_n,
        margins,
        failed,
        uncertain,
    }
}

/// The Sobol indices of the peak force from the samples of every matrix.
fn sensitivity(uncertainty: &Uncertainty, samples: &[SampleResult]) -> Option<SobolIndices> {
    let ns = uncertainty.sensitivity_samples();
    if ns == 0 {
        return None;
    }
    let n = uncertainty.spec.samples;
    let force = |s: &SampleResult| s.peak_force_n.unwrap_or(f64::NAN);
    let block = |b: usize| -> Vec<f64> {
        samples[n + b * ns..n + (b + 1) * ns]
            .iter()
            .map(force)
            .collect()
    };
    let keys = uncertainty.keys();
    let outputs = SaltelliOutputs {
        a: samples[..ns].iter().map(force).collect(),
        b: block(0),
        ab: (1..=keys.len()).map(block).collect(),
    };
    let indices = sobol::indices(
        &outputs,
        uncertainty.spec.bootstrap,
        u64::from(uncertainty.spec.seed),
    );
    let by_key = |values: &[sobol::Index]| -> BTreeMap<String, f64> {
        keys.iter()
            .cloned()
            .zip(values.iter().map(|i| i.estimate))
            .collect()
    };
    let intervals = |values: &[sobol::Index]| -> BTreeMap<String, [f64; 2]> {
        keys.iter()
            .cloned()
            .zip(values.iter().map(|i| [i.ci_low, i.ci_high]))
            .collect()
    };
    Some(SobolIndices {
        first_order: by_key(&indices.first_order),
        total: by_key(&indices.total),
        first_order_interval: intervals(&indices.first_order),
        total_interval: intervals(&indices.total),
        samples: ns,
        bootstrap: uncertainty.spec.bootstrap,
    })
}

/// The reliability-based evaluation `optimize` uses when `[uncertainty]` has
/// `max_failure_probability`: every design dropped at the same samples (common random
/// numbers, the rows of A), so that two designs differ by the designs and not by sampling
/// noise.
#[derive(Debug, Clone)]
pub struct Reliability {
    /// The samples (without the indices' extra rows), checked at the design box's centre.
    uncertainty: Uncertainty,
    /// Largest upper bound of P(any failure) a feasible design may have.
    pub max_failure_probability: f64,
}

impl Reliability {
    /// The study's reliability setting, if its `[uncertainty]` asks for one.
    pub fn of(study: &Study) -> Result<Option<Reliability>> {
        let asked = study
            .doc
            .table()
            .get("uncertainty")
            .and_then(|u| u.get("max_failure_probability"))
            .is_some();
        if !asked {
            return Ok(None);
        }
        let centre = study.design.point(&vec![0.5; study.design.variable.len()]);
        let mut uncertainty = Uncertainty::new(study, &centre, None)?;
        uncertainty.spec.sensitivity_samples = Some(0);
        let max_failure_probability = uncertainty.spec.max_failure_probability.unwrap_or(1.0);
        Ok(Some(Reliability {
            uncertainty,
            max_failure_probability,
        }))
    }

    /// Hash of what a reliability-based evaluation depends on beyond the design study.
    pub fn hash(&self) -> String {
        content_hash(&self.uncertainty.spec)
    }

    /// Drops per design.
    pub fn drops(&self) -> usize {
        self.uncertainty.points() * self.uncertainty.scenarios.len()
    }

    /// `nominal` (the design under the scenarios alone) scored by reliability: feasible if
    /// the upper end of P(any failure)'s interval is at most the limit, the objective the
    /// P95 peak force per bearing over the reference force, plus the hard-constraint penalty
    /// times `1 +` the excess when infeasible. The nominal margins stay for information, with
    /// `failure_probability` (the limit less the upper end) beside them.
    pub fn evaluate(&self, study: &Study, nominal: DesignEvaluation) -> DesignEvaluation {
        let design: Vec<(String, f64)> = nominal.design.clone().into_iter().collect();
        let summary = self.summary(study, &design);
        let objective = &study.objective;
        let bearing = &study.base.catcher_bearing;
        let reference = objective
            .reference_force_n
            .unwrap_or(bearing.static_load_rating_n);
        let p95 = summary.peak_contact_force_n.p95;
        let upper = summary.failure_probability["any"].ci_high;
        let excess = upper - self.max_failure_probability;
        let mut components = BTreeMap::new();
        let feasible = excess <= 0.0 && p95.is_finite();
        if p95.is_finite() {
            let force = objective.force_weight * p95 / f64::from(bearing.count) / reference;
            components.insert("force_p95".to_string(), force);
        } else {
            components.insert("failure".to_string(), objective.failure_penalty);
        }
        if excess > 0.0 {
            let penalty = objective.infeasible_penalty * (1.0 + excess);
            components.insert("infeasibility".to_string(), penalty);
        }
        let mut constraints = nominal.value.constraints.clone();
        constraints.insert("failure_probability".to_string(), -excess);
        DesignEvaluation {
            value: ObjectiveValue {
                objective: components.values().sum(),
                components,
                constraints,
                feasible,
            },
            simulations: nominal.simulations + self.drops(),
            ..nominal
        }
    }

    /// The design's summary over the samples, its drops run in parallel (in memory: the
    /// optimiser's log keeps the result).
    pub fn summary(&self, study: &Study, design: &[(String, f64)]) -> UncertaintySummary {
        use rayon::prelude::*;
        let uncertainty = Uncertainty {
            design: design.to_vec(),
            ..self.uncertainty.clone()
        };
        let rows: Vec<(SweepRow, Vec<String>)> = uncertainty
            .cases()
            .par_iter()
            .map(|case| {
                let scenario = &uncertainty.scenarios[case.index % uncertainty.scenarios.len()];
                let values: Vec<(String, f64)> =
                    design.iter().cloned().chain(case.values.clone()).collect();
                let row = SweepRow::new(&study.run(&values, scenario));
                let cells = row.cells();
                (row, cells)
            })
            .collect();
        summarise(study, &uncertainty, &rows)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::ProblemDoc;

    /// The paper's own study: its two speeds, the drop phase fixed at 0.
    fn paper() -> Study {
        study("problems/paper-sweep.toml")
    }

    fn study(file: &str) -> Study {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap()
    }

    #[test]
    fn a_range_the_section_does_not_draw_is_drawn_uniformly() {
        // paper.toml drops anywhere in 10000-30000 rpm; its [uncertainty] draws the friction,
        // the unbalance and the drop phase, not the speed.
        let robust = study("problems/paper.toml");
        let u = Uncertainty::new(&robust, &[], None).unwrap();
        assert_eq!(
            u.spec.vary.get("rotor.speed_rpm"),
            Some(&Distribution::Uniform {
                min: 10000.0,
                max: 30000.0
            })
        );
        // The section's own distribution of the drop phase wins over the range's.
        let written: UncertaintySpec = robust.doc.deserialize_part("uncertainty").unwrap();
        assert_eq!(
            u.spec.vary.get("amb.drop_phase_deg"),
            written.vary.get("amb.drop_phase_deg")
        );
        assert_eq!(u.scenarios, [Scenario::nominal()]);
    }

    #[test]
    fn a_drawn_key_replaces_its_scenario_axis_and_the_rest_stay() {
        let study = paper();
        let (kept, weights) = uncertainty_scenarios(&study, &["contact.friction_dynamic"]);
        assert_eq!(kept, study.scenarios);
        assert_eq!(weights, [0.5, 0.5]);
        // Drawing the speed and the phase leaves one point, which carries the whole weight.
        let (merged, weights) =
            uncertainty_scenarios(&study, &["rotor.speed_rpm", "amb.drop_phase_deg"]);
        assert_eq!(merged, [Scenario::nominal()]);
        assert_eq!(weights, [1.0]);
    }

    #[test]
    fn every_design_is_dropped_at_the_same_samples() {
        let study = paper();
        let soft = [("buffer.stiffness_n_per_m".to_string(), 2e5)];
        let stiff = [("buffer.stiffness_n_per_m".to_string(), 2e6)];
        let values = |u: &Uncertainty| -> Vec<Vec<(String, f64)>> {
            u.cases().into_iter().map(|c| c.values).collect()
        };
        let a = Uncertainty::new(&study, &soft, None).unwrap();
        let b = Uncertainty::new(&study, &stiff, None).unwrap();
        assert_eq!(values(&a), values(&b));
        // The samples proper do not depend on how many rows the indices take either.
        let mut no_indices = a.clone();
        no_indices.spec.sensitivity_samples = Some(0);
        let n = a.spec.samples * a.scenarios.len();
        assert_eq!(values(&no_indices)[..], values(&a)[..n]);
    }

    #[test]
    fn samples_follow_their_distributions() {
        let study = paper();
        let u = Uncertainty::new(&study, &[], None).unwrap();
        let phases: Vec<f64> = (0..u.spec.samples).map(|p| u.values(p)[0].1).collect();
        assert_eq!(u.values(0)[0].0, "amb.drop_phase_deg");
        // 256 scrambled Sobol points put one phase in each 360/256 degree slab.
        let mut slabs = vec![0; 256];
        for phase in &phases {
            slabs[(phase / 360.0 * 256.0) as usize] += 1;
        }
        assert!(slabs.iter().all(|&n| n == 1));
    }

    /// A drop's row with every margin `margin` and peak force `force`.
    fn row(force: f64, margin: f64) -> (SweepRow, Vec<String>) {
        let mut row = SweepRow::new(&crate::study::evaluate::ScenarioResult::blank());
        row.peak_contact_force_n = Some(force);
        row.numerically_uncertain = Some(false);
        row.margin_collision = Some(margin);
        row.margin_orbit = Some(margin);
        row.margin_backward_whirl = Some(margin);
        row.margin_pre_drop_contact = Some(margin);
        row.margin_contact_out_of_range = Some(margin);
        row.margin_cb_overload = Some(margin);
        let cells = row.cells();
        (row, cells)
    }

    #[test]
    fn a_sample_takes_its_worst_drop_and_a_failed_drop_fails_everything() {
        let study = paper();
        let mut u = Uncertainty::new(&study, &[], Some((4, "test"))).unwrap();
        u.spec.sensitivity_samples = Some(0);
        let failed = {
            let (mut r, _) = row(0.0, 0.5);
            r.failure = Some("stopped".into());
            r.peak_contact_force_n = None;
            let cells = r.cells();
            (r, cells)
        };
        let mut close = row(200.0, 0.5);
        close.0.margin_collision = Some(0.05);
        close.1 = close.0.cells();
        // Two drops (20000 and 30000 rpm) per sample.
        let rows = vec![
            row(100.0, 0.5),
            row(150.0, 0.4),
            close,
            row(120.0, 0.5),
            failed,
            row(130.0, 0.5),
            row(100.0, 0.5),
            row(300.0, 0.5),
        ];
        let summary = summarise(&study, &u, &rows);
        let p = |name: &str| summary.failure_probability[name].estimate;
        assert_eq!(summary.samples, 4);
        assert_eq!(p("collision"), 0.5, "the close one and the failed one");
        assert_eq!(p("orbit"), 0.25, "the failed one");
        assert_eq!(p("any"), 0.5);
        assert_eq!(summary.failed_samples, 1);
        // Worst over the speeds: 150, 200 and 300 N; the failed sample has no force.
        assert_eq!(summary.peak_contact_force_n.max, 300.0);
        assert_eq!(summary.peak_contact_force_n.p50, 200.0);
        assert!((summary.peak_contact_force_n.mean - 650.0 / 3.0).abs() < 1e-12);
        assert!(summary.sensitivity.is_none());
    }
}
