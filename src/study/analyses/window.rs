//! The design window: along each design variable through a design, with the others held, how
//! far the design can move before a requirement fails, located by bisection.

use rayon::prelude::*;

use crate::study::design::Variable;

/// Bisection steps when locating an edge of the design window (each halves the bracket:
/// 8 steps pin an edge to 0.4 % of the design range).
pub const EDGE_STEPS: usize = 8;

/// One variable's window along its line through the design.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowEdge {
    /// The design variable's key.
    pub key: String,
    /// Its value at the design.
    pub value: f64,
    /// The lower edge, or `None` when the requirements hold down to the design bound.
    pub low: Option<f64>,
    /// The upper edge, or `None` when the requirements hold up to the design bound.
    pub high: Option<f64>,
    /// The variable's lower design bound.
    pub min: f64,
    /// The variable's upper design bound.
    pub max: f64,
}

/// The window of each of `variables` through `design` (values by key, in the variables'
/// order), `holds` telling whether a design meets every requirement.
///
/// Each edge is the last point found to hold, so the window never claims a failing design.
pub fn design_window(
    variables: &[Variable],
    design: &[(String, f64)],
    holds: impl Fn(&[(String, f64)]) -> bool + Sync,
) -> Vec<WindowEdge> {
    // Each edge is a bisection of its own, one run after another: the edges run side by side.
    variables
        .par_iter()
        .zip(design)
        .map(|(var, (_, value))| {
            let at = |u: f64| {
                let mut d = design.to_vec();
                for slot in d.iter_mut().filter(|(k, _)| *k == var.key) {
                    slot.1 = var.from_unit(u);
                }
                d
            };
            let u0 = var.to_unit(*value).clamp(0.0, 1.0);
            let edge = |bound: f64| -> Option<f64> {
                if holds(&at(bound)) {
                    return None;
                }
                let (mut inside, mut outside) = (u0, bound);
                for _ in 0..EDGE_STEPS {
                    let mid = 0.5 * (inside + outside);
                    if holds(&at(mid)) {
                        inside = mid;
                    } else {
                        outside = mid;
                    }
                }
                Some(var.from_unit(inside))
            };
            let (low, high) = rayon::join(|| edge(0.0), || edge(1.0));
            WindowEdge {
                key: var.key.clone(),
                value: *value,
                low,
                high,
                min: var.min,
                max: var.max,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Scale;

    fn variable(key: &str, min: f64, max: f64, scale: Scale) -> Variable {
        Variable {
            key: key.into(),
            min,
            max,
            scale: Some(scale),
            tolerance: None,
        }
    }

    #[test]
    fn edges_are_found_inside_the_true_window_within_the_bisection_step() {
        // Requirements hold for 2 <= a <= 7 (whatever b is), and for every b in its range.
        let vars = [
            variable("a", 0.0, 10.0, Scale::Linear),
            variable("b", 1e4, 1e8, Scale::Log),
        ];
        let design = [("a".to_string(), 4.0), ("b".to_string(), 1e6)];
        let holds = |d: &[(String, f64)]| (2.0..=7.0).contains(&d[0].1);
        let window = design_window(&vars, &design, holds);
        let step = 10.0 / 2f64.powi(EDGE_STEPS as i32);
        let (low, high) = (window[0].low.unwrap(), window[0].high.unwrap());
        assert!(low >= 2.0 && low - 2.0 <= step, "{low}");
        assert!(high <= 7.0 && 7.0 - high <= step, "{high}");
        assert_eq!((window[1].low, window[1].high), (None, None));
        assert_eq!((window[1].min, window[1].max), (1e4, 1e8));
        assert_eq!(window[0].value, 4.0);
    }
}
