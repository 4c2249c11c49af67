//! The levitated flexible rotor (docs/model.md, "Flexible rotor", "Levitated state"): the
//! whole finite-element rotor on its AMBs with each plane's sleeve on its buffer, its static
//! sag under gravity and its synchronous response to the node unbalances, both solved
//! exactly, and the state it leaves the drop when the AMBs are cut.

use nalgebra::{Complex, DMatrix, DVector, Vector2};

use super::assembly::{LinearSystem, NODE_DOF};
use super::support::rotor_system;
use crate::problem::{BufferKind, FlexibleRotor, Problem};
use crate::{Error, Result};

/// A catcher-bearing plane's sleeve as the levitated rotor carries it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneSleeve {
    /// The node of the catcher-bearing plane.
    pub node: usize,
    /// `m_s` (kg): the sleeve's mass.
    pub mass_kg: f64,
    /// The buffer's `(K_f` (N/m), `C_f` (N s/m)`)`, or `None` when the sleeve is fixed to the
    /// rotor at its node (`model.buffer = "none"`).
    pub buffer: Option<(f64, f64)>,
}

/// The linear levitated machine: rotor, AMBs, sleeves and buffers, at one spin speed.
#[derive(Debug, Clone)]
pub struct LevitatedFlexible {
    /// `M q'' + (C + omega G) q' + K q = f` of rotor and sleeves: the rotor's entries first,
    /// four per node, then two `(X, Y)` per sleeve on a buffer.
    pub system: LinearSystem,
    /// The rotor's own mass matrix, without the sleeves (kg, kg m, kg m^2).
    rotor_mass: DMatrix<f64>,
    /// `(X entry of the rotor at the plane, X entry of its sleeve)` per plane.
    planes: Vec<(usize, usize)>,
    gravity: f64,
    /// `(node, magnitude e^(i phi))` of each unbalance (kg m), `phi` in the spin sense.
    unbalances: Vec<(usize, Complex<f64>)>,
    omega: f64,
}

/// The rotor on its AMBs with `sleeves` on their buffers (or merged into it at their nodes).
pub fn with_sleeves(levitated: &LinearSystem, sleeves: &[PlaneSleeve]) -> LinearSystem {
    let mut system = levitated.clone();
    for sleeve in sleeves {
        let node = NODE_DOF * sleeve.node;
        match sleeve.buffer {
            Some((stiffness, damping)) => {
                system =
                    system.with_hung_mass((node, node + 1), sleeve.mass_kg, stiffness, damping);
            }
            None => {
                system.mass[(node, node)] += sleeve.mass_kg;
                system.mass[(node + 1, node + 1)] += sleeve.mass_kg;
            }
        }
    }
    system
}

/// The sleeves of a problem's catcher-bearing planes.
pub fn problem_sleeves(problem: &Problem) -> Result<Vec<PlaneSleeve>> {
    let machine = problem.flexible.as_ref().ok_or_else(|| {
        Error::invalid(
            "the problem",
            "model.rotor",
            format!("{:?}", problem.model.rotor.name()),
            "\"flexible\"",
        )
    })?;
    Ok(machine
        .planes()
        .iter()
        .map(|plane| PlaneSleeve {
            node: plane.node,
            mass_kg: plane.sleeve.mass_kg,
            buffer: match problem.model.buffer {
                BufferKind::Elastic => Some((
                    plane.buffer.stiffness_n_per_m,
                    plane.buffer.damping_n_s_per_m,
                )),
                BufferKind::None => None,
            },
        })
        .collect())
}

impl LevitatedFlexible {
    /// The levitated machine of `rotor` (its seals at the spin) with `sleeves`, gravity
    /// `gravity_m_per_s2` along X, spinning at `spin_rad_per_s`.
    pub fn new(
        rotor: &FlexibleRotor,
        sleeves: &[PlaneSleeve],
        gravity_m_per_s2: f64,
        spin_rad_per_s: f64,
    ) -> LevitatedFlexible {
        let levitated = rotor_system(rotor, spin_rad_per_s);
        let system = with_sleeves(&levitated, sleeves);
        let mut next_sleeve = levitated.mass.nrows();
        let planes = sleeves
            .iter()
            .map(|sleeve| {
                let rotor_x = NODE_DOF * sleeve.node;
                if sleeve.buffer.is_some() {
                    next_sleeve += 2;
                    (rotor_x, next_sleeve - 2)
                } else {
                    (rotor_x, rotor_x)
                }
            })
            .collect();
        let sense = if spin_rad_per_s < 0.0 { -1.0 } else { 1.0 };
        LevitatedFlexible {
            system,
            rotor_mass: levitated.mass,
            planes,
            gravity: gravity_m_per_s2,
            unbalances: rotor
                .unbalances
                .iter()
                .map(|u| {
                    let phase = sense * u.phase_deg.to_radians();
                    (u.node, Complex::from_polar(u.magnitude_kg_m, phase))
                })
                .collect(),
            omega: spin_rad_per_s,
        }
    }

    /// The levitated machine of a problem whose rotor is flexible.
    pub fn of(problem: &Problem) -> Result<LevitatedFlexible> {
        let sleeves = problem_sleeves(problem)?;
        let rotor = &problem
            .flexible
            .as_ref()
            .expect("checked by its sleeves")
            .rotor;
        Ok(LevitatedFlexible::new(
            rotor,
            &sleeves,
            problem.model.gravity_m_per_s2,
            problem.spin_speed_rad_per_s(),
        ))
    }

    /// The dynamic stiffness `K - nu^2 M + i nu (C + omega G)` of a whirl `e^(i nu t)`.
    fn dynamic_stiffness(&self, nu: f64) -> DMatrix<Complex<f64>> {
        let s = &self.system;
        DMatrix::from_fn(s.mass.nrows(), s.mass.nrows(), |r, c| {
            Complex::new(
                s.stiffness[(r, c)] - nu * nu * s.mass[(r, c)],
                nu * (s.damping[(r, c)] + self.omega * s.gyroscopic[(r, c)]),
            )
        })
    }

    /// Solves the static sag and the synchronous unbalance response exactly
    /// (docs/model.md, "Flexible rotor", "Levitated state").
    pub fn steady_state(&self) -> Result<SteadyFlexible> {
        let n = self.system.mass.nrows();
        let singular = || Error::Internal {
            origin: "flexible levitated state".into(),
            key: "amb".into(),
            value: format!("{n} degrees of freedom"),
            expected: "AMBs that hold the rotor: a regular stiffness matrix".into(),
        };
        // Gravity's consistent load is `g M r_X`, `r_X` the rigid translation along X: the
        // shape functions reproduce it exactly, so this is `int rho A g N dz` plus the discs'
        // and sleeves' weights.
        let rotor = self.rotor_mass.nrows();
        let translation = DVector::from_fn(n, |i, _| {
            let along_x = if i < rotor {
                i.is_multiple_of(NODE_DOF)
            } else {
                (i - rotor).is_multiple_of(2)
            };
            if along_x {
                1.0
            } else {
                0.0
            }
        });
        let weight = &self.system.mass * &translation * self.gravity;
        let sag = self
            .system
            .stiffness
            .clone()
            .lu()
            .solve(&weight)
            .ok_or_else(singular)?;
        // The unbalance `U` at angle `omega t + phi` pulls with `U omega^2 (cos, sin)`: the
        // complex amplitudes `U omega^2 e^(i phi) (1, -i)` on `(X, Y)` of its node.
        let w2 = self.omega * self.omega;
        let mut force = DVector::from_element(n, Complex::new(0.0, 0.0));
        for &(node, u) in &self.unbalances {
            force[NODE_DOF * node] += u * w2;
            force[NODE_DOF * node + 1] += u * Complex::new(0.0, -w2);
        }
        let orbit = self
            .dynamic_stiffness(self.omega)
            .lu()
            .solve(&force)
            .ok_or_else(singular)?;
        let x_translation = translation.rows(0, rotor).into_owned();
        let mass_x = &self.rotor_mass * &x_translation;
        let total = x_translation.dot(&mass_x);
        // The mass centre's X is `r_X^T M q / m`; `M` couples no X entry to a Y entry and the
        // two bending planes are alike, so its Y takes the same weights one entry on.
        let centre = |offset: usize| {
            (0..rotor)
                .step_by(2)
                .map(|i| orbit[i + offset] * mass_x[i])
                .sum::<Complex<f64>>()
                / total
        };
        Ok(SteadyFlexible {
            mass_centre_orbit: [centre(0), centre(1)],
            sag,
            orbit,
            planes: self.planes.clone(),
            omega: self.omega,
        })
    }
}

/// The synchronous steady state: every entry is `sag + Re(orbit e^(i omega t))`, the spin
/// angle `omega t`.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyFlexible {
    /// Static sag of every entry (m; slopes in rad).
    pub sag: DVector<f64>,
    /// Complex amplitude of every entry at the running speed.
    pub orbit: DVector<Complex<f64>>,
    /// Complex `(X, Y)` amplitudes of the rotor's mass centre.
    pub mass_centre_orbit: [Complex<f64>; 2],
    planes: Vec<(usize, usize)>,
    /// Spin speed (rad/s).
    pub omega: f64,
}

/// A point's levitated motion: static sag and complex `(X, Y)` amplitudes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointOrbit {
    /// Static position (m).
    pub sag: Vector2<f64>,
    /// Complex amplitudes of X and Y (m).
    pub amplitude: [Complex<f64>; 2],
}

impl PointOrbit {
    /// The orbit's forward and backward circular radii `|X^ +- i Y^| / 2` (m), positive spin
    /// turning from X to Y.
    pub fn circles(&self) -> (f64, f64) {
        let [x, y] = self.amplitude;
        let i = Complex::new(0.0, 1.0);
        ((x + i * y).norm() / 2.0, (x - i * y).norm() / 2.0)
    }

    /// The orbit's largest distance from its static position (m): its ellipse's semi-major
    /// axis, the sum of the two circles.
    pub fn radius(&self) -> f64 {
        let (forward, backward) = self.circles();
        forward + backward
    }

    /// This point's motion relative to `other`'s.
    pub fn minus(&self, other: &PointOrbit) -> PointOrbit {
        PointOrbit {
            sag: self.sag - other.sag,
            amplitude: [
                self.amplitude[0] - other.amplitude[0],
                self.amplitude[1] - other.amplitude[1],
            ],
        }
    }
}

/// The machine at the instant the AMBs are cut.
#[derive(Debug, Clone, PartialEq)]
pub struct FlexibleDropInstant {
    /// Every entry of the levitated system (m; slopes in rad).
    pub positions: DVector<f64>,
    /// Their rates (m/s; rad/s).
    pub velocities: DVector<f64>,
    /// The spin angle `omega t` (rad), in `[-pi, pi]`.
    pub spin_angle: f64,
}

impl SteadyFlexible {
    fn point(&self, x: usize) -> PointOrbit {
        PointOrbit {
            sag: Vector2::new(self.sag[x], self.sag[x + 1]),
            amplitude: [self.orbit[x], self.orbit[x + 1]],
        }
    }

    /// The rotor axis at catcher-bearing plane `k`.
    pub fn rotor_at(&self, k: usize) -> PointOrbit {
        self.point(self.planes[k].0)
    }

    /// Sleeve `k` (the rotor at its node when it has no buffer).
    pub fn sleeve_at(&self, k: usize) -> PointOrbit {
        self.point(self.planes[k].1)
    }

    /// The drop's initial state: the AMBs cut when the rotor's mass centre is at the lowest
    /// point (largest X) of its orbit, or `phase_offset` (rad) further along in the spin
    /// sense, as for the rigid rotors.
    pub fn drop_instant(&self, phase_offset: f64) -> FlexibleDropInstant {
        let along = phase_offset * self.omega.signum();
        let centre = self.mass_centre_orbit[0];
        let phase = if centre.norm() > 0.0 {
            along - centre.arg()
        } else {
            along
        };
        let turn = Complex::from_polar(1.0, phase);
        let rate = Complex::new(0.0, self.omega);
        FlexibleDropInstant {
            positions: DVector::from_fn(self.sag.len(), |i, _| {
                self.sag[i] + (self.orbit[i] * turn).re
            }),
            velocities: DVector::from_fn(self.sag.len(), |i, _| (self.orbit[i] * turn * rate).re),
            spin_angle: phase - std::f64::consts::TAU * (phase / std::f64::consts::TAU).round(),
        }
    }

    /// The smallest free fraction of each plane's clearances over the levitated orbit: the
    /// sleeve's in the race (`clearances[k].0`) and the rotor's in the sleeve
    /// (`clearances[k].1`, read only for a sleeve on a buffer). At or below 0 the orbit
    /// already touches (docs/model.md "Levitated phase").
    pub fn margins(&self, clearances: &[(f64, f64)]) -> Vec<f64> {
        clearances
            .iter()
            .enumerate()
            .map(|(k, &(race, buffer))| {
                let sleeve = self.sleeve_at(k);
                let free = 1.0 - (sleeve.sag.norm() + sleeve.radius()) / race;
                if self.planes[k].0 == self.planes[k].1 {
                    free
                } else {
                    let relative = self.rotor_at(k).minus(&sleeve);
                    free.min(1.0 - (relative.sag.norm() + relative.radius()) / buffer)
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::two_plane::{idx, levitated::LevitatedTwoPlane};
    use crate::problem::{BeamEffects, Disc, NodeAmb, NodeUnbalance, ProblemDoc, ShaftElement};

    const E: f64 = 211e9;
    const G: f64 = 81.2e9;
    const RHO: f64 = 7810.0;
    const GRAVITY: f64 = 9.81;

    /// Uniform solid elements of the given lengths, one material and set of effects.
    fn elements(
        lengths: &[f64],
        diameter: f64,
        material: (f64, f64, f64),
        effects: BeamEffects,
    ) -> Vec<ShaftElement> {
        let (youngs, shear, density) = material;
        lengths
            .iter()
            .map(|&length| ShaftElement {
                length_m: length,
                outer_diameter_m: diameter,
                inner_diameter_m: 0.0,
                youngs_modulus_pa: youngs,
                shear_modulus_pa: shear,
                density_kg_per_m3: density,
                effects,
            })
            .collect()
    }

    fn amb(node: usize, stiffness: f64, damping: f64) -> NodeAmb {
        NodeAmb {
            node,
            stiffness_xx_n_per_m: stiffness,
            stiffness_yy_n_per_m: stiffness,
            damping_xx_n_s_per_m: damping,
            damping_yy_n_s_per_m: damping,
        }
    }

    /// The forward circular amplitude `(X^ + i Y^) / 2` of a point: `X + iY = Z e^(i omega t)`.
    fn forward(point: &PointOrbit) -> Complex<f64> {
        (point.amplitude[0] + Complex::new(0.0, 1.0) * point.amplitude[1]) / 2.0
    }

    #[test]
    fn sag_of_a_uniform_beam_on_springs_is_5_q_l4_over_384_e_i_plus_shear_and_springs() {
        // A 1 m, 50 mm shaft (L / d = 20) on two 1e7 N/m springs at its ends, weighed down by
        // q = rho A g: midspan sag 5 q L^4 / (384 E I) + q L^2 / (8 kappa G A) (Timoshenko's
        // shear, none in Euler-Bernoulli) + q L / (2 k). Cubic elements with consistent loads
        // are exact at the nodes, for either theory.
        let (length, diameter, k, count) = (1.0, 0.05, 1.0e7, 20);
        let area = std::f64::consts::PI * diameter * diameter / 4.0;
        let second_moment = area * diameter * diameter / 16.0;
        let q = RHO * area * GRAVITY;
        let nu = E / (2.0 * G) - 1.0;
        let kappa = 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu);
        for (effects, shear) in [
            (
                BeamEffects {
                    shear: false,
                    ..BeamEffects::default()
                },
                0.0,
            ),
            (
                BeamEffects::default(),
                q * length * length / (8.0 * kappa * G * area),
            ),
        ] {
            let rotor = FlexibleRotor {
                elements: elements(&[length / count as f64; 20], diameter, (E, G, RHO), effects),
                stacked: Vec::new(),
                discs: vec![],
                ambs: vec![amb(0, k, 0.0), amb(count, k, 0.0)],
                unbalances: vec![],
                coupled_ambs: Vec::new(),
                seals: Vec::new(),
            };
            let steady = LevitatedFlexible::new(&rotor, &[], GRAVITY, 1000.0)
                .steady_state()
                .unwrap();
            let expected = 5.0 * q * length.powi(4) / (384.0 * E * second_moment)
                + shear
                + q * length / (2.0 * k);
            let mid = steady.point(NODE_DOF * count / 2);
            assert!(
                (mid.sag.x - expected).abs() < 1e-9 * expected,
                "{} m against {expected} m",
                mid.sag.x
            );
            assert_eq!(mid.sag.y, 0.0);
            let end = steady.point(0).sag.x;
            assert!((end - q * length / (2.0 * k)).abs() < 1e-9 * end);
        }
    }

    #[test]
    fn jeffcott_rotor_has_the_closed_form_unbalance_amplitude_and_phase() {
        // A 10 kg disc midway along a massless 0.8 m, 30 mm shaft (48 E I / L^3) on two AMBs
        // (k_b, c_b): X + iY = U omega^2 e^(i phi) / (k(omega) - m omega^2) e^(i omega t),
        // with k(omega) the shaft in series with the two AMBs in parallel. The disc midway
        // does not tilt, so its inertias and the spin's gyroscopic moments play no part.
        let (length, diameter, m, k_b, c_b): (f64, f64, f64, f64, f64) =
            (0.8, 0.03, 10.0, 2.0e6, 500.0);
        let (u, phase_deg) = (1.0e-4, 30.0);
        let second_moment = std::f64::consts::PI * diameter.powi(4) / 64.0;
        let k_shaft = 48.0 * E * second_moment / length.powi(3);
        let effects = BeamEffects {
            shear: false,
            ..BeamEffects::default()
        };
        let rotor = FlexibleRotor {
            elements: elements(&[length / 2.0; 2], diameter, (E, G, RHO * 1e-9), effects),
            stacked: Vec::new(),
            discs: vec![Disc {
                node: 1,
                mass_kg: m,
                diametral_inertia_kg_m2: 0.05,
                polar_inertia_kg_m2: 0.1,
            }],
            ambs: vec![amb(0, k_b, c_b), amb(2, k_b, c_b)],
            unbalances: vec![NodeUnbalance {
                node: 1,
                magnitude_kg_m: u,
                phase_deg,
            }],
            coupled_ambs: Vec::new(),
            seals: Vec::new(),
        };
        let critical = (1.0 / (1.0 / k_shaft + 1.0 / (2.0 * k_b)) / m).sqrt();
        for omega in [0.5 * critical, critical, 2.0 * critical] {
            let support = Complex::new(2.0 * k_b, 2.0 * omega * c_b);
            let k =
                Complex::from(1.0) / (Complex::from(1.0 / k_shaft) + Complex::from(1.0) / support);
            let expected = Complex::from_polar(u * omega * omega, phase_deg.to_radians())
                / (k - m * omega * omega);
            let steady = LevitatedFlexible::new(&rotor, &[], GRAVITY, omega)
                .steady_state()
                .unwrap();
            let disc = steady.point(NODE_DOF);
            let seen = forward(&disc);
            assert!(
                (seen - expected).norm() < 1e-7 * expected.norm(),
                "{omega} rad/s: {seen} m against {expected} m"
            );
            assert!(disc.circles().1 < 1e-9 * expected.norm());
            assert!((disc.radius() - expected.norm()).abs() < 1e-7 * expected.norm());
        }
    }

    #[test]
    fn a_stiff_shaft_levitates_as_the_two_plane_rigid_rotor() {
        // problems/two-plane.toml's rotor as a disc at its mass centre on a shaft 1e6 times
        // stiffer than steel and 1e12 times lighter, its AMBs, catcher bearings and sleeves on
        // their buffers at nodes: the rigid rotor's sag, orbit and drop instant.
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("problems/two-plane.toml");
        let mut doc = ProblemDoc::load(&path).unwrap();
        doc.set_assignment("two_plane.couple_unbalance_rad = 0.0")
            .unwrap();
        doc.set_assignment("two_plane.eccentricity_phase_deg = 25.0")
            .unwrap();
        let problem = doc.resolve().unwrap();
        let machine = problem.two_plane.as_ref().unwrap();
        let rigid = LevitatedTwoPlane::new(machine, &problem.model).steady_state();
        let rotor = &machine.rotor;
        let planes = machine.planes();
        // Nodes: catcher bearing A, AMB A, mass centre, AMB B, catcher bearing B.
        let z = [
            planes[0].cb_position_m,
            planes[0].amb.position_m,
            rotor.mass_centre_m,
            planes[1].amb.position_m,
            planes[1].cb_position_m,
        ];
        let lengths: Vec<f64> = z.windows(2).map(|w| w[1] - w[0]).collect();
        let flexible = FlexibleRotor {
            elements: elements(
                &lengths,
                0.08,
                (E * 1e6, G * 1e6, RHO * 1e-12),
                BeamEffects::default(),
            ),
            stacked: Vec::new(),
            discs: vec![Disc {
                node: 2,
                mass_kg: rotor.mass_kg,
                diametral_inertia_kg_m2: rotor.transverse_inertia_kg_m2,
                polar_inertia_kg_m2: rotor.polar_inertia_kg_m2,
            }],
            ambs: [(1, 0), (3, 1)]
                .map(|(node, k)| {
                    amb(
                        node,
                        planes[k].amb.stiffness_n_per_m,
                        planes[k].amb.damping_n_s_per_m,
                    )
                })
                .to_vec(),
            unbalances: vec![NodeUnbalance {
                node: 2,
                magnitude_kg_m: rotor.mass_kg * rotor.eccentricity_m,
                phase_deg: rotor.eccentricity_phase_deg,
            }],
            coupled_ambs: Vec::new(),
            seals: Vec::new(),
        };
        let sleeves = [(0, 0), (4, 1)].map(|(node, k)| PlaneSleeve {
            node,
            mass_kg: planes[k].sleeve.mass_kg,
            buffer: Some((
                planes[k].buffer.stiffness_n_per_m,
                planes[k].buffer.damping_n_s_per_m,
            )),
        });
        let steady = LevitatedFlexible::new(
            &flexible,
            &sleeves,
            problem.model.gravity_m_per_s2,
            machine.spin_speed_rad_per_s(),
        )
        .steady_state()
        .unwrap();
        const TOLERANCE: f64 = 1e-6;
        for k in 0..2 {
            for (ours, (sag, orbit)) in [
                (steady.rotor_at(k), rigid.rotor_at(k)),
                (steady.sleeve_at(k), rigid.sleeve_at(k)),
            ] {
                assert!(
                    (ours.sag.x - sag).abs() < TOLERANCE * sag,
                    "plane {k}: {} against {sag}",
                    ours.sag.x
                );
                assert!(
                    (forward(&ours) - orbit).norm() < TOLERANCE * orbit.norm(),
                    "plane {k}: {} against {orbit}",
                    forward(&ours)
                );
                assert!(ours.circles().1 < TOLERANCE * orbit.norm());
            }
        }
        let phase = 40f64.to_radians();
        let ours = steady.drop_instant(phase);
        let theirs = rigid.initial_state(phase);
        let scale = theirs.rows(0, idx::RATE).amax();
        let rate_scale = theirs.rows(idx::RATE, idx::RATE).amax();
        for k in 0..2 {
            for (entry, from) in [
                (idx::ROTOR[k], steady.planes[k].0),
                (idx::SLEEVE[k], steady.planes[k].1),
            ] {
                for d in 0..2 {
                    assert!(
                        (ours.positions[from + d] - theirs[entry + d]).abs() < TOLERANCE * scale
                    );
                    assert!(
                        (ours.velocities[from + d] - theirs[entry + idx::RATE + d]).abs()
                            < TOLERANCE * rate_scale
                    );
                }
            }
        }
        assert!((ours.spin_angle - theirs[idx::ROTOR_ANGLE]).abs() < 1e-9);
    }
}
