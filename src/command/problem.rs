//! What every command on a problem file takes: the problem as written with its overrides, and
//! the shorthand options on top; and the settings of a run that are not the problem's (the
//! results directory, the threads).

use std::path::{Path, PathBuf};

use super::Shorthands;
use crate::problem::ProblemDoc;
use crate::study::{self, Study};
use crate::{Error, Result};

/// The results directory when none is given (`--results`, Python's `results=`): `results`
/// under the current directory.
pub const RESULTS_DIR: &str = "results";

/// A problem file with its overrides (`--set`, Python's `load` and `with_`) and the shorthand
/// options given to the command.
#[derive(Debug, Clone)]
pub struct ProblemRequest {
    /// The problem as written, with its overrides applied in order.
    pub doc: ProblemDoc,
    /// `--kf`, `--cf`, `--rpm`, `--duration`.
    pub shorthands: Shorthands,
}

impl ProblemRequest {
    /// The problem with the shorthands applied after its overrides.
    pub fn resolved_doc(&self) -> Result<ProblemDoc> {
        let mut doc = self.doc.clone();
        self.shorthands.apply(&mut doc)?;
        Ok(doc)
    }

    /// The study `command` runs, its results files not named explicitly under `results`;
    /// overrides of sections it does not read are refused.
    pub fn study(&self, command: study::Command, results: &Path) -> Result<Study> {
        let mut study = Study::for_command(self.resolved_doc()?, command)?;
        study.results_dir = results.to_path_buf();
        Ok(study)
    }
}

/// Reads the problem file at `path` and applies `--set section.key=value` assignments in order.
pub fn load(path: &Path, assignments: &[String]) -> Result<ProblemDoc> {
    let mut doc = ProblemDoc::load(path)?;
    for assignment in assignments {
        doc.set_assignment(assignment)?;
    }
    Ok(doc)
}

/// Refuses a results directory given to `command`, which keeps no results files, so that an
/// option that would change nothing is never silently accepted.
pub fn refuse_results(command: &str, results: Option<&PathBuf>) -> Result<()> {
    match results {
        Some(dir) => Err(unread(
            command,
            "--results",
            dir.display(),
            "keeps no results files",
        )),
        None => Ok(()),
    }
}

/// The error for `option` (with `value`) given to `command`, which does not read it because
/// it `why`s.
pub(super) fn unread(
    command: &str,
    option: &str,
    value: impl std::fmt::Display,
    why: &str,
) -> Error {
    Error::invalid(
        option,
        option,
        value.to_string(),
        format!("`{command}` {why}, so {option} would change nothing: leave it out"),
    )
}

/// Most worker threads a run takes: far more than any machine's cores, far fewer than would
/// take seconds to start (each is an operating-system thread, started before the first drop).
pub const MAX_THREADS: usize = 1024;

/// Runs every parallel loop of this process on `threads` worker threads (`--threads`). The
/// results do not depend on it: each case and evaluation is computed alone and stored in case
/// order.
pub fn use_threads(threads: usize) -> Result<()> {
    if !(1..=MAX_THREADS).contains(&threads) {
        return Err(Error::invalid(
            "--threads",
            "--threads",
            threads.to_string(),
            format!("a whole number of threads from 1 to {MAX_THREADS}"),
        ));
    }
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build_global()
        .map_err(|e| Error::Internal {
            origin: "--threads".into(),
            key: "the thread pool".into(),
            value: threads.to_string(),
            expected: format!("a pool built once, before any run: {e}"),
        })
}
