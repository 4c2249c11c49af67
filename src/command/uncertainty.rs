//! `uncertainty`: one design under the `[uncertainty]` distributions.

use std::path::PathBuf;

use serde::{Serialize, Serializer};

use super::shard::{ShardCounts, ShardRequest};
use super::{Plain, ProblemRequest, Shorthands};
use crate::progress::Observer;
use crate::report::uncertainty_table;
use crate::study::{self, UncertaintyOptions, UncertaintyOutcome};
use crate::sweep::Shard;
use crate::Result;

/// Run (or resume) one design under the `[uncertainty]` distributions, or one shard of its
/// drops. The shorthands `kf` and `cf` name the design to verify, not overrides of the study's
/// design variables; `rpm` and `duration` override the problem as for any command.
#[derive(Debug, Clone)]
pub struct UncertaintyRequest {
    /// The problem, its shorthand options and the design given by them.
    pub problem: ProblemRequest,
    /// Directory of the results files not named explicitly.
    pub results: PathBuf,
    /// Samples instead of the file's `uncertainty.samples`.
    pub samples: Option<usize>,
    /// The results file (CSV); default under `results`.
    pub out: Option<PathBuf>,
    /// Which shard of the drops to run.
    pub shard: ShardRequest,
}

/// What the run found: serialised as `uncertainty --json` prints it once every drop is in the
/// results file, else as the shard's progress (`results`, `drops`, `shard`, `shard_drops`,
/// `simulated`, `skipped`).
#[derive(Debug, Clone)]
pub struct UncertaintyResponse {
    /// The results file, the drops run and the summary.
    pub outcome: UncertaintyOutcome,
    /// The shard run.
    pub shard: Shard,
}

impl UncertaintyRequest {
    /// Runs the drops not yet in the results file, telling `observer` of each.
    pub fn run(&self, observer: &dyn Observer) -> Result<UncertaintyResponse> {
        let shorthands = self.problem.shorthands;
        let problem = ProblemRequest {
            doc: self.problem.doc.clone(),
            shorthands: Shorthands {
                kf: None,
                cf: None,
                ..shorthands
            },
        };
        let study = problem.study(study::Command::Uncertainty, &self.results)?;
        let options = UncertaintyOptions {
            samples: self.samples,
            out: self.out.clone(),
            shard: self.shard.resolve()?,
        };
        let outcome = study::uncertainty_at(&study, &shorthands.design(), &options, observer)?;
        Ok(UncertaintyResponse {
            outcome,
            shard: options.shard,
        })
    }
}

/// A shard's progress, before the other shards' drops are in the results file.
#[derive(Serialize)]
struct ShardProgress<'a> {
    results: &'a std::path::Path,
    drops: usize,
    shard: String,
    shard_drops: usize,
    simulated: usize,
    skipped: usize,
}

impl Serialize for UncertaintyResponse {
    fn serialize<S: Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        let o = &self.outcome;
        match o.json() {
            Some(json) => json.serialize(serializer),
            None => ShardProgress {
                results: &o.path,
                drops: o.cases,
                shard: self.shard.to_string(),
                shard_drops: o.shard_cases,
                simulated: o.evaluated,
                skipped: o.skipped,
            }
            .serialize(serializer),
        }
    }
}

impl Plain for UncertaintyResponse {
    fn plain(&self) -> String {
        let o = &self.outcome;
        match &o.summary {
            Some(summary) => format!(
                "{}results {}\n",
                uncertainty_table(summary),
                o.path.display()
            ),
            None => {
                let counts = ShardCounts {
                    cases: o.cases,
                    shard_cases: o.shard_cases,
                    evaluated: o.evaluated,
                    skipped: o.skipped,
                };
                format!(
                    "{}; merge the shards (rotordrop merge ... --out FILE.csv) and rerun with \
                     --out FILE.csv for the summary\n",
                    counts.line(&o.path, "drops", self.shard)
                )
            }
        }
    }

    fn has_json(&self) -> bool {
        self.outcome.summary.is_some()
    }
}
