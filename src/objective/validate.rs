//! The checks of `[objective]` against the rest of the problem file.

use super::constraints::SPIN_DOWN_CONSTRAINTS;
use super::spec::{Mode, ObjectiveSpec};
use crate::problem::ProblemDoc;
use crate::Result;

impl ObjectiveSpec {
    /// Reads and validates `[objective]` (all keys optional).
    pub fn from_doc(doc: &ProblemDoc) -> Result<Self> {
        let spec: ObjectiveSpec = doc.deserialize_part("objective")?;
        let positive = |key: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(doc.invalid(key, "must be a finite number > 0"))
            }
        };
        let non_negative = |key: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(doc.invalid(key, "must be a finite number >= 0"))
            }
        };
        if let Some(f) = spec.reference_force_n {
            positive("objective.reference_force_n", f)?;
        }
        if let Some(l) = spec.orbit_limit_m {
            positive("objective.orbit_limit_m", l)?;
        }
        for (key, w) in [
            ("objective.force_weight", spec.force_weight),
            ("objective.collision_weight", spec.collision_weight),
            ("objective.orbit_weight", spec.orbit_weight),
            (
                "objective.backward_whirl_weight",
                spec.backward_whirl_weight,
            ),
            (
                "objective.pre_drop_contact_weight",
                spec.pre_drop_contact_weight,
            ),
            (
                "objective.contact_out_of_range_weight",
                spec.contact_out_of_range_weight,
            ),
            ("objective.cb_overload_weight", spec.cb_overload_weight),
            (
                "objective.contact_stress_weight",
                spec.contact_stress_weight,
            ),
            (
                "objective.temperature_rise_weight",
                spec.temperature_rise_weight,
            ),
            (
                "objective.drops_survived_weight",
                spec.drops_survived_weight,
            ),
            (
                "objective.internal_clearance_weight",
                spec.internal_clearance_weight,
            ),
            (
                "objective.race_clearance_weight",
                spec.race_clearance_weight,
            ),
            ("objective.infeasible_penalty", spec.infeasible_penalty),
            (
                "objective.disc_clearance_weight",
                spec.disc_clearance_weight,
            ),
        ] {
            non_negative(key, w)?;
        }
        positive("objective.failure_penalty", spec.failure_penalty)?;
        positive(
            "objective.contact_stress_limit_pa",
            spec.contact_stress_limit_pa,
        )?;
        positive(
            "objective.temperature_rise_limit_k",
            spec.temperature_rise_limit_k,
        )?;
        if !(spec.required_drops.is_finite() && spec.required_drops >= 1.0) {
            return Err(doc.invalid("objective.required_drops", "must be a finite number >= 1"));
        }
        if spec.drops_survived != Mode::Off
            && doc
                .table()
                .get("catcher_bearing")
                .and_then(|cb| cb.get("dynamic_load_rating_n"))
                .is_none()
        {
            return Err(doc.invalid(
                "objective.drops_survived",
                "needs catcher_bearing.dynamic_load_rating_n (N), the bearing's basic dynamic \
                 load rating, to estimate the drops the bearing survives",
            ));
        }
        let to_rest = doc
            .table()
            .get("simulation")
            .and_then(|sim| sim.get("until"))
            .and_then(|until| until.as_str())
            == Some("rest");
        for (name, mode, _) in spec.constraint_modes() {
            if SPIN_DOWN_CONSTRAINTS.contains(&name) && mode != Mode::Off && !to_rest {
                return Err(doc.invalid(
                    &format!("objective.{name}"),
                    "is judged over the spin-down: set simulation.until = \"rest\" so that \
                     every evaluation runs to rest (docs/model.md, \"Spin-down criteria in the \
                     design loop\"), or set it \"off\"",
                ));
            }
        }
        spec.check_disc_clearance(doc)?;
        if !(0.0..1.0).contains(&spec.required_margin) {
            return Err(doc.invalid("objective.required_margin", "must be in [0, 1)"));
        }
        Ok(spec)
    }

    /// Refuses a disc clearance that is not a length, one on a rigid rotor, and the
    /// constraint on without a clearance or without a disc.
    fn check_disc_clearance(&self, doc: &ProblemDoc) -> Result<()> {
        let given = self.disc_clearance_m.is_some();
        if self.disc_clearance == Mode::Off && !given {
            return Ok(());
        }
        let table = doc.table();
        let flexible = table
            .get("model")
            .and_then(|m| m.get("rotor"))
            .and_then(|r| r.as_str())
            == Some("flexible");
        let key = if given {
            "objective.disc_clearance_m"
        } else {
            "objective.disc_clearance"
        };
        if !flexible {
            return Err(doc.invalid(
                key,
                "applies to a flexible rotor only ([model] rotor = \"flexible\"): a rigid \
                 rotor does not bend, so its discs have no deflection of their own",
            ));
        }
        match self.disc_clearance_m {
            None => Err(doc.invalid(
                "objective.disc_clearance",
                "needs objective.disc_clearance_m (m), the radial clearance of the discs to \
                 their seals or stators",
            )),
            Some(c) if !(c.is_finite() && c > 0.0) => Err(doc.invalid(
                "objective.disc_clearance_m",
                "must be a finite number > 0 (m)",
            )),
            Some(_) => Ok(()),
        }
    }
}
