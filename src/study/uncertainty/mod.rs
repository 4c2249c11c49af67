//! The uncertainty study: one design under the `[uncertainty]` distributions. `section` (the
//! section, its checks and the scenario points each sample meets), `sampling` (the samples on
//! scrambled Sobol points), `run` (the drops through the sweep engine's store), `summary`
//! (failure probabilities, force quantiles, Sobol indices) and `reliability` (the bound a
//! robust study holds a design to).

pub(super) mod reliability;
pub(super) mod run;
pub(super) mod sampling;
pub(super) mod section;
pub(super) mod summary;
