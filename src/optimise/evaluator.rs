//! Evaluation of design points for the optimisers: a cache so that no point is evaluated twice,
//! parallel batches whose results do not depend on the number of threads, an append-only log to
//! resume from, and the running best.

use std::collections::HashMap;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};

use rayon::prelude::*;
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::evaluation::Evaluation;
use super::log::EvaluationLog;
use crate::{Error, Result};

/// Objective given to an evaluation whose objective is not finite, unless the caller sets another.
pub const DEFAULT_PENALTY: f64 = 1e12;

/// What a progress callback is told after each batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Distinct points requested so far (the budget used).
    pub requested: usize,
    /// Points evaluated by calling the function in this run.
    pub fresh: usize,
    /// Best objective so far.
    pub best: f64,
}

/// The best objective an evaluator had found before the batch under way: for a function that
/// may stop evaluating a point as soon as it is proven worse (branch and bound). The evaluator
/// sets it before each batch and the function reads it, so a batch sees one value whatever
/// the number of threads; infinite before the first result.
#[derive(Debug)]
pub struct Incumbent(AtomicU64);

impl Default for Incumbent {
    fn default() -> Self {
        Incumbent(AtomicU64::new(f64::INFINITY.to_bits()))
    }
}

impl Incumbent {
    /// The best objective before the batch under way.
    pub fn get(&self) -> f64 {
        f64::from_bits(self.0.load(Ordering::Relaxed))
    }

    fn set(&self, objective: f64) {
        self.0.store(objective.to_bits(), Ordering::Relaxed);
    }
}

/// A progress callback.
type ProgressFn<'a> = Box<dyn Fn(&Progress) + Send + Sync + 'a>;

/// Whether the caller wants the run to stop, asked before each evaluation starts.
type StopFn<'a> = Box<dyn Fn() -> bool + Send + Sync + 'a>;

/// An evaluation of a batch that ran: its slot, its result and whether its log line was written.
type Finished<R> = (usize, Evaluation<R>, Result<()>);

/// Why a logged point and its evaluation cannot have been written by this run, if they cannot.
type ReplayCheck<'a, R> = Box<dyn Fn(&[f64], &Evaluation<R>) -> Option<String> + Send + Sync + 'a>;

/// Cache key: the exact bit patterns of a point, so that only truly identical points are shared.
type Key = Vec<u64>;

/// A cached evaluation.
struct Entry<R> {
    evaluation: Evaluation<R>,
    /// Whether an optimiser has asked for this point; loaded points start unrequested, so that
    /// replaying them on resume counts against the budget exactly as in the original run.
    requested: bool,
}

/// Everything that changes as points are evaluated.
struct State<R> {
    cache: HashMap<Key, Entry<R>>,
    loaded: usize,
    fresh: usize,
    history: Vec<f64>,
    best: Option<(Vec<f64>, Evaluation<R>)>,
}

impl<R> Default for State<R> {
    fn default() -> Self {
        State {
            cache: HashMap::new(),
            loaded: 0,
            fresh: 0,
            history: Vec::new(),
            best: None,
        }
    }
}

/// Wraps an expensive, possibly failing objective function `Fn(&[f64]) -> Evaluation<R>`,
/// `R` being the caller's typed record of the point.
///
/// Every distinct point (by bit pattern) is evaluated at most once; batches are evaluated in
/// parallel with rayon, yet the evaluations, their order in the history and every result are the
/// same with one thread or many. One evaluator serves one optimisation run: its history and best
/// span every point requested through it.
pub struct Evaluator<'a, F, R> {
    function: F,
    penalty: f64,
    /// The least objective `function` can return; a logged one below it is refused.
    least: f64,
    /// Held for a whole batch, which keeps concurrent batches from evaluating a point twice.
    state: Mutex<State<R>>,
    log: Option<Mutex<EvaluationLog>>,
    progress: Option<ProgressFn<'a>>,
    stop: Option<StopFn<'a>>,
    replay_check: Option<ReplayCheck<'a, R>>,
    incumbent: Option<&'a Incumbent>,
}

impl<F, R> std::fmt::Debug for Evaluator<'_, F, R> {
    /// The counters only: the cache may hold thousands of records.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let state = lock(&self.state);
        f.debug_struct("Evaluator")
            .field("penalty", &self.penalty)
            .field("requested", &state.history.len())
            .field("fresh", &state.fresh)
            .field("loaded", &state.loaded)
            .field("log", &self.log)
            .finish_non_exhaustive()
    }
}

impl<'a, F, R> Evaluator<'a, F, R>
where
    F: Fn(&[f64]) -> Evaluation<R> + Sync,
    R: Serialize + DeserializeOwned + Clone + Send + Sync,
{
    /// An evaluator without log or progress report, with the [`DEFAULT_PENALTY`].
    pub fn new(function: F) -> Self {
        Evaluator {
            function,
            penalty: DEFAULT_PENALTY,
            least: f64::NEG_INFINITY,
            state: Mutex::new(State::default()),
            log: None,
            progress: None,
            stop: None,
            replay_check: None,
            incumbent: None,
        }
    }

    /// Sets the objective that replaces a non-finite one.
    pub fn with_penalty(mut self, penalty: f64) -> Result<Self> {
        if !penalty.is_finite() {
            return Err(Error::invalid(
                "optimise",
                "optimise.penalty",
                penalty,
                "a finite number, larger than any objective of a working design",
            ));
        }
        self.penalty = penalty;
        Ok(self)
    }

    /// Sets the least objective the function can return (0 for a sum of non-negative terms),
    /// so that a log holding a smaller one, which the function cannot have written, is
    /// refused rather than replayed; set it before [`Evaluator::with_log`].
    pub fn with_least_objective(mut self, least: f64) -> Self {
        self.least = least;
        self
    }

    /// Sets what else a logged evaluation must satisfy to be replayed (its point inside the
    /// search space, its record agreeing with its point and objective): `check` says why one
    /// does not, and the log is refused at its line. Set it before [`Evaluator::with_log`].
    pub fn with_replay_check(
        mut self,
        check: impl Fn(&[f64], &Evaluation<R>) -> Option<String> + Send + Sync + 'a,
    ) -> Self {
        self.replay_check = Some(Box::new(check));
        self
    }

    /// Appends every evaluation to the JSON Lines log at `path`, first loading the evaluations
    /// it already holds into the cache; `identity` names the problem and must match the log's.
    /// A logged objective below the least one, or a failure not at the penalty, is refused.
    pub fn with_log(mut self, path: impl AsRef<Path>, identity: &str) -> Result<Self> {
        let (log, logged) = EvaluationLog::open(path.as_ref(), identity)?;
        for entry in &logged {
            let objective = entry.evaluation.objective;
            let why = if objective < self.least {
                Some(format!(
                    "below {}, the least this objective can be",
                    self.least
                ))
            } else if entry.evaluation.failed.is_some() && objective != self.penalty {
                Some(format!(
                    "a failed evaluation, whose objective is the penalty {}",
                    self.penalty
                ))
            } else {
                self.replay_check
                    .as_ref()
                    .and_then(|check| check(&entry.x, &entry.evaluation))
            };
            if let Some(why) = why {
                return Err(Error::Parse {
                    origin: format!("{}:{}", path.as_ref().display(), entry.line),
                    message: format!(
                        "objective {objective} cannot have been logged by this run: {why}; \
                         the log was edited or damaged: delete it (or pass another --log) to \
                         evaluate its designs again"
                    ),
                });
            }
        }
        let state = self.state.get_mut().unwrap_or_else(PoisonError::into_inner);
        for entry in logged {
            let fresh = state
                .cache
                .insert(
                    key(&entry.x),
                    Entry {
                        evaluation: entry.evaluation,
                        requested: false,
                    },
                )
                .is_none();
            state.loaded += usize::from(fresh);
        }
        self.log = Some(Mutex::new(log));
        Ok(self)
    }

    /// Calls `callback` after each batch: the caller's progress observer.
    pub fn with_progress(mut self, callback: impl Fn(&Progress) + Send + Sync + 'a) -> Self {
        self.progress = Some(Box::new(callback));
        self
    }

    /// Asks `stop` before each evaluation starts: once it says so, no evaluation starts, those
    /// under way are logged, and the batch ends with [`Error::Stopped`]. The log then holds
    /// what a kill at that moment leaves, so a resumed run gives the uninterrupted result.
    pub fn with_stop(mut self, stop: impl Fn() -> bool + Send + Sync + 'a) -> Self {
        self.stop = Some(Box::new(stop));
        self
    }

    /// Tells `incumbent` the best objective so far before each batch, for a function that
    /// reads it.
    pub fn with_incumbent(mut self, incumbent: &'a Incumbent) -> Self {
        self.incumbent = Some(incumbent);
        self
    }

    /// Evaluates `points` (in parallel, each distinct point at most once ever), in their order.
    pub fn evaluate_batch(&self, points: &[Vec<f64>]) -> Result<Vec<Evaluation<R>>> {
        // Without a limit every point is admitted, so nothing is dropped by the flatten.
        Ok(self
            .evaluate_within(points, usize::MAX)?
            .into_iter()
            .flatten()
            .collect())
    }

    /// Like [`Evaluator::evaluate_batch`], but stops requesting new points once `limit` distinct
    /// points have been requested in all: those beyond it come back as `None`, unevaluated.
    ///
    /// Points are admitted in order of first appearance, so the cut falls at the same place
    /// whatever the number of threads.
    pub(crate) fn evaluate_within(
        &self,
        points: &[Vec<f64>],
        limit: usize,
    ) -> Result<Vec<Option<Evaluation<R>>>> {
        let mut guard = lock(&self.state);
        let state = &mut *guard;

        let mut slot_of: HashMap<Key, usize> = HashMap::new();
        let mut distinct: Vec<(Key, &[f64])> = Vec::new();
        let slots: Vec<usize> = points
            .iter()
            .map(|point| {
                let key = key(point);
                *slot_of.entry(key.clone()).or_insert_with(|| {
                    distinct.push((key, point));
                    distinct.len() - 1
                })
            })
            .collect();

        let mut admitted = vec![false; distinct.len()];
        let mut jobs = Vec::new();
        let mut requested = state.history.len();
        for (slot, (key, _)) in distinct.iter().enumerate() {
            let known = state.cache.get(key).map(|entry| entry.requested);
            if known != Some(true) {
                if requested >= limit {
                    continue;
                }
                // A point is logged under its place in the order of requests: the place it
                // had in an interrupted run too, so that the resumed log is the same log.
                if known.is_none() {
                    jobs.push((slot, requested as u64));
                }
                requested += 1;
            }
            admitted[slot] = true;
        }

        if let Some(incumbent) = self.incumbent {
            incumbent.set(
                state
                    .best
                    .as_ref()
                    .map_or(f64::INFINITY, |(_, b)| b.objective),
            );
        }
        // Each result is logged as soon as it exists, so a kill loses at most the running ones.
        let results: Vec<Option<Finished<R>>> = jobs
            .par_iter()
            .map(|&(slot, seq)| {
                if self.stop.as_ref().is_some_and(|stop| stop()) {
                    return None;
                }
                let x = distinct[slot].1;
                let evaluation = self.sanitise((self.function)(x));
                let logged = match &self.log {
                    Some(log) => lock(log).append(seq, x, &evaluation),
                    None => Ok(()),
                };
                Some((slot, evaluation, logged))
            })
            .collect();

        let stopped = results.iter().any(Option::is_none);
        let mut first_error = None;
        for (slot, evaluation, logged) in results.into_iter().flatten() {
            state.fresh += 1;
            let entry = Entry {
                evaluation,
                requested: false,
            };
            state.cache.insert(distinct[slot].0.clone(), entry);
            if let Err(error) = logged {
                first_error.get_or_insert(error);
            }
        }
        if let Some(error) = first_error {
            return Err(error);
        }
        // What was evaluated is cached and logged; the history and the best wait for the
        // whole batch, which the resumed run evaluates.
        if stopped {
            return Err(Error::Stopped);
        }

        for ((key, x), _) in distinct.iter().zip(&admitted).filter(|(_, &a)| a) {
            let Some(entry) = state.cache.get_mut(key) else {
                continue;
            };
            if entry.requested {
                continue;
            }
            entry.requested = true;
            let improves = state
                .best
                .as_ref()
                .is_none_or(|(_, best)| entry.evaluation.objective < best.objective);
            if improves {
                state.best = Some((x.to_vec(), entry.evaluation.clone()));
            }
            let best = state
                .best
                .as_ref()
                .map_or(f64::INFINITY, |(_, b)| b.objective);
            state.history.push(best);
        }

        if let (Some(callback), Some((_, best))) = (&self.progress, &state.best) {
            callback(&Progress {
                requested: state.history.len(),
                fresh: state.fresh,
                best: best.objective,
            });
        }

        Ok(slots
            .iter()
            .map(|&slot| {
                admitted[slot]
                    .then(|| state.cache.get(&distinct[slot].0))
                    .flatten()
                    .map(|entry| entry.evaluation.clone())
            })
            .collect())
    }

    /// Makes the objective finite and the record exactly what a resumed run will read back.
    fn sanitise(&self, mut evaluation: Evaluation<R>) -> Evaluation<R> {
        if !evaluation.objective.is_finite() {
            let reason = format!(
                "objective was {}, replaced by the penalty {:e}",
                evaluation.objective, self.penalty
            );
            evaluation.failed = Some(match evaluation.failed.take() {
                Some(cause) => format!("{cause}; {reason}"),
                None => reason,
            });
            evaluation.objective = self.penalty;
        }
        // serde_json may read a float back one ulp off: the run that evaluates a point must
        // continue with the value a resumed run will load from the log.
        let reread = serde_json::to_string(&evaluation.record)
            .ok()
            .and_then(|text| serde_json::from_str(&text).ok());
        if let Some(reread) = reread {
            evaluation.record = reread;
        }
        evaluation
    }
}

impl<F, R: Clone> Evaluator<'_, F, R> {
    /// Distinct points evaluated in this run plus those loaded from the log.
    pub fn evaluations(&self) -> usize {
        let state = lock(&self.state);
        state.fresh + state.loaded
    }

    /// Points evaluated by calling the function in this run.
    pub fn fresh_evaluations(&self) -> usize {
        lock(&self.state).fresh
    }

    /// Distinct points the optimisers have requested (from the cache or evaluated): the budget used.
    pub fn requested(&self) -> usize {
        lock(&self.state).history.len()
    }

    /// Best objective after each requested point, in request order.
    pub fn history(&self) -> Vec<f64> {
        lock(&self.state).history.clone()
    }

    /// `count` of every requested point's record, summed (e.g. the drops behind each).
    pub fn sum_requested(&self, count: impl Fn(&R) -> usize) -> usize {
        lock(&self.state)
            .cache
            .values()
            .filter(|e| e.requested)
            .map(|e| count(&e.evaluation.record))
            .sum()
    }

    /// The best requested point and its evaluation (the first one on ties).
    pub fn best(&self) -> Option<(Vec<f64>, Evaluation<R>)> {
        lock(&self.state).best.clone()
    }
}

/// The cache key of a point.
fn key(x: &[f64]) -> Key {
    x.iter().map(|v| v.to_bits()).collect()
}

/// Locks `mutex`, carrying on after a panic elsewhere: the data stay consistent because every
/// update completes before anything that can panic.
fn lock<T>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(PoisonError::into_inner)
}

#[cfg(test)]
mod tests;
