//! The distributions an `[uncertainty]` key can take, each drawn from a unit-cube coordinate
//! by its inverse CDF, and the checks of their parameters.

use serde::{Deserialize, Serialize};

use super::probability::{normal_cdf, normal_quantile};
use crate::problem::compact_number;

/// How far into its tails (in standard deviations of the normal behind it) an unbounded
/// distribution is checked to give valid problems: `sobol_burley`'s `f32` points reach
/// `Phi^-1(2^-25) = -5.3`, so 6 covers every value a sample can take.
pub const TAIL_SIGMAS: f64 = 6.0;

/// One key's distribution, in the key's own unit: `{ distribution = "uniform", min = ..,
/// max = .. }` and so on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "distribution", rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Every value in `[min, max]` equally likely.
    Uniform {
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// Normal of mean `mean` and standard deviation `sd`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation (> 0).
        sd: f64,
    },
    /// A normal of `mean` and `sd` cut to `[min, max]` and renormalised.
    TruncatedNormal {
        /// Mean of the normal before truncation.
        mean: f64,
        /// Standard deviation of the normal before truncation (> 0).
        sd: f64,
        /// Lower truncation bound.
        min: f64,
        /// Upper truncation bound.
        max: f64,
    },
    /// `median * exp(sigma_log * Z)`, `Z` standard normal: positive, skewed to the right.
    Lognormal {
        /// Median (> 0), in the key's unit.
        median: f64,
        /// Standard deviation of the value's natural logarithm (> 0).
        sigma_log: f64,
    },
}

impl Distribution {
    /// The value at unit-cube coordinate `u` in (0, 1): the inverse CDF.
    pub fn sample(&self, u: f64) -> f64 {
        match *self {
            Distribution::Uniform { min, max } => min + u * (max - min),
            Distribution::Normal { mean, sd } => mean + sd * normal_quantile(u),
            Distribution::TruncatedNormal { mean, sd, min, max } => {
                let (lo, hi) = (normal_cdf((min - mean) / sd), normal_cdf((max - mean) / sd));
                let x = mean + sd * normal_quantile(lo + u * (hi - lo));
                // The CDF's last-digit error must not step outside the bounds.
                x.clamp(min, max)
            }
            Distribution::Lognormal { median, sigma_log } => {
                median * (sigma_log * normal_quantile(u)).exp()
            }
        }
    }

    /// The smallest and largest value a sample can take (to [`TAIL_SIGMAS`] for the
    /// unbounded ones).
    pub fn reach(&self) -> (f64, f64) {
        match *self {
            Distribution::Uniform { min, max } | Distribution::TruncatedNormal { min, max, .. } => {
                (min, max)
            }
            Distribution::Normal { mean, sd } => (mean - TAIL_SIGMAS * sd, mean + TAIL_SIGMAS * sd),
            Distribution::Lognormal { median, sigma_log } => (
                median * (-TAIL_SIGMAS * sigma_log).exp(),
                median * (TAIL_SIGMAS * sigma_log).exp(),
            ),
        }
    }

    /// The value the problem keeps when the key is not drawn: the median.
    pub fn median(&self) -> f64 {
        self.sample(0.5)
    }

    /// What is wrong with the parameters on their own, as (parameter, value, what is allowed).
    pub fn check(&self) -> Option<(&'static str, String, String)> {
        let finite = |name: &'static str, v: f64| {
            (!v.is_finite()).then(|| (name, v.to_string(), "a finite number".to_string()))
        };
        let positive = |name: &'static str, v: f64| {
            (v.is_nan() || v <= 0.0).then(|| (name, compact_number(v), "a number > 0".to_string()))
        };
        let ordered = |min: f64, max: f64| {
            (min >= max).then(|| {
                (
                    "min",
                    format!("{} (max {})", compact_number(min), compact_number(max)),
                    "min < max".to_string(),
                )
            })
        };
        match *self {
            Distribution::Uniform { min, max } => finite("min", min)
                .or_else(|| finite("max", max))
                .or_else(|| ordered(min, max)),
            Distribution::Normal { mean, sd } => finite("mean", mean)
                .or_else(|| finite("sd", sd))
                .or_else(|| positive("sd", sd)),
            Distribution::TruncatedNormal { mean, sd, min, max } => finite("mean", mean)
                .or_else(|| finite("sd", sd))
                .or_else(|| positive("sd", sd))
                .or_else(|| finite("min", min))
                .or_else(|| finite("max", max))
                .or_else(|| ordered(min, max))
                .or_else(|| {
                    // Below this mass the inverse CDF has no digits left to place samples by.
                    let mass = normal_cdf((max - mean) / sd) - normal_cdf((min - mean) / sd);
                    (mass < 1e-6).then(|| {
                        (
                            "mean",
                            compact_number(mean),
                            format!(
                                "a mean whose normal puts at least 1e-6 of its mass in \
                                 [min, max]: it puts {mass:.1e} there"
                            ),
                        )
                    })
                }),
            Distribution::Lognormal { median, sigma_log } => finite("median", median)
                .or_else(|| positive("median", median))
                .or_else(|| finite("sigma_log", sigma_log))
                .or_else(|| positive("sigma_log", sigma_log)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mean of `d` over a fine midpoint rule in the unit interval.
    fn mean(d: &Distribution) -> f64 {
        let n = 200_000;
        (0..n)
            .map(|i| d.sample((i as f64 + 0.5) / n as f64))
            .sum::<f64>()
            / n as f64
    }

    #[test]
    fn means_match_their_closed_forms() {
        let uniform = Distribution::Uniform {
            min: 5e-6,
            max: 20e-6,
        };
        assert!((mean(&uniform) - 12.5e-6).abs() < 1e-15);
        let normal = Distribution::Normal {
            mean: 0.2,
            sd: 0.02,
        };
        assert!((mean(&normal) - 0.2).abs() < 1e-9);
        // Lognormal mean: median exp(sigma^2 / 2).
        let lognormal = Distribution::Lognormal {
            median: 0.5,
            sigma_log: 0.1,
        };
        assert!((mean(&lognormal) - 0.5 * (0.005f64).exp()).abs() < 1e-6);
        // Truncated normal mean: mu + sd (phi(a) - phi(b)) / (Phi(b) - Phi(a)); for [mu, inf)
        // that is mu + sd sqrt(2 / pi).
        let half = Distribution::TruncatedNormal {
            mean: 1.0,
            sd: 0.1,
            min: 1.0,
            max: 10.0,
        };
        let exact = 1.0 + 0.1 * (2.0 / std::f64::consts::PI).sqrt();
        assert!((mean(&half) - exact).abs() < 1e-5, "{}", mean(&half));
    }

    #[test]
    fn truncated_samples_stay_inside_their_bounds() {
        let d = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            min: 2.0,
            max: 2.5,
        };
        for u in [1e-8, 0.001, 0.5, 0.999, 1.0 - 1e-8] {
            let x = d.sample(u);
            assert!((2.0..=2.5).contains(&x), "{u}: {x}");
        }
        assert_eq!(d.reach(), (2.0, 2.5));
    }

    #[test]
    fn bad_parameters_are_named() {
        let name = |d: Distribution| d.check().map(|(name, _, _)| name);
        assert_eq!(
            name(Distribution::Normal {
                mean: 1.0,
                sd: -1.0
            }),
            Some("sd")
        );
        assert_eq!(
            name(Distribution::Uniform { min: 2.0, max: 1.0 }),
            Some("min")
        );
        let crossed = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            min: 1.0,
            max: 1.0,
        };
        assert_eq!(name(crossed), Some("min"));
        let far = Distribution::TruncatedNormal {
            mean: 0.0,
            sd: 1.0,
            min: 10.0,
            max: 11.0,
        };
        assert_eq!(name(far), Some("mean"));
        let lognormal = Distribution::Lognormal {
            median: 0.0,
            sigma_log: 0.1,
        };
        assert_eq!(name(lognormal), Some("median"));
        assert_eq!(
            name(Distribution::Uniform {
                min: 0.0,
                max: f64::NAN
            }),
            Some("max")
        );
    }
}
