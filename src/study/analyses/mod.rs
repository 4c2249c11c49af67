//! The analyses of a study's results that a report shows: the design window (`window`), the
//! sensitivity to each design variable (`sensitivity`), the tolerance convergence check
//! (`convergence`), the sweep grid's checks (`grid`) and the nominal twin with its dense
//! speed curves (`robustness`), and a flexible rotor's Campbell diagram and mode shapes
//! (`campbell`).

pub(super) mod campbell;
pub(super) mod convergence;
pub(super) mod grid;
pub(super) mod planes;
pub(super) mod robustness;
pub(super) mod sensitivity;
pub(super) mod window;
