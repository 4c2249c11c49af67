//! The "Catcher bearing" section: the recommended design's ball stress against its limit,
//! where the energy goes, how hot race and sleeve get over the whole spin-down, and the
//! compliance table of every catcher-bearing criterion.

use std::fmt::Write as _;

use super::maps::drop_label;
use crate::measure::{SpinDown, SpinPoint};
use crate::metrics::{bearing_planes, fatigue_drops_text, Metrics, FATIGUE_NOT_LIMITING_DROPS};
use crate::objective::Mode;
use crate::problem::Until;
use crate::problem::{label, Problem};
use crate::report::figures::time::render_lines;
use crate::report::format_number;
use crate::report::{Figure, Section, Table, TimeFigure, TimePanel, TimeSeries};
use crate::study::{
    dissipation, BearingRun, BufferComparison, Dissipation, Passing, PassingValue, SpinCriterion,
    Study, DISSIPATION_TERMS,
};
use crate::Result;

/// One criterion of the compliance table: its value, its limit and whether a larger value is
/// the safe side.
struct Criterion {
    name: &'static str,
    /// The `[objective]` constraint that checks it in the design loop.
    constraint: &'static str,
    /// The bearing plane the value is of, for a two-plane rotor.
    plane: Option<String>,
    value: f64,
    limit: f64,
    unit: &'static str,
    /// The value must stay below the limit (else above it).
    below: bool,
    /// What the margin is a fraction of when the limit is zero (a clearance that must stay
    /// open: its cold value); the limit itself otherwise.
    scale: Option<f64>,
}

impl Criterion {
    /// Margin as a fraction of the limit (of the cold clearance for a clearance), positive when
    /// the criterion holds.
    fn margin(&self) -> f64 {
        match (self.below, self.scale) {
            (_, Some(scale)) => (self.value - self.limit) / scale,
            (true, None) => 1.0 - self.value / self.limit,
            (false, None) => self.value / self.limit - 1.0,
        }
    }

    /// The criterion's cells of the compliance table: value, limit and margin.
    fn cells(&self) -> Vec<String> {
        let margin = self.margin();
        vec![
            match &self.plane {
                Some(plane) => format!(
                    "{} {} (bearing {})",
                    format_number(self.value),
                    self.unit,
                    plane.to_uppercase()
                ),
                None => format!("{} {}", format_number(self.value), self.unit),
            },
            format!(
                "{} {} {}",
                if self.below { "<" } else { ">" },
                format_number(self.limit),
                self.unit
            ),
            format!("{:.1} %", margin * 100.0),
        ]
    }
}

/// One row of the compliance table, as the Recommendation reads it too.
pub(in crate::report) struct Verdict {
    /// The criterion.
    pub name: String,
    /// Value (with its scenario where it matters), limit and margin.
    pub cells: Vec<String>,
    /// Whether it holds; `None` when it was not estimated.
    pub pass: Option<bool>,
    /// How the design loop treats it: a constraint and its mode, or not at all.
    pub checked: String,
    /// For a failing row: what decides it and the value of each deciding input that passes.
    pub to_pass: String,
}

impl Verdict {
    /// The verdict word.
    pub fn word(&self) -> &'static str {
        match self.pass {
            Some(true) => "pass",
            Some(false) => "FAIL",
            None => "-",
        }
    }
}

/// How the design loop of `study` treats a criterion checked by `constraint`.
fn checked(study: &Study, constraint: &str) -> String {
    let mode = study
        .objective
        .constraint_modes()
        .into_iter()
        .find(|(n, _, _)| *n == constraint)
        .map_or(Mode::Off, |(_, mode, _)| mode);
    let window = match study.base.simulation.until {
        Until::Duration => "the drop window",
        Until::Rest => "the whole spin-down",
    };
    match constraint {
        _ if mode != Mode::Off => {
            format!(
                "design check: `{constraint}` {}, over {window}",
                mode_word(mode)
            )
        }
        // The force term is this criterion's own ratio when its reference is C_0.
        "cb_overload" if study.objective.reference_force_n.is_none() => {
            format!("design check: the objective (peak load per bearing over C_0), over {window}")
        }
        _ => format!("reported beside the design check: `{constraint}` is off in [objective]"),
    }
}

fn mode_word(mode: Mode) -> &'static str {
    match mode {
        Mode::Hard => "hard",
        Mode::Soft => "soft",
        Mode::Off => "off",
    }
}

/// What the searches of `passing` found for the criterion `name`: each deciding input and
/// the value at which it passes, in words; empty when nothing was searched for it.
fn to_pass(name: &str, passing: &[PassingValue]) -> String {
    passing
        .iter()
        .filter(|v| v.criterion.name() == name)
        .map(|v| {
            let (unit, factor) = v.input.unit();
            let shown = |x: f64| format!("{} {unit}", format_number(x * factor));
            let input = format!("{} ({})", v.input.name(), v.input.key());
            match (v.passing, v.confirmed) {
                (Passing::From(x), None) => {
                    format!(
                        "{input} passes from {}, against {}",
                        shown(x),
                        shown(v.current)
                    )
                }
                (Passing::From(x), Some(confirmed)) => format!(
                    "{input} passes with {} (the replay's estimate, from above{})",
                    shown(x),
                    if confirmed {
                        "; a run with it confirms"
                    } else {
                        "; a run with it still fails"
                    }
                ),
                (Passing::NotWithin(bound), _) => {
                    format!("{input} does not pass up to {}", shown(bound))
                }
                (Passing::DoesNotDecide, _) => format!("{input} does not change it"),
            }
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The compliance table's rows for the runs of `study`'s recommended design, with what the
/// searches of `passing` found it takes each failing spin-down criterion to pass.
pub(in crate::report) fn compliance(
    study: &Study,
    runs: &[BearingRun],
    passing: &[PassingValue],
) -> Vec<Verdict> {
    let done: Vec<(&str, &Metrics)> = runs
        .iter()
        .filter_map(|r| {
            r.result
                .as_ref()
                .ok()
                .map(|(m, _)| (r.scenario.as_str(), m))
        })
        .collect();
    let mut rows = Vec::new();
    if done.is_empty() {
        return rows;
    }
    // Each criterion's worst over the runs and the bearing planes.
    let all: Vec<(&str, Criterion)> = done
        .iter()
        .flat_map(|(s, m)| criteria(study, m).into_iter().map(move |c| (*s, c)))
        .collect();
    let mut names: Vec<&str> = Vec::new();
    for (_, c) in &all {
        if !names.contains(&c.name) {
            names.push(c.name);
        }
    }
    for name in names {
        let (scenario, worst) = all
            .iter()
            .filter(|(_, c)| c.name == name)
            .min_by(|a, b| a.1.margin().total_cmp(&b.1.margin()))
            .expect("one run at least");
        let pass = worst.margin() >= 0.0;
        let mut cells = worst.cells();
        if !pass {
            cells[0] = format!("{} ({})", cells[0], drop_label(scenario));
        }
        rows.push(Verdict {
            name: name.into(),
            cells,
            pass: Some(pass),
            checked: checked(study, worst.constraint),
            to_pass: if pass {
                String::new()
            } else {
                to_pass(name, passing)
            },
        });
    }
    let onset = done
        .iter()
        .filter_map(|(s, m)| m.whirl_onset_s.map(|t| (s, t)))
        .min_by(|a, b| a.1.total_cmp(&b.1));
    rows.push(Verdict {
        name: "no whirl over the spin-down".into(),
        cells: vec![
            onset.map_or("none".into(), |(s, t)| {
                format!("onset at {} s ({})", format_number(t), drop_label(s))
            }),
            "none".into(),
            "-".into(),
        ],
        pass: Some(onset.is_none()),
        checked: checked(study, "backward_whirl"),
        to_pass: String::new(),
    });
    rows.push(drops_survived(study, &done));
    rows
}

/// The compliance criteria of one scenario's run of `study`'s machine: of each bearing plane
/// against its own plane's limits, all planes' in one list.
fn criteria(study: &Study, m: &Metrics) -> Vec<Criterion> {
    bearing_planes(&study.base, m)
        .iter()
        .flat_map(|b| {
            plane_criteria(study, &b.machine, b.metrics)
                .into_iter()
                .map(|c| Criterion {
                    plane: b.name.map(String::from),
                    ..c
                })
        })
        .collect()
}

/// The compliance criteria of the planar machine `p` (a bearing plane of `study`'s machine)
/// with figures `m`.
fn plane_criteria(study: &Study, p: &Problem, m: &Metrics) -> Vec<Criterion> {
    let o = &study.objective;
    vec![
        Criterion {
            plane: None,
            name: "peak load per bearing against C_0",
            constraint: "cb_overload",
            value: m.peak_load_per_bearing_n,
            limit: p.catcher_bearing.static_load_rating_n,
            unit: "N",
            below: true,
            scale: None,
        },
        Criterion {
            plane: None,
            name: "contact stress of the most loaded ball",
            constraint: "contact_stress",
            value: m.max_contact_stress_pa * 1e-9,
            limit: o.contact_stress_limit_pa * 1e-9,
            unit: "GPa",
            below: true,
            scale: None,
        },
        Criterion {
            plane: None,
            name: SpinCriterion::TemperatureRise.name(),
            constraint: SpinCriterion::TemperatureRise.constraint(),
            value: m
                .max_race_temperature_rise_k
                .max(m.max_sleeve_temperature_rise_k),
            limit: o.temperature_rise_limit_k,
            unit: "K",
            below: true,
            scale: None,
        },
        Criterion {
            plane: None,
            name: SpinCriterion::InternalClearance.name(),
            constraint: SpinCriterion::InternalClearance.constraint(),
            value: m.min_internal_clearance_m * 1e6,
            limit: 0.0,
            unit: "um",
            below: false,
            scale: Some(p.catcher_bearing.radial_clearance_m * 1e6),
        },
        Criterion {
            plane: None,
            name: SpinCriterion::RaceClearance.name(),
            constraint: SpinCriterion::RaceClearance.constraint(),
            value: m.min_race_clearance_m * 1e6,
            limit: 0.0,
            unit: "um",
            below: false,
            scale: Some(p.sleeve.race_clearance_m * 1e6),
        },
        Criterion {
            plane: None,
            name: "rotor orbit inside the AMB gap",
            constraint: "orbit",
            value: m.max_rotor_radius_m * 1e6,
            limit: o.orbit_limit_m.unwrap_or(p.amb.air_gap_m) * 1e6,
            unit: "um",
            below: true,
            scale: None,
        },
    ]
}

/// The compliance row of the drops the bearing survives by fatigue, the fewest over the runs,
/// against `objective.required_drops`, with the `drops_survived` constraint's margin.
fn drops_survived(study: &Study, done: &[(&str, &Metrics)]) -> Verdict {
    let required = study.objective.required_drops;
    let worst = done
        .iter()
        .filter_map(|(s, m)| m.fatigue_damage.map(|d| (s, d)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    let (cells, pass) = match worst {
        Some((scenario, damage)) => {
            let margin = 1.0 - required * damage;
            (
                vec![
                    if damage > 1.0 / FATIGUE_NOT_LIMITING_DROPS {
                        format!("{} ({scenario})", format_number(1.0 / damage))
                    } else {
                        fatigue_drops_text(f64::INFINITY)
                    },
                    format!("> {}", format_number(required)),
                    format!("{:.1} %", margin * 100.0),
                ],
                Some(margin >= 0.0),
            )
        }
        None => (
            vec![
                "not estimated: no catcher_bearing.dynamic_load_rating_n".into(),
                format!("> {}", format_number(required)),
                "-".into(),
            ],
            None,
        ),
    };
    Verdict {
        name: "drops survived (fatigue, L10)".into(),
        cells,
        pass,
        checked: checked(study, "drops_survived"),
        to_pass: String::new(),
    }
}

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

/// A change of margin (a fraction of the limit) below which a run's criterion is the same.
const SAME_MARGIN: f64 = 0.01;

/// Whether the buffer decides each spin-down criterion, from the same spin-down of the
/// recommended design and of the design space's corners in `buffer`: the measured values,
/// and the verdict they support.
fn buffer_decides(study: &Study, buffer: &BufferComparison) -> String {
    let done: Vec<(String, &Metrics)> = buffer
        .runs
        .iter()
        .filter_map(|(design, result)| {
            let at = design
                .iter()
                .map(|(key, value)| label::assignment(key, *value))
                .collect::<Vec<_>>()
                .join(", ");
            result.as_ref().ok().map(|m| (at, m))
        })
        .collect();
    let sentences: Vec<String> = SpinCriterion::ALL
        .iter()
        .map(|c| {
            let margins: Vec<f64> = done.iter().map(|(_, m)| c.margin(study, m)).collect();
            let spread = margins.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                - margins.iter().copied().fold(f64::INFINITY, f64::min);
            let measured = done
                .iter()
                .map(|(at, m)| {
                    let (value, unit) = c.value(m);
                    format!("{} {unit} at {at}", format_number(value))
                })
                .collect::<Vec<_>>()
                .join("; ");
            let verdict = if done.len() < 2 {
                "not compared: the corners' runs failed"
            } else if spread < SAME_MARGIN {
                "the buffer does not decide it"
            } else {
                "the buffer changes it"
            };
            format!("{}: {verdict} (measured: {measured}).", c.name())
        })
        .collect();
    format!(
        "The same drop and spin-down ({}) of the recommended design and of the design space's \
         corners, every variable at its lower and at its upper bound; a criterion whose margin \
         moves by less than {:.0} % of its limit between them is not the buffer's to decide. {}",
        drop_label(&buffer.scenario),
        SAME_MARGIN * 100.0,
        sentences.join(" ")
    )
}

/// The section for the runs of `study`'s recommended design.
pub(in crate::report) fn bearing_section(
    study: &Study,
    runs: &[BearingRun],
    buffer: Option<&BufferComparison>,
    verdicts: &[Verdict],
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
        caption: "Compliance of the recommended design, worst over every scenario and both \
                  ends of every range, each run to rest: value (with its scenario where it \
                  fails), limit, margin (a fraction of the limit; of the cold clearance for the \
                  clearances), verdict, how the design loop checks it, and for a failing \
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
    section.paragraphs.push(format!(
        "The spin-down's heat is the rotor's spin energy, taken out by sleeve - race friction \
         and Palmgren drag in the catcher bearing (and by a brake, if the rotor has one): the \
         buffer's damping takes at most {:.2} % of what a run dissipates.",
        buffer_share * 100.0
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
