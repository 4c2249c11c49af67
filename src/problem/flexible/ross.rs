//! A rotor saved by ROSS (`ross.Rotor.save`, ROSS's own TOML): its shaft elements, discs and
//! bearing elements, the bearings read as AMBs. What the flexible rotor does not model is
//! refused with the file, the element and the key: tapered, axially loaded or internally
//! damped elements, cross-coupled, massive or frequency-dependent bearings, and any other
//! element kind (seals, point masses, ...).

use std::path::Path;

use toml::{Table, Value};

use super::rotor::{BeamEffects, Disc, FlexibleRotor, NodeAmb, ShaftElement};
use super::Physical;
use crate::problem::compact_number;
use crate::{Error, Result};

/// ROSS's bearing classes (`ross.bearing_seal_element`, `ross.bearings`), saved as
/// `{class}_{tag}`: every one is left out when the problem lists AMBs of its own. Seals are
/// not bearings, and stay refused.
const BEARING_CLASSES: [&str; 9] = [
    "BearingElement",
    "BearingElement6DoF",
    "BallBearingElement",
    "RollerBearingElement",
    "MagneticBearingElement",
    "BearingFluidFlow",
    "CylindricalBearing",
    "PlainJournal",
    "TiltingPad",
];

/// The range of ROSS's key `key` of a shaft, disc, material or bearing element, where the
/// flexible rotor reads it as a physical quantity.
fn physical(key: &str) -> Option<Physical> {
    Some(match key {
        "L" => Physical::Length,
        "odl" | "odr" => Physical::Diameter,
        "idl" | "idr" => Physical::Bore,
        "E" | "G_s" => Physical::Modulus,
        "rho" => Physical::Density,
        "m" => Physical::Mass,
        "Id" | "Ip" => Physical::Inertia,
        "kxx" | "kyy" => Physical::Stiffness,
        "cxx" | "cyy" => Physical::Damping,
        _ => return None,
    })
}

/// The coefficients of a bearing element that must be zero: cross-coupling and added mass.
const ZERO_COEFFICIENTS: [&str; 8] = ["kxy", "kyx", "cxy", "cyx", "mxx", "myy", "mxy", "myx"];

/// The rotor in ROSS file `path`, whose text is `text`, without unbalances; with
/// `replaced_bearings`, without its bearing elements of any kind (the problem file lists the
/// AMBs that replace them), which are then neither read nor checked.
pub(super) fn read(path: &Path, text: &str, replaced_bearings: bool) -> Result<FlexibleRotor> {
    let origin = path.display().to_string();
    let table: Table = text.parse().map_err(|e: toml::de::Error| Error::Parse {
        origin: origin.clone(),
        message: format!("not a ROSS rotor file (`Rotor.save`, TOML): {e}"),
    })?;
    let file = File { origin: &origin };
    let mut shafts: Vec<(usize, ShaftElement)> = Vec::new();
    let mut discs = Vec::new();
    let mut ambs = Vec::new();
    for (name, value) in &table {
        match (name.split_once('_'), value) {
            (_, _) if name == "ross_version" || name == "parameters" => {}
            (Some(("ShaftElement", _)), Value::Table(element)) => {
                shafts.push(file.shaft(name, element)?);
            }
            (Some(("DiskElement", _)), Value::Table(element)) => discs.push(Disc {
                node: file.node(name, element, "n")?,
                mass_kg: file.number(name, element, "m")?,
                diametral_inertia_kg_m2: file.number(name, element, "Id")?,
                polar_inertia_kg_m2: file.number(name, element, "Ip")?,
            }),
            (Some((class, _)), Value::Table(_))
                if replaced_bearings && BEARING_CLASSES.contains(&class) => {}
            (Some(("BearingElement", _)), Value::Table(element)) => {
                ambs.push(file.bearing(name, element)?);
            }
            _ => {
                return Err(Error::invalid(
                    origin,
                    name,
                    "(an element)",
                    "ShaftElement, DiskElement and BearingElement tables only (with AMBs of \
                     the problem's own, any of ROSS's bearing classes): the flexible rotor has \
                     no model of this element",
                ))
            }
        }
    }
    shafts.sort_by_key(|(n, _)| *n);
    for (i, (n, _)) in shafts.iter().enumerate() {
        if *n != i {
            return Err(Error::invalid(
                origin,
                "ShaftElement.n",
                n,
                format!("shaft elements numbered 0, 1, 2, ... one after the other (element {i} is missing or repeated)"),
            ));
        }
    }
    if shafts.is_empty() {
        return Err(Error::invalid(
            origin,
            "ShaftElement",
            "none",
            "at least one shaft element",
        ));
    }
    let rotor = FlexibleRotor {
        elements: shafts.into_iter().map(|(_, e)| e).collect(),
        discs,
        ambs,
        unbalances: Vec::new(),
    };
    let last = rotor.node_count() - 1;
    for node in rotor
        .discs
        .iter()
        .map(|d| d.node)
        .chain(rotor.ambs.iter().map(|a| a.node))
    {
        if node > last {
            return Err(Error::invalid(
                origin,
                "n",
                node,
                format!("a disc's or bearing's node on the shaft, 0 to {last}"),
            ));
        }
    }
    Ok(rotor)
}

struct File<'a> {
    origin: &'a str,
}

impl File<'_> {
    fn error(
        &self,
        element: &str,
        key: &str,
        value: impl std::fmt::Display,
        allowed: &str,
    ) -> Error {
        Error::invalid(self.origin, format!("{element}.{key}"), value, allowed)
    }

    fn value<'t>(&self, element: &str, table: &'t Table, key: &str) -> Result<&'t Value> {
        table
            .get(key)
            .ok_or_else(|| self.error(element, key, "missing", "a value: ROSS writes it"))
    }

    fn number(&self, element: &str, table: &Table, key: &str) -> Result<f64> {
        let value = match self.value(element, table, key)? {
            Value::Float(x) => *x,
            Value::Integer(i) => *i as f64,
            other => return Err(self.error(element, key, other, "a number")),
        };
        match physical(key) {
            Some(p) if p.holds(value) => Ok(value),
            Some(p) => Err(self.error(element, key, compact_number(value), &p.allowed())),
            None if value.is_finite() && value >= 0.0 => Ok(value),
            None => Err(self.error(element, key, value, "a finite number >= 0")),
        }
    }

    fn node(&self, element: &str, table: &Table, key: &str) -> Result<usize> {
        match self.value(element, table, key)? {
            Value::Integer(i) if *i >= 0 => Ok(*i as usize),
            other => Err(self.error(element, key, other, "a node number >= 0")),
        }
    }

    fn flag(&self, element: &str, table: &Table, key: &str) -> Result<bool> {
        match self.value(element, table, key)? {
            Value::Boolean(b) => Ok(*b),
            Value::Integer(i @ (0 | 1)) => Ok(*i == 1),
            other => Err(self.error(element, key, other, "true or false")),
        }
    }

    /// A key the flexible rotor does not model, which must be absent or zero.
    fn zero(&self, element: &str, table: &Table, key: &str, why: &str) -> Result<()> {
        match table.get(key) {
            None => Ok(()),
            Some(Value::Float(x)) if *x == 0.0 => Ok(()),
            Some(Value::Integer(0)) => Ok(()),
            Some(other) => Err(self.error(element, key, other, why)),
        }
    }

    fn shaft(&self, element: &str, table: &Table) -> Result<(usize, ShaftElement)> {
        let [idl, odl, idr, odr] =
            ["idl", "odl", "idr", "odr"].map(|key| self.number(element, table, key));
        let (idl, odl, idr, odr) = (idl?, odl?, idr?, odr?);
        if idl != idr || odl != odr {
            return Err(self.error(
                element,
                "idr",
                format!("idl {idl}, odl {odl}, idr {idr}, odr {odr}"),
                "a uniform element (idl = idr and odl = odr): tapered elements are not modelled; \
                 cut the taper into uniform elements",
            ));
        }
        if odl <= idl {
            return Err(self.error(element, "odl", odl, "an outer diameter above the inner one"));
        }
        for key in ["axial_force", "torque"] {
            self.zero(
                element,
                table,
                key,
                "0: axial load and torque are not modelled",
            )?;
        }
        for key in ["alpha", "beta"] {
            self.zero(
                element,
                table,
                key,
                "0: the shaft's proportional damping is not modelled",
            )?;
        }
        let shear = self.flag(element, table, "shear_effects")?;
        if shear {
            match table.get("shear_method_calc") {
                None => {}
                Some(Value::String(method)) if method == "cowper" => {}
                Some(other) => {
                    return Err(self.error(
                        element,
                        "shear_method_calc",
                        other,
                        "\"cowper\": Cowper's shear coefficient is the one modelled",
                    ))
                }
            }
        }
        let material = match self.value(element, table, "material")? {
            Value::Table(material) => material,
            other => return Err(self.error(element, "material", other, "a material table")),
        };
        let material_name = format!("{element}.material");
        let [e, g, rho] = ["E", "G_s", "rho"].map(|key| self.number(&material_name, material, key));
        let (e, g, rho) = (e?, g?, rho?);
        let length = self.number(element, table, "L")?;
        Ok((
            self.node(element, table, "n")?,
            ShaftElement {
                length_m: length,
                outer_diameter_m: odl,
                inner_diameter_m: idl,
                youngs_modulus_pa: e,
                shear_modulus_pa: g,
                density_kg_per_m3: rho,
                effects: BeamEffects {
                    shear,
                    rotary_inertia: self.flag(element, table, "rotary_inertia")?,
                    gyroscopic: self.flag(element, table, "gyroscopic")?,
                },
            },
        ))
    }

    /// A coefficient of a bearing element: the only entry of its array (a scalar is taken as
    /// it is); more entries are a frequency-dependent bearing.
    fn coefficient(&self, element: &str, table: &Table, key: &str) -> Result<f64> {
        match table.get(key) {
            None => Ok(0.0),
            Some(Value::Array(entries)) if entries.len() == 1 => {
                let mut one = Table::new();
                one.insert(key.to_string(), entries[0].clone());
                self.number(element, &one, key)
            }
            Some(Value::Array(entries)) => Err(self.error(
                element,
                key,
                format!("{} entries", entries.len()),
                "one entry: coefficients that depend on frequency are not modelled",
            )),
            Some(_) => self.number(element, table, key),
        }
    }

    fn bearing(&self, element: &str, table: &Table) -> Result<NodeAmb> {
        for key in ZERO_COEFFICIENTS {
            if self.coefficient(element, table, key)? != 0.0 {
                return Err(self.error(
                    element,
                    key,
                    self.coefficient(element, table, key)?,
                    "0: cross-coupled and added-mass bearing coefficients are not modelled",
                ));
            }
        }
        if let Some(frequency) = table.get("frequency") {
            if matches!(frequency, Value::Array(a) if a.len() > 1) {
                return Err(self.error(
                    element,
                    "frequency",
                    frequency,
                    "one frequency: coefficients that depend on frequency are not modelled",
                ));
            }
        }
        if let Some(link) = table.get("n_link") {
            return Err(self.error(
                element,
                "n_link",
                link,
                "absent: bearings on a support structure are not modelled",
            ));
        }
        Ok(NodeAmb {
            node: self.node(element, table, "n")?,
            stiffness_xx_n_per_m: self.coefficient(element, table, "kxx")?,
            stiffness_yy_n_per_m: self.coefficient(element, table, "kyy")?,
            damping_xx_n_s_per_m: self.coefficient(element, table, "cxx")?,
            damping_yy_n_s_per_m: self.coefficient(element, table, "cyy")?,
        })
    }
}
