//! Checks of every problem value, alone and against the others: a bad value is reported with
//! its key, its value and what is allowed, before any simulation starts.
//!
//! Every bound is physical or a limit of the model; each says why where it is not obvious.

use super::{compact_number, BufferKind, Problem, ProblemDoc, TwoPlane, Until};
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

struct Checker<'a> {
    doc: &'a ProblemDoc,
}

impl Checker<'_> {
    fn num(&self, key: &str, value: f64, rule: Rule, unit: &str) -> Result<()> {
        if rule.holds(value) {
            Ok(())
        } else {
            Err(self.doc.invalid(key, rule.describe(unit)))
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
fn named(key: &str, value: f64, unit: &str) -> String {
    format!("{key} = {} {unit}", compact_number(value))
        .trim_end()
        .to_string()
}

impl Problem {
    /// Checks every value against its allowed range, then against the other values; the
    /// first violation is the error.
    pub(super) fn validate(&self, doc: &ProblemDoc) -> Result<()> {
        self.check_ranges(doc)?;
        self.check_geometry(doc)?;
        self.check_run(doc)
    }

    fn check_ranges(&self, doc: &ProblemDoc) -> Result<()> {
        use Rule::*;
        let c = Checker { doc };
        let r = &self.rotor;
        // Masses and inertias up to those of the largest turbomachinery on AMBs.
        c.num("rotor.mass_kg", r.mass_kg, Positive(1e5), "kg")?;
        c.num(
            "rotor.polar_inertia_kg_m2",
            r.polar_inertia_kg_m2,
            Positive(1e5),
            "kg m^2",
        )?;
        c.num(
            "rotor.eccentricity_m",
            r.eccentricity_m,
            NonNegative(1e-2),
            "m",
        )?;
        c.num("rotor.speed_rpm", r.speed_rpm, Within(-2e5, 2e5), "rpm")?;
        // Up to the torques of the largest AMB machines' motors.
        c.num(
            "rotor.brake_torque_n_m",
            r.brake_torque_n_m,
            NonNegative(1e6),
            "N m",
        )?;

        let s = &self.sleeve;
        c.num("sleeve.mass_kg", s.mass_kg, Positive(1e5), "kg")?;
        c.num(
            "sleeve.race_clearance_m",
            s.race_clearance_m,
            Positive(1.0),
            "m",
        )?;

        let b = &self.buffer;
        c.num(
            "buffer.stiffness_n_per_m",
            b.stiffness_n_per_m,
            Positive(1e12),
            "N/m",
        )?;
        c.num(
            "buffer.damping_n_s_per_m",
            b.damping_n_s_per_m,
            NonNegative(1e7),
            "N s/m",
        )?;
        c.num(
            "buffer.rotor_clearance_m",
            b.rotor_clearance_m,
            Positive(1.0),
            "m",
        )?;

        let a = &self.amb;
        c.num(
            "amb.stiffness_n_per_m",
            a.stiffness_n_per_m,
            Positive(1e10),
            "N/m",
        )?;
        c.num(
            "amb.damping_n_s_per_m",
            a.damping_n_s_per_m,
            NonNegative(1e7),
            "N s/m",
        )?;
        c.num("amb.air_gap_m", a.air_gap_m, Positive(1.0), "m")?;
        c.num("amb.drop_phase_deg", a.drop_phase_deg, ANGLE, "deg")?;

        let cb = &self.catcher_bearing;
        c.require(
            "catcher_bearing.count",
            (1..=8).contains(&cb.count),
            "must be a whole number of bearings from 1 to 8",
        )?;
        c.require(
            "catcher_bearing.ball_count",
            (3..=64).contains(&cb.ball_count),
            "must be a whole number of balls from 3 to 64",
        )?;
        c.num(
            "catcher_bearing.bore_diameter_m",
            cb.bore_diameter_m,
            Positive(10.0),
            "m",
        )?;
        c.num(
            "catcher_bearing.outer_diameter_m",
            cb.outer_diameter_m,
            Positive(10.0),
            "m",
        )?;
        c.num(
            "catcher_bearing.pitch_diameter_m",
            cb.pitch_diameter_m,
            Positive(10.0),
            "m",
        )?;
        c.num("catcher_bearing.width_m", cb.width_m, Positive(10.0), "m")?;
        c.num(
            "catcher_bearing.ball_diameter_m",
            cb.ball_diameter_m,
            Positive(1.0),
            "m",
        )?;
        // Groove radius over ball diameter: above 0.5 (a ball fits its groove, and the Hertz
        // curvature sum stays positive); deep-groove bearings use 0.51 - 0.54.
        c.num(
            "catcher_bearing.conformity",
            cb.conformity,
            Above(0.5, 1.0),
            "",
        )?;
        c.num(
            "catcher_bearing.radial_clearance_m",
            cb.radial_clearance_m,
            NonNegative(1e-2),
            "m",
        )?;
        c.num(
            "catcher_bearing.youngs_modulus_pa",
            cb.youngs_modulus_pa,
            Within(YOUNGS_MODULUS_PA.0, YOUNGS_MODULUS_PA.1),
            "Pa, engineering polymers to diamond",
        )?;
        c.num(
            "catcher_bearing.poisson_ratio",
            cb.poisson_ratio,
            Above(0.0, 0.5),
            "",
        )?;
        if let Some(k_n) = cb.ball_stiffness_n_per_m1_5 {
            c.num(
                "catcher_bearing.ball_stiffness_n_per_m1_5",
                k_n,
                Positive(1e13),
                "N/m^1.5",
            )?;
        }
        c.num(
            "catcher_bearing.ball_offset_deg",
            cb.ball_offset_deg,
            ANGLE,
            "deg",
        )?;
        c.num(
            "catcher_bearing.race_mass_kg",
            cb.race_mass_kg,
            Positive(1e4),
            "kg",
        )?;
        c.num(
            "catcher_bearing.race_inertia_kg_m2",
            cb.race_inertia_kg_m2,
            Positive(1e4),
            "kg m^2",
        )?;
        c.num(
            "catcher_bearing.damping_n_s_per_m",
            cb.damping_n_s_per_m,
            NonNegative(1e7),
            "N s/m",
        )?;
        c.num(
            "catcher_bearing.static_load_rating_n",
            cb.static_load_rating_n,
            Positive(1e8),
            "N",
        )?;
        if let Some(c_dyn) = cb.dynamic_load_rating_n {
            c.num(
                "catcher_bearing.dynamic_load_rating_n",
                c_dyn,
                Positive(1e8),
                "N",
            )?;
        }
        // Palmgren's factors: f_l is 0.0003 - 0.003 for ball bearings, f_0 1 - 12 by
        // lubrication; the bounds leave an order of magnitude on top.
        c.num(
            "catcher_bearing.palmgren_f_l",
            cb.palmgren_f_l,
            NonNegative(0.1),
            "",
        )?;
        c.num(
            "catcher_bearing.palmgren_f_0",
            cb.palmgren_f_0,
            NonNegative(100.0),
            "",
        )?;
        c.num(
            "catcher_bearing.oil_viscosity_cst",
            cb.oil_viscosity_cst,
            NonNegative(1e5),
            "cSt",
        )?;
        c.num(
            "catcher_bearing.drag_sign_speed_rad_per_s",
            cb.drag_sign_speed_rad_per_s,
            Positive(100.0),
            "rad/s",
        )?;

        let k = &self.contact;
        c.num(
            "contact.stiffness_n_per_m10_9",
            k.stiffness_n_per_m10_9,
            Positive(1e14),
            "N/m^(10/9)",
        )?;
        // Hunt-Crossley's alpha is 0.08 - 0.5 s/m for metals; alpha times the impact speed
        // stays below 1 for any speed a drop reaches up to 10 s/m.
        c.num(
            "contact.damping_alpha_s_per_m",
            k.damping_alpha_s_per_m,
            NonNegative(10.0),
            "s/m",
        )?;
        c.num(
            "contact.friction_dynamic",
            k.friction_dynamic,
            NonNegative(FRICTION_MAX),
            "",
        )?;
        c.num(
            "contact.friction_static",
            k.friction_static,
            NonNegative(FRICTION_MAX),
            "",
        )?;
        c.num(
            "contact.stick_window_m_per_s",
            k.stick_window_m_per_s,
            Positive(1.0),
            "m/s",
        )?;
        c.num(
            "contact.regularisation_speed_m_per_s",
            k.regularisation_speed_m_per_s,
            Positive(10.0),
            "m/s",
        )?;
        c.num(
            "contact.penetration_limit_m",
            k.penetration_limit_m,
            Positive(1e-2),
            "m",
        )?;

        // Up to 100 g: shock-test rigs and vehicles; 0 is a drop without weight.
        c.num(
            "model.gravity_m_per_s2",
            self.model.gravity_m_per_s2,
            NonNegative(1000.0),
            "m/s^2",
        )?;

        let sim = &self.simulation;
        c.num(
            "simulation.duration_s",
            sim.duration_s,
            Within(DURATION_MIN_S, 100.0),
            "s; a shorter drop does not resolve even one impact",
        )?;
        c.num("simulation.rtol", sim.rtol, Above(1e-14, 0.1), "")?;
        c.num(
            "simulation.atol_position_m",
            sim.atol_position_m,
            Positive(1e-3),
            "m",
        )?;
        c.num(
            "simulation.atol_angle_rad",
            sim.atol_angle_rad,
            Positive(1.0),
            "rad",
        )?;
        c.num(
            "simulation.atol_velocity_m_per_s",
            sim.atol_velocity_m_per_s,
            Positive(1.0),
            "m/s",
        )?;
        c.num(
            "simulation.atol_spin_rad_per_s",
            sim.atol_spin_rad_per_s,
            Positive(10.0),
            "rad/s",
        )?;
        c.num("simulation.max_step_s", sim.max_step_s, Positive(1.0), "s")?;
        c.num("simulation.min_step_s", sim.min_step_s, Positive(1.0), "s")?;
        c.num(
            "simulation.output_interval_s",
            sim.output_interval_s,
            Positive(100.0),
            "s",
        )?;
        c.require(
            "simulation.max_steps",
            (10..=10_000_000_000).contains(&sim.max_steps),
            "must be a whole number of steps from 10 to 1e10",
        )?;
        // The cost of the last revolutions rises steeply: on the paper's machine a spin-down to
        // 1 rpm took 5 s, to 0.7 rpm more than 40 s and to 0.3 rpm more than 60 s (release
        // build, two loaded cores; 10 and 30 rpm took 4 to 5 s).
        c.require(
            "simulation.rest_speed_rpm",
            Rule::Within(MIN_REST_SPEED_RPM, 2e5).holds(sim.rest_speed_rpm),
            format!(
                "{}; below {MIN_REST_SPEED_RPM} rpm a spin-down's cost rises steeply (to 0.7 \
                 rpm it takes ten times as long as to 1 rpm) for a rotor already at rest in \
                 all but name",
                Rule::Within(MIN_REST_SPEED_RPM, 2e5).describe("rpm")
            ),
        )?;
        // The averaged model needs a check (30 ms of full dynamics) shorter than its interval.
        c.num(
            "simulation.check_interval_s",
            sim.check_interval_s,
            Within(0.05, 3600.0),
            "s",
        )?;

        let m = &self.metrics;
        c.num(
            "metrics.first_impact_window_s",
            m.first_impact_window_s,
            Positive(100.0),
            "s",
        )?;
        c.num(
            "metrics.impact_merge_window_s",
            m.impact_merge_window_s,
            NonNegative(100.0),
            "s",
        )?;
        c.num(
            "metrics.whirl_window_fraction",
            m.whirl_window_fraction,
            Above(0.0, 1.0),
            "",
        )?;

        // Heat capacities from a gram of steel to a large machine's bearing; conductances up
        // to a water-cooled housing; expansion up to that of polymers.
        let th = &self.thermal;
        for (key, v, rule, unit) in [
            (
                "thermal.race_heat_capacity_j_per_k",
                th.race_heat_capacity_j_per_k,
                Positive(1e7),
                "J/K",
            ),
            (
                "thermal.sleeve_heat_capacity_j_per_k",
                th.sleeve_heat_capacity_j_per_k,
                Positive(1e7),
                "J/K",
            ),
            (
                "thermal.race_conductance_w_per_k",
                th.race_conductance_w_per_k,
                NonNegative(1e5),
                "W/K",
            ),
            (
                "thermal.sleeve_conductance_w_per_k",
                th.sleeve_conductance_w_per_k,
                NonNegative(1e5),
                "W/K",
            ),
            (
                "thermal.sleeve_heat_share",
                th.sleeve_heat_share,
                Within(0.0, 1.0),
                "",
            ),
            (
                "thermal.expansion_per_k",
                th.expansion_per_k,
                NonNegative(2e-4),
                "1/K",
            ),
        ] {
            c.num(key, v, rule, unit)?;
        }
        Ok(())
    }

    /// The bearing, the clearances and the unbalance against each other.
    fn check_geometry(&self, doc: &ProblemDoc) -> Result<()> {
        let c = Checker { doc };
        let cb = &self.catcher_bearing;
        let (bore, outer, pitch, ball) = (
            cb.bore_diameter_m,
            cb.outer_diameter_m,
            cb.pitch_diameter_m,
            cb.ball_diameter_m,
        );
        let bore_key = "catcher_bearing.bore_diameter_m";
        let outer_key = "catcher_bearing.outer_diameter_m";
        let pitch_key = "catcher_bearing.pitch_diameter_m";
        let ball_key = "catcher_bearing.ball_diameter_m";
        c.consistent(&[outer_key, bore_key], outer > bore, |key| {
            if key == outer_key {
                format!("must exceed {}", named(bore_key, bore, "m"))
            } else {
                format!("must be smaller than {}", named(outer_key, outer, "m"))
            }
        })?;
        // The inner race's groove bottom lies at (d_m - D_b) / 2 and the outer's at
        // (d_m + D_b) / 2: both must leave ring material to the bore and outer diameters.
        let others = |key: &str, keys: &[(&str, f64)]| -> String {
            keys.iter()
                .filter(|(k, _)| *k != key)
                .map(|(k, v)| named(k, *v, "m"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        let section = [(bore_key, bore), (pitch_key, pitch), (ball_key, ball)];
        c.consistent(
            &[pitch_key, ball_key, bore_key],
            pitch - ball > bore,
            |key| {
                format!(
                    "the ball set does not fit the ring section: the inner groove bottom, \
                 (d_m - D_b) / 2, must lie outside the bore, d_m - D_b > d_i (with {})",
                    others(key, &section)
                )
            },
        )?;
        let section = [(outer_key, outer), (pitch_key, pitch), (ball_key, ball)];
        c.consistent(
            &[pitch_key, ball_key, outer_key],
            pitch + ball < outer,
            |key| {
                format!(
                    "the ball set does not fit the ring section: the outer groove bottom, \
                 (d_m + D_b) / 2, must lie inside the outer diameter, d_m + D_b < d_e (with {})",
                    others(key, &section)
                )
            },
        )?;
        let width_key = "catcher_bearing.width_m";
        c.consistent(&[ball_key, width_key], ball <= cb.width_m, |key| {
            if key == ball_key {
                format!(
                    "a ball must fit within the bearing's width, D_b <= B = {} m",
                    compact_number(cb.width_m)
                )
            } else {
                format!(
                    "the bearing must be as wide as its balls, B >= D_b = {} m",
                    compact_number(ball)
                )
            }
        })?;
        // Neighbouring ball centres are a chord d_m sin(pi / Z) apart; the balls overlap when
        // it is shorter than D_b.
        let balls_fit = |z: u32| ball <= pitch * (std::f64::consts::PI / f64::from(z)).sin();
        let most = (3..=cb.ball_count).rev().find(|&z| balls_fit(z));
        let count_key = "catcher_bearing.ball_count";
        c.consistent(
            &[count_key, ball_key, pitch_key],
            balls_fit(cb.ball_count),
            |_| {
                format!(
                    "{} balls of D_b = {} m overlap on a pitch circle of d_m = {} m: neighbours \
                     are d_m sin(pi / Z) apart, which must be >= D_b; {}",
                    cb.ball_count,
                    compact_number(ball),
                    compact_number(pitch),
                    match most {
                        Some(z) => format!("at most {z} such balls fit"),
                        None => "not even 3 such balls fit".to_string(),
                    }
                )
            },
        )?;
        let gamma_key = "catcher_bearing.radial_clearance_m";
        c.consistent(
            &[gamma_key, ball_key],
            cb.radial_clearance_m <= 0.05 * ball,
            |_| {
                format!(
                    "a radial internal clearance is a few micrometres to tens of micrometres, \
                     at most 5 % of the ball diameter D_b = {} m, i.e. {} m",
                    compact_number(ball),
                    compact_number(0.05 * ball)
                )
            },
        )?;

        let bore_radius = bore / 2.0;
        let thin = THIN_GAP * bore_radius;
        let gap = |key: &'static str, value: f64| -> Result<()> {
            c.consistent(&[key, bore_key], value <= thin, |_| {
                format!(
                    "must be at most {} of the bore radius d_i / 2 = {} m, i.e. {} m: the \
                     contact geometry takes sleeve, rotor and race as nearly equal circles",
                    THIN_GAP,
                    compact_number(bore_radius),
                    compact_number(thin)
                )
            })
        };
        let race = self.sleeve.race_clearance_m;
        let rotor = self.buffer.rotor_clearance_m;
        let elastic = self.model.buffer == BufferKind::Elastic;
        gap("sleeve.race_clearance_m", race)?;
        if elastic {
            gap("buffer.rotor_clearance_m", rotor)?;
        }
        gap("amb.air_gap_m", self.amb.air_gap_m)?;

        let race_key = "sleeve.race_clearance_m";
        let rotor_key = "buffer.rotor_clearance_m";
        let gap_key = "amb.air_gap_m";
        // The clearances in the rotor's way: c to the race and, with a buffer, s to its stop.
        let (clearance_keys, clearances) = if elastic {
            (vec![race_key, rotor_key], vec![race, rotor])
        } else {
            (vec![race_key], vec![race])
        };
        let clearances_text = clearance_keys
            .iter()
            .zip(&clearances)
            .map(|(k, v)| named(k, *v, "m"))
            .collect::<Vec<_>>()
            .join(", ");
        let with = |first: &'static str| -> Vec<&str> {
            std::iter::once(first)
                .chain(clearance_keys.iter().copied())
                .collect()
        };

        // The catcher bearing must stop the rotor before it reaches the AMB stator.
        let travel: f64 = clearances.iter().sum();
        let air_gap = self.amb.air_gap_m;
        c.consistent(&with(gap_key), air_gap > travel, |_| {
            format!(
                "the AMB air gap must exceed the rotor's travel to the catcher bearing, {} = {} m \
                 ({clearances_text}), or the rotor would touch the AMB stator first",
                if elastic { "c + s" } else { "c" },
                compact_number(travel),
            )
        })?;

        let smallest = clearances.iter().copied().fold(f64::INFINITY, f64::min);
        c.consistent(
            &with("rotor.eccentricity_m"),
            self.rotor.eccentricity_m < smallest,
            |_| {
                format!(
                    "the mass-centre offset must be smaller than every clearance \
                     ({clearances_text}): a rotor that far out of balance cannot be levitated \
                     inside them"
                )
            },
        )?;

        let limit_key = "contact.penetration_limit_m";
        c.consistent(
            &[limit_key, race_key],
            self.contact.penetration_limit_m <= race,
            |_| {
                format!(
                    "the contact law's range ends well before a penetration as deep as the \
                     clearance {}",
                    named(race_key, race, "m")
                )
            },
        )?;

        let k = &self.contact;
        let mu_s = "contact.friction_static";
        let mu_d = "contact.friction_dynamic";
        c.consistent(
            &[mu_s, mu_d],
            k.friction_static >= k.friction_dynamic,
            |key| {
                if key == mu_s {
                    format!(
                        "must be >= {} (mu_s >= mu_d: sticking holds at least what sliding does)",
                        named(mu_d, k.friction_dynamic, "")
                    )
                } else {
                    format!(
                        "must be <= {} (mu_s >= mu_d: sticking holds at least what sliding does)",
                        named(mu_s, k.friction_static, "")
                    )
                }
            },
        )
    }

    /// The integration and metric settings against each other and the drop's length.
    fn check_run(&self, doc: &ProblemDoc) -> Result<()> {
        let c = Checker { doc };
        let sim = &self.simulation;
        let min_key = "simulation.min_step_s";
        let max_key = "simulation.max_step_s";
        c.consistent(
            &[min_key, max_key],
            sim.min_step_s < sim.max_step_s,
            |key| {
                if key == min_key {
                    format!(
                        "must be smaller than {}",
                        named(max_key, sim.max_step_s, "s")
                    )
                } else {
                    format!("must exceed {}", named(min_key, sim.min_step_s, "s"))
                }
            },
        )?;
        let interval_key = "simulation.output_interval_s";
        let duration_key = "simulation.duration_s";
        c.consistent(
            &[interval_key, duration_key],
            sim.output_interval_s <= sim.duration_s,
            |key| {
                if key == interval_key {
                    format!(
                        "must be at most {}: a trace needs a sample after the drop",
                        named(duration_key, sim.duration_s, "s")
                    )
                } else {
                    format!(
                        "must be at least one output interval, {}",
                        named(interval_key, sim.output_interval_s, "s")
                    )
                }
            },
        )?;
        let rest_key = "simulation.rest_speed_rpm";
        let speed_key = "rotor.speed_rpm";
        c.consistent(
            &[rest_key, speed_key],
            sim.until == Until::Duration || sim.rest_speed_rpm < self.rotor.speed_rpm.abs(),
            |key| {
                if key == rest_key {
                    format!(
                        "must be below the drop speed, {}, for a spin-down to rest",
                        named(speed_key, self.rotor.speed_rpm.abs(), "rpm")
                    )
                } else {
                    format!(
                        "must exceed the rest speed {} for a spin-down to rest",
                        named(rest_key, sim.rest_speed_rpm, "rpm")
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

/// Largest couple unbalance (rad): the model takes the principal axis's tilt as small.
const COUPLE_UNBALANCE_MAX_RAD: f64 = 0.05;

/// Closest two AMBs may sit (m) and still hold the rotor's tilt between them.
const AMB_SPAN_MIN_M: f64 = 1e-3;

impl TwoPlane {
    /// Checks the two-plane values alone and against each other; each plane's own sections
    /// are checked before, as planar ones.
    pub(super) fn validate(&self, doc: &ProblemDoc) -> Result<()> {
        use Rule::*;
        let c = Checker { doc };
        let r = &self.rotor;
        let transverse_key = "two_plane.transverse_inertia_kg_m2";
        c.num(
            transverse_key,
            r.transverse_inertia_kg_m2,
            Positive(1e6),
            "kg m^2",
        )?;
        c.num(
            "two_plane.mass_centre_m",
            r.mass_centre_m,
            Within(-100.0, 100.0),
            "m from the axial datum",
        )?;
        c.num(
            "two_plane.eccentricity_phase_deg",
            r.eccentricity_phase_deg,
            ANGLE,
            "deg",
        )?;
        c.num(
            "two_plane.couple_unbalance_rad",
            r.couple_unbalance_rad,
            NonNegative(COUPLE_UNBALANCE_MAX_RAD),
            "rad; the model's tilts are small, and the phase gives the direction",
        )?;
        c.num(
            "two_plane.couple_unbalance_phase_deg",
            r.couple_unbalance_phase_deg,
            ANGLE,
            "deg",
        )?;
        for (name, plane) in [("a", &self.a), ("b", &self.b)] {
            for (key, value) in [
                ("cb_position_m", plane.cb_position_m),
                ("amb_position_m", plane.amb.position_m),
            ] {
                c.num(
                    &format!("two_plane.{name}.{key}"),
                    value,
                    Within(-100.0, 100.0),
                    "m from the axial datum",
                )?;
            }
        }
        let half_width = |plane: &crate::problem::Plane| {
            0.5 * plane.catcher_bearing.width_m * f64::from(plane.catcher_bearing.count)
        };
        let span = (self.b.cb_position_m - self.a.cb_position_m).abs();
        let least = half_width(&self.a) + half_width(&self.b);
        let cb_keys = ["two_plane.b.cb_position_m", "two_plane.a.cb_position_m"];
        c.consistent(&cb_keys, span >= least, |key| {
            let other = cb_keys.iter().find(|k| **k != key).expect("two keys");
            format!(
                "must be at least {} m from {other} ({} m): the two planes' bearings \
                 (count x width each) would overlap",
                compact_number(least),
                compact_number(if key == cb_keys[0] {
                    self.a.cb_position_m
                } else {
                    self.b.cb_position_m
                })
            )
        })?;
        let amb_keys = ["two_plane.b.amb_position_m", "two_plane.a.amb_position_m"];
        c.consistent(
            &amb_keys,
            (self.b.amb.position_m - self.a.amb.position_m).abs() >= AMB_SPAN_MIN_M,
            |_| {
                format!(
                    "the AMBs must sit at least {} m apart to hold the rotor's tilt",
                    compact_number(AMB_SPAN_MIN_M)
                )
            },
        )?;
        // For any body, I_z <= I_x + I_y about its mass centre: the polar inertia of the
        // assembly is at most twice its transverse inertia (sleeves included).
        let sleeves: f64 = [&self.a, &self.b]
            .iter()
            .map(|p| p.sleeve.mass_kg * (p.cb_position_m - r.mass_centre_m).powi(2))
            .sum();
        let bound = 2.0 * (r.transverse_inertia_kg_m2 + sleeves);
        let polar_key = "rotor.polar_inertia_kg_m2";
        c.consistent(
            &[polar_key, transverse_key],
            r.polar_inertia_kg_m2 <= bound,
            |_| {
                format!(
                    "{} is more than twice the transverse inertia {} (with the sleeves, {} kg \
                     m^2): no rigid body has I_p > I_x + I_y",
                    named(polar_key, r.polar_inertia_kg_m2, "kg m^2"),
                    named(transverse_key, r.transverse_inertia_kg_m2, "kg m^2"),
                    compact_number(bound / 2.0)
                )
            },
        )
    }
}
