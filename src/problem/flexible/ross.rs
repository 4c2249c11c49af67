//! A rotor saved by ROSS (`ross.Rotor.save`, ROSS's own TOML): its shaft elements (those
//! sharing a number laid over one another), discs, bearing elements and seals, the bearings
//! read as AMBs. What the flexible rotor does not model is refused with the file, the element
//! and the key: tapered, axially loaded or internally damped elements, bearings and seals
//! with added mass or on a support structure, and any other element kind (point masses, ...).

use std::path::Path;

use toml::{Table, Value};

use super::rotor::{
    BeamEffects, Disc, FlexibleRotor, LinearSupport, NodeAmb, ShaftElement, StackedElement,
};
use super::Physical;
use crate::problem::compact_number;
use crate::{Error, Result};

/// ROSS's bearing classes (`ross.bearing_seal_element`, `ross.bearings`), saved as
/// `{class}_{tag}`: every one is left out when the problem lists AMBs of its own. Seals are
/// not bearings: they stay, and act in the drop too.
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

/// A 2x2 coefficient `[xx, xy, yx, yy]` of ROSS's frame in rotordrop's. ROSS's gravity acts
/// along its `-y` and rotordrop's along `X`, so ROSS's `(x, y)` is rotordrop's `(Y, -X)`
/// (`X = -y`, `Y = x`: the same right-handed frame about the shaft, the spin's sense kept),
/// and `K` becomes `R K R^T` with `R = [0 -1; 1 0]`: `[yy, -yx, -xy, xx]`.
fn in_our_frame([xx, xy, yx, yy]: [Vec<f64>; 4]) -> [Vec<f64>; 4] {
    let minus = |v: Vec<f64>| v.into_iter().map(|c| -c).collect();
    [yy, minus(yx), minus(xy), xx]
}

/// `support` as an AMB without cross-coupling, if its coefficients are constant and
/// uncoupled: what the flexible rotor's own `[[flexible.amb]]` is.
fn constant_uncoupled(support: &LinearSupport) -> Option<NodeAmb> {
    let [kxx, kxy, kyx, kyy] = &support.stiffness_n_per_m;
    let [cxx, cxy, cyx, cyy] = &support.damping_n_s_per_m;
    let coupled = [kxy, kyx, cxy, cyx].iter().any(|c| c[0] != 0.0);
    if support.frequency_rad_per_s.len() > 1 || coupled {
        return None;
    }
    Some(NodeAmb {
        node: support.node,
        stiffness_xx_n_per_m: kxx[0],
        stiffness_yy_n_per_m: kyy[0],
        damping_xx_n_s_per_m: cxx[0],
        damping_yy_n_s_per_m: cyy[0],
    })
}

/// The range of ROSS's key `key` of a shaft, disc, material or bearing element, where the
/// flexible rotor reads it as a physical quantity.
fn physical(key: &str) -> Option<Physical> {
    Some(match key {
        "L" => Physical::Length,
        "odl" | "odr" => Physical::Diameter,
        "idl" | "idr" => Physical::Bore,
        "E" | "G_s" => Physical::LayerModulus,
        "rho" => Physical::Density,
        "m" => Physical::Mass,
        "Id" | "Ip" => Physical::Inertia,
        "kxx" | "kyy" => Physical::Stiffness,
        "cxx" | "cyy" => Physical::Damping,
        _ => return None,
    })
}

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
    let mut shafts: Vec<(usize, &str, ShaftElement)> = Vec::new();
    let mut discs = Vec::new();
    let mut ambs = Vec::new();
    let mut coupled_ambs = Vec::new();
    let mut seals = Vec::new();
    for (name, value) in &table {
        match (name.split_once('_'), value) {
            (_, _) if name == "ross_version" || name == "parameters" => {}
            (Some(("ShaftElement", _)), Value::Table(element)) => {
                let (n, shaft) = file.shaft(name, element)?;
                shafts.push((n, name, shaft));
            }
            (Some(("DiskElement", _)), Value::Table(element)) => discs.push(Disc {
                node: file.node(name, element, "n")?,
                mass_kg: file.number(name, element, "m")?,
                diametral_inertia_kg_m2: file.number(name, element, "Id")?,
                polar_inertia_kg_m2: file.number(name, element, "Ip")?,
            }),
            (Some(("SealElement", _)), Value::Table(element)) => {
                seals.push(file.support(name, element, "seal")?);
            }
            (Some((class, _)), Value::Table(_))
                if replaced_bearings && BEARING_CLASSES.contains(&class) => {}
            (Some(("BearingElement", _)), Value::Table(element)) => {
                let support = file.support(name, element, "bearing")?;
                match constant_uncoupled(&support) {
                    Some(amb) => ambs.push(amb),
                    None => coupled_ambs.push(support),
                }
            }
            _ => {
                return Err(Error::invalid(
                    origin,
                    name,
                    "(an element)",
                    "ShaftElement, DiskElement, BearingElement and SealElement tables only \
                     (with AMBs of the problem's own, any of ROSS's bearing classes): the \
                     flexible rotor has no model of this element",
                ))
            }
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
    let (elements, stacked) = file.stack(shafts)?;
    let rotor = FlexibleRotor {
        elements,
        stacked,
        discs,
        ambs,
        unbalances: Vec::new(),
        coupled_ambs,
        seals,
    };
    let last = rotor.node_count() - 1;
    for node in rotor
        .discs
        .iter()
        .map(|d| d.node)
        .chain(rotor.ambs.iter().map(|a| a.node))
        .chain(rotor.coupled_ambs.iter().map(|a| a.node))
        .chain(rotor.seals.iter().map(|s| s.node))
    {
        if node > last {
            return Err(Error::invalid(
                origin,
                "n",
                node,
                format!("a disc's, bearing's or seal's node on the shaft, 0 to {last}"),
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

    /// The shaft elements `(n, name, element)` at their positions: at each number the
    /// stiffest in bending carries the stress, the others lie over it. Numbers run 0, 1, 2,
    /// ... without a gap; elements that share one share its length.
    fn stack(
        &self,
        mut shafts: Vec<(usize, &str, ShaftElement)>,
    ) -> Result<(Vec<ShaftElement>, Vec<StackedElement>)> {
        shafts.sort_by_key(|(n, _, _)| *n);
        let mut elements: Vec<(&str, ShaftElement)> = Vec::new();
        let mut stacked = Vec::new();
        for (n, name, shaft) in shafts {
            let bending = |e: &ShaftElement| e.youngs_modulus_pa * e.second_moment_m4();
            let count = elements.len();
            match elements.get_mut(n) {
                Some((first_name, first)) => {
                    if shaft.length_m != first.length_m {
                        return Err(self.error(
                            name,
                            "L",
                            shaft.length_m,
                            &format!(
                                "{} (m), the length of `{first_name}`: elements that share \
                                 number {n} lie over one another",
                                first.length_m
                            ),
                        ));
                    }
                    let element = if bending(&shaft) > bending(first) {
                        *first_name = name;
                        std::mem::replace(first, shaft)
                    } else {
                        shaft
                    };
                    stacked.push(StackedElement {
                        position: n,
                        element,
                    });
                }
                None if n == count => elements.push((name, shaft)),
                None => {
                    return Err(self.error(
                        name,
                        "n",
                        n,
                        &format!(
                            "shaft elements numbered 0, 1, 2, ... without a gap (no element \
                             has number {count})"
                        ),
                    ))
                }
            }
        }
        // An element laid over another may be a mass without stiffness (ROSS models a hub so,
        // at a modulus of 1 psi); the one carrying the stress must be a shaft.
        for (name, element) in &elements {
            let material = format!("{name}.material");
            for (key, value) in [
                ("E", element.youngs_modulus_pa),
                ("G_s", element.shear_modulus_pa),
            ] {
                if !Physical::Modulus.holds(value) {
                    return Err(self.error(
                        &material,
                        key,
                        compact_number(value),
                        &format!(
                            "{}; only an element laid over a stiffer one at the same number may \
                             be softer",
                            Physical::Modulus.allowed()
                        ),
                    ));
                }
            }
        }
        Ok((elements.into_iter().map(|(_, e)| e).collect(), stacked))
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

    /// A bearing or seal (`kind`): its coefficients at each of its frequencies (ROSS's spin
    /// speeds, rad/s), a scalar standing for the same value at every one.
    fn support(&self, element: &str, table: &Table, kind: &str) -> Result<LinearSupport> {
        let frequency = match table.get("frequency") {
            None => vec![0.0],
            Some(Value::Array(entries)) => entries
                .iter()
                .map(|entry| self.entry(element, "frequency", entry))
                .collect::<Result<Vec<f64>>>()?,
            Some(scalar) => vec![self.entry(element, "frequency", scalar)?],
        };
        let increasing = frequency.windows(2).all(|w| w[0] < w[1]);
        if frequency.is_empty() || !increasing || frequency.iter().any(|f| *f < 0.0) {
            return Err(self.error(
                element,
                "frequency",
                format!("{frequency:?}"),
                "spin speeds (rad/s) >= 0, strictly increasing, at least one",
            ));
        }
        let count = frequency.len();
        let values = |key: &str, bound: f64, unit: &str| -> Result<Vec<f64>> {
            let values = match table.get(key) {
                None => vec![0.0; count],
                Some(Value::Array(entries)) if entries.len() == count => entries
                    .iter()
                    .map(|entry| self.entry(element, key, entry))
                    .collect::<Result<Vec<f64>>>()?,
                Some(Value::Array(entries)) if entries.len() == 1 => {
                    vec![self.entry(element, key, &entries[0])?; count]
                }
                Some(Value::Array(entries)) => {
                    return Err(self.error(
                        element,
                        key,
                        format!("{} entries", entries.len()),
                        &format!("one entry per frequency ({count}), or one for all"),
                    ))
                }
                Some(scalar) => vec![self.entry(element, key, scalar)?; count],
            };
            match values.iter().find(|v| v.abs() > bound) {
                Some(v) => Err(self.error(
                    element,
                    key,
                    compact_number(*v),
                    &format!(
                        "a finite number in [-{0}, {0}] ({unit})",
                        compact_number(bound)
                    ),
                )),
                None => Ok(values),
            }
        };
        for key in ["mxx", "mxy", "myx", "myy"] {
            let masses = values(key, f64::INFINITY, "kg")?;
            if masses.iter().any(|m| *m != 0.0) {
                return Err(self.error(
                    element,
                    key,
                    format!("{masses:?}"),
                    &format!("0: a {kind}'s added mass is not modelled"),
                ));
            }
        }
        if let Some(link) = table.get("n_link") {
            return Err(self.error(
                element,
                "n_link",
                link,
                &format!("absent: {kind}s on a support structure are not modelled"),
            ));
        }
        for key in ["kxx", "cxx"] {
            if !table.contains_key(key) {
                return Err(self.error(element, key, "missing", "a value: ROSS writes it"));
            }
        }
        let [k_bound, c_bound] = [Physical::Stiffness, Physical::Damping].map(|p| p.bounds().1);
        let read = |keys: [&str; 4], bound: f64, unit: &str| -> Result<[Vec<f64>; 4]> {
            let [xx, xy, yx, yy] = keys.map(|key| values(key, bound, unit));
            let xx = xx?;
            // ROSS's own default: the y coefficient is the x one unless given.
            let yy = if table.contains_key(keys[3]) {
                yy?
            } else {
                xx.clone()
            };
            for (direct, key) in [(&xx, keys[0]), (&yy, keys[3])] {
                if let Some(v) = direct.iter().find(|v| **v < 0.0 && kind == "bearing") {
                    return Err(self.error(
                        element,
                        key,
                        compact_number(*v),
                        "a value >= 0: a bearing read as an AMB pushes the shaft back and \
                         damps it in each direction",
                    ));
                }
            }
            Ok(in_our_frame([xx, xy?, yx?, yy]))
        };
        Ok(LinearSupport {
            node: self.node(element, table, "n")?,
            frequency_rad_per_s: frequency,
            stiffness_n_per_m: read(["kxx", "kxy", "kyx", "kyy"], k_bound, "N/m")?,
            damping_n_s_per_m: read(["cxx", "cxy", "cyx", "cyy"], c_bound, "N s/m")?,
        })
    }

    /// One entry of a coefficient or frequency array: a finite number.
    fn entry(&self, element: &str, key: &str, entry: &Value) -> Result<f64> {
        match entry {
            Value::Float(x) if x.is_finite() => Ok(*x),
            Value::Integer(i) => Ok(*i as f64),
            other => Err(self.error(element, key, other, "finite numbers")),
        }
    }
}
