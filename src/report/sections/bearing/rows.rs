//! The compliance table of the "Catcher bearing" section: each criterion of the recommended
//! design's spin-down, its limit, how the design loop treats it, its verdict and, for a
//! failing row, the deciding input's value that passes.

use crate::metrics::{bearing_planes, fatigue_drops_text, Metrics, FATIGUE_NOT_LIMITING_DROPS};
use crate::objective::Mode;
use crate::problem::Problem;
use crate::problem::Until;
use crate::report::format_number;
use crate::report::sections::maps::drop_label;
use crate::study::{BearingRun, Passing, PassingValue, SpinCriterion, Study};

/// One criterion of the compliance table: its value, its limit and whether a larger value is
/// the safe side.
pub(super) struct Criterion {
    pub(super) name: &'static str,
    /// The `[objective]` constraint that checks it in the design loop.
    pub(super) constraint: &'static str,
    /// The bearing plane the value is of, for a two-plane rotor.
    pub(super) plane: Option<String>,
    pub(super) value: f64,
    pub(super) limit: f64,
    pub(super) unit: &'static str,
    /// The value must stay below the limit (else above it).
    pub(super) below: bool,
    /// What the margin is a fraction of when the limit is zero (a clearance that must stay
    /// open: its cold value); the limit itself otherwise.
    pub(super) scale: Option<f64>,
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
                    told_apart(self.value, self.limit),
                    self.unit,
                    plane.to_uppercase()
                ),
                None => format!("{} {}", told_apart(self.value, self.limit), self.unit),
            },
            format!(
                "{} {} {}",
                if self.below { "<" } else { ">" },
                format_number(self.limit),
                self.unit
            ),
            percent(margin),
        ]
    }
}

/// `value` as the table writes its numbers, with the decimals it takes to tell it from `limit`
/// where the two differ but would be written alike (a rise of 80.02 K against 80 K).
fn told_apart(value: f64, limit: f64) -> String {
    let shown = format_number(value);
    if value == limit || !value.is_finite() || shown != format_number(limit) {
        return shown;
    }
    let decimals = (-(value - limit).abs().log10().floor()).clamp(0.0, 12.0) as usize;
    format!("{value:.decimals$}")
}

/// A margin (a fraction) in percent to one decimal, or to the first decimal that shows it where
/// it is not 0 but would be written as 0.0.
fn percent(margin: f64) -> String {
    let p = 100.0 * margin;
    let decimals = if p != 0.0 && p.abs() < 0.05 {
        (-p.abs().log10().floor()).clamp(1.0, 12.0) as usize
    } else {
        1
    };
    format!("{p:.decimals$} %")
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
pub(super) fn checked(study: &Study, constraint: &str) -> String {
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

pub(super) fn mode_word(mode: Mode) -> &'static str {
    match mode {
        Mode::Hard => "hard",
        Mode::Soft => "soft",
        Mode::Off => "off",
    }
}

/// What the searches of `passing` found for the criterion `name`: each deciding input and
/// the value at which it passes, in words; empty when nothing was searched for it.
pub(super) fn to_pass(name: &str, passing: &[PassingValue]) -> String {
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
pub(super) fn criteria(study: &Study, m: &Metrics) -> Vec<Criterion> {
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
pub(super) fn plane_criteria(study: &Study, p: &Problem, m: &Metrics) -> Vec<Criterion> {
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
            unit: "µm",
            below: false,
            scale: Some(p.catcher_bearing.radial_clearance_m * 1e6),
        },
        Criterion {
            plane: None,
            name: SpinCriterion::RaceClearance.name(),
            constraint: SpinCriterion::RaceClearance.constraint(),
            value: m.min_race_clearance_m * 1e6,
            limit: 0.0,
            unit: "µm",
            below: false,
            scale: Some(p.sleeve.race_clearance_m * 1e6),
        },
        Criterion {
            plane: None,
            name: "rotor orbit inside the AMB gap",
            constraint: "orbit",
            value: m.max_rotor_radius_m * 1e6,
            limit: o.orbit_limit_m.unwrap_or(p.amb.air_gap_m) * 1e6,
            unit: "µm",
            below: true,
            scale: None,
        },
    ]
}

/// The compliance row of the drops the bearing survives by fatigue, the fewest over the runs,
/// against `objective.required_drops`, with the `drops_survived` constraint's margin.
pub(super) fn drops_survived(study: &Study, done: &[(&str, &Metrics)]) -> Verdict {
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

#[cfg(test)]
mod tests {
    use super::{percent, told_apart};

    #[test]
    fn a_value_just_past_its_limit_is_written_apart_from_it_and_its_margin_not_as_zero() {
        assert_eq!(told_apart(80.02, 80.0), "80.02");
        assert_eq!(told_apart(80.4, 80.0), "80.4");
        assert_eq!(told_apart(80.0, 80.0), "80");
        assert_eq!(percent(1.0 - 80.02 / 80.0), "-0.02 %");
        assert_eq!(percent(0.472), "47.2 %");
        assert_eq!(percent(0.0), "0.0 %");
    }
}
