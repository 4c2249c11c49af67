//! The sweep of a study: its `[sweep]` grid under every scenario, run (or resumed) into a
//! results file of typed rows, and the merge of shard files.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::records::SweepRow;
use super::setup::create_parent;
use super::Study;
use crate::progress::Observer;
use crate::sweep::{self, Case, MergeSummary, Shard, Store, TableHeader};
use crate::{Error, Result};

/// What a sweep did.
#[derive(Debug, Clone, Serialize)]
pub struct SweepOutcome {
    /// The results file.
    pub path: PathBuf,
    /// Cases in the whole sweep.
    pub cases: usize,
    /// Cases of this shard.
    pub shard_cases: usize,
    /// Cases found done in the file and skipped.
    pub skipped: usize,
    /// Cases simulated now.
    pub evaluated: usize,
}

/// One row of a sweep's results file, read back typed.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRecord {
    /// The grid values, in axis order.
    pub values: Vec<f64>,
    /// The scenario's label.
    pub scenario: String,
    /// The drop's result.
    pub row: SweepRow,
}

/// The cases of a study's sweep: its `[sweep]` grid times its scenarios, each checked to be a
/// valid problem.
pub fn sweep_cases(study: &Study) -> Result<Vec<Case>> {
    let spec = study.sweep.as_ref().ok_or_else(|| {
        Error::invalid(
            study.doc.origin(),
            "sweep",
            "(missing)",
            "a [sweep] section with [[sweep.axis]] tables (key, min, max, points, scale)",
        )
    })?;
    let cases = spec.cases(&study.doc.origin_of("sweep.axis"), &study.scenarios)?;
    study.check_cases(&cases)?;
    Ok(cases)
}

/// Runs (or resumes) the sweep of `study` into `out` (default under the results directory),
/// telling `observer` of each finished case.
pub fn sweep(
    study: &Study,
    out: Option<&Path>,
    shard: Shard,
    observer: &dyn Observer,
) -> Result<SweepOutcome> {
    let cases = sweep_cases(study)?;
    let hash = study.sweep_hash();
    let path = out.map_or_else(|| study.results_path(&hash, "sweep.csv"), Path::to_path_buf);
    create_parent(&path)?;
    let axis_keys = study.sweep.as_ref().map(|s| s.keys()).unwrap_or_default();
    let header = TableHeader::new(&hash, study.doc.origin(), axis_keys, SweepRow::columns())?;
    let store = Store::open(&path, header, Some(SweepRow::check), Some(&cases[..]))?;
    let summary = sweep::run_sweep(
        &cases,
        shard,
        &store,
        |case| SweepRow::new(&study.run(&case.values, study.scenario(&case.scenario))).cells(),
        observer,
    )?;
    Ok(SweepOutcome {
        path,
        cases: cases.len(),
        shard_cases: summary.shard_cases,
        skipped: summary.skipped,
        evaluated: summary.evaluated,
    })
}

/// Reads a sweep's results file as typed records, in case order.
pub fn read_sweep(path: &Path) -> Result<Vec<SweepRecord>> {
    let table = sweep::load(path)?;
    let columns = &table.header.columns;
    table
        .rows
        .into_iter()
        .map(|stored| {
            let row =
                SweepRow::from_cells(columns, &stored.cells).map_err(|what| Error::Parse {
                    origin: path.display().to_string(),
                    message: format!("case {}: {what}", stored.case_id),
                })?;
            Ok(SweepRecord {
                values: stored.values,
                scenario: stored.scenario,
                row,
            })
        })
        .collect()
}

/// Joins shard files into `out`, every row checked: the `merge` command. With a study, checks
/// them against its cases; when some have no row, the merged file is still written (so that
/// merging may be repeated while shards run) and the error lists the missing cases.
pub fn merge(inputs: &[PathBuf], out: &Path, study: Option<&Study>) -> Result<MergeSummary> {
    let cases = study.map(sweep_cases).transpose()?;
    if let (Some(study), Some(first)) = (study, inputs.first()) {
        let table = sweep::load(first)?;
        if table.header.problem_hash != study.sweep_hash() {
            return Err(Error::Results {
                origin: first.display().to_string(),
                message: format!(
                    "results of problem hash {}, but {} now has hash {}",
                    table.header.problem_hash,
                    study.doc.origin(),
                    study.sweep_hash()
                ),
            });
        }
    }
    create_parent(out)?;
    let summary = sweep::merge(inputs, out, cases.as_deref(), Some(SweepRow::check))?;
    if summary.missing.is_empty() {
        return Ok(summary);
    }
    let listed: String = summary
        .missing
        .iter()
        .map(|case| format!("\n  missing: {case}"))
        .collect();
    Err(Error::Results {
        origin: out.display().to_string(),
        message: format!(
            "{} rows written ({} duplicates dropped), but {} cases are missing; run their \
             shards and merge again:{listed}",
            summary.rows,
            summary.duplicates,
            summary.missing.len()
        ),
    })
}
