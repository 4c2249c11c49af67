//! The design study: a problem file's machine with its design space, scenarios and objective
//! (the [`Study`]), the sweep and optimisation drivers that run it through the engines into
//! typed results files, and the analyses of those results that a report shows.
//!
//! Files by concern: `setup` (the [`Study`], its validation, hashes and results paths),
//! `command` (which sections each command reads),
//! `design` (design variables), `tolerance` (tolerance boxes), `scenarios` (expansion and
//! aggregation), `range` (continuous scenario ranges: sampling and refinement), `evaluate`
//! (one design over every scenario), `robust` (one design over its box and ranges, cached),
//! `generation` (scenario generation, the outer approximation of the robust optimisation),
//! `records` (the typed sweep row), `sweep` and `optimise` (the
//! drivers), `drop` (one drop), `shown` (traced drops for figures), `window`, `sensitivity`,
//! `convergence` and `grid` (the analyses), `paper` (the paper's window), `gather`
//! (everything a report shows), and the uncertainty study: `uncertainty` (the
//! `[uncertainty]` section and its run), `distribution`, `sobol` (points and indices) and
//! `probability` (intervals, quantiles).

mod bearing;
mod command;
mod convergence;
mod design;
mod drop;
mod evaluate;
mod gather;
mod grid;
mod optimise;
mod paper;
mod range;
mod records;
mod robust;
mod robustness;
mod scenarios;
mod sensitivity;
mod setup;
mod shown;
mod sweep;
mod tolerance;
mod uncertainty;
mod window;

pub use crate::stats::Distribution;
pub use crate::stats::{clopper_pearson, Proportion};
pub use bearing::{bearing_check, BearingRun};
pub use command::{refuse_unread_overrides, Command};
pub use convergence::{
    convergence, tightened, Convergence, ConvergenceRow, CONVERGENCE_LIMIT, TIGHTENING,
};
pub use design::{DesignSpace, Variable};
pub use drop::{single_drop, SingleDrop};
pub use evaluate::{DesignEvaluation, ScenarioResult};
pub use gather::{gather, ListedDesign, ReportSpec, StudyResults};
pub use grid::{GridPoint, SweepGrid};
pub use optimise::{optimise_options, optimize, optimize_with, OptimiseOverrides, OptimiseReport};
pub use paper::{BufferWindow, DAMPING_KEY, PAPER_WINDOW, STIFFNESS_KEY};
pub use range::{
    coarse_grid, impact_time_bound_s, min_samples, refine, RangeAxis, RangeSpec, Varied,
    DEFAULT_SAMPLES, REFINE_TOLERANCE, SAMPLES_PER_PERIOD,
};
pub use records::SweepRow;
pub use robust::{Case, DropCache, Quantity};
pub use robustness::{robustness, speed_curve, Robustness, SpeedCurve, DENSE_SPEEDS};
pub use scenarios::{aggregate, Aggregate, Combine, ScenarioSpec};
pub use sensitivity::{sensitivity, Probe, Sensitivity, SensitivityRow, SENSITIVITY_STEP};
pub use setup::Study;
pub use shown::{show, traced_problem, ShownDesign, ShownRun, TRACE_INTERVAL_S};
pub use sweep::{merge, read_sweep, sweep, sweep_cases, SweepOutcome, SweepRecord};
pub use tolerance::{box_points, BoxPoints, MAX_TOLERANCED};
pub use uncertainty::{
    uncertainty, uncertainty_at, uncertainty_scenarios, ForceQuantiles, Reliability, SobolIndices,
    Uncertainty, UncertaintyOptions, UncertaintyOutcome, UncertaintySpec, UncertaintySummary,
};
pub use window::{design_window, WindowEdge, EDGE_STEPS};
