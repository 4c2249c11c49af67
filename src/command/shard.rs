//! The shard a sharded command (`sweep`, `uncertainty`) runs, and its progress line.

use std::path::Path;

use crate::sweep::{Shard, ShardEnv};
use crate::Result;

/// Which shard of a command's cases to run, as either front-end gives it.
#[derive(Debug, Clone, Default)]
pub struct ShardRequest {
    /// `I/N`: run only shard I of N; default from the batch system's environment.
    pub shard: Option<String>,
    /// The number of shards when the index comes from the environment.
    pub shard_count: Option<usize>,
}

impl ShardRequest {
    /// The shard given, falling back on the batch system's environment.
    pub fn resolve(&self) -> Result<Shard> {
        Shard::resolve(
            self.shard.as_deref(),
            self.shard_count,
            &ShardEnv::from_process(),
        )
    }
}

/// What one shard's run did to the results file: `shard_cases` of the whole run's `cases`
/// are the shard's, `evaluated` of them simulated now and `skipped` found done.
#[derive(Debug, Clone, Copy)]
pub(super) struct ShardCounts {
    pub cases: usize,
    pub shard_cases: usize,
    pub evaluated: usize,
    pub skipped: usize,
}

impl ShardCounts {
    /// The plain-text line of shard `shard`'s run into `path`, its cases called `unit`.
    pub fn line(&self, path: &Path, unit: &str, shard: Shard) -> String {
        format!(
            "{}: {} of {} {unit} in shard {shard}: {} simulated, {} already done",
            path.display(),
            self.shard_cases,
            self.cases,
            self.evaluated,
            self.skipped
        )
    }
}
