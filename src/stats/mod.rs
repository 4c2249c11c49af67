//! The statistics engine: scrambled Sobol points and Saltelli/Jansen sensitivity indices
//! (`sobol`), the normal distribution's CDF and quantile, Clopper-Pearson intervals and
//! sample quantiles (`probability`), and the distributions an uncertain input can take
//! (`distribution`). Like `sweep/` and `optimise/`, it knows nothing about rotors: the
//! uncertainty study maps its unit-cube points onto problem keys.

pub mod distribution;
pub mod probability;
pub mod sobol;

pub use distribution::Distribution;
pub use probability::{clopper_pearson, Proportion};
