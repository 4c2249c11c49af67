//! The sections of a two-plane rotor (docs/model.md, "Two bearing planes"): a rigid rotor with
//! its inertias and unbalances, and two bearing planes A and B, each with its own AMB, sleeve,
//! buffer, catcher bearing and contact. Axial positions are measured along the spin axis from
//! one datum (any fixed point of the rotor, e.g. its non-drive end), in metres.

use serde::{Deserialize, Serialize};
use toml::{Table, Value};

use super::schema::{Buffer, CatcherBearing, Contact, RotorKind, Sleeve};
use super::{Problem, ProblemDoc};
use crate::Result;

/// The name of the section that makes a problem two-plane.
pub(super) const SECTION: &str = "two_plane";

/// The shared sections a bearing plane may override with its own values.
const PLANE_SECTIONS: [&str; 5] = ["sleeve", "buffer", "amb", "catcher_bearing", "contact"];

/// `[two_plane]` as written: the rotor's two-plane values and the planes, whose sleeve,
/// buffer, AMB, catcher bearing and contact are the shared sections of the same names with the
/// plane's own values (`[two_plane.a.buffer]`, ...) merged over them key by key.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Section {
    /// `I_t` (kg m^2): transverse inertia about the mass centre, without the sleeves.
    transverse_inertia_kg_m2: f64,
    /// Axial position of the mass centre from the datum (m).
    mass_centre_m: f64,
    /// Angle of the static unbalance `rotor.eccentricity_m` (deg, in the spin sense).
    #[serde(default)]
    eccentricity_phase_deg: f64,
    /// Tilt of the principal axis from the spin axis (rad).
    #[serde(default)]
    couple_unbalance_rad: f64,
    /// Angle of that tilt (deg, in the spin sense).
    #[serde(default)]
    couple_unbalance_phase_deg: f64,
    a: PlaneSection,
    b: PlaneSection,
}

/// One plane as written: its axial positions and its own values of the shared sections.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneSection {
    /// Axial position of the catcher bearing (m).
    cb_position_m: f64,
    /// Axial position of the AMB (m).
    amb_position_m: f64,
    #[serde(default)]
    sleeve: Table,
    #[serde(default)]
    buffer: Table,
    #[serde(default)]
    amb: Table,
    #[serde(default)]
    catcher_bearing: Table,
    #[serde(default)]
    contact: Table,
}

impl PlaneSection {
    fn own(&self, section: &str) -> &Table {
        match section {
            "sleeve" => &self.sleeve,
            "buffer" => &self.buffer,
            "amb" => &self.amb,
            "catcher_bearing" => &self.catcher_bearing,
            _ => &self.contact,
        }
    }
}

impl ProblemDoc {
    /// The two-plane machine of a problem whose planar sections are resolved already: `None`
    /// for a planar rotor. Each plane's sections are checked as the planar ones are, with the
    /// plane's own keys named in messages.
    pub(super) fn resolve_two_plane(&self, problem: &Problem) -> Result<Option<TwoPlane>> {
        let present = self.table().contains_key(SECTION);
        match (problem.model.rotor, present) {
            (RotorKind::Planar | RotorKind::Flexible, false) => return Ok(None),
            (RotorKind::Planar | RotorKind::Flexible, true) => {
                return Err(self.invalid(
                    SECTION,
                    "`[two_plane]` describes a rotor on two bearing planes: set \
                     model.rotor = \"two_plane\" for it to act, or remove the section",
                ))
            }
            (RotorKind::TwoPlane, false) => {
                return Err(self.invalid(
                    "model.rotor",
                    "a two-plane rotor needs a `[two_plane]` section with its inertia, mass \
                     centre and planes `a` and `b` (docs/model.md, \"Two bearing planes\")",
                ))
            }
            (RotorKind::TwoPlane, true) => {}
        }
        let section: Section = self.deserialize_part(SECTION)?;
        // A shared key both planes override acts on neither: changing it would be ignored.
        for (key, _) in self.overridden() {
            let Some((shared, leaf)) = key.split_once('.') else {
                continue;
            };
            let own = |plane: &PlaneSection| plane.own(shared).contains_key(leaf);
            if PLANE_SECTIONS.contains(&shared) && own(&section.a) && own(&section.b) {
                return Err(self.invalid(
                    key,
                    format!(
                        "a key both bearing planes set for themselves \
                         ({SECTION}.a.{key}, {SECTION}.b.{key}), so that changing it would \
                         change neither: change the planes' own keys"
                    ),
                ));
            }
        }
        let mut planes = Vec::with_capacity(2);
        for (name, plane) in [("a", &section.a), ("b", &section.b)] {
            let prefix = format!("{SECTION}.{name}");
            if plane.amb.contains_key("drop_phase_deg") {
                return Err(self.invalid(
                    &format!("{prefix}.amb.drop_phase_deg"),
                    "the AMBs of both planes are cut at once: the drop phase is the rotor's, \
                     `amb.drop_phase_deg`",
                ));
            }
            let mut own = Table::new();
            for key in PLANE_SECTIONS {
                if !plane.own(key).is_empty() {
                    own.insert(key.to_string(), Value::Table(plane.own(key).clone()));
                }
            }
            let seen = self.with_sections(&own, &prefix).resolve_planar()?;
            planes.push(Plane {
                cb_position_m: plane.cb_position_m,
                amb: PlaneAmb {
                    position_m: plane.amb_position_m,
                    stiffness_n_per_m: seen.amb.stiffness_n_per_m,
                    damping_n_s_per_m: seen.amb.damping_n_s_per_m,
                    air_gap_m: seen.amb.air_gap_m,
                },
                sleeve: seen.sleeve,
                buffer: seen.buffer,
                catcher_bearing: seen.catcher_bearing,
                contact: seen.contact,
            });
        }
        let [a, b]: [Plane; 2] = planes.try_into().expect("two planes were read");
        let rotor = &problem.rotor;
        let machine = TwoPlane {
            rotor: RigidRotor {
                mass_kg: rotor.mass_kg,
                transverse_inertia_kg_m2: section.transverse_inertia_kg_m2,
                polar_inertia_kg_m2: rotor.polar_inertia_kg_m2,
                mass_centre_m: section.mass_centre_m,
                eccentricity_m: rotor.eccentricity_m,
                eccentricity_phase_deg: section.eccentricity_phase_deg,
                couple_unbalance_rad: section.couple_unbalance_rad,
                couple_unbalance_phase_deg: section.couple_unbalance_phase_deg,
                speed_rpm: rotor.speed_rpm,
                brake_torque_n_m: rotor.brake_torque_n_m,
            },
            a,
            b,
        };
        machine.validate(self)?;
        Ok(Some(machine))
    }
}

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
    /// Braking torque on the rotor after the drop (N m): `rotor.brake_torque_n_m`.
    #[serde(default)]
    pub brake_torque_n_m: f64,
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

impl RigidRotor {
    /// The angles of the static and the couple unbalance from the spin reference (rad), each
    /// measured in the spin sense: negative for a rotor that spins from Y to X, so that the
    /// rotor spun the other way is the mirror image of the same rotor.
    pub fn unbalance_angles_rad(&self) -> (f64, f64) {
        let sense = self.speed_rpm.signum();
        (
            sense * self.eccentricity_phase_deg.to_radians(),
            sense * self.couple_unbalance_phase_deg.to_radians(),
        )
    }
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

    /// The share of the rotor's weight the catcher bearing of plane `k` carries at rest, by
    /// the lever rule about the other plane's bearing; 0 or 1 when the mass centre lies
    /// outside the bearings, where one bearing would carry it all.
    pub fn rest_share(&self, k: usize) -> f64 {
        let [here, other] = [self.planes()[k], self.planes()[1 - k]];
        ((other.cb_position_m - self.rotor.mass_centre_m)
            / (other.cb_position_m - here.cb_position_m))
            .clamp(0.0, 1.0)
    }

    /// The planar machine bearing plane `k` stands for, for its metrics and its heat
    /// (docs/model.md, "Two bearing planes"): `problem` with the plane's own AMB, sleeve,
    /// buffer, catcher bearing and contact, and as rotor mass the share of it the plane's
    /// bearing carries at rest.
    pub fn plane_problem(&self, problem: &Problem, k: usize) -> Problem {
        let plane = self.planes()[k];
        let mut seen = problem.clone();
        seen.two_plane = None;
        seen.rotor.mass_kg = self.rotor.mass_kg * self.rest_share(k);
        seen.amb.stiffness_n_per_m = plane.amb.stiffness_n_per_m;
        seen.amb.damping_n_s_per_m = plane.amb.damping_n_s_per_m;
        seen.amb.air_gap_m = plane.amb.air_gap_m;
        seen.sleeve = plane.sleeve.clone();
        seen.buffer = plane.buffer.clone();
        seen.catcher_bearing = plane.catcher_bearing.clone();
        seen.contact = plane.contact.clone();
        seen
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
                brake_torque_n_m: problem.rotor.brake_torque_n_m,
            },
            a: plane(-half_span),
            b: plane(half_span),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;

    /// The bundled planar problem with `sets` applied.
    fn paper(sets: &[&str]) -> Result<Problem> {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/paper.toml");
        let mut doc = ProblemDoc::load(&path).expect("bundled problem loads");
        for set in sets {
            doc.set_assignment(set)?;
        }
        doc.resolve()
    }

    /// The settings that turn the bundled problem into the symmetric two-plane rotor it
    /// stands for (docs/model.md): every lumped shared value halved, planes 0.1 m either side.
    const SYMMETRIC: [&str; 17] = [
        "model.rotor=\"two_plane\"",
        "two_plane.transverse_inertia_kg_m2=0.0667",
        "two_plane.mass_centre_m=0.0",
        "two_plane.a.cb_position_m=-0.1",
        "two_plane.a.amb_position_m=-0.1",
        "two_plane.b.cb_position_m=0.1",
        "two_plane.b.amb_position_m=0.1",
        "sleeve.mass_kg=0.25",
        "buffer.stiffness_n_per_m=5e5",
        "buffer.damping_n_s_per_m=1000.0",
        "amb.stiffness_n_per_m=1e6",
        "amb.damping_n_s_per_m=7500.0",
        "catcher_bearing.count=1",
        "catcher_bearing.race_mass_kg=0.01",
        "catcher_bearing.race_inertia_kg_m2=5e-5",
        "catcher_bearing.damping_n_s_per_m=100.0",
        "contact.stiffness_n_per_m10_9=2.5e8",
    ];

    fn invalid(result: Result<Problem>) -> (String, String, String) {
        match result {
            Err(Error::Invalid {
                key,
                value,
                allowed,
                ..
            }) => (key, value, allowed),
            other => panic!("expected an invalid-input error, got {other:?}"),
        }
    }

    #[test]
    fn shared_sections_halved_give_the_symmetric_rotor_of_the_planar_problem() {
        let two = paper(&SYMMETRIC)
            .unwrap()
            .two_plane
            .expect("a two-plane machine");
        assert_eq!(two, TwoPlane::symmetric(&paper(&[]).unwrap(), 0.1, 0.0667));
        assert!(paper(&[]).unwrap().two_plane.is_none());
    }

    #[test]
    fn a_plane_takes_its_own_values_over_the_shared_ones() {
        let mut sets = SYMMETRIC.to_vec();
        sets.push("two_plane.a.buffer.stiffness_n_per_m=7e5");
        sets.push("two_plane.b.catcher_bearing.ball_count=10");
        let two = paper(&sets).unwrap().two_plane.unwrap();
        assert_eq!(two.a.buffer.stiffness_n_per_m, 7e5);
        assert_eq!(two.b.buffer.stiffness_n_per_m, 5e5);
        assert_eq!(two.a.catcher_bearing.ball_count, 12);
        assert_eq!(two.b.catcher_bearing.ball_count, 10);
    }

    #[test]
    fn a_bad_plane_value_is_named_by_the_key_it_was_written_under() {
        let with = |extra: &str| {
            let mut sets = SYMMETRIC.to_vec();
            sets.push(extra);
            invalid(paper(&sets))
        };
        let (key, value, allowed) = with("two_plane.a.buffer.stiffness_n_per_m=-1.0");
        assert_eq!(key, "two_plane.a.buffer.stiffness_n_per_m");
        assert_eq!(value, "-1");
        assert!(allowed.contains("finite number"), "{allowed}");
        let (key, _, allowed) = with("two_plane.b.buffer.stifness_n_per_m=1.0");
        assert_eq!(key, "two_plane.b.buffer.stifness_n_per_m");
        assert!(allowed.contains("stiffness_n_per_m"), "{allowed}");
        // A plane's clearance against the shared bore: the plane's own value is blamed.
        let (key, _, _) = with("two_plane.a.sleeve.race_clearance_m=0.005");
        assert_eq!(key, "two_plane.a.sleeve.race_clearance_m");
        let (key, _, allowed) = with("two_plane.a.amb.drop_phase_deg=10.0");
        assert_eq!(key, "two_plane.a.amb.drop_phase_deg");
        assert!(allowed.contains("amb.drop_phase_deg"), "{allowed}");
        let (key, _, _) = with("two_plane.a.cb_position=0.2");
        assert_eq!(key, "two_plane.a.cb_position");
    }

    #[test]
    fn two_plane_values_are_checked_alone_and_together() {
        let with = |extra: &[&str]| {
            let mut sets = SYMMETRIC.to_vec();
            sets.extend_from_slice(extra);
            invalid(paper(&sets))
        };
        let (key, _, allowed) = with(&["two_plane.b.cb_position_m=-0.095"]);
        assert_eq!(key, "two_plane.b.cb_position_m");
        assert!(allowed.contains("overlap"), "{allowed}");
        let (key, _, _) = with(&["two_plane.a.amb_position_m=0.1"]);
        assert_eq!(key, "two_plane.a.amb_position_m");
        let (key, _, allowed) = with(&["rotor.polar_inertia_kg_m2=0.2"]);
        assert_eq!(key, "rotor.polar_inertia_kg_m2");
        assert!(allowed.contains("I_p > I_x + I_y"), "{allowed}");
        let (key, _, _) = with(&["two_plane.couple_unbalance_rad=0.1"]);
        assert_eq!(key, "two_plane.couple_unbalance_rad");
        let (key, _, _) = with(&["two_plane.transverse_inertia_kg_m2=0.0"]);
        assert_eq!(key, "two_plane.transverse_inertia_kg_m2");
        let (key, _, _) = with(&["two_plane.mass_centre_m=1e9"]);
        assert_eq!(key, "two_plane.mass_centre_m");
    }

    #[test]
    fn the_bundled_two_plane_machine_resolves_with_the_lever_rule_loads_it_claims() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/two-plane.toml");
        let problem = ProblemDoc::load(&path).unwrap().resolve().unwrap();
        let two = problem.two_plane.unwrap();
        // Its comments: the mass centre 0.097 m from midway, I_p / I_t = 0.042.
        let midway = 0.5 * (two.a.cb_position_m + two.b.cb_position_m);
        assert!((two.rotor.mass_centre_m - midway - 0.097).abs() < 1e-3);
        let ratio = two.rotor.polar_inertia_kg_m2 / two.rotor.transverse_inertia_kg_m2;
        assert!((ratio - 0.042).abs() < 1e-3);
    }

    #[test]
    fn the_section_and_the_rotor_kind_go_together() {
        let (key, _, allowed) = invalid(paper(&["two_plane.mass_centre_m=0.0"]));
        assert_eq!(key, "two_plane");
        assert!(allowed.contains("model.rotor"), "{allowed}");
        let (key, _, allowed) = invalid(paper(&["model.rotor=\"two_plane\""]));
        assert_eq!(key, "model.rotor");
        assert!(allowed.contains("[two_plane]"), "{allowed}");
        let (key, _, _) = invalid(paper(&["model.rotor=\"three_plane\""]));
        assert_eq!(key, "model.rotor");
    }
}
