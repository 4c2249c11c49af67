//! The Recommendation section: the recommended design, its figures under every scenario and
//! what to watch.

use super::bearing::Verdict;
use super::maps::{drop_label, listed_conditions};
use std::collections::BTreeMap;

use crate::metrics::{Metrics, WhirlClass};
use crate::objective::constraint_in_words;
use crate::problem::{label, Until};
use crate::report::{format_number, DataFile, Section, Table};
use crate::study::{
    BoxPoints, Convergence, GridAlternative, OptimiseReport, ScenarioResult, Study, WindowEdge,
    CONVERGENCE_LIMIT, TIGHTENING,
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
        ("max rotor radius (µm)", |m| m.max_rotor_radius_m * 1e6),
        ("rotor radius / AMB gap", |m| m.rotor_radius_over_air_gap),
        ("max penetration (µm)", |m| {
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
            format!("bearing {name}: max rotor radius (µm)"),
            &|m| bearing(m, plane).map(|b| b.max_rotor_radius_m * 1e6),
        ));
        rows.push(whirl_row(format!("bearing {name}: whirl class"), &|m| {
            bearing(m, plane).map(|b| b.whirl_class.as_str())
        }));
    }
    // A flexible rotor's discs and shaft, judged as one rotor.
    if all
        .iter()
        .any(|r| r.metrics.as_ref().is_some_and(|m| m.shaft.is_some()))
    {
        rows.push(row("rotor: max disc deflection (µm)".into(), &|m| {
            m.shaft.as_ref().map(|s| s.max_disc_deflection_m() * 1e6)
        }));
        rows.push(row("rotor: max shaft bending stress (MPa)".into(), &|m| {
            m.shaft.as_ref().map(|s| s.max_bending_stress_pa * 1e-6)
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
            _ => format!("{} (built exactly)", label::assignment(&v.key, x)),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// What the design check of `study` ran every design against, in one sentence.
fn checked_against(study: &Study) -> String {
    let mut parts = Vec::new();
    let box_keys: Vec<String> = study
        .design
        .variable
        .iter()
        .filter_map(|v| {
            v.tolerance
                .map(|t| format!("{} ± {:.0} %", label::symbol(&v.key), t * 100.0))
        })
        .collect();
    if !box_keys.is_empty() {
        parts.push(format!(
            "the tolerance box ({}; {})",
            box_keys.join(", "),
            match study.design.tolerance_points {
                BoxPoints::Corners => "its centre and corners",
                BoxPoints::Grid => "its grid of low, nominal and high values",
            }
        ));
    }
    for r in &study.ranges {
        parts.push(format!(
            "{} over its whole range {} to {}",
            label::name(&r.key),
            label::value_of(&r.key, r.min),
            label::value_of(&r.key, r.max)
        ));
    }
    parts.push(format!(
        "{} ({})",
        match study.scenarios.len() {
            1 => "the one listed scenario".to_string(),
            n => format!("the {n} listed scenarios"),
        },
        study
            .scenarios
            .iter()
            .map(|s| drop_label(&s.label))
            .collect::<Vec<_>>()
            .join("; ")
    ));
    format!(
        "Checked against: {}, every combination of them.",
        parts.join(", ")
    )
}

/// Over which part of the event the design check of `study` ran its drops.
fn checked_over(study: &Study) -> String {
    match study.base.simulation.until {
        Until::Duration => format!(
            "Over: the drop window, the first {} s after the AMBs fail \
             (simulation.duration_s); the whole spin-down to rest is run on the recommended \
             design alone, for the catcher-bearing compliance table.",
            format_number(study.base.simulation.duration_s)
        ),
        Until::Rest => "Over: the whole event, each drop followed until the rotor is at rest \
                        (simulation.until = \"rest\")."
            .into(),
    }
}

/// The result of the design check and of the compliance table in one sentence, and one more
/// for each failing row: what decides it and what passes.
fn verdict(optimum: &OptimiseReport, verdicts: &[Verdict]) -> Vec<String> {
    let failing: Vec<&Verdict> = verdicts.iter().filter(|v| v.pass == Some(false)).collect();
    let design = if optimum.feasible {
        "the buffer meets every constraint of the design check"
    } else {
        "the buffer does NOT meet the design check"
    };
    let mut out = vec![format!(
        "Result: {design} (objective {}, the worst-case peak load per bearing over the \
         reference load, plus penalties); {}.",
        format_number(optimum.objective),
        match failing.len() {
            0 if verdicts.is_empty() => {
                "the catcher-bearing compliance table could not be computed".to_string()
            }
            0 => "every criterion of the catcher-bearing compliance table passes".to_string(),
            n => format!(
                "the machine FAILS {n} criteri{} of the catcher-bearing compliance table: {}",
                if n == 1 { "on" } else { "a" },
                failing
                    .iter()
                    .map(|v| v.name.as_str())
                    .collect::<Vec<_>>()
                    .join("; ")
            ),
        }
    )];
    for v in failing {
        let decided = if !v.to_pass.is_empty() {
            format!(
                "The buffer does not decide it; what does, and the value that passes: {}.",
                v.to_pass
            )
        } else if v.checked.starts_with("design check") {
            "The buffer decides it: a design-check constraint.".to_string()
        } else {
            "Nothing searched decides it.".to_string()
        };
        out.push(format!(
            "FAIL: {}: {} against {} ({}). {decided}",
            v.name, v.cells[0], v.cells[1], v.checked
        ));
    }
    out
}

/// How many drops the first table shows as columns: the rest are in its CSV file.
const SHOWN_DROPS: usize = 3;

/// The drops the first table shows: the `SHOWN_DROPS` of highest peak CB force, each once,
/// and each under a heading of its own: drops a refinement found a fraction of a degree apart
/// read the same in a column's heading (`30000 rpm, 179°`), and the first stands for them.
fn worst_drops<'r>(
    results: &'r [ScenarioResult],
    design: &BTreeMap<String, f64>,
) -> Vec<&'r ScenarioResult> {
    let mut sorted: Vec<&ScenarioResult> = results.iter().collect();
    let peak = |r: &ScenarioResult| {
        r.metrics
            .as_ref()
            .map_or(f64::INFINITY, |m| m.peak_contact_force_n)
    };
    sorted.sort_by(|a, b| peak(b).total_cmp(&peak(a)));
    let mut shown: Vec<(String, &ScenarioResult)> = Vec::new();
    for r in sorted {
        let heading = label::scenario(&r.scenario, design);
        if shown.len() < SHOWN_DROPS && !shown.iter().any(|(h, _)| *h == heading) {
            shown.push((heading, r));
        }
    }
    shown.into_iter().map(|(_, r)| r).collect()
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
    alternative: Option<&GridAlternative>,
    verdicts: &[Verdict],
    warnings: &[String],
) -> Section {
    let robust = alternative.map(|a| {
        let design = a
            .design
            .iter()
            .map(|(k, v)| label::assignment(k, *v))
            .collect::<Vec<_>>()
            .join(", ");
        if a.verified.value.feasible {
            format!(
                "A more robust alternative from the sweep grid, whose neighbours one grid step \
                 away in every direction all meet every requirement at the sweep's scenarios: \
                 {design}. Over the recommendation's own drops (the same tolerance box, ranges \
                 and scenarios) its objective is {}, against {} at the recommendation.",
                format_number(a.verified.value.objective),
                format_number(optimum.objective)
            )
        } else {
            format!(
                "The sweep grid's most robust point ({design}, its neighbours feasible at the \
                 sweep's scenarios) misses a requirement over the recommendation's own drops \
                 (objective {}, against {}): it is not offered as an alternative.",
                format_number(a.verified.value.objective),
                format_number(optimum.objective)
            )
        }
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
    let shown = worst_drops(&optimum.per_scenario, &optimum.best);
    let mut header = vec!["metric".to_string()];
    header.extend(
        shown
            .iter()
            .map(|r| label::scenario(&r.scenario, &optimum.best)),
    );
    header.push(match optimum.per_scenario.len() {
        1 => "worst".to_string(),
        n => format!("worst of all {n}"),
    });
    let margins = Table {
        full: None,
        caption: format!(
            "Constraint margins at the recommended design, the worst over the design check's \
             drops, over the part of the event named under Over above (each must be at least {}; \
             an off constraint is shown, not required; the compliance table of Catcher bearing \
             judges the whole spin-down).",
            format_number(study.objective.required_margin)
        ),
        header: vec![
            "constraint".into(),
            "key in [objective]".into(),
            "margin".into(),
            "mode".into(),
        ],
        rows: study
            .objective
            .constraint_modes()
            .iter()
            .map(|(name, mode, _)| {
                vec![
                    constraint_in_words(name),
                    name.to_string(),
                    optimum
                        .constraints
                        .get(*name)
                        .map_or("n/a".into(), |m| format_number(*m)),
                    format!("{mode:?}").to_lowercase(),
                ]
            })
            .collect(),
    };
    let mut paragraphs = vec![
        format!(
            "Build the buffer with {}.",
            design_text(study, &optimum.best)
        ),
        checked_against(study),
        checked_over(study),
    ];
    paragraphs.extend(verdict(optimum, verdicts));
    paragraphs.extend([
        format!(
            "Built exactly and dropped at the listed scenarios alone ({}), not over the \
             tolerance box and ranges of the design check, before a requirement fails (each \
             variable moved with the others held; the design window below): {}.",
            listed_conditions(study),
            room.join("; ")
        ),
        robust.unwrap_or_else(|| {
            "No sweep-grid design has feasible neighbours all round: the feasible region is \
                 thin at this grid's resolution."
                .into()
        }),
    ]);
    Section {
        heading: "Recommendation".into(),
        paragraphs,
        tables: vec![
            Table {
                full: (shown.len() < optimum.per_scenario.len())
                    .then(|| drops_file(&optimum.per_scenario, &optimum.best)),
                caption: if study.is_robust() {
                    format!(
                        "The drops that decide the design check of the recommended design \
                         (under each listed scenario, the worst drop of each quantity over the \
                         tolerance box and the ranges): the {} of highest peak CB force (drops \
                         that read the same at the headings' precision shown once), and the \
                         worst of each metric over all {}, which is the worst over the full \
                         robust set (box x ranges x scenarios).",
                        shown.len(),
                        optimum.per_scenario.len()
                    )
                } else if optimum.per_scenario.len() == 1 {
                    "The recommended design, built exactly, at the problem's one scenario."
                        .to_string()
                } else {
                    format!(
                        "The recommended design, built exactly, at the listed scenarios: the {} \
                         drops of highest peak CB force, and the worst of each metric over all \
                         {}.",
                        shown.len(),
                        optimum.per_scenario.len()
                    )
                },
                header,
                rows: metric_rows(&shown, &optimum.per_scenario),
            },
            margins,
        ],
        figures: vec![],
        warnings: warnings.to_vec(),
    }
}
