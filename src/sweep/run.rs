//! Evaluating the pending cases of a shard in parallel, each result stored as it completes.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use super::grid::Case;
use super::shard::Shard;
use super::store::{Row, Store};
use crate::Result;

/// What a run did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunSummary {
    /// Cases belonging to the shard.
    pub shard_cases: usize,
    /// Of those, cases already in the results file, skipped.
    pub skipped: usize,
    /// Cases evaluated and stored by this run.
    pub evaluated: usize,
}

/// Evaluates the cases of `shard` not yet in `store` on rayon's pool, appending each row as it
/// completes; with `progress`, shows a bar on stderr.
///
/// Each case is evaluated on its own, so the rows do not depend on the number of threads; only
/// their order in the file does.
pub fn run_sweep<F>(
    cases: &[Case],
    shard: Shard,
    store: &Store,
    evaluate: F,
    progress: bool,
) -> Result<RunSummary>
where
    F: Fn(&Case) -> Row + Sync,
{
    let mine = shard.select(cases);
    let mut pending = Vec::with_capacity(mine.len());
    for case in &mine {
        if !store.is_done(&case.id)? {
            pending.push(*case);
        }
    }
    let skipped = mine.len() - pending.len();
    let bar = if progress {
        ProgressBar::with_draw_target(Some(mine.len() as u64), ProgressDrawTarget::stderr())
            .with_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{bar:40}] {pos}/{len} cases, {eta} left",
                )
                .expect("the progress template is valid"),
            )
    } else {
        ProgressBar::hidden()
    };
    bar.set_position(skipped as u64);
    let outcome = pending.par_iter().try_for_each(|case| {
        store.append(case, evaluate(case))?;
        bar.inc(1);
        Ok(())
    });
    match outcome {
        Ok(()) => bar.finish(),
        Err(_) => bar.abandon(),
    }
    outcome.map(|()| RunSummary {
        shard_cases: mine.len(),
        skipped,
        evaluated: pending.len(),
    })
}
