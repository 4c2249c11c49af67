//! Range checks of every problem value: a bad value is reported with its key and what is
//! allowed, before any simulation starts.

use super::{Problem, ProblemDoc};
use crate::Result;

/// What a number must satisfy.
#[derive(Clone, Copy)]
enum Rule {
    Positive,
    NonNegative,
    Finite,
    /// Open on the left, closed on the right.
    Within(f64, f64),
}

impl Rule {
    fn holds(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Rule::Positive => v > 0.0,
                Rule::NonNegative => v >= 0.0,
                Rule::Finite => true,
                Rule::Within(lo, hi) => v > lo && v <= hi,
            }
    }

    fn describe(self, unit: &str) -> String {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" ({unit})")
        };
        match self {
            Rule::Positive => format!("must be a finite number > 0{unit}"),
            Rule::NonNegative => format!("must be a finite number >= 0{unit}"),
            Rule::Finite => format!("must be a finite number{unit}"),
            Rule::Within(lo, hi) => format!("must be in ({lo:e}, {hi:e}]{unit}"),
        }
    }
}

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
}

impl Problem {
    /// Checks every value against its allowed range; the first violation is the error.
    pub(super) fn validate(&self, doc: &ProblemDoc) -> Result<()> {
        use Rule::*;
        let c = Checker { doc };
        let r = &self.rotor;
        c.num("rotor.mass_kg", r.mass_kg, Positive, "kg")?;
        c.num(
            "rotor.polar_inertia_kg_m2",
            r.polar_inertia_kg_m2,
            Positive,
            "kg m^2",
        )?;
        c.num("rotor.eccentricity_m", r.eccentricity_m, NonNegative, "m")?;
        c.num("rotor.speed_rpm", r.speed_rpm, Within(-2e5, 2e5), "rpm")?;

        let s = &self.sleeve;
        c.num("sleeve.mass_kg", s.mass_kg, Positive, "kg")?;
        c.num("sleeve.race_clearance_m", s.race_clearance_m, Positive, "m")?;

        let b = &self.buffer;
        c.num(
            "buffer.stiffness_n_per_m",
            b.stiffness_n_per_m,
            Positive,
            "N/m",
        )?;
        c.num(
            "buffer.damping_n_s_per_m",
            b.damping_n_s_per_m,
            NonNegative,
            "N s/m",
        )?;
        c.num(
            "buffer.rotor_clearance_m",
            b.rotor_clearance_m,
            Positive,
            "m",
        )?;

        let a = &self.amb;
        c.num(
            "amb.stiffness_n_per_m",
            a.stiffness_n_per_m,
            Positive,
            "N/m",
        )?;
        c.num(
            "amb.damping_n_s_per_m",
            a.damping_n_s_per_m,
            NonNegative,
            "N s/m",
        )?;
        c.num("amb.air_gap_m", a.air_gap_m, Positive, "m")?;
        c.num("amb.drop_phase_deg", a.drop_phase_deg, Finite, "deg")?;
        c.require(
            "amb.air_gap_m",
            a.air_gap_m > s.race_clearance_m,
            format!(
                "the AMB air gap must exceed the CB clearance sleeve.race_clearance_m = {:e} m, \
                 or the rotor would touch the AMB before the catcher bearing",
                s.race_clearance_m
            ),
        )?;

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
            Positive,
            "m",
        )?;
        c.num("catcher_bearing.width_m", cb.width_m, Positive, "m")?;
        c.num(
            "catcher_bearing.ball_diameter_m",
            cb.ball_diameter_m,
            Positive,
            "m",
        )?;
        c.require(
            "catcher_bearing.outer_diameter_m",
            cb.outer_diameter_m.is_finite() && cb.outer_diameter_m > cb.bore_diameter_m,
            "must exceed catcher_bearing.bore_diameter_m (m)",
        )?;
        c.require(
            "catcher_bearing.pitch_diameter_m",
            cb.pitch_diameter_m.is_finite()
                && cb.pitch_diameter_m > cb.bore_diameter_m
                && cb.pitch_diameter_m < cb.outer_diameter_m
                && cb.pitch_diameter_m > cb.ball_diameter_m,
            "must lie between the bore and outer diameters and exceed the ball diameter (m)",
        )?;
        c.num(
            "catcher_bearing.conformity",
            cb.conformity,
            Within(0.5, 1.0),
            "",
        )?;
        c.num(
            "catcher_bearing.radial_clearance_m",
            cb.radial_clearance_m,
            NonNegative,
            "m",
        )?;
        c.num(
            "catcher_bearing.youngs_modulus_pa",
            cb.youngs_modulus_pa,
            Positive,
            "Pa",
        )?;
        c.num(
            "catcher_bearing.poisson_ratio",
            cb.poisson_ratio,
            Within(0.0, 0.5),
            "",
        )?;
        if let Some(k_n) = cb.ball_stiffness_n_per_m1_5 {
            c.num(
                "catcher_bearing.ball_stiffness_n_per_m1_5",
                k_n,
                Positive,
                "N/m^1.5",
            )?;
        }
        c.num(
            "catcher_bearing.ball_offset_deg",
            cb.ball_offset_deg,
            Finite,
            "deg",
        )?;
        c.num(
            "catcher_bearing.race_mass_kg",
            cb.race_mass_kg,
            Positive,
            "kg",
        )?;
        c.num(
            "catcher_bearing.race_inertia_kg_m2",
            cb.race_inertia_kg_m2,
            Positive,
            "kg m^2",
        )?;
        c.num(
            "catcher_bearing.damping_n_s_per_m",
            cb.damping_n_s_per_m,
            NonNegative,
            "N s/m",
        )?;
        c.num(
            "catcher_bearing.static_load_rating_n",
            cb.static_load_rating_n,
            Positive,
            "N",
        )?;
        c.num(
            "catcher_bearing.palmgren_f_l",
            cb.palmgren_f_l,
            NonNegative,
            "",
        )?;
        c.num(
            "catcher_bearing.palmgren_f_0",
            cb.palmgren_f_0,
            NonNegative,
            "",
        )?;
        c.num(
            "catcher_bearing.oil_viscosity_cst",
            cb.oil_viscosity_cst,
            NonNegative,
            "cSt",
        )?;
        c.num(
            "catcher_bearing.drag_sign_speed_rad_per_s",
            cb.drag_sign_speed_rad_per_s,
            Positive,
            "rad/s",
        )?;
        c.require(
            "sleeve.race_clearance_m",
            s.race_clearance_m < cb.bore_diameter_m / 2.0,
            "must be smaller than the inner-race bore radius (m)",
        )?;

        let k = &self.contact;
        c.num(
            "contact.stiffness_n_per_m10_9",
            k.stiffness_n_per_m10_9,
            Positive,
            "N/m^(10/9)",
        )?;
        c.num(
            "contact.damping_alpha_s_per_m",
            k.damping_alpha_s_per_m,
            NonNegative,
            "s/m",
        )?;
        c.num(
            "contact.friction_dynamic",
            k.friction_dynamic,
            NonNegative,
            "",
        )?;
        c.num(
            "contact.friction_static",
            k.friction_static,
            NonNegative,
            "",
        )?;
        c.require(
            "contact.friction_static",
            k.friction_static >= k.friction_dynamic,
            format!(
                "must be >= contact.friction_dynamic = {} (mu_s >= mu_d)",
                k.friction_dynamic
            ),
        )?;
        c.num(
            "contact.stick_window_m_per_s",
            k.stick_window_m_per_s,
            Positive,
            "m/s",
        )?;
        c.num(
            "contact.regularisation_speed_m_per_s",
            k.regularisation_speed_m_per_s,
            Positive,
            "m/s",
        )?;
        c.num(
            "contact.penetration_limit_m",
            k.penetration_limit_m,
            Positive,
            "m",
        )?;

        c.num(
            "model.gravity_m_per_s2",
            self.model.gravity_m_per_s2,
            NonNegative,
            "m/s^2",
        )?;

        let sim = &self.simulation;
        c.num(
            "simulation.duration_s",
            sim.duration_s,
            Within(0.0, 100.0),
            "s",
        )?;
        c.num("simulation.rtol", sim.rtol, Within(1e-14, 0.1), "")?;
        c.num(
            "simulation.atol_position_m",
            sim.atol_position_m,
            Within(0.0, 1e-3),
            "m",
        )?;
        c.num(
            "simulation.atol_angle_rad",
            sim.atol_angle_rad,
            Within(0.0, 1.0),
            "rad",
        )?;
        c.num(
            "simulation.atol_velocity_m_per_s",
            sim.atol_velocity_m_per_s,
            Within(0.0, 1.0),
            "m/s",
        )?;
        c.num(
            "simulation.atol_spin_rad_per_s",
            sim.atol_spin_rad_per_s,
            Within(0.0, 10.0),
            "rad/s",
        )?;
        c.num("simulation.max_step_s", sim.max_step_s, Positive, "s")?;
        c.num("simulation.min_step_s", sim.min_step_s, Positive, "s")?;
        c.require(
            "simulation.min_step_s",
            sim.min_step_s < sim.max_step_s,
            "must be smaller than simulation.max_step_s (s)",
        )?;
        c.num(
            "simulation.output_interval_s",
            sim.output_interval_s,
            Positive,
            "s",
        )?;
        c.require(
            "simulation.output_interval_s",
            sim.duration_s / sim.output_interval_s <= 1e7,
            "gives more than 1e7 samples: use a larger interval (s)",
        )?;
        c.require(
            "simulation.max_steps",
            sim.max_steps >= 10,
            "must be at least 10 steps",
        )?;

        let m = &self.metrics;
        c.num(
            "metrics.first_impact_window_s",
            m.first_impact_window_s,
            Positive,
            "s",
        )?;
        c.num(
            "metrics.impact_merge_window_s",
            m.impact_merge_window_s,
            NonNegative,
            "s",
        )?;
        c.num(
            "metrics.whirl_window_fraction",
            m.whirl_window_fraction,
            Within(0.0, 1.0),
            "",
        )
    }
}
