//! The [`Accumulator`]: running totals over the accepted steps of one drop, the
//! simulation's `StepObserver`, which loses once a figure passes its `LossBounds`.

use nalgebra::Vector2;

use super::{
    angle_change, EarlyStop, LossBounds, LossFigure, Metrics, ValidityWarning, WarningKind,
    WhirlClass,
};
use crate::model::bearing::BallSet;
use crate::model::energy::Energy;
use crate::model::fatigue::FatigueLife;
use crate::model::hertz_stress::RaceContact;
use crate::model::levitated::PreDrop;
use crate::model::{idx, Observables, State};
use crate::problem::Problem;
use crate::simulation::StepObserver;

/// Running totals over the accepted steps of one drop.
#[derive(Debug, Clone)]
pub struct Accumulator {
    weight: f64,
    bearings: f64,
    load_rating: f64,
    air_gap: f64,
    penetration_limit: f64,
    first_impact_window: f64,
    merge_window: f64,
    free_fall: f64,
    window_start: f64,
    rocking_gap: f64,
    spin_sign: f64,
    balls: BallSet,
    race_clearance: f64,
    internal_clearance: f64,
    inner_race: RaceContact,
    outer_race: RaceContact,
    fatigue: Option<FatigueLife>,

    max_ball_load: f64,
    race_revolutions: f64,
    fatigue_damage: f64,
    peak: f64,
    peak_time: f64,
    first_full_load: Option<f64>,
    first_impact_peak: f64,
    peak_buffer: f64,
    max_rotor_radius: f64,
    max_sleeve_radius: f64,
    max_penetration: f64,
    max_buffer_penetration: f64,
    contact_time: f64,
    race: Episodes,
    buffer: Episodes,

    window_time: f64,
    window_contact_time: f64,
    window_max_flight: f64,
    window_angle: Option<f64>,
    window_whirl: f64,
    window_spin_start: Option<f64>,
    last_spin_angle: f64,
    elapsed: f64,

    loss: LossBounds,
    stopped: Option<EarlyStop>,
}

/// Counts contact episodes, merging those separated by less than the merge window.
#[derive(Debug, Clone, Default)]
struct Episodes {
    count: u32,
    in_contact: bool,
    last_end: f64,
}

impl Episodes {
    fn update(&mut self, t0: f64, t1: f64, touching: bool, merge_window: f64) {
        if touching && !self.in_contact && (self.count == 0 || t0 - self.last_end >= merge_window) {
            self.count += 1;
        }
        if touching {
            self.last_end = t1;
        }
        self.in_contact = touching;
    }
}

impl Accumulator {
    /// An empty accumulator for a drop of `problem`.
    pub fn new(problem: &Problem) -> Self {
        let duration = problem.simulation.duration_s;
        Accumulator {
            weight: (problem.rotor.mass_kg + problem.sleeve.mass_kg)
                * problem.model.gravity_m_per_s2,
            bearings: f64::from(problem.catcher_bearing.count),
            load_rating: problem.catcher_bearing.static_load_rating_n,
            air_gap: problem.amb.air_gap_m,
            penetration_limit: problem.contact.penetration_limit_m,
            first_impact_window: problem.metrics.first_impact_window_s,
            merge_window: problem.metrics.impact_merge_window_s,
            free_fall: (2.0 * problem.sleeve.race_clearance_m / problem.model.gravity_m_per_s2)
                .sqrt(),
            window_start: duration * (1.0 - problem.metrics.whirl_window_fraction),
            rocking_gap: 0.05 * problem.sleeve.race_clearance_m,
            spin_sign: if problem.rotor.speed_rpm < 0.0 {
                -1.0
            } else {
                1.0
            },
            balls: BallSet::new(&problem.catcher_bearing, problem.model.catcher_bearing),
            race_clearance: problem.sleeve.race_clearance_m,
            internal_clearance: problem.catcher_bearing.radial_clearance_m,
            inner_race: RaceContact::of(&problem.catcher_bearing, true),
            outer_race: RaceContact::of(&problem.catcher_bearing, false),
            fatigue: FatigueLife::of(&problem.catcher_bearing),
            max_ball_load: 0.0,
            race_revolutions: 0.0,
            fatigue_damage: 0.0,
            peak: 0.0,
            peak_time: 0.0,
            first_full_load: None,
            first_impact_peak: 0.0,
            peak_buffer: 0.0,
            max_rotor_radius: 0.0,
            max_sleeve_radius: 0.0,
            max_penetration: 0.0,
            max_buffer_penetration: f64::NEG_INFINITY,
            contact_time: 0.0,
            race: Episodes::default(),
            buffer: Episodes::default(),
            window_time: 0.0,
            window_contact_time: 0.0,
            window_max_flight: f64::NEG_INFINITY,
            window_angle: None,
            window_whirl: 0.0,
            window_spin_start: None,
            last_spin_angle: 0.0,
            elapsed: 0.0,
            loss: LossBounds::NONE,
            stopped: None,
        }
    }

    /// The same accumulator, asking for its drop to end once it has lost by `loss`.
    pub fn with_loss(self, loss: LossBounds) -> Self {
        Accumulator { loss, ..self }
    }

    /// The first figure past its loss limit at time `t`, if any.
    fn loss_at(&self, t: f64) -> Option<EarlyStop> {
        let gap = -self.max_buffer_penetration;
        let penetration = self.max_penetration.max(self.max_buffer_penetration);
        let l = &self.loss;
        [
            (
                LossFigure::RaceForce,
                self.peak,
                l.race_force_n,
                self.peak > l.race_force_n,
            ),
            (
                LossFigure::RotorSleeveGap,
                gap,
                l.rotor_sleeve_gap_m,
                gap < l.rotor_sleeve_gap_m,
            ),
            (
                LossFigure::RotorRadius,
                self.max_rotor_radius,
                l.rotor_radius_m,
                self.max_rotor_radius > l.rotor_radius_m,
            ),
            (
                LossFigure::Penetration,
                penetration,
                l.penetration_m,
                penetration > l.penetration_m,
            ),
        ]
        .into_iter()
        .find(|(_, _, _, lost)| *lost)
        .map(|(figure, value, limit, _)| EarlyStop {
            t_s: t,
            figure,
            value,
            limit,
        })
    }

    /// Takes in the force `F_n` at time `t`, at a step end or between step ends (where the
    /// caller has located a peak on the continuous extension), for the peaks.
    fn force_at(&mut self, t: f64, f_n: f64) {
        if f_n > self.peak {
            self.peak = f_n;
            self.peak_time = t;
        }
        if let Some(start) = self.first_full_load {
            if t <= start + self.first_impact_window {
                self.first_impact_peak = self.first_impact_peak.max(f_n);
            }
        }
    }

    /// Takes in the ball loads in state `y` with forces `obs`, at a step end or at a peak the
    /// caller has located between step ends; returns the most loaded ball's load (N).
    fn ball_load_at(&mut self, y: &State, obs: &Observables) -> f64 {
        let p_b = Vector2::new(y[idx::RACE], y[idx::RACE + 1]);
        let load =
            self.balls
                .max_ball_load(p_b, obs.race_gap.normal, y[idx::RACE_ANGLE], obs.ball_force);
        self.max_ball_load = self.max_ball_load.max(load);
        load
    }

    /// The metrics once the drop has ended in state `y`.
    pub fn finish(&self, y: &State, steady: &PreDrop, duration: f64) -> Metrics {
        let window = self.window_time.max(f64::MIN_POSITIVE);
        let window_contact = self.window_contact_time / window;
        let revolutions = self.window_whirl / std::f64::consts::TAU;
        let mean_spin = self.spin_sign
            * (self.last_spin_angle - self.window_spin_start.unwrap_or(self.last_spin_angle))
            / window;
        let whirl_rate = self.window_whirl / window;
        let whirl_ratio = if mean_spin.abs() > 1e-9 {
            whirl_rate / mean_spin
        } else {
            0.0
        };
        let whirl_class = if window_contact >= 0.5 && revolutions.abs() >= 1.0 {
            if revolutions > 0.0 {
                WhirlClass::ForwardWhirl
            } else {
                WhirlClass::BackwardWhirl
            }
        } else if window_contact >= 0.9 || self.window_max_flight <= self.rocking_gap {
            WhirlClass::Rocking
        } else {
            WhirlClass::Bouncing
        };
        let peak_load = self.peak / self.bearings;
        // The peak pressure grows with the ball load (as Q^(1/3)): the largest load gives it.
        let inner_stress = self.inner_race.ellipse(self.max_ball_load).max_pressure_pa;
        let outer_stress = self.outer_race.ellipse(self.max_ball_load).max_pressure_pa;
        let mut metrics = Metrics {
            peak_contact_force_n: self.peak,
            peak_contact_force_time_s: self.peak_time,
            first_impact_peak_n: if self.first_full_load.is_some() {
                self.first_impact_peak
            } else {
                self.peak
            },
            peak_rotor_sleeve_force_n: self.peak_buffer,
            rotor_sleeve_collisions: self.buffer.count,
            max_rotor_radius_m: self.max_rotor_radius,
            max_sleeve_radius_m: self.max_sleeve_radius,
            rotor_radius_over_air_gap: self.max_rotor_radius / self.air_gap,
            contact_fraction: self.contact_time / self.elapsed.max(f64::MIN_POSITIVE),
            impacts: self.race.count,
            max_penetration_m: self.max_penetration.max(0.0),
            max_rotor_sleeve_penetration_m: self.max_buffer_penetration.max(0.0),
            min_rotor_sleeve_gap_m: self
                .max_buffer_penetration
                .is_finite()
                .then(|| -self.max_buffer_penetration),
            contact_out_of_range: self.max_penetration.max(self.max_buffer_penetration)
                > self.penetration_limit,
            whirl_class,
            whirl_ratio,
            whirl_revolutions: revolutions,
            whirl_window_contact_fraction: window_contact,
            peak_load_per_bearing_n: peak_load,
            cb_overloaded: peak_load > self.load_rating,
            max_ball_load_n: self.max_ball_load,
            max_contact_stress_pa: inner_stress.max(outer_stress),
            max_inner_race_stress_pa: inner_stress,
            max_outer_race_stress_pa: outer_stress,
            race_revolutions: self.race_revolutions,
            fatigue_damage: self.fatigue.map(|_| self.fatigue_damage),
            drops_to_failure: None,
            pre_drop_contact: steady.contact,
            pre_drop_clearance_margin: steady.margin,
            energy: Energy::default(),
            max_race_temperature_rise_k: 0.0,
            max_sleeve_temperature_rise_k: 0.0,
            min_race_clearance_m: self.race_clearance,
            min_internal_clearance_m: self.internal_clearance,
            spin_down_time_s: None,
            whirl_onset_s: matches!(
                whirl_class,
                WhirlClass::ForwardWhirl | WhirlClass::BackwardWhirl
            )
            .then_some(self.window_start),
            final_rotor_speed_rad_per_s: y[idx::ROTOR_SPIN],
            final_race_speed_rad_per_s: y[idx::RACE_SPIN],
            duration_s: duration,
            steps_accepted: 0,
            steps_rejected: 0,
            rhs_evaluations: 0,
            wall_time_s: 0.0,
            numerically_uncertain: false,
            warnings: Vec::new(),
            early_stop: self.stopped,
            shaft: None,
            bearings: Vec::new(),
        };
        metrics.set_fatigue_damage(metrics.fatigue_damage);
        metrics.warnings = self.warnings(&metrics, duration);
        metrics
    }

    /// The validity warnings of finished metrics `m` of a drop of `duration` (s).
    fn warnings(&self, m: &Metrics, duration: f64) -> Vec<ValidityWarning> {
        let um = |v: f64| v * 1e6;
        let mut out = Vec::new();
        let mut warn = |kind, message: String| out.push(ValidityWarning { kind, message });
        if m.rotor_radius_over_air_gap >= 1.0 {
            warn(
                WarningKind::OrbitBeyondAirGap,
                format!(
                    "rotor orbit {:.1} µm reaches {:.2} x the AMB air gap {:.1} µm: the rotor \
                     would strike the AMB stator, which the model leaves out",
                    um(m.max_rotor_radius_m),
                    m.rotor_radius_over_air_gap,
                    um(self.air_gap)
                ),
            );
        }
        if m.contact_out_of_range {
            warn(
                WarningKind::ContactOutOfRange,
                format!(
                    "penetration {:.2} µm (race) / {:.2} µm (buffer) beyond the contact law's \
                     range {:.2} µm (contact.penetration_limit_m): forces there are not Hertzian",
                    um(m.max_penetration_m),
                    um(m.max_rotor_sleeve_penetration_m),
                    um(self.penetration_limit)
                ),
            );
        }
        if m.cb_overloaded {
            warn(
                WarningKind::CbOverloaded,
                format!(
                    "load per bearing {:.0} N above the static rating C_0 = {:.0} N: the races \
                     would dent, which the elastic ball law leaves out",
                    m.peak_load_per_bearing_n, self.load_rating
                ),
            );
        }
        if m.pre_drop_contact {
            warn(
                WarningKind::PreDropContact,
                format!(
                    "the levitated orbit already touches (clearance margin {:.3}): the drop \
                     does not start from a free rotor",
                    m.pre_drop_clearance_margin
                ),
            );
        }
        if m.impacts == 0 {
            warn(
                WarningKind::NoImpact,
                format!(
                    "no sleeve - race contact in {:.2} ms: the drop is shorter than its first \
                     impact (a free fall through the clearance takes {:.2} ms); lengthen \
                     simulation.duration_s",
                    duration * 1e3,
                    self.free_fall * 1e3
                ),
            );
        } else if let Some(start) = self
            .first_full_load
            .filter(|start| duration < start + self.first_impact_window)
        {
            warn(
                WarningKind::FirstImpactWindowCut,
                format!(
                    "the drop ends {:.2} ms after the first full-weight contact, inside the \
                     {:.2} ms first-impact window: the first-impact peak may be cut short",
                    (duration - start) * 1e3,
                    self.first_impact_window * 1e3
                ),
            );
        }
        out
    }
}

/// The accumulator takes in every accepted step of a drop, and every peak located between
/// step ends, as the simulation hands them over.
impl StepObserver for Accumulator {
    fn step(&mut self, t0: f64, t1: f64, y: &State, obs: &Observables) {
        let dt = t1 - t0;
        let f_n = obs.race_force;
        let touching = f_n > 0.0;
        if self.first_full_load.is_none() && f_n >= self.weight {
            self.first_full_load = Some(t1);
        }
        self.force_at(t1, f_n);
        let ball_load = self.ball_load_at(y, obs);
        // Each step's revolutions at its end load: the steps resolve every contact pulse
        // (the accuracy guard sees to that), so the sum converges with the drop.
        let revolutions = dt * y[idx::RACE_SPIN].abs() / std::f64::consts::TAU;
        self.race_revolutions += revolutions;
        if let Some(life) = &self.fatigue {
            self.fatigue_damage += revolutions * life.damage_per_revolution(ball_load);
        }
        self.peak_buffer = self.peak_buffer.max(obs.buffer_contact_force);
        let radius = |i: usize| y[i].hypot(y[i + 1]);
        self.max_rotor_radius = self.max_rotor_radius.max(radius(idx::ROTOR));
        self.max_sleeve_radius = self.max_sleeve_radius.max(radius(idx::SLEEVE));
        self.max_penetration = self.max_penetration.max(obs.race_gap.penetration);
        if let Some(gap) = obs.buffer_gap {
            self.max_buffer_penetration = self.max_buffer_penetration.max(gap.penetration);
        }
        if touching {
            self.contact_time += dt;
        }
        self.race.update(t0, t1, touching, self.merge_window);
        self.buffer
            .update(t0, t1, obs.buffer_contact_force > 0.0, self.merge_window);

        if t0 >= self.window_start {
            self.window_time += dt;
            if touching {
                self.window_contact_time += dt;
            }
            self.window_max_flight = self.window_max_flight.max(-obs.race_gap.penetration);
            let angle = self.spin_sign * obs.race_gap.normal.y.atan2(obs.race_gap.normal.x);
            if let Some(last) = self.window_angle {
                self.window_whirl += angle_change(last, angle);
            }
            self.window_angle = Some(angle);
            if self.window_spin_start.is_none() {
                self.window_spin_start = Some(self.last_spin_angle);
            }
        }
        self.last_spin_angle = y[idx::ROTOR_ANGLE];
        self.elapsed = t1;
        if self.stopped.is_none() {
            self.stopped = self.loss_at(t1);
        }
    }

    fn lost(&self) -> bool {
        self.stopped.is_some()
    }

    fn holds_peak(&self, t: f64, f_n: f64) -> bool {
        let in_first_impact = self
            .first_full_load
            .is_some_and(|start| t <= start + self.first_impact_window);
        f_n >= self.peak || (in_first_impact && f_n >= self.first_impact_peak)
    }

    fn peak(&mut self, t: f64, f_n: f64, y: &State, obs: &Observables) {
        self.force_at(t, f_n);
        self.ball_load_at(y, obs);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::contact::Gap;
    use nalgebra::Vector2;

    /// `problems/paper.toml`: a 0.1 s drop at +20000 rpm, classified over the last 50 ms.
    fn paper() -> Problem {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
        crate::problem::ProblemDoc::load(&path)
            .and_then(|doc| doc.resolve())
            .expect("bundled problem loads")
    }

    /// Replays a synthetic drop in 1 us steps: the race force `force(t)` (N, touching where
    /// positive), the sleeve's direction in the race `angle(t)` (rad) and `flight` (m) clear of
    /// the race between contacts, the rotor spinning at the bundled speed.
    /// What a step sees: race force `f_n` along `normal` at `penetration`, nothing else.
    fn observed(f_n: f64, normal: Vector2<f64>, penetration: f64) -> Observables {
        Observables {
            race_gap: Gap {
                normal,
                distance: 0.0,
                penetration,
                penetration_rate: 0.0,
            },
            buffer_gap: None,
            race_force: f_n,
            buffer_contact_force: 0.0,
            friction_force: 0.0,
            slip_velocity: 0.0,
            stick: false,
            bearing_stiffness: Vector2::zeros(),
            ball_force: Vector2::zeros(),
            drag_torque: 0.0,
        }
    }

    fn replay(force: impl Fn(f64) -> f64, angle: impl Fn(f64) -> f64, flight: f64) -> Metrics {
        let problem = paper();
        let omega = problem.spin_speed_rad_per_s();
        let mut acc = Accumulator::new(&problem);
        let dt = 1e-6;
        let steps = (problem.simulation.duration_s / dt).round() as usize;
        let mut y = State::zeros();
        for i in 0..steps {
            let (t0, t1) = (i as f64 * dt, (i + 1) as f64 * dt);
            let f_n = force(t1);
            let phi = angle(t1);
            let normal = Vector2::new(phi.cos(), phi.sin());
            y[idx::ROTOR_ANGLE] = omega * t1;
            let penetration = if f_n > 0.0 { 1e-6 } else { -flight };
            acc.step(t0, t1, &y, &observed(f_n, normal, penetration));
        }
        let pre_drop = PreDrop {
            contact: false,
            margin: 1.0,
        };
        acc.finish(&y, &pre_drop, problem.simulation.duration_s)
    }

    /// Classifies a synthetic drop: the sleeve's direction in the race at `angle(t)` (rad),
    /// touching for the first `contact` of every millisecond and `flight` (m) clear of the
    /// race otherwise.
    fn classify(angle: impl Fn(f64) -> f64, contact: f64, flight: f64) -> Metrics {
        let force = move |t: f64| {
            if (t * 1e3).fract() <= contact {
                100.0
            } else {
                0.0
            }
        };
        replay(force, angle, flight)
    }

    #[test]
    fn contact_fraction_is_the_share_of_the_drop_in_contact() {
        // In contact for the first 30 ms of the 0.1 s drop only.
        let m = replay(|t| if t <= 0.03 { 100.0 } else { 0.0 }, |_| 0.0, 1e-5);
        assert!(
            (m.contact_fraction - 0.3).abs() < 2e-5,
            "{}",
            m.contact_fraction
        );
        assert_eq!(m.impacts, 1);
    }

    #[test]
    fn first_impact_peak_is_the_largest_force_within_its_window() {
        // Two triangular pulses: 1.5 kN at 2 ms (rising through the weight, about 54 N, just
        // after 1 ms) and 5 kN at 10 ms, outside the 2 ms window of the first.
        let pulse = |t: f64, at: f64, height: f64| height * (1.0 - (t - at).abs() / 1e-3).max(0.0);
        let m = replay(
            |t| pulse(t, 2e-3, 1500.0) + pulse(t, 10e-3, 5000.0),
            |_| 0.0,
            1e-5,
        );
        assert!(
            (m.first_impact_peak_n - 1500.0).abs() < 1e-6,
            "{}",
            m.first_impact_peak_n
        );
        assert!((m.peak_contact_force_n - 5000.0).abs() < 1e-6);
        assert!((m.peak_contact_force_time_s - 10e-3).abs() < 1e-9);
    }

    #[test]
    fn a_drop_without_contact_peaks_at_nothing_at_the_start() {
        let m = replay(|_| 0.0, |_| 0.0, 1e-5);
        assert_eq!(
            (
                m.peak_contact_force_n,
                m.peak_contact_force_time_s,
                m.impacts
            ),
            (0.0, 0.0, 0)
        );
        assert_eq!(m.contact_fraction, 0.0);
    }

    /// An angle turning `revolutions` times over the last 50 ms, still before.
    fn turning(revolutions: f64) -> impl Fn(f64) -> f64 {
        move |t: f64| std::f64::consts::TAU * revolutions * ((t - 0.05) / 0.05).max(0.0)
    }

    #[test]
    fn whirl_is_counted_from_one_revolution_either_way() {
        let c = 0.4e-4;
        let m = classify(turning(1.02), 1.0, c);
        assert_eq!(m.whirl_class, WhirlClass::ForwardWhirl, "{m:?}");
        // The turn within the window's first step is not counted: measured 4.0e-5 short, two
        // steps of 1 us in 50 ms.
        assert!((m.whirl_revolutions - 1.02).abs() < 1e-4, "{m:?}");
        // 1.02 turns while the rotor turns 2094.4 rad/s x 50 ms / 2 pi = 16.67 times.
        let spin_turns = paper().spin_speed_rad_per_s() * 0.05 / std::f64::consts::TAU;
        assert!(
            (m.whirl_ratio * spin_turns / 1.02 - 1.0).abs() < 1e-4,
            "{m:?}"
        );
        let m = classify(turning(-1.02), 1.0, c);
        assert_eq!(m.whirl_class, WhirlClass::BackwardWhirl, "{m:?}");
        assert!(m.whirl_ratio < 0.0);
        for revolutions in [0.98, -0.98] {
            let m = classify(turning(revolutions), 1.0, c);
            assert_eq!(m.whirl_class, WhirlClass::Rocking, "{m:?}");
        }
    }

    #[test]
    fn whirl_needs_contact_half_the_window() {
        // Flights of 0.4 c: not rocking, so below half contact a whirl is bouncing.
        let flight = 0.4 * 0.125e-3;
        let m = classify(turning(-3.0), 0.52, flight);
        assert_eq!(m.whirl_class, WhirlClass::BackwardWhirl, "{m:?}");
        assert!(
            (m.whirl_window_contact_fraction - 0.52).abs() < 2e-3,
            "{m:?}"
        );
        let m = classify(turning(-3.0), 0.48, flight);
        assert_eq!(m.whirl_class, WhirlClass::Bouncing, "{m:?}");
    }

    #[test]
    fn rocking_needs_nine_tenths_contact_or_flights_below_a_twentieth_of_c() {
        let c = 0.125e-3;
        let still = |_: f64| 0.0;
        for (contact, flight, class) in [
            (0.92, 0.06 * c, WhirlClass::Rocking),
            (0.88, 0.06 * c, WhirlClass::Bouncing),
            (0.88, 0.04 * c, WhirlClass::Rocking),
            (0.3, 0.04 * c, WhirlClass::Rocking),
            (0.3, 0.06 * c, WhirlClass::Bouncing),
        ] {
            let m = classify(still, contact, flight);
            assert_eq!(
                m.whirl_class, class,
                "contact {contact}, flight {flight}: {m:?}"
            );
        }
    }

    #[test]
    fn episodes_closer_than_the_window_merge() {
        let mut e = Episodes::default();
        let pattern = [
            (0.0, true),
            (0.1e-3, false),
            (0.5e-3, true),
            (0.6e-3, false),
            (3e-3, true),
        ];
        for (t, touching) in pattern {
            e.update(t, t + 0.1e-3, touching, 1e-3);
        }
        assert_eq!(e.count, 2);
    }

    #[test]
    fn orbit_radii_are_the_largest_distances_from_the_centre() {
        let problem = paper();
        let mut acc = Accumulator::new(&problem);
        let obs = observed(0.0, Vector2::new(1.0, 0.0), -1e-5);
        // The rotor 3 um down and 4 um across, then the sleeve 12 um across and 5 um up: the
        // radii are 5 um and 13 um, whatever the step's order.
        let mut y = State::zeros();
        y[idx::ROTOR] = 3e-6;
        y[idx::ROTOR + 1] = 4e-6;
        acc.step(0.0, 1e-6, &y, &obs);
        let mut y = State::zeros();
        y[idx::SLEEVE] = -5e-6;
        y[idx::SLEEVE + 1] = 12e-6;
        acc.step(1e-6, 2e-6, &y, &obs);
        let pre_drop = PreDrop {
            contact: false,
            margin: 1.0,
        };
        let m = acc.finish(&y, &pre_drop, 2e-6);
        assert!(
            (m.max_rotor_radius_m - 5e-6).abs() < 1e-18,
            "{}",
            m.max_rotor_radius_m
        );
        assert!(
            (m.max_sleeve_radius_m - 13e-6).abs() < 1e-18,
            "{}",
            m.max_sleeve_radius_m
        );
        // 5 um of the bundled 0.5 mm air gap.
        assert!(
            (m.rotor_radius_over_air_gap - 0.01).abs() < 1e-15,
            "{}",
            m.rotor_radius_over_air_gap
        );
    }

    #[test]
    fn the_ball_load_reads_the_race_displacement_across_as_well_as_down() {
        // The race pushed 4 um sideways (+Y) against 100 N along +Y: the most loaded ball
        // is the one nearest +Y, loaded; read as the race at the centre, no ball would be.
        let problem = paper();
        let mut acc = Accumulator::new(&problem);
        let mut y = State::zeros();
        y[idx::RACE + 1] = 4e-6;
        let mut obs = observed(100.0, Vector2::new(0.0, 1.0), 1e-6);
        obs.ball_force = Vector2::new(0.0, 100.0);
        let load = acc.ball_load_at(&y, &obs);
        let expected = acc.balls.max_ball_load(
            Vector2::new(0.0, 4e-6),
            Vector2::new(0.0, 1.0),
            0.0,
            obs.ball_force,
        );
        assert!(load > 10.0 && load == expected, "{load} N, {expected} N");
    }

    #[test]
    fn only_a_force_at_or_above_the_running_peak_is_worth_locating_after_the_first_impact() {
        let problem = paper();
        let mut acc = Accumulator::new(&problem);
        let obs = |f_n: f64| observed(f_n, Vector2::new(1.0, 0.0), 1e-6);
        let y = State::zeros();
        // The weight is reached at 1 us; the first-impact window closes 2 ms later.
        acc.step(0.0, 1e-6, &y, &obs(300.0));
        let late = 0.01;
        acc.step(late - 1e-6, late, &y, &obs(200.0));
        assert!(acc.holds_peak(late, 300.0));
        assert!(acc.holds_peak(late, 400.0));
        assert!(!acc.holds_peak(late, 250.0));
        // Inside the window, a force above the first impact's running peak counts too.
        assert!(acc.holds_peak(1e-3, 300.0));
        assert!(!acc.holds_peak(1e-3, 299.0));
    }
}
