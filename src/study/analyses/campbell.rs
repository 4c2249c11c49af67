//! The Campbell diagram of a flexible rotor (docs/model.md, "Flexible rotor", "Modes"): the
//! damped natural frequencies of the levitated rotor on its AMBs (the `modes` of the `modes`
//! command, without sleeves and buffers) against spin speed, the critical speeds where the
//! running-speed line crosses a mode of a whirl the unbalance drives (forward, and backward
//! on unequal supports), and the first mode shapes at the running speed.

use nalgebra::{Complex, DVector};

use super::super::Study;

use crate::model::flexible::{
    lateral_deflection, shaped_modes, spin_supports, with_supports, Assembly, LinearSystem, Mode,
    Support, Whirl,
};
use crate::problem::{FlexibleRotor, Problem};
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

/// A speed where the once-per-revolution line crosses a mode of a whirl the unbalance drives.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalSpeed {
    /// The sense of the mode crossed: forward, or backward on unequal supports.
    pub whirl: Whirl,
    /// The mode crossed, counted from the lowest of its whirl (1-based).
    pub mode: usize,
    /// The crossing speed (rpm), equal to 60 times the mode's frequency there.
    pub speed_rpm: f64,
    /// The crossed mode's damping ratio there: its resonance's half-power band is about
    /// `2 zeta` times the speed wide.
    pub damping_ratio: f64,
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
    /// A seal.
    Seal,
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
    /// Whether an AMB's stiffness or damping differs between X and Y: the unbalance then
    /// drives backward modes too, and their crossings are critical speeds.
    pub unequal_supports: bool,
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
    let system = &Speeds::new(&machine.rotor);
    let positions_m = machine.rotor.node_positions_m();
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
        let modes: Vec<Mode> = system
            .shaped_modes(rad_per_s(rpm))?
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
    // On equal supports the unbalance's rotating force is a pure forward whirl and drives
    // forward modes alone. Unequal ones split the response into forward and backward parts,
    // and a backward mode crossed by 1x resonates too (docs/model.md, "Critical speeds").
    let unequal_supports = machine.rotor.ambs.iter().any(|amb| {
        amb.stiffness_xx_n_per_m != amb.stiffness_yy_n_per_m
            || amb.damping_xx_n_s_per_m != amb.damping_yy_n_s_per_m
    }) || machine
        .rotor
        .coupled_ambs
        .iter()
        .chain(&machine.rotor.seals)
        .any(|support| !support.is_isotropic());
    let driven: &[(Whirl, &Vec<Vec<f64>>)] = if unequal_supports {
        &[
            (Whirl::Forward, &forward_hz),
            (Whirl::Backward, &backward_hz),
        ]
    } else {
        &[(Whirl::Forward, &forward_hz)]
    };
    let mut critical = Vec::new();
    for &(whirl, curves) in driven {
        for (k, curve) in curves.iter().enumerate() {
            for i in 1..SPEEDS {
                let excess = |j: usize| curve[j] - speeds_rpm[j] / 60.0;
                if excess(i - 1) > 0.0 && excess(i) <= 0.0 {
                    let bracket = (speeds_rpm[i - 1], speeds_rpm[i]);
                    let (speed_rpm, damping_ratio) = crossing(system, bracket, whirl, curve[i])?;
                    critical.push(CriticalSpeed {
                        whirl,
                        mode: k + 1,
                        speed_rpm,
                        damping_ratio,
                    });
                }
            }
        }
    }
    critical.sort_by(|p, q| p.speed_rpm.total_cmp(&q.speed_rpm));
    let shapes = system
        .shaped_modes(rad_per_s(running_rpm))?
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
                .map(|a| a.node)
                .chain(machine.rotor.coupled_ambs.iter().map(|a| a.node))
                .map(|node| (node, StationKind::Amb)),
        )
        .chain(
            machine
                .rotor
                .discs
                .iter()
                .map(|d| (d.node, StationKind::Disc)),
        )
        .chain(
            machine
                .rotor
                .seals
                .iter()
                .map(|seal| (seal.node, StationKind::Seal)),
        )
        .map(|(node, kind)| Station {
            position_m: positions_m[node],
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
        unequal_supports,
        running_rpm,
        drop_rpm,
        positions_m,
        stations,
        shapes,
    }))
}

/// A rotor's linear system at any spin speed: the shaft, discs and constant AMBs assembled
/// once, the supports that depend on the spin added at each speed.
struct Speeds {
    assembled: LinearSystem,
    supports: Vec<Support>,
}

impl Speeds {
    fn new(rotor: &FlexibleRotor) -> Speeds {
        Speeds {
            assembled: Assembly::new(rotor).system,
            supports: spin_supports(rotor),
        }
    }

    /// The damped modes and their shapes at spin `spin_rad_per_s`.
    fn shaped_modes(&self, spin_rad_per_s: f64) -> Result<Vec<(Mode, DVector<Complex<f64>>)>> {
        if self.supports.is_empty() {
            return shaped_modes(&self.assembled, spin_rad_per_s);
        }
        shaped_modes(
            &with_supports(&self.assembled, &self.supports, spin_rad_per_s),
            spin_rad_per_s,
        )
    }
}

/// The speed (rpm) in `bracket` where the mode of `whirl` near `near_hz` equals the spin
/// frequency, bisected, and that mode's damping ratio there: the mode followed is, at each
/// probe, the one of that whirl nearest the last found.
fn crossing(
    system: &Speeds,
    (mut lo, mut hi): (f64, f64),
    whirl: Whirl,
    near_hz: f64,
) -> Result<(f64, f64)> {
    let mut followed = near_hz;
    let mut damping_ratio = f64::NAN;
    while hi - lo > CRITICAL_PRECISION * hi {
        let mid = 0.5 * (lo + hi);
        let modes: Vec<Mode> = system
            .shaped_modes(rad_per_s(mid))?
            .into_iter()
            .map(|(mode, _)| mode)
            .collect();
        let Some(mode) = modes.iter().filter(|m| m.whirl == whirl).min_by(|p, q| {
            (p.frequency_hz - followed)
                .abs()
                .total_cmp(&(q.frequency_hz - followed).abs())
        }) else {
            break;
        };
        followed = mode.frequency_hz;
        damping_ratio = mode.damping_ratio;
        if followed > mid / 60.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((0.5 * (lo + hi), damping_ratio))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::flexible::{problem_modes, LevitatedFlexible};
    use crate::problem::ProblemDoc;

    /// The problem at `path` (from the repository's root).
    fn load(path: &str) -> Problem {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        ProblemDoc::load(&path)
            .and_then(|doc| doc.resolve())
            .expect("problem loads")
    }

    /// The largest entry of the rotor's synchronous unbalance response on its AMBs alone (no
    /// sleeves, as the diagram), per unit of the unbalance force's `omega^2`, at `rpm`.
    fn response(problem: &Problem, rpm: f64) -> f64 {
        let rotor = &problem.flexible.as_ref().expect("a flexible rotor").rotor;
        let omega = rad_per_s(rpm);
        let steady = LevitatedFlexible::new(rotor, &[], 0.0, omega)
            .steady_state()
            .expect("a steady state");
        steady.orbit.iter().map(|z| z.norm()).fold(0.0, f64::max) / (omega * omega)
    }

    #[test]
    fn unequal_supports_make_the_backward_crossings_resonate_and_equal_ones_do_not() {
        // ROSS's rotor_example on its undamped bearings of 1e6 and 8e5 N/m: the unbalance
        // drives backward whirl, and the response peaks where 1x crosses a backward mode:
        // the lowest such crossing (below the first forward critical) and the highest (above
        // the running speed, 21 % up).
        let unequal = load("problems/ross-rotor.toml");
        let campbell = rotor_campbell(&unequal, (600.0, 6000.0))
            .expect("campbell")
            .expect("a flexible rotor");
        assert!(campbell.unequal_supports);
        let backward: Vec<&CriticalSpeed> = campbell
            .critical
            .iter()
            .filter(|c| c.whirl == Whirl::Backward)
            .collect();
        assert!(backward.len() >= 2, "{:?}", campbell.critical);
        let peak = |problem: &Problem, rpm: f64| {
            let at = |share: f64| response(problem, rpm * share);
            at(0.999).max(at(1.001)) / at(0.98).max(at(1.02))
        };
        for critical in [backward[0], backward[backward.len() - 1]] {
            let ratio = peak(&unequal, critical.speed_rpm);
            assert!(ratio > 10.0, "{critical:?}: {ratio}");
        }
        // The same rotor with both bearings at their vertical 8e5 N/m (ROSS's k_yy, rotordrop's
        // X), still undamped: a pure forward unbalance force leaves its backward modes alone,
        // so none is critical, and 1x crossing the highest of them excites nothing.
        let mut equal = unequal.clone();
        for amb in &mut equal.flexible.as_mut().expect("flexible").rotor.ambs {
            amb.stiffness_yy_n_per_m = amb.stiffness_xx_n_per_m;
        }
        let campbell = rotor_campbell(&equal, (600.0, 6000.0))
            .expect("campbell")
            .expect("a flexible rotor");
        assert!(!campbell.unequal_supports);
        assert!(campbell.critical.iter().all(|c| c.whirl == Whirl::Forward));
        let system = &Speeds::new(&equal.flexible.as_ref().expect("flexible").rotor);
        let speeds = &campbell.speeds_rpm;
        let crossed = campbell
            .backward_hz
            .iter()
            .filter_map(|curve| {
                let i = (1..SPEEDS).find(|&i| curve[i] <= speeds[i] / 60.0)?;
                let bracket = (speeds[i - 1], speeds[i]);
                Some(crossing(system, bracket, Whirl::Backward, curve[i]).map(|(rpm, _)| rpm))
            })
            .collect::<Result<Vec<f64>>>()
            .expect("crossings");
        let highest = crossed.iter().copied().fold(0.0, f64::max);
        assert!(highest > 5000.0, "{crossed:?}");
        let ratio = peak(&equal, highest);
        assert!(ratio < 1.2, "{highest} rpm: {ratio}");
    }

    #[test]
    fn critical_speeds_are_where_the_mode_equals_the_spin() {
        // ROSS's undamped rotor, and problems/flexible.toml on damped AMBs: each critical
        // speed's mode, found afresh at that speed, has 1x's frequency and the damping given.
        for (path, undamped) in [
            ("problems/flexible.toml", false),
            ("problems/ross-rotor.toml", true),
        ] {
            let problem = load(path);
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
                    .filter(|m| m.whirl == critical.whirl)
                    .min_by(|p, q| {
                        (p.frequency_hz - spin_hz)
                            .abs()
                            .total_cmp(&(q.frequency_hz - spin_hz).abs())
                    })
                    .expect("a mode of its whirl");
                let off = (nearest.frequency_hz - spin_hz).abs() / spin_hz;
                assert!(off < 5e-3, "{path}: {critical:?}: {off}");
                let zeta = (nearest.damping_ratio - critical.damping_ratio).abs();
                assert!(zeta < 1e-3, "{path}: {critical:?}: {nearest:?}");
                assert_eq!(
                    critical.damping_ratio == 0.0,
                    undamped,
                    "{path}: {critical:?}"
                );
            }
        }
        let problem = load("problems/ross-rotor.toml");
        let campbell = rotor_campbell(&problem, (3000.0, 6000.0))
            .expect("campbell")
            .expect("a flexible rotor");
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
