//! Derivative-free minimisation over a box: Particle Swarm, Nelder-Mead, or the swarm followed by a
//! Nelder-Mead polish, all seeded and deterministic whatever the number of rayon threads.
//!
//! This layer knows nothing about rotors: the caller maps its design variables into the box
//! (log scales included) and supplies an expensive, possibly failing `Fn(&[f64]) -> Evaluation`.
//!
//! - **Budget**: `max_evals` counts distinct points requested (evaluated now or replayed from the
//!   log), never iterations; the last swarm generation may be cut short to stay within it.
//!   A swarm or simplex that only revisits known points for a while is stopped early.
//! - **Bounds**: the swarm clamps its particles into the box; Nelder-Mead works in sine
//!   coordinates `x = l (1 - s) + u s`, `s = (1 + sin z) / 2`, smooth and without flat regions,
//!   which reach a bound exactly, so a minimum on a bound is found on it.
//! - **Failures**: the caller's function reports failures with a large finite penalty; a
//!   non-finite objective is replaced by the evaluator's penalty and the reason recorded.
//! - **Determinism**: same options and seed, same outcome bit for bit, on any number of rayon
//!   threads; every point is evaluated at most once.
//! - **Resume**: with [`Evaluator::with_log`], a re-run with the same options replays the
//!   interrupted run from the log and continues it, calling the function only for what is missing.

mod evaluation;
mod evaluator;
mod generation;
mod log;
mod solvers;

use std::fmt;
use std::str::FromStr;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

pub use evaluation::Evaluation;
pub use evaluator::{Evaluator, Incumbent, Progress, DEFAULT_PENALTY};
pub use generation::{
    generate, local_round, Generated, RoundBest, Verified, ACTIVE_SET_TOLERANCE,
    LOCAL_STEP_FRACTION, MAX_ROUNDS,
};

use crate::{Error, Result};

/// Origin named in errors about optimiser options.
const ORIGIN: &str = "optimise options";

/// Most distinct points one optimisation may request.
///
/// The evaluator keeps every evaluation in memory (a cache that makes resume and revisits
/// free) and in its log; a million is some hundreds of MB for the records of a study and far
/// beyond what expensive evaluations allow, while a mistyped budget is refused at once.
pub const MAX_EVALS: usize = 1_000_000;

/// Which optimiser to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Method {
    /// Particle Swarm over the whole budget.
    #[serde(rename = "pso")]
    Pso,
    /// Nelder-Mead from the start point (or the box centre).
    #[serde(rename = "nelder-mead")]
    NelderMead,
    /// Particle Swarm with part of the budget, then Nelder-Mead from its best with the rest.
    #[default]
    #[serde(rename = "global-local")]
    GlobalThenLocal,
}

impl Method {
    /// The names accepted by [`Method::from_str`], in the order of the variants.
    pub const NAMES: [&'static str; 3] = ["pso", "nelder-mead", "global-local"];

    /// The method's name as written in options.
    pub fn name(self) -> &'static str {
        match self {
            Method::Pso => Self::NAMES[0],
            Method::NelderMead => Self::NAMES[1],
            Method::GlobalThenLocal => Self::NAMES[2],
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        [Method::Pso, Method::NelderMead, Method::GlobalThenLocal]
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| {
                Error::invalid(
                    ORIGIN,
                    "optimise.method",
                    format!("\"{s}\""),
                    format!("one of {}", Method::NAMES.join(", ")),
                )
            })
    }
}

/// How to optimise; every field has a default, so a config file may name only some.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OptimiseOptions {
    /// Which optimiser to run.
    pub method: Method,
    /// Seed of the swarm's random numbers.
    pub seed: u64,
    /// Most distinct points evaluated, over all stages.
    pub max_evals: usize,
    /// Swarm size; `None` for [`default_particles`] of the dimension.
    pub particles: Option<usize>,
    /// Share of `max_evals` given to the swarm by [`Method::GlobalThenLocal`], in (0, 1].
    pub global_fraction: f64,
    /// Initial Nelder-Mead simplex size as a fraction of the box width, in (0, 0.5].
    pub initial_step: f64,
    /// Start of [`Method::NelderMead`], in box coordinates; `None` for the box centre. (A
    /// study's `[optimise]` writes it in its design variables' units and maps it onto the box.)
    pub start: Option<Vec<f64>>,
}

impl Default for OptimiseOptions {
    fn default() -> Self {
        OptimiseOptions {
            method: Method::default(),
            seed: 0,
            max_evals: 200,
            particles: None,
            global_fraction: 0.6,
            initial_step: 0.1,
            start: None,
        }
    }
}

impl OptimiseOptions {
    /// Checks the options on their own; `origin_of` names where a key (`optimise.max_evals`,
    /// ...) came from, and an inconsistency between two keys names where each came from.
    pub fn validate(&self, origin_of: &dyn Fn(&str) -> String) -> Result<()> {
        let origin = |key: &str| origin_of(&format!("optimise.{key}"));
        // Two keys at odds: either may be the one to change.
        let both = |a: &str, b: &str| {
            let (a, b) = (origin(a), origin(b));
            if a == b {
                a
            } else {
                format!("{a} and {b}")
            }
        };
        if !(1..=MAX_EVALS).contains(&self.max_evals) {
            return Err(Error::invalid(
                origin("max_evals"),
                "optimise.max_evals",
                self.max_evals,
                format!("from 1 to {MAX_EVALS} evaluations"),
            ));
        }
        // The swarm is allocated whole; one larger than the budget could not even finish its
        // first generation.
        if let Some(particles) = self
            .particles
            .filter(|&p| !(2..=self.max_evals.max(2)).contains(&p))
        {
            return Err(Error::invalid(
                both("particles", "max_evals"),
                "optimise.particles",
                particles,
                format!(
                    "from 2 to optimise.max_evals = {}: a swarm larger than the budget cannot \
                     finish its first generation",
                    self.max_evals
                ),
            ));
        }
        if !(self.global_fraction > 0.0 && self.global_fraction <= 1.0) {
            return Err(Error::invalid(
                origin("global_fraction"),
                "optimise.global_fraction",
                self.global_fraction,
                "a fraction in (0, 1]",
            ));
        }
        if self.start.is_some() && self.method != Method::NelderMead {
            return Err(Error::invalid(
                both("start", "method"),
                "optimise.start",
                format!("(given, with method = \"{}\")", self.method),
                "a start only with method = \"nelder-mead\": the swarm starts at random, and \
                 global-local starts Nelder-Mead from the swarm's best",
            ));
        }
        if !(self.initial_step > 0.0 && self.initial_step <= 0.5) {
            return Err(Error::invalid(
                origin("initial_step"),
                "optimise.initial_step",
                self.initial_step,
                "a fraction of the box width in (0, 0.5]",
            ));
        }
        Ok(())
    }

    /// Checks the options against the box they will search.
    fn validate_for(&self, bounds: &Bounds, origin: &str) -> Result<()> {
        self.validate(&|_| origin.to_string())?;
        if let Some(start) = &self.start {
            if start.len() != bounds.dim() || !bounds.contains(start) {
                return Err(Error::invalid(
                    origin,
                    "optimise.start",
                    format!("{start:?}"),
                    format!(
                        "{} finite values within the bounds {:?} to {:?}",
                        bounds.dim(),
                        bounds.lower(),
                        bounds.upper()
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Swarm size for `dim` variables: 8 for two, 12 for three (`4 dim`, at least 8), enough to
/// cover a small box without spending the budget of expensive evaluations on one generation.
pub fn default_particles(dim: usize) -> usize {
    (4 * dim).max(8)
}

/// The search box, in the optimiser's coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Bounds {
    lower: Vec<f64>,
    upper: Vec<f64>,
}

impl Bounds {
    /// A box with `lower[i] < upper[i]`, all finite, in at least one dimension.
    pub fn new(lower: Vec<f64>, upper: Vec<f64>) -> Result<Self> {
        if lower.is_empty() || lower.len() != upper.len() {
            return Err(Error::invalid(
                "optimise bounds",
                "bounds",
                format!("{lower:?} to {upper:?}"),
                "as many lower as upper bounds, at least one",
            ));
        }
        for (i, (l, u)) in lower.iter().zip(&upper).enumerate() {
            if !(l.is_finite() && u.is_finite() && l < u) {
                return Err(Error::invalid(
                    "optimise bounds",
                    format!("bounds[{i}]"),
                    format!("{l} to {u}"),
                    "finite bounds with lower < upper",
                ));
            }
        }
        Ok(Bounds { lower, upper })
    }

    /// Lower bounds.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// Upper bounds.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// Number of variables.
    pub fn dim(&self) -> usize {
        self.lower.len()
    }

    /// Whether `x` has the box's dimension and lies in it, bounds included.
    pub fn contains(&self, x: &[f64]) -> bool {
        x.len() == self.dim()
            && x.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(v, (l, u))| l <= v && v <= u)
    }

    /// The centre of the box.
    pub fn centre(&self) -> Vec<f64> {
        self.lower
            .iter()
            .zip(&self.upper)
            .map(|(l, u)| 0.5 * (l + u))
            .collect()
    }
}

/// What an optimisation found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OptimiseOutcome<R> {
    /// The best point, in box coordinates.
    pub best_x: Vec<f64>,
    /// Its evaluation.
    pub best: Evaluation<R>,
    /// Distinct points requested, whether evaluated now or replayed from the log.
    pub evaluations: usize,
    /// Best objective after each of those points, in request order.
    pub history: Vec<f64>,
}

/// Minimises the evaluator's function over `bounds` as `options` say.
///
/// At most `options.max_evals` distinct points are requested through `evaluator`; with a log
/// that holds part of an earlier run with the same options, that run's path is replayed from the
/// cache and continued, so the outcome is the one the uninterrupted run would have had.
pub fn optimise<F, R>(
    evaluator: &Evaluator<'_, F, R>,
    bounds: &Bounds,
    options: &OptimiseOptions,
) -> Result<OptimiseOutcome<R>>
where
    F: Fn(&[f64]) -> Evaluation<R> + Sync,
    R: Serialize + DeserializeOwned + Clone + Send + Sync,
{
    options.validate_for(bounds, ORIGIN)?;
    let particles = options
        .particles
        .unwrap_or_else(|| default_particles(bounds.dim()));
    let first = evaluator.requested();
    let budget = options.max_evals;
    match options.method {
        Method::Pso => solvers::particle_swarm(evaluator, bounds, particles, options.seed, budget)?,
        Method::NelderMead => {
            let start = options.start.clone().unwrap_or_else(|| bounds.centre());
            solvers::nelder_mead(evaluator, bounds, &start, options.initial_step, budget)?;
        }
        Method::GlobalThenLocal => {
            let global =
                ((budget as f64 * options.global_fraction).round() as usize).clamp(1, budget);
            solvers::particle_swarm(evaluator, bounds, particles, options.seed, global)?;
            let used = evaluator.requested() - first;
            if let Some((start, _)) = evaluator.best() {
                solvers::nelder_mead(
                    evaluator,
                    bounds,
                    &start,
                    options.initial_step,
                    budget - used,
                )?;
            }
        }
    }
    // Options are validated to request at least one point, so a run without a best one
    // means the solver gave up before its first evaluation.
    let (best_x, best) = evaluator.best().ok_or_else(|| Error::Optimiser {
        method: options.method.to_string(),
        message: "no design point was evaluated".to_string(),
    })?;
    Ok(OptimiseOutcome {
        best_x,
        best,
        evaluations: evaluator.requested(),
        history: evaluator.history(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_names_parse_and_print_back() -> Result<()> {
        for name in Method::NAMES {
            assert_eq!(name.parse::<Method>()?.to_string(), name);
            let json = format!("\"{name}\"");
            assert_eq!(
                serde_json::from_str::<Method>(&json).ok(),
                Some(name.parse()?)
            );
        }
        assert_eq!(Method::default(), Method::GlobalThenLocal);
        Ok(())
    }

    #[test]
    fn unknown_method_lists_the_allowed_ones() {
        let err = "simplex".parse::<Method>().unwrap_err();
        assert!(matches!(err, Error::Invalid { .. }), "{err:?}");
        let text = err.to_string();
        assert!(text.contains("simplex"), "{text}");
        for name in Method::NAMES {
            assert!(text.contains(name), "{text}");
        }
    }

    #[test]
    fn options_deserialise_with_defaults_and_refuse_unknown_keys() {
        let options: OptimiseOptions =
            serde_json::from_str(r#"{"method": "pso", "max_evals": 50}"#).unwrap();
        assert_eq!(options.method, Method::Pso);
        assert_eq!(options.max_evals, 50);
        assert_eq!(options.seed, OptimiseOptions::default().seed);
        assert!(serde_json::from_str::<OptimiseOptions>(r#"{"max_eval": 50}"#).is_err());
    }

    #[test]
    fn invalid_options_name_their_key() {
        let bounds = Bounds::new(vec![0.0, 0.0], vec![1.0, 1.0]).unwrap();
        let cases = [
            (
                "optimise.max_evals",
                OptimiseOptions {
                    max_evals: 0,
                    ..Default::default()
                },
            ),
            (
                "optimise.particles",
                OptimiseOptions {
                    particles: Some(1),
                    ..Default::default()
                },
            ),
            (
                "optimise.global_fraction",
                OptimiseOptions {
                    global_fraction: 0.0,
                    ..Default::default()
                },
            ),
            (
                "optimise.global_fraction",
                OptimiseOptions {
                    global_fraction: f64::NAN,
                    ..Default::default()
                },
            ),
            (
                "optimise.initial_step",
                OptimiseOptions {
                    initial_step: 0.7,
                    ..Default::default()
                },
            ),
            (
                "optimise.start",
                OptimiseOptions {
                    start: Some(vec![0.5, 1.5]),
                    method: Method::NelderMead,
                    ..Default::default()
                },
            ),
            (
                "optimise.start",
                OptimiseOptions {
                    start: Some(vec![0.5]),
                    method: Method::NelderMead,
                    ..Default::default()
                },
            ),
            (
                "optimise.start",
                OptimiseOptions {
                    start: Some(vec![0.5, 0.5]),
                    method: Method::Pso,
                    ..Default::default()
                },
            ),
        ];
        for (key, options) in cases {
            match options.validate_for(&bounds, "test.toml") {
                Err(Error::Invalid { key: k, origin, .. }) => {
                    assert_eq!((k.as_str(), origin.as_str()), (key, "test.toml"));
                }
                other => panic!("{key}: {other:?}"),
            }
        }
        assert!(OptimiseOptions::default()
            .validate_for(&bounds, "test.toml")
            .is_ok());
    }

    #[test]
    fn bounds_must_be_finite_ordered_and_matched() {
        assert!(Bounds::new(vec![], vec![]).is_err());
        assert!(Bounds::new(vec![0.0], vec![1.0, 2.0]).is_err());
        assert!(Bounds::new(vec![1.0], vec![1.0]).is_err());
        assert!(Bounds::new(vec![f64::NEG_INFINITY], vec![1.0]).is_err());
        let bounds = Bounds::new(vec![-1.0, 0.0], vec![1.0, 4.0]).unwrap();
        assert_eq!(bounds.centre(), [0.0, 2.0]);
        assert!(bounds.contains(&[1.0, 0.0]));
        assert!(!bounds.contains(&[1.0, f64::NAN]));
    }

    #[test]
    fn default_swarm_is_small_for_few_variables() {
        assert_eq!(default_particles(2), 8);
        assert_eq!(default_particles(3), 12);
    }
}
