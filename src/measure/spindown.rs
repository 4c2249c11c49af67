//! The whole spin-down after a drop (`simulation.until = "rest"`): full dynamics where the
//! motion may change, an averaged spin-down model where it rolls or rocks steadily
//! (docs/model.md, "Spin-down").
//!
//! After the drop, the run alternates a full-dynamics check (a settling window, then a
//! measuring window) with an averaged interval. The measuring window gives the mean spin
//! decelerations of rotor and race; the averaged interval carries both speeds on at those
//! decelerations, with the friction and drag energy and heat they imply, and stops before the
//! slip would change sign, before the speed changes by more than `MAX_SPEED_CHANGE`, at the
//! check interval, or at the rest speed. A check whose motion is not steady (whirl, bouncing)
//! is followed by more full dynamics instead of an averaged interval.

use std::time::Instant;

use nalgebra::SVector;
use serde::{Deserialize, Serialize};

use crate::error::StopCause;
use crate::metrics::{Metrics, WhirlClass};
use crate::model::brake::Brake;
use crate::model::energy::{Energy, Powers};
use crate::model::flexible::ShaftFigures;
use crate::model::thermal::Thermal;
use crate::problem::Problem;
use crate::Result;

/// Largest change of the rotor speed over one averaged interval, as a fraction of it: the
/// decelerations come from a window at the interval's start, and the drag torque follows the
/// speed as `n^(2/3)`, so 2 % holds the torque within 1.4 % of the window's over it.
const MAX_SPEED_CHANGE: f64 = 0.02;
/// Full-dynamics time after a restart before measuring (s): the unbalance orbit and the
/// contact settle to the new speed within a few ms.
const SETTLE_S: f64 = 0.01;
/// Full-dynamics time that measures the decelerations and classifies the motion (s).
const MEASURE_S: f64 = 0.02;
/// Fraction of the time to the slip's sign change an averaged interval may take: the
/// transition to rolling is left to the full dynamics.
const SLIP_MARGIN: f64 = 0.8;
/// A spin-down still turning after this long (s) has stopped decelerating: an error rather
/// than a run without end.
const MAX_SPIN_DOWN_S: f64 = 36_000.0;

/// One point of the spin-down curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpinPoint {
    /// Time after the drop (s).
    pub t_s: f64,
    /// Rotor speed (rad/s).
    pub rotor_rad_per_s: f64,
    /// Each bearing plane's race, in the order of the drop's `bearings`.
    pub races: Vec<RacePoint>,
    /// Whether the stretch ending here was averaged (false: full dynamics).
    pub averaged: bool,
}

/// One bearing plane's race at a point of the spin-down curve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RacePoint {
    /// Inner-race speed (rad/s).
    pub race_rad_per_s: f64,
    /// Race temperature rise (K).
    pub race_rise_k: f64,
    /// Sleeve temperature rise (K).
    pub sleeve_rise_k: f64,
}

/// What the spin-down adds to a drop's metrics.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SpinDown {
    /// Time from the drop until the rotor falls to the rest speed (s).
    pub spin_down_time_s: f64,
    /// Start of the first full-dynamics window (or the drop's whirl window) classified as
    /// forward or backward whirl (s).
    pub whirl_onset_s: Option<f64>,
    /// Simulated time advanced by the averaged model (s).
    pub averaged_time_s: f64,
    /// The curve: speeds and temperatures at every window and interval end.
    pub curve: Vec<SpinPoint>,
}

/// One full-dynamics window of a spin-down on `P` bearing planes, its state of `M` entries.
pub(super) struct Window<const M: usize, const P: usize> {
    /// Each plane's metrics over the window, the machine's energy account in each.
    pub metrics: [Metrics; P],
    /// Each plane's Palmgren drag work over the window (J).
    pub drag_j: [f64; P],
    /// The state at the window's end.
    pub end_state: SVector<f64, M>,
    /// Each plane's race and sleeve temperatures at the window's end.
    pub thermal: [Thermal; P],
    /// A flexible rotor's shaft figures over the window; `None` for a rigid rotor.
    pub shaft: Option<ShaftFigures>,
}

/// A rotor whose spin-down the averaged model carries on: one rotor spin shared by `P`
/// bearing planes, each with its own race spin, in a state of `M` entries.
pub(super) trait Spinning<const M: usize, const P: usize> {
    /// Index of the rotor spin speed in the state.
    const ROTOR_SPIN: usize;
    /// Index of each plane's race spin speed in the state.
    const RACE_SPIN: [usize; P];

    /// The planar machine plane `k` stands for: its sleeve, race, contact and heat.
    fn plane(&self, k: usize) -> &Problem;

    /// The rotor's polar moment of inertia (kg m^2).
    fn polar_inertia(&self) -> f64;

    /// Total mechanical energy of state `y` (J).
    fn mechanical_energy(&self, y: &SVector<f64, M>) -> f64;

    /// A full-dynamics window of `length` (s) from `y` at tolerances times `scale`, the
    /// planes' races and sleeves starting at the temperatures of `thermal`.
    fn window(
        &self,
        y: SVector<f64, M>,
        length: f64,
        scale: f64,
        thermal: [Thermal; P],
    ) -> Result<Window<M, P>>;
}

/// A spin-down under way: where it is, and what it has added up.
struct Run<const M: usize, const P: usize> {
    scale: f64,
    t: f64,
    y: SVector<f64, M>,
    thermal: [Thermal; P],
    energy: Energy,
    spin: SpinDown,
    rest: f64,
    shaft: Option<ShaftFigures>,
}

impl<const M: usize, const P: usize> Run<M, P> {
    /// Adds the present speeds and temperatures of a `R` rotor to the curve.
    fn point<R: Spinning<M, P>>(&mut self, averaged: bool) {
        let races = (0..P)
            .map(|k| {
                let (race_rise_k, sleeve_rise_k) = self.thermal[k].rises();
                RacePoint {
                    race_rad_per_s: self.y[R::RACE_SPIN[k]],
                    race_rise_k,
                    sleeve_rise_k,
                }
            })
            .collect();
        self.spin.curve.push(SpinPoint {
            t_s: self.t,
            rotor_rad_per_s: self.y[R::ROTOR_SPIN],
            races,
            averaged,
        });
    }

    /// A full-dynamics window of `rotor` of `length` (s), its peaks, revolutions and damage
    /// taken into each plane's `metrics`; returns the window and the state it started from.
    fn full<R: Spinning<M, P>>(
        &mut self,
        rotor: &R,
        length: f64,
        metrics: &mut [Metrics; P],
    ) -> Result<(Window<M, P>, SVector<f64, M>)> {
        let start = self.y;
        let w = rotor.window(self.y, length, self.scale, self.thermal)?;
        add(&mut self.energy, &w.metrics[0].energy);
        if let (Some(total), Some(window)) = (&mut self.shaft, &w.shaft) {
            total.fold(window);
        }
        let mut whirl = false;
        for (m, wm) in metrics.iter_mut().zip(&w.metrics) {
            fold_peaks(m, wm);
            whirl |= matches!(
                wm.whirl_class,
                WhirlClass::BackwardWhirl | WhirlClass::ForwardWhirl
            );
        }
        if whirl && self.spin.whirl_onset_s.is_none() {
            self.spin.whirl_onset_s = Some(self.t);
        }
        self.t += length;
        self.y = w.end_state;
        self.thermal = w.thermal;
        self.point::<R>(false);
        Ok((w, start))
    }

    /// Whether the rotor has fallen to the rest speed.
    fn at_rest<R: Spinning<M, P>>(&self) -> bool {
        self.y[R::ROTOR_SPIN].abs() <= self.rest
    }
}

/// Continues the drop of `rotor` (the machine of `problem`) that ended (at
/// `simulation.duration_s`) in state `y_end` with its planes' thermal states `thermal`, at
/// tolerances times `scale`, until the rotor falls to `simulation.rest_speed_rpm`, taking the
/// whole run's energy, temperatures, peaks, whirl and wall time into each plane's `metrics`
/// (whose energy accounts are the machine's) and every full-dynamics window's shaft figures
/// into a flexible rotor's `shaft` (the averaged intervals carry on a steady motion those
/// windows sample).
#[allow(clippy::too_many_arguments)]
pub(super) fn spin_down<const M: usize, const P: usize, R: Spinning<M, P>>(
    rotor: &R,
    problem: &Problem,
    y_end: SVector<f64, M>,
    thermal: [Thermal; P],
    scale: f64,
    metrics: &mut [Metrics; P],
    shaft: &mut Option<ShaftFigures>,
) -> Result<SpinDown> {
    let wall = Instant::now();
    let sim = &problem.simulation;
    let machine = Machine::<P>::of(rotor, problem, R::ROTOR_SPIN, R::RACE_SPIN);
    let mut run = Run {
        scale,
        t: sim.duration_s,
        y: y_end,
        thermal,
        energy: metrics[0].energy,
        spin: SpinDown {
            whirl_onset_s: metrics
                .iter()
                .filter_map(|m| m.whirl_onset_s)
                .reduce(f64::min),
            ..SpinDown::default()
        },
        rest: sim.rest_speed_rpm * std::f64::consts::PI / 30.0,
        shaft: shaft.take(),
    };
    run.point::<R>(false);
    while !run.at_rest::<R>() {
        if run.t > MAX_SPIN_DOWN_S {
            return Err(crate::Error::Simulation(StopCause::NoRest {
                t: run.t,
                speed_rpm: run.y[R::ROTOR_SPIN] * 30.0 / std::f64::consts::PI,
            }));
        }
        run.full(rotor, SETTLE_S, metrics)?;
        if run.at_rest::<R>() {
            break;
        }
        let (window, start) = run.full(rotor, MEASURE_S, metrics)?;
        if run.at_rest::<R>() {
            break;
        }
        let Some(rates) = machine.steady_rates(&window, &start, &run.y) else {
            continue;
        };
        let Some(dt) = machine.interval(&rates, &run.y, sim.check_interval_s, run.rest) else {
            continue;
        };
        machine.average(&mut run, &rates, dt, &window, metrics);
        run.point::<R>(true);
    }
    run.spin.spin_down_time_s = run.t;
    *shaft = run.shaft;
    let e = &mut run.energy;
    e.final_j = rotor.mechanical_energy(&run.y);
    e.balance_error_j = e.initial_j + e.unbalance_work_j + e.ball_set_work_j + e.seal_work_j
        - e.final_j
        - e.dissipated_j();
    // The windows' own wall times are inside this.
    let elapsed = wall.elapsed().as_secs_f64();
    for (k, m) in metrics.iter_mut().enumerate() {
        m.wall_time_s += elapsed;
        m.energy = run.energy;
        m.set_heating(rotor.plane(k), &run.thermal[k].heating());
        m.set_fatigue_damage(m.fatigue_damage);
        m.spin_down_time_s = Some(run.spin.spin_down_time_s);
        m.final_rotor_speed_rad_per_s = run.y[R::ROTOR_SPIN];
        m.final_race_speed_rad_per_s = run.y[R::RACE_SPIN[k]];
        m.whirl_onset_s = run.spin.whirl_onset_s;
    }
    Ok(run.spin)
}

/// The rates a steady measuring window carries on over an averaged interval.
struct Rates<const P: usize> {
    /// The rotor's deceleration (rad/s^2).
    a_r: f64,
    /// Each race's deceleration (rad/s^2): measured where it slides, the rotor's surface
    /// speed kept where it rolls.
    a_b: [f64; P],
    /// Whether each plane slides.
    sliding: [bool; P],
    /// Each plane's share of the friction torque on the rotor.
    shares: [f64; P],
}

/// What a spin-down's averaged intervals need of the machine: the state's spin indices, the
/// rolling radii `(R_s, R_b)`, stick windows and race inertias of its planes, the rotor's
/// inertia and brake, and the sense it spins in.
struct Machine<const P: usize> {
    rotor_spin: usize,
    race_spin: [usize; P],
    radii: [(f64, f64); P],
    stick: [f64; P],
    j_b: [f64; P],
    j_r: f64,
    brake: Brake,
    spin_sign: f64,
}

impl<const P: usize> Machine<P> {
    fn of<const M: usize, R: Spinning<M, P>>(
        rotor: &R,
        problem: &Problem,
        rotor_spin: usize,
        race_spin: [usize; P],
    ) -> Self {
        Machine {
            rotor_spin,
            race_spin,
            radii: std::array::from_fn(|k| {
                let plane = rotor.plane(k);
                let r_b = plane.catcher_bearing.bore_diameter_m / 2.0;
                (r_b - plane.sleeve.race_clearance_m, r_b)
            }),
            stick: std::array::from_fn(|k| rotor.plane(k).contact.stick_window_m_per_s),
            j_b: std::array::from_fn(|k| rotor.plane(k).catcher_bearing.race_inertia_kg_m2),
            j_r: rotor.polar_inertia(),
            brake: Brake::new(
                problem.rotor.brake_torque_n_m,
                rotor.plane(0).catcher_bearing.drag_sign_speed_rad_per_s,
            ),
            spin_sign: problem.rotor.speed_rpm.signum(),
        }
    }

    /// Plane `k`'s slip speed `R_s w_r - R_b w_b` (m/s) in state `y`.
    fn slip_at<const M: usize>(&self, y: &SVector<f64, M>, k: usize) -> f64 {
        let (r_s, r_b) = self.radii[k];
        r_s * y[self.rotor_spin] - r_b * y[self.race_spin[k]]
    }

    /// The rates of the measuring `window` from `start` to `end`, when it is steady: every
    /// plane rocking at the bottom, sliding or rolling throughout the window, and the rotor
    /// decelerating; `None` otherwise, or when the window does not split the torque.
    fn steady_rates<const M: usize>(
        &self,
        window: &Window<M, P>,
        start: &SVector<f64, M>,
        end: &SVector<f64, M>,
    ) -> Option<Rates<P>> {
        let (rotor_spin, race_spin) = (self.rotor_spin, &self.race_spin);
        let sliding =
            std::array::from_fn::<_, P, _>(|k| self.slip_at(end, k).abs() > self.stick[k]);
        let steady = (0..P).all(|k| {
            window.metrics[k].whirl_class == WhirlClass::Rocking
                && sliding[k] == (self.slip_at(start, k).abs() > self.stick[k])
        });
        let a_r = (end[rotor_spin] - start[rotor_spin]) / MEASURE_S;
        if !steady || a_r * self.spin_sign >= 0.0 {
            return None;
        }
        // Each race's measured mean deceleration over the window, and the one the averaged
        // interval carries on: rolling, the race keeps the rotor's surface speed.
        let measured = std::array::from_fn::<_, P, _>(|k| {
            (end[race_spin[k]] - start[race_spin[k]]) / MEASURE_S
        });
        let a_b = std::array::from_fn::<_, P, _>(|k| {
            if sliding[k] {
                measured[k]
            } else {
                a_r * self.radii[k].0 / self.radii[k].1
            }
        });
        let shares = torque_shares(
            window,
            start,
            end,
            race_spin,
            &self.radii,
            &self.j_b,
            &measured,
        )?;
        Some(Rates {
            a_r,
            a_b,
            sliding,
            shares,
        })
    }

    /// How long an averaged interval from state `y` may carry `rates` on, at most
    /// `check_interval` (s) and not past the rest speed `rest` (rad/s); `None` when that is
    /// shorter than a measuring window.
    fn interval<const M: usize>(
        &self,
        rates: &Rates<P>,
        y: &SVector<f64, M>,
        check_interval: f64,
        rest: f64,
    ) -> Option<f64> {
        let a_r = rates.a_r;
        let w_r = y[self.rotor_spin];
        // Neither speed may change by more than MAX_SPEED_CHANGE of the rotor's, the rotor
        // may not pass the rest speed, and a sliding contact stops short of rolling.
        let scale = MAX_SPEED_CHANGE * w_r.abs();
        let mut dt = check_interval
            .min(scale / a_r.abs())
            .min((w_r.abs() - rest) / a_r.abs());
        for (k, &a_b) in rates.a_b.iter().enumerate() {
            if a_b != 0.0 {
                dt = dt.min(scale / a_b.abs());
            }
            let slip = self.slip_at(y, k);
            let slip_rate = self.radii[k].0 * a_r - self.radii[k].1 * a_b;
            if rates.sliding[k] && slip * slip_rate < 0.0 {
                dt = dt.min(SLIP_MARGIN * slip.abs() / slip_rate.abs());
            }
        }
        (dt >= MEASURE_S).then_some(dt)
    }

    /// Carries `run` on over an averaged interval `dt` at `rates`: the spins, the energy
    /// account, the heat and each plane's fatigue (`metrics`), at the measuring `window`'s
    /// mean damage per race revolution.
    fn average<const M: usize>(
        &self,
        run: &mut Run<M, P>,
        rates: &Rates<P>,
        dt: f64,
        window: &Window<M, P>,
        metrics: &mut [Metrics; P],
    ) {
        let (a_r, a_b, shares) = (rates.a_r, &rates.a_b, &rates.shares);
        let (radii, j_b, j_r, race_spin) = (&self.radii, &self.j_b, self.j_r, &self.race_spin);
        let w_r = run.y[self.rotor_spin];
        // The brake takes its torque times the rotor's turn; the friction the rest of the
        // rotor's deceleration.
        let mean_rotor = w_r + 0.5 * a_r * dt;
        let brake_torque = self.brake.torque(mean_rotor);
        run.energy.brake_j += brake_torque * mean_rotor * dt;
        for k in 0..P {
            let (r_s, r_b) = radii[k];
            let w_b = run.y[race_spin[k]];
            let slip = self.slip_at(&run.y, k);
            let slip_rate = r_s * a_r - r_b * a_b[k];
            // The plane's share of the torque that decelerates the rotor.
            let friction_force = -(j_r * a_r + brake_torque) * shares[k] / r_s;
            let drag_torque = friction_force * r_b - j_b[k] * a_b[k];
            let mean_slip = slip + 0.5 * slip_rate * dt;
            let w_b1 = w_b + a_b[k] * dt;
            let mean_race = 0.5 * (w_b + w_b1);
            // The spin energy the interval takes is exactly what these dissipate: J w dw =
            // -(sum F_t R_s + T_br) w_r dt and (F_t R_b - T_b) w_b dt with speeds linear in
            // time. The
            // spin angles stay: the unbalance phase and the cage position are arbitrary after
            // seconds of spin, and turning the cage would change the Hertz ball potential.
            let work = Powers {
                friction: friction_force * mean_slip * dt,
                drag: drag_torque * mean_race * dt,
                ..Powers::default()
            };
            run.energy.friction_j += work.friction;
            run.energy.drag_j += work.drag;
            // Rolling or rocking steadily, the most loaded ball's load holds at the window's:
            // each race revolution does the window's mean damage.
            let revolutions = mean_race.abs() * dt / std::f64::consts::TAU;
            let (m, wm) = (&mut metrics[k], &window.metrics[k]);
            if wm.race_revolutions > 0.0 {
                m.fatigue_damage = m
                    .fatigue_damage
                    .zip(wm.fatigue_damage)
                    .map(|(total, w)| total + w / wm.race_revolutions * revolutions);
            }
            m.race_revolutions += revolutions;
            run.thermal[k].step(dt, &work);
            run.y[race_spin[k]] = w_b1;
        }
        run.y[self.rotor_spin] = w_r + a_r * dt;
        run.t += dt;
        run.spin.averaged_time_s += dt;
    }
}

/// Each plane's share of the friction torque on the rotor over the measuring `window` from
/// `start` to `end`, whose race spins are at `race_spin` and radii `(R_s, R_b)`, race inertias
/// `j_b` and measured race decelerations `a_b`: the rotor's deceleration alone cannot split
/// it. Each race's mean drag torque is its drag work over its mean speed, and its friction
/// force what, with that drag, gives its deceleration. `None` when the window does not fix
/// the split (a race at rest, or no torque). One plane carries it all.
fn torque_shares<const M: usize, const P: usize>(
    window: &Window<M, P>,
    start: &SVector<f64, M>,
    end: &SVector<f64, M>,
    race_spin: &[usize; P],
    radii: &[(f64, f64); P],
    j_b: &[f64; P],
    a_b: &[f64; P],
) -> Option<[f64; P]> {
    if P == 1 {
        return Some([1.0; P]);
    }
    let torques = std::array::from_fn::<_, P, _>(|k| {
        let (r_s, r_b) = radii[k];
        let mean_race = 0.5 * (start[race_spin[k]] + end[race_spin[k]]);
        let drag_torque = window.drag_j[k] / (mean_race * MEASURE_S);
        r_s * (j_b[k] * a_b[k] + drag_torque) / r_b
    });
    let total: f64 = torques.iter().sum();
    let shares = torques.map(|t| t / total);
    shares.iter().all(|s| s.is_finite()).then_some(shares)
}

/// Adds window `w`'s dissipations and works to `total`; its final energy becomes the total's.
fn add(total: &mut Energy, w: &Energy) {
    total.friction_j += w.friction_j;
    total.contact_damping_j += w.contact_damping_j;
    total.buffer_damping_j += w.buffer_damping_j;
    total.drag_j += w.drag_j;
    total.support_damping_j += w.support_damping_j;
    total.brake_j += w.brake_j;
    total.unbalance_work_j += w.unbalance_work_j;
    total.ball_set_work_j += w.ball_set_work_j;
    total.seal_work_j += w.seal_work_j;
    total.final_j = w.final_j;
}

/// Takes a window's peaks, race revolutions, fatigue damage and integration cost into the
/// run's metrics.
fn fold_peaks(m: &mut Metrics, w: &Metrics) {
    m.race_revolutions += w.race_revolutions;
    m.fatigue_damage = m
        .fatigue_damage
        .zip(w.fatigue_damage)
        .map(|(total, w)| total + w);
    m.steps_accepted += w.steps_accepted;
    m.steps_rejected += w.steps_rejected;
    m.rhs_evaluations += w.rhs_evaluations;
    if w.peak_contact_force_n > m.peak_contact_force_n {
        m.peak_contact_force_n = w.peak_contact_force_n;
        m.peak_load_per_bearing_n = w.peak_load_per_bearing_n;
        m.cb_overloaded |= w.cb_overloaded;
    }
    m.max_ball_load_n = m.max_ball_load_n.max(w.max_ball_load_n);
    m.max_contact_stress_pa = m.max_contact_stress_pa.max(w.max_contact_stress_pa);
    m.max_inner_race_stress_pa = m.max_inner_race_stress_pa.max(w.max_inner_race_stress_pa);
    m.max_outer_race_stress_pa = m.max_outer_race_stress_pa.max(w.max_outer_race_stress_pa);
    m.max_rotor_radius_m = m.max_rotor_radius_m.max(w.max_rotor_radius_m);
    m.max_penetration_m = m.max_penetration_m.max(w.max_penetration_m);
}
