//! The "Catcher bearing" section: the recommended design's ball stress against its limit,
//! where the energy goes, how hot race and sleeve get over the whole spin-down, and the
//! compliance table of every catcher-bearing criterion.

use std::fmt::Write as _;

use super::maps::drop_label;
use crate::measure::{SpinDown, SpinPoint};
use crate::metrics::{Metrics, FATIGUE_NOT_LIMITING_DROPS};
use crate::problem::label;
use crate::report::figures::time::{render_lines, Levels};
use crate::report::format_number;
use crate::report::{Figure, Section, Table, TimeFigure, TimePanel, TimeSeries};
use crate::study::{
    dissipation, BearingRun, BufferComparison, Dissipation, SpinCriterion, Study, DISSIPATION_TERMS,
};
use crate::Result;

mod rows;

pub(in crate::report) use rows::{compliance, Verdict};

/// The energy split as a horizontal bar chart: each mechanism's share of the total, one bar
/// per scenario; `runs` holds each scenario's dissipated total and its terms (J).
fn energy_bars(runs: &[(String, f64, Dissipation)]) -> String {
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

/// Whether the buffer decides each spin-down criterion, from the same spin-down of the
/// recommended design and of the design window's corners in `buffer`: the measured values,
/// and the verdict they support. The buffer decides a criterion where it passes at one of
/// these buffers and fails at another; where it fails (or passes) at each, no buffer that
/// meets the requirements changes its verdict.
fn buffer_decides(study: &Study, buffer: &BufferComparison) -> String {
    let label_of =
        |design: &[(String, f64)]| label::assignments(design.iter().map(|(k, v)| (k, v)));
    let done: Vec<(String, &Metrics)> = buffer
        .runs
        .iter()
        .filter_map(|(design, result)| result.as_ref().ok().map(|m| (label_of(design), m)))
        .collect();
    let unfinished: Vec<String> = buffer
        .runs
        .iter()
        .filter_map(|(design, result)| {
            result.as_ref().err().map(|e| {
                format!(
                    "the run at {} could not be finished ({e})",
                    label_of(design)
                )
            })
        })
        .collect();
    let sentences: Vec<String> = SpinCriterion::ALL
        .iter()
        .map(|c| {
            let passes: Vec<bool> = done
                .iter()
                .map(|(_, m)| c.margin(study, m) >= 0.0)
                .collect();
            let measured = done
                .iter()
                .map(|(at, m)| {
                    let (value, unit) = c.value(m);
                    format!("{} {unit} at {at}", format_number(value))
                })
                .collect::<Vec<_>>()
                .join("; ");
            let verdict = if done.len() < 2 {
                "not compared: the window corners' runs could not be finished"
            } else if passes.iter().all(|&p| p) {
                "the buffer does not decide it here: it passes at each buffer compared"
            } else if passes.iter().all(|&p| !p) {
                "the buffer does not decide it here: it fails at each buffer compared"
            } else {
                "the buffer decides it: it passes at some of these buffers and fails at others"
            };
            format!("{}: {verdict} (measured: {measured}).", c.name())
        })
        .collect();
    let mut text = format!(
        "The same drop and spin-down ({}) of the recommended design and of the design window's \
         corners, every variable at its lower and at its upper edge together (each edge was \
         found with the other variables held, so a corner need not meet every requirement \
         itself). {}",
        drop_label(&buffer.scenario),
        sentences.join(" ")
    );
    if !unfinished.is_empty() {
        text.push_str(&format!(" Not compared: {}.", unfinished.join("; ")));
    }
    text
}

/// The section for the runs of `study`'s recommended design; the spin-down figure marks the
/// critical speeds in `critical_rpm` (ascending) that it crosses.
pub(in crate::report) fn bearing_section(
    study: &Study,
    runs: &[BearingRun],
    buffer: Option<&BufferComparison>,
    verdicts: &[Verdict],
    critical_rpm: &[f64],
) -> Result<Section> {
    let mut section = Section {
        heading: "Catcher bearing".into(),
        paragraphs: vec![format!(
            "The recommended design dropped under every scenario and followed until the rotor \
             falls to simulation.rest_speed_rpm (full dynamics checks with averaged intervals \
             between them, docs/model.md). Stresses are Hertz peak pressures of the most \
             loaded ball (Hamrock-Brewe contact ellipse); temperatures are the lumped race and \
             sleeve nodes of [thermal]; clearances include their thermal growth, which is not \
             fed back into the contact. Drops survived are the fatigue life of the most \
             loaded ball's contacts (Lundberg-Palmgren, ISO 281 L10: 90 % of bearings \
             survive them) used up by Palmgren-Miner's sum over the drop and its spin-down; \
             it leaves out wear, skidding damage, lubricant loss, heat and whirl, which end a \
             touch-down bearing after a handful to a few hundred drops, so that a fatigue life \
             above {} drops reads \"fatigue not limiting\" (docs/model.md, \"Drops \
             survived\"). On a two-plane rotor each figure is the worst over the two bearings, \
             each with its own race, heat and fatigue.",
            format_number(FATIGUE_NOT_LIMITING_DROPS)
        )],
        ..Section::default()
    };
    let done: Vec<(&str, &Metrics, &SpinDown)> = runs
        .iter()
        .filter_map(|r| match &r.result {
            Ok((m, s)) => Some((r.scenario.as_str(), m, s)),
            Err(e) => {
                section
                    .warnings
                    .push(format!("{}: the bearing check failed: {e}", r.scenario));
                None
            }
        })
        .collect();
    if done.is_empty() {
        return Ok(section);
    }
    let compliance = Table {
        full: None,
        caption: "Compliance of the recommended design built exactly, the worst of its runs \
                  to rest under every scenario at both ends of every range (not over the \
                  tolerance box or between the ends: for the criteria the design check judges, \
                  its worst over those is in the Recommendation's table of drops, and may be \
                  higher): value (with its scenario where it fails), limit, margin (a \
                  fraction of the limit; of the cold clearance for the clearances), verdict, how the design loop checks it, and for a failing \
                  spin-down criterion the value of each deciding input at which it passes \
                  (whole spin-downs under the scenario that fails it, bisected)."
            .into(),
        header: [
            "criterion",
            "value",
            "limit",
            "margin",
            "verdict",
            "checked by",
            "what it takes to pass",
        ]
        .map(String::from)
        .to_vec(),
        rows: verdicts
            .iter()
            .map(|v| {
                let mut row = vec![v.name.clone()];
                row.extend(v.cells.iter().cloned());
                row.push(v.word().into());
                row.push(v.checked.clone());
                row.push(if v.to_pass.is_empty() {
                    "-".into()
                } else {
                    v.to_pass.clone()
                });
                row
            })
            .collect(),
    };
    // What the buffer takes of the spin-down's heat, measured in each run.
    let buffer_share = done
        .iter()
        .map(|(_, m, _)| m.energy.buffer_damping_j / m.energy.dissipated_j().max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max);
    // Two decimals would print a share of a few parts per million as "0.00 %".
    let share_text = if buffer_share < 1e-4 {
        "less than 0.01 %".to_string()
    } else {
        format!("{:.2} %", buffer_share * 100.0)
    };
    section.paragraphs.push(format!(
        "The spin-down's heat is the rotor's spin energy, taken out by sleeve - race friction \
         and Palmgren drag in the catcher bearing (and by a brake, if the rotor has one): the \
         buffer's damping takes at most {share_text} of what a run dissipates."
    ));
    if let Some(buffer) = buffer {
        section.paragraphs.push(buffer_decides(study, buffer));
    }
    let mut stress = Table {
        full: None,
        caption: "Most loaded ball and its Hertz peak pressure against the limit.".into(),
        header: [
            "scenario",
            "ball load (N)",
            "inner race (GPa)",
            "outer race (GPa)",
            "limit (GPa)",
            "spin-down (s)",
            "race / sleeve rise (K)",
        ]
        .map(String::from)
        .to_vec(),
        rows: Vec::new(),
    };
    for (s, m, _) in &done {
        stress.rows.push(vec![
            s.to_string(),
            format_number(m.max_ball_load_n),
            format_number(m.max_inner_race_stress_pa * 1e-9),
            format_number(m.max_outer_race_stress_pa * 1e-9),
            format_number(study.objective.contact_stress_limit_pa * 1e-9),
            m.spin_down_time_s.map_or("-".into(), format_number),
            format!(
                "{} / {}",
                format_number(m.max_race_temperature_rise_k),
                format_number(m.max_sleeve_temperature_rise_k)
            ),
        ]);
    }
    section.tables = vec![compliance, stress];
    let series = |label: String, spin: &SpinDown, get: &dyn Fn(&SpinPoint) -> f64| TimeSeries {
        label,
        t_s: spin.curve.iter().map(|p| p.t_s).collect(),
        y: spin.curve.iter().map(get).collect(),
    };
    let rpm = 30.0 / std::f64::consts::PI;
    let mut speeds = Vec::new();
    let mut temperatures = Vec::new();
    for (s, m, spin) in &done {
        let s = drop_label(s);
        speeds.push(series(format!("rotor, {s}"), spin, &|p| {
            p.rotor_rad_per_s.abs() * rpm
        }));
        let planes = spin.curve.first().map_or(0, |p| p.races.len());
        for k in 0..planes {
            // A two-plane rotor's races are named by their bearing.
            let race = match &m.bearings[..] {
                [_, _, ..] => format!("race {}", m.bearings[k].plane.to_uppercase()),
                _ => "race".to_string(),
            };
            let sleeve = race.replacen("race", "sleeve", 1);
            speeds.push(series(format!("{race}, {s}"), spin, &|p| {
                p.races[k].race_rad_per_s.abs() * rpm
            }));
            temperatures.push(series(format!("{race}, {s}"), spin, &|p| {
                p.races[k].race_rise_k
            }));
            temperatures.push(series(format!("{sleeve}, {s}"), spin, &|p| {
                p.races[k].sleeve_rise_k
            }));
        }
    }
    let start_rpm = done
        .iter()
        .filter_map(|(_, _, spin)| spin.curve.first())
        .map(|p| p.rotor_rad_per_s.abs() * rpm)
        .fold(0.0, f64::max);
    let crossed = Levels {
        label: "critical speed crossed (numbered as in Natural frequencies)".into(),
        values: critical_rpm
            .iter()
            .copied()
            .filter(|c| *c < start_rpm)
            .collect(),
    };
    section.figures = vec![
        Figure {
            id: "cb-spin-down".into(),
            caption: "Spin-down of the recommended design: rotor and inner-race speeds, and the \
                      race and sleeve temperature rises, at every check and averaged interval."
                .into(),
            svg: render_lines(
                &TimeFigure {
                    title: "Spin-down to rest".into(),
                    panels: vec![
                        TimePanel {
                            y_label: "speed (rpm)".into(),
                            series: speeds,
                        },
                        TimePanel {
                            y_label: "temperature rise (K)".into(),
                            series: temperatures,
                        },
                    ],
                },
                "time (s)",
                1.0,
                Some(&crossed),
            )?,
        },
        Figure {
            id: "cb-energy".into(),
            caption: "Where the energy goes: each mechanism's share of the energy dissipated \
                      over the whole spin-down."
                .into(),
            svg: energy_bars(
                &done
                    .iter()
                    .map(|(s, m, _)| {
                        (
                            drop_label(s),
                            m.energy.dissipated_j(),
                            dissipation(&m.energy),
                        )
                    })
                    .collect::<Vec<_>>(),
            ),
        },
    ];
    Ok(section)
}
