//! What a flexible rotor's shape does to its shaft (docs/model.md, "Flexible rotor", "Disc
//! deflection and bending stress"): each disc's lateral deflection from the line through the
//! catcher-bearing nodes, and the bending stress `E kappa r_o` at each element's ends from the
//! Timoshenko element's curvature `kappa = d psi / dz`.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::assembly::NODE_DOF;
use crate::problem::FlexibleRotor;

/// The largest deflection of one disc over a drop.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DiscDeflection {
    /// The node the disc sits at.
    pub node: usize,
    /// Largest lateral distance of the disc's centre from the line through the
    /// catcher-bearing nodes (m).
    pub max_deflection_m: f64,
}

/// The shaft's figures over a drop of a flexible rotor.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShaftFigures {
    /// Each disc's largest deflection, in the order of `flexible.discs`.
    pub discs: Vec<DiscDeflection>,
    /// Largest bending stress in the shaft (Pa): `E kappa r_o` at the outer fibre.
    pub max_bending_stress_pa: f64,
    /// The node, at an end of an element, where that stress arose.
    pub max_bending_stress_node: usize,
}

impl ShaftFigures {
    /// The largest deflection over the discs (m); 0 without discs.
    pub fn max_disc_deflection_m(&self) -> f64 {
        self.discs
            .iter()
            .map(|d| d.max_deflection_m)
            .fold(0.0, f64::max)
    }

    /// Takes the figures of a later stretch of the same rotor's motion, `later`, into these:
    /// each disc's deflection and the stress the larger of the two.
    pub fn fold(&mut self, later: &ShaftFigures) {
        for (disc, other) in self.discs.iter_mut().zip(&later.discs) {
            disc.max_deflection_m = disc.max_deflection_m.max(other.max_deflection_m);
        }
        if later.max_bending_stress_pa > self.max_bending_stress_pa {
            self.max_bending_stress_pa = later.max_bending_stress_pa;
            self.max_bending_stress_node = later.max_bending_stress_node;
        }
    }
}

/// Linear maps from the rotor's physical entries (four per node, `X`, `Y`, `a`, `b`) to the
/// discs' deflections and the element ends' bending stresses, each as an `(X, Y)` pair of
/// rows.
#[derive(Debug, Clone)]
pub struct ShaftGauge {
    /// Two rows per disc: its deflection from the catcher-bearing line (m).
    pub deflection: DMatrix<f64>,
    /// Two rows per element end (element `e`'s left end, then its right): `E r_o kappa` (Pa).
    pub stress: DMatrix<f64>,
    disc_nodes: Vec<usize>,
    stress_nodes: Vec<usize>,
}

impl ShaftGauge {
    /// The gauge of `rotor` whose catcher bearings sit at nodes `bearings`.
    pub fn new(rotor: &FlexibleRotor, bearings: [usize; 2]) -> ShaftGauge {
        let n = NODE_DOF * rotor.node_count();
        let z = rotor.node_positions_m();
        let [a, b] = bearings;
        let mut deflection = DMatrix::zeros(2 * rotor.discs.len(), n);
        for (d, disc) in rotor.discs.iter().enumerate() {
            // The line through the bearing nodes at the disc's position, `(1 - s) r_a + s r_b`.
            let s = (z[disc.node] - z[a]) / (z[b] - z[a]);
            for j in 0..2 {
                let row = 2 * d + j;
                deflection[(row, NODE_DOF * disc.node + j)] += 1.0;
                deflection[(row, NODE_DOF * a + j)] -= 1.0 - s;
                deflection[(row, NODE_DOF * b + j)] -= s;
            }
        }
        let mut stress = DMatrix::zeros(4 * rotor.elements.len(), n);
        let mut stress_nodes = Vec::with_capacity(2 * rotor.elements.len());
        for (e, element) in rotor.elements.iter().enumerate() {
            let l = element.length_m;
            let phi = element.shear_parameter();
            let scale =
                element.youngs_modulus_pa * 0.5 * element.outer_diameter_m / (l * (1.0 + phi));
            // `d psi / dz` of the element's interdependent interpolation (Nelson 1980), on
            // `(w_1, psi_1, w_2, psi_2)` at `xi = 0` and `xi = 1`: linear along the element.
            let ends = [
                [-6.0 / l, -(4.0 + phi), 6.0 / l, -(2.0 - phi)],
                [6.0 / l, 2.0 - phi, -6.0 / l, 4.0 + phi],
            ];
            for (end, weights) in ends.iter().enumerate() {
                stress_nodes.push(e + end);
                for j in 0..2 {
                    let row = 2 * (2 * e + end) + j;
                    let entries = [
                        NODE_DOF * e + j,
                        NODE_DOF * e + j + 2,
                        NODE_DOF * (e + 1) + j,
                        NODE_DOF * (e + 1) + j + 2,
                    ];
                    for (entry, w) in entries.into_iter().zip(weights) {
                        stress[(row, entry)] = scale * w;
                    }
                }
            }
        }
        ShaftGauge {
            deflection,
            stress,
            disc_nodes: rotor.discs.iter().map(|d| d.node).collect(),
            stress_nodes,
        }
    }

    /// The same gauge reading reduced coordinates through `basis` (physical entries from
    /// reduced ones).
    pub fn through(&self, basis: &DMatrix<f64>) -> ShaftGauge {
        ShaftGauge {
            deflection: &self.deflection * basis,
            stress: &self.stress * basis,
            disc_nodes: self.disc_nodes.clone(),
            stress_nodes: self.stress_nodes.clone(),
        }
    }

    /// A record of nothing yet, for [`ShaftGauge::take`].
    pub fn start(&self) -> ShaftFigures {
        ShaftFigures {
            discs: self
                .disc_nodes
                .iter()
                .map(|&node| DiscDeflection {
                    node,
                    max_deflection_m: 0.0,
                })
                .collect(),
            max_bending_stress_pa: 0.0,
            max_bending_stress_node: self.stress_nodes.first().copied().unwrap_or(0),
        }
    }

    /// Takes the shape `q` (in the coordinates this gauge reads) into `figures`.
    pub fn take(&self, q: &[f64], figures: &mut ShaftFigures) {
        let q = nalgebra::DVectorView::from_slice(q, q.len());
        let pair = |m: &DMatrix<f64>, i: usize| {
            let x = m.row(2 * i).dot(&q.transpose());
            let y = m.row(2 * i + 1).dot(&q.transpose());
            x.hypot(y)
        };
        for (i, disc) in figures.discs.iter_mut().enumerate() {
            disc.max_deflection_m = disc.max_deflection_m.max(pair(&self.deflection, i));
        }
        for (i, &node) in self.stress_nodes.iter().enumerate() {
            let sigma = pair(&self.stress, i);
            if sigma > figures.max_bending_stress_pa {
                figures.max_bending_stress_pa = sigma;
                figures.max_bending_stress_node = node;
            }
        }
    }
}
