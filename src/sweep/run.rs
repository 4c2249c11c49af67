//! Evaluating the pending cases of a shard in parallel, each result stored as it completes.

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use super::grid::Case;
use super::shard::Shard;
use super::store::{Row, Store};
use crate::progress::{Event, Observer};
use crate::{Error, Result};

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
/// completes, and tells `observer` how many cases of the shard are done after each.
///
/// Each case is evaluated on its own, so the rows do not depend on the number of threads; only
/// their order in the file does.
pub fn run_sweep<F>(
    cases: &[Case],
    shard: Shard,
    store: &Store,
    evaluate: F,
    observer: &dyn Observer,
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
    let total = mine.len();
    let done = AtomicUsize::new(skipped);
    observer.observe(&Event::Cases {
        done: skipped,
        total,
    });
    let outcome = pending.par_iter().try_for_each(|case| {
        // An error ends the parallel loop at once: no worker starts another case after it.
        if observer.should_stop() {
            return Err(Error::Stopped);
        }
        store.append(case, evaluate(case))?;
        let done = done.fetch_add(1, Ordering::Relaxed) + 1;
        observer.observe(&Event::Cases { done, total });
        Ok(())
    });
    observer.observe(&Event::Finished);
    outcome.map(|()| RunSummary {
        shard_cases: total,
        skipped,
        evaluated: pending.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::Scenario;
    use crate::progress::tests::{Recorded, Recorder};
    use crate::sweep::{SweepSpec, TableHeader};

    #[test]
    fn a_run_tells_its_observer_every_finished_case() -> Result<()> {
        let spec = SweepSpec::from_toml(
            "[sweep]\n[[sweep.axis]]\nkey = \"a.b\"\nmin = 0.0\nmax = 1.0\npoints = 3\n",
            "p.toml",
        )?;
        let cases = spec.cases("p.toml", &[Scenario::nominal()])?;
        let dir = tempfile::tempdir().unwrap();
        let header = TableHeader::new("h", "p.toml", spec.keys(), vec!["v".into()])?;
        let store = Store::open(&dir.path().join("r.csv"), header, None, None)?;
        let recorder = Recorder::default();
        run_sweep(&cases, Shard::ALL, &store, |_| vec!["1".into()], &recorder)?;
        let seen = recorder.0.into_inner().unwrap();
        let mut counts: Vec<usize> = seen
            .iter()
            .filter_map(|e| match e {
                Recorded::Cases(done, 3) => Some(*done),
                _ => None,
            })
            .collect();
        // Cases finish in any order on several threads, but each count is told once.
        counts.sort_unstable();
        assert_eq!(counts, [0, 1, 2, 3]);
        assert_eq!(seen.last(), Some(&Recorded::Finished));
        Ok(())
    }
}
