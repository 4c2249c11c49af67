//! The numerical convergence check of a design: its peak forces re-simulated with every
//! tolerance tightened, and the scenarios where they move too much.

use rayon::prelude::*;

use crate::measure::simulate;
use crate::problem::Problem;
use crate::study::Study;
use crate::Result;

/// Tolerances are divided by this for the check.
pub const TIGHTENING: f64 = 100.0;
/// Peak forces that move by more than this fraction under tightened tolerances are flagged.
pub const CONVERGENCE_LIMIT: f64 = 0.02;

/// One scenario's peaks at the problem's tolerances and at tightened ones (N).
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergenceRow {
    /// The scenario's label.
    pub scenario: String,
    /// Peak contact force at the problem's tolerances (N).
    pub peak_n: f64,
    /// The same, tightened (N).
    pub peak_tight_n: f64,
    /// First-impact peak at the problem's tolerances (N).
    pub first_impact_n: f64,
    /// The same, tightened (N).
    pub first_impact_tight_n: f64,
}

/// The convergence check of a design, one row per scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Convergence {
    /// The rows, in scenario order.
    pub rows: Vec<ConvergenceRow>,
}

impl Convergence {
    /// The scenarios whose peaks move by more than [`CONVERGENCE_LIMIT`].
    pub fn unconverged(&self) -> Vec<&str> {
        let moved = |a: f64, b: f64| (a - b).abs() / b.abs().max(f64::MIN_POSITIVE);
        self.rows
            .iter()
            .filter(|r| {
                moved(r.peak_n, r.peak_tight_n) > CONVERGENCE_LIMIT
                    || moved(r.first_impact_n, r.first_impact_tight_n) > CONVERGENCE_LIMIT
            })
            .map(|r| r.scenario.as_str())
            .collect()
    }
}

/// `problem` with every tolerance and the step floor divided by [`TIGHTENING`], and the step
/// budget to match.
pub fn tightened(problem: &Problem) -> Problem {
    let mut tight = problem.clone();
    tight.simulation = problem.simulation.scaled(1.0 / TIGHTENING);
    tight.simulation.max_steps *= 20;
    tight
}

/// Simulates `design` under every scenario of `study` at both tolerances.
pub fn convergence(study: &Study, design: &[(String, f64)]) -> Result<Convergence> {
    let rows = study
        .scenarios
        .par_iter()
        .map(|s| -> Result<ConvergenceRow> {
            let problem = study.problem(design, s)?;
            let (a, b) = rayon::join(
                || simulate(&problem, false),
                || simulate(&tightened(&problem), false),
            );
            let (a, b) = (a?.metrics, b?.metrics);
            Ok(ConvergenceRow {
                scenario: s.label.clone(),
                peak_n: a.peak_contact_force_n,
                peak_tight_n: b.peak_contact_force_n,
                first_impact_n: a.first_impact_peak_n,
                first_impact_tight_n: b.first_impact_peak_n,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Convergence { rows })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(scenario: &str, peak: (f64, f64), first: (f64, f64)) -> ConvergenceRow {
        ConvergenceRow {
            scenario: scenario.into(),
            peak_n: peak.0,
            peak_tight_n: peak.1,
            first_impact_n: first.0,
            first_impact_tight_n: first.1,
        }
    }

    #[test]
    fn a_move_beyond_the_limit_in_either_peak_is_flagged() {
        let c = Convergence {
            rows: vec![
                row("steady", (1000.0, 1010.0), (500.0, 501.0)),
                row("peak moves", (1000.0, 1030.0), (500.0, 500.0)),
                row("impact moves", (1000.0, 1000.0), (500.0, 520.0)),
            ],
        };
        assert_eq!(c.unconverged(), ["peak moves", "impact moves"]);
    }
}
