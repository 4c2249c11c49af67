//! The report's sections, one file per section, each laid out from the results the study
//! gathered; `maps` holds the sweep maps several sections show.

pub(super) mod bearing;
pub(super) mod campbell;
pub(super) mod collision;
pub(super) mod convergence;
pub(super) mod maps;
pub(super) mod optimisation;
pub(super) mod orbit;
pub(super) mod paper;
pub(super) mod provenance;
pub(super) mod recommendation;
pub(super) mod robustness;
pub(super) mod sensitivity;
pub(super) mod time;
pub(super) mod uncertainty;
pub(super) mod window;
