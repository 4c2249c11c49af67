//! The robustness analysis of a recommendation: the nominal optimum (the same study with no
//! tolerance and no range) beside the robust one, both evaluated robustly, and their peak
//! force and margins against the drop speed, densely.

use std::collections::BTreeMap;

use rayon::prelude::*;

use crate::progress::Observer;
use crate::study::evaluate::DesignEvaluation;
use crate::study::optimise::{optimise_options, optimize, Challenger, OptimiseReport};
use crate::study::robust::cases::Quantity;
use crate::study::robust::range::{coarse_grid, RangeAxis, SPEED_KEY};
use crate::study::Study;
use crate::Result;

/// Fewest speeds of a dense curve: over the bundled 10000-30000 rpm some 20 to the
/// oscillation period of the peak force (about 7000 rpm).
pub const DENSE_SPEEDS: usize = 57;

/// The speeds of a dense curve over `axis`: every coarse sample of the robust evaluation, and
/// between each two the same number of evenly spaced ones, as few as give at least
/// [`DENSE_SPEEDS`] in all (57 over the bundled 15 samples: three between each two). The
/// coarse samples' drops at the box centre are then the robust evaluation's, read from the
/// drop cache, and the curve passes through the samples the design check judged.
pub fn dense_speeds(axis: &RangeAxis) -> Vec<f64> {
    let coarse = axis.coarse();
    let parts = (DENSE_SPEEDS - 1).div_ceil(coarse.len().saturating_sub(1).max(1));
    let mut speeds: Vec<f64> = coarse
        .windows(2)
        .flat_map(|w| (0..parts).map(move |m| w[0] + (w[1] - w[0]) * m as f64 / parts as f64))
        .collect();
    speeds.extend(coarse.last());
    speeds
}

/// One design's worst peak force and margins at each of its [`dense_speeds`], each the worst
/// over the coarse samples of the other ranges, at the design as given.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedCurve {
    /// The design's name.
    pub label: String,
    /// The speeds (rpm).
    pub speeds_rpm: Vec<f64>,
    /// The worst peak CB contact force at each speed (N); NaN where a drop failed.
    pub peak_n: Vec<f64>,
    /// Each refined constraint's smallest margin at each speed; NaN where a drop failed.
    pub margins: BTreeMap<String, Vec<f64>>,
}

/// The recommendation against the nominal optimum.
#[derive(Debug, Clone)]
pub struct Robustness {
    /// The optimisation of the nominal twin ([`Study::nominal`]).
    pub nominal: OptimiseReport,
    /// The nominal optimum evaluated robustly.
    pub nominal_robust: DesignEvaluation,
    /// The recommendation evaluated robustly.
    pub recommended_robust: DesignEvaluation,
    /// Dense speed curves of the recommendation and of the nominal optimum, one curve when
    /// they are the same design (empty without a speed range).
    pub curves: Vec<SpeedCurve>,
    /// The optimisation's trial of the nominal optimum against its own search.
    pub challenger: Option<Challenger>,
}

impl Robustness {
    /// The nominal optimum is the recommendation.
    pub fn nominal_recommended(&self) -> bool {
        self.nominal_robust.design == self.recommended_robust.design
    }
}

/// The robustness analysis of the recommendation `optimum` of a robust `study`; `None` for a
/// study that is not robust.
pub fn robustness(
    study: &Study,
    optimum: &OptimiseReport,
    observer: &dyn Observer,
) -> Result<Option<Robustness>> {
    if !study.is_robust() {
        return Ok(None);
    }
    let recommended = &study.design.values_of(&optimum.best);
    // The nominal twin's optimisation (one design at a time in its local search) runs beside
    // the recommendation's own drops. Each design's speed curve follows its evaluation, whose
    // drops at the curve's speeds it then reads from the drop cache.
    let (nominal, (recommended_robust, recommended_curve)) = rayon::join(
        || -> Result<_> {
            let twin = study.nominal();
            let nominal = optimize(&twin, &optimise_options(&twin)?, None, observer)?;
            let design = study.design.values_of(&nominal.best);
            let robust = study.evaluate(&design);
            let curve = if design == *recommended {
                None
            } else {
                speed_curve(study, "nominal optimum", &design)
            };
            Ok((nominal, robust, curve))
        },
        || {
            let robust = study.evaluate(recommended);
            (
                robust,
                speed_curve(study, "robust recommendation", recommended),
            )
        },
    );
    let (nominal, nominal_robust, nominal_curve) = nominal?;
    let curves = [recommended_curve, nominal_curve]
        .into_iter()
        .flatten()
        .collect();
    Ok(Some(Robustness {
        nominal,
        nominal_robust,
        recommended_robust,
        curves,
        challenger: optimum.challenger.clone(),
    }))
}

/// The dense speed curve of `design`, or `None` when `study` has no speed range.
pub fn speed_curve(study: &Study, label: &str, design: &[(String, f64)]) -> Option<SpeedCurve> {
    let axis = study.ranges.iter().position(|a| a.key == SPEED_KEY)?;
    let speeds = dense_speeds(&study.ranges[axis]);
    let others: Vec<_> = study
        .ranges
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != axis)
        .map(|(_, a)| a.clone())
        .collect();
    let rest = coarse_grid(&others);
    let points: Vec<(usize, usize, Vec<f64>)> = (0..study.scenarios.len())
        .flat_map(|s| {
            let rest = &rest;
            speeds.iter().enumerate().flat_map(move |(k, v)| {
                rest.iter().map(move |r| {
                    let mut p = r.clone();
                    p.insert(axis, *v);
                    (s, k, p)
                })
            })
        })
        .collect();
    let results: Vec<(usize, _)> = points
        .par_iter()
        .map(|(s, k, p)| {
            let scenario = study.range_scenario(&study.scenarios[*s], p);
            (*k, study.cached_run(design, &scenario))
        })
        .collect();
    let worst = |q: Quantity| -> Vec<f64> {
        (0..speeds.len())
            .map(|k| {
                results
                    .iter()
                    .filter(|(i, _)| *i == k)
                    .map(|(_, r)| q.badness(r))
                    .fold(f64::NEG_INFINITY, f64::max)
            })
            .map(|b| if b.is_finite() { b } else { f64::NAN })
            .collect()
    };
    let peak_n = (0..speeds.len())
        .map(|k| {
            results
                .iter()
                .filter(|(i, _)| *i == k)
                .map(|(_, r)| {
                    r.metrics
                        .as_ref()
                        .map_or(f64::NAN, |m| m.peak_contact_force_n)
                })
                .fold(f64::NEG_INFINITY, |a, b| {
                    if b.is_nan() || a.is_nan() {
                        f64::NAN
                    } else {
                        a.max(b)
                    }
                })
        })
        .collect();
    let margins = study
        .quantities()
        .into_iter()
        .filter_map(|q| match q {
            Quantity::Margin(name) => {
                Some((name.to_string(), worst(q).iter().map(|b| -b).collect()))
            }
            Quantity::Force => None,
        })
        .collect();
    Some(SpeedCurve {
        label: label.to_string(),
        speeds_rpm: speeds,
        peak_n,
        margins,
    })
}
