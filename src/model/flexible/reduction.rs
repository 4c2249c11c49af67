//! The flexible rotor reduced for the drop (docs/model.md, "Flexible rotor", "Reduction"):
//! Craig-Bampton's fixed-interface modes up to a cutoff frequency plus the constraint modes of
//! the catcher-bearing nodes, which keep those nodes' displacements as coordinates and their
//! static stiffness exact.

use nalgebra::DMatrix;

use super::assembly::LinearSystem;
use crate::{Error, Result};

/// A linear system reduced onto a basis: physical entries `q = basis r`.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduced {
    /// The reduced `M`, `C`, `K`, `G` on `r`: the retained modes' amplitudes first, then the
    /// boundary entries' displacements; its orbit points are the boundary `(X, Y)` pairs.
    pub system: LinearSystem,
    /// `n x (modes + boundary)`: the fixed-interface modes and the constraint modes as columns.
    pub basis: DMatrix<f64>,
    /// The physical entries kept as coordinates, in their order in `r` after the modes.
    pub boundary: Vec<usize>,
    /// Fixed-interface modes retained: those below the cutoff.
    pub retained_modes: usize,
}

/// `system` reduced by Craig-Bampton (Craig and Bampton, "Coupling of substructures for
/// dynamic analyses", AIAA J. 6, 1968) with `boundary` entries held as coordinates, keeping
/// the fixed-interface modes (the boundary held still; no spin, no damping) whose natural
/// frequency is below `cutoff_rad_per_s`. The constraint modes span every static shape the
/// boundary forces make, rigid-body motion included, so the boundary's static stiffness is
/// the full one; `C` and `G` are projected onto the same basis.
pub fn craig_bampton(
    system: &LinearSystem,
    boundary: &[usize],
    cutoff_rad_per_s: f64,
) -> Result<Reduced> {
    let n = system.mass.nrows();
    let interior: Vec<usize> = (0..n).filter(|i| !boundary.contains(i)).collect();
    let internal = |key: &str, expected: &str| Error::Internal {
        origin: "flexible rotor reduction".into(),
        key: key.into(),
        value: format!("{n} degrees of freedom, {} on the boundary", boundary.len()),
        expected: expected.into(),
    };
    let block = |m: &DMatrix<f64>, rows: &[usize], cols: &[usize]| {
        DMatrix::from_fn(rows.len(), cols.len(), |r, c| m[(rows[r], cols[c])])
    };
    let k_ii = block(&system.stiffness, &interior, &interior);
    let m_ii = block(&system.mass, &interior, &interior);
    let k_ib = block(&system.stiffness, &interior, boundary);
    // Constraint modes: the interior's static response to a unit displacement of each
    // boundary entry, `-K_ii^-1 K_ib`.
    let k_ii_factor = k_ii.clone().cholesky().ok_or_else(|| {
        internal(
            "boundary",
            "boundary entries that hold the rotor still: a positive definite interior stiffness",
        )
    })?;
    let constraint = -k_ii_factor.solve(&k_ib);
    // Fixed-interface modes, mass-normalised, from the symmetric form `L^-1 K_ii L^-T`.
    let l = m_ii
        .cholesky()
        .ok_or_else(|| internal("mass", "a positive definite mass matrix"))?
        .l();
    let l_inverse = l
        .clone()
        .try_inverse()
        .ok_or_else(|| internal("mass", "a regular mass matrix"))?;
    let symmetric = &l_inverse * &k_ii * l_inverse.transpose();
    let eigen = ((&symmetric + symmetric.transpose()) * 0.5).symmetric_eigen();
    let mut order: Vec<usize> = (0..interior.len())
        .filter(|&j| eigen.eigenvalues[j] < cutoff_rad_per_s * cutoff_rad_per_s)
        .collect();
    order.sort_by(|&p, &q| eigen.eigenvalues[p].total_cmp(&eigen.eigenvalues[q]));
    let modes = l_inverse.transpose() * eigen.eigenvectors.select_columns(&order);
    let (r, b) = (order.len(), boundary.len());
    let mut basis = DMatrix::zeros(n, r + b);
    for (row, &i) in interior.iter().enumerate() {
        for c in 0..r {
            basis[(i, c)] = modes[(row, c)];
        }
        for c in 0..b {
            basis[(i, r + c)] = constraint[(row, c)];
        }
    }
    for (c, &i) in boundary.iter().enumerate() {
        basis[(i, r + c)] = 1.0;
    }
    let project = |m: &DMatrix<f64>| basis.transpose() * m * &basis;
    let reduced = LinearSystem {
        mass: project(&system.mass),
        damping: project(&system.damping),
        stiffness: project(&system.stiffness),
        gyroscopic: project(&system.gyroscopic),
        orbit_points: system
            .orbit_points
            .iter()
            .filter_map(|&(x, y)| {
                let at = |e: usize| boundary.iter().position(|&i| i == e).map(|c| r + c);
                at(x).zip(at(y))
            })
            .collect(),
    };
    Ok(Reduced {
        system: reduced,
        basis,
        boundary: boundary.to_vec(),
        retained_modes: r,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::flexible::{damped_modes, Assembly};
    use crate::problem::{BeamEffects, Disc, FlexibleRotor, NodeAmb, ShaftElement};

    const TAU: f64 = std::f64::consts::TAU;
    const NODES: usize = 25;
    /// The catcher-bearing nodes and their `(X, Y)` entries.
    const PLANES: [usize; 2] = [2, 22];
    const BOUNDARY: [usize; 4] = [8, 9, 88, 89];

    /// ROSS's rotor_example refined to 24 elements: a 1.5 m, 50 mm steel shaft, two discs a
    /// third of the way in from each end, and (`on_ambs`) isotropic damped AMBs at its ends.
    fn rotor(on_ambs: bool) -> FlexibleRotor {
        let element = ShaftElement {
            length_m: 1.5 / 24.0,
            outer_diameter_m: 0.05,
            inner_diameter_m: 0.0,
            youngs_modulus_pa: 211e9,
            shear_modulus_pa: 81.2e9,
            density_kg_per_m3: 7810.0,
            effects: BeamEffects::default(),
        };
        let disc = |node| Disc {
            node,
            mass_kg: 32.58972765304033,
            diametral_inertia_kg_m2: 0.17808928257067666,
            polar_inertia_kg_m2: 0.32956362089137037,
        };
        let amb = |node| NodeAmb {
            node,
            stiffness_xx_n_per_m: 1e6,
            stiffness_yy_n_per_m: 1e6,
            damping_xx_n_s_per_m: 200.0,
            damping_yy_n_s_per_m: 200.0,
        };
        FlexibleRotor {
            elements: vec![element; NODES - 1],
            stacked: Vec::new(),
            discs: vec![disc(8), disc(16)],
            ambs: if on_ambs {
                vec![amb(0), amb(24)]
            } else {
                vec![]
            },
            unbalances: vec![],
            coupled_ambs: Vec::new(),
            seals: Vec::new(),
        }
    }

    #[test]
    fn reduced_static_compliance_at_the_catcher_bearing_nodes_is_the_full_one() {
        let full = Assembly::new(&rotor(true)).system;
        let compliance = full.stiffness.clone().try_inverse().unwrap();
        for cutoff_hz in [0.0, 100.0, 1000.0] {
            let reduced = craig_bampton(&full, &BOUNDARY, TAU * cutoff_hz).unwrap();
            let r = reduced.retained_modes;
            let ours = reduced.system.stiffness.clone().try_inverse().unwrap();
            let scale = compliance.amax();
            for (p, &i) in BOUNDARY.iter().enumerate() {
                for (q, &j) in BOUNDARY.iter().enumerate() {
                    let error = (ours[(r + p, r + q)] - compliance[(i, j)]).abs();
                    assert!(
                        error < 1e-10 * scale,
                        "{cutoff_hz} Hz: ({i}, {j}) off by {error:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn constraint_modes_carry_the_free_rotor_rigidly() {
        // Without its AMBs the rotor is free: displacing the two catcher-bearing nodes alike
        // translates it, displacing them as `z` tilts it about z = 0, with every node on the
        // line and every slope 1.
        let assembly = Assembly::new(&rotor(false));
        let reduced = craig_bampton(&assembly.system, &BOUNDARY, TAU * 500.0).unwrap();
        let r = reduced.retained_modes;
        let z = &assembly.node_positions_m;
        for (x_a, x_b, shape) in [
            (1.0, 1.0, [1.0, 0.0]),
            (z[PLANES[0]], z[PLANES[1]], [f64::NAN, 1.0]),
        ] {
            let mut coordinates = nalgebra::DVector::zeros(r + BOUNDARY.len());
            coordinates[r] = x_a;
            coordinates[r + 2] = x_b;
            let q = &reduced.basis * coordinates;
            for node in 0..NODES {
                let x = if shape[0].is_nan() { z[node] } else { shape[0] };
                assert!(
                    (q[4 * node] - x).abs() < 1e-9,
                    "node {node}: X {}",
                    q[4 * node]
                );
                assert!(
                    (q[4 * node + 2] - shape[1]).abs() < 1e-9,
                    "node {node}: a {}",
                    q[4 * node + 2]
                );
                assert!(q[4 * node + 1].abs() < 1e-12 && q[4 * node + 3].abs() < 1e-12);
            }
        }
    }

    /// The worst relative error of `reduced`'s damped frequencies at `spin` (rad/s) against
    /// `exact`, pairing them in ascending order.
    fn worst_error(reduced: &LinearSystem, spin: f64, exact: &[f64]) -> f64 {
        let ours = damped_modes(reduced, spin).unwrap();
        assert!(ours.len() >= exact.len());
        exact
            .iter()
            .zip(&ours)
            .map(|(e, o)| (o.frequency_hz - e).abs() / e)
            .fold(0.0, f64::max)
    }

    #[test]
    fn reduced_frequencies_converge_to_the_full_ones_below_the_cutoff() {
        // The damped, gyroscopic modes below 200 Hz at 1000 rad/s. Every fixed-interface mode
        // retained, the basis spans the whole space and the reduction is exact; with fewer,
        // Craig-Bampton's frequency error falls about as (f / f_cutoff)^2, each cutoff's worst
        // error below the last.
        let full = Assembly::new(&rotor(true)).system;
        let spin = 1000.0;
        let exact: Vec<f64> = damped_modes(&full, spin)
            .unwrap()
            .iter()
            .map(|m| m.frequency_hz)
            .filter(|&f| f < 200.0)
            .collect();
        assert_eq!(exact.len(), 8, "{exact:?}");
        let every = craig_bampton(&full, &BOUNDARY, f64::INFINITY).unwrap();
        assert_eq!(every.retained_modes, 4 * NODES - BOUNDARY.len());
        let error = worst_error(&every.system, spin, &exact);
        assert!(error < 1e-9, "{error:e}");
        let mut last = f64::INFINITY;
        for (multiple, bound) in [(1.0, 0.2), (2.0, 0.03), (4.0, 4e-3), (8.0, 3e-3)] {
            let reduced = craig_bampton(&full, &BOUNDARY, TAU * 200.0 * multiple).unwrap();
            let worst = worst_error(&reduced.system, spin, &exact);
            assert!(
                worst < last && worst < bound,
                "cutoff {multiple} x 200 Hz: {worst:e} after {last:e}"
            );
            last = worst;
        }
    }
}
