//! Everything a design report shows, gathered from a study: the sweep and optimisation results
//! (reused where they exist), drops of the designs shown, and the analyses of the
//! recommendation.

use std::collections::BTreeMap;

use rayon::prelude::*;
use serde::Deserialize;

use super::analyses::campbell::{campbell, Campbell};
use super::analyses::convergence::{convergence, Convergence};
use super::analyses::grid::{GridPoint, SweepGrid};
use super::analyses::robustness::{robustness, Robustness};
use super::analyses::sensitivity::{sensitivity, Probe, Sensitivity};
use super::analyses::window::{design_window, WindowEdge};
use super::bearing::{
    bearing_check, buffer_comparison, passing_values, BearingRun, BufferComparison, PassingValue,
};
use super::evaluate::DesignEvaluation;
use super::optimise::{optimise_options, optimize, OptimiseReport};
use super::shown::{show, ShownDesign};
use super::sweep::{read_sweep, sweep, SweepOutcome};
use super::uncertainty::run::{uncertainty, UncertaintyOptions, UncertaintyOutcome};
use super::Study;
use crate::problem::{compact_number, is_machine_key};
use crate::progress::{Event, Observer};
use crate::sweep::Shard;
use crate::{Error, Result};

/// A design the problem file asks the report to show beside the recommendation:
/// `[[report.design]]` with a `label` and design values by key.
#[derive(Debug, Clone, Deserialize)]
pub struct ListedDesign {
    /// Name in legends and tables.
    pub label: String,
    /// Problem keys and values (SI), e.g. `"buffer.stiffness_n_per_m" = 5e4`.
    #[serde(flatten)]
    pub values: BTreeMap<String, f64>,
}

/// The `[report]` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSpec {
    /// Designs to show beside the recommendation.
    #[serde(default)]
    pub design: Vec<ListedDesign>,
    /// Also show the machine without a buffer (the paper's Fig. 6).
    #[serde(default = "yes")]
    pub no_buffer: bool,
    /// Compare with the paper's design window ([`super::PAPER_WINDOW`]).
    #[serde(default = "yes")]
    pub paper_window: bool,
    /// Relative precision of the value of each deciding input at which a failing spin-down
    /// criterion passes (default 0.05: each probe is a whole spin-down to rest).
    #[serde(default = "passing_precision")]
    pub passing_precision: f64,
}

fn yes() -> bool {
    true
}

fn passing_precision() -> f64 {
    0.05
}

/// A sweep-grid design offered beside the recommendation, scored again on the
/// recommendation's own set of drops before it is compared with it.
#[derive(Debug)]
pub struct GridAlternative {
    /// The grid point, with its worst objective over the sweep's scenarios.
    pub point: GridPoint,
    /// The design: the recommendation with the grid's two keys at the point.
    pub design: Vec<(String, f64)>,
    /// Its evaluation as the recommendation's: over the tolerance box, the ranges and the
    /// scenarios when the study has them.
    pub verified: DesignEvaluation,
}

/// The grid's best design (`robust`: among those whose neighbours are all feasible too),
/// evaluated over the drops the recommendation was.
fn alternative(
    study: &Study,
    grid: &SweepGrid,
    recommended: &[(String, f64)],
    robust: bool,
) -> Option<GridAlternative> {
    let point = grid.best(robust)?;
    let design: Vec<(String, f64)> = recommended
        .iter()
        .map(|(key, value)| {
            let value = match key {
                k if *k == grid.x.key => point.x,
                k if *k == grid.y.key => point.y,
                _ => *value,
            };
            (key.clone(), value)
        })
        .collect();
    let verified = study.evaluate(&design);
    Some(GridAlternative {
        point,
        design,
        verified,
    })
}

/// The recommended design's traced drops, each listed design's and (with `no_buffer`) the
/// recommended machine's without its buffer, in that order, side by side.
fn shown_designs(
    study: &Study,
    recommended: &[(String, f64)],
    listed: &[(String, Vec<(String, f64)>)],
    no_buffer: bool,
) -> Vec<ShownDesign> {
    let listed = listed
        .iter()
        .map(|(label, values)| (label.as_str(), values.as_slice(), false));
    let without = no_buffer.then_some(("no buffer", recommended, true));
    let designs: Vec<_> = std::iter::once(("recommended", recommended, false))
        .chain(listed)
        .chain(without)
        .collect();
    designs
        .into_par_iter()
        .map(|(label, design, without)| show(study, label, design, without))
        .collect()
}

/// What a report of a study shows, every number computed.
#[derive(Debug)]
pub struct StudyResults {
    /// The `[report]` section.
    pub spec: ReportSpec,
    /// The sweep run (or found complete).
    pub swept: SweepOutcome,
    /// The sweep as grids, when it has exactly two axes.
    pub grid: Option<SweepGrid>,
    /// The optimisation run (or replayed from its log).
    pub optimum: OptimiseReport,
    /// The recommended design, in the order of the design variables.
    pub recommended: Vec<(String, f64)>,
    /// The sweep grid's best feasible design, verified as the recommendation was.
    pub grid_best: Option<GridAlternative>,
    /// The sweep grid's best design with feasible neighbours all round, verified likewise.
    pub grid_robust: Option<GridAlternative>,
    /// The recommended design, the listed ones and (if asked) the machine without buffer.
    pub shown: Vec<ShownDesign>,
    /// The recommended design's drop and spin-down to rest under every scenario.
    pub bearing: Vec<BearingRun>,
    /// What each spin-down criterion the recommended machine fails takes to pass.
    pub passing: Vec<PassingValue>,
    /// The hottest of those spin-downs beside the same at the design window's corners.
    pub buffer: Option<BufferComparison>,
    /// The design window through the recommendation.
    pub window: Vec<WindowEdge>,
    /// The recommendation's sensitivity.
    pub sensitivity: Sensitivity,
    /// The recommendation's convergence check.
    pub convergence: Convergence,
    /// The recommendation against the nominal optimum, when the study is robust.
    pub robustness: Option<Robustness>,
    /// The recommendation under the `[uncertainty]` distributions, when the file has them.
    pub uncertainty: Option<UncertaintyOutcome>,
    /// The Campbell diagram and mode shapes, when the rotor is flexible.
    pub campbell: Option<Campbell>,
}

/// Runs what the report of `study` needs and is not already in its results files, telling
/// `observer` of each stage.
pub fn gather(study: &Study, observer: &dyn Observer) -> Result<StudyResults> {
    let spec: ReportSpec = study.doc.deserialize_part("report")?;
    if !(spec.passing_precision > 0.0 && spec.passing_precision <= 1.0) {
        return Err(Error::invalid(
            study.doc.origin_of("report.passing_precision"),
            "report.passing_precision",
            compact_number(spec.passing_precision),
            "a relative precision above 0 and at most 1 (0.05 is 5 %)",
        ));
    }
    // A listed design with a bad key or value, or one whose AMBs cannot hold the rotor, is an
    // input error, found before any work.
    for (i, listed) in spec.design.iter().enumerate() {
        let values: Vec<(String, f64)> = listed.values.clone().into_iter().collect();
        let written = |key: &str| format!("report.design[{i}].{key}");
        for (key, value) in &values {
            let scenario_key = study.scenarios[0].overrides.iter().any(|(k, _)| k == key);
            if !is_machine_key(key) || scenario_key {
                return Err(Error::invalid(
                    study.doc.origin_of(&written(key)),
                    written(key),
                    compact_number(*value),
                    "a numeric key of the machine or the run that [scenarios] does not vary: \
                     a listed design is dropped under every scenario",
                ));
            }
        }
        for scenario in &study.scenarios {
            let checked = study.check_levitated(&values, scenario, "design point");
            checked.map_err(|e| {
                e.amend_invalid(|origin, key, _| {
                    if values.iter().any(|(k, _)| k == key) {
                        // The value is the listed design's own: named where the design writes it.
                        *key = written(key);
                        *origin = study.doc.origin_of(key);
                    } else {
                        *origin = format!("{origin}, with report.design[{i}] ({:?})", listed.label);
                    }
                })
            })?;
        }
    }
    let stage = |name: &str| observer.observe(&Event::Stage(name));
    stage("sweep (resumes from existing results)");
    let swept = sweep(study, None, Shard::ALL, observer)?;
    let records = read_sweep(&swept.path)?;
    let grid = study
        .sweep
        .as_ref()
        .and_then(|s| SweepGrid::new(s, &study.scenarios, &records));
    stage("optimisation (replays the existing log)");
    let optimum = optimize(study, &optimise_options(study)?, None, observer)?;
    let recommended = study.design.values_of(&optimum.best);
    // What follows depends on the recommendation alone, and its stages on each other only
    // where said: the robust evaluations and the uncertainty samples (many short drops) run
    // beside the spin-downs to rest and the bisections (a few long or serial runs), so that
    // neither waits on the other's last run. Every drop is deterministic, and a drop two
    // stages share is the same whichever runs it first: the numbers do not depend on the
    // order or on the thread count.
    let (drops, checks) = rayon::join(
        || -> Result<_> {
            stage("the sweep grid's best designs over the recommendation's drops");
            let (grid_best, grid_robust) = grid.as_ref().map_or((None, None), |g| {
                let best = || alternative(study, g, &recommended, false);
                let robust = || alternative(study, g, &recommended, true);
                // The same point twice is evaluated once, the second time from the drop cache.
                if g.best(false) == g.best(true) {
                    (best(), robust())
                } else {
                    rayon::join(best, robust)
                }
            });
            if study.is_robust() {
                stage("robustness: nominal optimum, both designs over the box and ranges, speed curves");
            }
            let robustness = robustness(study, &optimum, observer)?;
            let uncertainty = match study.doc.table().get("uncertainty") {
                Some(_) => {
                    stage("uncertainty of the recommendation (resumes from existing results)");
                    let options = UncertaintyOptions::default();
                    Some(uncertainty(study, &recommended, &options, observer)?)
                }
                None => None,
            };
            Ok((grid_best, grid_robust, robustness, uncertainty))
        },
        || {
            stage("drops of the designs shown, spin-down of the recommended design, design window");
            let listed: Vec<(String, Vec<(String, f64)>)> = spec
                .design
                .iter()
                .map(|d| (d.label.clone(), d.values.clone().into_iter().collect()))
                .collect();
            let ((shown, (bearing, window)), (sensitivity, convergence)) = rayon::join(
                || {
                    rayon::join(
                        || shown_designs(study, &recommended, &listed, spec.no_buffer),
                        || {
                            rayon::join(
                                || bearing_check(study, &recommended),
                                || {
                                    design_window(&study.design.variable, &recommended, |d| {
                                        study.holds(d)
                                    })
                                },
                            )
                        },
                    )
                },
                || {
                    rayon::join(
                        || sensitivity(&recommended, |d| study.probe(d)),
                        || convergence(study, &recommended),
                    )
                },
            );
            stage("the recommended design's failing spin-down criteria, and the same spin-down at the design window's corners");
            let (passing, buffer) = rayon::join(
                || passing_values(study, &recommended, &bearing, spec.passing_precision),
                || buffer_comparison(study, &recommended, &bearing, &window),
            );
            (
                shown,
                bearing,
                window,
                sensitivity,
                convergence,
                passing,
                buffer,
            )
        },
    );
    let (grid_best, grid_robust, robustness, uncertainty) = drops?;
    let (shown, bearing, window, sensitivity, convergence, passing, buffer) = checks;
    let convergence = convergence?;
    let campbell = campbell(study)?;
    Ok(StudyResults {
        spec,
        swept,
        grid,
        optimum,
        recommended,
        grid_best,
        grid_robust,
        shown,
        bearing,
        passing,
        buffer,
        window,
        sensitivity,
        convergence,
        robustness,
        uncertainty,
        campbell,
    })
}

impl Study {
    /// Whether `design` is feasible (every hard constraint with the required margin, the drop
    /// numerically settled) at every listed scenario, built exactly (the nominal evaluation):
    /// the feasibility of the sweep rows the map's outline draws, so that the design window
    /// and the map agree.
    pub fn holds(&self, design: &[(String, f64)]) -> bool {
        self.evaluate_listed(design)
            .per_scenario
            .iter()
            .all(|r| r.failure.is_none() && r.value.feasible)
    }

    /// The worst-case peak force of `design` over the listed scenarios and whether it is
    /// feasible there (the nominal evaluation).
    pub fn probe(&self, design: &[(String, f64)]) -> Probe {
        let eval = self.evaluate_listed(design);
        let peak_n = eval
            .per_scenario
            .iter()
            .map(|r| {
                r.metrics
                    .as_ref()
                    .map_or(f64::NAN, |m| m.peak_contact_force_n)
            })
            .fold(f64::NEG_INFINITY, f64::max);
        Probe {
            peak_n,
            feasible: eval.value.feasible,
        }
    }
}
