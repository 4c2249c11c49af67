//! The energy-split figure: each dissipation mechanism's share of a spin-down's energy, one
//! bar per scenario.

use std::fmt::Write as _;

use crate::report::format_number;
use crate::study::{Dissipation, DISSIPATION_TERMS};

/// The energy split as a horizontal bar chart: each mechanism's share of the total, one bar
/// per scenario; `runs` holds each scenario's dissipated total and its terms (J).
pub(in crate::report) fn render_energy_bars(runs: &[(String, f64, Dissipation)]) -> String {
    let terms = DISSIPATION_TERMS;
    let (label_w, bar_w, row_h, legend_row) = (190.0, 420.0, 18.0, 20.0);
    let rows = terms * runs.len();
    let bars_h = 50.0 + row_h * rows as f64 + 10.0 * terms as f64;
    let height = bars_h + legend_row * runs.len() as f64 + 10.0;
    let mut svg = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{height}\" \
         viewBox=\"0 0 {w} {height}\" font-family=\"sans-serif\" font-size=\"12\">\
         <text x=\"{cx}\" y=\"20\" text-anchor=\"middle\" font-size=\"15\">Energy dissipated \
         over the spin-down, share of the total</text>",
        w = label_w + bar_w + 150.0,
        cx = (label_w + bar_w + 150.0) / 2.0
    );
    let colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"];
    let mut y = 40.0;
    for j in 0..terms {
        let name = runs.first().map_or("", |(_, _, split)| split[j].0);
        let _ = write!(
            svg,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{name}</text>",
            label_w - 8.0,
            y + row_h * runs.len() as f64 / 2.0 + 4.0
        );
        for (i, (_, dissipated, split)) in runs.iter().enumerate() {
            let energy = split[j].1;
            let total = dissipated.max(f64::MIN_POSITIVE);
            let share = (energy / total).clamp(0.0, 1.0);
            let _ = write!(
                svg,
                "<rect x=\"{label_w}\" y=\"{y}\" width=\"{:.2}\" height=\"{:.1}\" fill=\"{}\"/>\
                 <text x=\"{:.2}\" y=\"{:.1}\">{} J ({:.1} %)</text>",
                share * bar_w,
                row_h - 3.0,
                colours[i % colours.len()],
                label_w + share * bar_w + 4.0,
                y + row_h - 6.0,
                format_number(energy),
                share * 100.0,
            );
            y += row_h;
        }
        y += 10.0;
    }
    // One legend: the colour of each scenario's bars.
    for (i, (scenario, _, _)) in runs.iter().enumerate() {
        let row = bars_h + legend_row * i as f64;
        let _ = write!(
            svg,
            "<rect x=\"{label_w}\" y=\"{:.1}\" width=\"24\" height=\"12\" fill=\"{}\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            row,
            colours[i % colours.len()],
            label_w + 32.0,
            row + 10.5,
            crate::report::page::escape(scenario)
        );
    }
    svg.push_str("</svg>");
    svg
}
