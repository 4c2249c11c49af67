//! The `[design]` section: the variables an optimisation searches and their scales.

use serde::Deserialize;

use super::robust::tolerance::BoxPoints;
use crate::sweep::Scale;

/// One design variable: a numeric problem key searched between bounds.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variable {
    /// The problem key, e.g. `buffer.stiffness_n_per_m`.
    pub key: String,
    /// Lower bound, in the key's unit.
    pub min: f64,
    /// Upper bound, in the key's unit.
    pub max: f64,
    /// Search scale; default log for keys ending in `stiffness_n_per_m`, linear otherwise.
    pub scale: Option<Scale>,
    /// Manufacturing tolerance, relative (0.2 is ±20 %): the design is evaluated over its
    /// tolerance box, each point of it under every scenario. Absent: built exactly.
    pub tolerance: Option<f64>,
}

impl Variable {
    /// The scale the search uses.
    pub fn scale(&self) -> Scale {
        self.scale
            .unwrap_or(if self.key.ends_with("stiffness_n_per_m") {
                Scale::Log
            } else {
                Scale::Linear
            })
    }

    /// The value at unit coordinate `u` in [0, 1].
    pub fn from_unit(&self, u: f64) -> f64 {
        match self.scale() {
            Scale::Linear => self.min + (self.max - self.min) * u,
            Scale::Log => 10f64.powf(self.min.log10() + (self.max.log10() - self.min.log10()) * u),
        }
    }

    /// The unit coordinate of `value`.
    pub fn to_unit(&self, value: f64) -> f64 {
        match self.scale() {
            Scale::Linear => (value - self.min) / (self.max - self.min),
            Scale::Log => {
                (value.log10() - self.min.log10()) / (self.max.log10() - self.min.log10())
            }
        }
    }
}

/// The `[design]` section.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpace {
    /// The variables, in the order of the optimiser's coordinates.
    #[serde(default)]
    pub variable: Vec<Variable>,
    /// Which points of the tolerance box are evaluated (default its centre and corners).
    #[serde(default)]
    pub tolerance_points: BoxPoints,
}

impl DesignSpace {
    /// The variables' keys, in the order of the optimiser's coordinates.
    pub fn keys(&self) -> Vec<String> {
        self.variable.iter().map(|v| v.key.clone()).collect()
    }

    /// The design values at unit coordinates `u`, by key.
    pub fn point(&self, u: &[f64]) -> Vec<(String, f64)> {
        self.variable
            .iter()
            .zip(u)
            .map(|(v, &u)| (v.key.clone(), v.from_unit(u)))
            .collect()
    }

    /// The values of `design` (by key) in the order of the variables.
    pub fn values_of(
        &self,
        design: &std::collections::BTreeMap<String, f64>,
    ) -> Vec<(String, f64)> {
        self.variable
            .iter()
            .map(|v| (v.key.clone(), design[&v.key]))
            .collect()
    }

    /// Each variable's tolerance, in order.
    pub fn tolerances(&self) -> Vec<Option<f64>> {
        self.variable.iter().map(|v| v.tolerance).collect()
    }

    /// Whether any variable has a tolerance.
    pub fn toleranced(&self) -> bool {
        self.variable.iter().any(|v| v.tolerance.is_some())
    }
}
