//! The `[uncertainty]` section of one design's uncertainty study: which keys are drawn from
//! which distributions and how many samples, read and checked against the study (counts,
//! keys, every distribution's reach). `docs/uncertainty.md` gives the method.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::problem::{compact_number, ignored_by, is_machine_key, Scenario, MACHINE_SECTIONS};
use crate::stats::probability::clopper_pearson;
use crate::stats::sobol::{MAX_INPUTS, MAX_POINTS};
use crate::stats::Distribution;
use crate::study::scenarios::{label, Aggregate};
use crate::study::Study;
use crate::sweep::MAX_CASES;
use crate::{Error, Result};

/// Most bootstrap resamples: each costs a pass over the rows, and 1e4 already pins a 95 %
/// percentile interval's ends to a few parts in a thousand.
pub const MAX_BOOTSTRAP: usize = 10_000;

/// The `[uncertainty]` section: distributions of problem keys and how many samples to draw.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UncertaintySpec {
    /// Samples of the distribution (rows of the Saltelli matrix A), each dropped under every
    /// scenario: the failure probabilities and force quantiles are over these. Powers of two
    /// keep the Sobol points balanced.
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Rows of A and B the Sobol indices use (the first ones of each): `(inputs + 1)` times
    /// this many samples more are dropped for them; 0 leaves the indices out. Default
    /// `samples`.
    pub sensitivity_samples: Option<usize>,
    /// Seed of the Owen scrambling (and of the bootstrap).
    #[serde(default = "default_seed")]
    pub seed: u32,
    /// Bootstrap resamples behind the Sobol indices' intervals.
    #[serde(default = "default_bootstrap")]
    pub bootstrap: usize,
    /// With it, `optimize` (and so `report`) is reliability-based: a design is feasible only
    /// if the upper end of the 95 % interval of P(any failure) is at most this, and the
    /// objective is its P95 peak force. Every design is dropped at the same samples.
    pub max_failure_probability: Option<f64>,
    /// Problem key -> its distribution, e.g.
    /// `"contact.friction_dynamic" = { distribution = "uniform", min = 0.15, max = 0.25 }`.
    #[serde(default)]
    pub vary: BTreeMap<String, Distribution>,
}

fn default_samples() -> usize {
    256
}

fn default_seed() -> u32 {
    1
}

fn default_bootstrap() -> usize {
    1000
}

/// A study's `[uncertainty]` around one design, validated: what to draw and where to drop it.
#[derive(Debug, Clone)]
pub struct Uncertainty {
    /// The section, `samples` as asked for (the option wins over the file).
    pub spec: UncertaintySpec,
    /// The design the samples are dropped at, by key.
    pub design: Vec<(String, f64)>,
    /// The scenario points every sample is dropped under (see [`uncertainty_scenarios`]).
    pub scenarios: Vec<Scenario>,
    /// Their weights, summing to 1.
    pub weights: Vec<f64>,
    /// How a sample's drops combine (the study's aggregate).
    pub aggregate: Aggregate,
}

/// The scenario points each sample is dropped under: the study's scenarios with every key the
/// `[uncertainty]` section draws taken out (the drawn value overrides that axis), the points
/// that become the same merged and their weights added. A sample's result is then the study's
/// aggregate over these points, exactly as for a design's scenarios.
///
/// This is the one place that says how `[scenarios]` and `[uncertainty]` combine.
pub fn uncertainty_scenarios(study: &Study, drawn: &[&str]) -> (Vec<Scenario>, Vec<f64>) {
    let mut points: Vec<Scenario> = Vec::new();
    let mut weights: Vec<f64> = Vec::new();
    for (scenario, weight) in study.scenarios.iter().zip(&study.weights) {
        let overrides: Vec<(String, f64)> = scenario
            .overrides
            .iter()
            .filter(|(key, _)| !drawn.contains(&key.as_str()))
            .cloned()
            .collect();
        match points.iter().position(|p| p.overrides == overrides) {
            Some(i) => weights[i] += weight,
            None => {
                points.push(if overrides.is_empty() {
                    Scenario::nominal()
                } else if overrides == scenario.overrides {
                    // Nothing drawn out of it: it keeps its own label.
                    scenario.clone()
                } else {
                    Scenario {
                        label: label(&overrides, &[]),
                        overrides,
                    }
                });
                weights.push(*weight);
            }
        }
    }
    (points, weights)
}

impl Uncertainty {
    /// Reads and checks the study's `[uncertainty]` around `design` (values by key); `samples`
    /// (with the option's name) replaces the file's count.
    pub fn new(
        study: &Study,
        design: &[(String, f64)],
        samples: Option<(usize, &str)>,
    ) -> Result<Uncertainty> {
        let doc = &study.doc;
        if doc.table().get("uncertainty").is_none() {
            return Err(Error::invalid(
                doc.origin(),
                "uncertainty",
                "(missing)",
                "an [uncertainty] section with [uncertainty.vary] distributions, e.g. \
                 \"contact.friction_dynamic\" = { distribution = \"uniform\", min = 0.15, \
                 max = 0.25 }",
            ));
        }
        let mut spec: UncertaintySpec = doc.deserialize_part("uncertainty")?;
        let mut samples_origin = doc.origin_of("uncertainty.samples");
        if let Some((n, option)) = samples {
            spec.samples = n;
            samples_origin = option.to_string();
            // Fewer samples asked for on the command line take the indices' rows down too.
            spec.sensitivity_samples = spec.sensitivity_samples.map(|ns| ns.min(n));
        }
        // A machine drops at one speed and phase, not at the worst of a range: a continuous
        // scenario range the section does not draw is drawn uniformly over the range, so a
        // probability is that of one drop anywhere in the operating range.
        for axis in &study.ranges {
            spec.vary
                .entry(axis.key.clone())
                .or_insert(Distribution::Uniform {
                    min: axis.min,
                    max: axis.max,
                });
        }
        let keys: Vec<&str> = spec.vary.keys().map(String::as_str).collect();
        let (scenarios, weights) = uncertainty_scenarios(study, &keys);
        let uncertainty = Uncertainty {
            design: design.to_vec(),
            scenarios,
            weights,
            aggregate: study.aggregate,
            spec,
        };
        uncertainty.check_counts(study, &samples_origin)?;
        uncertainty.check_keys(study)?;
        uncertainty.check_corners(study)?;
        Ok(uncertainty)
    }

    fn check_counts(&self, study: &Study, samples_origin: &str) -> Result<()> {
        let doc = &study.doc;
        let spec = &self.spec;
        if spec.vary.is_empty() {
            return Err(doc.invalid("uncertainty.vary", "at least one key with its distribution"));
        }
        if spec.vary.len() > MAX_INPUTS {
            return Err(Error::invalid(
                doc.origin(),
                "uncertainty.vary",
                format!("{} keys", spec.vary.len()),
                format!("at most {MAX_INPUTS} keys (the Sobol sequence has 256 dimensions)"),
            ));
        }
        if !(2..=MAX_POINTS).contains(&spec.samples) {
            return Err(Error::invalid(
                samples_origin,
                "uncertainty.samples",
                spec.samples,
                format!("from 2 to {MAX_POINTS} samples (the scrambled Sobol sequence's length)"),
            ));
        }
        let sensitivity = self.sensitivity_samples();
        if sensitivity == 1 || sensitivity > spec.samples {
            return Err(Error::invalid(
                doc.origin_of("uncertainty.sensitivity_samples"),
                "uncertainty.sensitivity_samples",
                sensitivity,
                format!(
                    "0 (no Sobol indices) or from 2 to samples ({}): the indices use the \
                     first rows of the samples",
                    spec.samples
                ),
            ));
        }
        if let Some(p) = spec.max_failure_probability {
            // With no failure at all the bound is 1 - 0.025^(1/n): it must be able to pass.
            let best = clopper_pearson(0, spec.samples).ci_high;
            let refuse = |allowed: String| {
                Error::invalid(
                    doc.origin_of("uncertainty.max_failure_probability"),
                    "uncertainty.max_failure_probability",
                    compact_number(p),
                    allowed,
                )
            };
            if !(p > 0.0 && p < 1.0) {
                return Err(refuse(
                    "a probability above 0 and below 1 (0.01 is one drop in a hundred)".into(),
                ));
            }
            if best > p {
                return Err(refuse(format!(
                    "a probability that {} samples can show: with no failure at all the 95 % \
                     upper bound is {}, so ask for at least {} samples",
                    spec.samples,
                    compact_number(best),
                    (0.025f64.ln() / (1.0 - p).ln()).ceil()
                )));
            }
        }
        if spec.bootstrap > MAX_BOOTSTRAP {
            return Err(doc.invalid(
                "uncertainty.bootstrap",
                format!("at most {MAX_BOOTSTRAP} resamples"),
            ));
        }
        let drops = self.points().checked_mul(self.scenarios.len());
        if drops.is_none_or(|n| n > MAX_CASES) {
            return Err(Error::invalid(
                samples_origin,
                "uncertainty.samples",
                spec.samples,
                format!(
                    "at most {MAX_CASES} drops: {} samples (with the indices' extra rows) x {} \
                     scenario points asks for more",
                    self.points(),
                    self.scenarios.len()
                ),
            ));
        }
        Ok(())
    }

    fn check_keys(&self, study: &Study) -> Result<()> {
        let doc = &study.doc;
        for (key, distribution) in &self.spec.vary {
            let field = format!("uncertainty.vary.{key}");
            let origin = doc.origin_of(&field);
            let text = distribution_text(distribution);
            let bad = |allowed: String| Error::invalid(&origin, &field, &text, allowed);
            if !is_machine_key(key) {
                return Err(bad(format!(
                    "a numeric key of the machine or the run (in {}): `{key}` changes no drop",
                    MACHINE_SECTIONS.join(", ")
                )));
            }
            if let Some(why) = ignored_by(&study.base, key) {
                return Err(bad(why.into()));
            }
            if let Some(i) = study.design.variable.iter().position(|v| &v.key == key) {
                return Err(bad(format!(
                    "a key that is not a design variable: design.variable[{i}] sets `{key}`, \
                     and the uncertainty study runs one design; give the design's tolerance \
                     there instead"
                )));
            }
            if let Some((_, option)) = doc.overridden().find(|(k, _)| k == key) {
                return Err(Error::invalid(
                    option,
                    key,
                    doc.value_text(key),
                    format!(
                        "a key that [uncertainty] does not draw: {field} sets `{key}` for \
                         every sample, so this value would be ignored"
                    ),
                ));
            }
            if let Some((parameter, value, allowed)) = distribution.check() {
                return Err(Error::invalid(
                    &origin,
                    format!("{field}.{parameter}"),
                    value,
                    allowed,
                ));
            }
            study
                .doc
                .check_continuous(&field, key, key, "a distribution")?;
            // An unknown key or a median the problem refuses, in the problem's own words.
            study.check_key(&field, key, distribution.median())?;
            if let Distribution::Lognormal { median, .. } = distribution {
                if study.check_key(&field, key, -median).is_ok() {
                    return Err(bad(format!(
                        "a distribution that can take the key's negative values too: \
                         `{key}` = {} is a valid problem, but a lognormal draws only \
                         positive values; use uniform, normal or truncated_normal",
                        compact_number(-median)
                    )));
                }
            }
            let (low, high) = distribution.reach();
            for end in [low, high] {
                study.check_key(&field, key, end).map_err(|e| match e {
                    Error::Invalid {
                        origin, allowed, ..
                    } => Error::Invalid {
                        origin,
                        key: field.clone(),
                        value: text.clone(),
                        allowed: format!(
                            "a distribution whose samples are valid values: it reaches {}, \
                             where {allowed}; narrow it or use truncated_normal",
                            compact_number(end)
                        ),
                    },
                    other => other,
                })?;
            }
        }
        Ok(())
    }

    /// Checks the corners of the box the samples span, at the design, under every scenario
    /// point: the problem's cross-key rules compare keys monotonically, so valid corners bound
    /// every sample.
    fn check_corners(&self, study: &Study) -> Result<()> {
        let reach: Vec<(String, f64, f64)> = self
            .spec
            .vary
            .iter()
            .map(|(key, d)| {
                let (low, high) = d.reach();
                (key.clone(), low, high)
            })
            .collect();
        study.check_box_corners(
            &reach,
            &self.design,
            &self.scenarios,
            "uncertainty",
            "[uncertainty] distributions",
        )
    }
}

/// A value as it reads in the file, for messages.
fn distribution_text(d: &Distribution) -> String {
    toml::Value::try_from(d)
        .map(|v| match v {
            toml::Value::Table(t) => {
                let fields: Vec<String> = t.iter().map(|(k, v)| format!("{k} = {v}")).collect();
                format!("{{ {} }}", fields.join(", "))
            }
            other => other.to_string(),
        })
        .unwrap_or_else(|_| format!("{d:?}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::ProblemDoc;

    /// The paper's own study: its two speeds, the drop phase fixed at 0.
    fn paper() -> Study {
        study("problems/paper-sweep.toml")
    }

    fn study(file: &str) -> Study {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
        Study::from_doc(ProblemDoc::load(&path).unwrap()).unwrap()
    }

    #[test]
    fn a_range_the_section_does_not_draw_is_drawn_uniformly() {
        // paper.toml drops anywhere in 10000-30000 rpm; its [uncertainty] draws the friction,
        // the unbalance and the drop phase, not the speed.
        let robust = study("problems/paper.toml");
        let u = Uncertainty::new(&robust, &[], None).unwrap();
        assert_eq!(
            u.spec.vary.get("rotor.speed_rpm"),
            Some(&Distribution::Uniform {
                min: 10000.0,
                max: 30000.0
            })
        );
        // The section's own distribution of the drop phase wins over the range's.
        let written: UncertaintySpec = robust.doc.deserialize_part("uncertainty").unwrap();
        assert_eq!(
            u.spec.vary.get("amb.drop_phase_deg"),
            written.vary.get("amb.drop_phase_deg")
        );
        assert_eq!(u.scenarios, [Scenario::nominal()]);
    }

    #[test]
    fn a_drawn_key_replaces_its_scenario_axis_and_the_rest_stay() {
        let study = paper();
        let (kept, weights) = uncertainty_scenarios(&study, &["contact.friction_dynamic"]);
        assert_eq!(kept, study.scenarios);
        assert_eq!(weights, [0.5, 0.5]);
        // Drawing the speed and the phase leaves one point, which carries the whole weight.
        let (merged, weights) =
            uncertainty_scenarios(&study, &["rotor.speed_rpm", "amb.drop_phase_deg"]);
        assert_eq!(merged, [Scenario::nominal()]);
        assert_eq!(weights, [1.0]);
    }

    #[test]
    fn every_design_is_dropped_at_the_same_samples() {
        let study = paper();
        let soft = [("buffer.stiffness_n_per_m".to_string(), 2e5)];
        let stiff = [("buffer.stiffness_n_per_m".to_string(), 2e6)];
        let values = |u: &Uncertainty| -> Vec<Vec<(String, f64)>> {
            u.cases().into_iter().map(|c| c.values).collect()
        };
        let a = Uncertainty::new(&study, &soft, None).unwrap();
        let b = Uncertainty::new(&study, &stiff, None).unwrap();
        assert_eq!(values(&a), values(&b));
        // The samples proper do not depend on how many rows the indices take either.
        let mut no_indices = a.clone();
        no_indices.spec.sensitivity_samples = Some(0);
        let n = a.spec.samples * a.scenarios.len();
        assert_eq!(values(&no_indices)[..], values(&a)[..n]);
    }

    #[test]
    fn samples_follow_their_distributions() {
        let study = paper();
        let u = Uncertainty::new(&study, &[], None).unwrap();
        let phases: Vec<f64> = (0..u.spec.samples).map(|p| u.values(p)[0].1).collect();
        assert_eq!(u.values(0)[0].0, "amb.drop_phase_deg");
        // 256 scrambled Sobol points put one phase in each 360/256 degree slab.
        let mut slabs = vec![0; 256];
        for phase in &phases {
            slabs[(phase / 360.0 * 256.0) as usize] += 1;
        }
        assert!(slabs.iter().all(|&n| n == 1));
    }
}
