//! One drop measured: the [`Metrics`] of a problem's drop, from the simulation's steps
//! taken in by the metrics' [`Accumulator`], with the accuracy guard that re-runs a drop
//! whose figures may not be converged, and the spin-down to rest after it ([`spindown`]).

use crate::metrics::{
    Accumulator, BearingMetrics, LossBounds, Metrics, ValidityWarning, WarningKind,
};
use crate::model::flexible::{FlexibleDropModel, LevitatedFlexible};
use crate::model::levitated::{PreDrop, SteadyState};
use crate::model::thermal::Thermal;
use crate::model::two_plane::levitated::LevitatedTwoPlane;
use crate::model::{idx, DropModel, State, N};
use crate::problem::label::format_number;
use crate::problem::{compact_number, AccuracyGuard, BufferKind, Problem, ProblemDoc, Until};
use crate::simulation::{
    initial_state, integrate_drop, Integration, Sample, DIVERGED_PENETRATION_CLEARANCES,
};
use crate::Result;

mod flexible;
pub mod spindown;
mod two_plane;

pub use spindown::{SpinDown, SpinPoint};

/// The result of one drop.
#[derive(Debug, Clone)]
pub struct DropResult {
    /// The drop's metrics, with each bearing plane's in `metrics.bearings`.
    pub metrics: Metrics,
    /// Each bearing plane's samples at the output interval, in the order of
    /// `metrics.bearings` (empty unless asked for).
    pub traces: Vec<Vec<Sample>>,
    /// The spin-down after the drop, with `simulation.until = "rest"`.
    pub spin_down: Option<SpinDown>,
}

impl DropResult {
    /// The samples of the first bearing plane: the planar model's only one.
    pub fn trace(&self) -> &[Sample] {
        self.traces.first().map_or(&[], Vec::as_slice)
    }
}

/// The plane name of the planar model's one lumped bearing plane.
pub const PLANAR: &str = "planar";

/// Simulates the drop of `problem` from its levitated steady state, on the planar or the
/// two-plane rotor as `model.rotor` says.
///
/// With `simulation.accuracy_guard = "rerun"`, a drop whose figures may not be converged
/// (see [`needs_check`]) is run again with every tolerance 10x tighter; when those two
/// disagree, 100x tighter, and the result is `numerically_uncertain` when the 10x and 100x
/// runs still disagree. The returned metrics are those of the tightest run, with the cost of
/// every run.
///
/// With `simulation.until = "rest"` the spin-down follows, from the end of the returned run
/// at its tolerances (see [`spindown`]).
pub fn simulate(problem: &Problem, record_trace: bool) -> Result<DropResult> {
    simulate_bounded(problem, record_trace, None)
}

/// Simulates the drop of `problem` as [`simulate`] does, ending it early once it has lost by
/// `loss` (one [`LossBounds`] per bearing plane: one for the planar rotor, `a` and `b` for the
/// two-plane one): its metrics then record the stop (`early_stop`) and are the drop's so far,
/// and no spin-down follows. The accuracy guard re-runs such a drop with the same bounds.
pub fn simulate_bounded(
    problem: &Problem,
    record_trace: bool,
    loss: Option<&[LossBounds]>,
) -> Result<DropResult> {
    let bound = |k: usize| {
        loss.and_then(|l| l.get(k).copied())
            .unwrap_or(LossBounds::NONE)
    };
    let loss_on_planes = [bound(0), bound(1)];
    if let Some(machine) = &problem.flexible {
        let planes = [0, 1].map(|k| machine.plane_problem(problem, k));
        let rotor = flexible::Reduced::new(problem, machine)?;
        let spun = two_plane::Spun::new(problem, planes, rotor);
        return simulate_on_planes(problem, spun, record_trace, loss_on_planes);
    }
    if let Some(machine) = &problem.two_plane {
        let planes = [0, 1].map(|k| machine.plane_problem(problem, k));
        let spun = two_plane::Spun::new(problem, planes, two_plane::Rigid::new(problem, machine));
        return simulate_on_planes(problem, spun, record_trace, loss_on_planes);
    }
    let steady = SteadyState::of(problem);
    planar_drop(
        problem,
        initial_state(problem, &steady),
        record_trace,
        bound(0),
    )
}

/// Refuses a machine that cannot be levitated, naming its keys (exit code 2): the AMBs cannot
/// hold the rotor's weight inside its travel to the catcher bearing (the static sag of eq. 1
/// reaches the clearances `c` + `s`), or the levitated orbit reaches so far beyond them that
/// the drop would start diverged (`simulation::DIVERGED_PENETRATION_CLEARANCES`). A levitated
/// orbit that only touches is a design's fault, judged by the `pre_drop_contact` constraint,
/// not an input error.
pub fn check_levitation(problem: &Problem, doc: &ProblemDoc) -> Result<()> {
    // (plane, the rotor's static sag, its sag and orbit, its travel to the catcher bearing,
    // the key of that travel's first clearance) at every bearing plane.
    let mut gaps: Vec<(String, f64, f64, f64, String)> = Vec::new();
    // A plane's own key where it gives one, else the shared section's.
    let plane_key = |section: &str, name: &str, key: &str| {
        let own = format!("{section}.{name}.{key}");
        if doc.is_given(&own) {
            own
        } else {
            key.to_string()
        }
    };
    let clearance_key =
        |section: &str, name: &str| plane_key(section, name, "sleeve.race_clearance_m");
    // (plane, the sleeve's reach from the race centre over the orbit, the race clearance
    // `c`, the rotor's reach from the sleeve centre, the buffer clearance `s`, the keys of
    // what carries the sleeve) at every plane with a sleeve on a buffer.
    let mut sleeves: Vec<(String, f64, f64, f64, f64, Vec<String>)> = Vec::new();
    let sleeve_keys = |plane: Option<(&str, &str)>| -> Vec<String> {
        let key = |k: &str| match plane {
            Some((section, name)) => plane_key(section, name, k),
            None => k.to_string(),
        };
        vec![
            key("buffer.stiffness_n_per_m"),
            key("sleeve.mass_kg"),
            key("sleeve.race_clearance_m"),
            key("buffer.rotor_clearance_m"),
            "model.gravity_m_per_s2".to_string(),
        ]
    };
    let travel = |plane: &Problem| match plane.model.buffer {
        BufferKind::Elastic => plane.sleeve.race_clearance_m + plane.buffer.rotor_clearance_m,
        BufferKind::None => plane.sleeve.race_clearance_m,
    };
    match (&problem.two_plane, &problem.flexible) {
        (None, Some(machine)) => {
            // The reduction's cutoff is judged here, where the file is known.
            if let Err(crate::Error::Invalid { key, allowed, .. }) =
                FlexibleDropModel::new(problem, machine)
            {
                return Err(doc.invalid(&key, allowed));
            }
            let steady = LevitatedFlexible::of(problem)?.steady_state()?;
            for (k, name) in ["a", "b"].into_iter().enumerate() {
                let plane = machine.plane_problem(problem, k);
                let sag = steady.rotor_at(k).sag.norm();
                gaps.push((
                    format!("bearing plane {name}: "),
                    sag,
                    sag + steady.rotor_at(k).radius(),
                    travel(&plane),
                    clearance_key("flexible", name),
                ));
                if plane.model.buffer == BufferKind::Elastic {
                    let sleeve = steady.sleeve_at(k);
                    let relative = steady.rotor_at(k).minus(&sleeve);
                    sleeves.push((
                        format!("bearing plane {name}: "),
                        sleeve.sag.norm() + sleeve.radius(),
                        plane.sleeve.race_clearance_m,
                        relative.sag.norm() + relative.radius(),
                        plane.buffer.rotor_clearance_m,
                        sleeve_keys(Some(("flexible", name))),
                    ));
                }
            }
        }
        (None, None) => {
            let steady = SteadyState::of(problem);
            gaps.push((
                String::new(),
                steady.rotor_sag_m.abs(),
                steady.rotor_sag_m.abs() + steady.rotor_orbit.norm(),
                travel(problem),
                "sleeve.race_clearance_m".into(),
            ));
            if problem.model.buffer == BufferKind::Elastic {
                sleeves.push((
                    String::new(),
                    steady.sleeve_reach_m(),
                    problem.sleeve.race_clearance_m,
                    steady.rotor_sleeve_reach_m(),
                    problem.buffer.rotor_clearance_m,
                    sleeve_keys(None),
                ));
            }
        }
        (Some(machine), _) => {
            let steady = LevitatedTwoPlane::new(machine, &problem.model).steady_state();
            for (k, name) in ["a", "b"].into_iter().enumerate() {
                let plane = machine.plane_problem(problem, k);
                let (sag, orbit) = steady.rotor_at(k);
                gaps.push((
                    format!("bearing plane {name}: "),
                    sag.abs(),
                    sag.abs() + orbit.norm(),
                    travel(&plane),
                    clearance_key("two_plane", name),
                ));
                if plane.model.buffer == BufferKind::Elastic {
                    let (sleeve_sag, sleeve_orbit) = steady.sleeve_at(k);
                    sleeves.push((
                        format!("bearing plane {name}: "),
                        sleeve_sag.abs() + sleeve_orbit.norm(),
                        plane.sleeve.race_clearance_m,
                        (sag - sleeve_sag).abs() + (orbit - sleeve_orbit).norm(),
                        plane.buffer.rotor_clearance_m,
                        sleeve_keys(Some(("two_plane", name))),
                    ));
                }
            }
        }
    }
    let (holding, driving) = if problem.two_plane.is_some() {
        (
            "rotor.mass_kg, two_plane.*.amb.stiffness_n_per_m, two_plane.*.amb_position_m, \
             model.gravity_m_per_s2",
            "rotor.eccentricity_m, rotor.speed_rpm and the AMB's stiffness and damping",
        )
    } else if problem.flexible.is_some() {
        (
            "the shaft, discs and AMBs of [flexible]",
            "flexible.unbalance, rotor.speed_rpm and the AMBs' stiffness and damping",
        )
    } else {
        (
            "rotor.mass_kg, sleeve.mass_kg, amb.stiffness_n_per_m, model.gravity_m_per_s2",
            "rotor.eccentricity_m, rotor.speed_rpm and the AMB's stiffness and damping",
        )
    };
    for (plane, sag, reach, clearance, key) in gaps {
        let limit = (1.0 + DIVERGED_PENETRATION_CLEARANCES) * clearance;
        let why = if !sag.is_finite() || sag >= clearance {
            format!(
                "{plane}the AMBs cannot levitate the rotor: its static sag under gravity, {} m \
                 (from {holding}), reaches its travel to the catcher bearing, {} m, so the rotor would rest on \
                 the catcher bearing before any drop; stiffen the AMB, lighten the rotor or \
                 check the units",
                compact_number(sag),
                compact_number(clearance)
            )
        } else if !reach.is_finite() || reach >= limit {
            format!(
                "{plane}the levitated orbit (static sag and unbalance response) reaches {} m, \
                 more than {DIVERGED_PENETRATION_CLEARANCES} times beyond its travel to the \
                 catcher bearing, {} m, so no drop can start from it; check {driving}",
                compact_number(reach),
                compact_number(clearance)
            )
        } else {
            continue;
        };
        // What holds the rotor up, and the clearance: the one changed last is blamed.
        let mut keys = vec![key.as_str()];
        match (&problem.two_plane, &problem.flexible) {
            // A flexible rotor's mass and AMBs are [flexible]'s alone.
            (None, Some(_)) => {
                keys.extend(["flexible.amb", "flexible.ross_file", "flexible.unbalance"])
            }
            (None, None) => keys.extend([
                "rotor.mass_kg",
                "amb.stiffness_n_per_m",
                "sleeve.mass_kg",
                "model.gravity_m_per_s2",
            ]),
            (Some(_), _) => keys.extend([
                "rotor.mass_kg",
                "amb.stiffness_n_per_m",
                "two_plane.a.amb_position_m",
                "two_plane.b.amb_position_m",
                "two_plane.a.amb.stiffness_n_per_m",
                "two_plane.b.amb.stiffness_n_per_m",
                "two_plane.mass_centre_m",
                "model.gravity_m_per_s2",
            ]),
        }
        return Err(doc.invalid(doc.blame(&keys), why));
    }
    // The rotor held, each sleeve must start inside what the drop can integrate: a buffer
    // too soft for the sleeve's weight lets it sag through the race before any drop.
    for (plane, in_race, c, in_sleeve, s, keys) in sleeves {
        let limit = |clearance: f64| (1.0 + DIVERGED_PENETRATION_CLEARANCES) * clearance;
        let why = |what: &str, reach: f64, clearance: f64, named: &str| {
            format!(
                "{plane}the buffer cannot carry the sleeve: the levitated {what} (static sag on \
                 the buffer and unbalance response) reaches {} mm, more than \
                 {DIVERGED_PENETRATION_CLEARANCES} times beyond the {named}, {} mm, so no drop \
                 can start from it; stiffen the buffer, lighten the sleeve or check the units",
                format_number(reach * 1e3),
                format_number(clearance * 1e3)
            )
        };
        let why = if !in_race.is_finite() || in_race >= limit(c) {
            why("sleeve", in_race, c, "sleeve - race clearance")
        } else if !in_sleeve.is_finite() || in_sleeve >= limit(s) {
            why(
                "rotor in its sleeve",
                in_sleeve,
                s,
                "rotor - sleeve clearance",
            )
        } else {
            continue;
        };
        let keys: Vec<&str> = keys.iter().map(String::as_str).collect();
        return Err(doc.invalid(doc.blame(&keys), why));
    }
    Ok(())
}

/// Simulates the drop phase of the planar rotor of `problem` from an arbitrary state `y0`
/// (for checks that start elsewhere than the levitated orbit), as [`simulate`] does; the
/// pre-drop flags describe the problem's levitated orbit. A two-plane problem is refused.
pub fn simulate_from(problem: &Problem, y0: State, record_trace: bool) -> Result<DropResult> {
    planar_drop(problem, y0, record_trace, LossBounds::NONE)
}

/// The planar drop of `problem` from `y0`, ended early once lost by `loss`.
fn planar_drop(
    problem: &Problem,
    y0: State,
    record_trace: bool,
    loss: LossBounds,
) -> Result<DropResult> {
    if problem.two_plane.is_some() {
        return Err(crate::Error::Internal {
            origin: "measure::simulate_from".into(),
            key: "model.rotor".into(),
            value: "two_plane".into(),
            expected: "planar: a two-plane rotor's drop starts from its levitated state, in \
                       simulate"
                .into(),
        });
    }
    let thermal = Thermal::new(problem);
    let (run, scale) = guarded(
        |scale| measured_drop(problem, y0, record_trace, scale, thermal, loss),
        |run| &mut run.metrics,
        problem.simulation.accuracy_guard,
    )?;
    let mut planes = [run.metrics];
    let finished = planes[0].early_stop.is_none();
    let spin_down = (problem.simulation.until == Until::Rest && finished)
        .then(|| {
            let rotor = Planar(problem);
            let thermal = [run.thermal];
            spindown::spin_down(
                &rotor,
                problem,
                run.end_state,
                thermal,
                scale,
                &mut planes,
                &mut None,
            )
        })
        .transpose()?;
    let [metrics] = planes;
    let metrics = Metrics::worst_of(vec![BearingMetrics {
        plane: PLANAR.to_string(),
        metrics,
    }]);
    Ok(DropResult {
        metrics,
        traces: vec![run.trace],
        spin_down,
    })
}

/// The drop of `problem`'s rotor on two bearing planes, `rotor` with the planar machines its
/// planes stand for, with the accuracy guard, and its spin-down with
/// `simulation.until = "rest"`.
fn simulate_on_planes<const M: usize, T: two_plane::OnPlanes<M>>(
    problem: &Problem,
    rotor: two_plane::Spun<'_, T>,
    record_trace: bool,
    loss: [LossBounds; 2],
) -> Result<DropResult> {
    let (run, scale) = guarded(
        |scale| {
            rotor.rotor().measured(
                problem,
                rotor.planes(),
                None,
                None,
                record_trace,
                scale,
                loss,
            )
        },
        |run| &mut run.metrics,
        problem.simulation.accuracy_guard,
    )?;
    if problem.simulation.until == Until::Rest && run.metrics.early_stop.is_none() {
        let mut planes = run.plane_metrics();
        let mut shaft = run.metrics.shaft;
        let spin = spindown::spin_down(
            &rotor,
            problem,
            run.end_state,
            run.thermal,
            scale,
            &mut planes,
            &mut shaft,
        )?;
        let bearings = planes
            .into_iter()
            .zip(two_plane::PLANES)
            .map(|(metrics, plane)| BearingMetrics {
                plane: plane.to_string(),
                metrics,
            })
            .collect();
        return Ok(DropResult {
            metrics: Metrics {
                shaft,
                ..Metrics::worst_of(bearings)
            },
            traces: run.traces,
            spin_down: Some(spin),
        });
    }
    Ok(DropResult {
        metrics: run.metrics,
        traces: run.traces,
        spin_down: None,
    })
}

/// The accuracy guard around the drop `run(scale)` (tolerances times `scale`) whose metrics
/// `metrics` gives, and the scale of the run it returns.
fn guarded<T>(
    run: impl Fn(f64) -> Result<T>,
    metrics: impl Fn(&mut T) -> &mut Metrics,
    guard: AccuracyGuard,
) -> Result<(T, f64)> {
    let mut first = run(1.0)?;
    if guard == AccuracyGuard::Off || !needs_check(metrics(&mut first)) {
        return Ok((first, 1.0));
    }
    let mut cost = Cost::of(metrics(&mut first));
    let mut best = first;
    let mut best_scale = 1.0;
    let mut uncertain = true;
    for scale in GUARD_SCALES {
        // A tighter run that fails (its step budget) leaves the result unsettled.
        let Ok(mut tighter) = run(scale) else {
            break;
        };
        cost.add(metrics(&mut tighter));
        let settled = agree(metrics(&mut best), metrics(&mut tighter));
        best = tighter;
        best_scale = scale;
        if settled {
            uncertain = false;
            break;
        }
    }
    let m = metrics(&mut best);
    cost.write(m);
    if uncertain {
        m.numerically_uncertain = true;
        for b in &mut m.bearings {
            b.metrics.numerically_uncertain = true;
        }
        m.warnings.push(ValidityWarning {
            kind: WarningKind::NumericallyUncertain,
            message: format!(
                "runs with every tolerance {}x and {}x tighter disagree by more than {} % on \
                 the peak force ({:.1} N) or on the whirl class ({}): the result is inside its \
                 numerical noise",
                1.0 / GUARD_SCALES[0],
                1.0 / GUARD_SCALES[1],
                GUARD_AGREEMENT * 100.0,
                m.peak_contact_force_n,
                m.whirl_class.as_str()
            ),
        });
    }
    Ok((best, best_scale))
}

/// The accuracy guard's re-runs: every tolerance (and the step floor) times these.
const GUARD_SCALES: [f64; 2] = [0.1, 0.01];
/// Two runs agree when their peak forces differ by at most this fraction and their whirl
/// classes are the same: the rule that makes a design well-conditioned in docs/accuracy.md.
const GUARD_AGREEMENT: f64 = 2e-3;
/// A whirl window contact fraction this close to a class threshold (0.5, 0.9) is inside the
/// numerical noise: misclassified drops were measured 0.065 off their converged fraction.
const CONTACT_FRACTION_NOISE: f64 = 0.08;
/// Whirl revolutions this close to the one-revolution threshold are inside the noise:
/// bouncing drops were measured up to 0.9 revolutions off their converged count.
const REVOLUTION_NOISE: f64 = 0.5;

/// Whether a drop's figures may not be converged, from the drop alone: its peak lies after
/// the first impact (in the bouncing that follows, where the trajectory depends on every
/// earlier impact, so step errors grow), or its whirl window sits near a class threshold;
/// of a two-plane rotor, at either bearing. Peaks within the first impact were measured
/// within 0.1 % of the converged result over the paper's grid (docs/accuracy.md).
pub fn needs_check(m: &Metrics) -> bool {
    if !m.bearings.is_empty() {
        return m.bearings.iter().any(|b| needs_check(&b.metrics));
    }
    let late_peak = m.first_impact_peak_n < m.peak_contact_force_n;
    let contact = m.whirl_window_contact_fraction;
    let near_contact_threshold = [0.5, 0.9]
        .iter()
        .any(|threshold| (contact - threshold).abs() < CONTACT_FRACTION_NOISE);
    let could_whirl = contact >= 0.5 - CONTACT_FRACTION_NOISE;
    let near_one_revolution = (m.whirl_revolutions.abs() - 1.0).abs() < REVOLUTION_NOISE;
    late_peak || near_contact_threshold || (could_whirl && near_one_revolution)
}

/// Whether two runs of one drop give the same peak force and whirl class, at every bearing.
fn agree(a: &Metrics, b: &Metrics) -> bool {
    let bearings = a
        .bearings
        .iter()
        .zip(&b.bearings)
        .all(|(a, b)| agree(&a.metrics, &b.metrics));
    let scale = a
        .peak_contact_force_n
        .abs()
        .max(b.peak_contact_force_n.abs());
    bearings
        && a.whirl_class == b.whirl_class
        && (a.peak_contact_force_n - b.peak_contact_force_n).abs() <= GUARD_AGREEMENT * scale
}

/// The integration cost of every run of one drop.
#[derive(Debug, Clone, Copy)]
struct Cost {
    accepted: u64,
    rejected: u64,
    rhs: u64,
    wall: f64,
}

impl Cost {
    fn of(m: &Metrics) -> Self {
        Cost {
            accepted: m.steps_accepted,
            rejected: m.steps_rejected,
            rhs: m.rhs_evaluations,
            wall: m.wall_time_s,
        }
    }

    fn add(&mut self, m: &Metrics) {
        self.accepted += m.steps_accepted;
        self.rejected += m.steps_rejected;
        self.rhs += m.rhs_evaluations;
        self.wall += m.wall_time_s;
    }

    /// Writes the cost into `m` and each of its bearings'.
    fn write(&self, m: &mut Metrics) {
        for b in &mut m.bearings {
            self.write(&mut b.metrics);
        }
        m.steps_accepted = self.accepted;
        m.steps_rejected = self.rejected;
        m.rhs_evaluations = self.rhs;
        m.wall_time_s = self.wall;
    }
}

/// The polar moment of inertia of `problem`'s rotor (kg m^2): the flexible rotor's shaft and
/// discs, else `rotor.polar_inertia_kg_m2`.
pub fn polar_inertia(problem: &Problem) -> f64 {
    match &problem.flexible {
        Some(machine) => crate::model::flexible::drop::polar_inertia(&machine.rotor),
        None => problem.rotor.polar_inertia_kg_m2,
    }
}

/// The planar rotor of a problem, as its spin-down carries it on.
struct Planar<'a>(&'a Problem);

impl spindown::Spinning<N, 1> for Planar<'_> {
    const ROTOR_SPIN: usize = idx::ROTOR_SPIN;
    const RACE_SPIN: [usize; 1] = [idx::RACE_SPIN];

    fn plane(&self, _k: usize) -> &Problem {
        self.0
    }

    fn polar_inertia(&self) -> f64 {
        self.0.rotor.polar_inertia_kg_m2
    }

    fn mechanical_energy(&self, y: &State) -> f64 {
        DropModel::new(self.0).mechanical_energy(y)
    }

    fn window(
        &self,
        y: State,
        length: f64,
        scale: f64,
        [thermal]: [Thermal; 1],
    ) -> Result<spindown::Window<N, 1>> {
        let mut windowed = self.0.clone();
        windowed.simulation.duration_s = length;
        let w = measured_drop(&windowed, y, false, scale, thermal, LossBounds::NONE)?;
        Ok(spindown::Window {
            drag_j: [w.metrics.energy.drag_j],
            metrics: [w.metrics],
            end_state: w.end_state,
            thermal: [w.thermal],
            shaft: None,
        })
    }
}

/// One integration of a planar drop: its metrics and trace, and where it left the machine.
#[derive(Debug, Clone)]
pub(crate) struct PlanarRun {
    /// The drop's metrics (without `bearings`).
    pub metrics: Metrics,
    /// Samples at the output interval (empty unless asked for).
    pub trace: Vec<Sample>,
    /// The state at the end of the drop.
    pub end_state: State,
    /// The race and sleeve temperatures at the end of the drop.
    pub thermal: Thermal,
}

/// One integration of the planar drop of `problem` from `y0` with every tolerance and the
/// step floor times `scale`, the race and sleeve starting at the temperatures of `thermal`,
/// ended early once lost by `loss`, and its metrics.
fn measured_drop(
    problem: &Problem,
    y0: State,
    record_trace: bool,
    scale: f64,
    thermal: Thermal,
    loss: LossBounds,
) -> Result<PlanarRun> {
    let steady = SteadyState::of(problem);
    let mut acc = [Accumulator::new(problem).with_loss(loss)];
    let run = integrate_drop(
        &DropModel::new(problem),
        [problem],
        &problem.simulation.scaled(scale),
        y0,
        record_trace,
        [thermal],
        &mut acc,
        |_| {},
    )?;
    let metrics = plane_metrics(
        &run,
        0,
        &acc[0],
        &run.end_state,
        &steady.pre_drop(problem),
        problem,
    );
    let [trace] = run.trace;
    let [thermal] = run.thermal;
    Ok(PlanarRun {
        metrics,
        trace,
        end_state: run.end_state,
        thermal,
    })
}

/// Bearing plane `k`'s metrics once `run` has ended, from its accumulator `acc`, the plane's
/// end state `end` and levitated flags `pre_drop`, `plane` the planar machine it stands for:
/// with the whole drop's cost and energy and the plane's own heat.
fn plane_metrics<const M: usize, const P: usize>(
    run: &Integration<M, P>,
    k: usize,
    acc: &Accumulator,
    end: &State,
    pre_drop: &PreDrop,
    plane: &Problem,
) -> Metrics {
    let mut m = acc.finish(end, pre_drop, run.end_time_s);
    m.steps_accepted = run.stats.accepted;
    m.steps_rejected = run.stats.rejected;
    m.rhs_evaluations = run.stats.rhs_evaluations;
    m.energy = run.energy;
    m.set_heating(plane, &run.thermal[k].heating());
    m.wall_time_s = run.wall_time_s;
    m
}

#[cfg(test)]
mod tests;
