//! `sweep`, the problem's grid under every scenario, and `merge`, its shard files joined.

use std::path::PathBuf;

use serde::Serialize;
use serde_json::{json, Value};

use super::shard::{ShardCounts, ShardRequest};
use super::{Plain, ProblemRequest};
use crate::problem::ProblemDoc;
use crate::study::{self, Study, SweepOutcome, SweepRow};
use crate::sweep::Shard;
use crate::Result;

/// Run (or resume) a problem's `[sweep]` grid under every scenario, or one shard of it.
#[derive(Debug, Clone)]
pub struct SweepRequest {
    /// The problem and its shorthand options.
    pub problem: ProblemRequest,
    /// Directory of the results files not named explicitly.
    pub results: PathBuf,
    /// The results file (CSV); default under `results`.
    pub out: Option<PathBuf>,
    /// Which shard of the cases to run.
    pub shard: ShardRequest,
    /// Read the whole results file back into the response's [`SweepTable`].
    pub table: bool,
}

/// What a sweep did, and with [`SweepRequest::table`] every row of its results file;
/// serialised as `{"outcome", "columns", "rows"}`.
#[derive(Debug, Clone, Serialize)]
pub struct SweepResponse {
    /// The results file and the cases run and skipped.
    pub outcome: SweepOutcome,
    /// The shard run.
    #[serde(skip)]
    pub shard: Shard,
    /// The rows, when asked for.
    #[serde(flatten)]
    pub table: Option<SweepTable>,
}

/// A sweep's results file as a table: the axis keys, `scenario`, then the file's columns.
#[derive(Debug, Clone, Serialize)]
pub struct SweepTable {
    /// The column names.
    pub columns: Vec<String>,
    /// One row per case in case order, a cell per column (`null` where the file's is empty).
    pub rows: Vec<Vec<Value>>,
}

impl SweepRequest {
    /// Runs the sweep, telling `observer` of each finished case.
    pub fn run(&self, observer: &dyn crate::progress::Observer) -> Result<SweepResponse> {
        let study = self.problem.study(study::Command::Sweep, &self.results)?;
        let shard = self.shard.resolve()?;
        let outcome = study::sweep(&study, self.out.as_deref(), shard, observer)?;
        let table = self
            .table
            .then(|| sweep_table(&study, &outcome))
            .transpose()?;
        Ok(SweepResponse {
            outcome,
            shard,
            table,
        })
    }
}

/// Every row of the sweep's results file in case order.
fn sweep_table(study: &Study, outcome: &SweepOutcome) -> Result<SweepTable> {
    let records = study::read_sweep(&outcome.path)?;
    let axes = study.sweep.as_ref().map(|s| s.keys()).unwrap_or_default();
    let columns = SweepRow::columns();
    let rows = records
        .iter()
        .map(|record| {
            let cells = serde_json::to_value(&record.row).expect("a sweep row serialises");
            let mut row: Vec<Value> = record.values.iter().map(|v| json!(v)).collect();
            row.push(json!(record.scenario));
            row.extend(columns.iter().map(|c| cells[c.as_str()].clone()));
            row
        })
        .collect();
    Ok(SweepTable {
        columns: axes
            .into_iter()
            .chain(["scenario".to_string()])
            .chain(columns)
            .collect(),
        rows,
    })
}

impl Plain for SweepResponse {
    fn plain(&self) -> String {
        let o = &self.outcome;
        let counts = ShardCounts {
            cases: o.cases,
            shard_cases: o.shard_cases,
            evaluated: o.evaluated,
            skipped: o.skipped,
        };
        format!("{}\n", counts.line(&o.path, "cases", self.shard))
    }
}

/// Join sweep shard files into one.
#[derive(Debug, Clone)]
pub struct MergeRequest {
    /// The shard files.
    pub files: Vec<PathBuf>,
    /// The merged file.
    pub out: PathBuf,
    /// The problem the shards belong to: checks them against it and lists missing cases.
    pub problem: Option<ProblemDoc>,
}

/// What a merge wrote.
#[derive(Debug, Clone, Serialize)]
pub struct MergeResponse {
    /// The merged file.
    pub out: PathBuf,
    /// Rows written.
    pub rows: usize,
    /// Rows dropped because an earlier input held their case with the same cells.
    pub duplicates: usize,
    /// Inputs whose last row was cut short and left out.
    pub cut_short: Vec<PathBuf>,
    /// The summary as a sentence.
    #[serde(skip)]
    pub summary: String,
}

impl MergeRequest {
    /// Joins the files, every row checked.
    pub fn run(&self) -> Result<MergeResponse> {
        let study = self.problem.clone().map(Study::from_doc).transpose()?;
        let summary = study::merge(&self.files, &self.out, study.as_ref())?;
        Ok(MergeResponse {
            out: self.out.clone(),
            rows: summary.rows,
            duplicates: summary.duplicates,
            summary: summary.to_string(),
            cut_short: summary.cut_short,
        })
    }
}

impl Plain for MergeResponse {
    fn plain(&self) -> String {
        format!("{}: {}\n", self.out.display(), self.summary)
    }
}
