//! Drops of chosen designs with their sampled histories, for figures of orbits and time
//! histories: each bearing plane's orbits, contact force and whirl angle, computed here so
//! that the report only draws them.

use rayon::prelude::*;

use super::Study;
use crate::measure::simulate;
use crate::metrics::{angle_change, Metrics};
use crate::model::idx;
use crate::problem::{Problem, Scenario};
use crate::simulation::Sample;
use crate::Result;

/// Output interval of the traces drawn in the report (s).
pub const TRACE_INTERVAL_S: f64 = 2e-5;

/// One scenario's drop of a shown design: its metrics and sampled history, or why it failed.
#[derive(Debug)]
pub struct ShownRun {
    /// The scenario's label.
    pub scenario: String,
    /// The drop, or the error that stopped it: its metrics and each bearing plane's sampled
    /// history, in the order of `metrics.bearings`.
    pub drop: Result<(Metrics, Vec<PlaneTrace>)>,
}

/// One bearing plane's sampled history of a drop, as its figures show it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneTrace {
    /// Sample times after the drop (s).
    pub t_s: Vec<f64>,
    /// Sleeve-race contact force `F_n` at each sample (N).
    pub race_force_n: Vec<f64>,
    /// Rotor centre (X, Y) at each sample (m).
    pub rotor_m: Vec<[f64; 2]>,
    /// Sleeve centre (X, Y) at each sample (m).
    pub sleeve_m: Vec<[f64; 2]>,
    /// Whirl angle of the sleeve in its race since the drop, in revolutions counted in the
    /// sense of spin (falling: backward whirl).
    pub whirl_revolutions: Vec<f64>,
}

impl PlaneTrace {
    /// The figures' series of `trace`, the whirl counted in the sense `spin_sign` (the sign of
    /// the rotor speed).
    pub fn new(trace: &[Sample], spin_sign: f64) -> PlaneTrace {
        let xy =
            |i: usize| -> Vec<[f64; 2]> { trace.iter().map(|s| [s.y[i], s.y[i + 1]]).collect() };
        PlaneTrace {
            t_s: trace.iter().map(|s| s.t).collect(),
            race_force_n: trace.iter().map(|s| s.race_force).collect(),
            rotor_m: xy(idx::ROTOR),
            sleeve_m: xy(idx::SLEEVE),
            whirl_revolutions: whirl_revolutions(trace, spin_sign),
        }
    }
}

/// The sleeve's angle about the race centre, unwrapped from sample to sample, in revolutions
/// in the sense of spin.
fn whirl_revolutions(trace: &[Sample], spin_sign: f64) -> Vec<f64> {
    let mut total = 0.0;
    let mut last: Option<f64> = None;
    trace
        .iter()
        .map(|s| {
            let angle = (s.y[idx::SLEEVE + 1] - s.y[idx::RACE + 1])
                .atan2(s.y[idx::SLEEVE] - s.y[idx::RACE]);
            if let Some(prev) = last {
                total += angle_change(prev, angle);
            }
            last = Some(angle);
            spin_sign * total / std::f64::consts::TAU
        })
        .collect()
}

/// A design's drops under every scenario.
#[derive(Debug)]
pub struct ShownDesign {
    /// Name in legends, e.g. "recommended" or "no buffer".
    pub label: String,
    /// Whether the machine is shown without its buffer.
    pub without_buffer: bool,
    /// One run per scenario, in scenario order.
    pub runs: Vec<ShownRun>,
}

/// The problem of `design` under `scenario`, without the buffer if asked, sampled at
/// [`TRACE_INTERVAL_S`].
pub fn traced_problem(
    study: &Study,
    design: &[(String, f64)],
    scenario: &Scenario,
    without_buffer: bool,
) -> Result<Problem> {
    let mut doc = study.doc_at(design, scenario)?;
    if without_buffer {
        doc.set("model.buffer", toml::Value::String("none".into()), "report")?;
    }
    doc.set_f64("simulation.output_interval_s", TRACE_INTERVAL_S, "report")?;
    doc.resolve()
}

/// The sign of the rotor speed under `scenario`, the sense whirl is counted in.
fn spin_sign(study: &Study, scenario: &Scenario) -> f64 {
    study
        .problem(&[], scenario)
        .map_or(1.0, |p| p.rotor.speed_rpm.signum())
}

/// Simulates `design` under every scenario of `study`, traces recorded.
pub fn show(
    study: &Study,
    label: &str,
    design: &[(String, f64)],
    without_buffer: bool,
) -> ShownDesign {
    let runs = study
        .scenarios
        .par_iter()
        .map(|s| ShownRun {
            scenario: s.label.clone(),
            drop: traced_problem(study, design, s, without_buffer)
                .and_then(|p| simulate(&p, true))
                .map(|r| {
                    let spin_sign = spin_sign(study, s);
                    let planes = r
                        .traces
                        .iter()
                        .map(|t| PlaneTrace::new(t, spin_sign))
                        .collect();
                    (r.metrics, planes)
                }),
        })
        .collect();
    ShownDesign {
        label: label.to_string(),
        without_buffer,
        runs,
    }
}
