//! The two-plane rotor's own values: its inertias, its unbalance and where its planes sit.

use super::{named, Checker, Rule, ANGLE};
use crate::problem::{compact_number, ProblemDoc, TwoPlane};
use crate::Result;

/// Largest couple unbalance (rad): the model takes the principal axis's tilt as small.
const COUPLE_UNBALANCE_MAX_RAD: f64 = 0.05;

/// Closest two AMBs may sit (m) and still hold the rotor's tilt between them.
const AMB_SPAN_MIN_M: f64 = 1e-3;

impl TwoPlane {
    /// Checks the two-plane values alone and against each other; each plane's own sections
    /// are checked before, as planar ones.
    pub(in crate::problem) fn validate(&self, doc: &ProblemDoc) -> Result<()> {
        use Rule::*;
        let c = Checker { doc };
        let r = &self.rotor;
        let transverse_key = "two_plane.transverse_inertia_kg_m2";
        c.num(
            transverse_key,
            r.transverse_inertia_kg_m2,
            Positive(1e6),
            "",
        )?;
        c.num(
            "two_plane.mass_centre_m",
            r.mass_centre_m,
            Within(-100.0, 100.0),
            " from the axial datum",
        )?;
        c.num(
            "two_plane.eccentricity_phase_deg",
            r.eccentricity_phase_deg,
            ANGLE,
            "",
        )?;
        c.num(
            "two_plane.couple_unbalance_rad",
            r.couple_unbalance_rad,
            NonNegative(COUPLE_UNBALANCE_MAX_RAD),
            "; the model's tilts are small, and the phase gives the direction",
        )?;
        c.num(
            "two_plane.couple_unbalance_phase_deg",
            r.couple_unbalance_phase_deg,
            ANGLE,
            "",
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
                    " from the axial datum",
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
                    named(polar_key, r.polar_inertia_kg_m2),
                    named(transverse_key, r.transverse_inertia_kg_m2),
                    compact_number(bound / 2.0)
                )
            },
        )
    }
}
