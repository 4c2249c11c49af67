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
        if count == Some(0) {
            return Err(Error::invalid(
                "--shard-count",
                "shard count",
                0,
                "at least 1 (the number of shards)",
            ));
        }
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
            let step =
                match &self.slurm_task_step {
                    Some(text) => match number("SLURM_ARRAY_TASK_STEP", text)? {
                        0 => return Err(Error::invalid(
                            ENV_ORIGIN,
                            "SLURM_ARRAY_TASK_STEP",
                            text,
                            "the stride of the array's task ids, 1 or more (Slurm sets it only \
                             for `--array=A-B:STEP`); unset it, or pass --shard I/N",
                        )),
                        step => step,
                    },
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Scenario;
    use crate::sweep::SweepSpec;

    fn slurm(id: &str, count: &str, min: Option<&str>) -> ShardEnv {
        ShardEnv {
            slurm_task_id: Some(id.to_string()),
            slurm_task_count: Some(count.to_string()),
            slurm_task_min: min.map(str::to_string),
            ..ShardEnv::default()
        }
    }

    #[test]
    fn shards_partition_the_cases() {
        let text = "[sweep]\n[[sweep.axis]]\nkey = \"a\"\nmin = 0\nmax = 1\npoints = 7\n\
                    [[sweep.axis]]\nkey = \"b\"\nmin = 1\nmax = 2\npoints = 5\n";
        let spec = SweepSpec::from_toml(text, "p.toml").unwrap();
        let cases = spec.cases("p.toml", &[Scenario::nominal()]).unwrap();
        for count in [1, 2, 3, 4, 16, 40] {
            let mut seen = vec![0; cases.len()];
            for index in 1..=count {
                let shard = Shard::new(index, count, "test").unwrap();
                let mine = shard.select(&cases);
                // Balanced: sizes differ by at most one.
                assert!(
                    mine.len() == cases.len() / count || mine.len() == cases.len().div_ceil(count)
                );
                for case in mine {
                    seen[case.index] += 1;
                }
            }
            assert!(seen.iter().all(|&n| n == 1), "count {count}: {seen:?}");
        }
    }

    #[test]
    fn shard_strings_parse_and_bad_ones_are_rejected() {
        assert_eq!(
            "3/16".parse::<Shard>().unwrap(),
            Shard::new(3, 16, "t").unwrap()
        );
        assert_eq!(Shard::parse("1/1", "t").unwrap(), Shard::ALL);
        assert_eq!(Shard::parse("16/16", "t").unwrap().to_string(), "16/16");
        for bad in ["0/4", "5/4", "a/b", "3", "1/0", "-1/4", "", "2/4/8"] {
            match Shard::parse(bad, "--shard") {
                Err(Error::Invalid { origin, .. }) => assert_eq!(origin, "--shard"),
                other => panic!("{bad:?} gave {other:?}"),
            }
        }
    }

    #[test]
    fn slurm_ids_are_normalised_by_task_min() {
        let shard = |env: ShardEnv| env.shard(None).unwrap().unwrap();
        assert_eq!(
            shard(slurm("1", "16", None)),
            Shard::new(1, 16, "t").unwrap()
        );
        assert_eq!(
            shard(slurm("16", "16", None)),
            Shard::new(16, 16, "t").unwrap()
        );
        assert_eq!(
            shard(slurm("0", "16", Some("0"))),
            Shard::new(1, 16, "t").unwrap()
        );
        assert_eq!(
            shard(slurm("15", "16", Some("0"))),
            Shard::new(16, 16, "t").unwrap()
        );
        assert_eq!(
            shard(slurm("7", "4", Some("5"))),
            Shard::new(3, 4, "t").unwrap()
        );
        let stepped = ShardEnv {
            slurm_task_step: Some("2".to_string()),
            ..slurm("5", "16", Some("1"))
        };
        assert_eq!(shard(stepped), Shard::new(3, 16, "t").unwrap());
        let no_stride = ShardEnv {
            slurm_task_step: Some("0".to_string()),
            ..slurm("5", "16", Some("1"))
        };
        let err = no_stride.shard(None).unwrap_err().to_string();
        assert!(err.contains("SLURM_ARRAY_TASK_STEP` = 0"), "{err}");
        assert!(
            slurm("0", "16", None).shard(None).is_err(),
            "0 with ids from 1"
        );
        assert!(slurm("16", "16", Some("0")).shard(None).is_err());
        assert!(slurm("x", "16", None).shard(None).is_err());
        let without_count = ShardEnv {
            slurm_task_count: None,
            ..slurm("2", "", None)
        };
        assert!(without_count.shard(None).is_err());
        assert_eq!(
            without_count.shard(Some(4)).unwrap(),
            Some(Shard::new(2, 4, "t").unwrap())
        );
    }

    #[test]
    fn job_completion_index_is_zero_based_and_needs_a_count() {
        let env = ShardEnv {
            job_completion_index: Some("0".to_string()),
            ..ShardEnv::default()
        };
        assert_eq!(
            env.shard(Some(8)).unwrap(),
            Some(Shard::new(1, 8, "t").unwrap())
        );
        let last = ShardEnv {
            job_completion_index: Some("7".to_string()),
            ..ShardEnv::default()
        };
        assert_eq!(
            last.shard(Some(8)).unwrap(),
            Some(Shard::new(8, 8, "t").unwrap())
        );
        assert!(last.shard(Some(7)).is_err());
        match env.shard(None).unwrap_err() {
            Error::Invalid { key, .. } => assert_eq!(key, "JOB_COMPLETION_INDEX"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn flag_wins_over_environment_which_wins_over_all() {
        let env = slurm("2", "4", None);
        assert_eq!(
            Shard::resolve(Some("1/2"), None, &env).unwrap(),
            Shard::new(1, 2, "t").unwrap()
        );
        assert_eq!(
            Shard::resolve(None, None, &env).unwrap(),
            Shard::new(2, 4, "t").unwrap()
        );
        assert_eq!(
            Shard::resolve(None, None, &ShardEnv::default()).unwrap(),
            Shard::ALL
        );
    }
}
