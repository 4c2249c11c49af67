//! One rotor drop integrated: the drop's initial state from the levitated steady state, the
//! drop phase integrated with its divergence check, energy account and temperatures, every
//! accepted step and every located force peak handed to a [`StepObserver`], and an optional
//! sampled time history with its CSV.
//!
//! What is made of the steps (the drop's metrics) is the observer's business: this module
//! knows nothing of it.

use std::cell::Cell;
use std::path::Path;
use std::time::Instant;

use nalgebra::{SVector, Vector2};

use crate::error::StopCause;
use crate::integrator::{integrate, Dense, Flow, OdeSystem, Stats, Step, StepLimits, Tolerances};
use crate::model::energy::{Energy, Ledger, Powers};
use crate::model::levitated::SteadyState;
use crate::model::thermal::Thermal;
use crate::model::{idx, Observables, State, StateKind, N};
use crate::problem::{Problem, Simulation};
use crate::{Error, Result};

mod ode;

/// A penetration this many clearances deep means the run has left any physical meaning.
pub const DIVERGED_PENETRATION_CLEARANCES: f64 = 10.0;

/// One sample of the time history.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    /// Time after the drop (s).
    pub t: f64,
    /// The full state.
    pub y: State,
    /// `F_n` (N).
    pub race_force: f64,
    /// `F_nr` (N).
    pub rotor_sleeve_force: f64,
    /// `F_t` (N).
    pub friction_force: f64,
    /// Slip velocity (m/s).
    pub slip_velocity: f64,
    /// Rolling without slip.
    pub stick: bool,
    /// CB stiffness along X and Y (N/m).
    pub bearing_stiffness: Vector2<f64>,
}

/// The drop's initial state (docs/model.md "Levitated phase"): rotor and sleeve at the drop instant, spinning at
/// the levitated speed; the race at rest at the origin.
pub fn initial_state(problem: &Problem, steady: &SteadyState) -> State {
    let instant = steady.drop_instant(problem.amb.drop_phase_deg.to_radians());
    let mut y = State::zeros();
    for (i, v) in [
        (idx::ROTOR, instant.rotor_position),
        (idx::SLEEVE, instant.sleeve_position),
        (idx::ROTOR_V, instant.rotor_velocity),
        (idx::SLEEVE_V, instant.sleeve_velocity),
    ] {
        y[i] = v.x;
        y[i + 1] = v.y;
    }
    y[idx::ROTOR_ANGLE] = instant.spin_angle;
    y[idx::ROTOR_SPIN] = problem.spin_speed_rad_per_s();
    y
}

/// What is told of a drop while it is integrated: every accepted step, and every race-force
/// peak located between step ends.
pub trait StepObserver {
    /// The accepted step `[t0, t1]` ends in state `y` with forces `obs`; the initial state
    /// comes as the step `[0, 0]`.
    fn step(&mut self, t0: f64, t1: f64, y: &State, obs: &Observables);

    /// Whether the race force `f_n` at the step end `t` may be a peak that matters: only then
    /// is the peak located on the continuous extension around it.
    fn holds_peak(&self, t: f64, f_n: f64) -> bool;

    /// The race-force peak `f_n` located at time `t` between two step ends, in state `y`
    /// with forces `obs`.
    fn peak(&mut self, t: f64, f_n: f64, y: &State, obs: &Observables);

    /// Whether the observer has its answer: the drop has already lost by the bounds its
    /// caller gave, so the rest of it need not be integrated.
    fn lost(&self) -> bool;
}

/// A drop's equations as the simulation integrates them: a state of `M` entries carried on
/// `P` bearing planes, each of which the observers see as a planar drop.
pub trait DropSystem<const M: usize, const P: usize>: OdeSystem<M> {
    /// The state derivative and each plane's forces.
    fn forces(&self, y: &SVector<f64, M>) -> (SVector<f64, M>, [Observables; P]);

    /// Plane `k` of state `y` as a planar drop state: the rotor axis, sleeve and race at that
    /// plane, with the rotor's spin.
    fn plane_state(&self, y: &SVector<f64, M>, k: usize) -> State;

    /// Total mechanical energy (J).
    fn mechanical_energy(&self, y: &SVector<f64, M>) -> f64;

    /// The kind of state entry `i`, for its absolute tolerance.
    fn state_kind(i: usize) -> StateKind;

    /// Each plane's dissipations and unstored works (W), with `dy` and `obs` what
    /// [`DropSystem::forces`] gives for `y`; the rotor's unbalance power goes to the first.
    fn powers(
        &self,
        y: &SVector<f64, M>,
        dy: &SVector<f64, M>,
        obs: &[Observables; P],
    ) -> [Powers; P];
}

/// What one integration of the drop phase leaves besides what its observers took in.
#[derive(Debug, Clone)]
pub struct Integration<const M: usize, const P: usize> {
    /// The state at the end of the drop.
    pub end_state: SVector<f64, M>,
    /// Time of the end of the drop (s): `simulation.duration_s`, or earlier when an observer
    /// had lost ([`StepObserver::lost`]).
    pub end_time_s: f64,
    /// Each plane's samples at the output interval (empty unless asked for).
    pub trace: [Vec<Sample>; P],
    /// The energy account of the whole drop.
    pub energy: Energy,
    /// Each plane's dissipations and unstored works over the drop (J), the rotor's unbalance
    /// work in the first.
    pub plane_work: [Powers; P],
    /// Each plane's race and sleeve temperatures at the end of the drop.
    pub thermal: [Thermal; P],
    /// Steps accepted and rejected, and right-hand sides evaluated, counting each force
    /// evaluation that locates a peak or weighs the energy as one.
    pub stats: Stats,
    /// Wall-clock time of the integration (s).
    pub wall_time_s: f64,
}

/// The error tolerances of `sim` for a state whose entry `i` is of kind `kind(i)`.
pub fn tolerances<const M: usize>(
    sim: &Simulation,
    kind: impl Fn(usize) -> StateKind,
) -> Tolerances<M> {
    Tolerances {
        rtol: sim.rtol,
        atol: SVector::from_fn(|i, _| match kind(i) {
            StateKind::Position => sim.atol_position_m,
            StateKind::Angle => sim.atol_angle_rad,
            StateKind::Velocity => sim.atol_velocity_m_per_s,
            StateKind::Spin => sim.atol_spin_rad_per_s,
        }),
    }
}

/// The step limits of `sim`; the first trial step is 0.1 us, short beside any impact.
pub fn step_limits(sim: &Simulation) -> StepLimits {
    StepLimits {
        initial: sim.max_step_s.min(1e-7),
        max: sim.max_step_s,
        min: sim.min_step_s,
        max_steps: sim.max_steps,
    }
}

/// Integrates the drop phase of `system` from `y0` with the tolerances and step limits of
/// `sim`, plane `k` being the planar machine `planes[k]` with its race and sleeve starting at
/// the temperatures of `thermal[k]`, and telling `observers[k]` of its accepted steps and
/// located peaks, and `watch` of the whole state at the start and at every accepted step's
/// end. The drop ends early, at the step where an observer has lost.
#[allow(clippy::too_many_arguments)]
pub fn integrate_drop<const M: usize, const P: usize, S, O>(
    system: &S,
    planes: [&Problem; P],
    sim: &Simulation,
    y0: SVector<f64, M>,
    record_trace: bool,
    thermal: [Thermal; P],
    observers: &mut [O; P],
    mut watch: impl FnMut(&SVector<f64, M>),
) -> Result<Integration<M, P>>
where
    S: DropSystem<M, P>,
    O: StepObserver,
{
    let duration = sim.duration_s;
    let tolerances = tolerances(sim, S::state_kind);
    let limits = step_limits(sim);
    let diverged = planes.map(|p| {
        (
            DIVERGED_PENETRATION_CLEARANCES * p.sleeve.race_clearance_m,
            DIVERGED_PENETRATION_CLEARANCES * p.buffer.rotor_clearance_m,
        )
    });

    let mut trace: [Vec<Sample>; P] = std::array::from_fn(|_| Vec::new());
    let mut next_sample = 0usize;
    if record_trace {
        sample_planes(system, 0.0, &y0, &mut trace);
        next_sample = 1;
    }
    // The drop starts in contact when the levitated sleeve already sags into the race
    // (pre-drop contact): the force is then largest at t = 0 itself, before any step ends.
    let (dy0, f0) = system.forces(&y0);
    watch(&y0);
    for (k, observer) in observers.iter_mut().enumerate() {
        observer.step(0.0, 0.0, &system.plane_state(&y0, k), &f0[k]);
    }
    let start_powers = system.powers(&y0, &dy0, &f0);
    // One ledger per plane, for its heat; the first holds the machine's energy.
    let mut ledgers: [Ledger; P] = std::array::from_fn(|k| {
        let initial = if k == 0 {
            system.mechanical_energy(&y0)
        } else {
            0.0
        };
        Ledger::new(initial, start_powers[k])
    });
    let mut thermal = thermal;
    let mut peaks = PeakFinder::<M, P>::new(&f0);
    // One force evaluation per step, at its midpoint, for the energy account's quadrature.
    let mut energy_evaluations = 0u64;
    let mut end_time_s = duration;
    let started = Instant::now();
    let stepped = Remembering::new(system);
    let outcome = integrate(&stepped, 0.0, y0, duration, limits, &tolerances, |step| {
        let (dy1, obs) = stepped.forces(step.y1);
        let y_mid = step.interpolate(0.5 * (step.t0 + step.t1));
        let (dy_mid, obs_mid) = system.forces(&y_mid);
        energy_evaluations += 1;
        let middle = system.powers(&y_mid, &dy_mid, &obs_mid);
        let end = system.powers(step.y1, &dy1, &obs);
        for k in 0..P {
            let work = ledgers[k].step(step.t1 - step.t0, &middle[k], &end[k]);
            thermal[k].step(step.t1 - step.t0, &work);
        }
        peaks.after_step(system, step, &obs, observers);
        divergence(&obs, &diverged, step.t1)?;
        if record_trace {
            loop {
                let t = next_sample as f64 * sim.output_interval_s;
                if t > step.t1 || t > duration {
                    break;
                }
                sample_planes(system, t, &step.interpolate(t), &mut trace);
                next_sample += 1;
            }
        }
        watch(step.y1);
        for (k, observer) in observers.iter_mut().enumerate() {
            observer.step(step.t0, step.t1, &system.plane_state(step.y1, k), &obs[k]);
        }
        if observers.iter().any(|o| o.lost()) {
            end_time_s = step.t1;
            return Ok(Flow::Stop);
        }
        Ok(Flow::Continue)
    });
    let wall_time_s = started.elapsed().as_secs_f64();
    let (end_state, stats) = outcome.map_err(Error::Simulation)?;
    let plane_work = ledgers.map(|l| l.work());
    let (first, others) = ledgers
        .split_first_mut()
        .expect("a drop has a bearing plane");
    for other in others.iter() {
        first.absorb(other);
    }
    Ok(Integration {
        end_state,
        end_time_s,
        trace,
        energy: first.finish(system.mechanical_energy(&end_state)),
        plane_work,
        thermal,
        stats: Stats {
            // Each force evaluation locating a peak costs about one right-hand side.
            rhs_evaluations: stats.rhs_evaluations + peaks.evaluations + energy_evaluations,
            ..stats
        },
        wall_time_s,
    })
}

/// A drop's system as the integrator steps it, keeping the forces of its latest evaluation at
/// a step's end. The last stage of a Dormand-Prince step is evaluated at the step's end
/// (FSAL), so the forces there come without evaluating them again: one evaluation of about
/// nine per accepted step.
struct Remembering<'a, S, const M: usize, const P: usize> {
    system: &'a S,
    latest: Cell<Option<Evaluation<M, P>>>,
}

/// One evaluation of a drop's system: the state, its derivative and each plane's forces.
#[derive(Clone, Copy)]
struct Evaluation<const M: usize, const P: usize> {
    y: SVector<f64, M>,
    dy: SVector<f64, M>,
    obs: [Observables; P],
}

impl<'a, const M: usize, const P: usize, S: DropSystem<M, P>> Remembering<'a, S, M, P> {
    fn new(system: &'a S) -> Self {
        Remembering {
            system,
            latest: Cell::new(None),
        }
    }

    /// The derivative and forces at `y`: the latest step end's when it was at `y` itself.
    fn forces(&self, y: &SVector<f64, M>) -> (SVector<f64, M>, [Observables; P]) {
        match self.latest.get() {
            Some(latest) if latest.y == *y => (latest.dy, latest.obs),
            _ => self.system.forces(y),
        }
    }
}

impl<const M: usize, const P: usize, S: DropSystem<M, P>> OdeSystem<M>
    for Remembering<'_, S, M, P>
{
    #[inline]
    fn rhs(&self, t: f64, y: &SVector<f64, M>) -> SVector<f64, M> {
        self.system.rhs(t, y)
    }

    fn rhs_at_step_end(&self, _t: f64, y: &SVector<f64, M>) -> SVector<f64, M> {
        let (dy, obs) = self.system.forces(y);
        self.latest.set(Some(Evaluation { y: *y, dy, obs }));
        dy
    }
}

/// Appends each plane's sample of `system` in state `y` at time `t` to its trace.
fn sample_planes<const M: usize, const P: usize, S: DropSystem<M, P>>(
    system: &S,
    t: f64,
    y: &SVector<f64, M>,
    trace: &mut [Vec<Sample>; P],
) {
    let obs = system.forces(y).1;
    for (k, plane) in trace.iter_mut().enumerate() {
        let o = &obs[k];
        plane.push(Sample {
            t,
            y: system.plane_state(y, k),
            race_force: o.race_force,
            rotor_sleeve_force: o.buffer_contact_force,
            friction_force: o.friction_force,
            slip_velocity: o.slip_velocity,
            stick: o.stick,
            bearing_stiffness: o.bearing_stiffness,
        });
    }
}

/// The stop of a drop whose race or buffer penetration at step end `t` passed its plane's
/// divergence limit (`limits`, race and buffer, m): a diverging solution, not a drop.
fn divergence<const P: usize>(
    obs: &[Observables; P],
    limits: &[(f64, f64); P],
    t: f64,
) -> std::result::Result<(), StopCause> {
    for (o, &(diverged_race, diverged_buffer)) in obs.iter().zip(limits) {
        let buffer_penetration = o.buffer_gap.map_or(0.0, |g| g.penetration);
        for (penetration_m, limit_m) in [
            (o.race_gap.penetration, diverged_race),
            (buffer_penetration, diverged_buffer),
        ] {
            if penetration_m > limit_m {
                return Err(StopCause::Diverged {
                    t,
                    penetration_m,
                    limit_m,
                });
            }
        }
    }
    Ok(())
}

/// Finds each plane's force peaks between step ends and hands them to its observer.
struct PeakFinder<const M: usize, const P: usize> {
    /// F_n at the last two step ends of each plane: a step end where F_n rose and then falls
    /// brackets a peak between the step ends around it.
    forces: [(f64, f64); P],
    /// The last step's extension.
    previous: Option<Dense<M>>,
    /// Force evaluations spent locating peaks.
    evaluations: u64,
}

impl<const M: usize, const P: usize> PeakFinder<M, P> {
    /// Before the first step, with the forces `f0` at the drop's start.
    fn new(f0: &[Observables; P]) -> Self {
        PeakFinder {
            forces: std::array::from_fn(|k| (0.0, f0[k].race_force)),
            previous: None,
            evaluations: 0,
        }
    }

    /// After the accepted `step` of `system` with forces `obs` at its end: locates a peak
    /// the step's start brackets, on each plane whose observer `holds_peak` there.
    fn after_step<S: DropSystem<M, P>, O: StepObserver>(
        &mut self,
        system: &S,
        step: &Step<'_, M>,
        obs: &[Observables; P],
        observers: &mut [O; P],
    ) {
        for k in 0..P {
            let (before, at_t0) = self.forces[k];
            if let Some(prev) = self.previous.as_ref().filter(|_| {
                at_t0 > before
                    && at_t0 >= obs[k].race_force
                    && observers[k].holds_peak(step.t0, at_t0)
            }) {
                let here = step.dense();
                let (t, f_n) = locate_peak(prev, &here, |y| {
                    self.evaluations += 1;
                    system.forces(y).1[k].race_force
                });
                let y_peak = if t < here.t0 {
                    prev.interpolate(t)
                } else {
                    here.interpolate(t)
                };
                self.evaluations += 1;
                let at_peak = system.forces(&y_peak).1;
                observers[k].peak(t, f_n, &system.plane_state(&y_peak, k), &at_peak[k]);
            }
            self.forces[k] = (at_t0, obs[k].race_force);
        }
        self.previous = Some(step.dense());
    }
}

/// Golden-section iterations locating a peak: they shrink its bracket of two steps by
/// 0.618^40 = 4e-9, far below where the force's curvature could show in its value.
const PEAK_ITERATIONS: usize = 40;

/// The largest `force` on the continuous extension over the two steps `first` and `second`
/// (consecutive: `first.t1 == second.t0`), by golden-section search: the time and the force.
/// Never below the force at their common end, where the search starts.
fn locate_peak<const M: usize>(
    first: &Dense<M>,
    second: &Dense<M>,
    mut force: impl FnMut(&SVector<f64, M>) -> f64,
) -> (f64, f64) {
    let mut at = |t: f64| {
        let y = if t < second.t0 {
            first.interpolate(t)
        } else {
            second.interpolate(t)
        };
        force(&y)
    };
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (first.t0, second.t1);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (at(c), at(d));
    for _ in 0..PEAK_ITERATIONS {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = at(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = at(d);
        }
    }
    let middle = second.t0;
    [(c, fc), (d, fd), (middle, at(middle))].into_iter().fold(
        (middle, f64::NEG_INFINITY),
        |best, p| if p.1 > best.1 { p } else { best },
    )
}

/// Column names of the trace CSV, units in each name.
pub const TRACE_HEADER: [&str; 25] = [
    "t_s",
    "rotor_x_m",
    "rotor_y_m",
    "sleeve_x_m",
    "sleeve_y_m",
    "race_x_m",
    "race_y_m",
    "rotor_angle_rad",
    "race_angle_rad",
    "rotor_vx_m_per_s",
    "rotor_vy_m_per_s",
    "sleeve_vx_m_per_s",
    "sleeve_vy_m_per_s",
    "race_vx_m_per_s",
    "race_vy_m_per_s",
    "rotor_spin_rad_per_s",
    "race_spin_rad_per_s",
    "race_force_n",
    "rotor_sleeve_force_n",
    "friction_force_n",
    "slip_velocity_m_per_s",
    "stick",
    "cb_stiffness_x_n_per_m",
    "cb_stiffness_y_n_per_m",
    "sleeve_angle_rad",
];

/// What every trace CSV begins with (its first column), so that only a trace is replaced by
/// one.
const TRACE_KIND: crate::files::Kind = crate::files::Kind {
    name: "a rotordrop trace CSV",
    begins_with: "t_s,",
};

/// Begins writing a trace CSV at `path`: refused unless it is missing, empty or a trace; its
/// lock is held until [`write_trace`] is done, so that two runs never write one trace.
pub fn begin_trace(path: &Path) -> Result<crate::files::Replacement> {
    crate::files::Replacement::begin(path, TRACE_KIND)
}

/// Writes the traces of a drop's bearing planes (each with its plane name, sampled at the
/// same times) as CSV: one plane's under [`TRACE_HEADER`], more with every column but `t_s`
/// named `{plane}_{column}`. The file appears complete or not at all.
pub fn write_trace(out: crate::files::Replacement, planes: &[(&str, &[Sample])]) -> Result<()> {
    out.commit(|out| {
        let mut header = vec![TRACE_HEADER[0].to_string()];
        for (plane, _) in planes {
            header.extend(TRACE_HEADER[1..].iter().map(|c| match planes.len() {
                1 => c.to_string(),
                _ => format!("{plane}_{c}"),
            }));
        }
        writeln!(out, "{}", header.join(","))?;
        let rows = planes.iter().map(|(_, t)| t.len()).min().unwrap_or(0);
        for i in 0..rows {
            let mut row = String::with_capacity(400 * planes.len());
            row.push_str(&format!("{:.9e}", planes[0].1[i].t));
            for (_, trace) in planes {
                push_sample(&mut row, &trace[i]);
            }
            writeln!(out, "{row}")?;
        }
        Ok(())
    })
}

/// Appends the columns of sample `s` after `t_s` to a CSV row.
fn push_sample(row: &mut String, s: &Sample) {
    for i in 0..N {
        row.push_str(&format!(",{:.9e}", s.y[i]));
    }
    let d = Vector2::new(
        s.y[idx::SLEEVE] - s.y[idx::RACE],
        s.y[idx::SLEEVE + 1] - s.y[idx::RACE + 1],
    );
    row.push_str(&format!(
        ",{:.9e},{:.9e},{:.9e},{:.9e},{},{:.9e},{:.9e},{:.9e}",
        s.race_force,
        s.rotor_sleeve_force,
        s.friction_force,
        s.slip_velocity,
        u8::from(s.stick),
        s.bearing_stiffness.x,
        s.bearing_stiffness.y,
        d.y.atan2(d.x),
    ));
}
