//! The figures past which a drop's objective is above a bound: the branch and bound of a
//! design study.

use super::spec::{ForceMetric, Mode, ObjectiveSpec};
use crate::metrics::LossBounds;
use crate::problem::Problem;

impl ObjectiveSpec {
    /// The figures past which a drop of `problem` has an objective above `bound`, one per
    /// bearing plane (as [`ObjectiveSpec::margins`] judges them): its force term above
    /// `bound` (the peak force; not the first-impact peak, which a later peak does not
    /// raise), and, when a violated hard constraint's penalty alone exceeds `bound`, a
    /// collision, orbit, penetration or overload short of the required margin. Each of these
    /// figures only worsens as the drop goes on, so a drop past one can end there: the branch
    /// and bound of a design study whose best design so far has objective `bound`.
    pub fn loss_bounds(&self, problem: &Problem, bound: f64) -> Vec<LossBounds> {
        let planes: Vec<Problem> = match problem.plane_problems() {
            Some(planes) => planes.into(),
            None => vec![problem.clone()],
        };
        let hard = |mode: Mode| mode == Mode::Hard && bound < self.infeasible_penalty;
        let keep = 1.0 - self.required_margin;
        planes
            .iter()
            .map(|plane| {
                let cb = &plane.catcher_bearing;
                let bearings = f64::from(cb.count);
                let reference = self.reference_force_n.unwrap_or(cb.static_load_rating_n);
                let mut race_force_n = match self.force_metric {
                    ForceMetric::Peak if self.force_weight > 0.0 => {
                        bound / self.force_weight * bearings * reference
                    }
                    _ => f64::INFINITY,
                };
                if hard(self.cb_overload) {
                    race_force_n = race_force_n.min(keep * cb.static_load_rating_n * bearings);
                }
                let limit =
                    |mode: Mode, value: f64, none: f64| if hard(mode) { value } else { none };
                LossBounds {
                    race_force_n,
                    rotor_sleeve_gap_m: limit(
                        self.collision,
                        self.required_margin * plane.buffer.rotor_clearance_m,
                        f64::NEG_INFINITY,
                    ),
                    rotor_radius_m: limit(
                        self.orbit,
                        keep * self.orbit_limit_m.unwrap_or(plane.amb.air_gap_m),
                        f64::INFINITY,
                    ),
                    penetration_m: limit(
                        self.contact_out_of_range,
                        keep * plane.contact.penetration_limit_m,
                        f64::INFINITY,
                    ),
                }
            })
            .collect()
    }
}
