//! The resolved flexible rotor (docs/model.md, "Flexible rotor"): shaft elements between
//! consecutive nodes, rigid discs, AMBs, seals and unbalances at nodes. Nodes are numbered
//! from 0 at the left end of the first element; element `i` joins nodes `i` and `i + 1`.

use serde::{Deserialize, Serialize};

/// Which effects a shaft element carries beyond Euler-Bernoulli bending with translational
/// inertia. All are on by default: a Timoshenko beam that spins.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeamEffects {
    /// Shear deformation (Timoshenko), with Cowper's shear coefficient.
    pub shear: bool,
    /// Rotary inertia of the cross sections.
    pub rotary_inertia: bool,
    /// Gyroscopic moments of the spinning cross sections.
    pub gyroscopic: bool,
}

impl Default for BeamEffects {
    fn default() -> Self {
        BeamEffects {
            shear: true,
            rotary_inertia: true,
            gyroscopic: true,
        }
    }
}

/// One uniform shaft element: a hollow circular cylinder of one material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShaftElement {
    /// `L` (m): element length.
    pub length_m: f64,
    /// Outer diameter (m).
    pub outer_diameter_m: f64,
    /// Inner diameter (m); 0 for a solid shaft.
    pub inner_diameter_m: f64,
    /// `E` (Pa): Young's modulus.
    pub youngs_modulus_pa: f64,
    /// `G` (Pa): shear modulus.
    pub shear_modulus_pa: f64,
    /// `rho` (kg/m^3): density.
    pub density_kg_per_m3: f64,
    /// The effects the element carries.
    pub effects: BeamEffects,
}

/// A shaft element laid over another, sharing its two nodes: ROSS's elements that share a
/// number, such as an impeller's hub over the shaft. Its matrices add to the other's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StackedElement {
    /// The element it lies over: it joins nodes `position` and `position + 1`.
    pub position: usize,
    /// The element itself, of the same length.
    pub element: ShaftElement,
}

/// A rigid disc fixed to the shaft at a node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disc {
    /// The node it sits at.
    pub node: usize,
    /// `m` (kg): mass.
    pub mass_kg: f64,
    /// `I_d` (kg m^2): diametral (transverse) inertia about its centre.
    pub diametral_inertia_kg_m2: f64,
    /// `I_p` (kg m^2): polar inertia.
    pub polar_inertia_kg_m2: f64,
}

/// An AMB while it works: a spring and damper per transverse direction at a node, without
/// cross-coupling.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeAmb {
    /// The node it acts at.
    pub node: usize,
    /// `k_xx` (N/m): stiffness in X (down).
    pub stiffness_xx_n_per_m: f64,
    /// `k_yy` (N/m): stiffness in Y.
    pub stiffness_yy_n_per_m: f64,
    /// `c_xx` (N s/m): damping in X.
    pub damping_xx_n_s_per_m: f64,
    /// `c_yy` (N s/m): damping in Y.
    pub damping_yy_n_s_per_m: f64,
}

/// A bearing or seal at a node as ROSS gives it: stiffness and damping, cross-coupled, at spin
/// speeds (docs/model.md, "Seals and speed-dependent bearings").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearSupport {
    /// The node it acts at.
    pub node: usize,
    /// The spin speeds (rad/s) its coefficients are given at, increasing; one for constant ones.
    pub frequency_rad_per_s: Vec<f64>,
    /// `k_xx`, `k_xy`, `k_yx`, `k_yy` (N/m) at each speed: the force on the shaft is
    /// `-K (X, Y) - C (X', Y')`.
    pub stiffness_n_per_m: [Vec<f64>; 4],
    /// `c_xx`, `c_xy`, `c_yx`, `c_yy` (N s/m) at each speed.
    pub damping_n_s_per_m: [Vec<f64>; 4],
}

/// A point unbalance at a node.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NodeUnbalance {
    /// The node it sits at.
    pub node: usize,
    /// Mass times eccentricity (kg m).
    pub magnitude_kg_m: f64,
    /// Angle from the spin-angle reference (deg, in the spin sense).
    pub phase_deg: f64,
}

/// A flexible rotor: its shaft, discs, AMBs and unbalances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlexibleRotor {
    /// The shaft elements, left to right: at each position the one that carries the bending
    /// stress.
    pub elements: Vec<ShaftElement>,
    /// Shaft elements laid over those; none is written as none, so a rotor without them keeps
    /// its study hash.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stacked: Vec<StackedElement>,
    /// The discs.
    pub discs: Vec<Disc>,
    /// The AMBs.
    pub ambs: Vec<NodeAmb>,
    /// The unbalances.
    pub unbalances: Vec<NodeUnbalance>,
    /// ROSS's bearings whose coefficients are cross-coupled or given at several speeds, read
    /// as AMBs: they hold the rotor until the drop, at its spin. None is written as none, so
    /// a rotor without them keeps its study hash; so are `seals`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub coupled_ambs: Vec<LinearSupport>,
    /// The seals: they act before and during the drop, at the spin of the moment.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub seals: Vec<LinearSupport>,
}

impl LinearSupport {
    /// Whether it acts alike in every direction at every speed: equal direct terms and
    /// cross-coupled ones of opposite signs, so that it drives no backward whirl.
    pub fn is_isotropic(&self) -> bool {
        [&self.stiffness_n_per_m, &self.damping_n_s_per_m]
            .iter()
            .all(|[xx, xy, yx, yy]| xx == yy && xy.iter().zip(yx).all(|(p, q)| *p == -q))
    }
}

impl FlexibleRotor {
    /// Number of nodes: one more than the elements.
    pub fn node_count(&self) -> usize {
        self.elements.len() + 1
    }

    /// Every shaft element with the position it joins, those laid over others included.
    pub fn all_elements(&self) -> impl Iterator<Item = (usize, &ShaftElement)> {
        self.elements
            .iter()
            .enumerate()
            .chain(self.stacked.iter().map(|s| (s.position, &s.element)))
    }

    /// Axial position of each node from the left end (m).
    pub fn node_positions_m(&self) -> Vec<f64> {
        std::iter::once(0.0)
            .chain(self.elements.iter().scan(0.0, |z, element| {
                *z += element.length_m;
                Some(*z)
            }))
            .collect()
    }
}
