//! Progress of long runs, told to an observer that the caller passes in (as argmin's
//! `core/observers` are): the library never draws a bar or writes to the terminal itself.

/// Something a long run has to tell about itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event<'a> {
    /// A stage of a longer job begins, e.g. "sweep (resumes from existing results)".
    Stage(&'a str),
    /// Sweep cases of the shard finished, out of the shard's total; `done` counts the cases
    /// found already in the results file as well.
    Cases {
        /// Cases finished.
        done: usize,
        /// Cases of the shard.
        total: usize,
    },
    /// Designs requested by the optimiser so far, out of its budget, with the best objective.
    Evaluations {
        /// Distinct designs requested (evaluated now or replayed from the log).
        requested: usize,
        /// Most designs the run may request.
        budget: usize,
        /// Best objective so far.
        best: f64,
        /// The round of scenario generation under way (1, 2, ...), 0 for a study without.
        round: usize,
    },
    /// The sweep or optimisation that was being reported on has ended.
    Finished,
}

/// Receives the [`Event`]s of a run; called from worker threads, hence `Sync`.
pub trait Observer: Sync {
    /// Takes one event.
    fn observe(&self, event: &Event<'_>);

    /// Whether the caller wants the run to stop: a run asks before each case it starts, and
    /// stops with [`crate::Error::Stopped`] once the cases under way are stored.
    fn should_stop(&self) -> bool {
        false
    }
}

/// An observer that ignores everything: for tests, benches and batch use.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl Observer for Quiet {
    fn observe(&self, _: &Event<'_>) {}
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use std::sync::Mutex;

    /// Keeps every event it is told, in order, with stage names owned.
    #[derive(Debug, Default)]
    pub(crate) struct Recorder(pub(crate) Mutex<Vec<Recorded>>);

    /// An [`Event`] with its stage name owned, so it can outlive the call.
    #[derive(Debug, Clone, PartialEq)]
    pub(crate) enum Recorded {
        Stage(String),
        Cases(usize, usize),
        Evaluations(usize, usize, f64, usize),
        Finished,
    }

    impl Observer for Recorder {
        fn observe(&self, event: &Event<'_>) {
            let recorded = match *event {
                Event::Stage(name) => Recorded::Stage(name.to_string()),
                Event::Cases { done, total } => Recorded::Cases(done, total),
                Event::Evaluations {
                    requested,
                    budget,
                    best,
                    round,
                } => Recorded::Evaluations(requested, budget, best, round),
                Event::Finished => Recorded::Finished,
            };
            self.0.lock().unwrap().push(recorded);
        }
    }
}
