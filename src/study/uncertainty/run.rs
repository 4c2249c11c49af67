//! The uncertainty study run: the design to verify, its samples dropped through the sweep
//! engine's resumable, shardable store, and the outcome once every drop is in.

use super::section::Uncertainty;
use super::summary::{summarise, UncertaintySummary};
use std::path::{Path, PathBuf};

use serde::Serialize;

use crate::progress::Observer;
use crate::study::records::SweepRow;
use crate::study::setup::create_parent;
use crate::study::Study;
use crate::sweep::{self, Case, Shard, Store, TableHeader};
use crate::{Error, Result};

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
