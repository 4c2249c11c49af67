//! The "Catcher bearing" section: the recommended design's ball stress against its limit,
//! where the energy goes, how hot race and sleeve get over the whole spin-down, and the
//! compliance table of every catcher-bearing criterion.

mod compliance;

pub(in crate::report) use compliance::{compliance, Verdict};

use super::maps::drop_label;
use crate::measure::{SpinDown, SpinPoint};
use crate::metrics::{Metrics, FATIGUE_NOT_LIMITING_DROPS};
use crate::report::figures::energy::render_energy_bars;
use crate::report::figures::time::render_lines;
use crate::report::format_number;
use crate::report::{Figure, Section, Table, TimeFigure, TimePanel, TimeSeries};
use crate::study::{dissipation, BearingRun, Study};
use crate::Result;

/// A finished run of the recommended design: its scenario, its figures and its spin-down.
type Done<'r> = (&'r str, &'r Metrics, &'r SpinDown);

/// The section for the runs of `study`'s recommended design: how they were run, the
/// compliance and stress tables, the buffer's share of the heat, the spin-down and the
/// energy split.
pub(in crate::report) fn bearing_section(
    study: &Study,
    runs: &[BearingRun],
    verdicts: &[Verdict],
) -> Result<Section> {
    let mut section = Section {
        heading: "Catcher bearing".into(),
        paragraphs: vec![method_paragraph()],
        ..Section::default()
    };
    let done: Vec<Done> = runs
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
    section.paragraphs.push(heat_paragraph(&done));
    section.tables = vec![compliance_table(verdicts), stress_table(study, &done)];
    section.figures = vec![spin_down_figure(&done)?, energy_figure(&done)];
    Ok(section)
}

/// How the runs were made and what their figures leave out.
fn method_paragraph() -> String {
    format!(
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
    )
}

/// The compliance table: one row per criterion, as `compliance` judged it.
fn compliance_table(verdicts: &[Verdict]) -> Table {
    Table {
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
    }
}

/// What the buffer takes of the spin-down's heat, measured in each run: too little for the
/// buffer to decide the thermal criteria.
fn heat_paragraph(done: &[Done]) -> String {
    let buffer_share = done
        .iter()
        .map(|(_, m, _)| m.energy.buffer_damping_j / m.energy.dissipated_j().max(f64::MIN_POSITIVE))
        .fold(0.0, f64::max);
    format!(
        "The spin-down's heat is the rotor's spin energy, taken out by sleeve - race friction \
         and Palmgren drag in the catcher bearing (and by a brake, if the rotor has one): the \
         buffer's damping takes at most {:.2} % of what a run dissipates. The temperature and \
         the clearances after thermal growth are therefore machine-level criteria, decided by \
         the race-to-housing conductance, the bearing's internal clearance and braking, not by \
         the buffer.",
        buffer_share * 100.0
    )
}

/// The most loaded ball's load and Hertz peak pressures against the limit, with the
/// spin-down time and the temperature rises, per run.
fn stress_table(study: &Study, done: &[Done]) -> Table {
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
    for (s, m, _) in done {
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
    stress
}

/// The spin-down figure: rotor and race speeds, race and sleeve temperature rises.
fn spin_down_figure(done: &[Done]) -> Result<Figure> {
    let series = |label: String, spin: &SpinDown, get: &dyn Fn(&SpinPoint) -> f64| TimeSeries {
        label,
        t_s: spin.curve.iter().map(|p| p.t_s).collect(),
        y: spin.curve.iter().map(get).collect(),
    };
    let rpm = 30.0 / std::f64::consts::PI;
    let mut speeds = Vec::new();
    let mut temperatures = Vec::new();
    for (s, m, spin) in done {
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
    Ok(Figure {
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
    })
}

/// The energy-split figure: each mechanism's share of the energy dissipated, per run.
fn energy_figure(done: &[Done]) -> Figure {
    Figure {
        id: "cb-energy".into(),
        caption: "Where the energy goes: each mechanism's share of the energy dissipated \
                  over the whole spin-down."
            .into(),
        svg: render_energy_bars(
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
    }
}
