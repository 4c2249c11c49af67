//! Small probability tools of the uncertainty study: the standard normal distribution, the
//! Clopper-Pearson interval of a binomial proportion and empirical quantiles.

use serde::Serialize;

/// A probability estimate with its 95 % confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Proportion {
    /// Failures over samples.
    pub estimate: f64,
    /// Lower end of the 95 % Clopper-Pearson interval.
    pub ci_low: f64,
    /// Upper end of the 95 % Clopper-Pearson interval.
    pub ci_high: f64,
}

/// The standard normal CDF, `Phi(z) = erfc(-z / sqrt 2) / 2`.
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

/// The complementary error function, relative error below 1.2e-7 everywhere (Numerical
/// Recipes' Chebyshev fit `erfcc`), enough for the truncation masses it is used for.
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let r = t * poly.exp();
    if x >= 0.0 {
        r
    } else {
        2.0 - r
    }
}

/// The standard normal quantile `Phi^-1(p)` for `p` in (0, 1): P. J. Acklam's rational
/// approximation (relative error below 1.15e-9).
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const LOW: f64 = 0.02425;
    let tail = |q: f64| {
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < LOW {
        tail((-2.0 * p.ln()).sqrt())
    } else if p > 1.0 - LOW {
        -tail((-2.0 * (1.0 - p).ln()).sqrt())
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// `P(X <= k)` for `X ~ Binomial(n, p)`, summed in logarithms so that no term underflows.
fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
    if p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return if k >= n { 1.0 } else { 0.0 };
    }
    let odds = (p / (1.0 - p)).ln();
    let mut log_pmf = n as f64 * (1.0 - p).ln();
    let mut logs = Vec::with_capacity(k + 1);
    for j in 0..=k.min(n) {
        logs.push(log_pmf);
        log_pmf += ((n - j) as f64 / (j + 1) as f64).ln() + odds;
    }
    let top = logs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (top.exp() * logs.iter().map(|l| (l - top).exp()).sum::<f64>()).min(1.0)
}

/// The `p` in [0, 1] where the decreasing `tail(p)` equals `target`, by bisection to 1e-12.
fn solve_decreasing(tail: impl Fn(f64) -> f64, target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    while hi - lo > 1e-12 {
        let mid = 0.5 * (lo + hi);
        if tail(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// `failures` out of `samples` with its 95 % Clopper-Pearson ("exact") interval.
///
/// Clopper-Pearson rather than Wilson: its coverage is at least 95 % for every true
/// probability, where Wilson's dips below 95 % for probabilities near 0, the very region a
/// failure probability of a good design lies in; a bound engineers build on must not be
/// optimistic. Its ends solve `P(X >= k | p_low) = 0.025` and `P(X <= k | p_high) = 0.025`.
pub fn clopper_pearson(failures: usize, samples: usize) -> Proportion {
    assert!(
        failures <= samples && samples > 0,
        "{failures} of {samples}"
    );
    let half_alpha = 0.025;
    let ci_low = if failures == 0 {
        0.0
    } else {
        // P(X >= k | p) = 1 - P(X <= k - 1 | p) grows with p.
        solve_decreasing(|p| binomial_cdf(failures - 1, samples, p), 1.0 - half_alpha)
    };
    let ci_high = if failures == samples {
        1.0
    } else {
        solve_decreasing(|p| binomial_cdf(failures, samples, p), half_alpha)
    };
    Proportion {
        estimate: failures as f64 / samples as f64,
        ci_low,
        ci_high,
    }
}

/// The `q`-quantile of `sorted` (ascending, finite) by linear interpolation between order
/// statistics (Hyndman and Fan's type 7, the default of R and NumPy); NaN when empty.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q;
    let below = h.floor() as usize;
    let above = (below + 1).min(sorted.len() - 1);
    sorted[below] + (h - below as f64) * (sorted[above] - sorted[below])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantile_inverts_the_cdf_and_hits_known_points() {
        // Phi^-1(0.975) = 1.959963985, Phi^-1(0.99) = 2.326347874 (tables).
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-8);
        assert!((normal_quantile(0.01) + 2.326_347_874).abs() < 1e-8);
        assert_eq!(normal_quantile(0.5), 0.0);
        for p in [1e-7, 1e-3, 0.1, 0.3, 0.7, 0.95, 1.0 - 1e-6] {
            let back = normal_cdf(normal_quantile(p));
            // Limited by erfc's 1.2e-7 relative error.
            assert!(
                (back - p).abs() < 2e-7 * p.min(1.0 - p).max(1e-3),
                "{p}: {back}"
            );
        }
    }

    #[test]
    fn clopper_pearson_with_no_failures_has_its_closed_form() {
        // With k = 0 the upper end solves (1 - p)^n = 0.025.
        for n in [1, 10, 256, 4096] {
            let ci = clopper_pearson(0, n);
            let exact = 1.0 - 0.025f64.powf(1.0 / n as f64);
            assert_eq!((ci.estimate, ci.ci_low), (0.0, 0.0));
            assert!((ci.ci_high - exact).abs() < 1e-10, "{n}: {ci:?}");
            let all = clopper_pearson(n, n);
            assert!((all.ci_low - (1.0 - exact)).abs() < 1e-10);
            assert_eq!(all.ci_high, 1.0);
        }
    }

    #[test]
    fn clopper_pearson_matches_published_intervals() {
        // R's binom.test: 5 of 100 gives [0.01643188, 0.11283491]; 1 of 10 gives
        // [0.00252858, 0.44501612] (the first pair also from exact rational binomial sums).
        let a = clopper_pearson(5, 100);
        assert!((a.ci_low - 0.016_431_879).abs() < 1e-9, "{a:?}");
        assert!((a.ci_high - 0.112_834_911).abs() < 1e-9, "{a:?}");
        let b = clopper_pearson(1, 10);
        assert!((b.ci_low - 0.002_528_8).abs() < 1e-6, "{b:?}");
        assert!((b.ci_high - 0.445_016_1).abs() < 1e-6, "{b:?}");
        // No underflow with many samples.
        let c = clopper_pearson(32768, 65536);
        assert!(c.ci_low < 0.5 && c.ci_high > 0.5 && c.ci_high - c.ci_low < 0.01);
    }

    #[test]
    fn quantiles_interpolate_order_statistics() {
        let sorted = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(quantile(&sorted, 0.5), 3.0);
        assert_eq!(quantile(&sorted, 0.0), 1.0);
        assert_eq!(quantile(&sorted, 1.0), 5.0);
        assert!((quantile(&sorted, 0.95) - 4.8).abs() < 1e-12);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
