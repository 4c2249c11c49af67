//! Continuous scenario ranges: a `[scenarios.vary]` key given as `{ min, max }` instead of a
//! list, sampled coarsely at a spacing derived from the physics, and the worst over the range
//! found by refining around the worst sample (docs/robustness.md).

use serde::de::{Deserializer, Error as _};
use serde::Deserialize;

use std::collections::BTreeMap;

use crate::problem::{compact_number, is_machine_key, Problem, ProblemDoc, MACHINE_SECTIONS};
use crate::{Error, Result};

/// Coarse samples per oscillation period of the quantity sampled: at least four, so that the
/// worst sample lies within one spacing of the true worst and its two neighbours bracket it.
pub const SAMPLES_PER_PERIOD: usize = 4;

/// Coarse samples of a range whose key has no known oscillation (a friction coefficient, a
/// mass): its ends, its middle and the quarter points.
pub const DEFAULT_SAMPLES: usize = 5;

/// Most coarse samples one range may ask for (`samples`).
pub const MAX_RANGE_SAMPLES: usize = 1000;

/// Golden-section refinement stops when its bracket is this fraction of the coarse spacing:
/// with four samples to a period, 1/80 of a period, where a sinusoid's top is 0.3 % of its
/// amplitude below the peak at worst.
pub const REFINE_TOLERANCE: f64 = 0.05;

/// Refinement passes over the range axes at most (coordinate by coordinate).
pub const REFINE_PASSES: usize = 2;

/// The key of the drop speed, whose spacing follows from the unbalance phase at impact.
pub const SPEED_KEY: &str = crate::problem::keys::ROTOR_SPEED;

/// One `[scenarios.vary]` entry: a list of values, or a continuous range.
#[derive(Debug, Clone, PartialEq)]
pub enum Varied {
    /// The values, as today: combined with the other lists by `combine`.
    List(Vec<f64>),
    /// A continuous range, sampled and refined.
    Range(RangeSpec),
}

/// A continuous range of a problem key, e.g. `"rotor.speed_rpm" = { min = 10000, max = 30000 }`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RangeSpec {
    /// Lowest value, in the key's unit.
    pub min: f64,
    /// Highest value, in the key's unit.
    pub max: f64,
    /// The key is an angle over one whole turn: `max` is `min` again (default true for a key
    /// ending in `_deg` whose range spans exactly 360).
    pub periodic: Option<bool>,
    /// Coarse samples (default from the physics, see [`min_samples`]); never fewer than the
    /// physics asks.
    pub samples: Option<usize>,
}

impl<'de> Deserialize<'de> for Varied {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let value = toml::Value::deserialize(deserializer)?;
        let allowed = "a list of values, e.g. [20000, 30000], or a range { min = 10000, \
                       max = 30000 } with optional periodic = true|false and samples = N";
        match value {
            toml::Value::Array(items) => items
                .into_iter()
                .map(|v| match v {
                    toml::Value::Float(x) => Ok(x),
                    toml::Value::Integer(i) => Ok(i as f64),
                    other => Err(D::Error::custom(format!(
                        "list entry {other} is not a number; expected {allowed}"
                    ))),
                })
                .collect::<Result<Vec<f64>, D::Error>>()
                .map(Varied::List),
            toml::Value::Table(t) => RangeSpec::deserialize(toml::Value::Table(t))
                .map(Varied::Range)
                .map_err(|e| D::Error::custom(format!("{}; expected {allowed}", e.message()))),
            other => Err(D::Error::custom(format!(
                "{other} is neither; expected {allowed}"
            ))),
        }
    }
}

impl Varied {
    /// The entry as written, compact, for messages.
    pub fn text(&self) -> String {
        match self {
            Varied::List(values) => list_text(values),
            Varied::Range(r) => format!(
                "{{ min = {}, max = {} }}",
                compact_number(r.min),
                compact_number(r.max)
            ),
        }
    }
}

/// A validated range: its key, its ends, whether it wraps, and its coarse samples.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeAxis {
    /// The problem key.
    pub key: String,
    /// Lowest value, in the key's unit.
    pub min: f64,
    /// Highest value, in the key's unit.
    pub max: f64,
    /// `max` is `min` again: samples and refinement wrap around.
    pub periodic: bool,
    /// Coarse samples.
    pub samples: usize,
}

impl RangeAxis {
    /// The coarse sample spacing, in the key's unit.
    pub fn spacing(&self) -> f64 {
        let span = self.max - self.min;
        if self.periodic {
            span / self.samples as f64
        } else {
            span / (self.samples - 1) as f64
        }
    }

    /// The coarse samples, evenly spaced; both ends for an open range, the start only for a
    /// periodic one (its end is the start again).
    pub fn coarse(&self) -> Vec<f64> {
        let h = self.spacing();
        (0..self.samples)
            .map(|i| {
                if !self.periodic && i + 1 == self.samples {
                    self.max
                } else {
                    self.min + h * i as f64
                }
            })
            .collect()
    }

    /// `x` brought into the range: wrapped when periodic, clamped otherwise.
    fn fold(&self, x: f64) -> f64 {
        if self.periodic {
            self.min + (x - self.min).rem_euclid(self.max - self.min)
        } else {
            x.clamp(self.min, self.max)
        }
    }
}

/// Whether a range of `key` over `[min, max]` wraps by default: an angle over one whole turn.
pub fn periodic_by_default(key: &str, min: f64, max: f64) -> bool {
    key.ends_with("_deg") && max - min == 360.0
}

/// The time (s) by which the first impact's peak has come, an upper bound: free fall from
/// the levitated centre through both clearances (sleeve to race `c`, rotor to sleeve `s`),
/// then the first-impact window in which the metrics look for that peak.
///
/// The unbalance turns by `omega * t` in that time, so the peak force and every margin
/// oscillate with the drop speed with a period of at least `60 / t` rpm (about 7000 rpm
/// measured on the bundled problem, against 5900 from this bound).
pub fn impact_time_bound_s(problem: &Problem) -> f64 {
    let fall = problem.sleeve.race_clearance_m + problem.buffer.rotor_clearance_m;
    (2.0 * fall / problem.model.gravity_m_per_s2).sqrt() + problem.metrics.first_impact_window_s
}

/// The fewest coarse samples the physics asks of a range of `key` over `[min, max]`:
/// [`SAMPLES_PER_PERIOD`] per turn of a periodic range; for the drop speed,
/// [`SAMPLES_PER_PERIOD`] per period of the unbalance phase at impact
/// ([`impact_time_bound_s`]), ends included; [`DEFAULT_SAMPLES`] otherwise.
pub fn min_samples(key: &str, min: f64, max: f64, periodic: bool, problem: &Problem) -> usize {
    if periodic {
        return SAMPLES_PER_PERIOD;
    }
    if key == SPEED_KEY {
        let period_rpm = 60.0 / impact_time_bound_s(problem);
        let spacing = period_rpm / SAMPLES_PER_PERIOD as f64;
        let intervals = ((max - min) / spacing).ceil().max(1.0);
        return (intervals as usize + 1).max(2);
    }
    DEFAULT_SAMPLES
}

/// A list of values as written, compact, for messages.
pub(in crate::study) fn list_text(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|v| compact_number(*v)).collect();
    format!("[{}]", items.join(", "))
}

/// The ranges of `vary` (`[scenarios.vary]`), validated alone and against the problem `base`
/// of `doc`: a machine key, finite ends with `min < max`, both ends valid values of the key,
/// `samples` no fewer than the physics asks and at most [`MAX_RANGE_SAMPLES`], and every
/// coarse sample of every range together with the `listed` scenarios at most `limit`.
pub(in crate::study) fn axes(
    doc: &ProblemDoc,
    vary: &BTreeMap<String, Varied>,
    base: &Problem,
    listed: usize,
    limit: usize,
) -> Result<Vec<RangeAxis>> {
    let mut axes = Vec::new();
    for (key, varied) in vary {
        let Varied::Range(range) = varied else {
            continue;
        };
        let field = format!("scenarios.vary.{key}");
        let origin = doc.origin_of(&field);
        let bad = |what: &str, value: String, allowed: String| {
            Error::invalid(&origin, format!("{field}{what}"), value, allowed)
        };
        if !is_machine_key(key) {
            return Err(bad(
                "",
                varied.text(),
                format!(
                    "a numeric key of the machine or the run (in {}): `{key}` changes no drop",
                    MACHINE_SECTIONS.join(", ")
                ),
            ));
        }
        doc.check_continuous(&field, &varied.text(), key, "a range")?;
        if !range.min.is_finite() || !range.max.is_finite() || range.min >= range.max {
            // The end that is not a number is the one to name; ends in the wrong order, `min`.
            let end = if range.min.is_finite() && !range.max.is_finite() {
                ".max"
            } else {
                ".min"
            };
            return Err(bad(
                end,
                format!(
                    "{} (max {})",
                    compact_number(range.min),
                    compact_number(range.max)
                ),
                "finite ends with min < max, in the key's unit".into(),
            ));
        }
        for end in [range.min, range.max] {
            let mut at = doc.clone();
            at.set_f64(key, end, &format!("{origin} ({field})"))
                .and_then(|()| at.resolve())
                .map_err(|e| doc.key_at_fault(e, &field, key))?;
        }
        let one_turn = periodic_by_default(key, range.min, range.max);
        if range.periodic == Some(true) && !one_turn {
            return Err(bad(
                ".periodic",
                "true".into(),
                format!(
                    "true only for an angle (a `_deg` key) over one whole turn (max - min = \
                     360): a periodic range wraps its end onto its start, which `{key}` over \
                     [{}, {}] does not repeat; leave it out",
                    compact_number(range.min),
                    compact_number(range.max)
                ),
            ));
        }
        let periodic = range.periodic.unwrap_or(one_turn);
        let least = min_samples(key, range.min, range.max, periodic, base);
        let samples = range.samples.unwrap_or(least);
        if samples < least || samples > MAX_RANGE_SAMPLES {
            let why = if key == SPEED_KEY && !periodic {
                format!(
                    "{SAMPLES_PER_PERIOD} per {:.0} rpm, the shortest period of the unbalance \
                     phase at impact (first-impact peak by {:.2} ms)",
                    60.0 / impact_time_bound_s(base),
                    impact_time_bound_s(base) * 1e3
                )
            } else if periodic {
                format!("{SAMPLES_PER_PERIOD} per period")
            } else {
                format!("{DEFAULT_SAMPLES} for a key with no known oscillation")
            };
            return Err(bad(
                ".samples",
                samples.to_string(),
                format!(
                    "from {least} to {MAX_RANGE_SAMPLES} coarse samples: the sampling needs at \
                     least {why}"
                ),
            ));
        }
        axes.push(RangeAxis {
            key: key.clone(),
            min: range.min,
            max: range.max,
            periodic,
            samples,
        });
    }
    let count = axes
        .iter()
        .try_fold(listed, |n, a| n.checked_mul(a.samples));
    if count.is_none_or(|n| n > limit) {
        let sizes: Vec<String> = axes.iter().map(|a| a.samples.to_string()).collect();
        return Err(Error::invalid(
            doc.origin(),
            "scenarios.vary",
            format!(
                "{listed} listed scenarios x {} range samples",
                sizes.join(" x ")
            ),
            format!("at most {limit} scenario points in all: narrow or drop a range"),
        ));
    }
    Ok(axes)
}

/// Every coarse sample of `axes`: their product, the first axis slowest, each sample one
/// value per axis.
pub fn coarse_grid(axes: &[RangeAxis]) -> Vec<Vec<f64>> {
    axes.iter().fold(vec![Vec::new()], |acc, axis| {
        let values = axis.coarse();
        acc.iter()
            .flat_map(|prefix| {
                values.iter().map(move |v| {
                    let mut next = prefix.clone();
                    next.push(*v);
                    next
                })
            })
            .collect()
    })
}

/// The largest value of `f` near `start` (a coarse sample whose value is `start_value`):
/// along each axis in turn, the two neighbouring samples bracket the peak and a golden-section
/// search narrows it to [`REFINE_TOLERANCE`] of the spacing; the passes repeat (at most
/// [`REFINE_PASSES`]) while one still gains. Returns the point and its value; never worse than
/// the start.
///
/// With at least [`SAMPLES_PER_PERIOD`] samples per period, the worst sample lies within one
/// spacing of the worst value, so the bracket holds it and the function is single-peaked there.
pub fn refine(
    axes: &[RangeAxis],
    start: &[f64],
    start_value: f64,
    mut f: impl FnMut(&[f64]) -> f64,
) -> (Vec<f64>, f64) {
    const INVERSE_PHI: f64 = 0.618_033_988_749_894_9;
    let mut best = (start.to_vec(), start_value);
    for _ in 0..REFINE_PASSES {
        let pass_start = best.1;
        for (i, axis) in axes.iter().enumerate() {
            let h = axis.spacing();
            let centre = best.0[i];
            // An open range's bracket stops at its ends; a periodic one wraps.
            let (mut a, mut b) = if axis.periodic {
                (centre - h, centre + h)
            } else {
                ((centre - h).max(axis.min), (centre + h).min(axis.max))
            };
            let eval = |x: f64, f: &mut dyn FnMut(&[f64]) -> f64| {
                let mut point = best.0.clone();
                point[i] = axis.fold(x);
                let value = f(&point);
                (point, value)
            };
            let mut c = b - INVERSE_PHI * (b - a);
            let mut d = a + INVERSE_PHI * (b - a);
            let mut fc = eval(c, &mut f);
            let mut fd = eval(d, &mut f);
            while b - a > REFINE_TOLERANCE * h {
                if fc.1 >= fd.1 {
                    b = d;
                    d = c;
                    fd = fc;
                    c = b - INVERSE_PHI * (b - a);
                    fc = eval(c, &mut f);
                } else {
                    a = c;
                    c = d;
                    fc = fd;
                    d = a + INVERSE_PHI * (b - a);
                    fd = eval(d, &mut f);
                }
            }
            for candidate in [fc, fd] {
                if candidate.1 > best.1 {
                    best = candidate;
                }
            }
        }
        if best.1 <= pass_start || axes.len() == 1 {
            break;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(min: f64, max: f64, periodic: bool, samples: usize) -> RangeAxis {
        RangeAxis {
            key: "x".into(),
            min,
            max,
            periodic,
            samples,
        }
    }

    /// The worst of `f` over `axes`: the worst coarse sample, refined.
    fn worst(axes: &[RangeAxis], f: impl Fn(&[f64]) -> f64) -> (Vec<f64>, f64, usize) {
        let grid = coarse_grid(axes);
        let (start, value) =
            grid.iter()
                .map(|p| (p.clone(), f(p)))
                .fold(
                    (vec![], f64::NEG_INFINITY),
                    |a, b| if b.1 > a.1 { b } else { a },
                );
        let mut calls = grid.len();
        let (point, value) = refine(axes, &start, value, |p| {
            calls += 1;
            f(p)
        });
        (point, value, calls)
    }

    fn dense_max(min: f64, max: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
        (0..n)
            .map(|i| f(min + (max - min) * i as f64 / (n - 1) as f64))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    #[test]
    fn a_narrow_peak_between_samples_is_found_within_a_percent_of_a_dense_scan() {
        // An oscillation of period 7000 (the speed's) with a narrow spike of width 300 on top,
        // placed midway between two coarse samples where the samples see only its skirt.
        let period = 7000.0;
        let spike_at = 10_000.0 + 1.5 * period / 4.0 + 2.0 * period;
        let f = |x: f64| {
            let wave = 300.0 + 100.0 * (2.0 * std::f64::consts::PI * x / period).sin();
            wave + 250.0 * (-((x - spike_at) / 300.0).powi(2)).exp()
        };
        let samples = 1 + (20_000.0 / (period / SAMPLES_PER_PERIOD as f64)).ceil() as usize;
        let axes = [axis(10_000.0, 30_000.0, false, samples)];
        let (point, found, calls) = worst(&axes, |p| f(p[0]));
        let dense = dense_max(10_000.0, 30_000.0, 201, f);
        assert!(
            (found - dense).abs() <= 0.01 * dense || found > dense,
            "found {found} at {point:?}, dense {dense}"
        );
        // Refinement comes close to the spike's own top (550 + the wave there).
        assert!(
            (point[0] - spike_at).abs() < 60.0,
            "{point:?} vs {spike_at}"
        );
        assert!(calls < 40, "{calls} evaluations");
    }

    #[test]
    fn a_periodic_range_wraps_so_a_peak_at_its_seam_is_found() {
        // Peak at 355 degrees: its bracket crosses 360 back to 0.
        let f = |x: f64| {
            let d = (x - 355.0 + 180.0).rem_euclid(360.0) - 180.0;
            (-(d / 40.0).powi(2)).exp()
        };
        let axes = [axis(0.0, 360.0, true, SAMPLES_PER_PERIOD)];
        let (point, found, _) = worst(&axes, |p| f(p[0]));
        assert!((point[0] - 355.0).abs() < 2.0, "{point:?}");
        assert!(found > 0.999, "{found}");
        assert_eq!(axes[0].coarse(), vec![0.0, 90.0, 180.0, 270.0]);
    }

    #[test]
    fn two_axes_are_refined_in_turn_to_a_peak_off_every_sample() {
        let f = |p: &[f64]| {
            let dx = (p[0] - 17_300.0) / 2000.0;
            let d = (p[1] - 130.0 + 180.0).rem_euclid(360.0) - 180.0;
            -(dx * dx) - (d / 50.0).powi(2)
        };
        let axes = [
            axis(10_000.0, 30_000.0, false, 15),
            axis(0.0, 360.0, true, 4),
        ];
        let (point, found, _) = worst(&axes, f);
        assert!((point[0] - 17_300.0).abs() < 100.0, "{point:?}");
        assert!((point[1] - 130.0).abs() < 5.0, "{point:?}");
        assert!(found > -0.01, "{found}");
    }

    #[test]
    fn a_peak_at_an_open_end_is_not_searched_past_it() {
        let axes = [axis(0.0, 1.0, false, 5)];
        let (point, found, _) = worst(&axes, |p| p[0]);
        assert_eq!(point, vec![1.0]);
        assert_eq!(found, 1.0);
    }

    #[test]
    fn the_speed_spacing_keeps_four_samples_per_period_of_the_impact_phase() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
        let problem = crate::problem::ProblemDoc::load(&path)
            .unwrap()
            .resolve()
            .unwrap();
        let t = impact_time_bound_s(&problem);
        // sqrt(2 * 325 um / 9.81) = 8.14 ms, plus the 2 ms first-impact window.
        assert!((t - 10.14e-3).abs() < 0.01e-3, "{t}");
        let n = min_samples(SPEED_KEY, 10_000.0, 30_000.0, false, &problem);
        let spacing = 20_000.0 / (n - 1) as f64;
        // The measured period is about 7000 rpm: at least 4 samples in it.
        assert!(7000.0 / spacing >= 4.0, "{n} samples, {spacing} rpm apart");
        assert_eq!(n, 15);
        assert_eq!(
            min_samples("amb.drop_phase_deg", 0.0, 360.0, true, &problem),
            4
        );
    }
}
