//! Parameter sweeps: a grid of problem keys times scenarios, split into shards for job arrays,
//! evaluated in parallel into resumable CSV files that merge into one.
//!
//! What a case computes is up to the caller: [`run_sweep`] takes any closure from a [`Case`] to
//! a [`Row`] of cells. See `docs/cluster.md` for running shards on Slurm, GNU parallel or
//! Kubernetes.

mod grid;
mod merge;
mod run;
mod shard;
mod store;

pub use grid::{Axis, Case, Scale, SweepSpec, MAX_CASES};
pub use merge::{merge, MergeSummary};
pub use run::{run_sweep, RunSummary};
pub use shard::{Shard, ShardEnv};
pub use store::{load, load_checked, CellCheck, Row, Store, StoredRow, SweepTable, TableHeader};
