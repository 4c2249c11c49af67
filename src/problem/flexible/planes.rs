//! The catcher-bearing planes of a rotor carried on two of them, whichever rotor it is: the
//! planar machine each plane stands for (its figures are judged against it, its heat taken on
//! it), the share of the rotor's weight each carries at rest, and where each sits.

use super::{Flexible, FlexibleRotor};
use crate::problem::Problem;

impl FlexibleRotor {
    /// The rotor's mass (kg): shaft and discs.
    pub fn mass_kg(&self) -> f64 {
        self.all_elements().map(|(_, e)| e.mass_kg()).sum::<f64>()
            + self.discs.iter().map(|d| d.mass_kg).sum::<f64>()
    }

    /// The axial position of the rotor's mass centre from its left end (m).
    pub fn mass_centre_m(&self) -> f64 {
        let z = self.node_positions_m();
        let shaft: f64 = self
            .all_elements()
            .map(|(i, e)| e.mass_kg() * 0.5 * (z[i] + z[i + 1]))
            .sum();
        let discs: f64 = self.discs.iter().map(|d| d.mass_kg * z[d.node]).sum();
        (shaft + discs) / self.mass_kg()
    }
}

impl Flexible {
    /// Axial positions of the catcher bearings from the shaft's left end (m).
    pub fn plane_positions_m(&self) -> [f64; 2] {
        let z = self.rotor.node_positions_m();
        self.planes().map(|p| z[p.node])
    }

    /// The share of the rotor's weight the catcher bearing of plane `k` carries at rest: the
    /// lever rule about the other plane's bearing, exact for any shaft on two supports; 0 or
    /// 1 when the mass centre lies outside the bearings.
    pub fn rest_share(&self, k: usize) -> f64 {
        let z = self.plane_positions_m();
        ((z[1 - k] - self.rotor.mass_centre_m()) / (z[1 - k] - z[k])).clamp(0.0, 1.0)
    }

    /// The planar machine catcher-bearing plane `k` stands for, as a two-plane rotor's plane
    /// does (`TwoPlane::plane_problem`): `problem` with the plane's sleeve, buffer, catcher
    /// bearing and contact, and as rotor mass the share of the rotor the plane carries at
    /// rest; the shared AMB section stays, for the air gap.
    pub fn plane_problem(&self, problem: &Problem, k: usize) -> Problem {
        let plane = self.planes()[k];
        let mut seen = problem.clone();
        seen.flexible = None;
        seen.rotor.mass_kg = self.rotor.mass_kg() * self.rest_share(k);
        seen.sleeve = plane.sleeve.clone();
        seen.buffer = plane.buffer.clone();
        seen.catcher_bearing = plane.catcher_bearing.clone();
        seen.contact = plane.contact.clone();
        seen
    }
}

impl Problem {
    /// Whether the rotor is carried on two catcher-bearing planes (two-plane or flexible).
    pub fn on_two_planes(&self) -> bool {
        self.two_plane.is_some() || self.flexible.is_some()
    }

    /// The planar machines a rotor on two catcher-bearing planes stands for at planes A and
    /// B (two-plane or flexible); `None` for the planar rotor.
    pub fn plane_problems(&self) -> Option<[Problem; 2]> {
        if let Some(machine) = &self.two_plane {
            return Some([0, 1].map(|k| machine.plane_problem(self, k)));
        }
        let machine = self.flexible.as_ref()?;
        Some([0, 1].map(|k| machine.plane_problem(self, k)))
    }

    /// Each catcher-bearing plane's axial position (m, from the rotor's own datum) and the
    /// share of the rotor's weight it carries at rest, for a rotor on two planes.
    pub fn plane_layout(&self) -> Option<[(f64, f64); 2]> {
        if let Some(machine) = &self.two_plane {
            return Some(
                [0, 1].map(|k| (machine.planes()[k].cb_position_m, machine.rest_share(k))),
            );
        }
        let machine = self.flexible.as_ref()?;
        let z = machine.plane_positions_m();
        Some([0, 1].map(|k| (z[k], machine.rest_share(k))))
    }
}
