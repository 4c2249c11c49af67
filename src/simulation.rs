//! One rotor drop end to end: levitated steady state, drop instant, integration of the drop
//! phase with metrics from every accepted step and an optional sampled time history.

use std::io::Write;
use std::path::Path;
use std::time::Instant;

use nalgebra::Vector2;

use crate::error::StopCause;
use crate::integrator::{integrate, Dense, StepLimits, Tolerances};
use crate::metrics::{Accumulator, Metrics, ValidityWarning, WarningKind};
use crate::model::energy::Ledger;
use crate::model::levitated::SteadyState;
use crate::model::thermal::Thermal;
use crate::model::{idx, state_kind, DropModel, State, StateKind, N};
use crate::problem::{AccuracyGuard, Problem, Until};
use crate::{Error, Result};

pub mod spindown;

pub use spindown::{SpinDown, SpinPoint};

/// A penetration this many clearances deep means the run has left any physical meaning.
const DIVERGED_PENETRATION_CLEARANCES: f64 = 10.0;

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

/// The result of one drop.
#[derive(Debug, Clone)]
pub struct DropResult {
    /// The drop's metrics.
    pub metrics: Metrics,
    /// The levitated steady state it started from.
    pub steady: SteadyState,
    /// Samples at the output interval (empty unless asked for).
    pub trace: Vec<Sample>,
    /// The state at the end of the drop.
    pub end_state: State,
    /// The race and sleeve temperatures at the end of the drop.
    pub thermal: Thermal,
    /// The spin-down after the drop, with `simulation.until = "rest"`.
    pub spin_down: Option<SpinDown>,
}

/// The drop's initial state (MODEL.md 2): rotor and sleeve at the drop instant, spinning at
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

/// Simulates the drop of `problem` from its levitated steady state.
pub fn simulate(problem: &Problem, record_trace: bool) -> Result<DropResult> {
    let steady = SteadyState::of(problem);
    simulate_from(problem, initial_state(problem, &steady), record_trace)
}

/// Simulates the drop phase of `problem` from an arbitrary state `y0` (for studies that
/// start elsewhere than the levitated orbit); the pre-drop flags describe the problem's
/// levitated orbit.
///
/// With `simulation.accuracy_guard = "rerun"`, a drop whose figures may not be converged
/// (see [`needs_check`]) is run again with every tolerance 10x tighter; when those two
/// disagree, 100x tighter, and the result is `numerically_uncertain` when the 10x and 100x
/// runs still disagree. The returned metrics are those of the tightest run, with the cost of
/// every run.
///
/// With `simulation.until = "rest"` the spin-down follows, from the end of the returned run
/// at its tolerances (see [`spindown`]).
pub fn simulate_from(problem: &Problem, y0: State, record_trace: bool) -> Result<DropResult> {
    let (mut result, scale) = guarded_drop(problem, y0, record_trace)?;
    if problem.simulation.until == Until::Rest {
        let wall = Instant::now();
        let spin = spindown::spin_down(
            problem,
            result.end_state,
            result.thermal,
            scale,
            &mut result.metrics,
        )?;
        // The windows' own wall times are inside this.
        result.metrics.wall_time_s += wall.elapsed().as_secs_f64();
        result.spin_down = Some(spin);
    }
    Ok(result)
}

/// The drop with the accuracy guard, and the tolerance scale of the run it returns.
fn guarded_drop(problem: &Problem, y0: State, record_trace: bool) -> Result<(DropResult, f64)> {
    let thermal = Thermal::new(problem);
    let first = integrate_drop(problem, y0, record_trace, 1.0, thermal)?;
    if problem.simulation.accuracy_guard == AccuracyGuard::Off || !needs_check(&first.metrics) {
        return Ok((first, 1.0));
    }
    let mut cost = Cost::of(&first.metrics);
    let mut best = first;
    let mut best_scale = 1.0;
    let mut uncertain = true;
    for scale in GUARD_SCALES {
        // A tighter run that fails (its step budget) leaves the result unsettled.
        let Ok(tighter) = integrate_drop(problem, y0, record_trace, scale, thermal) else {
            break;
        };
        cost.add(&tighter.metrics);
        let settled = agree(&best.metrics, &tighter.metrics);
        best = tighter;
        best_scale = scale;
        if settled {
            uncertain = false;
            break;
        }
    }
    cost.write(&mut best.metrics);
    if uncertain {
        best.metrics.numerically_uncertain = true;
        best.metrics.warnings.push(ValidityWarning {
            kind: WarningKind::NumericallyUncertain,
            message: format!(
                "runs with every tolerance {}x and {}x tighter disagree by more than {} % on \
                 the peak force ({:.1} N) or on the whirl class ({}): the result is inside its \
                 numerical noise",
                1.0 / GUARD_SCALES[0],
                1.0 / GUARD_SCALES[1],
                GUARD_AGREEMENT * 100.0,
                best.metrics.peak_contact_force_n,
                best.metrics.whirl_class.as_str()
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
/// earlier impact, so step errors grow), or its whirl window sits near a class threshold.
/// Peaks within the first impact were measured within 0.1 % of the converged result over
/// the paper's grid (docs/accuracy.md).
pub fn needs_check(m: &Metrics) -> bool {
    let late_peak = m.first_impact_peak_n < m.peak_contact_force_n;
    let contact = m.whirl_window_contact_fraction;
    let near_contact_threshold = [0.5, 0.9]
        .iter()
        .any(|threshold| (contact - threshold).abs() < CONTACT_FRACTION_NOISE);
    let could_whirl = contact >= 0.5 - CONTACT_FRACTION_NOISE;
    let near_one_revolution = (m.whirl_revolutions.abs() - 1.0).abs() < REVOLUTION_NOISE;
    late_peak || near_contact_threshold || (could_whirl && near_one_revolution)
}

/// Whether two runs of one drop give the same peak force and whirl class.
fn agree(a: &Metrics, b: &Metrics) -> bool {
    let scale = a
        .peak_contact_force_n
        .abs()
        .max(b.peak_contact_force_n.abs());
    a.whirl_class == b.whirl_class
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

    fn write(&self, m: &mut Metrics) {
        m.steps_accepted = self.accepted;
        m.steps_rejected = self.rejected;
        m.rhs_evaluations = self.rhs;
        m.wall_time_s = self.wall;
    }
}

/// One integration of the drop with every tolerance and the step floor times `scale`, the
/// race and sleeve starting at the temperatures of `thermal`.
fn integrate_drop(
    problem: &Problem,
    y0: State,
    record_trace: bool,
    scale: f64,
    thermal: Thermal,
) -> Result<DropResult> {
    let steady = SteadyState::of(problem);
    let model = DropModel::new(problem);
    let sim = &problem.simulation.scaled(scale);
    let duration = sim.duration_s;
    let tolerances = Tolerances {
        rtol: sim.rtol,
        atol: State::from_fn(|i, _| match state_kind(i) {
            StateKind::Position => sim.atol_position_m,
            StateKind::Angle => sim.atol_angle_rad,
            StateKind::Velocity => sim.atol_velocity_m_per_s,
            StateKind::Spin => sim.atol_spin_rad_per_s,
        }),
    };
    let limits = StepLimits {
        initial: sim.max_step_s.min(1e-7),
        max: sim.max_step_s,
        min: sim.min_step_s,
        max_steps: sim.max_steps,
    };
    let diverged_race = DIVERGED_PENETRATION_CLEARANCES * problem.sleeve.race_clearance_m;
    let diverged_buffer = DIVERGED_PENETRATION_CLEARANCES * problem.buffer.rotor_clearance_m;

    let mut acc = Accumulator::new(problem);
    let mut trace = Vec::new();
    let sample = |t: f64, y: &State| {
        let obs = model.evaluate(y).1;
        Sample {
            t,
            y: *y,
            race_force: obs.race_force,
            rotor_sleeve_force: obs.buffer_contact_force,
            friction_force: obs.friction_force,
            slip_velocity: obs.slip_velocity,
            stick: obs.stick,
            bearing_stiffness: obs.bearing_stiffness,
        }
    };
    let mut next_sample = 0usize;
    if record_trace {
        trace.push(sample(0.0, &y0));
        next_sample = 1;
    }
    // The drop starts in contact when the levitated sleeve already sags into the race
    // (pre-drop contact): the force is then largest at t = 0 itself, before any step ends.
    let (dy0, f0) = model.evaluate(&y0);
    acc.step(0.0, 0.0, &y0, &f0);
    let mut ledger = Ledger::new(model.mechanical_energy(&y0), model.powers(&y0, &dy0, &f0));
    let mut thermal = thermal;
    // F_n at the last two step ends and the last step's extension: a step end where F_n
    // rose and then falls brackets a peak between the step ends around it.
    let mut forces = (0.0, f0.race_force);
    let mut previous: Option<Dense<N>> = None;
    let mut peak_evaluations = 0u64;
    // One force evaluation per step, at its midpoint, for the energy account's quadrature.
    let mut energy_evaluations = 0u64;
    let started = Instant::now();
    let outcome = integrate(&model, 0.0, y0, duration, limits, &tolerances, |step| {
        let (dy1, obs) = model.evaluate(step.y1);
        let y_mid = step.interpolate(0.5 * (step.t0 + step.t1));
        let (dy_mid, obs_mid) = model.evaluate(&y_mid);
        energy_evaluations += 1;
        let work = ledger.step(
            step.t1 - step.t0,
            &model.powers(&y_mid, &dy_mid, &obs_mid),
            &model.powers(step.y1, &dy1, &obs),
        );
        thermal.step(step.t1 - step.t0, &work);
        let (before, at_t0) = forces;
        if let Some(prev) = previous
            .filter(|_| at_t0 > before && at_t0 >= obs.race_force && acc.holds_peak(step.t0, at_t0))
        {
            let here = step.dense();
            let (t, f_n) = locate_peak(&prev, &here, |y| {
                peak_evaluations += 1;
                model.evaluate(y).1.race_force
            });
            acc.force_at(t, f_n);
            let y_peak = if t < here.t0 {
                prev.interpolate(t)
            } else {
                here.interpolate(t)
            };
            peak_evaluations += 1;
            acc.ball_load_at(&y_peak, &model.evaluate(&y_peak).1);
        }
        forces = (at_t0, obs.race_force);
        previous = Some(step.dense());
        let buffer_penetration = obs.buffer_gap.map_or(0.0, |g| g.penetration);
        for (penetration_m, limit_m) in [
            (obs.race_gap.penetration, diverged_race),
            (buffer_penetration, diverged_buffer),
        ] {
            if penetration_m > limit_m {
                return Err(StopCause::Diverged {
                    t: step.t1,
                    penetration_m,
                    limit_m,
                });
            }
        }
        if record_trace {
            loop {
                let t = next_sample as f64 * sim.output_interval_s;
                if t > step.t1 || t > duration {
                    break;
                }
                trace.push(sample(t, &step.interpolate(t)));
                next_sample += 1;
            }
        }
        acc.step(step.t0, step.t1, step.y1, &obs);
        Ok(())
    });
    let wall = started.elapsed().as_secs_f64();
    let (y_end, stats) = outcome.map_err(Error::Simulation)?;
    let mut metrics = acc.finish(&y_end, &steady.pre_drop(problem), duration);
    metrics.steps_accepted = stats.accepted;
    metrics.steps_rejected = stats.rejected;
    // Each force evaluation locating a peak costs about one right-hand side.
    metrics.rhs_evaluations = stats.rhs_evaluations + peak_evaluations + energy_evaluations;
    metrics.energy = ledger.finish(model.mechanical_energy(&y_end));
    metrics.set_heating(problem, &thermal.heating());
    metrics.wall_time_s = wall;
    Ok(DropResult {
        metrics,
        steady,
        trace,
        end_state: y_end,
        thermal,
        spin_down: None,
    })
}

/// Golden-section iterations locating a peak: they shrink its bracket of two steps by
/// 0.618^40 = 4e-9, far below where the force's curvature could show in its value.
const PEAK_ITERATIONS: usize = 40;

/// The largest `force` on the continuous extension over the two steps `first` and `second`
/// (consecutive: `first.t1 == second.t0`), by golden-section search: the time and the force.
/// Never below the force at their common end, where the search starts.
fn locate_peak(
    first: &Dense<N>,
    second: &Dense<N>,
    mut force: impl FnMut(&State) -> f64,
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

/// Writes the trace as CSV; the file appears complete or not at all (written beside, then
/// renamed).
pub fn write_trace(path: &Path, trace: &[Sample]) -> Result<()> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let partial = path.with_extension("csv.partial");
    let file = std::fs::File::create(&partial).map_err(io)?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(out, "{}", TRACE_HEADER.join(",")).map_err(io)?;
    for s in trace {
        let mut row = String::with_capacity(400);
        row.push_str(&format!("{:.9e}", s.t));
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
        writeln!(out, "{row}").map_err(io)?;
    }
    out.flush().map_err(io)?;
    drop(out);
    std::fs::rename(&partial, path).map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problem::ProblemDoc;

    /// A buffer so soft that the levitated sleeve sags 0.39 mm into a 0.125 mm race clearance.
    fn sagging_sleeve() -> Problem {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/problems/paper.toml");
        let mut doc = ProblemDoc::load(Path::new(path)).expect("bundled problem loads");
        for (key, value) in [
            ("buffer.stiffness_n_per_m", 1e4),
            ("buffer.damping_n_s_per_m", 500.0),
            ("rotor.speed_rpm", 20000.0),
            ("simulation.duration_s", 0.01),
        ] {
            doc.set_f64(key, value, "test").expect("valid override");
        }
        doc.resolve().expect("valid problem")
    }

    #[test]
    fn a_drop_that_starts_in_contact_peaks_at_the_initial_contact_force() {
        let problem = sagging_sleeve();
        let steady = SteadyState::of(&problem);
        let y0 = initial_state(&problem, &steady);
        // Eq. 10 written out afresh: K_c delta^(10/9) (1 + 1.5 alpha delta').
        let d = Vector2::new(y0[idx::SLEEVE], y0[idx::SLEEVE + 1]);
        let v = Vector2::new(y0[idx::SLEEVE_V], y0[idx::SLEEVE_V + 1]);
        let delta = d.norm() - problem.sleeve.race_clearance_m;
        let rate = v.dot(&d) / d.norm();
        let contact = &problem.contact;
        let f0 = contact.stiffness_n_per_m10_9
            * delta.powf(10.0 / 9.0)
            * (1.0 + 1.5 * contact.damping_alpha_s_per_m * rate);
        assert!(delta > 3e-4, "the sleeve starts {delta:.3e} m deep");
        let metrics = simulate(&problem, false).expect("drop runs").metrics;
        assert!(metrics.pre_drop_contact);
        // The peak is the force at t = 0 (82.39 kN), whatever the tolerance: without the
        // initial state it was the force at the end of the first step, 78.1 kN.
        assert!(
            (metrics.peak_contact_force_n - f0).abs() <= 1e-9 * f0,
            "peak {} N against F_n(0) = {f0} N",
            metrics.peak_contact_force_n
        );
        assert_eq!(metrics.peak_contact_force_time_s, 0.0);
        assert_eq!(metrics.first_impact_peak_n, metrics.peak_contact_force_n);
    }
}
