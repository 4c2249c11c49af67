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

use serde::{Deserialize, Serialize};

use super::measured_drop;
use crate::error::StopCause;
use crate::metrics::{Metrics, WhirlClass};
use crate::model::energy::{Energy, Powers};
use crate::model::thermal::Thermal;
use crate::model::{idx, DropModel, State};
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
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpinPoint {
    /// Time after the drop (s).
    pub t_s: f64,
    /// Rotor speed (rad/s).
    pub rotor_rad_per_s: f64,
    /// Inner-race speed (rad/s).
    pub race_rad_per_s: f64,
    /// Race temperature rise (K).
    pub race_rise_k: f64,
    /// Sleeve temperature rise (K).
    pub sleeve_rise_k: f64,
    /// Whether the stretch ending here was averaged (false: full dynamics).
    pub averaged: bool,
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

/// A spin-down under way: where it is, and what it has added up.
struct Run<'a> {
    problem: &'a Problem,
    scale: f64,
    t: f64,
    y: State,
    thermal: Thermal,
    energy: Energy,
    spin: SpinDown,
    rest: f64,
}

impl Run<'_> {
    /// Adds the present speeds and temperatures to the curve.
    fn point(&mut self, averaged: bool) {
        let (race_rise_k, sleeve_rise_k) = self.thermal.rises();
        self.spin.curve.push(SpinPoint {
            t_s: self.t,
            rotor_rad_per_s: self.y[idx::ROTOR_SPIN],
            race_rad_per_s: self.y[idx::RACE_SPIN],
            race_rise_k,
            sleeve_rise_k,
            averaged,
        });
    }

    /// A full-dynamics window of `length` (s); returns its metrics and the state it started
    /// from.
    fn full(&mut self, length: f64, metrics: &mut Metrics) -> Result<(Metrics, State)> {
        let start = self.y;
        let mut windowed = self.problem.clone();
        windowed.simulation.duration_s = length;
        let w = measured_drop(&windowed, self.y, false, self.scale, self.thermal)?;
        add(&mut self.energy, &w.metrics.energy);
        fold_peaks(metrics, &w.metrics);
        let whirl = matches!(
            w.metrics.whirl_class,
            WhirlClass::BackwardWhirl | WhirlClass::ForwardWhirl
        );
        if whirl && self.spin.whirl_onset_s.is_none() {
            self.spin.whirl_onset_s = Some(self.t);
        }
        self.t += length;
        self.y = w.end_state;
        self.thermal = w.thermal;
        self.point(false);
        Ok((w.metrics, start))
    }

    /// Whether the rotor has fallen to the rest speed.
    fn at_rest(&self) -> bool {
        self.y[idx::ROTOR_SPIN].abs() <= self.rest
    }
}

/// Continues the drop that ended (at `simulation.duration_s`) in state `y_end` with the
/// thermal state `thermal`, at tolerances times `scale`, until the rotor falls to
/// `simulation.rest_speed_rpm`, taking the whole run's energy, temperatures, peaks and whirl
/// into `metrics`.
pub fn spin_down(
    problem: &Problem,
    y_end: State,
    thermal: Thermal,
    scale: f64,
    metrics: &mut Metrics,
) -> Result<SpinDown> {
    let sim = &problem.simulation;
    let spin_sign = problem.rotor.speed_rpm.signum();
    let cb = &problem.catcher_bearing;
    let r_b = cb.bore_diameter_m / 2.0;
    let r_s = r_b - problem.sleeve.race_clearance_m;
    let (j_r, j_b) = (problem.rotor.polar_inertia_kg_m2, cb.race_inertia_kg_m2);
    let mut run = Run {
        problem,
        scale,
        t: sim.duration_s,
        y: y_end,
        thermal,
        energy: metrics.energy,
        spin: SpinDown {
            whirl_onset_s: metrics.whirl_onset_s,
            ..SpinDown::default()
        },
        rest: sim.rest_speed_rpm * std::f64::consts::PI / 30.0,
    };
    run.point(false);
    while !run.at_rest() {
        if run.t > MAX_SPIN_DOWN_S {
            return Err(crate::Error::Simulation(StopCause::NoRest {
                t: run.t,
                speed_rpm: run.y[idx::ROTOR_SPIN] * 30.0 / std::f64::consts::PI,
            }));
        }
        run.full(SETTLE_S, metrics)?;
        if run.at_rest() {
            break;
        }
        let (window, start) = run.full(MEASURE_S, metrics)?;
        if run.at_rest() {
            break;
        }
        // Steady: rocking at the bottom, sliding or rolling throughout the window, and
        // decelerating.
        let slip_at = |y: &State| r_s * y[idx::ROTOR_SPIN] - r_b * y[idx::RACE_SPIN];
        let stick = problem.contact.stick_window_m_per_s;
        let sliding = slip_at(&run.y).abs() > stick;
        let a_r = (run.y[idx::ROTOR_SPIN] - start[idx::ROTOR_SPIN]) / MEASURE_S;
        if window.whirl_class != WhirlClass::Rocking
            || sliding != (slip_at(&start).abs() > stick)
            || a_r * spin_sign >= 0.0
        {
            continue;
        }
        // The window's mean decelerations; rolling, the race keeps the rotor's surface speed.
        let a_b = if sliding {
            (run.y[idx::RACE_SPIN] - start[idx::RACE_SPIN]) / MEASURE_S
        } else {
            a_r * r_s / r_b
        };
        let (w_r, w_b) = (run.y[idx::ROTOR_SPIN], run.y[idx::RACE_SPIN]);
        let slip = slip_at(&run.y);
        let slip_rate = r_s * a_r - r_b * a_b;
        // Neither speed may change by more than MAX_SPEED_CHANGE of the rotor's, the rotor
        // may not pass the rest speed, and a sliding contact stops short of rolling.
        let scale = MAX_SPEED_CHANGE * w_r.abs();
        let mut dt = sim
            .check_interval_s
            .min(scale / a_r.abs())
            .min((w_r.abs() - run.rest) / a_r.abs());
        if a_b != 0.0 {
            dt = dt.min(scale / a_b.abs());
        }
        if sliding && slip * slip_rate < 0.0 {
            dt = dt.min(SLIP_MARGIN * slip.abs() / slip_rate.abs());
        }
        if dt < MEASURE_S {
            continue;
        }
        let friction_force = -j_r * a_r / r_s;
        let drag_torque = friction_force * r_b - j_b * a_b;
        let (w_r1, w_b1) = (w_r + a_r * dt, w_b + a_b * dt);
        let mean_slip = slip + 0.5 * slip_rate * dt;
        let mean_race = 0.5 * (w_b + w_b1);
        // The spin energy the interval takes is exactly what these two dissipate: J w dw =
        // -F_t R_s w_r dt and (F_t R_b - T_b) w_b dt with speeds linear in time. The spin
        // angles stay: the unbalance phase and the cage position are arbitrary after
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
        if window.race_revolutions > 0.0 {
            metrics.fatigue_damage = metrics
                .fatigue_damage
                .zip(window.fatigue_damage)
                .map(|(total, w)| total + w / window.race_revolutions * revolutions);
        }
        metrics.race_revolutions += revolutions;
        run.thermal.step(dt, &work);
        run.y[idx::ROTOR_SPIN] = w_r1;
        run.y[idx::RACE_SPIN] = w_b1;
        run.t += dt;
        run.spin.averaged_time_s += dt;
        run.point(true);
    }
    run.spin.spin_down_time_s = run.t;
    let e = &mut run.energy;
    e.final_j = DropModel::new(problem).mechanical_energy(&run.y);
    e.balance_error_j =
        e.initial_j + e.unbalance_work_j + e.ball_set_work_j - e.final_j - e.dissipated_j();
    metrics.energy = run.energy;
    metrics.set_heating(problem, &run.thermal.heating());
    metrics.set_fatigue_damage(metrics.fatigue_damage);
    metrics.spin_down_time_s = Some(run.spin.spin_down_time_s);
    metrics.final_rotor_speed_rad_per_s = run.y[idx::ROTOR_SPIN];
    metrics.final_race_speed_rad_per_s = run.y[idx::RACE_SPIN];
    metrics.whirl_onset_s = run.spin.whirl_onset_s;
    Ok(run.spin)
}

/// Adds window `w`'s dissipations and works to `total`; its final energy becomes the total's.
fn add(total: &mut Energy, w: &Energy) {
    total.friction_j += w.friction_j;
    total.contact_damping_j += w.contact_damping_j;
    total.buffer_damping_j += w.buffer_damping_j;
    total.drag_j += w.drag_j;
    total.support_damping_j += w.support_damping_j;
    total.unbalance_work_j += w.unbalance_work_j;
    total.ball_set_work_j += w.ball_set_work_j;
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
