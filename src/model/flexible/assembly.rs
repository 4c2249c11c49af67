//! The flexible rotor's linear system (docs/model.md, "Flexible rotor"):
//! `M q'' + (C + omega G) q' + K q = f`, with `q` four entries per node,
//! `(X, Y, a, b)`: the displacements and the section rotations as slopes
//! (`a ~ dX/dz`, `b ~ dY/dz`).

use nalgebra::DMatrix;

use crate::problem::{FlexibleRotor, ShaftElement};

/// Degrees of freedom per node.
pub const NODE_DOF: usize = 4;

/// A linear rotor system `M q'' + (C + omega G) q' + K q = f` and the transverse
/// displacement pairs `(X, Y)` whose orbits tell a mode's whirl.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// `M` (kg, kg m, kg m^2).
    pub mass: DMatrix<f64>,
    /// `C` (N s/m, ...): the supports' damping.
    pub damping: DMatrix<f64>,
    /// `K` (N/m, ...).
    pub stiffness: DMatrix<f64>,
    /// `G`, per unit spin speed (kg m^2): skew-symmetric.
    pub gyroscopic: DMatrix<f64>,
    /// The `(X, Y)` entries of each point whose orbit counts for the whirl.
    pub orbit_points: Vec<(usize, usize)>,
}

/// The assembled flexible rotor: its linear system and where its nodes are.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly {
    /// The system on the AMBs.
    pub system: LinearSystem,
    /// Axial node positions from the left end (m).
    pub node_positions_m: Vec<f64>,
}

/// The entries of one bending plane of element `i`: `(w_1, psi_1, w_2, psi_2)` with `plane`
/// 0 for X (slope `a`) and 1 for Y (slope `b`).
fn plane_entries(i: usize, plane: usize) -> [usize; 4] {
    let at = |node: usize, rotation: usize| NODE_DOF * node + plane + 2 * rotation;
    [at(i, 0), at(i, 1), at(i + 1, 0), at(i + 1, 1)]
}

impl Assembly {
    /// Assembles shaft (its stacked elements too), discs and AMBs (docs/model.md, "Flexible
    /// rotor"); the seals, which depend on the spin, are `seal::rotor_system`'s.
    pub fn new(rotor: &FlexibleRotor) -> Assembly {
        let n = NODE_DOF * rotor.node_count();
        let mut mass = DMatrix::zeros(n, n);
        let mut damping = DMatrix::zeros(n, n);
        let mut stiffness = DMatrix::zeros(n, n);
        let mut gyroscopic = DMatrix::zeros(n, n);
        for (i, element) in rotor.all_elements() {
            let m = element.plane_matrices();
            let [x, y] = [plane_entries(i, 0), plane_entries(i, 1)];
            for r in 0..4 {
                for c in 0..4 {
                    for p in [x, y] {
                        mass[(p[r], p[c])] += m.mass[(r, c)];
                        stiffness[(p[r], p[c])] += m.stiffness[(r, c)];
                    }
                    // The X-plane equations take `+G` of the Y-plane rates, as a disc's
                    // `I_t a'' + I_p omega b'`.
                    gyroscopic[(x[r], y[c])] += m.gyroscopic[(r, c)];
                    gyroscopic[(y[r], x[c])] -= m.gyroscopic[(r, c)];
                }
            }
        }
        for disc in &rotor.discs {
            let d = NODE_DOF * disc.node;
            mass[(d, d)] += disc.mass_kg;
            mass[(d + 1, d + 1)] += disc.mass_kg;
            mass[(d + 2, d + 2)] += disc.diametral_inertia_kg_m2;
            mass[(d + 3, d + 3)] += disc.diametral_inertia_kg_m2;
            gyroscopic[(d + 2, d + 3)] += disc.polar_inertia_kg_m2;
            gyroscopic[(d + 3, d + 2)] -= disc.polar_inertia_kg_m2;
        }
        for amb in &rotor.ambs {
            let d = NODE_DOF * amb.node;
            stiffness[(d, d)] += amb.stiffness_xx_n_per_m;
            stiffness[(d + 1, d + 1)] += amb.stiffness_yy_n_per_m;
            damping[(d, d)] += amb.damping_xx_n_s_per_m;
            damping[(d + 1, d + 1)] += amb.damping_yy_n_s_per_m;
        }
        Assembly {
            system: LinearSystem {
                mass,
                damping,
                stiffness,
                gyroscopic,
                orbit_points: (0..rotor.node_count())
                    .map(|node| (NODE_DOF * node, NODE_DOF * node + 1))
                    .collect(),
            },
            node_positions_m: rotor.node_positions_m(),
        }
    }
}

/// One bending plane of a shaft without supports: mass and stiffness on `(w_i, psi_i)` per
/// node, the matrices both planes of the full rotor share.
pub fn bending_plane(elements: &[ShaftElement]) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = 2 * (elements.len() + 1);
    let mut mass = DMatrix::zeros(n, n);
    let mut stiffness = DMatrix::zeros(n, n);
    for (i, element) in elements.iter().enumerate() {
        let m = element.plane_matrices();
        for r in 0..4 {
            for c in 0..4 {
                mass[(2 * i + r, 2 * i + c)] += m.mass[(r, c)];
                stiffness[(2 * i + r, 2 * i + c)] += m.stiffness[(r, c)];
            }
        }
    }
    (mass, stiffness)
}

impl LinearSystem {
    /// The same system with a point mass `mass_kg` (a sleeve) joined to entries `(x, y)` by
    /// an isotropic spring `stiffness_n_per_m` and damper `damping_n_s_per_m` (its buffer),
    /// its own orbit counted for the whirl.
    pub fn with_hung_mass(
        &self,
        (x, y): (usize, usize),
        mass_kg: f64,
        stiffness_n_per_m: f64,
        damping_n_s_per_m: f64,
    ) -> LinearSystem {
        let n = self.mass.nrows();
        let grow = |m: &DMatrix<f64>| m.clone().resize(n + 2, n + 2, 0.0);
        let mut system = LinearSystem {
            mass: grow(&self.mass),
            damping: grow(&self.damping),
            stiffness: grow(&self.stiffness),
            gyroscopic: grow(&self.gyroscopic),
            orbit_points: self.orbit_points.clone(),
        };
        for (rotor, own) in [(x, n), (y, n + 1)] {
            system.mass[(own, own)] = mass_kg;
            for (matrix, value) in [
                (&mut system.stiffness, stiffness_n_per_m),
                (&mut system.damping, damping_n_s_per_m),
            ] {
                matrix[(rotor, rotor)] += value;
                matrix[(own, own)] += value;
                matrix[(rotor, own)] -= value;
                matrix[(own, rotor)] -= value;
            }
        }
        system.orbit_points.push((n, n + 1));
        system
    }
}
