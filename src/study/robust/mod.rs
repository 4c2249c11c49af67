//! Robust evaluation: a design judged over its tolerance box (`tolerance`) and the continuous
//! scenario ranges (`range`: their spacing rule, coarse samples and golden-section
//! refinement), or over an active set of those cases, through the drop cache (`cases`).

pub(super) mod cases;
pub(super) mod range;
pub(super) mod tolerance;
