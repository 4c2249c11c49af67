//! The Campbell diagram of a flexible rotor (docs/model.md, "Flexible rotor", "Modes"): the
//! damped natural frequencies of the levitated rotor on its AMBs (the `modes` of the `modes`
//! command, without sleeves and buffers) against spin speed, the critical speeds where the
//! running-speed line crosses a forward mode, and the first mode shapes at the running speed.

use super::super::Study;
use crate::model::flexible::{
    lateral_deflection, shaped_modes, Assembly, LinearSystem, Mode, Whirl,
};
use crate::problem::Problem;
use crate::Result;

/// Spin speeds of the diagram, from rest to [`TOP_SPEED`] times the highest speed shown.
const SPEEDS: usize = 41;
/// The diagram runs to this multiple of the highest running or drop speed.
const TOP_SPEED: f64 = 1.25;
/// Frequencies up to this multiple of the top speed's once-per-revolution frequency are shown.
const TOP_FREQUENCY: f64 = 1.5;
/// Mode shapes drawn: the lowest modes at the running speed.
const SHAPES: usize = 4;
/// A critical speed is bisected until its bracket is this share of it.
const CRITICAL_PRECISION: f64 = 1e-7;

/// The key a study varies the drop speed by.
const SPEED_KEY: &str = "rotor.speed_rpm";

/// A speed where the once-per-revolution line crosses a forward mode.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalSpeed {
    /// The forward mode crossed, counted from the lowest (1-based).
    pub forward_mode: usize,
    /// The crossing speed (rpm), equal to 60 times the mode's frequency there.
    pub speed_rpm: f64,
}

/// What a point of the rotor is, for the mode-shape figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StationKind {
    /// A catcher-bearing plane.
    CatcherBearing,
    /// An AMB.
    Amb,
    /// A disc.
    Disc,
}

/// A marked point along the shaft.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Axial position from the left end (m).
    pub position_m: f64,
    /// What sits there.
    pub kind: StationKind,
}

/// One mode's lateral deflection along the shaft.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape {
    /// The mode's number at the running speed, ascending from 1.
    pub number: usize,
    /// Damped natural frequency (Hz).
    pub frequency_hz: f64,
    /// Whirl sense: `forward`, `backward`, `mixed` or `linear`.
    pub whirl: &'static str,
    /// Deflection at each node in the plane that moves most, at the instant of its largest
    /// excursion, the largest 1 (dimensionless).
    pub deflection: Vec<f64>,
}

/// A flexible rotor's Campbell diagram and mode shapes.
#[derive(Debug, Clone, PartialEq)]
pub struct Campbell {
    /// Spin speeds of the diagram (rpm), ascending from 0.
    pub speeds_rpm: Vec<f64>,
    /// Forward modes: `forward[k][i]` the `k`-th lowest forward frequency at `speeds_rpm[i]`
    /// (Hz), NaN where the rotor has fewer.
    pub forward_hz: Vec<Vec<f64>>,
    /// Backward modes, likewise.
    pub backward_hz: Vec<Vec<f64>>,
    /// Modes with neither sense (planar modes at rest on unequal supports, mixed whirl):
    /// `(speed rpm, frequency Hz)`.
    pub other: Vec<(f64, f64)>,
    /// Highest frequency shown (Hz).
    pub top_frequency_hz: f64,
    /// Critical speeds within the diagram, ascending.
    pub critical: Vec<CriticalSpeed>,
    /// The running speed (rpm).
    pub running_rpm: f64,
    /// The lowest and highest speed the study drops from (rpm).
    pub drop_rpm: (f64, f64),
    /// Node positions along the shaft (m).
    pub positions_m: Vec<f64>,
    /// Catcher bearings, AMBs and discs along the shaft.
    pub stations: Vec<Station>,
    /// The lowest modes at the running speed.
    pub shapes: Vec<ModeShape>,
}

/// The speeds `study` drops from (rpm, magnitudes): its `rotor.speed_rpm` range and listed
/// values, else the problem's own.
fn drop_speeds(study: &Study) -> (f64, f64) {
    let mut speeds: Vec<f64> = study
        .ranges
        .iter()
        .filter(|r| r.key == SPEED_KEY)
        .flat_map(|r| [r.min, r.max])
        .chain(
            study
                .scenarios
                .iter()
                .flat_map(|s| &s.overrides)
                .filter(|(key, _)| key == SPEED_KEY)
                .map(|(_, value)| *value),
        )
        .map(f64::abs)
        .collect();
    if speeds.is_empty() {
        speeds.push(study.base.rotor.speed_rpm.abs());
    }
    let lo = speeds.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = speeds.iter().copied().fold(0.0, f64::max);
    (lo, hi)
}

/// The Campbell diagram of `study`'s rotor, or `None` when it is rigid.
pub fn campbell(study: &Study) -> Result<Option<Campbell>> {
    let drop_rpm = drop_speeds(study);
    rotor_campbell(&study.base, drop_rpm)
}

fn rad_per_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// The frequencies (Hz) of the modes of one whirl, ascending.
fn of_whirl(modes: &[Mode], whirl: Whirl) -> Vec<f64> {
    modes
        .iter()
        .filter(|m| m.whirl == whirl)
        .map(|m| m.frequency_hz)
        .collect()
}

/// The Campbell diagram of `problem`'s flexible rotor, with `drop_rpm` the speeds it drops
/// from; `None` for a rigid rotor.
pub fn rotor_campbell(problem: &Problem, drop_rpm: (f64, f64)) -> Result<Option<Campbell>> {
    let Some(machine) = &problem.flexible else {
        return Ok(None);
    };
    let assembly = Assembly::new(&machine.rotor);
    let system = &assembly.system;
    let running_rpm = problem.rotor.speed_rpm.abs();
    let top_rpm = TOP_SPEED * running_rpm.max(drop_rpm.1);
    let top_frequency_hz = TOP_FREQUENCY * top_rpm / 60.0;
    let speeds_rpm: Vec<f64> = (0..SPEEDS)
        .map(|i| top_rpm * i as f64 / (SPEEDS - 1) as f64)
        .collect();
    let mut forward = Vec::with_capacity(SPEEDS);
    let mut backward = Vec::with_capacity(SPEEDS);
    let mut other = Vec::new();
    for &rpm in &speeds_rpm {
        let modes: Vec<Mode> = shaped_modes(system, rad_per_s(rpm))?
            .into_iter()
            .map(|(mode, _)| mode)
            .collect();
        other.extend(
            modes
                .iter()
                .filter(|m| !matches!(m.whirl, Whirl::Forward | Whirl::Backward))
                .filter(|m| m.frequency_hz <= top_frequency_hz)
                .map(|m| (rpm, m.frequency_hz)),
        );
        forward.push(of_whirl(&modes, Whirl::Forward));
        backward.push(of_whirl(&modes, Whirl::Backward));
    }
    let curves = |per_speed: &[Vec<f64>]| -> Vec<Vec<f64>> {
        let count = per_speed.iter().map(Vec::len).max().unwrap_or(0);
        (0..count)
            .map(|k| {
                per_speed
                    .iter()
                    .map(|f| f.get(k).copied().unwrap_or(f64::NAN))
                    .collect::<Vec<f64>>()
            })
            .take_while(|curve| curve.iter().any(|f| *f <= top_frequency_hz))
            .collect()
    };
    let forward_hz = curves(&forward);
    let backward_hz = curves(&backward);
    let mut critical = Vec::new();
    for (k, curve) in forward_hz.iter().enumerate() {
        for i in 1..SPEEDS {
            let excess = |j: usize| curve[j] - speeds_rpm[j] / 60.0;
            if excess(i - 1) > 0.0 && excess(i) <= 0.0 {
                critical.push(CriticalSpeed {
                    forward_mode: k + 1,
                    speed_rpm: crossing(system, (speeds_rpm[i - 1], speeds_rpm[i]), curve[i])?,
                });
            }
        }
    }
    critical.sort_by(|p, q| p.speed_rpm.total_cmp(&q.speed_rpm));
    let shapes = shaped_modes(system, rad_per_s(running_rpm))?
        .into_iter()
        .take(SHAPES)
        .enumerate()
        .map(|(i, (mode, shape))| ModeShape {
            number: i + 1,
            frequency_hz: mode.frequency_hz,
            whirl: mode.whirl.name(),
            deflection: lateral_deflection(&shape, machine.rotor.node_count()),
        })
        .collect();
    let mut stations: Vec<Station> = machine
        .planes()
        .iter()
        .map(|plane| (plane.node, StationKind::CatcherBearing))
        .chain(
            machine
                .rotor
                .ambs
                .iter()
                .map(|a| (a.node, StationKind::Amb)),
        )
        .chain(
            machine
                .rotor
                .discs
                .iter()
                .map(|d| (d.node, StationKind::Disc)),
        )
        .map(|(node, kind)| Station {
            position_m: assembly.node_positions_m[node],
            kind,
        })
        .collect();
    stations.dedup();
    Ok(Some(Campbell {
        speeds_rpm,
        forward_hz,
        backward_hz,
        other,
        top_frequency_hz,
        critical,
        running_rpm,
        drop_rpm,
        positions_m: assembly.node_positions_m,
        stations,
        shapes,
    }))
}

/// The speed (rpm) in `bracket` where the forward mode near `near_hz` equals the spin
/// frequency, bisected: the forward mode followed is, at each probe, the one nearest the
/// last found.
fn crossing(system: &LinearSystem, (mut lo, mut hi): (f64, f64), near_hz: f64) -> Result<f64> {
    let mut followed = near_hz;
    while hi - lo > CRITICAL_PRECISION * hi {
        let mid = 0.5 * (lo + hi);
        let modes: Vec<Mode> = shaped_modes(system, rad_per_s(mid))?
            .into_iter()
            .map(|(mode, _)| mode)
            .collect();
        let Some(f) = of_whirl(&modes, Whirl::Forward)
            .into_iter()
            .min_by(|p, q| (p - followed).abs().total_cmp(&(q - followed).abs()))
        else {
            break;
        };
        followed = f;
        if f > mid / 60.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::flexible::problem_modes;
    use crate::problem::ProblemDoc;

    #[test]
    fn critical_speeds_are_where_the_forward_mode_equals_the_spin() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/problems/ross-rotor.toml");
        let problem = ProblemDoc::load(std::path::Path::new(path))
            .and_then(|doc| doc.resolve())
            .expect("ross-rotor loads");
        let campbell = rotor_campbell(&problem, (3000.0, 6000.0))
            .expect("campbell")
            .expect("a flexible rotor");
        assert!(!campbell.critical.is_empty(), "{campbell:?}");
        for critical in &campbell.critical {
            let mut at = problem.clone();
            at.rotor.speed_rpm = critical.speed_rpm;
            let modes = problem_modes(&at).expect("modes");
            let spin_hz = critical.speed_rpm / 60.0;
            let nearest = modes
                .modes
                .iter()
                .filter(|m| m.whirl == Whirl::Forward)
                .map(|m| (m.frequency_hz - spin_hz).abs() / spin_hz)
                .fold(f64::INFINITY, f64::min);
            assert!(nearest < 5e-3, "{critical:?}: {nearest}");
        }
        assert_eq!(campbell.shapes.len(), SHAPES);
        for shape in &campbell.shapes {
            let peak = shape.deflection.iter().map(|d| d.abs()).fold(0.0, f64::max);
            assert!((peak - 1.0).abs() < 1e-12, "{shape:?}");
        }
        assert!(campbell
            .stations
            .iter()
            .any(|s| s.kind == StationKind::CatcherBearing));
    }
}
