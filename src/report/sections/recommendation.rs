//! The Recommendation section: the recommended design, its figures under every scenario and
//! what to watch.

use super::maps::speed_label;
use std::collections::BTreeMap;

use crate::metrics::{Metrics, WhirlClass};
use crate::report::{format_number, Section, Table};
use crate::study::{
    Convergence, OptimiseReport, ScenarioResult, Study, SweepGrid, WindowEdge, CONVERGENCE_LIMIT,
    TIGHTENING,
};

/// The validity warnings of one drop, by kind; `none` within validity, `failed` without one.
fn warning_kinds(result: &ScenarioResult) -> String {
    match &result.metrics {
        None => "failed".into(),
        Some(m) if m.warnings.is_empty() => "none".into(),
        Some(m) => m
            .warnings
            .iter()
            .map(|w| w.kind.as_str())
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// The figures of bearing plane `plane` of a drop with figures `m`, if it has that plane.
fn bearing<'m>(m: &'m Metrics, plane: &str) -> Option<&'m Metrics> {
    m.bearings
        .iter()
        .find(|b| b.plane == plane)
        .map(|b| &b.metrics)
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
    let row = |name: String, get: &dyn Fn(&Metrics) -> Option<f64>| {
        let values: Vec<Option<f64>> = results
            .iter()
            .map(|r| r.metrics.as_ref().and_then(get))
            .collect();
        let worst = values
            .iter()
            .flatten()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let mut row = vec![name];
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
    };
    let mut rows: Vec<Vec<String>> = numeric
        .iter()
        .map(|(name, get)| row(name.to_string(), &|m| Some(get(m))))
        .collect();
    let whirl_row = |name: String, get: &dyn Fn(&Metrics) -> Option<&'static str>| {
        let mut cells = vec![name];
        cells.extend(results.iter().map(|r| {
            r.metrics
                .as_ref()
                .and_then(get)
                .map_or("failed".into(), String::from)
        }));
        cells.push("-".into());
        cells
    };
    rows.push(whirl_row("whirl class".into(), &|m| {
        Some(m.whirl_class.as_str())
    }));
    // A two-plane rotor's bearings, each on its own rows.
    let planes: Vec<String> = results
        .iter()
        .find_map(|r| r.metrics.as_ref())
        .filter(|m| m.bearings.len() > 1)
        .map(|m| m.bearings.iter().map(|b| b.plane.clone()).collect())
        .unwrap_or_default();
    for plane in &planes {
        let name = plane.to_uppercase();
        rows.push(row(
            format!("bearing {name}: peak contact force (N)"),
            &|m| bearing(m, plane).map(|b| b.peak_contact_force_n),
        ));
        rows.push(row(
            format!("bearing {name}: rotor-sleeve collisions"),
            &|m| bearing(m, plane).map(|b| f64::from(b.rotor_sleeve_collisions)),
        ));
        rows.push(row(
            format!("bearing {name}: max rotor radius (um)"),
            &|m| bearing(m, plane).map(|b| b.max_rotor_radius_m * 1e6),
        ));
        rows.push(whirl_row(format!("bearing {name}: whirl class"), &|m| {
            bearing(m, plane).map(|b| b.whirl_class.as_str())
        }));
    }
    let mut validity = vec!["validity warnings".to_string()];
    validity.extend(results.iter().map(warning_kinds));
    validity.push("-".into());
    rows.push(validity);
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

pub(in crate::report) fn recommendation_warnings(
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
        for v in &m.warnings {
            w.push(format!(
                "{}: outside the model's validity ({}): {}",
                r.scenario,
                v.kind.as_str(),
                v.message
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
    }
    for s in convergence.unconverged() {
        w.push(format!("{s}: the peak force moves by more than {} % when the tolerances are tightened {TIGHTENING}x: unconverged", CONVERGENCE_LIMIT * 100.0));
    }
    w
}

pub(in crate::report) fn recommendation_section(
    study: &Study,
    optimum: &OptimiseReport,
    window: &[WindowEdge],
    grid: Option<&SweepGrid>,
    warnings: &[String],
) -> Section {
    let robust = grid.and_then(|g| g.best(true).map(|b| (g, b))).map(|(g, b)| {
        format!(
            "A more robust alternative from the sweep grid, whose neighbours one grid step away in \
             every direction all meet every requirement too: {} = {}, {} = {} (objective {}, against {} \
             at the recommendation).",
            g.x.key,
            format_number(b.x),
            g.y.key,
            format_number(b.y),
            format_number(b.objective),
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
