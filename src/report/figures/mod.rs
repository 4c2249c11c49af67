//! The figures: one file per figure kind (`map`, `orbit`, `time`, `convergence`), each a data
//! struct and its `render_*` function, on the scaffolding every chart shares (`chart`: title,
//! mesh, layout sizes, paths; `draw`: axes, ticks, numbers, legend; `colour`).

pub(super) mod chart;
pub(super) mod colour;
pub(super) mod convergence;
pub(super) mod draw;
pub(super) mod map;
pub(super) mod orbit;
pub(super) mod time;
