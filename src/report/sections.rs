//! The sections of the design report, each from the results `build` gathered.

use std::collections::BTreeMap;
use std::path::Path;

use super::{
    format_number, render_convergence, render_map, render_orbit, render_time, ColourScale,
    ConvergenceFigure, ConvergenceTrace, Figure, MapAxis, MapFigure, MapMarker, MapWindow,
    OrbitFigure, OrbitSeries, Section, Table, TimeFigure, TimePanel, TimeSeries,
};
use crate::metrics::{Metrics, WhirlClass};
use crate::study::{
    planes, Convergence, OptimiseReport, ScenarioResult, Sensitivity, ShownDesign, Study,
    SweepGrid, SweepRow, WindowEdge, CONVERGENCE_LIMIT, DAMPING_KEY, PAPER_WINDOW,
    SENSITIVITY_STEP, STIFFNESS_KEY, TIGHTENING,
};
use crate::sweep::Axis;
use crate::Result;

/// Whether the grid's axes are the buffer's stiffness and damping, as in the paper's maps.
fn is_buffer_grid(grid: &SweepGrid) -> bool {
    grid.x.key == STIFFNESS_KEY && grid.y.key == DAMPING_KEY
}

fn optimum_marker(optimum: &OptimiseReport, grid: &SweepGrid) -> Option<MapMarker> {
    Some(MapMarker {
        x: *optimum.best.get(&grid.x.key)?,
        y: *optimum.best.get(&grid.y.key)?,
        label: "recommended design".into(),
    })
}

/// The tolerance box of the optimum on a map whose two axes both carry a tolerance.
fn tolerance_box(study: &Study, optimum: &OptimiseReport, grid: &SweepGrid) -> Option<MapWindow> {
    let tolerance = |key: &str| {
        study
            .design
            .variable
            .iter()
            .find(|v| v.key == key)
            .and_then(|v| v.tolerance)
    };
    let (tx, ty) = (tolerance(&grid.x.key)?, tolerance(&grid.y.key)?);
    let m = optimum_marker(optimum, grid)?;
    Some(MapWindow {
        x: [m.x * (1.0 - tx), m.x * (1.0 + tx)],
        y: [m.y * (1.0 - ty), m.y * (1.0 + ty)],
        label: format!(
            "tolerance box of the recommended design (±{} %, ±{} %)",
            format_number(tx * 100.0),
            format_number(ty * 100.0)
        ),
    })
    .filter(|w| w.y[0] < w.y[1])
}

/// The unit a problem key's name ends in, as printed (`_n_s_per_m` is N s/m, `_rpm` is rpm).
fn unit_of(key: &str) -> &'static str {
    const UNITS: [(&str, &str); 9] = [
        ("_n_s_per_m", "N s/m"),
        ("_n_per_m", "N/m"),
        ("_rpm", "rpm"),
        ("_deg", "deg"),
        ("_kg", "kg"),
        ("_m", "m"),
        ("_s", "s"),
        ("_n", "N"),
        ("_k", "K"),
    ];
    UNITS
        .iter()
        .find(|(suffix, _)| key.ends_with(suffix))
        .map_or("-", |(_, unit)| unit)
}

/// A map axis for a swept key: the paper's names for the buffer's stiffness and damping and
/// the spin speed, the key itself otherwise; the unit from the key, the scale from the sweep.
fn map_axis(axis: &Axis, values: &[f64]) -> MapAxis {
    let (label, symbol) = match axis.key.as_str() {
        STIFFNESS_KEY => ("buffer stiffness K_f".to_string(), "K_f".to_string()),
        DAMPING_KEY => ("buffer damping C_f".to_string(), "C_f".to_string()),
        "rotor.speed_rpm" => ("spin speed".to_string(), "speed".to_string()),
        key => (key.to_string(), key.to_string()),
    };
    MapAxis {
        label,
        symbol,
        unit: unit_of(&axis.key).to_string(),
        scale: axis.scale,
        values: values.to_vec(),
    }
}

/// A scenario's name for legends: `20000 rpm` for a speed alone, the label otherwise.
fn speed_label(label: &str) -> String {
    match label.strip_prefix("rotor.speed_rpm=") {
        Some(speed) if !speed.contains(' ') => format!("{speed} rpm"),
        _ => label.to_string(),
    }
}

#[allow(clippy::too_many_arguments)]
fn maps(
    study: &Study,
    optimum: &OptimiseReport,
    grid: &SweepGrid,
    quantity: fn(&SweepRow) -> Option<f64>,
    title: &str,
    colour_label: &str,
    zero_label: Option<&str>,
    id: &str,
    paper_window: bool,
) -> Result<Vec<Figure>> {
    study
        .scenarios
        .iter()
        .enumerate()
        .map(|(n, s)| {
            let fig = MapFigure {
                title: title.into(),
                speed_label: speed_label(&s.label),
                x: map_axis(&grid.x, &grid.xs),
                y: map_axis(&grid.y, &grid.ys),
                values: grid.values(&s.label, quantity),
                scale: ColourScale::Log,
                colour_label: colour_label.into(),
                zero_label: zero_label.map(String::from),
                feasible: Some(grid.feasible(&s.label)),
                optimum: optimum_marker(optimum, grid),
                reference: (paper_window && is_buffer_grid(grid)).then(MapWindow::paper),
                tolerance_box: tolerance_box(study, optimum, grid),
            };
            Ok(Figure {
                id: format!("{id}-{}", n + 1),
                caption: format!(
                    "{title} over the sweep grid at {}; the outline encloses the designs that meet \
                     every requirement at this speed, the star is the recommended design. {}",
                    speed_label(&s.label),
                    validity_text(grid, &s.label)
                ),
                svg: render_map(&fig)?,
            })
        })
        .collect()
}

/// How many of a map's drops lie outside the model's validity, by warning kind.
fn validity_text(grid: &SweepGrid, scenario: &str) -> String {
    let counts = grid.warning_counts(scenario);
    if counts.is_empty() {
        return "No drop of this map carries a validity warning.".into();
    }
    let drops = grid.xs.len() * grid.ys.len();
    let kinds: Vec<String> = counts
        .iter()
        .map(|(kind, n)| format!("{} in {n}", kind.as_str()))
        .collect();
    format!(
        "Validity warnings among its {drops} drops (kind in how many): {}.",
        kinds.join(", ")
    )
}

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

pub(super) fn recommendation_warnings(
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

pub(super) fn recommendation_section(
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

pub(super) fn window_section(
    study: &Study,
    optimum: &OptimiseReport,
    window: &[WindowEdge],
    grid: Option<&SweepGrid>,
    paper: bool,
) -> Result<Section> {
    let edge_text = |e: Option<f64>, bound: f64| {
        e.map_or(format!("≥ bound {}", format_number(bound)), format_number)
    };
    let rows = window
        .iter()
        .map(|e| {
            let margin = |edge: Option<f64>| {
                edge.map_or("to the bound".into(), |x| {
                    format!("{} %", format_number((x / e.value - 1.0) * 100.0))
                })
            };
            vec![
                e.key.clone(),
                format_number(e.value),
                edge_text(e.low, e.min),
                edge_text(e.high, e.max),
                margin(e.low),
                margin(e.high),
            ]
        })
        .collect();
    let figures = match grid {
        Some(g) => maps(
            study,
            optimum,
            g,
            |r| r.peak_contact_force_n,
            "Peak catcher-bearing contact force",
            "peak CB contact force F_n (N)",
            None,
            "force-map",
            paper,
        )?,
        None => vec![],
    };
    let mut paragraphs = vec![
        "The window is where every hard constraint holds (margin at least 0) at every scenario, along each design variable through the recommended design with the others held; its edges were located by bisection with full simulations.".to_string(),
    ];
    if let Some(g) = grid {
        let all = g.feasible_everywhere();
        let count = all.iter().flatten().filter(|x| **x).count();
        paragraphs.push(format!(
            "On the {} x {} sweep grid, {count} of {} designs meet every requirement (with the required margin) at every scenario.",
            g.xs.len(),
            g.ys.len(),
            g.xs.len() * g.ys.len()
        ));
    }
    Ok(Section {
        heading: "Design window and peak catcher-bearing force".into(),
        paragraphs,
        tables: vec![Table {
            caption: "Design window through the recommended design, with the margin to each edge."
                .into(),
            header: vec![
                "variable".into(),
                "recommended".into(),
                "lower edge".into(),
                "upper edge".into(),
                "margin down".into(),
                "margin up".into(),
            ],
            rows,
        }],
        figures,
        warnings: vec![],
    })
}

pub(super) fn collision_section(
    study: &Study,
    optimum: &OptimiseReport,
    grid: Option<&SweepGrid>,
    paper: bool,
) -> Result<Section> {
    let figures = match grid {
        Some(g) => maps(
            study,
            optimum,
            g,
            |r| r.peak_rotor_sleeve_force_n,
            "Rotor-sleeve collision force",
            "peak rotor-sleeve force F_nr (N)",
            Some("0: no rotor-sleeve contact"),
            "collision-map",
            paper,
        )?,
        None => vec![],
    };
    Ok(Section {
        heading: "Rotor-sleeve collisions".into(),
        paragraphs: vec![collision_statics(study)],
        tables: vec![],
        figures,
        warnings: vec![],
    })
}

/// The name of bearing plane `k` of a drop with metrics `m` in figure titles and legends:
/// nothing for the planar model's one plane, else "bearing A" and "bearing B".
fn plane_name(m: &Metrics, k: usize) -> Option<String> {
    match m.bearings.get(k).map(|b| b.plane.as_str()) {
        Some(crate::measure::PLANAR) | None => None,
        Some(plane) => Some(format!("bearing {}", plane.to_uppercase())),
    }
}

/// The buffer stiffness below which statics alone bring the rotor onto the sleeve after the
/// drop, of each bearing plane's share of the rotor.
fn collision_statics(study: &Study) -> String {
    let least = match planes(study).as_slice() {
        [one] if one.name.is_none() => format!(
            "K_f < m_r g / s = {} N/m",
            format_number(one.statics_stiffness_n_per_m)
        ),
        several => several
            .iter()
            .map(|plane| {
                format!(
                    "K_f < m_r g / s = {} N/m at bearing {} (it carries {} % of the rotor at rest)",
                    format_number(plane.statics_stiffness_n_per_m),
                    plane.name.unwrap_or_default(),
                    format_number(100.0 * plane.rest_share)
                )
            })
            .collect::<Vec<_>>()
            .join(", and "),
    };
    format!(
        "Statics alone bring the rotor onto the sleeve after the drop when {least}; light \
         damping adds the dynamic overshoot."
    )
}

pub(super) fn orbit_section(study: &Study, shown: &[ShownDesign]) -> Result<Section> {
    let mut figures = Vec::new();
    let mut warnings = Vec::new();
    for (n, design) in shown.iter().enumerate() {
        for run in &design.runs {
            match &run.drop {
                Ok((metrics, _)) => warnings.extend(metrics.warnings.iter().map(|w| {
                    format!(
                        "{} at {}: outside the model's validity ({}): {}",
                        design.label,
                        speed_label(&run.scenario),
                        w.kind.as_str(),
                        w.message
                    )
                })),
                Err(e) => warnings.push(format!(
                    "{} at {}: {e}",
                    design.label,
                    speed_label(&run.scenario)
                )),
            }
        }
        for (k, limits) in planes(study).iter().enumerate() {
            let mut series = Vec::new();
            let mut plane = None;
            for run in &design.runs {
                let Ok((metrics, traces)) = &run.drop else {
                    continue;
                };
                plane = plane_name(metrics, k);
                let trace = &traces[k];
                series.push(OrbitSeries {
                    label: speed_label(&run.scenario),
                    rotor_m: trace.rotor_m.clone(),
                    sleeve_m: if design.without_buffer {
                        vec![]
                    } else {
                        trace.sleeve_m.clone()
                    },
                });
            }
            let named = plane.map_or(design.label.clone(), |p| format!("{}, {p}", design.label));
            let fig = OrbitFigure {
                title: format!("Orbits: {named}"),
                series,
                clearance_m: limits.race_clearance_m,
                air_gap_m: limits.air_gap_m,
            };
            figures.push(Figure {
                id: format!("orbit-{}{}", n + 1, ["", "-b"][k.min(1)]),
                caption: format!("Rotor and sleeve orbits over the drop, {named}, with the CB clearance circle and the AMB air-gap circle."),
                svg: render_orbit(&fig)?,
            });
        }
    }
    Ok(Section {
        heading: "Orbits".into(),
        paragraphs: vec!["X points down (gravity), Y to the side; the circles are the catcher-bearing clearance c and the AMB air gap. A two-plane rotor's orbits are drawn at each catcher-bearing plane.".into()],
        tables: vec![],
        figures,
        warnings,
    })
}

pub(super) fn time_section(study: &Study, shown: &[ShownDesign]) -> Result<Section> {
    let mut figures = Vec::new();
    for (n, scenario) in study.scenarios.iter().enumerate() {
        let mut force = Vec::new();
        let mut whirl = Vec::new();
        for design in shown {
            let Some(Ok((metrics, traces))) = design
                .runs
                .iter()
                .find(|r| r.scenario == scenario.label)
                .map(|r| &r.drop)
            else {
                continue;
            };
            for (k, trace) in traces.iter().enumerate() {
                let label = plane_name(metrics, k)
                    .map_or(design.label.clone(), |p| format!("{}, {p}", design.label));
                force.push(TimeSeries {
                    label: label.clone(),
                    t_s: trace.t_s.clone(),
                    y: trace.race_force_n.clone(),
                });
                whirl.push(TimeSeries {
                    label,
                    t_s: trace.t_s.clone(),
                    y: trace.whirl_revolutions.clone(),
                });
            }
        }
        let fig = TimeFigure {
            title: format!("Contact force and whirl, {}", speed_label(&scenario.label)),
            panels: vec![
                TimePanel {
                    y_label: "sleeve-race force F_n (N)".into(),
                    series: force,
                },
                TimePanel {
                    y_label: "whirl angle (revolutions, spin sense)".into(),
                    series: whirl,
                },
            ],
        };
        figures.push(Figure {
            id: format!("time-{}", n + 1),
            caption: format!("Sleeve-race contact force of each catcher bearing and the whirl angle of the sleeve in its race against time, {}; a falling whirl angle is backward whirl.", speed_label(&scenario.label)),
            svg: render_time(&fig)?,
        });
    }
    Ok(Section {
        heading: "Contact force and whirl against time".into(),
        paragraphs: vec![],
        tables: vec![],
        figures,
        warnings: vec![],
    })
}

pub(super) fn sensitivity_section(s: &Sensitivity) -> Section {
    let pct = |x: f64| format!("{:+.1} %", (x / s.base.peak_n - 1.0) * 100.0);
    let ok = |f: bool| if f { "yes" } else { "NO" }.to_string();
    let rows = s
        .rows
        .iter()
        .map(|r| {
            vec![
                r.key.clone(),
                format_number(r.value),
                format_number(r.down.peak_n),
                pct(r.down.peak_n),
                ok(r.down.feasible),
                format_number(r.up.peak_n),
                pct(r.up.peak_n),
                ok(r.up.feasible),
            ]
        })
        .collect();
    Section {
        heading: "Sensitivity".into(),
        paragraphs: vec![format!(
            "Worst-case peak CB contact force over the scenarios at the recommended design: {} N. Each design variable moved by ±{} % with the others held.",
            format_number(s.base.peak_n),
            SENSITIVITY_STEP * 100.0
        )],
        tables: vec![Table {
            caption: "Change in worst-case peak force for ±20 % in each design variable, and whether the design still meets every requirement.".into(),
            header: vec!["variable".into(), "value".into(), "-20 %: peak (N)".into(), "change".into(), "feasible".into(), "+20 %: peak (N)".into(), "change".into(), "feasible".into()],
            rows,
        }],
        figures: vec![],
        warnings: vec![],
    }
}

pub(super) fn optimisation_section(
    optimum: &OptimiseReport,
    grid: Option<&SweepGrid>,
) -> Result<Section> {
    let fig = ConvergenceFigure {
        title: format!(
            "Optimiser convergence ({}, seed {})",
            optimum.options.method, optimum.options.seed
        ),
        y_label: "best objective so far".into(),
        traces: vec![ConvergenceTrace {
            label: optimum.options.method.to_string(),
            best: optimum.history.clone(),
            stage_starts: vec![],
        }],
    };
    let grid_best = grid.and_then(|g| g.best(false));
    let mut rows = vec![
        vec![
            "method, seed".into(),
            format!("{}, {}", optimum.options.method, optimum.options.seed),
        ],
        vec!["designs evaluated".into(), optimum.evaluations.to_string()],
        vec!["drops simulated".into(), optimum.simulations.to_string()],
        vec!["best objective".into(), format_number(optimum.objective)],
    ];
    if optimum.active_cases > 0 {
        rows.insert(
            2,
            vec![
                "rounds of scenario generation".into(),
                format!(
                    "{} ({} cases in the last active set; each round's best evaluated over \
                     its whole box and ranges)",
                    optimum.rounds, optimum.active_cases
                ),
            ],
        );
    }
    if let Some(b) = grid_best {
        rows.push(vec![
            "best feasible sweep-grid point".into(),
            format!(
                "{} at ({}, {})",
                format_number(b.objective),
                format_number(b.x),
                format_number(b.y)
            ),
        ]);
    }
    Ok(Section {
        heading: "Optimisation".into(),
        paragraphs: vec![],
        tables: vec![Table {
            caption: "The search that found the recommendation.".into(),
            header: vec!["".into(), "".into()],
            rows,
        }],
        figures: vec![Figure {
            id: "convergence".into(),
            caption: "Best objective after each design evaluation.".into(),
            svg: render_convergence(&fig)?,
        }],
        warnings: vec![],
    })
}

pub(super) fn convergence_section(c: &Convergence) -> Section {
    Section {
        heading: "Numerical convergence".into(),
        paragraphs: vec![format!("The recommended design re-simulated with every tolerance divided by {TIGHTENING}; a change above {} % is flagged.", CONVERGENCE_LIMIT * 100.0)],
        tables: vec![Table {
            caption: "Peak forces at the bundled and at tightened tolerances.".into(),
            header: vec!["scenario".into(), "peak (N)".into(), "peak, tight (N)".into(), "first impact (N)".into(), "first impact, tight (N)".into()],
            rows: c.rows.iter().map(|r| vec![speed_label(&r.scenario), format_number(r.peak_n), format_number(r.peak_tight_n), format_number(r.first_impact_n), format_number(r.first_impact_tight_n)]).collect(),
        }],
        figures: vec![],
        warnings: vec![],
    }
}

pub(super) fn paper_section(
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

pub(super) fn provenance_section(study: &Study, sweep: &Path, log: &Path) -> Section {
    Section {
        heading: "Provenance".into(),
        paragraphs: vec![],
        tables: vec![Table {
            caption: "Where the numbers come from.".into(),
            header: vec!["item".into(), "value".into()],
            rows: vec![
                vec!["problem file".into(), study.doc.origin().into()],
                vec![
                    "sweep results (hash)".into(),
                    format!("{} ({})", sweep.display(), study.sweep_hash()),
                ],
                vec![
                    "optimisation log (hash)".into(),
                    format!("{} ({})", log.display(), study.design_hash()),
                ],
                vec!["rotordrop".into(), env!("CARGO_PKG_VERSION").into()],
            ],
        }],
        figures: vec![],
        warnings: vec![],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Scale;

    fn axis(key: &str, scale: Scale) -> Axis {
        Axis {
            key: key.into(),
            min: 1.0,
            max: 3.0,
            points: 3,
            scale,
        }
    }

    #[test]
    fn map_axes_take_label_unit_and_scale_from_the_swept_key() {
        let speed = map_axis(&axis("rotor.speed_rpm", Scale::Linear), &[1.0, 2.0, 3.0]);
        assert_eq!(
            (speed.label.as_str(), speed.unit.as_str(), speed.scale),
            ("spin speed", "rpm", Scale::Linear)
        );
        let damping = map_axis(&axis(DAMPING_KEY, Scale::Log), &[1.0, 2.0, 3.0]);
        assert_eq!(
            (
                damping.symbol.as_str(),
                damping.unit.as_str(),
                damping.scale
            ),
            ("C_f", "N s/m", Scale::Log)
        );
        let phase = map_axis(&axis("amb.drop_phase_deg", Scale::Linear), &[1.0]);
        assert_eq!(
            (phase.label.as_str(), phase.unit.as_str()),
            ("amb.drop_phase_deg", "deg")
        );
        assert_eq!(unit_of("buffer.stiffness_n_per_m"), "N/m");
        assert_eq!(unit_of("simulation.duration_s"), "s");
    }
}
