//! The paper's recommended design window, written once for the report's text, tables and maps.

/// The buffer keys the paper's window is stated in.
pub use crate::problem::keys::{BUFFER_DAMPING as DAMPING_KEY, BUFFER_STIFFNESS as STIFFNESS_KEY};

/// A rectangle of buffer designs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BufferWindow {
    /// Stiffness bounds `[low, high]` (N/m).
    pub stiffness_n_per_m: [f64; 2],
    /// Damping bounds `[low, high]` (N s/m).
    pub damping_n_s_per_m: [f64; 2],
}

/// The paper's recommended window: K_f 7×10⁵ to 5×10⁶ N/m, C_f 2000 to 8000 N s/m.
pub const PAPER_WINDOW: BufferWindow = BufferWindow {
    stiffness_n_per_m: [7e5, 5e6],
    damping_n_s_per_m: [2000.0, 8000.0],
};

impl BufferWindow {
    /// Whether the design of stiffness `k` (N/m) and damping `c` (N s/m) lies inside.
    pub fn contains(&self, k: f64, c: f64) -> bool {
        let [k0, k1] = self.stiffness_n_per_m;
        let [c0, c1] = self.damping_n_s_per_m;
        (k0..=k1).contains(&k) && (c0..=c1).contains(&c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_window_includes_its_edges_only() {
        assert!(PAPER_WINDOW.contains(7e5, 8000.0));
        assert!(!PAPER_WINDOW.contains(6.9e5, 4000.0));
        assert!(!PAPER_WINDOW.contains(1e6, 8001.0));
    }
}
