//! The tolerance convergence section: the recommended design re-run at tighter tolerances.

use super::maps::drop_label;

use crate::report::{format_number, Section, Table};
use crate::study::{Convergence, CONVERGENCE_LIMIT, TIGHTENING};

pub(in crate::report) fn convergence_section(c: &Convergence) -> Section {
    Section {
        heading: "Numerical convergence".into(),
        paragraphs: vec![format!("The nominal design (the recommendation built exactly, at each listed scenario with the ranged keys at the problem file's values) re-simulated with every tolerance divided by {TIGHTENING}; a change above {} % is flagged.", CONVERGENCE_LIMIT * 100.0)],
        tables: vec![Table {
            full: None,
            caption: "Peak forces at the bundled and at tightened tolerances.".into(),
            header: vec!["scenario".into(), "peak (N)".into(), "peak, tight (N)".into(), "first impact (N)".into(), "first impact, tight (N)".into()],
            rows: c.rows.iter().map(|r| vec![drop_label(&r.scenario), format_number(r.peak_n), format_number(r.peak_tight_n), format_number(r.first_impact_n), format_number(r.first_impact_tight_n)]).collect(),
        }],
        figures: vec![],
        warnings: vec![],
    }
}
