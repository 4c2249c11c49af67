//! The design window: along each design variable through a design, with the others held, how
//! far the design can move before a requirement fails, found by a scan outward from the design
//! and located by bisection.

use rayon::prelude::*;

use crate::study::design::Variable;

/// Points of the scan along a variable's whole design range (in its scale): an edge is the
/// first of them outward from the design that fails. A bisection from the design straight to
/// the bound jumps over a failing band that lies between holding points (on the bundled
/// problem a band of backward whirl at K_f 1e7 N/m, between a design at 9.5e5 N/m and a bound
/// that holds); one narrower than the scan's spacing can still lie between two of its points.
pub const SCAN_POINTS: usize = 64;

/// Bisection steps between the last scan point that holds and the first that fails (each
/// halves the bracket: 2 steps pin an edge to 1/256 of the design range).
pub const EDGE_STEPS: usize = 2;

/// One variable's window along its line through the design.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowEdge {
    /// The design variable's key.
    pub key: String,
    /// Its value at the design.
    pub value: f64,
    /// The lower edge, or `None` when the requirements hold at every scan point down to the
    /// design bound.
    pub low: Option<f64>,
    /// The upper edge, or `None` when the requirements hold at every scan point up to the
    /// design bound.
    pub high: Option<f64>,
    /// The variable's lower design bound.
    pub min: f64,
    /// The variable's upper design bound.
    pub max: f64,
}

/// The window of each of `variables` through `design` (values by key, in the variables'
/// order), `holds` telling whether a design meets every requirement.
///
/// Each edge is the last point found to hold before the first scan point that fails, so the
/// window never claims a failing design among the points it checked.
pub fn design_window(
    variables: &[Variable],
    design: &[(String, f64)],
    holds: impl Fn(&[(String, f64)]) -> bool + Sync,
) -> Vec<WindowEdge> {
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
            let spacing = 1.0 / SCAN_POINTS as f64;
            let edge = |bound: f64| -> Option<f64> {
                // The scan's points strictly beyond the design, outward, ending at the bound;
                // they run side by side, and the first that fails is taken whichever finishes
                // first.
                let steps = ((bound - u0).abs() / spacing).ceil() as usize;
                let points: Vec<f64> = (1..=steps)
                    .map(|i| {
                        let u = u0 + (bound - u0) * i as f64 / steps as f64;
                        if i == steps {
                            bound
                        } else {
                            u
                        }
                    })
                    .collect();
                let held: Vec<bool> = points.par_iter().map(|&u| holds(&at(u))).collect();
                let first_failing = held.iter().position(|h| !h)?;
                let (mut inside, mut outside) = match first_failing {
                    0 => (u0, points[0]),
                    i => (points[i - 1], points[i]),
                };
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
        let step = 10.0 / SCAN_POINTS as f64 / 2f64.powi(EDGE_STEPS as i32);
        let (low, high) = (window[0].low.unwrap(), window[0].high.unwrap());
        assert!(low >= 2.0 && low - 2.0 <= step, "{low}");
        assert!(high <= 7.0 && 7.0 - high <= step, "{high}");
        assert_eq!((window[1].low, window[1].high), (None, None));
        assert_eq!((window[1].min, window[1].max), (1e4, 1e8));
        assert_eq!(window[0].value, 4.0);
    }

    #[test]
    fn a_failing_band_between_the_design_and_a_holding_bound_ends_the_window() {
        // Requirements hold for 2 <= a <= 10 but not in 6.5 < a < 7 (a band of backward
        // whirl, say): the bound holds, and so does every bisection point from 4 towards it.
        let vars = [variable("a", 0.0, 10.0, Scale::Linear)];
        let design = [("a".to_string(), 4.0)];
        let holds = |d: &[(String, f64)]| {
            let a = d[0].1;
            (2.0..=10.0).contains(&a) && !(a > 6.5 && a < 7.0)
        };
        let window = design_window(&vars, &design, holds);
        let high = window[0].high.expect("the band is an edge");
        let step = 10.0 / SCAN_POINTS as f64 / 2f64.powi(EDGE_STEPS as i32);
        assert!(high <= 6.5 && 6.5 - high <= step, "{high}");
    }
}
