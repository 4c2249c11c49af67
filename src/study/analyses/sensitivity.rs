//! Sensitivity of a design: the worst-case peak force and the requirements when each design
//! variable moves by a fixed fraction, the others held.

use rayon::prelude::*;

/// Relative change of each design variable.
pub const SENSITIVITY_STEP: f64 = 0.2;

/// What one probe of a design found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Probe {
    /// Worst-case peak catcher-bearing contact force over the scenarios (N).
    pub peak_n: f64,
    /// Every requirement holds at every scenario.
    pub feasible: bool,
}

/// One variable moved down and up by [`SENSITIVITY_STEP`].
#[derive(Debug, Clone, PartialEq)]
pub struct SensitivityRow {
    /// The design variable's key.
    pub key: String,
    /// Its value at the design.
    pub value: f64,
    /// The design with this variable lowered.
    pub down: Probe,
    /// The design with this variable raised.
    pub up: Probe,
}

impl SensitivityRow {
    /// Whether both moves still meet every requirement.
    pub fn holds(&self) -> bool {
        self.down.feasible && self.up.feasible
    }
}

/// A design's sensitivity table.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// The design itself.
    pub base: Probe,
    /// One row per design variable, in the design's order.
    pub rows: Vec<SensitivityRow>,
}

/// Probes `design` and each variable moved by ±[`SENSITIVITY_STEP`] with `probe`.
pub fn sensitivity(
    design: &[(String, f64)],
    probe: impl Fn(&[(String, f64)]) -> Probe + Sync,
) -> Sensitivity {
    // Every probe is a design of its own: they run side by side.
    let (base, rows) = rayon::join(
        || probe(design),
        || {
            design
                .par_iter()
                .map(|(key, value)| {
                    let at = |factor: f64| {
                        let moved: Vec<(String, f64)> = design
                            .iter()
                            .map(|(k, v)| (k.clone(), if k == key { v * factor } else { *v }))
                            .collect();
                        probe(&moved)
                    };
                    let (down, up) =
                        rayon::join(|| at(1.0 - SENSITIVITY_STEP), || at(1.0 + SENSITIVITY_STEP));
                    SensitivityRow {
                        key: key.clone(),
                        value: *value,
                        down,
                        up,
                    }
                })
                .collect()
        },
    );
    Sensitivity { base, rows }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_variable_moves_alone_by_the_step() {
        // Peak = a + 10 b; feasible while a stays below 1.1.
        let probe = |d: &[(String, f64)]| Probe {
            peak_n: d[0].1 + 10.0 * d[1].1,
            feasible: d[0].1 < 1.1,
        };
        let design = [("a".to_string(), 1.0), ("b".to_string(), 2.0)];
        let s = sensitivity(&design, probe);
        assert_eq!(s.base.peak_n, 21.0);
        let a = &s.rows[0];
        assert!((a.down.peak_n - 20.8).abs() < 1e-12 && (a.up.peak_n - 21.2).abs() < 1e-12);
        assert!(a.down.feasible && !a.up.feasible && !a.holds());
        let b = &s.rows[1];
        assert!((b.down.peak_n - 17.0).abs() < 1e-12 && (b.up.peak_n - 25.0).abs() < 1e-12);
        assert!(b.holds());
    }
}
