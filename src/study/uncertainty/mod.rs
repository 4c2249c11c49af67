//! The uncertainty study: one design under the `[uncertainty]` distributions, sampled on
//! scrambled Sobol points, run through the sweep engine's store, and summarised into failure
//! probabilities, force quantiles and Sobol indices; its reliability bound in a robust study.

pub(super) mod section;
