//! The section comparing the study's window with the paper's.

use super::maps::is_buffer_grid;

use crate::report::{format_number, Section};
use crate::study::{OptimiseReport, SweepGrid, DAMPING_KEY, PAPER_WINDOW, STIFFNESS_KEY};

pub(in crate::report) fn paper_section(
    optimum: &OptimiseReport,
    grid: Option<&SweepGrid>,
    paper: bool,
) -> Section {
    if !paper {
        return Section {
            heading: "Comparison with the paper".into(),
            paragraphs: vec!["Not asked for ([report] paper_window = false).".into()],
            ..Section::default()
        };
    }
    let w = PAPER_WINDOW;
    let inside = match (
        optimum.best.get(STIFFNESS_KEY),
        optimum.best.get(DAMPING_KEY),
    ) {
        (Some(k), Some(c)) => w.contains(*k, *c),
        _ => false,
    };
    let mut paragraphs = vec![format!(
        "The paper recommends K_f {} to {} N/m with C_f {} to {} N s/m. The recommended design {} inside that window.",
        format_number(w.stiffness_n_per_m[0]),
        format_number(w.stiffness_n_per_m[1]),
        format_number(w.damping_n_s_per_m[0]),
        format_number(w.damping_n_s_per_m[1]),
        if inside { "lies" } else { "does not lie" }
    )];
    if let Some(g) = grid.filter(|g| is_buffer_grid(g)) {
        let all = g.feasible_everywhere();
        let mut n = 0;
        let mut ok = 0;
        for (j, y) in g.ys.iter().enumerate() {
            for (i, x) in g.xs.iter().enumerate() {
                if w.contains(*x, *y) {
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
