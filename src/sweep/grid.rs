//! The `[sweep]` section of a problem file and the ordered list of cases it expands to.

use std::collections::HashSet;
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::hash::Fnv1a;
use crate::problem::Scenario;
use crate::{Error, Result};

/// Most cases one sweep may ask for (grid points times scenarios).
///
/// A case costs about 10 ms of one core (a 0.1 s drop) and its row about 1 kB in memory and on
/// disk, so a million cases is about 3 core-hours and 1 GB: a real study (the paper's is
/// 25 x 21 x 2 = 1050 cases) fits a thousand times over, while a mistyped `points` is refused
/// before the case list is allocated.
pub const MAX_CASES: usize = 1_000_000;

/// Column names the results file uses itself, so no axis key may take them.
pub(crate) const RESERVED_COLUMNS: [&str; 2] = ["case_id", "scenario"];

/// How the points of an axis are spaced between its bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Equal differences between neighbouring points.
    #[default]
    Linear,
    /// Equal ratios between neighbouring points (both bounds must be positive).
    Log,
}

/// One swept problem key: `[[sweep.axis]]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The numeric problem key this axis sets, e.g. `buffer.stiffness_n_per_m`.
    pub key: String,
    /// First point of the axis.
    pub min: f64,
    /// Last point of the axis.
    pub max: f64,
    /// Number of points, both bounds included.
    pub points: usize,
    /// Spacing of the points.
    #[serde(default)]
    pub scale: Scale,
}

impl Axis {
    /// The points of this axis, `min` and `max` exactly at the ends.
    pub fn values(&self) -> Vec<f64> {
        let last = self.points.saturating_sub(1);
        (0..self.points)
            .map(|i| {
                // Forcing the ends makes `max` reachable exactly, whatever the rounding in between.
                if i == 0 {
                    return self.min;
                }
                if i == last {
                    return self.max;
                }
                let t = i as f64 / last as f64;
                match self.scale {
                    Scale::Linear => self.min * (1.0 - t) + self.max * t,
                    // Base 10 rather than e keeps decades exact (1e4, 1e5, ...) on decade ranges.
                    Scale::Log => 10f64.powf(self.min.log10() * (1.0 - t) + self.max.log10() * t),
                }
            })
            .collect()
    }

    fn validate(&self, origin: &str, position: usize) -> Result<()> {
        let key = |field: &str| format!("sweep.axis[{position}].{field}");
        check_label(origin, &key("key"), &self.key)?;
        if RESERVED_COLUMNS.contains(&self.key.as_str()) {
            return Err(Error::invalid(
                origin,
                key("key"),
                &self.key,
                "a problem key (`case_id` and `scenario` name results columns)",
            ));
        }
        for (field, value) in [("min", self.min), ("max", self.max)] {
            if !value.is_finite() {
                return Err(Error::invalid(origin, key(field), value, "a finite number"));
            }
        }
        if self.min >= self.max {
            return Err(Error::invalid(
                origin,
                key("min"),
                self.min,
                format!("a number less than max = {}", self.max),
            ));
        }
        if self.scale == Scale::Log && self.min <= 0.0 {
            return Err(Error::invalid(
                origin,
                key("min"),
                self.min,
                "a positive number on a log axis",
            ));
        }
        if self.points < 2 {
            return Err(Error::invalid(
                origin,
                key("points"),
                self.points,
                "at least 2 (min and max)",
            ));
        }
        Ok(())
    }
}

/// The `[sweep]` section of a problem file: the grid of swept keys.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// The swept keys; the grid is their Cartesian product, first axis varying slowest.
    // Defaulted so that a `[sweep]` without axes reaches `validate`, whose message names the key.
    #[serde(default)]
    pub axis: Vec<Axis>,
}

/// Just enough of a problem file to reach its `[sweep]` section, other sections ignored.
#[derive(Deserialize)]
struct ProblemWithSweep {
    sweep: SweepSpec,
}

impl SweepSpec {
    /// Parses and validates the `[sweep]` section of a whole TOML problem file.
    pub fn from_toml(text: &str, origin: &str) -> Result<SweepSpec> {
        let problem: ProblemWithSweep = toml::from_str(text).map_err(|e| Error::Parse {
            origin: origin.to_string(),
            message: e.to_string(),
        })?;
        problem.sweep.validate(origin)?;
        Ok(problem.sweep)
    }

    /// Checks every axis (keys `sweep.axis[i].field`, `i` counted from 0) and that keys are distinct.
    pub fn validate(&self, origin: &str) -> Result<()> {
        if self.axis.is_empty() {
            return Err(Error::invalid(
                origin,
                "sweep.axis",
                "[]",
                "at least one [[sweep.axis]] table",
            ));
        }
        for (position, axis) in self.axis.iter().enumerate() {
            axis.validate(origin, position)?;
            if let Some(first) = self.axis[..position].iter().position(|a| a.key == axis.key) {
                return Err(Error::invalid(
                    origin,
                    format!("sweep.axis[{position}].key"),
                    &axis.key,
                    format!("a key not already swept by sweep.axis[{first}]"),
                ));
            }
        }
        Ok(())
    }

    /// The swept keys, in axis order: the value columns of a results file.
    pub fn keys(&self) -> Vec<String> {
        self.axis.iter().map(|a| a.key.clone()).collect()
    }

    /// Number of grid points (product of the axis point counts), or `None` on overflow.
    pub fn grid_len(&self) -> Option<usize> {
        self.axis
            .iter()
            .try_fold(1usize, |n, axis| n.checked_mul(axis.points))
    }

    /// Number of cases under `scenarios` scenarios, refused (naming the counts) above
    /// [`MAX_CASES`]; checked before anything is allocated for them.
    pub fn check_size(&self, origin: &str, scenarios: usize) -> Result<usize> {
        let counts: Vec<String> = self.axis.iter().map(|a| a.points.to_string()).collect();
        let total = self
            .grid_len()
            .and_then(|n| n.checked_mul(scenarios))
            .filter(|&n| n <= MAX_CASES);
        total.ok_or_else(|| {
            let asked = self
                .axis
                .iter()
                .try_fold(scenarios as u128, |n, a| n.checked_mul(a.points as u128))
                .map_or_else(|| "more than 2^128".to_string(), |n| n.to_string());
            let largest = (0..self.axis.len())
                .max_by_key(|&i| self.axis[i].points)
                .unwrap_or_default();
            Error::invalid(
                origin,
                format!("sweep.axis[{largest}].points"),
                self.axis.get(largest).map_or(0, |a| a.points),
                format!(
                    "a grid of at most {MAX_CASES} cases: this one asks for {} points x \
                     {scenarios} scenarios = {asked} cases; coarsen the grid, or split it into \
                     several problem files",
                    counts.join(" x ")
                ),
            )
        })
    }

    /// Every grid point under every scenario, validated, in a fixed order.
    ///
    /// Scenarios vary fastest, then the last axis, ..., the first axis slowest; a case's index is
    /// its position in this list.
    pub fn cases(&self, origin: &str, scenarios: &[Scenario]) -> Result<Vec<Case>> {
        self.validate(origin)?;
        validate_scenarios(origin, &self.axis, scenarios)?;
        let total = self.check_size(origin, scenarios.len())?;
        let axis_values: Vec<Vec<f64>> = self.axis.iter().map(Axis::values).collect();
        let mut cases = Vec::with_capacity(total);
        for index in 0..total {
            let scenario = &scenarios[index % scenarios.len()];
            let mut rest = index / scenarios.len();
            let mut values = vec![(String::new(), 0.0); self.axis.len()];
            for (slot, (axis, points)) in values
                .iter_mut()
                .zip(self.axis.iter().zip(&axis_values))
                .rev()
            {
                *slot = (axis.key.clone(), points[rest % points.len()]);
                rest /= points.len();
            }
            cases.push(Case::new(index, values, scenario));
        }
        Ok(cases)
    }
}

fn validate_scenarios(origin: &str, axes: &[Axis], scenarios: &[Scenario]) -> Result<()> {
    if scenarios.is_empty() {
        return Err(Error::invalid(
            origin,
            "scenario",
            "none",
            "at least one scenario (use the nominal one)",
        ));
    }
    let mut labels = HashSet::new();
    for scenario in scenarios {
        check_label(origin, "scenario", &scenario.label)?;
        if !labels.insert(scenario.label.as_str()) {
            return Err(Error::invalid(
                origin,
                "scenario",
                &scenario.label,
                "a label not used by another scenario",
            ));
        }
        if let Some((key, _)) = scenario
            .overrides
            .iter()
            .find(|(key, _)| axes.iter().any(|a| &a.key == key))
        {
            return Err(Error::invalid(
                origin,
                key,
                format!("(set by scenario `{}`)", scenario.label),
                "a key that [sweep] does not sweep: a case cannot take two values for it",
            ));
        }
    }
    Ok(())
}

/// Labels end up as CSV cells and header names; line breaks there would defeat the
/// line-based recovery of interrupted results files.
pub(crate) fn check_label(origin: &str, key: &str, label: &str) -> Result<()> {
    if label.is_empty() || label.contains(['\n', '\r']) {
        return Err(Error::invalid(
            origin,
            key,
            format!("{label:?}"),
            "a non-empty name on one line",
        ));
    }
    Ok(())
}

/// One evaluation of a sweep: a grid point under a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Position in the full case list: fixes sharding and the order of merged results.
    pub index: usize,
    /// Stable identifier `<index>-<hash of values and scenario>`, the key of resume and merge.
    pub id: String,
    /// The grid values, `(key, value)` in axis order.
    pub values: Vec<(String, f64)>,
    /// Label of the scenario.
    pub scenario: String,
    /// The scenario's settings.
    pub overrides: Vec<(String, f64)>,
}

impl Case {
    /// The case at `index` of a list: `values` under `scenario`, with its id.
    pub fn new(index: usize, values: Vec<(String, f64)>, scenario: &Scenario) -> Case {
        // The hash makes an id from an edited grid differ from the old one at the same index,
        // so stale rows can never pass for results of the new grid.
        let mut hash = Fnv1a::default();
        for (key, value) in values.iter().chain(&scenario.overrides) {
            hash.write(key.as_bytes());
            hash.write(&value.to_bits().to_le_bytes());
        }
        hash.write(scenario.label.as_bytes());
        Case {
            index,
            id: format!("{index}-{}", hash.hex()),
            values,
            scenario: scenario.label.clone(),
            overrides: scenario.overrides.clone(),
        }
    }

    /// The grid value of `key`, if this sweep has such an axis.
    pub fn value(&self, key: &str) -> Option<f64> {
        self.values.iter().find(|(k, _)| k == key).map(|&(_, v)| v)
    }

    /// Every problem setting of this case: scenario overrides, then grid values (keys never clash).
    pub fn assignments(&self) -> impl Iterator<Item = (&str, f64)> {
        self.overrides
            .iter()
            .chain(&self.values)
            .map(|(k, v)| (k.as_str(), *v))
    }
}

impl fmt::Display for Case {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "case {} (", self.id)?;
        for (key, value) in &self.values {
            write!(f, "{key} = {value}, ")?;
        }
        write!(f, "scenario {})", self.scenario)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_AXES: &str = r#"
        [buffer]
        stiffness_n_per_m = 1e6

        [sweep]
        [[sweep.axis]]
        key = "buffer.stiffness_n_per_m"
        min = 1e4
        max = 1e8
        points = 13
        scale = "log"
        [[sweep.axis]]
        key = "buffer.damping_n_s_per_m"
        min = 0.0
        max = 10000.0
        points = 9
    "#;

    fn axis(min: f64, max: f64, points: usize, scale: Scale) -> Axis {
        Axis {
            key: "k".to_string(),
            min,
            max,
            points,
            scale,
        }
    }

    fn invalid_key(error: Error) -> String {
        match error {
            Error::Invalid { key, .. } => key,
            other => panic!("expected Error::Invalid, got {other:?}"),
        }
    }

    #[test]
    fn log_axis_has_exact_ends_and_a_constant_ratio() {
        let values = axis(1e4, 1e8, 13, Scale::Log).values();
        assert_eq!(values.len(), 13);
        assert_eq!(values[0], 1e4);
        assert_eq!(values[12], 1e8);
        let ratio = 10f64.powf(1.0 / 3.0);
        for pair in values.windows(2) {
            assert!((pair[1] / pair[0] / ratio - 1.0).abs() < 1e-12, "{pair:?}");
        }
    }

    #[test]
    fn linear_axis_has_exact_ends_and_equal_steps() {
        let values = axis(0.0, 10_000.0, 9, Scale::Linear).values();
        assert_eq!(
            values,
            [0.0, 1250.0, 2500.0, 3750.0, 5000.0, 6250.0, 7500.0, 8750.0, 10_000.0]
        );
        let odd = axis(-1.0, 0.3, 7, Scale::Linear).values();
        assert_eq!((odd[0], odd[6]), (-1.0, 0.3));
        for pair in odd.windows(2) {
            assert!((pair[1] - pair[0] - 1.3 / 6.0).abs() < 1e-15);
        }
    }

    #[test]
    fn toml_section_parses_with_linear_default() {
        let spec = SweepSpec::from_toml(TWO_AXES, "p.toml").unwrap();
        assert_eq!(
            spec.keys(),
            ["buffer.stiffness_n_per_m", "buffer.damping_n_s_per_m"]
        );
        assert_eq!(spec.axis[0].scale, Scale::Log);
        assert_eq!(spec.axis[1].scale, Scale::Linear);
        assert_eq!(spec.grid_len(), Some(13 * 9));
    }

    #[test]
    fn cases_are_the_product_times_scenarios_in_a_fixed_order() {
        let spec = SweepSpec::from_toml(TWO_AXES, "p.toml").unwrap();
        let scenarios = [
            Scenario::nominal(),
            Scenario {
                label: "hot".to_string(),
                overrides: vec![("rotor.temperature_k".to_string(), 400.0)],
            },
        ];
        let cases = spec.cases("p.toml", &scenarios).unwrap();
        assert_eq!(cases.len(), 13 * 9 * 2);
        assert!(cases.iter().enumerate().all(|(i, c)| c.index == i));
        assert_eq!(
            cases[0].values,
            [
                ("buffer.stiffness_n_per_m".to_string(), 1e4),
                ("buffer.damping_n_s_per_m".to_string(), 0.0)
            ]
        );
        // Scenarios fastest, then the last axis.
        assert_eq!(cases[1].scenario, "hot");
        assert_eq!(cases[1].value("buffer.damping_n_s_per_m"), Some(0.0));
        assert_eq!(cases[2].value("buffer.damping_n_s_per_m"), Some(1250.0));
        let last = cases.last().unwrap();
        assert_eq!(
            (
                last.value("buffer.stiffness_n_per_m"),
                last.value("buffer.damping_n_s_per_m")
            ),
            (Some(1e8), Some(10_000.0))
        );
        assert_eq!(last.assignments().count(), 3);
        let ids: HashSet<&str> = cases.iter().map(|c| c.id.as_str()).collect();
        assert_eq!(ids.len(), cases.len());
        assert_eq!(spec.cases("p.toml", &scenarios).unwrap(), cases);
    }

    #[test]
    fn case_id_changes_with_the_values_at_the_same_index() {
        let mut spec = SweepSpec::from_toml(TWO_AXES, "p.toml").unwrap();
        let before = spec.cases("p.toml", &[Scenario::nominal()]).unwrap();
        spec.axis[1].max = 20_000.0;
        let after = spec.cases("p.toml", &[Scenario::nominal()]).unwrap();
        assert_eq!(before[0].id, after[0].id, "same values, same id");
        assert_ne!(before[1].id, after[1].id);
        assert!(before[1].id.starts_with("1-"));
    }

    #[test]
    fn bad_axes_are_rejected_naming_the_key() {
        let bad = |a: Axis| {
            let spec = SweepSpec {
                axis: vec![
                    Axis {
                        key: "first".to_string(),
                        ..axis(0.0, 1.0, 2, Scale::Linear)
                    },
                    a,
                ],
            };
            invalid_key(spec.validate("p.toml").unwrap_err())
        };
        assert_eq!(bad(axis(2.0, 1.0, 5, Scale::Linear)), "sweep.axis[1].min");
        assert_eq!(bad(axis(1.0, 1.0, 5, Scale::Linear)), "sweep.axis[1].min");
        assert_eq!(bad(axis(0.0, 1.0, 5, Scale::Log)), "sweep.axis[1].min");
        assert_eq!(bad(axis(-1.0, 1.0, 5, Scale::Log)), "sweep.axis[1].min");
        assert_eq!(
            bad(axis(0.0, 1.0, 1, Scale::Linear)),
            "sweep.axis[1].points"
        );
        assert_eq!(
            bad(axis(0.0, f64::INFINITY, 3, Scale::Linear)),
            "sweep.axis[1].max"
        );
        assert_eq!(
            bad(axis(f64::NAN, 1.0, 3, Scale::Linear)),
            "sweep.axis[1].min"
        );
        assert_eq!(
            bad(Axis {
                key: "first".to_string(),
                ..axis(0.0, 1.0, 2, Scale::Linear)
            }),
            "sweep.axis[1].key"
        );
        assert_eq!(
            bad(Axis {
                key: "scenario".to_string(),
                ..axis(0.0, 1.0, 2, Scale::Linear)
            }),
            "sweep.axis[1].key"
        );
        assert_eq!(
            invalid_key(SweepSpec { axis: vec![] }.validate("p.toml").unwrap_err()),
            "sweep.axis"
        );
        assert_eq!(
            invalid_key(SweepSpec::from_toml("[sweep]\n", "p.toml").unwrap_err()),
            "sweep.axis"
        );
    }

    #[test]
    fn duplicate_key_is_rejected_by_from_toml() {
        let text = TWO_AXES.replace("buffer.damping_n_s_per_m", "buffer.stiffness_n_per_m");
        let error = SweepSpec::from_toml(&text, "p.toml").unwrap_err();
        assert!(error.to_string().contains("sweep.axis[1].key"), "{error}");
        assert!(error.to_string().contains("sweep.axis[0]"), "{error}");
    }

    #[test]
    fn unknown_axis_field_is_a_parse_error_naming_it() {
        let text = TWO_AXES.replace("points = 9", "points = 9\nstep = 2");
        match SweepSpec::from_toml(&text, "p.toml").unwrap_err() {
            Error::Parse { origin, message } => {
                assert_eq!(origin, "p.toml");
                assert!(message.contains("unknown field `step`"), "{message}");
            }
            other => panic!("expected Error::Parse, got {other:?}"),
        }
    }

    #[test]
    fn bad_scenarios_are_rejected() {
        let spec = SweepSpec::from_toml(TWO_AXES, "p.toml").unwrap();
        let clash = Scenario {
            label: "clash".to_string(),
            overrides: vec![("buffer.damping_n_s_per_m".to_string(), 1.0)],
        };
        assert_eq!(
            invalid_key(spec.cases("p.toml", &[clash]).unwrap_err()),
            "buffer.damping_n_s_per_m"
        );
        assert_eq!(
            invalid_key(spec.cases("p.toml", &[]).unwrap_err()),
            "scenario"
        );
        let twice = [Scenario::nominal(), Scenario::nominal()];
        assert_eq!(
            invalid_key(spec.cases("p.toml", &twice).unwrap_err()),
            "scenario"
        );
    }
}
