//! The design study: a problem file's machine with its design space, scenarios and objective
//! (the [`Study`]), the sweep and optimisation drivers that run it through the engines into
//! typed results files, and the analyses of those results that a report shows.
//!
//! At the root, the study and its drivers: `setup` (the [`Study`], its validation, hashes and
//! results paths), `command` (which sections each command reads), `design` (design
//! variables), `scenarios` (expansion and aggregation), `evaluate` (one design over every
//! scenario), `records` (the typed sweep row), `sweep` and `optimise` (the drivers), `drop`
//! (one drop), `shown` (traced drops for figures), `bearing` (the recommended design's
//! spin-down), `paper` (the paper's window) and `gather` (everything a report shows). By
//! sub-concept: `robust/` (robust evaluation: tolerance boxes, scenario ranges and their
//! refinement, the drop cache), `uncertainty/` (the `[uncertainty]` study) and `analyses/`
//! (window, sensitivity, convergence, grid checks, the nominal twin).

mod analyses;
mod bearing;
mod command;
mod design;
mod drop;
mod evaluate;
mod gather;
mod optimise;
mod paper;
mod records;
mod robust;
mod scenarios;
mod setup;
mod shown;
mod sweep;
mod uncertainty;

pub use crate::stats::Distribution;
pub use crate::stats::{clopper_pearson, Proportion};
pub use analyses::campbell::{
    campbell, rotor_campbell, Campbell, CriticalSpeed, ModeShape, Station, StationKind,
};
pub use analyses::convergence::{
    convergence, tightened, Convergence, ConvergenceRow, CONVERGENCE_LIMIT, TIGHTENING,
};
pub use analyses::grid::{GridPoint, SweepGrid};
pub use analyses::planes::{planes, PlaneView};
pub use analyses::robustness::{
    dense_speeds, robustness, speed_curve, Robustness, SpeedCurve, DENSE_SPEEDS,
};
pub use analyses::sensitivity::{
    sensitivity, Probe, Sensitivity, SensitivityRow, SENSITIVITY_STEP,
};
pub use analyses::window::{design_window, WindowEdge, EDGE_STEPS, SCAN_POINTS};
pub use bearing::{
    bearing_check, buffer_comparison, dissipation, passing_values, replay_plane, BearingRun,
    BufferComparison, DecidingInput, Dissipation, Passing, PassingValue, SpinCriterion,
    DISSIPATION_TERMS,
};
pub use command::{refuse_overrides_modes_ignores, refuse_unread_overrides, Command};
pub use design::{DesignSpace, Variable};
pub use drop::{single_drop, SingleDrop};
pub use evaluate::{DesignEvaluation, ScenarioResult};
pub use gather::{gather, GridAlternative, ListedDesign, ReportSpec, StudyResults};
pub use optimise::{
    optimise_options, optimize, optimize_with, Challenger, OptimiseOverrides, OptimiseReport,
};
pub use paper::{BufferWindow, DAMPING_KEY, PAPER_WINDOW, STIFFNESS_KEY};
pub use records::SweepRow;
pub use robust::cases::SCREEN_FRACTION;
pub use robust::cases::{Case, DropCache, Quantity};
pub use robust::range::{
    coarse_grid, impact_time_bound_s, min_samples, refine, RangeAxis, RangeSpec, Varied,
    DEFAULT_SAMPLES, REFINE_TOLERANCE, SAMPLES_PER_PERIOD,
};
pub use robust::tolerance::{box_points, BoxPoints, MAX_TOLERANCED};
pub use scenarios::{aggregate, Aggregate, Combine, ScenarioSpec};
pub use setup::Study;
pub use shown::{show, traced_problem, PlaneTrace, ShownDesign, ShownRun, TRACE_INTERVAL_S};
pub use sweep::{merge, read_sweep, sweep, sweep_cases, SweepOutcome, SweepRecord};
pub use uncertainty::reliability::Reliability;
pub use uncertainty::run::{uncertainty, uncertainty_at, UncertaintyOptions, UncertaintyOutcome};
pub use uncertainty::section::{uncertainty_scenarios, Uncertainty, UncertaintySpec};
pub use uncertainty::summary::{ForceQuantiles, SobolIndices, UncertaintySummary};
