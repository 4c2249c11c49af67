//! The sections of a two-plane rotor (docs/model.md, "Two bearing planes"): a rigid rotor with
//! its inertias and unbalances, and two bearing planes A and B, each with its own AMB, sleeve,
//! buffer, catcher bearing and contact. Axial positions are measured along the spin axis from
//! one datum (any fixed point of the rotor, e.g. its non-drive end), in metres.

use serde::{Deserialize, Serialize};

use super::schema::{Buffer, CatcherBearing, Contact, Sleeve};
use super::Problem;

/// The rigid rotor of a two-plane problem, with everything that spins fixed to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidRotor {
    /// `m` (kg): rotor mass, without the sleeves.
    pub mass_kg: f64,
    /// `I_t` (kg m^2): transverse inertia about the mass centre, without the sleeves.
    pub transverse_inertia_kg_m2: f64,
    /// `I_p` (kg m^2): polar inertia of the rotor assembly (rotor and both sleeves).
    pub polar_inertia_kg_m2: f64,
    /// Axial position of the mass centre from the datum (m).
    pub mass_centre_m: f64,
    /// `e` (m): static unbalance, the mass centre's distance from the spin axis.
    pub eccentricity_m: f64,
    /// Angle of the static unbalance from the spin-angle reference (deg, in the spin sense).
    #[serde(default)]
    pub eccentricity_phase_deg: f64,
    /// `tau` (rad): couple unbalance, the tilt of the principal axis from the spin axis.
    #[serde(default)]
    pub couple_unbalance_rad: f64,
    /// Angle of the couple unbalance's tilt from the spin-angle reference (deg, in the spin
    /// sense): at 0 the principal axis leans towards the static unbalance at +z.
    #[serde(default)]
    pub couple_unbalance_phase_deg: f64,
    /// Spin speed while levitated, i.e. at the drop (rpm). Negative spins the other way.
    pub speed_rpm: f64,
}

/// The AMB of one bearing plane while it works.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlaneAmb {
    /// Axial position of the AMB's centre from the datum (m).
    pub position_m: f64,
    /// AMB support stiffness (N/m).
    pub stiffness_n_per_m: f64,
    /// AMB support damping (N s/m).
    pub damping_n_s_per_m: f64,
    /// Radial air gap between rotor and AMB stator (m), for orbit checks.
    pub air_gap_m: f64,
}

/// One bearing plane: an AMB, and a catcher bearing with its sleeve and buffer.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Plane {
    /// Axial position of the catcher bearing's centre (and of its sleeve and buffer) from the
    /// datum (m).
    pub cb_position_m: f64,
    /// The AMB of this plane.
    pub amb: PlaneAmb,
    /// The sleeve of this plane.
    pub sleeve: Sleeve,
    /// The buffer between the rotor and this plane's sleeve.
    pub buffer: Buffer,
    /// The catcher bearings of this plane (`count` of them side by side).
    pub catcher_bearing: CatcherBearing,
    /// The sleeve - race and rotor - sleeve contacts of this plane.
    pub contact: Contact,
}

/// A two-plane machine: the rotor and its planes A and B.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwoPlane {
    /// The rigid rotor.
    pub rotor: RigidRotor,
    /// Bearing plane A.
    pub a: Plane,
    /// Bearing plane B.
    pub b: Plane,
}

impl TwoPlane {
    /// Spin speed at the drop (rad/s).
    pub fn spin_speed_rad_per_s(&self) -> f64 {
        self.rotor.speed_rpm * std::f64::consts::PI / 30.0
    }

    /// Planes A and B.
    pub fn planes(&self) -> [&Plane; 2] {
        [&self.a, &self.b]
    }
}

impl TwoPlane {
    /// A planar problem as the symmetric two-plane rotor it stands for (docs/model.md, "The
    /// planar model as a special case"): the mass centre midway between planes `half_span`
    /// (m) either side, each plane carrying half of what the planar model lumps (AMB, sleeve,
    /// buffer, races, balls, contact stiffness), and transverse inertia `transverse_inertia`
    /// (kg m^2), which a symmetric drop never excites.
    pub fn symmetric(problem: &Problem, half_span: f64, transverse_inertia: f64) -> TwoPlane {
        let plane = |position: f64| {
            let mut catcher_bearing = problem.catcher_bearing.clone();
            catcher_bearing.count /= 2;
            catcher_bearing.race_mass_kg /= 2.0;
            catcher_bearing.race_inertia_kg_m2 /= 2.0;
            catcher_bearing.damping_n_s_per_m /= 2.0;
            let mut sleeve = problem.sleeve.clone();
            sleeve.mass_kg /= 2.0;
            let mut buffer = problem.buffer.clone();
            buffer.stiffness_n_per_m /= 2.0;
            buffer.damping_n_s_per_m /= 2.0;
            let mut contact = problem.contact.clone();
            contact.stiffness_n_per_m10_9 /= 2.0;
            Plane {
                cb_position_m: position,
                amb: PlaneAmb {
                    position_m: position,
                    stiffness_n_per_m: problem.amb.stiffness_n_per_m / 2.0,
                    damping_n_s_per_m: problem.amb.damping_n_s_per_m / 2.0,
                    air_gap_m: problem.amb.air_gap_m,
                },
                sleeve,
                buffer,
                catcher_bearing,
                contact,
            }
        };
        TwoPlane {
            rotor: RigidRotor {
                mass_kg: problem.rotor.mass_kg,
                transverse_inertia_kg_m2: transverse_inertia,
                polar_inertia_kg_m2: problem.rotor.polar_inertia_kg_m2,
                mass_centre_m: 0.0,
                eccentricity_m: problem.rotor.eccentricity_m,
                eccentricity_phase_deg: 0.0,
                couple_unbalance_rad: 0.0,
                couple_unbalance_phase_deg: 0.0,
                speed_rpm: problem.rotor.speed_rpm,
            },
            a: plane(-half_span),
            b: plane(half_span),
        }
    }
}
