//! Derivative-free minimisation over a box: Particle Swarm, Nelder-Mead, or the swarm followed by a
//! Nelder-Mead polish, all seeded and deterministic whatever the number of rayon threads.
//!
//! This layer knows nothing about rotors: the caller maps its design variables into the box
//! (log scales included) and supplies an expensive, possibly failing `Fn(&[f64]) -> Evaluation`.
//! Budgets count distinct evaluated points, never iterations.

mod evaluator;
mod log;

pub use evaluator::{progress_bar, Evaluation, Evaluator, Progress, DEFAULT_PENALTY};
