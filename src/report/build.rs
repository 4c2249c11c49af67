//! The design report of a study: its results gathered through [`crate::study::gather`], laid
//! out in sections and written as pages.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use super::sections::bearing::{bearing_section, compliance};
use super::sections::campbell::{campbell_section, sharp_critical_warning};
use super::sections::collision::collision_section;
use super::sections::convergence::convergence_section;
use super::sections::optimisation::optimisation_section;
use super::sections::orbit::orbit_section;
use super::sections::paper::paper_section;
use super::sections::provenance::provenance_section;
use super::sections::recommendation::{recommendation_section, recommendation_warnings};
use super::sections::robustness::robustness_section;
use super::sections::sensitivity::sensitivity_section;
use super::sections::time::time_section;
use super::sections::uncertainty::uncertainty_section;
use super::sections::window::window_section;
use super::Report;
use crate::progress::Observer;
use crate::study::{gather, Study, SENSITIVITY_STEP};
use crate::Result;

/// What `report` wrote and found.
#[derive(Debug, Clone, serde::Serialize)]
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

/// Writes the design report of `study` to `dir`, running only the sweep cases and
/// optimiser evaluations not already in its results files, and telling `observer` how far
/// it has got.
pub fn build_report(study: &Study, dir: &Path, observer: &dyn Observer) -> Result<ReportOutcome> {
    super::page::check_report_dir(dir)?;
    let results = gather(study, observer)?;
    let grid = results.grid.as_ref();
    let optimum = &results.optimum;
    let paper = results.spec.paper_window;
    let mut warnings = recommendation_warnings(optimum, &results.convergence);
    if grid.is_none() {
        warnings.push("the sweep does not have exactly two axes: no maps are drawn".into());
    }
    for row in results.sensitivity.rows.iter().filter(|r| !r.holds()) {
        warnings.push(format!(
            "{} within ±{} % of the recommendation misses a requirement (see Sensitivity and \
             the design window): hold its tolerance tighter, or pick a design deeper inside the window",
            crate::problem::label::symbol(&row.key),
            SENSITIVITY_STEP * 100.0
        ));
    }
    let speed_range = study
        .ranges
        .iter()
        .find(|r| r.key == crate::problem::keys::ROTOR_SPEED);
    if let (Some(c), Some(range)) = (&results.campbell, speed_range) {
        warnings.extend(sharp_critical_warning(
            c,
            (
                range.min.abs().min(range.max.abs()),
                range.min.abs().max(range.max.abs()),
            ),
            range.spacing(),
        ));
    }
    let verdicts = compliance(study, &results.bearing, &results.passing);
    let mut sections = vec![recommendation_section(
        study,
        optimum,
        &results.window,
        results.grid_robust.as_ref(),
        &verdicts,
        &warnings,
    )];
    if let Some(r) = &results.robustness {
        sections.push(robustness_section(study, r)?);
    }
    if let Some(summary) = results
        .uncertainty
        .as_ref()
        .and_then(|u| u.summary.as_ref())
    {
        sections.push(uncertainty_section(summary)?);
    }
    let critical_rpm: Vec<f64> = results
        .campbell
        .iter()
        .flat_map(|c| c.critical.iter().map(|critical| critical.speed_rpm))
        .collect();
    sections.extend([
        window_section(study, optimum, &results.window, grid, paper)?,
        collision_section(study, optimum, grid, paper)?,
        orbit_section(study, &results.shown)?,
        time_section(study, &results.shown)?,
    ]);
    if let Some(c) = &results.campbell {
        sections.push(campbell_section(c)?);
    }
    sections.extend([
        bearing_section(
            study,
            &results.bearing,
            results.buffer.as_ref(),
            &verdicts,
            &critical_rpm,
        )?,
        sensitivity_section(&results.sensitivity),
        optimisation_section(
            optimum,
            results.grid_best.as_ref(),
            &study.design,
            study.objective.infeasible_penalty,
        )?,
        convergence_section(&results.convergence),
        paper_section(optimum, grid, paper),
        provenance_section(study, &results.swept.path, &optimum.log),
    ]);
    let report = Report {
        title: format!("Elastic-buffer design report: {}", study.doc.origin()),
        sections,
    };
    super::write_report(&report, dir)?;
    Ok(ReportOutcome {
        html: dir.join("index.html"),
        sweep: results.swept.path.clone(),
        log: optimum.log.clone(),
        recommended: optimum.best.clone(),
        warnings,
        sweep_simulated: results.swept.evaluated,
        designs_simulated: optimum.fresh_evaluations,
    })
}
