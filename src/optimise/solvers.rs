//! argmin's Particle Swarm and Nelder-Mead, driven through an [`Evaluator`] under an evaluation
//! budget.
//!
//! argmin counts iterations, not evaluations, and has no notion of a budget; so the cost
//! function given to argmin refuses, with an error that stops the executor, the first point
//! beyond the budget. The evaluator keeps every point and the best, so nothing is lost by the
//! abrupt stop.

use std::borrow::Borrow;
use std::sync::atomic::{AtomicUsize, Ordering};

use argmin::core::{CostFunction, Executor, SyncAlias};
use argmin::solver::neldermead::NelderMead;
use argmin::solver::particleswarm::ParticleSwarm;
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::evaluation::Evaluation;
use super::evaluator::Evaluator;
use super::Bounds;
use crate::{Error, Result};

/// How many consecutive requests of already-known points end a run: a swarm or simplex that has
/// collapsed onto evaluated points would otherwise loop for ever without using its budget.
const STALL_ROUNDS: usize = 10;

/// The budget is spent.
#[derive(Debug, thiserror::Error)]
#[error("evaluation budget exhausted")]
struct BudgetExhausted;

/// The optimiser keeps asking for known points only.
#[derive(Debug, thiserror::Error)]
#[error("no new design point in {0} consecutive requests")]
struct Stalled(usize);

/// The cost function argmin sees.
struct Objective<'a, 'e, F, R> {
    evaluator: &'a Evaluator<'e, F, R>,
    /// Maximum of [`Evaluator::requested`] this run may reach.
    limit: usize,
    /// Maps solver coordinates into the box; `None` when the solver works in the box itself.
    transform: Option<SinBox<'a>>,
    /// Consecutive requested points that were all known already.
    idle: AtomicUsize,
    idle_limit: usize,
}

impl<'a, 'e, F, R> Objective<'a, 'e, F, R>
where
    F: Fn(&[f64]) -> Evaluation<R> + Sync,
    R: Serialize + DeserializeOwned + Clone + Send + Sync,
{
    fn new(
        evaluator: &'a Evaluator<'e, F, R>,
        budget: usize,
        transform: Option<SinBox<'a>>,
        idle_limit: usize,
    ) -> Self {
        Objective {
            limit: evaluator.requested().saturating_add(budget),
            evaluator,
            transform,
            idle: AtomicUsize::new(0),
            idle_limit,
        }
    }

    fn costs(&self, params: &[&Vec<f64>]) -> Result<Vec<f64>, argmin::core::Error> {
        let points: Vec<Vec<f64>> = params
            .iter()
            .map(|p| match &self.transform {
                Some(transform) => transform.x_of(p),
                None => p.to_vec(),
            })
            .collect();
        let before = self.evaluator.requested();
        let results = self
            .evaluator
            .evaluate_within(&points, self.limit)
            .map_err(argmin::core::Error::new)?;
        if self.evaluator.requested() == before {
            let idle = self.idle.fetch_add(points.len(), Ordering::Relaxed) + points.len();
            if idle >= self.idle_limit {
                return Err(argmin::core::Error::new(Stalled(idle)));
            }
        } else {
            self.idle.store(0, Ordering::Relaxed);
        }
        results
            .into_iter()
            .map(|r| {
                r.map(|e| e.objective)
                    .ok_or_else(|| argmin::core::Error::new(BudgetExhausted))
            })
            .collect()
    }
}

impl<F, R> CostFunction for Objective<'_, '_, F, R>
where
    F: Fn(&[f64]) -> Evaluation<R> + Sync,
    R: Serialize + DeserializeOwned + Clone + Send + Sync,
{
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, param: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        Ok(self.costs(&[param])?[0])
    }

    /// One evaluator batch, so that the cache and the log see the whole swarm at once.
    fn bulk_cost<P>(&self, params: &[P]) -> Result<Vec<f64>, argmin::core::Error>
    where
        P: Borrow<Vec<f64>> + SyncAlias,
        Self::Output: argmin::core::SendAlias,
        Self: SyncAlias,
    {
        self.costs(&params.iter().map(Borrow::borrow).collect::<Vec<_>>())
    }
}

/// Maps unbounded coordinates `z` onto the box: `x = l (1 - s) + u s` with `s = (1 + sin z) / 2`.
///
/// Chosen over clamping, which leaves flat regions outside the box where the simplex loses
/// dimensions, and over reflection, which puts a kink at each bound: the sine is smooth, and
/// since `sin z` rounds to exactly 1 near `z = π/2` (and the convex combination then gives `u`
/// exactly), a minimum lying on a bound is reached exactly, as a smooth minimum in `z`.
#[derive(Debug, Clone)]
struct SinBox<'a> {
    bounds: &'a Bounds,
    /// The start's preimage and the start, mapped onto each other exactly: the arcsine and sine
    /// round, and the simplex's first vertex must be the already evaluated start, not a
    /// neighbour one rounding error away that would cost an evaluation of its own.
    anchor: (Vec<f64>, Vec<f64>),
}

impl<'a> SinBox<'a> {
    fn new(bounds: &'a Bounds, start: &[f64]) -> Self {
        let z = start
            .iter()
            .zip(bounds.lower().iter().zip(bounds.upper()))
            .map(|(x, (&l, &u))| (2.0 * (x - l) / (u - l) - 1.0).clamp(-1.0, 1.0).asin())
            .collect();
        SinBox {
            bounds,
            anchor: (z, start.to_vec()),
        }
    }

    /// The preimage of the start.
    fn start(&self) -> &[f64] {
        &self.anchor.0
    }

    fn x_of(&self, z: &[f64]) -> Vec<f64> {
        let (z0, x0) = &self.anchor;
        if z.iter()
            .map(|v| v.to_bits())
            .eq(z0.iter().map(|v| v.to_bits()))
        {
            return x0.clone();
        }
        z.iter()
            .zip(self.bounds.lower().iter().zip(self.bounds.upper()))
            .map(|(z, (&l, &u))| {
                let s = 0.5 * (1.0 + z.sin());
                (l * (1.0 - s) + u * s).clamp(l, u)
            })
            .collect()
    }
}

/// Turns the end of an argmin run into ours: a spent budget or a stall is a normal end.
fn finish<T>(run: Result<T, argmin::core::Error>, solver: &str) -> Result<()> {
    match run {
        Ok(_) => Ok(()),
        Err(e) if e.is::<BudgetExhausted>() || e.is::<Stalled>() => Ok(()),
        Err(e) => match e.downcast::<Error>() {
            Ok(ours) => Err(ours),
            Err(other) => Err(Error::Optimiser {
                method: solver.to_string(),
                message: other.to_string(),
            }),
        },
    }
}

/// Runs argmin's Particle Swarm with `budget` evaluations at most.
pub(crate) fn particle_swarm<F, R>(
    evaluator: &Evaluator<'_, F, R>,
    bounds: &Bounds,
    particles: usize,
    seed: u64,
    budget: usize,
) -> Result<()>
where
    F: Fn(&[f64]) -> Evaluation<R> + Sync,
    R: Serialize + DeserializeOwned + Clone + Send + Sync,
{
    let objective = Objective::new(evaluator, budget, None, STALL_ROUNDS * particles);
    let solver = ParticleSwarm::new(
        (bounds.lower().to_vec(), bounds.upper().to_vec()),
        particles,
    )
    .with_rng_generator(Xoshiro256PlusPlus::seed_from_u64(seed));
    finish(Executor::new(objective, solver).run(), "pso")
}

/// Runs argmin's Nelder-Mead from `start` with `budget` evaluations at most.
///
/// The initial simplex steps each coordinate by `2 step` rad in the sine coordinates, which is
/// `step` times the box width at the box centre, always towards the centre so that a vertex does
/// not fold back onto the start.
pub(crate) fn nelder_mead<F, R>(
    evaluator: &Evaluator<'_, F, R>,
    bounds: &Bounds,
    start: &[f64],
    step: f64,
    budget: usize,
) -> Result<()>
where
    F: Fn(&[f64]) -> Evaluation<R> + Sync,
    R: Serialize + DeserializeOwned + Clone + Send + Sync,
{
    let transform = SinBox::new(bounds, start);
    let z0 = transform.start().to_vec();
    let mut simplex = vec![z0.clone()];
    for i in 0..z0.len() {
        let mut z = z0.clone();
        z[i] -= 2.0 * step * z0[i].signum();
        simplex.push(z);
    }
    let vertices = simplex.len();
    let objective = Objective::new(evaluator, budget, Some(transform), STALL_ROUNDS * vertices);
    // argmin's init evaluates the vertices one at a time and panics on an error: evaluate them
    // first as one parallel batch, which also tells whether the budget allows a start at all.
    if let Err(e) = objective.bulk_cost(&simplex) {
        return finish::<()>(Err(e), "nelder-mead");
    }
    finish(
        Executor::new(objective, NelderMead::new(simplex)).run(),
        "nelder-mead",
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn sine_transform_reaches_bounds_exactly_and_maps_the_start_onto_itself() -> Result<()> {
        let bounds = Bounds::new(vec![-1.0, 0.1], vec![1.0, 0.7])?;
        let start = [0.1 + 0.2, 0.101_200_000_000_000_01];
        let t = SinBox::new(&bounds, &start);
        assert_eq!(t.x_of(t.start()), start);
        assert_eq!(t.x_of(&[FRAC_PI_2, -FRAC_PI_2]), [1.0, 0.1]);
        assert_eq!(t.x_of(&[FRAC_PI_2 + 1e-9, 3.0 * FRAC_PI_2]), [1.0, 0.1]);
        let near = t.x_of(&[t.start()[0].next_up(), t.start()[1]]);
        assert!((near[0] - start[0]).abs() < 1e-15, "{near:?}");
        for z in [-10.0, -2.0, 0.3, 7.0] {
            let x = t.x_of(&[z, z]);
            assert!(bounds.contains(&x), "{x:?}");
        }
        Ok(())
    }

    #[test]
    fn polish_from_an_evaluated_start_does_not_evaluate_it_again() -> Result<()> {
        let seen = std::sync::Mutex::new(Vec::new());
        let evaluator = Evaluator::new(|x: &[f64]| {
            seen.lock().unwrap().push(x.to_vec());
            Evaluation::success(x[0] * x[0] + x[1] * x[1], serde_json::json!(null))
        });
        let bounds = Bounds::new(vec![-1.0, 0.1], vec![1.0, 0.7])?;
        let start = vec![0.1 + 0.2, 0.101_200_000_000_000_01];
        evaluator.evaluate_batch(std::slice::from_ref(&start))?;
        // The budget covers the two new vertices only, so the start must come from the cache.
        nelder_mead(&evaluator, &bounds, &start, 0.1, 2)?;
        drop(evaluator);
        let seen = seen.into_inner().unwrap();
        assert_eq!(seen.len(), 3, "{seen:?}");
        assert!(
            seen[1..]
                .iter()
                .all(|x| (x[0] - start[0]).abs() + (x[1] - start[1]).abs() > 1e-3),
            "{seen:?}"
        );
        Ok(())
    }
}
