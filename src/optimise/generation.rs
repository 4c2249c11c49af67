//! Scenario generation, the outer approximation of robust optimisation: optimise against an
//! active set of cases, verify the best design over every case, add the cases that decided
//! the verification, and repeat until the verification agrees with the active set
//! (docs/robustness.md).

use super::{Method, OptimiseOptions};
use crate::Result;

/// Most rounds of scenario generation: each adds the cases that decided the last
/// verification, and the paper's study converges in a few.
pub const MAX_ROUNDS: usize = 8;

/// Scenario generation stops when the verified worst objective of a robustly feasible design
/// exceeds its active-set worst by at most this fraction (0.1 %, below the refinement's
/// 0.3 % of an oscillation's amplitude).
pub const ACTIVE_SET_TOLERANCE: f64 = 1e-3;

/// The initial simplex of a round after the first, as a fraction of the configured
/// `initial_step`. The active set describes the full worst only near the designs its cases
/// were found at: a case's local maximum moves as the design does (on the bundled problem, 8°
/// of drop phase and 110 rpm for a fifth less damping), so a round that strays far from the
/// last best optimises an active set that no longer holds the worst, and its verification
/// costs a round more. Half the configured simplex keeps the later rounds near it.
pub const LOCAL_STEP_FRACTION: f64 = 0.5;

/// The options of a round after the first: Nelder-Mead from `start`, the last round's best,
/// with `budget` evaluations and an initial simplex [`LOCAL_STEP_FRACTION`] of `options`'.
pub fn local_round(options: &OptimiseOptions, start: &[f64], budget: usize) -> OptimiseOptions {
    OptimiseOptions {
        method: Method::NelderMead,
        start: Some(start.to_vec()),
        max_evals: budget,
        initial_step: options.initial_step * LOCAL_STEP_FRACTION,
        ..options.clone()
    }
}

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
/// `screen`, when it returns a result, is a cheaper stand-in for the verification over the
/// same cases: a round whose screen disagrees with its active set and brings new cases adds
/// them and goes on without the full verification, which a round spends only once its screen
/// agrees (or brings nothing new, or in the last round). A screen never decides the answer:
/// the answer and the stop are always those of a full verification, and a screen that misses
/// a worst case costs a round, not a wrong answer.
///
/// The active set's worst never exceeds the full worst of the same design, and its feasible
/// set holds the full one: a feasible verified design whose full worst equals its active-set
/// worst is then the full problem's optimum as far as the search found the active set's.
pub fn generate<C: Clone + PartialEq, V, S>(
    mut cases: Vec<C>,
    mut search: impl FnMut(usize, &[C], Option<&[f64]>) -> Result<RoundBest>,
    mut screen: impl FnMut(&RoundBest) -> Result<Option<Verified<C, S>>>,
    mut verify: impl FnMut(&RoundBest) -> Result<Verified<C, V>>,
) -> Result<Generated<C, V>> {
    let mut best: Option<Verified<C, V>> = None;
    let mut start: Option<Vec<f64>> = None;
    let mut rounds = 0;
    let mut converged = false;
    while rounds < MAX_ROUNDS {
        rounds += 1;
        let found = search(rounds, &cases, start.as_deref())?;
        if rounds < MAX_ROUNDS {
            if let Some(screened) = screen(&found)? {
                let added = new_cases(&screened, &cases);
                if !agrees(&screened, &found) && !added.is_empty() {
                    cases.extend(added);
                    start = Some(found.x);
                    continue;
                }
            }
        }
        let verified = verify(&found)?;
        converged = agrees(&verified, &found);
        let added = new_cases(&verified, &cases);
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
        best: best.expect("the last round verifies in full"),
        rounds,
        cases,
        converged,
    })
}

/// Whether the evaluation `over_all` of the round's best design over every case agrees with
/// the round's active-set worst: feasible, and above it by at most [`ACTIVE_SET_TOLERANCE`].
fn agrees<C, V>(over_all: &Verified<C, V>, found: &RoundBest) -> bool {
    over_all.feasible
        && over_all.objective <= found.objective + ACTIVE_SET_TOLERANCE * found.objective.abs()
}

/// The deciding cases of `over_all` that the active set `cases` lacks.
fn new_cases<C: Clone + PartialEq, V>(over_all: &Verified<C, V>, cases: &[C]) -> Vec<C> {
    over_all
        .deciding
        .iter()
        .filter(|c| !cases.contains(c))
        .cloned()
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimise::{optimise, Bounds, Evaluation, Evaluator};

    /// The synthetic response at design `x` in [0, 1] and scenario `w` in [0, 1]: a bowl whose
    /// bottom moves with the scenario, so that the worst scenario of a design depends on it
    /// and no single scenario gives the robust optimum.
    fn response(x: &[f64], w: f64) -> f64 {
        let centre = 0.2 + 0.6 * w;
        (x[0] - centre).powi(2) + 0.1 * (6.0 * w).sin()
    }

    /// A synthetic response at design `x` in [0, 1]^2 with two competing worst cases, as the
    /// bundled problem has (a corner's drop near 19300 rpm and another's near 30000 rpm): two
    /// peaks over the scenario, one rising with `x[0]` and one falling, each at a scenario that
    /// moves with the design, so that a case found at one design underestimates its peak at
    /// another and the robust optimum lies where the two peaks are equal.
    fn competing(x: &[f64], w: f64) -> f64 {
        let a = 0.5 + 0.8 * (x[0] - 0.3) + 0.3 * (x[1] - 0.5).powi(2)
            - 40.0 * (w - 0.2 - 0.1 * x[1]).powi(2);
        let b =
            0.5 - 0.6 * (x[0] - 0.3) + 0.2 * (x[1] - 0.4) - 40.0 * (w - 0.7 + 0.1 * x[0]).powi(2);
        a.max(b)
    }

    /// Scenarios of the full evaluation: 201 points over [0, 1].
    fn scenarios() -> Vec<usize> {
        (0..=200).collect()
    }

    fn at(i: usize) -> f64 {
        i as f64 / 200.0
    }

    /// The worst of `f` over `cases` at `x`, and the worst case.
    fn worst(f: fn(&[f64], f64) -> f64, x: &[f64], cases: &[usize]) -> (f64, usize) {
        cases
            .iter()
            .map(|&c| (f(x, at(c)), c))
            .fold((f64::NEG_INFINITY, 0), |a, b| if b.0 > a.0 { b } else { a })
    }

    /// The full robust optimum of `f` over `dim` design variables by a dense scan,
    /// `1 / steps` apart: its design and worst.
    fn dense(f: fn(&[f64], f64) -> f64, dim: usize, steps: usize) -> (Vec<f64>, f64) {
        let full = scenarios();
        let points = (0..(steps + 1).pow(dim as u32)).map(|mut i| {
            (0..dim)
                .map(|_| {
                    let x = (i % (steps + 1)) as f64 / steps as f64;
                    i /= steps + 1;
                    x
                })
                .collect::<Vec<f64>>()
        });
        points
            .map(|x| {
                let value = worst(f, &x, &full).0;
                (x, value)
            })
            .fold(
                (Vec::new(), f64::INFINITY),
                |a, b| if b.1 < a.1 { b } else { a },
            )
    }

    /// Scenario generation of `f` over `dim` design variables from the scenarios' ends: the
    /// first round global-local with `max_evals` and `seed`, the later ones [`local_round`]
    /// with `local_evals`. Returns what it found and the scenario evaluations it spent.
    fn generated(
        f: fn(&[f64], f64) -> f64,
        (dim, seed): (usize, u64),
        max_evals: usize,
        local_evals: usize,
    ) -> (Generated<usize, Vec<f64>>, usize) {
        let (generated, evaluated, _) = screened(f, None, (dim, seed), max_evals, local_evals);
        (generated, evaluated)
    }

    /// [`generated`] with `screen`, when given, as the screen of every round: the worst of it
    /// over every scenario. Also returns the full verifications run.
    fn screened(
        f: fn(&[f64], f64) -> f64,
        screen: Option<fn(&[f64], f64) -> f64>,
        (dim, seed): (usize, u64),
        max_evals: usize,
        local_evals: usize,
    ) -> (Generated<usize, Vec<f64>>, usize, usize) {
        let options = OptimiseOptions {
            method: Method::GlobalThenLocal,
            seed,
            max_evals,
            ..OptimiseOptions::default()
        };
        let bounds = Bounds::new(vec![0.0; dim], vec![1.0; dim]).unwrap();
        let mut evaluated = 0;
        let mut verifications = 0;
        let generated = generate(
            vec![0, 200],
            |_, cases, start| {
                let evaluator =
                    Evaluator::new(|x: &[f64]| Evaluation::success(worst(f, x, cases).0, ()));
                let round = match start {
                    None => options.clone(),
                    Some(x) => local_round(&options, x, local_evals),
                };
                let outcome = optimise(&evaluator, &bounds, &round)?;
                evaluated += outcome.evaluations * cases.len();
                Ok(RoundBest {
                    x: outcome.best_x,
                    objective: outcome.best.objective,
                })
            },
            |found| {
                Ok(screen.map(|g| {
                    let (objective, case) = worst(g, &found.x, &scenarios());
                    Verified {
                        objective,
                        feasible: true,
                        deciding: vec![case],
                        record: (),
                    }
                }))
            },
            |found| {
                verifications += 1;
                let (objective, case) = worst(f, &found.x, &scenarios());
                Ok(Verified {
                    objective,
                    feasible: true,
                    deciding: vec![case],
                    record: found.x.clone(),
                })
            },
        )
        .unwrap();
        (generated, evaluated, verifications)
    }

    #[test]
    fn scenario_generation_converges_to_the_full_robust_optimum_and_stops() {
        let (generated, evaluated) = generated(response, (1, 3), 120, 48);
        let (x_best, f_best) = dense(response, 1, 10_000);
        let x = generated.best.record[0];
        eprintln!(
            "{} rounds, cases {:?}, {evaluated} scenario evaluations: {} at x {x}; dense {f_best} \
             at {x_best:?}",
            generated.rounds, generated.cases, generated.best.objective
        );
        // Measured: 3 rounds, cases [0, 200, 42, 46], 576 scenario evaluations; worst
        // 0.1071154 at x 0.432499 against 0.1071156 at 0.4325 for the dense scan (2e-6 apart,
        // within the scan's spacing).
        assert!(generated.converged, "{generated:?}");
        assert!(generated.rounds <= 4, "{} rounds", generated.rounds);
        assert!(
            (generated.best.objective - f_best).abs() <= 1e-5 * f_best.abs(),
            "found {} at x {x}, dense {f_best} at {x_best:?}",
            generated.best.objective
        );
        assert!((x - x_best[0]).abs() < 1e-4, "x {x} vs {x_best:?}");
        // Far fewer scenario evaluations than the full evaluation of every design (120
        // designs x 201 scenarios).
        assert!(generated.cases.len() <= 6, "{:?}", generated.cases);
        assert!(evaluated < 120 * 201 / 10, "{evaluated} evaluations");
    }

    /// Two competing worst cases that move with the design, the bundled budget's shape (60
    /// designs, then 24 a round): the later rounds' smaller simplex keeps them near the designs
    /// the active set was found at. Measured: 6 rounds, ending at 0.48710, 0.24 % above the
    /// dense optimum 0.48594; with the configured simplex (`LOCAL_STEP_FRACTION` 1) 7 rounds,
    /// ending at 0.48602.
    #[test]
    fn later_rounds_near_the_last_best_follow_competing_worst_cases_in_fewer_rounds() {
        let (generated, evaluated) = generated(competing, (2, 1), 60, 24);
        let (x_best, f_best) = dense(competing, 2, 200);
        eprintln!(
            "{} rounds, cases {:?}, {evaluated} scenario evaluations: {} at {:?}; dense {f_best} \
             at {x_best:?}",
            generated.rounds, generated.cases, generated.best.objective, generated.best.record
        );
        assert!(generated.converged, "{generated:?}");
        assert!(generated.rounds <= 6, "{} rounds", generated.rounds);
        assert!(
            generated.best.objective <= f_best * 1.003,
            "found {}, dense {f_best} at {x_best:?}",
            generated.best.objective
        );
    }

    /// [`competing`] with its second peak missed, as a short drop misses a late peak.
    fn blind(x: &[f64], w: f64) -> f64 {
        let full = competing(x, w);
        if w > 0.5 {
            full - 0.05
        } else {
            full
        }
    }

    /// A screen that agrees with the verification spares every round's full verification but
    /// the last; one blind to a worst case still ends at the full optimum, the full
    /// verifications catching what it misses. Measured: 6 rounds and 6 verifications without
    /// a screen; 6 and 1 with an exact one; 6 and 2 with the blind one, ending at 0.48636
    /// against the dense optimum 0.48594.
    #[test]
    fn screened_rounds_verify_in_full_only_where_the_screen_agrees() {
        let (plain, _, plain_verifications) = screened(competing, None, (2, 1), 60, 24);
        let (exact, _, exact_verifications) = screened(competing, Some(competing), (2, 1), 60, 24);
        let (_, f_best) = dense(competing, 2, 200);
        eprintln!(
            "without a screen {} rounds, {plain_verifications} verifications; with an exact \
             one {} rounds, {exact_verifications}",
            plain.rounds, exact.rounds
        );
        assert_eq!(plain_verifications, plain.rounds);
        // The same rounds, the same answer, one full verification.
        assert_eq!(exact.rounds, plain.rounds);
        assert_eq!(exact.best, plain.best);
        assert_eq!(exact_verifications, 1);

        let (missed, _, missed_verifications) = screened(competing, Some(blind), (2, 1), 60, 24);
        eprintln!(
            "with a blind screen {} rounds, {missed_verifications} verifications, {} against \
             dense {f_best}",
            missed.rounds, missed.best.objective
        );
        assert!(missed.converged, "{missed:?}");
        assert!(missed_verifications >= 2, "{missed_verifications}");
        assert!(
            missed.best.objective <= f_best * 1.003,
            "found {}, dense {f_best}",
            missed.best.objective
        );
        // The answer is its design's worst over every scenario, not the screen's.
        let x = &missed.best.record;
        assert_eq!(missed.best.objective, worst(competing, x, &scenarios()).0);
    }
}
