//! The "Robustness" section: the robust recommendation beside the nominal optimum, why the
//! robust one is recommended, and both designs' peak force and margins against the drop speed.

use std::collections::BTreeMap;

use crate::objective::constraint_in_words;
use crate::problem::label;
use crate::report::figures::draw::format_number;
use crate::report::figures::time::{render_lines, TimeFigure, TimePanel, TimeSeries};
use crate::report::page::{Figure, Section, Table};
use crate::study::{DesignEvaluation, Quantity, Robustness, SpeedCurve, Study};
use crate::Result;

/// The design values in the order of the design variables.
fn design_cells(study: &Study, design: &BTreeMap<String, f64>) -> Vec<Vec<String>> {
    study
        .design
        .variable
        .iter()
        .map(|v| {
            let tolerance = v.tolerance.map_or(String::new(), |t| {
                format!(" (±{} %)", format_number(t * 100.0))
            });
            vec![
                format!("{}{tolerance}", label::name(&v.key)),
                design
                    .get(&v.key)
                    .map_or("-".into(), |x| label::value_of(&v.key, *x)),
            ]
        })
        .collect()
}

/// The label of the drop of `eval` where `constraint`'s margin is smallest.
fn where_worst(eval: &DesignEvaluation, constraint: &str) -> Option<(String, f64)> {
    eval.per_scenario
        .iter()
        .filter_map(|r| r.value.constraints.get(constraint).map(|m| (r, *m)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(r, m)| (label::scenario(&r.scenario, &eval.design), m))
}

/// The largest peak force of `eval`'s drops shown, and where.
fn worst_peak(eval: &DesignEvaluation) -> Option<(String, f64)> {
    eval.per_scenario
        .iter()
        .filter_map(|r| r.metrics.as_ref().map(|m| (r, m.peak_contact_force_n)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(r, f)| (label::scenario(&r.scenario, &eval.design), f))
}

/// The side-by-side table: one row per design value, worst peak, objective, margin.
fn comparison(study: &Study, r: &Robustness) -> Table {
    let required = study.objective.required_margin;
    // The nominal optimum that is the recommendation is shown once.
    let evals = if r.nominal_recommended() {
        vec![&r.recommended_robust]
    } else {
        vec![&r.nominal_robust, &r.recommended_robust]
    };
    let cells: Vec<Vec<Vec<String>>> = evals
        .iter()
        .map(|e| design_cells(study, &e.design))
        .collect();
    let mut rows: Vec<Vec<String>> = (0..cells[0].len())
        .map(|i| {
            std::iter::once(cells[0][i][0].clone())
                .chain(cells.iter().map(|c| c[i][1].clone()))
                .collect()
        })
        .collect();
    let cell = |f: &dyn Fn(&DesignEvaluation) -> String| -> Vec<String> {
        evals.iter().map(|e| f(e)).collect()
    };
    let mut row = |name: String, cells: Vec<String>| {
        rows.push(std::iter::once(name).chain(cells).collect());
    };
    row(
        "worst peak CB contact force over box and ranges (N)".into(),
        cell(&|e| worst_peak(e).map_or("failed".into(), |(_, f)| format_number(f))),
    );
    row(
        "objective (worst over box and ranges)".into(),
        cell(&|e| format_number(e.value.objective)),
    );
    row(
        format!("meets every requirement (margin >= {required}) everywhere"),
        cell(&|e| if e.value.feasible { "yes" } else { "no" }.into()),
    );
    for name in r.recommended_robust.value.constraints.keys() {
        row(
            format!("smallest {} margin", constraint_in_words(name)),
            cell(&|e| {
                e.value
                    .constraints
                    .get(name)
                    .map_or("-".into(), |m| format_number(*m))
            }),
        );
    }
    row(
        "drops behind this evaluation".into(),
        cell(&|e| e.simulations.to_string()),
    );
    Table {
        full: None,
        caption: format!(
            "The nominal optimum (optimised with no tolerance, at the problem's own speed and \
             drop phase) and the robust recommendation, both evaluated over the tolerance box \
             and every range{}. Every margin is over the drop window, as the design check \
             judges it; the temperature rise, the clearances and the drops survived to rest \
             are the compliance table's (Catcher bearing), from the whole spin-down",
            if r.nominal_recommended() {
                ": here they are one design"
            } else {
                ""
            }
        ),
        header: if r.nominal_recommended() {
            vec![
                "".into(),
                "robust recommendation, the nominal optimum".into(),
            ]
        } else {
            vec![
                "".into(),
                "nominal optimum".into(),
                "robust recommendation".into(),
            ]
        },
        rows,
    }
}

/// Why the robust design is recommended, in words, from the two evaluations.
fn why(study: &Study, r: &Robustness) -> String {
    let required = study.objective.required_margin;
    let nominal = &r.nominal_robust;
    let robust = &r.recommended_robust;
    let broken: Vec<String> = nominal
        .value
        .constraints
        .iter()
        .filter(|(name, m)| {
            **m < required
                && study
                    .quantities()
                    .iter()
                    .any(|q| matches!(q, Quantity::Margin(n) if *n == name.as_str()))
        })
        .filter_map(|(name, _)| {
            where_worst(nominal, name)
                .map(|(at, m)| format!("its {name} margin falls to {} at {at}", format_number(m)))
        })
        .collect();
    let peaks = match (worst_peak(nominal), worst_peak(robust)) {
        (Some((at_n, f_n)), Some((at_r, f_r))) => format!(
            " Its worst peak CB force is {} N ({at_n}), against {} N for the robust design \
             ({at_r}).",
            format_number(f_n),
            format_number(f_r)
        ),
        _ => String::new(),
    };
    let verdict = if robust.value.feasible {
        "The robust recommendation meets every requirement at every point of its box, at \
         every drop its ranges' sampling checks (a coarse grid, refined around each worst \
         case)."
    } else {
        "No design found meets every requirement everywhere: the robust recommendation is the \
         least bad found, not a safe one."
    };
    if r.nominal_recommended() {
        let against = match &r.challenger {
            Some(c) if c.taken => {
                let searched = study.design.values_of(&c.searched);
                format!(
                    ", and it scores better over them than the best design of the robust \
                     search (objective {} against {}, at {}): the optimisation takes it",
                    format_number(c.objective),
                    format_number(c.searched_objective),
                    label::assignments(searched.iter().map(|(k, v)| (k, v)))
                )
            }
            _ => ": the robust search found the same design".into(),
        };
        format!(
            "The nominal optimum holds over the box and the ranges{against}. It is the \
             recommendation.{} {verdict}",
            worst_peak(robust).map_or(String::new(), |(at, f)| format!(
                " Its worst peak CB force is {} N ({at}).",
                format_number(f)
            ))
        )
    } else if nominal.value.feasible {
        format!(
            "The nominal optimum also holds over the box and the ranges; the robust \
             recommendation is chosen on its worst case, not its nominal value.{peaks} {verdict}"
        )
    } else {
        format!(
            "The nominal optimum is a knife edge: built within its tolerance and dropped \
             anywhere in the ranges, {}.{peaks} {verdict}",
            if broken.is_empty() {
                "it breaks a requirement".to_string()
            } else {
                broken.join("; ")
            }
        )
    }
}

/// The speed figure: peak force and each margin against drop speed, one panel each.
fn speed_figure(study: &Study, curves: &[SpeedCurve]) -> Result<Figure> {
    let mut panels = vec![TimePanel {
        y_label: "peak CB contact force (N)".into(),
        series: curves
            .iter()
            .map(|c| TimeSeries {
                label: c.label.clone(),
                t_s: c.speeds_rpm.clone(),
                y: c.peak_n.clone(),
            })
            .collect(),
    }];
    let names: Vec<&String> = curves
        .first()
        .map_or(Vec::new(), |c| c.margins.keys().collect());
    for name in names {
        let mut series: Vec<TimeSeries> = curves
            .iter()
            .map(|c| TimeSeries {
                label: c.label.clone(),
                t_s: c.speeds_rpm.clone(),
                y: c.margins[name].clone(),
            })
            .collect();
        series.push(TimeSeries {
            label: "required margin".into(),
            t_s: curves[0].speeds_rpm.clone(),
            y: vec![study.objective.required_margin; curves[0].speeds_rpm.len()],
        });
        panels.push(TimePanel {
            y_label: format!("{} margin", constraint_in_words(name)),
            series,
        });
    }
    let fig = TimeFigure {
        title: "Peak force and margins against drop speed".into(),
        panels,
    };
    Ok(Figure {
        id: "robustness-speed".into(),
        caption: format!(
            "Peak CB contact force and each constraint's margin at {} drop speeds (among them \
             the design check's coarse samples), each the worst over the coarse samples of \
             the other ranges, for the designs as given (box centre), against the required \
             margin.",
            curves[0].speeds_rpm.len()
        ),
        svg: render_lines(&fig, "drop speed (rpm)", 1.0, None)?,
    })
}

/// The "Robustness" section of a robust study.
pub(in crate::report) fn robustness_section(study: &Study, r: &Robustness) -> Result<Section> {
    let ranges: Vec<String> = study
        .ranges
        .iter()
        .map(|a| {
            format!(
                "{} from {} to {}{} ({} coarse samples, {} apart)",
                label::name(&a.key),
                label::value_of(&a.key, a.min),
                label::value_of(&a.key, a.max),
                if a.periodic { ", periodic" } else { "" },
                a.samples,
                label::value_of(&a.key, a.spacing())
            )
        })
        .collect();
    let method = format!(
        "A design is evaluated at the centre and the corners of its tolerance box \
         ({} points), under every listed scenario, over {}. The worst coarse sample of the \
         peak force and of every margin that could bind is refined by golden-section search \
         between its neighbours (docs/robustness.md). A design is feasible only if every drop \
         meets every hard constraint; its objective is the worst drop's. The optimiser runs \
         against an active set of those drops that grows until the full evaluation of its \
         best design agrees with it (scenario generation); {} evaluated in full.",
        crate::study::box_points(
            &study
                .design
                .variable
                .iter()
                .map(|v| (v.key.clone(), 1.0))
                .collect::<Vec<_>>(),
            &study.design.tolerances(),
            study.design.tolerance_points
        )
        .len(),
        if ranges.is_empty() {
            "no range".to_string()
        } else {
            ranges.join("; ")
        },
        if r.nominal_recommended() {
            "the design below is"
        } else {
            "both designs below are"
        }
    );
    let mut figures = Vec::new();
    if !r.curves.is_empty() {
        figures.push(speed_figure(study, &r.curves)?);
    }
    Ok(Section {
        heading: "Robustness".into(),
        paragraphs: vec![method, why(study, r)],
        tables: vec![comparison(study, r)],
        figures,
        warnings: Vec::new(),
    })
}
