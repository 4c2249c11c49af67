//! The design report of a study: reuses (or completes) its sweep and optimisation results,
//! simulates what the figures and the recommendation need, and assembles the pages.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Deserialize;

use super::sections::{
    collision_section, convergence_section, optimisation_section, orbit_section, paper_section,
    provenance_section, recommendation_section, recommendation_warnings, sensitivity_section,
    time_section, window_section,
};
use super::Report;
use crate::commands;
use crate::design::Study;
use crate::metrics::Metrics;
use crate::objective::Mode;
use crate::problem::Problem;
use crate::simulation::{simulate, Sample};
use crate::sweep::{self, Scenario, Shard, SweepTable};
use crate::Result;

/// Bisection steps when locating an edge of the design window (each halves the bracket:
/// 8 steps pin an edge to 0.4 % of the design range).
const EDGE_STEPS: usize = 8;
/// Relative change of each design variable in the sensitivity table.
pub(super) const SENSITIVITY_STEP: f64 = 0.2;
/// Tolerances are divided by this for the convergence check of the recommended design.
pub(super) const TIGHTENING: f64 = 100.0;
/// Peak forces that move by more than this under tightened tolerances are flagged.
pub(super) const CONVERGENCE_LIMIT: f64 = 0.02;
/// Output interval of the traces drawn in the report (s).
const TRACE_INTERVAL_S: f64 = 2e-5;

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
    /// Compare with the paper's design window (K_f 7e5-5e6 N/m, C_f 2000-8000 N s/m).
    #[serde(default = "yes")]
    pub paper_window: bool,
}

fn yes() -> bool {
    true
}

/// What `report` wrote and found.
#[derive(Debug, Clone)]
pub struct ReportOutcome {
    /// `DIR/index.html`.
    pub html: PathBuf,
    /// The sweep results used.
    pub sweep: PathBuf,
    /// The optimisation log used.
    pub log: PathBuf,
    /// The recommended design by key.
    pub recommended: BTreeMap<String, f64>,
    /// Every warning the report raises.
    pub warnings: Vec<String>,
    /// Sweep cases simulated by this run (0 when the results were complete).
    pub sweep_simulated: usize,
    /// Designs the optimiser simulated by this run (0 when its log was complete).
    pub designs_simulated: usize,
}

/// A drop's metrics and sampled history.
pub(super) type Run = Result<(Metrics, Vec<Sample>)>;

/// One design's drops with traces, one per scenario (by label).
pub(super) struct Shown {
    pub(super) label: String,
    pub(super) runs: Vec<(String, Run)>,
}

/// The sweep grid as maps: per scenario, a value per (row = second axis, column = first axis).
pub(super) struct Grid {
    pub(super) x_key: String,
    pub(super) y_key: String,
    pub(super) xs: Vec<f64>,
    pub(super) ys: Vec<f64>,
    /// Scenario label -> column name -> grid of values.
    pub(super) cells: BTreeMap<String, BTreeMap<String, Vec<Vec<f64>>>>,
    /// Scenario label -> feasible grid.
    pub(super) feasible: BTreeMap<String, Vec<Vec<bool>>>,
}

/// Writes the design report of `study` to `dir`, running only the sweep cases and
/// optimiser evaluations not already in its results files.
pub fn build_report(study: &Study, dir: &Path, progress: bool) -> Result<ReportOutcome> {
    let spec: ReportSpec = study.doc.deserialize_part("report")?;
    // A listed design with a bad key or value is an input error, found before any work.
    for listed in &spec.design {
        let values: Vec<(String, f64)> = listed.values.clone().into_iter().collect();
        study.problem(&values, &study.scenarios[0])?;
    }
    let say = |what: &str| {
        if progress {
            eprintln!("report: {what}");
        }
    };
    say("sweep (resumes from existing results)");
    let swept = commands::sweep(study, None, Shard::ALL, progress)?;
    let table = sweep::load(&swept.path)?;
    say("optimisation (replays the existing log)");
    let options = commands::optimise_options(study)?;
    let optimum = commands::optimize(study, &options, None, progress)?;
    // In the design's variable order: the window and sensitivity index it that way.
    let recommended: Vec<(String, f64)> = study
        .design
        .variable
        .iter()
        .map(|v| (v.key.clone(), optimum.best[&v.key]))
        .collect();

    say("drops of the designs shown");
    let mut shown = vec![show(study, "recommended", &recommended, None)];
    for listed in &spec.design {
        let values: Vec<(String, f64)> = listed.values.clone().into_iter().collect();
        shown.push(show(study, &listed.label, &values, None));
    }
    if spec.no_buffer {
        shown.push(show(study, "no buffer", &recommended, Some("none")));
    }
    say("design window, sensitivity and convergence checks");
    let window = design_window(study, &recommended);
    let sensitivity = sensitivity(study, &recommended);
    let convergence = convergence(study, &recommended)?;

    let grid = Grid::from_table(study, &table);
    let mut warnings = recommendation_warnings(study, &optimum, &convergence);
    if grid.is_none() {
        warnings.push("the sweep does not have exactly two axes: no maps are drawn".into());
    }
    for (key, _, _, down_ok, _, up_ok) in &sensitivity.rows {
        if !(down_ok & up_ok) {
            warnings.push(format!(
                "{key} within ±{} % of the recommendation misses a requirement (see Sensitivity and \
                 the design window): hold its tolerance tighter, or pick a design deeper inside the window",
                SENSITIVITY_STEP * 100.0
            ));
        }
    }
    let report = Report {
        title: format!("Elastic-buffer design report: {}", study.doc.origin()),
        sections: vec![
            recommendation_section(study, &optimum, &window, grid.as_ref(), &warnings),
            window_section(study, &optimum, &window, grid.as_ref(), spec.paper_window)?,
            collision_section(study, &optimum, grid.as_ref(), spec.paper_window)?,
            orbit_section(study, &shown)?,
            time_section(study, &shown)?,
            sensitivity_section(&sensitivity),
            optimisation_section(&optimum, grid.as_ref())?,
            convergence_section(&convergence),
            paper_section(&optimum, grid.as_ref(), spec.paper_window),
            provenance_section(study, &swept.path, &optimum.log),
        ],
    };
    super::write_report(&report, dir)?;
    Ok(ReportOutcome {
        html: dir.join("index.html"),
        sweep: swept.path,
        log: optimum.log.clone(),
        recommended: optimum.best.clone(),
        warnings,
        sweep_simulated: swept.evaluated,
        designs_simulated: optimum.fresh_evaluations,
    })
}

pub(super) fn problem_of(
    study: &Study,
    design: &[(String, f64)],
    scenario: &Scenario,
    buffer: Option<&str>,
) -> Result<Problem> {
    let mut doc = study.doc_at(design, scenario)?;
    if let Some(kind) = buffer {
        doc.set("model.buffer", toml::Value::String(kind.into()), "report")?;
    }
    doc.set_f64("simulation.output_interval_s", TRACE_INTERVAL_S, "report")?;
    doc.resolve()
}

fn show(study: &Study, label: &str, design: &[(String, f64)], buffer: Option<&str>) -> Shown {
    let runs = study
        .scenarios
        .par_iter()
        .map(|s| {
            let run = problem_of(study, design, s, buffer)
                .and_then(|p| simulate(&p, true))
                .map(|r| (r.metrics, r.trace));
            (s.label.clone(), run)
        })
        .collect();
    Shown {
        label: label.to_string(),
        runs,
    }
}

/// Holds every hard constraint physically (margin >= 0, whatever margin is required) at
/// every scenario.
fn holds(study: &Study, design: &[(String, f64)]) -> bool {
    let hard: Vec<&str> = study
        .objective
        .constraint_modes()
        .iter()
        .filter(|(_, mode, _)| *mode == Mode::Hard)
        .map(|(name, _, _)| *name)
        .collect();
    study.evaluate(design).per_scenario.iter().all(|r| {
        r.failure.is_none()
            && hard
                .iter()
                .all(|name| r.value.constraints.get(*name).is_some_and(|m| *m >= 0.0))
    })
}

/// One variable's window along its line through the optimum: the edges (value, or `None`
/// when the constraint holds up to the design bound) below and above.
pub(super) struct Edge {
    pub(super) key: String,
    pub(super) value: f64,
    pub(super) low: Option<f64>,
    pub(super) high: Option<f64>,
    pub(super) bounds: (f64, f64),
}

fn design_window(study: &Study, best: &[(String, f64)]) -> Vec<Edge> {
    study
        .design
        .variable
        .iter()
        .enumerate()
        .map(|(i, var)| {
            let at = |u: f64| {
                let mut d = best.to_vec();
                let slot = d
                    .iter_mut()
                    .find(|(k, _)| *k == var.key)
                    .expect("design has its keys");
                slot.1 = var.from_unit(u);
                d
            };
            let u0 = var.to_unit(best[i].1).clamp(0.0, 1.0);
            let edge = |bound: f64| -> Option<f64> {
                if holds(study, &at(bound)) {
                    return None;
                }
                let (mut inside, mut outside) = (u0, bound);
                for _ in 0..EDGE_STEPS {
                    let mid = 0.5 * (inside + outside);
                    if holds(study, &at(mid)) {
                        inside = mid;
                    } else {
                        outside = mid;
                    }
                }
                Some(var.from_unit(inside))
            };
            Edge {
                key: var.key.clone(),
                value: best[i].1,
                low: edge(0.0),
                high: edge(1.0),
                bounds: (var.min, var.max),
            }
        })
        .collect()
}

/// Worst-case peak force (N) and feasibility of a design.
fn worst_peak(study: &Study, design: &[(String, f64)]) -> (f64, bool) {
    let eval = study.evaluate(design);
    let peak = eval
        .per_scenario
        .iter()
        .map(|r| {
            r.metrics
                .as_ref()
                .map_or(f64::NAN, |m| m.peak_contact_force_n)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    (peak, eval.value.feasible)
}

pub(super) struct Sensitivity {
    pub(super) base: f64,
    pub(super) rows: Vec<(String, f64, f64, bool, f64, bool)>,
}

fn sensitivity(study: &Study, best: &[(String, f64)]) -> Sensitivity {
    let (base, _) = worst_peak(study, best);
    let rows = best
        .iter()
        .map(|(key, value)| {
            let at = |factor: f64| {
                let d: Vec<(String, f64)> = best
                    .iter()
                    .map(|(k, v)| (k.clone(), if k == key { v * factor } else { *v }))
                    .collect();
                worst_peak(study, &d)
            };
            let (down, down_ok) = at(1.0 - SENSITIVITY_STEP);
            let (up, up_ok) = at(1.0 + SENSITIVITY_STEP);
            (key.clone(), *value, down, down_ok, up, up_ok)
        })
        .collect();
    Sensitivity { base, rows }
}

/// The recommended design's peaks at the bundled and at tightened tolerances, per scenario.
pub(super) struct Convergence {
    pub(super) rows: Vec<(String, f64, f64, f64, f64)>,
}

fn convergence(study: &Study, best: &[(String, f64)]) -> Result<Convergence> {
    let rows = study
        .scenarios
        .par_iter()
        .map(|s| -> Result<(String, f64, f64, f64, f64)> {
            let problem = study.problem(best, s)?;
            let mut tight = problem.clone();
            tight.simulation.rtol /= TIGHTENING;
            tight.simulation.atol_position_m /= TIGHTENING;
            tight.simulation.atol_velocity_m_per_s /= TIGHTENING;
            tight.simulation.atol_angle_rad /= TIGHTENING;
            tight.simulation.atol_spin_rad_per_s /= TIGHTENING;
            tight.simulation.max_steps *= 20;
            let a = simulate(&problem, false)?.metrics;
            let b = simulate(&tight, false)?.metrics;
            Ok((
                s.label.clone(),
                a.peak_contact_force_n,
                b.peak_contact_force_n,
                a.first_impact_peak_n,
                b.first_impact_peak_n,
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Convergence { rows })
}

impl Convergence {
    pub(super) fn unconverged(&self) -> Vec<&str> {
        self.rows
            .iter()
            .filter(|(_, a, b, c, d)| {
                rel(*a, *b) > CONVERGENCE_LIMIT || rel(*c, *d) > CONVERGENCE_LIMIT
            })
            .map(|r| r.0.as_str())
            .collect()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

impl Grid {
    pub(super) fn from_table(study: &Study, table: &SweepTable) -> Option<Grid> {
        let spec = study.sweep.as_ref()?;
        if spec.axis.len() != 2 {
            return None;
        }
        let (xs, ys) = (spec.axis[0].values(), spec.axis[1].values());
        let columns = &table.header.columns;
        let col = |name: &str| columns.iter().position(|c| c == name);
        let wanted = [
            "peak_contact_force_n",
            "peak_rotor_sleeve_force_n",
            "objective",
        ];
        let mut cells: BTreeMap<String, BTreeMap<String, Vec<Vec<f64>>>> = BTreeMap::new();
        let mut feasible: BTreeMap<String, Vec<Vec<bool>>> = BTreeMap::new();
        for s in &study.scenarios {
            let grids = wanted
                .iter()
                .map(|w| (w.to_string(), vec![vec![f64::NAN; xs.len()]; ys.len()]))
                .collect();
            cells.insert(s.label.clone(), grids);
            feasible.insert(s.label.clone(), vec![vec![false; xs.len()]; ys.len()]);
        }
        let position =
            |values: &[f64], v: f64| values.iter().position(|x| x.to_bits() == v.to_bits());
        for row in &table.rows {
            let (Some(i), Some(j)) = (position(&xs, row.values[0]), position(&ys, row.values[1]))
            else {
                continue;
            };
            let Some(grids) = cells.get_mut(&row.scenario) else {
                continue;
            };
            for w in wanted {
                if let Some(c) = col(w) {
                    let v = row.cells[c].parse::<f64>().unwrap_or(f64::NAN);
                    grids.get_mut(w).expect("inserted above")[j][i] = v;
                }
            }
            if let (Some(c), Some(f)) = (col("feasible"), feasible.get_mut(&row.scenario)) {
                f[j][i] = row.cells[c] == "true";
            }
        }
        Some(Grid {
            x_key: spec.axis[0].key.clone(),
            y_key: spec.axis[1].key.clone(),
            xs,
            ys,
            cells,
            feasible,
        })
    }

    /// Feasible at every scenario.
    pub(super) fn feasible_everywhere(&self) -> Vec<Vec<bool>> {
        let mut all = vec![vec![true; self.xs.len()]; self.ys.len()];
        for f in self.feasible.values() {
            for (a, r) in all.iter_mut().zip(f) {
                for (x, y) in a.iter_mut().zip(r) {
                    *x &= *y;
                }
            }
        }
        all
    }

    /// The grid point with the best worst-case objective among the feasible ones; with
    /// `robust`, among those whose grid neighbours (all eight) are feasible too, so that a
    /// design error of one grid step in any variable still meets every requirement.
    pub(super) fn best(&self, robust: bool) -> Option<(f64, f64, f64)> {
        let all = self.feasible_everywhere();
        let ok = |j: usize, i: usize| -> bool {
            if !robust {
                return all[j][i];
            }
            let rows = j.saturating_sub(1)..=(j + 1).min(self.ys.len() - 1);
            rows.into_iter()
                .all(|r| (i.saturating_sub(1)..=(i + 1).min(self.xs.len() - 1)).all(|c| all[r][c]))
        };
        let mut best: Option<(f64, f64, f64)> = None;
        for (j, y) in self.ys.iter().enumerate() {
            for (i, x) in self.xs.iter().enumerate() {
                if !ok(j, i) {
                    continue;
                }
                let worst = self
                    .cells
                    .values()
                    .map(|g| g["objective"][j][i])
                    .fold(f64::NEG_INFINITY, f64::max);
                if best.is_none_or(|b| worst < b.0) {
                    best = Some((worst, *x, *y));
                }
            }
        }
        best
    }

    pub(super) fn is_kf_cf(&self) -> bool {
        self.x_key == "buffer.stiffness_n_per_m" && self.y_key == "buffer.damping_n_s_per_m"
    }
}
