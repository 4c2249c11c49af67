//! The Recommendation section: the recommended design, its figures under every scenario and
//! what to watch.

use super::maps::drop_label;
use std::collections::BTreeMap;

use crate::metrics::{Metrics, WhirlClass};
use crate::problem::label;
use crate::report::{format_number, DataFile, Section, Table};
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

/// The rows of the metric table: one column per result of `shown`, and the worst over `all`.
fn metric_rows(shown: &[&ScenarioResult], all: &[ScenarioResult]) -> Vec<Vec<String>> {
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
        let values: Vec<Option<f64>> = shown
            .iter()
            .map(|r| r.metrics.as_ref().and_then(get))
            .collect();
        let worst = all
            .iter()
            .filter_map(|r| r.metrics.as_ref().and_then(get))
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
        cells.extend(shown.iter().map(|r| {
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
    let planes: Vec<String> = all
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
    validity.extend(shown.iter().map(|r| warning_kinds(r)));
    validity.push("-".into());
    rows.push(validity);
    rows
}

/// The design in the order of the design variables, each with its tolerance:
/// `K_f = 0.912 MN/m ± 20 % (0.73–1.09 MN/m)`.
fn design_text(study: &Study, design: &BTreeMap<String, f64>) -> String {
    study
        .design
        .variable
        .iter()
        .filter_map(|v| design.get(&v.key).map(|x| (v, *x)))
        .map(|(v, x)| match v.tolerance {
            Some(t) if t > 0.0 => label::toleranced(&v.key, x, t),
            _ => label::assignment(&v.key, x),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// How many drops the first table shows as columns: the rest are in its CSV file.
const SHOWN_DROPS: usize = 3;

/// The drops the first table shows: the `SHOWN_DROPS` of highest peak CB force, each once.
fn worst_drops(results: &[ScenarioResult]) -> Vec<&ScenarioResult> {
    let mut sorted: Vec<&ScenarioResult> = results.iter().collect();
    let peak = |r: &ScenarioResult| {
        r.metrics
            .as_ref()
            .map_or(f64::INFINITY, |m| m.peak_contact_force_n)
    };
    sorted.sort_by(|a, b| peak(b).total_cmp(&peak(a)));
    let mut shown: Vec<&ScenarioResult> = Vec::new();
    for r in sorted {
        if shown.len() < SHOWN_DROPS && !shown.iter().any(|s| s.scenario == r.scenario) {
            shown.push(r);
        }
    }
    shown
}

/// Every drop of `results` as a row of raw values, under the names of `simulate --json`.
fn drops_file(results: &[ScenarioResult], design: &BTreeMap<String, f64>) -> DataFile {
    type Get = fn(&Metrics) -> String;
    let columns: [(&str, Get); 12] = [
        ("peak_contact_force_n", |m| {
            m.peak_contact_force_n.to_string()
        }),
        ("first_impact_peak_n", |m| m.first_impact_peak_n.to_string()),
        ("peak_load_per_bearing_n", |m| {
            m.peak_load_per_bearing_n.to_string()
        }),
        ("peak_rotor_sleeve_force_n", |m| {
            m.peak_rotor_sleeve_force_n.to_string()
        }),
        ("rotor_sleeve_collisions", |m| {
            m.rotor_sleeve_collisions.to_string()
        }),
        ("max_rotor_radius_m", |m| m.max_rotor_radius_m.to_string()),
        ("rotor_radius_over_air_gap", |m| {
            m.rotor_radius_over_air_gap.to_string()
        }),
        ("max_penetration_m", |m| m.max_penetration_m.to_string()),
        ("max_rotor_sleeve_penetration_m", |m| {
            m.max_rotor_sleeve_penetration_m.to_string()
        }),
        ("impacts", |m| m.impacts.to_string()),
        ("whirl_revolutions", |m| m.whirl_revolutions.to_string()),
        ("whirl_class", |m| m.whirl_class.as_str().to_string()),
    ];
    let mut header = vec!["scenario".to_string(), "label".to_string()];
    header.extend(columns.iter().map(|(name, _)| name.to_string()));
    header.push("warnings".into());
    DataFile {
        name: "scenarios.csv".into(),
        description: format!(
            "All {} drops behind this table, with their metrics unrounded in SI units",
            results.len()
        ),
        header,
        rows: results
            .iter()
            .map(|r| {
                let mut row = vec![r.scenario.clone(), label::scenario(&r.scenario, design)];
                row.extend(
                    columns
                        .iter()
                        .map(|(_, get)| r.metrics.as_ref().map_or("failed".into(), get)),
                );
                row.push(warning_kinds(r));
                row
            })
            .collect(),
    }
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
        let at = label::scenario(&r.scenario, &optimum.best);
        let Some(m) = &r.metrics else {
            w.push(format!(
                "{}: the simulation failed: {}",
                at,
                r.failure.clone().unwrap_or_default()
            ));
            continue;
        };
        for v in &m.warnings {
            w.push(format!(
                "{}: outside the model's validity ({}): {}",
                at,
                v.kind.as_str(),
                v.message
            ));
        }
        if m.whirl_class == WhirlClass::BackwardWhirl {
            w.push(format!(
                "{}: backward whirl ({} revolutions in the last half)",
                at,
                format_number(m.whirl_revolutions)
            ));
        }
        if m.rotor_sleeve_collisions > 0 {
            w.push(format!(
                "{}: {} rotor-sleeve collisions (peak {} N)",
                at,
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
    let robust = grid
        .and_then(|g| g.best(true).map(|b| (g, b)))
        .map(|(g, b)| {
            format!(
            "A more robust alternative from the sweep grid, whose neighbours one grid step away in \
             every direction all meet every requirement too: {}, {} (objective {}, against {} \
             at the recommendation).",
            label::assignment(&g.x.key, b.x),
            label::assignment(&g.y.key, b.y),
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
                label::symbol(&e.key),
                side(e.low),
                side(e.high)
            )
        })
        .collect();
    let shown = worst_drops(&optimum.per_scenario);
    let mut header = vec!["metric".to_string()];
    header.extend(
        shown
            .iter()
            .map(|r| label::scenario(&r.scenario, &optimum.best)),
    );
    header.push(format!("worst of all {}", optimum.per_scenario.len()));
    let margins = Table {
        full: None,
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
                study.scenarios.iter().map(|s| drop_label(&s.label)).collect::<Vec<_>>().join("; "),
                if optimum.feasible { "meets" } else { "does NOT meet" },
                format_number(optimum.objective)
            ),
        ],
        tables: vec![
            Table {
                full: (shown.len() < optimum.per_scenario.len())
                    .then(|| drops_file(&optimum.per_scenario, &optimum.best)),
                caption: format!(
                    "Every metric at the recommended design: the {} drops of highest peak CB \
                     force, and the worst of each metric over all {}.",
                    shown.len(),
                    optimum.per_scenario.len()
                ),
                header,
                rows: metric_rows(&shown, &optimum.per_scenario),
            },
            margins,
        ],
        figures: vec![],
        warnings: warnings.to_vec(),
    }
}
