//! The design study: a problem file's machine with its design space, scenarios and objective
//! (the [`Study`]), the sweep and optimisation drivers that run it through the engines into
//! typed results files, and the analyses of those results that a report shows.
//!
//! Files by concern: `setup` (the [`Study`], its validation, hashes and results paths),
//! `design` (design variables), `scenarios` (expansion and aggregation), `evaluate` (one
//! design over every scenario), `records` (the typed sweep row), `sweep` and `optimise` (the
//! drivers), `drop` (one drop), `shown` (traced drops for figures), `window`, `sensitivity`,
//! `convergence` and `grid` (the analyses), `paper` (the paper's window), `gather`
//! (everything a report shows), and the uncertainty study: `uncertainty` (the
//! `[uncertainty]` section and its run), `distribution`, `sobol` (points and indices) and
//! `probability` (intervals, quantiles).

mod convergence;
mod design;
mod distribution;
mod drop;
mod evaluate;
mod gather;
mod grid;
mod optimise;
mod paper;
mod probability;
mod records;
mod scenarios;
mod sensitivity;
mod setup;
mod shown;
mod sobol;
mod sweep;
mod uncertainty;
mod window;

pub use convergence::{
    convergence, tightened, Convergence, ConvergenceRow, CONVERGENCE_LIMIT, TIGHTENING,
};
pub use design::{DesignSpace, Variable};
pub use distribution::Distribution;
pub use drop::{single_drop, SingleDrop};
pub use evaluate::{DesignEvaluation, ScenarioResult};
pub use gather::{gather, ListedDesign, ReportSpec, StudyResults};
pub use grid::{GridPoint, SweepGrid};
pub use optimise::{optimise_options, optimize, optimize_with, OptimiseOverrides, OptimiseReport};
pub use paper::{BufferWindow, DAMPING_KEY, PAPER_WINDOW, STIFFNESS_KEY};
pub use probability::{clopper_pearson, Proportion};
pub use records::SweepRow;
pub use scenarios::{aggregate, Aggregate, Combine, ScenarioSpec};
pub use sensitivity::{sensitivity, Probe, Sensitivity, SensitivityRow, SENSITIVITY_STEP};
pub use setup::Study;
pub use shown::{show, traced_problem, ShownDesign, ShownRun, TRACE_INTERVAL_S};
pub use sweep::{merge, read_sweep, sweep, sweep_cases, SweepOutcome, SweepRecord};
pub use uncertainty::{
    design_at, uncertainty, uncertainty_scenarios, ForceQuantiles, Reliability, SobolIndices,
    Uncertainty, UncertaintyOptions, UncertaintyOutcome, UncertaintySpec, UncertaintySummary,
};
pub use window::{design_window, WindowEdge, EDGE_STEPS};
