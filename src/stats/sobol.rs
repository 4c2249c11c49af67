//! Variance-based sensitivity: the Saltelli sampling design on Owen-scrambled Sobol points,
//! and the first-order (Saltelli 2010) and total (Jansen 1999) index estimators with
//! bootstrap intervals.
//!
//! References: A. Saltelli et al., "Variance based sensitivity analysis of model output.
//! Design and estimator for the total sensitivity index", Comput. Phys. Commun. 181 (2010)
//! 259-270, table 2 (estimators (b) and (f)); M. J. W. Jansen, "Analysis of variance designs
//! for model output", Comput. Phys. Commun. 117 (1999) 35-43.

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::Serialize;

/// Most points one scrambled Sobol sequence gives (`sobol_burley`'s limit, 2^16).
pub const MAX_POINTS: usize = 1 << 16;

/// Most inputs a Saltelli design can have: matrices A and B take `2 d` of the sequence's 256
/// dimensions.
pub const MAX_INPUTS: usize = 128;

/// The unit-cube coordinates of point `index` of matrix A (`second = false`) or B (`true`)
/// of a Saltelli design with `inputs` inputs, scrambled by `seed`.
///
/// A takes dimensions `0..d` and B dimensions `d..2d` of one Owen-scrambled Sobol sequence, so
/// that A and B are independent and each is a low-discrepancy set on its own. Every value is
/// the centre of its 2^-24 cell (the crate returns `f32` multiples of 2^-24), so it lies in
/// (0, 1) and an inverse CDF never sees 0 or 1.
pub fn unit_point(index: usize, inputs: usize, second: bool, seed: u32) -> Vec<f64> {
    debug_assert!(index < MAX_POINTS && inputs <= MAX_INPUTS);
    let offset = if second { inputs } else { 0 };
    (0..inputs)
        .map(|j| {
            let u = sobol_burley::sample(index as u32, (offset + j) as u32, seed);
            f64::from(u) + 0.5 / f64::from(1u32 << 24)
        })
        .collect()
}

/// The model outputs of a Saltelli design: `f(A)`, `f(B)` and, per input `i`, `f(A_B^i)`
/// (A with column `i` taken from B), row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliOutputs {
    /// `f` at the rows of A.
    pub a: Vec<f64>,
    /// `f` at the rows of B.
    pub b: Vec<f64>,
    /// `f` at the rows of each `A_B^i`, one vector per input.
    pub ab: Vec<Vec<f64>>,
}

/// One input's index with its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Index {
    /// The estimate from all rows.
    pub estimate: f64,
    /// Lower end of the 95 % percentile bootstrap interval.
    pub ci_low: f64,
    /// Upper end of the 95 % percentile bootstrap interval.
    pub ci_high: f64,
}

/// First-order and total indices of every input, in input order.
#[derive(Debug, Clone, PartialEq)]
pub struct Indices {
    /// First-order indices `S_i` (share of the variance due to input `i` alone).
    pub first_order: Vec<Index>,
    /// Total indices `S_Ti` (share due to input `i` with all its interactions).
    pub total: Vec<Index>,
}

/// `(S_i, S_Ti)` for every input over the rows `rows` (repeats allowed, for the bootstrap).
fn estimate(outputs: &SaltelliOutputs, rows: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let n = rows.len() as f64;
    // The variance over A and B together: both are samples of the input distribution.
    let mean = rows
        .iter()
        .map(|&r| outputs.a[r] + outputs.b[r])
        .sum::<f64>()
        / (2.0 * n);
    let variance = rows
        .iter()
        .map(|&r| (outputs.a[r] - mean).powi(2) + (outputs.b[r] - mean).powi(2))
        .sum::<f64>()
        / (2.0 * n - 1.0);
    outputs
        .ab
        .iter()
        .map(|ab| {
            let mut first = 0.0;
            let mut total = 0.0;
            for &r in rows {
                // Centred: the estimator's expectation does not change, but its variance
                // grows with the square of the output's mean, which a force of 400 N +- 50 N
                // would otherwise bring in.
                let (fa, fb, fab) = (outputs.a[r] - mean, outputs.b[r] - mean, ab[r] - mean);
                first += fb * (fab - fa);
                total += (fa - fab).powi(2);
            }
            (first / n / variance, total / (2.0 * n) / variance)
        })
        .unzip()
}

/// The indices of every input, each with a 95 % percentile interval from `resamples`
/// bootstrap resamples of the rows (drawn with a generator seeded by `seed`).
///
/// A constant output has no variance to share: its indices are NaN.
pub fn indices(outputs: &SaltelliOutputs, resamples: usize, seed: u64) -> Indices {
    let rows: Vec<usize> = (0..outputs.a.len()).collect();
    let (first, total) = estimate(outputs, &rows);
    let inputs = outputs.ab.len();
    let mut first_draws = vec![Vec::with_capacity(resamples); inputs];
    let mut total_draws = vec![Vec::with_capacity(resamples); inputs];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut resampled = vec![0; rows.len()];
    for _ in 0..resamples {
        for slot in resampled.iter_mut() {
            *slot = rng.random_range(0..rows.len());
        }
        let (f, t) = estimate(outputs, &resampled);
        for i in 0..inputs {
            first_draws[i].push(f[i]);
            total_draws[i].push(t[i]);
        }
    }
    let with_interval = |estimates: Vec<f64>, draws: Vec<Vec<f64>>| {
        estimates
            .into_iter()
            .zip(draws)
            .map(|(estimate, mut draws)| {
                draws.retain(|d| d.is_finite());
                draws.sort_by(f64::total_cmp);
                Index {
                    estimate,
                    ci_low: super::probability::quantile(&draws, 0.025),
                    ci_high: super::probability::quantile(&draws, 0.975),
                }
            })
            .collect()
    };
    Indices {
        first_order: with_interval(first, first_draws),
        total: with_interval(total, total_draws),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Evaluates `f` on the Saltelli design of `n` rows over the unit cube.
    fn design(n: usize, inputs: usize, f: impl Fn(&[f64]) -> f64) -> SaltelliOutputs {
        let a: Vec<Vec<f64>> = (0..n).map(|r| unit_point(r, inputs, false, 7)).collect();
        let b: Vec<Vec<f64>> = (0..n).map(|r| unit_point(r, inputs, true, 7)).collect();
        let ab = (0..inputs)
            .map(|i| {
                (0..n)
                    .map(|r| {
                        let mut x = a[r].clone();
                        x[i] = b[r][i];
                        f(&x)
                    })
                    .collect()
            })
            .collect();
        SaltelliOutputs {
            a: a.iter().map(|x| f(x)).collect(),
            b: b.iter().map(|x| f(x)).collect(),
            ab,
        }
    }

    fn ishigami(u: &[f64]) -> f64 {
        let x: Vec<f64> = u.iter().map(|u| PI * (2.0 * u - 1.0)).collect();
        x[0].sin() + 7.0 * x[1].sin().powi(2) + 0.1 * x[2].powi(4) * x[0].sin()
    }

    /// Closed-form indices of Ishigami (a = 7, b = 0.1): Ishigami and Homma (1990).
    fn ishigami_indices() -> ([f64; 3], [f64; 3]) {
        let (a, b) = (7.0, 0.1);
        let v1 = 0.5 * (1.0 + b * PI.powi(4) / 5.0).powi(2);
        let v2 = a * a / 8.0;
        let v13 = b * b * PI.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
        let v = v1 + v2 + v13;
        ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
    }

    const G_COEFFICIENTS: [f64; 6] = [0.0, 0.5, 3.0, 9.0, 99.0, 99.0];

    fn g_function(u: &[f64]) -> f64 {
        u.iter()
            .zip(G_COEFFICIENTS)
            .map(|(u, a)| ((4.0 * u - 2.0).abs() + a) / (1.0 + a))
            .product()
    }

    /// Closed-form indices of Sobol's G: `V_i = 1 / (3 (1 + a_i)^2)`.
    fn g_indices() -> (Vec<f64>, Vec<f64>) {
        let partial: Vec<f64> = G_COEFFICIENTS
            .iter()
            .map(|a| 1.0 / (3.0 * (1.0 + a).powi(2)))
            .collect();
        let all: f64 = partial.iter().map(|v| 1.0 + v).product();
        let v = all - 1.0;
        let first = partial.iter().map(|vi| vi / v).collect();
        let total = partial.iter().map(|vi| vi * all / (1.0 + vi) / v).collect();
        (first, total)
    }

    fn worst_error(found: &[Index], exact: &[f64]) -> f64 {
        found
            .iter()
            .zip(exact)
            .map(|(f, e)| (f.estimate - e).abs())
            .fold(0.0, f64::max)
    }

    #[test]
    fn sobol_points_are_stratified_in_every_dimension_and_pair() {
        // A (0, m, s)-net property: 256 points put exactly one point in each of 256 equal
        // slabs of any one dimension, and 4 in each 8 x 8 cell of dimensions 0 and 1.
        let points: Vec<Vec<f64>> = (0..256).map(|r| unit_point(r, 3, false, 3)).collect();
        for d in 0..3 {
            let mut slabs = [0; 256];
            for p in &points {
                assert!(p[d] > 0.0 && p[d] < 1.0);
                slabs[(p[d] * 256.0) as usize] += 1;
            }
            assert!(slabs.iter().all(|&n| n == 1), "dimension {d}");
        }
        let mut cells = [[0; 8]; 8];
        for p in &points {
            cells[(p[0] * 8.0) as usize][(p[1] * 8.0) as usize] += 1;
        }
        assert!(cells.iter().flatten().all(|&n| n == 4), "{cells:?}");
    }

    #[test]
    fn a_and_b_are_different_points_and_seeds_scramble() {
        let a = unit_point(5, 3, false, 1);
        assert_ne!(a, unit_point(5, 3, true, 1));
        assert_ne!(a, unit_point(5, 3, false, 2));
        assert_eq!(a, unit_point(5, 3, false, 1));
    }

    #[test]
    fn ishigami_indices_match_their_closed_form() {
        let (first, total) = ishigami_indices();
        let found = indices(&design(4096, 3, ishigami), 200, 1);
        // Measured with 4096 rows: first-order off by 0.0029 at most, total by 0.0017.
        let (e1, et) = (
            worst_error(&found.first_order, &first),
            worst_error(&found.total, &total),
        );
        assert!(e1 < 0.01 && et < 0.006, "first {e1}, total {et}: {found:?}");
        for (index, exact) in found.first_order.iter().zip(first) {
            assert!(
                index.ci_low - 0.01 <= exact && exact <= index.ci_high + 0.01,
                "{index:?} against {exact}"
            );
        }
    }

    #[test]
    fn g_function_indices_match_their_closed_form() {
        let (first, total) = g_indices();
        let found = indices(&design(4096, 6, g_function), 200, 1);
        // Measured with 4096 rows: first-order off by 0.0007 at most, total by 0.0003.
        let (e1, et) = (
            worst_error(&found.first_order, &first),
            worst_error(&found.total, &total),
        );
        assert!(
            e1 < 0.002 && et < 0.0015,
            "first {e1}, total {et}: {found:?}"
        );
        // The two inputs with a = 99 matter to 1e-4: nothing like the first input.
        assert!(found.total[4].estimate < 0.01 && found.total[0].estimate > 0.5);
    }

    #[test]
    fn more_rows_bring_the_estimates_closer() {
        let (first, _) = ishigami_indices();
        let coarse = worst_error(
            &indices(&design(256, 3, ishigami), 0, 1).first_order,
            &first,
        );
        let fine = worst_error(
            &indices(&design(8192, 3, ishigami), 0, 1).first_order,
            &first,
        );
        assert!(fine < coarse, "256 rows: {coarse}, 8192 rows: {fine}");
    }

    #[test]
    fn an_offset_of_the_output_changes_no_index() {
        // A force of 400 N varying by tens: the indices are those of its variation alone.
        let plain = indices(&design(512, 3, ishigami), 0, 1);
        let offset = indices(&design(512, 3, |x| ishigami(x) + 400.0), 0, 1);
        for (p, o) in plain.first_order.iter().zip(&offset.first_order) {
            assert!((p.estimate - o.estimate).abs() < 1e-9, "{p:?} {o:?}");
        }
    }

    #[test]
    fn an_output_that_ignores_an_input_gives_it_zero_indices() {
        let found = indices(&design(512, 2, |x| x[0] * 3.0 + 1.0), 100, 1);
        assert!((found.first_order[0].estimate - 1.0).abs() < 0.02);
        assert_eq!(found.first_order[1].estimate, 0.0);
        assert_eq!(found.total[1].estimate, 0.0);
        assert!((found.total[0].estimate - 1.0).abs() < 0.02);
    }
}
