//! The flexible rotor's `[flexible]` section (docs/model.md, "Flexible rotor"): a shaft of
//! beam elements with discs, AMBs and unbalances at its nodes, written inline or read from a
//! rotor saved by ROSS (`ross_file`), and the catcher-bearing planes `[flexible.a]` and
//! `[flexible.b]` at nodes, whose sleeve, buffer, catcher bearing and contact are the shared
//! sections with each plane's own values merged over them key by key, as `[two_plane.a]`'s.

mod planes;
mod ross;
mod rotor;

use serde::{Deserialize, Serialize};
use toml::{Table, Value};

pub use rotor::{
    BeamEffects, Disc, FlexibleRotor, LinearSupport, NodeAmb, NodeUnbalance, ShaftElement,
};

use super::schema::{Buffer, CatcherBearing, Contact, RotorKind, Sleeve};
use super::{compact_number, Problem, ProblemDoc};
use crate::{Error, Result};

/// The name of the section that makes a problem flexible.
pub(super) const SECTION: &str = "flexible";

/// The range a flexible rotor's input may take (SI), written inline or read from a ROSS file:
/// wide enough for any rotor on AMBs, narrow enough that its beam and bearing matrices stay
/// far from the floating-point limits (a section 1e-300 m long left the mass matrix
/// indefinite, a modulus of 1e300 Pa gave natural frequencies of 1e146 Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Physical {
    /// A shaft section's or element's length (m).
    Length,
    /// A shaft's outer diameter (m).
    Diameter,
    /// A shaft's inner diameter (m), 0 for a solid shaft.
    Bore,
    /// Young's or shear modulus (Pa).
    Modulus,
    /// A material's density (kg/m^3).
    Density,
    /// The modulus of a shaft element laid over another (Pa): down to a mass without
    /// stiffness.
    LayerModulus,
    /// A disc's mass (kg).
    Mass,
    /// A disc's diametral or polar moment of inertia (kg m^2).
    Inertia,
    /// An AMB's stiffness (N/m), the planar `amb.stiffness_n_per_m`'s bound.
    Stiffness,
    /// An AMB's damping (N s/m), the planar `amb.damping_n_s_per_m`'s bound.
    Damping,
    /// An unbalance (kg m).
    Unbalance,
}

impl Physical {
    /// The lowest and highest value allowed, whether the lowest is itself allowed, and the
    /// unit.
    fn bounds(self) -> (f64, f64, bool, &'static str) {
        match self {
            Physical::Length => (1e-5, 100.0, true, "m"),
            Physical::Diameter => (1e-5, 10.0, true, "m"),
            Physical::Bore => (0.0, 10.0, true, "m"),
            // Up to a million times steel's: a shaft that stiff stands for a rigid one.
            Physical::Modulus => (1e5, 1e18, true, "Pa"),
            Physical::LayerModulus => (0.0, 1e18, false, "Pa"),
            // Down to a trillionth of steel's: a shaft that light stands for a massless one
            // between discs.
            Physical::Density => (1e-9, 1e5, true, "kg/m^3"),
            Physical::Mass => (0.0, 1e6, true, "kg"),
            Physical::Inertia => (0.0, 1e6, true, "kg m^2"),
            Physical::Stiffness => (0.0, 1e10, true, "N/m"),
            Physical::Damping => (0.0, 1e7, true, "N s/m"),
            Physical::Unbalance => (0.0, 1.0, true, "kg m"),
        }
    }

    /// Whether `value` lies in the range.
    pub(super) fn holds(self, value: f64) -> bool {
        let (low, high, closed, _) = self.bounds();
        value.is_finite() && value <= high && (value > low || (closed && value == low))
    }

    /// The range in words, for an error message.
    pub(super) fn allowed(self) -> String {
        let (low, high, closed, unit) = self.bounds();
        let open = if closed { '[' } else { '(' };
        format!(
            "a finite number in {open}{}, {}] ({unit})",
            compact_number(low),
            compact_number(high)
        )
    }
}

/// `flexible.drop_cutoff_hz` when not given (Hz): on `problems/flexible.toml` the
/// catcher-bearing peaks there are within 1.5 % of a 4000 Hz reduction's (docs/validation.md,
/// "The flexible rotor's drop").
pub const DEFAULT_DROP_CUTOFF_HZ: f64 = 2000.0;

/// The shared sections a catcher-bearing plane may override with its own values.
const PLANE_SECTIONS: [&str; 4] = ["sleeve", "buffer", "catcher_bearing", "contact"];

/// `[flexible]` as written.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Section {
    /// A rotor saved by ROSS (`Rotor.save`), relative to the file that writes the key; it
    /// replaces the inline shaft and discs, and its bearing elements are the AMBs unless `amb`
    /// lists them.
    #[serde(default)]
    ross_file: Option<String>,
    /// The drop's reduction cutoff (Hz): the fixed-interface modes below it are retained
    /// ([`DEFAULT_DROP_CUTOFF_HZ`] when not given).
    #[serde(default)]
    drop_cutoff_hz: Option<f64>,
    /// The material of every shaft section that names none of its own.
    #[serde(default)]
    material: Option<Material>,
    #[serde(default)]
    shaft: Vec<ShaftSection>,
    #[serde(default)]
    disc: Vec<Disc>,
    #[serde(default)]
    amb: Vec<AmbSection>,
    #[serde(default)]
    unbalance: Vec<UnbalanceSection>,
    a: PlaneSection,
    b: PlaneSection,
}

/// An isotropic material: `E`, `rho`, and `G` or Poisson's ratio.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Material {
    /// `E` (Pa).
    youngs_modulus_pa: f64,
    /// `G` (Pa); or give `poisson_ratio`.
    #[serde(default)]
    shear_modulus_pa: Option<f64>,
    /// `nu`, with `G = E / (2 (1 + nu))`; or give `shear_modulus_pa`.
    #[serde(default)]
    poisson_ratio: Option<f64>,
    /// `rho` (kg/m^3).
    density_kg_per_m3: f64,
}

fn yes() -> bool {
    true
}

fn one() -> usize {
    1
}

/// A uniform length of shaft, cut into `elements` equal elements.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShaftSection {
    /// Length of the section (m).
    length_m: f64,
    /// Outer diameter (m).
    outer_diameter_m: f64,
    /// Inner diameter (m), 0 (solid) by default.
    #[serde(default)]
    inner_diameter_m: f64,
    /// Number of equal elements, 1 by default.
    #[serde(default = "one")]
    elements: usize,
    /// Its own material, else `[flexible.material]`.
    #[serde(default)]
    material: Option<Material>,
    /// Shear deformation (Timoshenko), on by default.
    #[serde(default = "yes")]
    shear_effects: bool,
    /// Rotary inertia, on by default.
    #[serde(default = "yes")]
    rotary_inertia: bool,
    /// Gyroscopic moments, on by default.
    #[serde(default = "yes")]
    gyroscopic: bool,
}

/// An AMB at a node; `k_yy` and `c_yy` default to `k_xx` and `c_xx`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AmbSection {
    node: usize,
    stiffness_xx_n_per_m: f64,
    #[serde(default)]
    stiffness_yy_n_per_m: Option<f64>,
    damping_xx_n_s_per_m: f64,
    #[serde(default)]
    damping_yy_n_s_per_m: Option<f64>,
}

/// A point unbalance at a node.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct UnbalanceSection {
    node: usize,
    /// Mass times eccentricity (kg m).
    magnitude_kg_m: f64,
    /// Angle in the spin sense (deg), 0 by default.
    #[serde(default)]
    phase_deg: f64,
}

/// One catcher-bearing plane as written: its node and its own values of the shared sections.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneSection {
    node: usize,
    #[serde(default)]
    sleeve: Table,
    #[serde(default)]
    buffer: Table,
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
            "catcher_bearing" => &self.catcher_bearing,
            _ => &self.contact,
        }
    }
}

/// One catcher-bearing plane of a flexible rotor: the node its sleeve, buffer and catcher
/// bearing sit at, and their values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlexiblePlane {
    /// The shaft node of the catcher bearing (and of its sleeve and buffer).
    pub node: usize,
    /// The sleeve of this plane.
    pub sleeve: Sleeve,
    /// The buffer between the shaft and this plane's sleeve.
    pub buffer: Buffer,
    /// The catcher bearings of this plane.
    pub catcher_bearing: CatcherBearing,
    /// The contacts of this plane.
    pub contact: Contact,
}

/// A flexible machine: the rotor and its catcher-bearing planes A and B.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flexible {
    /// The rotor on its AMBs.
    pub rotor: FlexibleRotor,
    /// Catcher-bearing plane A.
    pub a: FlexiblePlane,
    /// Catcher-bearing plane B.
    pub b: FlexiblePlane,
    /// The drop's reduction cutoff (Hz): the free rotor's fixed-interface modes (the
    /// catcher-bearing nodes held) below it are retained, with the static shapes of those
    /// nodes (docs/model.md, "Flexible rotor", "Drop").
    pub drop_cutoff_hz: f64,
}

impl Flexible {
    /// Planes A and B.
    pub fn planes(&self) -> [&FlexiblePlane; 2] {
        [&self.a, &self.b]
    }
}

impl ProblemDoc {
    /// The flexible machine of a problem whose planar sections are resolved already: `None`
    /// unless `model.rotor = "flexible"`.
    pub(super) fn resolve_flexible(&self, problem: &Problem) -> Result<Option<Flexible>> {
        let present = self.table().contains_key(SECTION);
        match (problem.model.rotor == RotorKind::Flexible, present) {
            (false, false) => return Ok(None),
            (false, true) => {
                return Err(self.invalid(
                    SECTION,
                    "`[flexible]` describes a flexible rotor: set model.rotor = \"flexible\" \
                     for it to act, or remove the section",
                ))
            }
            (true, false) => {
                return Err(self.invalid(
                    "model.rotor",
                    "a flexible rotor needs a `[flexible]` section with its shaft (or \
                     `ross_file`), AMBs and planes `a` and `b` (docs/model.md, \"Flexible \
                     rotor\")",
                ))
            }
            (true, true) => {}
        }
        let section: Section = self.deserialize_part(SECTION)?;
        let (rotor, ross_path) = match &section.ross_file {
            Some(file) => {
                for (key, written) in [
                    ("shaft", !section.shaft.is_empty()),
                    ("disc", !section.disc.is_empty()),
                    ("material", section.material.is_some()),
                ] {
                    if written {
                        return Err(self.invalid(
                            &format!("{SECTION}.{key}"),
                            format!(
                                "the rotor is read from `{SECTION}.ross_file` = {file:?}: its \
                                 shaft and discs come from there, so remove the inline `{key}`"
                            ),
                        ));
                    }
                }
                let key = format!("{SECTION}.ross_file");
                if file.trim().is_empty() {
                    return Err(self.invalid(&key, "a path to a ROSS rotor file (`Rotor.save`)"));
                }
                let path = self.directory_of(&key).join(file);
                // A ROSS model's bearing elements often stand in for supports it was not
                // built to study; AMBs listed here are the machine's own and replace them all.
                let replaced = !section.amb.is_empty();
                let text = self.named_file(&path).map_err(|e| {
                    Error::invalid(
                        self.origin_of(&key),
                        &key,
                        format!("{file:?}"),
                        format!(
                            "a ROSS rotor file (`Rotor.save`) that can be read; a relative path \
                             is taken from the directory of the file that writes it (of the \
                             problem file, for --set): {e}"
                        ),
                    )
                })?;
                let mut rotor = ross::read(&path, &text, replaced)?;
                if replaced {
                    rotor.ambs = self.ambs(&section)?;
                }
                rotor.unbalances = self.unbalances(&section)?;
                (rotor, (!replaced).then(|| path.display().to_string()))
            }
            None => (self.inline_rotor(&section)?, None),
        };
        self.check_nodes(&rotor, &section)?;
        self.check_supports(&rotor, ross_path)?;
        let mut planes = Vec::with_capacity(2);
        for (name, plane) in [("a", &section.a), ("b", &section.b)] {
            let prefix = format!("{SECTION}.{name}");
            let mut own = Table::new();
            for key in PLANE_SECTIONS {
                if !plane.own(key).is_empty() {
                    own.insert(key.to_string(), Value::Table(plane.own(key).clone()));
                }
            }
            let seen = self.with_sections(&own, &prefix).resolve_planar()?;
            planes.push(FlexiblePlane {
                node: plane.node,
                sleeve: seen.sleeve,
                buffer: seen.buffer,
                catcher_bearing: seen.catcher_bearing,
                contact: seen.contact,
            });
        }
        let [a, b]: [FlexiblePlane; 2] = planes.try_into().expect("two planes were read");
        let drop_cutoff_hz = section.drop_cutoff_hz.unwrap_or(DEFAULT_DROP_CUTOFF_HZ);
        self.check(
            &format!("{SECTION}.drop_cutoff_hz"),
            drop_cutoff_hz,
            drop_cutoff_hz >= 0.0,
            "a finite frequency >= 0 (Hz); 0 keeps the static shapes alone",
        )?;
        Ok(Some(Flexible {
            rotor,
            a,
            b,
            drop_cutoff_hz,
        }))
    }

    fn unbalances(&self, section: &Section) -> Result<Vec<NodeUnbalance>> {
        section
            .unbalance
            .iter()
            .enumerate()
            .map(|(i, u)| {
                let key = format!("{SECTION}.unbalance[{i}].magnitude_kg_m");
                self.within(&key, u.magnitude_kg_m, Physical::Unbalance)?;
                let key = format!("{SECTION}.unbalance[{i}].phase_deg");
                self.check(
                    &key,
                    u.phase_deg,
                    u.phase_deg.abs() <= 360.0,
                    "a finite angle from -360 to 360 (deg)",
                )?;
                Ok(NodeUnbalance {
                    node: u.node,
                    magnitude_kg_m: u.magnitude_kg_m,
                    phase_deg: u.phase_deg,
                })
            })
            .collect()
    }

    /// `value` at `key` must be finite and `ok`.
    fn check(&self, key: &str, value: f64, ok: bool, allowed: &str) -> Result<()> {
        if value.is_finite() && ok {
            Ok(())
        } else {
            Err(Error::invalid(
                self.origin_of(key),
                key,
                compact_number(value),
                allowed,
            ))
        }
    }

    /// `value` at `key` must lie in the range of `physical`.
    fn within(&self, key: &str, value: f64, physical: Physical) -> Result<()> {
        self.check(key, value, physical.holds(value), &physical.allowed())
    }

    /// Checks that each named value of the table at `key` lies in its range.
    fn bounded(&self, key: &str, values: &[(&str, f64, Physical)]) -> Result<()> {
        for &(name, value, physical) in values {
            self.within(&format!("{key}.{name}"), value, physical)?;
        }
        Ok(())
    }

    fn material(&self, key: &str, material: &Material) -> Result<(f64, f64, f64)> {
        let e = material.youngs_modulus_pa;
        self.within(&format!("{key}.youngs_modulus_pa"), e, Physical::Modulus)?;
        let rho = material.density_kg_per_m3;
        self.within(&format!("{key}.density_kg_per_m3"), rho, Physical::Density)?;
        let g = match (material.shear_modulus_pa, material.poisson_ratio) {
            (Some(g), None) => {
                self.within(&format!("{key}.shear_modulus_pa"), g, Physical::Modulus)?;
                g
            }
            (None, Some(nu)) => {
                self.check(
                    &format!("{key}.poisson_ratio"),
                    nu,
                    nu > -1.0 && nu < 0.5,
                    "a Poisson's ratio of an isotropic solid, -1 < nu < 0.5",
                )?;
                e / (2.0 * (1.0 + nu))
            }
            (g, _) => {
                let key = format!("{key}.shear_modulus_pa");
                return Err(Error::invalid(
                    self.origin_of(&key),
                    key,
                    g.map_or("missing".to_string(), |g| g.to_string()),
                    "exactly one of `shear_modulus_pa` (Pa) and `poisson_ratio`",
                ));
            }
        };
        Ok((e, g, rho))
    }

    fn inline_rotor(&self, section: &Section) -> Result<FlexibleRotor> {
        if section.shaft.is_empty() {
            return Err(self.invalid(
                SECTION,
                "a flexible rotor needs its shaft: `[[flexible.shaft]]` sections, or \
                 `ross_file`",
            ));
        }
        let mut elements = Vec::new();
        for (i, shaft) in section.shaft.iter().enumerate() {
            let key = format!("{SECTION}.shaft[{i}]");
            let (material, material_key) = match (&shaft.material, &section.material) {
                (Some(own), _) => (own, format!("{key}.material")),
                (None, Some(shared)) => (shared, format!("{SECTION}.material")),
                (None, None) => {
                    return Err(Error::invalid(
                        self.origin_of(&key),
                        format!("{key}.material"),
                        "missing",
                        "a material for the section, or `[flexible.material]` for all",
                    ))
                }
            };
            let (e, g, rho) = self.material(&material_key, material)?;
            self.within(&format!("{key}.length_m"), shaft.length_m, Physical::Length)?;
            self.within(
                &format!("{key}.outer_diameter_m"),
                shaft.outer_diameter_m,
                Physical::Diameter,
            )?;
            self.check(
                &format!("{key}.inner_diameter_m"),
                shaft.inner_diameter_m,
                shaft.inner_diameter_m >= 0.0 && shaft.inner_diameter_m < shaft.outer_diameter_m,
                "a diameter >= 0 and below the outer diameter (m)",
            )?;
            if shaft.elements == 0 || shaft.elements > 1000 {
                let key = format!("{key}.elements");
                return Err(Error::invalid(
                    self.origin_of(&key),
                    key,
                    shaft.elements,
                    "a whole number of elements from 1 to 1000",
                ));
            }
            let element = ShaftElement {
                length_m: shaft.length_m / shaft.elements as f64,
                outer_diameter_m: shaft.outer_diameter_m,
                inner_diameter_m: shaft.inner_diameter_m,
                youngs_modulus_pa: e,
                shear_modulus_pa: g,
                density_kg_per_m3: rho,
                effects: BeamEffects {
                    shear: shaft.shear_effects,
                    rotary_inertia: shaft.rotary_inertia,
                    gyroscopic: shaft.gyroscopic,
                },
            };
            elements.extend(std::iter::repeat_n(element, shaft.elements));
        }
        for (i, disc) in section.disc.iter().enumerate() {
            let key = format!("{SECTION}.disc[{i}]");
            self.bounded(
                &key,
                &[
                    ("mass_kg", disc.mass_kg, Physical::Mass),
                    (
                        "diametral_inertia_kg_m2",
                        disc.diametral_inertia_kg_m2,
                        Physical::Inertia,
                    ),
                    (
                        "polar_inertia_kg_m2",
                        disc.polar_inertia_kg_m2,
                        Physical::Inertia,
                    ),
                ],
            )?;
        }
        Ok(FlexibleRotor {
            elements,
            stacked: Vec::new(),
            discs: section.disc.clone(),
            ambs: self.ambs(section)?,
            unbalances: self.unbalances(section)?,
            coupled_ambs: Vec::new(),
            seals: Vec::new(),
        })
    }

    /// The `[[flexible.amb]]` AMBs, each coefficient checked.
    fn ambs(&self, section: &Section) -> Result<Vec<NodeAmb>> {
        let mut ambs = Vec::new();
        for (i, amb) in section.amb.iter().enumerate() {
            let key = format!("{SECTION}.amb[{i}]");
            let resolved = NodeAmb {
                node: amb.node,
                stiffness_xx_n_per_m: amb.stiffness_xx_n_per_m,
                stiffness_yy_n_per_m: amb.stiffness_yy_n_per_m.unwrap_or(amb.stiffness_xx_n_per_m),
                damping_xx_n_s_per_m: amb.damping_xx_n_s_per_m,
                damping_yy_n_s_per_m: amb.damping_yy_n_s_per_m.unwrap_or(amb.damping_xx_n_s_per_m),
            };
            self.bounded(
                &key,
                &[
                    (
                        "stiffness_xx_n_per_m",
                        resolved.stiffness_xx_n_per_m,
                        Physical::Stiffness,
                    ),
                    (
                        "stiffness_yy_n_per_m",
                        resolved.stiffness_yy_n_per_m,
                        Physical::Stiffness,
                    ),
                    (
                        "damping_xx_n_s_per_m",
                        resolved.damping_xx_n_s_per_m,
                        Physical::Damping,
                    ),
                    (
                        "damping_yy_n_s_per_m",
                        resolved.damping_yy_n_s_per_m,
                        Physical::Damping,
                    ),
                ],
            )?;
            ambs.push(resolved);
        }
        Ok(ambs)
    }

    /// The AMBs must hold the levitated rotor: one per node, and stiff in X and in Y at two
    /// nodes each, or a rigid-body mode of the free rotor (a fall or a pivot) has no
    /// stiffness against it and no levitated state exists. `ross_file` is the ROSS file the
    /// AMBs were read from, if they were.
    fn check_supports(&self, rotor: &FlexibleRotor, ross_file: Option<String>) -> Result<()> {
        let (origin, key) = match ross_file {
            Some(file) => (file, "BearingElement".to_string()),
            None => (
                self.origin_of(&format!("{SECTION}.amb")),
                format!("{SECTION}.amb"),
            ),
        };
        let nodes: Vec<usize> = rotor
            .ambs
            .iter()
            .map(|a| a.node)
            .chain(rotor.coupled_ambs.iter().map(|a| a.node))
            .collect();
        if let Some(node) = nodes
            .iter()
            .find(|n| nodes.iter().filter(|m| m == n).count() > 1)
        {
            return Err(Error::invalid(
                origin,
                key,
                format!("two AMBs at node {node}"),
                "one AMB per node (write one with the sum of their coefficients)",
            ));
        }
        let stiffness_xx: fn(&NodeAmb) -> f64 = |a| a.stiffness_xx_n_per_m;
        let axes = [
            ("X", stiffness_xx, 0),
            ("Y", |a: &NodeAmb| a.stiffness_yy_n_per_m, 3),
        ];
        for (axis, stiffness, entry) in axes {
            // One given at spin speeds must be stiff at every one.
            let coupled = rotor
                .coupled_ambs
                .iter()
                .filter(|a| a.stiffness_n_per_m[entry].iter().all(|k| *k > 0.0));
            let stiff = rotor.ambs.iter().filter(|a| stiffness(a) > 0.0).count() + coupled.count();
            if stiff < 2 {
                return Err(Error::invalid(
                    origin,
                    key,
                    format!("{stiff} AMB(s) with stiffness in {axis}"),
                    format!(
                        "AMBs stiff in {axis} at two nodes at least: on fewer the rotor falls or \
                         pivots freely, with no levitated state"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Every node named must be on the shaft, and the two planes at different nodes.
    fn check_nodes(&self, rotor: &FlexibleRotor, section: &Section) -> Result<()> {
        let last = rotor.node_count() - 1;
        let mut named: Vec<(String, usize)> = Vec::new();
        if section.ross_file.is_none() {
            named.extend(
                section
                    .disc
                    .iter()
                    .enumerate()
                    .map(|(i, d)| (format!("disc[{i}]"), d.node)),
            );
        }
        named.extend(
            section
                .amb
                .iter()
                .enumerate()
                .map(|(i, a)| (format!("amb[{i}]"), a.node)),
        );
        named.extend(
            section
                .unbalance
                .iter()
                .enumerate()
                .map(|(i, u)| (format!("unbalance[{i}]"), u.node)),
        );
        named.push(("a".into(), section.a.node));
        named.push(("b".into(), section.b.node));
        for (name, node) in named {
            if node > last {
                let key = format!("{SECTION}.{name}.node");
                return Err(Error::invalid(
                    self.origin_of(&key),
                    key,
                    node,
                    format!("a node of the shaft, 0 to {last}"),
                ));
            }
        }
        if section.a.node == section.b.node {
            let key = format!("{SECTION}.b.node");
            return Err(Error::invalid(
                self.origin_of(&key),
                key,
                section.b.node,
                "a node other than plane a's: the two catcher bearings sit apart",
            ));
        }
        Ok(())
    }
}
