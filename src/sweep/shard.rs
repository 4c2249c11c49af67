//! Splitting a sweep into shards for job arrays: from `--shard I/N` or the scheduler's environment.

use std::fmt;
use std::str::FromStr;

use super::grid::Case;
use crate::{Error, Result};

/// Origin named in errors about scheduler variables.
const ENV_ORIGIN: &str = "environment";

/// Shard `index` (1-based) of `count`: the cases whose index is `index - 1` modulo `count`.
///
/// Round-robin rather than contiguous blocks, so that every shard gets a similar mix of cheap
/// and expensive regions of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

impl Shard {
    /// The whole sweep in one shard.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`, checked to satisfy `1 <= index <= count`.
    pub fn new(index: usize, count: usize, origin: &str) -> Result<Shard> {
        if count == 0 {
            return Err(Error::invalid(origin, "shard count", count, "at least 1"));
        }
        if index == 0 || index > count {
            return Err(Error::invalid(
                origin,
                "shard",
                format!("{index}/{count}"),
                format!("I/N with 1 <= I <= N, here I in 1..={count}"),
            ));
        }
        Ok(Shard { index, count })
    }

    /// Parses `I/N` as written after `--shard`.
    pub fn parse(text: &str, origin: &str) -> Result<Shard> {
        let bad = || Error::invalid(origin, "shard", text, "I/N with 1 <= I <= N, e.g. 3/16");
        let (index, count) = text.split_once('/').ok_or_else(bad)?;
        let index = index.trim().parse().map_err(|_| bad())?;
        let count = count.trim().parse().map_err(|_| bad())?;
        Shard::new(index, count, origin)
    }

    /// The shard number, counted from 1.
    pub fn index(&self) -> usize {
        self.index
    }

    /// How many shards the sweep is split into.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Whether the case at `case_index` in the full case list belongs to this shard.
    pub fn contains(&self, case_index: usize) -> bool {
        case_index % self.count == self.index - 1
    }

    /// The cases of this shard, in case order.
    pub fn select<'a>(&self, cases: &'a [Case]) -> Vec<&'a Case> {
        cases.iter().filter(|c| self.contains(c.index)).collect()
    }

    /// The shard to run: `--shard` if given, else the scheduler's environment, else [`Shard::ALL`].
    ///
    /// `count` is `--shard-count`, needed with `JOB_COMPLETION_INDEX` (Kubernetes does not
    /// export the number of completions).
    pub fn resolve(flag: Option<&str>, count: Option<usize>, env: &ShardEnv) -> Result<Shard> {
        match flag {
            Some(text) => Shard::parse(text, "--shard"),
            None => Ok(env.shard(count)?.unwrap_or(Shard::ALL)),
        }
    }
}

impl FromStr for Shard {
    type Err = Error;

    fn from_str(text: &str) -> Result<Shard> {
        Shard::parse(text, "--shard")
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The scheduler variables that place a process in a job array, as raw strings.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ShardEnv {
    /// `SLURM_ARRAY_TASK_ID`: this task's id in the array.
    pub slurm_task_id: Option<String>,
    /// `SLURM_ARRAY_TASK_COUNT`: number of tasks in the array.
    pub slurm_task_count: Option<String>,
    /// `SLURM_ARRAY_TASK_MIN`: lowest task id (0 for `--array=0-15`, 1 for `--array=1-16`).
    pub slurm_task_min: Option<String>,
    /// `SLURM_ARRAY_TASK_STEP`: stride of the task ids (`--array=1-31:2`).
    pub slurm_task_step: Option<String>,
    /// `JOB_COMPLETION_INDEX`: 0-based index of a Kubernetes Indexed Job's pod.
    pub job_completion_index: Option<String>,
}

impl ShardEnv {
    /// Reads the variables of this process.
    pub fn from_process() -> ShardEnv {
        let var = |name| std::env::var(name).ok();
        ShardEnv {
            slurm_task_id: var("SLURM_ARRAY_TASK_ID"),
            slurm_task_count: var("SLURM_ARRAY_TASK_COUNT"),
            slurm_task_min: var("SLURM_ARRAY_TASK_MIN"),
            slurm_task_step: var("SLURM_ARRAY_TASK_STEP"),
            job_completion_index: var("JOB_COMPLETION_INDEX"),
        }
    }

    /// The shard these variables describe, `None` outside a job array.
    ///
    /// An explicit `count` takes precedence over `SLURM_ARRAY_TASK_COUNT`. Without
    /// `SLURM_ARRAY_TASK_MIN`, Slurm ids are taken to start at 1.
    pub fn shard(&self, count: Option<usize>) -> Result<Option<Shard>> {
        if let Some(id) = &self.slurm_task_id {
            let id = number("SLURM_ARRAY_TASK_ID", id)?;
            let count = match (count, &self.slurm_task_count) {
                (Some(count), _) => count,
                (None, Some(text)) => number("SLURM_ARRAY_TASK_COUNT", text)?,
                (None, None) => {
                    return Err(Error::invalid(
                        ENV_ORIGIN,
                        "SLURM_ARRAY_TASK_COUNT",
                        "unset",
                        "the array size, or pass --shard I/N",
                    ))
                }
            };
            let min = match &self.slurm_task_min {
                Some(text) => number("SLURM_ARRAY_TASK_MIN", text)?,
                None => 1,
            };
            let step = match &self.slurm_task_step {
                Some(text) => number("SLURM_ARRAY_TASK_STEP", text)?.max(1),
                None => 1,
            };
            let offset = id
                .checked_sub(min)
                .filter(|o| o % step == 0)
                .ok_or_else(|| {
                    Error::invalid(
                        ENV_ORIGIN,
                        "SLURM_ARRAY_TASK_ID",
                        id,
                        format!(
                            "an id of the range {min}, {}, ... (pass --shard I/N for other arrays)",
                            min + step
                        ),
                    )
                })?;
            return Shard::new(offset / step + 1, count, "SLURM_ARRAY_TASK_ID").map(Some);
        }
        if let Some(index) = &self.job_completion_index {
            let index = number("JOB_COMPLETION_INDEX", index)?;
            let count = count.ok_or_else(|| {
                Error::invalid(
                    ENV_ORIGIN,
                    "JOB_COMPLETION_INDEX",
                    index,
                    "set together with --shard-count N (the Job's completions)",
                )
            })?;
            return Shard::new(index + 1, count, "JOB_COMPLETION_INDEX").map(Some);
        }
        Ok(None)
    }
}

fn number(name: &str, text: &str) -> Result<usize> {
    text.trim()
        .parse()
        .map_err(|_| Error::invalid(ENV_ORIGIN, name, text, "a non-negative integer"))
}
