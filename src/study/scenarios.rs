//! The `[scenarios]` section: the conditions every design must survive, expanded into
//! [`Scenario`]s, and how their objectives combine into one.

use std::collections::{BTreeMap, HashMap};
use std::hash::Hash;

use serde::{Deserialize, Serialize};

use super::robust::range::list_text;
use super::robust::range::Varied;
use crate::objective::ObjectiveValue;
use crate::problem::{compact_number, is_machine_key, ProblemDoc, Scenario, MACHINE_SECTIONS};
use crate::{Error, Result};

/// Most scenarios a study may combine.
///
/// Every design of an optimisation is dropped under every scenario: at about 10 ms a drop, ten
/// thousand scenarios are 100 s per design, already more than a study of a few hundred designs
/// can afford, while a product of long lists mistyped is refused before it is expanded.
pub const MAX_SCENARIOS: usize = 10_000;

/// How a design's scenarios combine into one objective.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Aggregate {
    /// The worst scenario decides: the design must be safe at every one.
    #[default]
    Worst,
    /// The mean over scenarios.
    Mean,
    /// The mean weighted by `scenarios.weights`.
    Weighted,
}

/// How several varied quantities combine into scenarios.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Combine {
    /// Every combination of the lists.
    #[default]
    Product,
    /// The lists side by side (all of one length): scenario `i` takes entry `i` of each.
    Zip,
}

/// The `[scenarios]` section: the conditions every design must survive.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioSpec {
    /// Problem key -> the values it takes, e.g. `"rotor.speed_rpm" = [20000, 30000]`, or a
    /// continuous range, e.g. `{ min = 10000, max = 30000 }` (`super::robust::range`). A list of one
    /// value sets the key for every scenario without naming it in their labels.
    #[serde(default)]
    pub vary: BTreeMap<String, Varied>,
    /// How several lists combine.
    #[serde(default)]
    pub combine: Combine,
    /// How the scenarios' objectives combine.
    #[serde(default)]
    pub aggregate: Aggregate,
    /// Weights of the scenarios (with `aggregate = "weighted"`), in scenario order.
    pub weights: Option<Vec<f64>>,
}

/// The scenarios of `spec`: every combination (or the zipped lists) of its varied keys, each
/// labelled `key=value ...`; the nominal scenario alone when nothing varies.
pub(super) fn expand(doc: &ProblemDoc, spec: &ScenarioSpec) -> Result<Vec<Scenario>> {
    let vary: BTreeMap<&String, &Vec<f64>> = spec
        .vary
        .iter()
        .filter_map(|(k, v)| match v {
            Varied::List(values) => Some((k, values)),
            Varied::Range(_) => None,
        })
        .collect();
    if vary.is_empty() {
        return Ok(vec![Scenario::nominal()]);
    }
    let count = match spec.combine {
        Combine::Product => vary
            .values()
            .try_fold(1usize, |n, v| n.checked_mul(v.len())),
        Combine::Zip => Some(zip_length(&vary)),
    };
    if count.is_none_or(|n| n > MAX_SCENARIOS) {
        // Lists of one value multiply nothing and are left out of the message.
        let sizes: Vec<usize> = vary.values().map(|v| v.len()).filter(|n| *n != 1).collect();
        let lengths: Vec<String> = sizes.iter().map(usize::to_string).collect();
        let asked = sizes
            .iter()
            .try_fold(1u128, |n, v| n.checked_mul(*v as u128))
            .map_or_else(|| "more than 2^128".to_string(), |n| n.to_string());
        return Err(Error::invalid(
            doc.origin_of("scenarios.vary"),
            "scenarios.vary",
            format!("lists of {} values", lengths.join(", ")),
            match spec.combine {
                Combine::Product => format!(
                    "at most {MAX_SCENARIOS} scenarios: combine = \"product\" makes {} = {asked}",
                    lengths.join(" x ")
                ),
                Combine::Zip => format!(
                    "at most {MAX_SCENARIOS} scenarios: combine = \"zip\" makes {}",
                    count.unwrap_or_default()
                ),
            },
        ));
    }
    for (key, values) in &vary {
        let bad = |allowed: String| {
            Error::invalid(
                doc.origin_of(&format!("scenarios.vary.{key}")),
                format!("scenarios.vary.{key}"),
                list_text(values.as_slice()),
                allowed,
            )
        };
        if !is_machine_key(key) {
            return Err(bad(format!(
                "a numeric key of the machine or the run (in {}): `{key}` changes no drop, \
                 so its scenarios would all be the same",
                MACHINE_SECTIONS.join(", ")
            )));
        }
        if values.is_empty() {
            return Err(bad("a non-empty list of values".to_string()));
        }
        // Zipped lists may repeat a value that the other lists tell apart; their whole
        // scenarios are checked once combined.
        let repeat = match spec.combine {
            Combine::Product => first_repeat(values.iter().map(|v| value_bits(key, *v))),
            Combine::Zip => None,
        };
        if let Some((i, j)) = repeat {
            let angle = if values[i] == values[j] {
                ""
            } else {
                ", the same angle modulo 360°"
            };
            return Err(bad(format!(
                "distinct values: entry {} ({}) repeats an earlier one, entry {} ({}){angle}, \
                 which would run the same scenario twice",
                j + 1,
                compact_number(values[j]),
                i + 1,
                compact_number(values[i]),
            )));
        }
    }
    let lists: Vec<(&String, &Vec<f64>)> = vary.iter().map(|(k, v)| (*k, *v)).collect();
    // A key with one value is a setting of every scenario, not what tells them apart.
    let fixed: Vec<&str> = lists
        .iter()
        .filter(|(_, v)| v.len() == 1 && some_list_varies(&lists))
        .map(|(k, _)| k.as_str())
        .collect();
    let combos: Vec<Vec<(String, f64)>> = match spec.combine {
        Combine::Product => lists.iter().fold(vec![Vec::new()], |acc, (key, values)| {
            acc.iter()
                .flat_map(|prefix| {
                    values.iter().map(move |v| {
                        let mut next = prefix.clone();
                        next.push(((*key).clone(), *v));
                        next
                    })
                })
                .collect()
        }),
        Combine::Zip => {
            let n = zip_length(&vary);
            if let Some((key, values)) = lists.iter().find(|(_, v)| v.len() != n && v.len() != 1) {
                return Err(Error::invalid(
                    doc.origin_of(&format!("scenarios.vary.{key}")),
                    format!("scenarios.vary.{key}"),
                    format!("{} values", values.len()),
                    format!("{n} values, as many as the other lists (combine = \"zip\")"),
                ));
            }
            // A list of one value is the same in every scenario.
            (0..n)
                .map(|i| {
                    lists
                        .iter()
                        .map(|(k, v)| ((*k).clone(), v[i.min(v.len() - 1)]))
                        .collect()
                })
                .collect()
        }
    };
    let bits = combos
        .iter()
        .map(|c| c.iter().map(|(k, v)| value_bits(k, *v)).collect::<Vec<_>>());
    if let Some((i, j)) = first_repeat(bits) {
        return Err(Error::invalid(
            doc.origin_of("scenarios.vary"),
            "scenarios.vary",
            format!(
                "scenarios {} and {} both {}",
                i + 1,
                j + 1,
                label(&combos[j], &fixed)
            ),
            "distinct scenarios: with combine = \"zip\", no two positions may hold the same \
             values in every list",
        ));
    }
    Ok(combos
        .into_iter()
        .map(|overrides| Scenario {
            label: label(&overrides, &fixed),
            overrides,
        })
        .collect())
}

/// How many scenarios zipped lists make: the length of the first list of more than one
/// value (lists of one value are the same in every scenario), else 1.
fn zip_length(vary: &BTreeMap<&String, &Vec<f64>>) -> usize {
    vary.values()
        .map(|v| v.len())
        .find(|n| *n != 1)
        .unwrap_or(1)
}

/// Whether some list has more than one value: then a list of one value names nothing that
/// tells scenarios apart.
fn some_list_varies(lists: &[(&String, &Vec<f64>)]) -> bool {
    lists.iter().any(|(_, v)| v.len() > 1)
}

/// A scenario's label: `key=value ...` in key order, leaving out the `fixed` keys; `nominal`
/// when nothing is left.
pub(super) fn label(overrides: &[(String, f64)], fixed: &[&str]) -> String {
    let named: Vec<&(String, f64)> = overrides
        .iter()
        .filter(|(k, _)| !fixed.contains(&k.as_str()))
        .collect();
    if named.is_empty() {
        return Scenario::nominal().label;
    }
    named
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A value of `key` as the drop sees it, for duplicate checks: `-0.0` is `0.0`, and an angle
/// (a `_deg` key) is taken modulo 360°, so that 0 and 360 or 90 and -270 are one scenario.
fn value_bits(key: &str, v: f64) -> u64 {
    let v = if key.ends_with("_deg") {
        v.rem_euclid(360.0)
    } else {
        v
    };
    (v + 0.0).to_bits()
}

/// The positions `(i, j)`, `i < j`, of the first item equal to an earlier one.
fn first_repeat<T: Hash + Eq>(items: impl Iterator<Item = T>) -> Option<(usize, usize)> {
    let mut seen = HashMap::new();
    for (j, item) in items.enumerate() {
        if let Some(&i) = seen.get(&item) {
            return Some((i, j));
        }
        seen.insert(item, j);
    }
    None
}

/// The scenario weights of `spec`, normalised to sum to 1 (equal unless weighted).
pub(super) fn weights(doc: &ProblemDoc, spec: &ScenarioSpec, count: usize) -> Result<Vec<f64>> {
    match (spec.aggregate, &spec.weights) {
        (Aggregate::Weighted, Some(w)) => {
            if w.len() != count
                || w.iter().any(|x| !x.is_finite() || *x < 0.0)
                || w.iter().sum::<f64>() <= 0.0
            {
                return Err(doc.invalid(
                    "scenarios.weights",
                    format!("{count} finite weights >= 0 (one per scenario), not all zero"),
                ));
            }
            // Weights are relative: scaled by the largest first, so that their sum cannot
            // overflow (two weights of 1e308 summed to infinity and every weight to 0).
            let largest = w.iter().copied().fold(0.0, f64::max);
            let total: f64 = w.iter().map(|x| x / largest).sum();
            Ok(w.iter().map(|x| x / largest / total).collect())
        }
        (Aggregate::Weighted, None) => Err(doc.invalid(
            "scenarios.weights",
            "aggregate = \"weighted\" needs a weight per scenario",
        )),
        (_, Some(_)) => Err(doc.invalid(
            "scenarios.weights",
            "weights are used only with aggregate = \"weighted\"",
        )),
        (_, None) => Ok(vec![1.0 / count as f64; count]),
    }
}

/// Combines the scenarios' objectives: worst, mean or weighted for the objective and its
/// components; constraint margins are always the worst (smallest); feasible only if
/// feasible everywhere.
pub fn aggregate(
    aggregate: Aggregate,
    weights: &[f64],
    results: &[ObjectiveValue],
) -> ObjectiveValue {
    let combine = |values: &[f64]| match aggregate {
        Aggregate::Worst => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        Aggregate::Mean | Aggregate::Weighted => {
            values.iter().zip(weights).map(|(v, w)| v * w).sum()
        }
    };
    let objectives: Vec<f64> = results.iter().map(|r| r.objective).collect();
    let mut names: Vec<&String> = results.iter().flat_map(|r| r.components.keys()).collect();
    names.sort();
    names.dedup();
    let components = names
        .into_iter()
        .map(|name| {
            let values: Vec<f64> = results
                .iter()
                .map(|r| r.components.get(name).copied().unwrap_or(0.0))
                .collect();
            (name.clone(), combine(&values))
        })
        .collect();
    let mut constraints: BTreeMap<String, f64> = BTreeMap::new();
    for r in results {
        for (name, &margin) in &r.constraints {
            let entry = constraints.entry(name.clone()).or_insert(margin);
            *entry = entry.min(margin);
        }
    }
    ObjectiveValue {
        objective: combine(&objectives),
        components,
        constraints,
        feasible: results.iter().all(|r| r.feasible),
    }
}
