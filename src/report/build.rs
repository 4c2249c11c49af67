//! The design report of a study: reuses (or completes) its sweep and optimisation results,
//! simulates what the figures and the recommendation need, and assembles the pages.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde::Deserialize;

use super::{
    format_number, render_convergence, render_map, render_orbit, render_time, ColourScale,
    ConvergenceFigure, ConvergenceTrace, Figure, MapFigure, MapMarker, MapWindow, OrbitFigure,
    OrbitSeries, Report, Section, Table, TimeFigure, TimePanel, TimeSeries,
};
use crate::commands::{self, OptimiseReport};
use crate::design::{ScenarioResult, Study};
use crate::metrics::{Metrics, WhirlClass};
use crate::model::idx;
use crate::objective::Mode;
use crate::problem::{Problem, ProblemDoc};
use crate::simulation::{simulate, Sample};
use crate::sweep::{self, Scenario, Shard, SweepTable};
use crate::Result;

/// Bisection steps when locating an edge of the design window (each halves the bracket:
/// 8 steps pin an edge to 0.4 % of the design range).
const EDGE_STEPS: usize = 8;
/// Relative change of each design variable in the sensitivity table.
const SENSITIVITY_STEP: f64 = 0.2;
/// Tolerances are divided by this for the convergence check of the recommended design.
const TIGHTENING: f64 = 100.0;
/// Peak forces that move by more than this under tightened tolerances are flagged.
const CONVERGENCE_LIMIT: f64 = 0.02;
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
type Run = Result<(Metrics, Vec<Sample>)>;

/// One design's drops with traces, one per scenario (by label).
struct Shown {
    label: String,
    runs: Vec<(String, Run)>,
}

/// The sweep grid as maps: per scenario, a value per (row = second axis, column = first axis).
struct Grid {
    x_key: String,
    y_key: String,
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// Scenario label -> column name -> grid of values.
    cells: BTreeMap<String, BTreeMap<String, Vec<Vec<f64>>>>,
    /// Scenario label -> feasible grid.
    feasible: BTreeMap<String, Vec<Vec<bool>>>,
}

/// Writes the design report of `study` to `dir`, running only the sweep cases and
/// optimiser evaluations not already in its results files.
pub fn build_report(study: &Study, dir: &Path, progress: bool) -> Result<ReportOutcome> {
    let spec: ReportSpec = study.doc.deserialize_part("report")?;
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
            optimisation_section(study, &optimum, &table)?,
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

fn problem_of(
    study: &Study,
    design: &[(String, f64)],
    scenario: &Scenario,
    buffer: Option<&str>,
) -> Result<Problem> {
    let mut doc: ProblemDoc = study.doc.clone();
    for (key, value) in scenario.overrides.iter().chain(design) {
        doc.set_f64(key, *value, "report design")?;
    }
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

/// Holds every hard constraint physically (margin >= 0) at every scenario.
fn holds(study: &Study, design: &[(String, f64)]) -> bool {
    let eval = study.evaluate(design);
    eval.per_scenario.iter().all(|r| {
        r.failure.is_none()
            && r.metrics.as_ref().is_some_and(|m| {
                let problem = study.problem(design, &scenario_named(study, &r.scenario));
                problem.is_ok_and(|p| {
                    study
                        .objective
                        .margins(&p, m)
                        .iter()
                        .all(|(_, mode, _, margin)| *mode != Mode::Hard || *margin >= 0.0)
                })
            })
    })
}

fn scenario_named(study: &Study, label: &str) -> Scenario {
    study
        .scenarios
        .iter()
        .find(|s| s.label == label)
        .cloned()
        .expect("results name the study's scenarios")
}

/// One variable's window along its line through the optimum: the edges (value, or `None`
/// when the constraint holds up to the design bound) below and above.
struct Edge {
    key: String,
    value: f64,
    low: Option<f64>,
    high: Option<f64>,
    bounds: (f64, f64),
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

struct Sensitivity {
    base: f64,
    rows: Vec<(String, f64, f64, bool, f64, bool)>,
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
struct Convergence {
    rows: Vec<(String, f64, f64, f64, f64)>,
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
    fn unconverged(&self) -> Vec<&str> {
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
    fn from_table(study: &Study, table: &SweepTable) -> Option<Grid> {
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
    fn feasible_everywhere(&self) -> Vec<Vec<bool>> {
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
    fn best(&self, robust: bool) -> Option<(f64, f64, f64)> {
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

    fn is_kf_cf(&self) -> bool {
        self.x_key == "buffer.stiffness_n_per_m" && self.y_key == "buffer.damping_n_s_per_m"
    }
}

fn optimum_marker(optimum: &OptimiseReport, grid: &Grid) -> Option<MapMarker> {
    Some(MapMarker {
        k_f: *optimum.best.get(&grid.x_key)?,
        c_f: *optimum.best.get(&grid.y_key)?,
        label: "recommended design".into(),
    })
}

/// A scenario's name for legends: `20000 rpm` for a speed alone, the label otherwise.
fn speed_label(label: &str) -> String {
    match label.strip_prefix("rotor.speed_rpm=") {
        Some(speed) if !speed.contains(' ') => format!("{speed} rpm"),
        _ => label.to_string(),
    }
}

#[allow(clippy::too_many_arguments)]
fn maps(
    study: &Study,
    optimum: &OptimiseReport,
    grid: &Grid,
    column: &str,
    title: &str,
    colour_label: &str,
    zero_label: Option<&str>,
    id: &str,
    paper_window: bool,
) -> Result<Vec<Figure>> {
    study
        .scenarios
        .iter()
        .enumerate()
        .map(|(n, s)| {
            let fig = MapFigure {
                title: title.into(),
                speed_label: speed_label(&s.label),
                k_f: grid.xs.clone(),
                c_f: grid.ys.clone(),
                values: grid.cells[&s.label][column].clone(),
                scale: ColourScale::Log,
                colour_label: colour_label.into(),
                zero_label: zero_label.map(String::from),
                feasible: Some(grid.feasible[&s.label].clone()),
                optimum: optimum_marker(optimum, grid),
                reference: (paper_window && grid.is_kf_cf()).then(MapWindow::paper),
            };
            Ok(Figure {
                id: format!("{id}-{}", n + 1),
                caption: format!(
                    "{title} over the sweep grid at {}; the outline encloses the designs that meet \
                     every requirement at this speed, the star is the recommended design.",
                    speed_label(&s.label)
                ),
                svg: render_map(&fig)?,
            })
        })
        .collect()
}

fn metric_rows(results: &[ScenarioResult]) -> Vec<Vec<String>> {
    type Get = fn(&Metrics) -> f64;
    let numeric: [(&str, Get); 10] = [
        ("peak CB contact force (N)", |m| m.peak_contact_force_n),
        ("first-impact peak (N)", |m| m.first_impact_peak_n),
        ("peak load per bearing (N)", |m| m.peak_load_per_bearing_n),
        ("peak rotor-sleeve force (N)", |m| {
            m.peak_rotor_sleeve_force_n
        }),
        ("rotor-sleeve collisions", |m| {
            f64::from(m.rotor_sleeve_collisions)
        }),
        ("max rotor radius (um)", |m| m.max_rotor_radius_m * 1e6),
        ("rotor radius / AMB gap", |m| m.rotor_radius_over_air_gap),
        ("max penetration (um)", |m| {
            m.max_penetration_m.max(m.max_rotor_sleeve_penetration_m) * 1e6
        }),
        ("impacts", |m| f64::from(m.impacts)),
        ("backward whirl revolutions", |m| {
            (-m.whirl_revolutions).max(0.0)
        }),
    ];
    let mut rows: Vec<Vec<String>> = numeric
        .iter()
        .map(|(name, get)| {
            let values: Vec<Option<f64>> = results
                .iter()
                .map(|r| r.metrics.as_ref().map(get))
                .collect();
            let worst = values
                .iter()
                .flatten()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max);
            let mut row = vec![name.to_string()];
            row.extend(
                values
                    .iter()
                    .map(|v| v.map_or("failed".into(), format_number)),
            );
            row.push(if worst.is_finite() {
                format_number(worst)
            } else {
                "n/a".into()
            });
            row
        })
        .collect();
    let mut whirl = vec!["whirl class".to_string()];
    whirl.extend(results.iter().map(|r| {
        r.metrics
            .as_ref()
            .map_or("failed".into(), |m| m.whirl_class.as_str().into())
    }));
    whirl.push("-".into());
    rows.push(whirl);
    rows
}

/// The design in the order of the design variables.
fn design_text(study: &Study, design: &BTreeMap<String, f64>) -> String {
    study
        .design
        .variable
        .iter()
        .filter_map(|v| design.get_key_value(&v.key))
        .map(|(k, v)| format!("{k} = {}", format_number(*v)))
        .collect::<Vec<_>>()
        .join(", ")
}

fn recommendation_warnings(
    study: &Study,
    optimum: &OptimiseReport,
    convergence: &Convergence,
) -> Vec<String> {
    let mut w = Vec::new();
    if !optimum.feasible {
        w.push("no design met every requirement at every scenario: the recommendation is the least bad design found, not a safe one".into());
    }
    for r in &optimum.per_scenario {
        let Some(m) = &r.metrics else {
            w.push(format!(
                "{}: the simulation failed: {}",
                r.scenario,
                r.failure.clone().unwrap_or_default()
            ));
            continue;
        };
        if m.cb_overloaded {
            w.push(format!(
                "{}: catcher bearing overloaded ({} N per bearing, C_0 {} N)",
                r.scenario,
                format_number(m.peak_load_per_bearing_n),
                format_number(study.base.catcher_bearing.static_load_rating_n)
            ));
        }
        if m.whirl_class == WhirlClass::BackwardWhirl {
            w.push(format!(
                "{}: backward whirl ({} revolutions in the last half)",
                r.scenario,
                format_number(m.whirl_revolutions)
            ));
        }
        if m.rotor_sleeve_collisions > 0 {
            w.push(format!(
                "{}: {} rotor-sleeve collisions (peak {} N)",
                r.scenario,
                m.rotor_sleeve_collisions,
                format_number(m.peak_rotor_sleeve_force_n)
            ));
        }
        if m.pre_drop_contact {
            w.push(format!(
                "{}: contact while levitated (pre-drop contact)",
                r.scenario
            ));
        }
        if m.contact_out_of_range {
            w.push(format!(
                "{}: contact penetration beyond the contact law's range ({} um)",
                r.scenario,
                format_number(m.max_penetration_m.max(m.max_rotor_sleeve_penetration_m) * 1e6)
            ));
        }
    }
    for s in convergence.unconverged() {
        w.push(format!("{s}: the peak force moves by more than {} % when the tolerances are tightened {TIGHTENING}x: unconverged", CONVERGENCE_LIMIT * 100.0));
    }
    w
}

fn recommendation_section(
    study: &Study,
    optimum: &OptimiseReport,
    window: &[Edge],
    grid: Option<&Grid>,
    warnings: &[String],
) -> Section {
    let robust = grid.and_then(|g| g.best(true).map(|b| (g, b))).map(|(g, (obj, x, y))| {
        format!(
            "A more robust alternative from the sweep grid, whose neighbours one grid step away in \
             every direction all meet every requirement too: {} = {}, {} = {} (objective {}, against {} \
             at the recommendation).",
            g.x_key,
            format_number(x),
            g.y_key,
            format_number(y),
            format_number(obj),
            format_number(optimum.objective)
        )
    });
    let room: Vec<String> = window
        .iter()
        .map(|e| {
            let side = |edge: Option<f64>| {
                edge.map_or("to its bound".to_string(), |x| {
                    format!("{:.0} %", ((x / e.value) - 1.0).abs() * 100.0)
                })
            };
            format!(
                "{} may fall {} and rise {}",
                e.key,
                side(e.low),
                side(e.high)
            )
        })
        .collect();
    let mut header = vec!["metric".to_string()];
    header.extend(
        optimum
            .per_scenario
            .iter()
            .map(|r| speed_label(&r.scenario)),
    );
    header.push("worst".into());
    let margins = Table {
        caption: format!(
            "Constraint margins at the recommended design (worst over the scenarios; each must be at least {}).",
            format_number(study.objective.required_margin)
        ),
        header: vec!["constraint".into(), "margin".into(), "mode".into()],
        rows: study
            .objective
            .constraint_modes()
            .iter()
            .map(|(name, mode, _)| {
                vec![
                    name.to_string(),
                    optimum.constraints.get(*name).map_or("n/a".into(), |m| format_number(*m)),
                    format!("{mode:?}").to_lowercase(),
                ]
            })
            .collect(),
    };
    Section {
        heading: "Recommendation".into(),
        paragraphs: vec![
            format!("Build the buffer with {}.", design_text(study, &optimum.best)),
            format!(
                "Before a requirement fails at some scenario (each with the others held): {}.",
                room.join("; ")
            ),
            robust.unwrap_or_else(|| {
                "No sweep-grid design has feasible neighbours all round: the feasible region is \
                 thin at this grid's resolution."
                    .into()
            }),
            format!(
                "Over the scenarios ({}), the design {} every requirement; its objective (worst-case peak load per bearing over the reference load, plus penalties) is {}.",
                study.scenarios.iter().map(|s| speed_label(&s.label)).collect::<Vec<_>>().join("; "),
                if optimum.feasible { "meets" } else { "does NOT meet" },
                format_number(optimum.objective)
            ),
        ],
        tables: vec![
            Table {
                caption: "Worst case of every metric across the scenarios at the recommended design.".into(),
                header,
                rows: metric_rows(&optimum.per_scenario),
            },
            margins,
        ],
        figures: vec![],
        warnings: warnings.to_vec(),
    }
}

fn window_section(
    study: &Study,
    optimum: &OptimiseReport,
    window: &[Edge],
    grid: Option<&Grid>,
    paper: bool,
) -> Result<Section> {
    let edge_text = |e: Option<f64>, bound: f64| {
        e.map_or(format!("≥ bound {}", format_number(bound)), format_number)
    };
    let rows = window
        .iter()
        .map(|e| {
            let margin = |edge: Option<f64>| {
                edge.map_or("to the bound".into(), |x| {
                    format!("{} %", format_number((x / e.value - 1.0) * 100.0))
                })
            };
            vec![
                e.key.clone(),
                format_number(e.value),
                edge_text(e.low, e.bounds.0),
                edge_text(e.high, e.bounds.1),
                margin(e.low),
                margin(e.high),
            ]
        })
        .collect();
    let figures = match grid {
        Some(g) => maps(
            study,
            optimum,
            g,
            "peak_contact_force_n",
            "Peak catcher-bearing contact force",
            "peak CB contact force F_n (N)",
            None,
            "force-map",
            paper,
        )?,
        None => vec![],
    };
    let mut paragraphs = vec![
        "The window is where every hard constraint holds (margin at least 0) at every scenario, along each design variable through the recommended design with the others held; its edges were located by bisection with full simulations.".to_string(),
    ];
    if let Some(g) = grid {
        let all = g.feasible_everywhere();
        let count = all.iter().flatten().filter(|x| **x).count();
        paragraphs.push(format!(
            "On the {} x {} sweep grid, {count} of {} designs meet every requirement (with the required margin) at every scenario.",
            g.xs.len(),
            g.ys.len(),
            g.xs.len() * g.ys.len()
        ));
    }
    Ok(Section {
        heading: "Design window and peak catcher-bearing force".into(),
        paragraphs,
        tables: vec![Table {
            caption: "Design window through the recommended design, with the margin to each edge."
                .into(),
            header: vec![
                "variable".into(),
                "recommended".into(),
                "lower edge".into(),
                "upper edge".into(),
                "margin down".into(),
                "margin up".into(),
            ],
            rows,
        }],
        figures,
        warnings: vec![],
    })
}

fn collision_section(
    study: &Study,
    optimum: &OptimiseReport,
    grid: Option<&Grid>,
    paper: bool,
) -> Result<Section> {
    let figures = match grid {
        Some(g) => maps(
            study,
            optimum,
            g,
            "peak_rotor_sleeve_force_n",
            "Rotor-sleeve collision force",
            "peak rotor-sleeve force F_nr (N)",
            Some("0: no rotor-sleeve contact"),
            "collision-map",
            paper,
        )?,
        None => vec![],
    };
    Ok(Section {
        heading: "Rotor-sleeve collisions".into(),
        paragraphs: vec![format!(
            "Statics alone bring the rotor onto the sleeve after the drop when K_f < m_r g / s = {} N/m; light damping adds the dynamic overshoot.",
            format_number(study.base.rotor.mass_kg * study.base.model.gravity_m_per_s2 / study.base.buffer.rotor_clearance_m)
        )],
        tables: vec![],
        figures,
        warnings: vec![],
    })
}

fn orbit_section(study: &Study, shown: &[Shown]) -> Result<Section> {
    let mut figures = Vec::new();
    let mut warnings = Vec::new();
    for (n, design) in shown.iter().enumerate() {
        let mut series = Vec::new();
        for (scenario, run) in &design.runs {
            match run {
                Ok((_, trace)) => series.push(OrbitSeries {
                    label: speed_label(scenario),
                    rotor_m: trace
                        .iter()
                        .map(|s| [s.y[idx::ROTOR], s.y[idx::ROTOR + 1]])
                        .collect(),
                    sleeve_m: if design.label == "no buffer" {
                        vec![]
                    } else {
                        trace
                            .iter()
                            .map(|s| [s.y[idx::SLEEVE], s.y[idx::SLEEVE + 1]])
                            .collect()
                    },
                }),
                Err(e) => warnings.push(format!(
                    "{} at {}: {e}",
                    design.label,
                    speed_label(scenario)
                )),
            }
        }
        let fig = OrbitFigure {
            title: format!("Orbits: {}", design.label),
            series,
            clearance_m: study.base.sleeve.race_clearance_m,
            air_gap_m: study.base.amb.air_gap_m,
        };
        figures.push(Figure {
            id: format!("orbit-{}", n + 1),
            caption: format!("Rotor and sleeve orbits over the drop, {}, with the CB clearance circle and the AMB air-gap circle.", design.label),
            svg: render_orbit(&fig)?,
        });
    }
    Ok(Section {
        heading: "Orbits".into(),
        paragraphs: vec!["X points down (gravity), Y to the side; the circles are the catcher-bearing clearance c and the AMB air gap.".into()],
        tables: vec![],
        figures,
        warnings,
    })
}

fn whirl_revolutions(trace: &[Sample], spin_sign: f64) -> Vec<f64> {
    let mut total = 0.0;
    let mut last: Option<f64> = None;
    trace
        .iter()
        .map(|s| {
            let angle = (s.y[idx::SLEEVE + 1] - s.y[idx::RACE + 1])
                .atan2(s.y[idx::SLEEVE] - s.y[idx::RACE]);
            if let Some(prev) = last {
                let mut d = angle - prev;
                d -= std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
                total += d;
            }
            last = Some(angle);
            spin_sign * total / std::f64::consts::TAU
        })
        .collect()
}

fn time_section(study: &Study, shown: &[Shown]) -> Result<Section> {
    let mut figures = Vec::new();
    for (n, scenario) in study.scenarios.iter().enumerate() {
        let spin_sign =
            problem_of(study, &[], scenario, None).map_or(1.0, |p| p.rotor.speed_rpm.signum());
        let mut force = Vec::new();
        let mut whirl = Vec::new();
        for design in shown {
            let Some((_, Ok((_, trace)))) = design.runs.iter().find(|(s, _)| *s == scenario.label)
            else {
                continue;
            };
            let t_s: Vec<f64> = trace.iter().map(|s| s.t).collect();
            force.push(TimeSeries {
                label: design.label.clone(),
                t_s: t_s.clone(),
                y: trace.iter().map(|s| s.race_force).collect(),
            });
            whirl.push(TimeSeries {
                label: design.label.clone(),
                t_s,
                y: whirl_revolutions(trace, spin_sign),
            });
        }
        let fig = TimeFigure {
            title: format!("Contact force and whirl, {}", speed_label(&scenario.label)),
            panels: vec![
                TimePanel {
                    y_label: "sleeve-race force F_n (N)".into(),
                    series: force,
                },
                TimePanel {
                    y_label: "whirl angle (revolutions, spin sense)".into(),
                    series: whirl,
                },
            ],
        };
        figures.push(Figure {
            id: format!("time-{}", n + 1),
            caption: format!("Sleeve-race contact force and the whirl angle of the sleeve in the race against time, {}; a falling whirl angle is backward whirl.", speed_label(&scenario.label)),
            svg: render_time(&fig)?,
        });
    }
    Ok(Section {
        heading: "Contact force and whirl against time".into(),
        paragraphs: vec![],
        tables: vec![],
        figures,
        warnings: vec![],
    })
}

fn sensitivity_section(s: &Sensitivity) -> Section {
    let pct = |x: f64| format!("{:+.1} %", (x / s.base - 1.0) * 100.0);
    let ok = |f: bool| if f { "yes" } else { "NO" }.to_string();
    let rows = s
        .rows
        .iter()
        .map(|(key, value, down, down_ok, up, up_ok)| {
            vec![
                key.clone(),
                format_number(*value),
                format_number(*down),
                pct(*down),
                ok(*down_ok),
                format_number(*up),
                pct(*up),
                ok(*up_ok),
            ]
        })
        .collect();
    Section {
        heading: "Sensitivity".into(),
        paragraphs: vec![format!(
            "Worst-case peak CB contact force over the scenarios at the recommended design: {} N. Each design variable moved by ±{} % with the others held.",
            format_number(s.base),
            SENSITIVITY_STEP * 100.0
        )],
        tables: vec![Table {
            caption: "Change in worst-case peak force for ±20 % in each design variable, and whether the design still meets every requirement.".into(),
            header: vec!["variable".into(), "value".into(), "-20 %: peak (N)".into(), "change".into(), "feasible".into(), "+20 %: peak (N)".into(), "change".into(), "feasible".into()],
            rows,
        }],
        figures: vec![],
        warnings: vec![],
    }
}

fn optimisation_section(
    study: &Study,
    optimum: &OptimiseReport,
    table: &SweepTable,
) -> Result<Section> {
    let fig = ConvergenceFigure {
        title: format!(
            "Optimiser convergence ({}, seed {})",
            optimum.options.method, optimum.options.seed
        ),
        y_label: "best objective so far".into(),
        traces: vec![ConvergenceTrace {
            label: optimum.options.method.to_string(),
            best: optimum.history.clone(),
            stage_starts: vec![],
        }],
    };
    let grid_best = Grid::from_table(study, table).and_then(|g| g.best(false));
    let mut rows = vec![
        vec![
            "method, seed".into(),
            format!("{}, {}", optimum.options.method, optimum.options.seed),
        ],
        vec!["designs evaluated".into(), optimum.evaluations.to_string()],
        vec!["drops simulated".into(), optimum.simulations.to_string()],
        vec!["best objective".into(), format_number(optimum.objective)],
    ];
    if let Some((obj, x, y)) = grid_best {
        rows.push(vec![
            "best feasible sweep-grid point".into(),
            format!(
                "{} at ({}, {})",
                format_number(obj),
                format_number(x),
                format_number(y)
            ),
        ]);
    }
    Ok(Section {
        heading: "Optimisation".into(),
        paragraphs: vec![],
        tables: vec![Table {
            caption: "The search that found the recommendation.".into(),
            header: vec!["".into(), "".into()],
            rows,
        }],
        figures: vec![Figure {
            id: "convergence".into(),
            caption: "Best objective after each design evaluation.".into(),
            svg: render_convergence(&fig)?,
        }],
        warnings: vec![],
    })
}

fn convergence_section(c: &Convergence) -> Section {
    Section {
        heading: "Numerical convergence".into(),
        paragraphs: vec![format!("The recommended design re-simulated with every tolerance divided by {TIGHTENING}; a change above {} % is flagged.", CONVERGENCE_LIMIT * 100.0)],
        tables: vec![Table {
            caption: "Peak forces at the bundled and at tightened tolerances.".into(),
            header: vec!["scenario".into(), "peak (N)".into(), "peak, tight (N)".into(), "first impact (N)".into(), "first impact, tight (N)".into()],
            rows: c.rows.iter().map(|(s, a, b, d, e)| vec![speed_label(s), format_number(*a), format_number(*b), format_number(*d), format_number(*e)]).collect(),
        }],
        figures: vec![],
        warnings: vec![],
    }
}

fn paper_section(optimum: &OptimiseReport, grid: Option<&Grid>, paper: bool) -> Section {
    if !paper {
        return Section {
            heading: "Comparison with the paper".into(),
            paragraphs: vec!["Not asked for ([report] paper_window = false).".into()],
            ..Section::default()
        };
    }
    let window = MapWindow::paper();
    let k = optimum.best.get("buffer.stiffness_n_per_m").copied();
    let c = optimum.best.get("buffer.damping_n_s_per_m").copied();
    let inside = match (k, c) {
        (Some(k), Some(c)) => {
            k >= window.k_f[0] && k <= window.k_f[1] && c >= window.c_f[0] && c <= window.c_f[1]
        }
        _ => false,
    };
    let mut paragraphs = vec![format!(
        "The paper recommends K_f 7e5 to 5e6 N/m with C_f 2000 to 8000 N s/m. The recommended design {} inside that window.",
        if inside { "lies" } else { "does not lie" }
    )];
    if let Some(g) = grid.filter(|g| g.is_kf_cf()) {
        let all = g.feasible_everywhere();
        let mut n = 0;
        let mut ok = 0;
        for (j, y) in g.ys.iter().enumerate() {
            for (i, x) in g.xs.iter().enumerate() {
                if *x >= window.k_f[0]
                    && *x <= window.k_f[1]
                    && *y >= window.c_f[0]
                    && *y <= window.c_f[1]
                {
                    n += 1;
                    ok += usize::from(all[j][i]);
                }
            }
        }
        paragraphs.push(format!("Of the {n} sweep-grid designs inside the paper's window, {ok} meet every requirement at every scenario here."));
    }
    Section {
        heading: "Comparison with the paper".into(),
        paragraphs,
        ..Section::default()
    }
}

fn provenance_section(study: &Study, sweep: &Path, log: &Path) -> Section {
    Section {
        heading: "Provenance".into(),
        paragraphs: vec![],
        tables: vec![Table {
            caption: "Where the numbers come from.".into(),
            header: vec!["item".into(), "value".into()],
            rows: vec![
                vec!["problem file".into(), study.doc.origin().into()],
                vec![
                    "sweep results (hash)".into(),
                    format!("{} ({})", sweep.display(), study.sweep_hash()),
                ],
                vec![
                    "optimisation log (hash)".into(),
                    format!("{} ({})", log.display(), study.design_hash()),
                ],
                vec!["rotordrop".into(), env!("CARGO_PKG_VERSION").into()],
            ],
        }],
        figures: vec![],
        warnings: vec![],
    }
}
