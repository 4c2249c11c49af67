//! Scenario generation, the outer approximation of robust optimisation: optimise against an
//! active set of cases, verify the best design over every case, add the cases that decided
//! the verification, and repeat until the verification agrees with the active set
//! (docs/robustness.md).

use crate::Result;

/// Most rounds of scenario generation: each adds the cases that decided the last
/// verification, and the paper's study converges in a few.
pub const MAX_ROUNDS: usize = 8;

/// Scenario generation stops when the verified worst objective of a robustly feasible design
/// exceeds its active-set worst by at most this fraction (0.1 %, below the refinement's
/// 0.3 % of an oscillation's amplitude).
pub const ACTIVE_SET_TOLERANCE: f64 = 1e-3;

/// The best design of one round's optimisation against the active set.
#[derive(Debug, Clone, PartialEq)]
pub struct RoundBest {
    /// The design, in the optimiser's coordinates.
    pub x: Vec<f64>,
    /// Its worst objective over the active set.
    pub objective: f64,
}

/// A design verified over every case.
#[derive(Debug, Clone, PartialEq)]
pub struct Verified<C, V> {
    /// Its worst objective over every case.
    pub objective: f64,
    /// Every case meets every hard constraint.
    pub feasible: bool,
    /// The cases that decide the verdict: the worst objective's, each short margin's.
    pub deciding: Vec<C>,
    /// The caller's record of the verification.
    pub record: V,
}

/// What scenario generation found.
#[derive(Debug, Clone, PartialEq)]
pub struct Generated<C, V> {
    /// The best verified design's verification: robustly feasible first, then the lowest
    /// verified objective.
    pub best: Verified<C, V>,
    /// Rounds run.
    pub rounds: usize,
    /// The last active set.
    pub cases: Vec<C>,
    /// The last round's verification agreed with its active set.
    pub converged: bool,
}

/// Runs scenario generation from the active set `cases`: `search(round, cases, warm start)`
/// optimises against the cases (from the last round's best design after the first round),
/// `verify` evaluates its best over every case. Stops when the verified design is feasible
/// and its verified objective exceeds its active-set objective by at most
/// [`ACTIVE_SET_TOLERANCE`], when the verification brings no new case, or after
/// [`MAX_ROUNDS`].
///
/// The active set's worst never exceeds the full worst of the same design, and its feasible
/// set holds the full one: a feasible verified design whose full worst equals its active-set
/// worst is then the full problem's optimum as far as the search found the active set's.
pub fn generate<C: Clone + PartialEq, V>(
    mut cases: Vec<C>,
    mut search: impl FnMut(usize, &[C], Option<&[f64]>) -> Result<RoundBest>,
    mut verify: impl FnMut(&RoundBest) -> Result<Verified<C, V>>,
) -> Result<Generated<C, V>> {
    let mut best: Option<Verified<C, V>> = None;
    let mut start: Option<Vec<f64>> = None;
    let mut rounds = 0;
    let mut converged = false;
    while rounds < MAX_ROUNDS {
        rounds += 1;
        let found = search(rounds, &cases, start.as_deref())?;
        let verified = verify(&found)?;
        converged = verified.feasible
            && verified.objective <= found.objective + ACTIVE_SET_TOLERANCE * found.objective.abs();
        let added: Vec<C> = verified
            .deciding
            .iter()
            .filter(|c| !cases.contains(c))
            .cloned()
            .collect();
        let better = best
            .as_ref()
            .is_none_or(|b| (verified.feasible, -verified.objective) > (b.feasible, -b.objective));
        if better {
            best = Some(verified);
        }
        if converged || added.is_empty() {
            break;
        }
        cases.extend(added);
        start = Some(found.x);
    }
    Ok(Generated {
        best: best.expect("at least one round runs"),
        rounds,
        cases,
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimise::{optimise, Bounds, Evaluation, Evaluator, Method, OptimiseOptions};

    /// The synthetic response at design `x` in [0, 1] and scenario `w` in [0, 1]: a bowl whose
    /// bottom moves with the scenario, so that the worst scenario of a design depends on it
    /// and no single scenario gives the robust optimum.
    fn response(x: f64, w: f64) -> f64 {
        let centre = 0.2 + 0.6 * w;
        (x - centre).powi(2) + 0.1 * (6.0 * w).sin()
    }

    /// Scenarios of the full evaluation: 201 points over [0, 1].
    fn scenarios() -> Vec<usize> {
        (0..=200).collect()
    }

    fn at(i: usize) -> f64 {
        i as f64 / 200.0
    }

    /// The worst over `cases` at `x`, and the worst case.
    fn worst(x: f64, cases: &[usize]) -> (f64, usize) {
        cases
            .iter()
            .map(|&c| (response(x, at(c)), c))
            .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a })
    }

    #[test]
    fn scenario_generation_converges_to_the_full_robust_optimum_and_stops() {
        let options = OptimiseOptions {
            method: Method::GlobalThenLocal,
            seed: 3,
            max_evals: 120,
            ..OptimiseOptions::default()
        };
        let bounds = Bounds::new(vec![0.0], vec![1.0]).unwrap();
        let mut evaluated = 0;
        let generated = generate(
            vec![0, 200],
            |_, cases, start| {
                let evaluator =
                    Evaluator::new(|x: &[f64]| Evaluation::success(worst(x[0], cases).0, ()));
                let round = match start {
                    None => options.clone(),
                    Some(x) => OptimiseOptions {
                        method: Method::NelderMead,
                        start: Some(x.to_vec()),
                        max_evals: 48,
                        ..options.clone()
                    },
                };
                let outcome = optimise(&evaluator, &bounds, &round)?;
                evaluated += outcome.evaluations * cases.len();
                Ok(RoundBest {
                    x: outcome.best_x,
                    objective: outcome.best.objective,
                })
            },
            |found| {
                let (objective, case) = worst(found.x[0], &scenarios());
                Ok(Verified {
                    objective,
                    feasible: true,
                    deciding: vec![case],
                    record: found.x[0],
                })
            },
        )
        .unwrap();
        // The full robust optimum by a dense scan of the design, 1e-4 apart.
        let full: Vec<usize> = scenarios();
        let (x_best, f_best) = (0..=10_000)
            .map(|i| {
                let x = i as f64 / 10_000.0;
                (x, worst(x, &full).0)
            })
            .fold((0.0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
        let x = generated.best.record;
        eprintln!(
            "{} rounds, cases {:?}, {evaluated} scenario evaluations: {} at x {x}; dense {f_best} \
             at {x_best}",
            generated.rounds, generated.cases, generated.best.objective
        );
        // Measured: 3 rounds, cases [0, 200, 42, 46], 576 scenario evaluations; worst
        // 0.1071154 at x 0.432499 against 0.1071156 at 0.4325 for the dense scan (2e-6 apart,
        // within the scan's spacing).
        assert!(generated.converged, "{generated:?}");
        assert!(generated.rounds <= 4, "{} rounds", generated.rounds);
        assert!(
            (generated.best.objective - f_best).abs() <= 1e-5 * f_best.abs(),
            "found {} at x {x}, dense {f_best} at {x_best}",
            generated.best.objective
        );
        assert!((x - x_best).abs() < 1e-4, "x {x} vs {x_best}");
        // Far fewer scenario evaluations than the full evaluation of every design (120
        // designs x 201 scenarios).
        assert!(generated.cases.len() <= 6, "{:?}", generated.cases);
        assert!(evaluated < 120 * 201 / 10, "{evaluated} evaluations");
    }
}
