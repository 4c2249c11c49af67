//! Checks of every problem value, alone and against the others: a bad value is reported with
//! its key, its value and what is allowed, before any simulation starts.
//!
//! Every bound is physical or a limit of the model; each says why where it is not obvious.

mod geometry;
mod ranges;
mod two_plane;

use super::keys::{ascii_unit, ROTOR_SPEED, SIMULATION_DURATION};
use super::{compact_number, Problem, ProblemDoc, Until};
use crate::Result;

/// Largest clearance or gap as a fraction of the inner-race bore radius `R_b`. The contact
/// geometry (docs/model.md "Contacts": `R_s = R_b - c`, rolling at `R_b`) takes the sleeve, the rotor and the
/// race as nearly equal circles, which only holds while the gaps are thin against the radii.
const THIN_GAP: f64 = 0.1;

/// Largest friction coefficient: clean, dry metal pairs reach about 1.2 - 1.4 in handbook
/// tables; above that the contact adheres rather than slides, which no friction law here models.
const FRICTION_MAX: f64 = 1.5;

/// Young's modulus range (Pa): from engineering polymers (about 1 GPa) to diamond (1.2 TPa),
/// which brackets every ball and race material.
const YOUNGS_MODULUS_PA: (f64, f64) = (1e9, 1.2e12);

/// Shortest drop (s): a single impact lasts about 0.1 ms, so a shorter run resolves nothing.
const DURATION_MIN_S: f64 = 1e-4;

/// What a number must satisfy; every variant is finite and bounded on both sides.
#[derive(Clone, Copy)]
enum Rule {
    /// `(0, hi]`.
    Positive(f64),
    /// `[0, hi]`.
    NonNegative(f64),
    /// `(lo, hi]`.
    Above(f64, f64),
    /// `[lo, hi]`.
    Within(f64, f64),
}

impl Rule {
    fn holds(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Rule::Positive(hi) => v > 0.0 && v <= hi,
                Rule::NonNegative(hi) => (0.0..=hi).contains(&v),
                Rule::Above(lo, hi) => v > lo && v <= hi,
                Rule::Within(lo, hi) => (lo..=hi).contains(&v),
            }
    }

    fn describe(self, unit: &str) -> String {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" ({unit})")
        };
        let n = compact_number;
        let range = match self {
            Rule::Positive(hi) => format!("(0, {}]", n(hi)),
            Rule::NonNegative(hi) => format!("[0, {}]", n(hi)),
            Rule::Above(lo, hi) => format!("({}, {}]", n(lo), n(hi)),
            Rule::Within(lo, hi) => format!("[{}, {}]", n(lo), n(hi)),
        };
        format!("must be a finite number in {range}{unit}")
    }
}

/// Slowest rest speed (rpm) a spin-down may run to: its cost rises steeply below it.
const MIN_REST_SPEED_RPM: f64 = 1.0;

/// An angle (deg): within one turn either way. A larger angle is refused rather than reduced:
/// far beyond a turn its remainder has lost its digits (1e300 deg has no meaningful remainder).
const ANGLE: Rule = Rule::Within(-360.0, 360.0);

/// Checks of one problem file, whose errors name its keys.
pub(super) struct Checker<'a> {
    doc: &'a ProblemDoc,
}

impl Checker<'_> {
    /// `value` of `key` within `rule`; the message gives the key's unit, from `KEYS`, and
    /// `note` after it.
    fn num(&self, key: &str, value: f64, rule: Rule, note: &str) -> Result<()> {
        if rule.holds(value) {
            Ok(())
        } else {
            Err(self
                .doc
                .invalid(key, rule.describe(&format!("{}{note}", ascii_unit(key)))))
        }
    }

    fn require(&self, key: &str, ok: bool, allowed: impl Into<String>) -> Result<()> {
        if ok {
            Ok(())
        } else {
            Err(self.doc.invalid(key, allowed))
        }
    }

    /// A rule between several keys: the error blames the key that was changed last, and
    /// `allowed` is given that key so it can name the others.
    fn consistent(&self, keys: &[&str], ok: bool, allowed: impl Fn(&str) -> String) -> Result<()> {
        if ok {
            Ok(())
        } else {
            let key = self.doc.blame(keys);
            Err(self.doc.invalid(key, allowed(key)))
        }
    }
}

/// `key = value unit`, for naming the other side of a cross-key rule.
fn named(key: &str, value: f64) -> String {
    format!("{key} = {} {}", compact_number(value), ascii_unit(key))
        .trim_end()
        .to_string()
}

impl Problem {
    /// Checks every value against its allowed range, then against the other values; the
    /// first violation is the error.
    pub(super) fn validate(&self, doc: &ProblemDoc) -> Result<()> {
        let c = Checker { doc };
        self.check_ranges(&c)?;
        self.check_geometry(&c)?;
        self.check_run(&c)
    }

    /// The integration and metric settings against each other and the drop's length.
    fn check_run(&self, c: &Checker) -> Result<()> {
        let sim = &self.simulation;
        let min_key = "simulation.min_step_s";
        let max_key = "simulation.max_step_s";
        c.consistent(
            &[min_key, max_key],
            sim.min_step_s < sim.max_step_s,
            |key| {
                if key == min_key {
                    format!("must be smaller than {}", named(max_key, sim.max_step_s))
                } else {
                    format!("must exceed {}", named(min_key, sim.min_step_s))
                }
            },
        )?;
        let interval_key = "simulation.output_interval_s";
        let duration_key = SIMULATION_DURATION;
        c.consistent(
            &[interval_key, duration_key],
            sim.output_interval_s <= sim.duration_s,
            |key| {
                if key == interval_key {
                    format!(
                        "must be at most {}: a trace needs a sample after the drop",
                        named(duration_key, sim.duration_s)
                    )
                } else {
                    format!(
                        "must be at least one output interval, {}",
                        named(interval_key, sim.output_interval_s)
                    )
                }
            },
        )?;
        let rest_key = "simulation.rest_speed_rpm";
        let speed_key = ROTOR_SPEED;
        c.consistent(
            &[rest_key, speed_key],
            sim.until == Until::Duration || sim.rest_speed_rpm < self.rotor.speed_rpm.abs(),
            |key| {
                if key == rest_key {
                    format!(
                        "must be below the drop speed, {}, for a spin-down to rest",
                        named(speed_key, self.rotor.speed_rpm.abs())
                    )
                } else {
                    format!(
                        "must exceed the rest speed {} for a spin-down to rest",
                        named(rest_key, sim.rest_speed_rpm)
                    )
                }
            },
        )?;
        c.consistent(
            &[interval_key, duration_key],
            sim.duration_s / sim.output_interval_s <= 1e7,
            |_| {
                format!(
                    "gives {} samples, more than 1e7: use a larger interval or a shorter drop",
                    compact_number((sim.duration_s / sim.output_interval_s).floor())
                )
            },
        )
    }
}
