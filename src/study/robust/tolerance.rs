//! Manufacturing tolerance: the box of designs a built design may really be, given
//! `tolerance = 0.2` (±20 %) on its `[[design.variable]]`s, and the points of it every drop
//! is run at.

use serde::{Deserialize, Serialize};

use crate::problem::compact_number;

/// Which points of a tolerance box a design is evaluated at (`design.tolerance_points`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoxPoints {
    /// The centre and the `2^n` corners: the extremes of every combination of the
    /// toleranced values.
    #[default]
    Corners,
    /// The `3^n` grid of low, nominal and high values of each toleranced variable, for a
    /// response that may peak inside the box rather than at a corner.
    Grid,
}

/// Most toleranced variables a box may have: 3^8 = 6561 grid points per design, already
/// thousands of drops per scenario.
pub const MAX_TOLERANCED: usize = 8;

/// The points of the tolerance box of `design` (values by key), the centre first: each
/// variable with a relative tolerance `t` takes `v (1 - t)` and `v (1 + t)` (and `v` itself on
/// the grid), the others their value.
pub fn box_points(
    design: &[(String, f64)],
    tolerances: &[Option<f64>],
    points: BoxPoints,
) -> Vec<Vec<(String, f64)>> {
    let levels: Vec<Vec<f64>> = design
        .iter()
        .zip(tolerances)
        .map(|((_, v), t)| match (t, points) {
            (Some(t), BoxPoints::Corners) => vec![v * (1.0 - t), v * (1.0 + t)],
            (Some(t), BoxPoints::Grid) => vec![v * (1.0 - t), *v, v * (1.0 + t)],
            (None, _) => vec![*v],
        })
        .collect();
    let combos = levels.iter().fold(vec![Vec::new()], |acc, values| {
        acc.iter()
            .flat_map(|prefix: &Vec<f64>| {
                values.iter().map(move |v| {
                    let mut next = prefix.clone();
                    next.push(*v);
                    next
                })
            })
            .collect::<Vec<_>>()
    });
    let centre: Vec<f64> = design.iter().map(|(_, v)| *v).collect();
    let at = |values: &[f64]| -> Vec<(String, f64)> {
        design
            .iter()
            .zip(values)
            .map(|((k, _), v)| (k.clone(), *v))
            .collect()
    };
    std::iter::once(at(&centre))
        .chain(
            combos
                .iter()
                .filter(|c| **c != centre)
                .map(|c| at(c.as_slice())),
        )
        .collect()
}

/// How a box point differs from its design, for labels: `centre`, or `key=value ...` of the
/// values moved.
pub fn point_text(design: &[(String, f64)], point: &[(String, f64)]) -> String {
    let moved: Vec<String> = design
        .iter()
        .zip(point)
        .filter(|((_, v), (_, p))| v != p)
        .map(|(_, (k, p))| format!("{k}={}", compact_number(*p)))
        .collect();
    if moved.is_empty() {
        "centre".to_string()
    } else {
        moved.join(" ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objective::ObjectiveValue;
    use crate::study::{aggregate, Aggregate};
    use std::collections::BTreeMap;

    fn design() -> Vec<(String, f64)> {
        vec![("k".into(), 1.0e6), ("c".into(), 2000.0), ("m".into(), 5.0)]
    }

    #[test]
    fn the_corners_box_is_the_centre_then_every_corner() {
        let points = box_points(&design(), &[Some(0.2), Some(0.1), None], BoxPoints::Corners);
        assert_eq!(points.len(), 5);
        assert_eq!(points[0], design());
        let ks: Vec<f64> = points.iter().map(|p| p[0].1).collect();
        let cs: Vec<f64> = points.iter().map(|p| p[1].1).collect();
        assert_eq!(ks, vec![1.0e6, 0.8e6, 0.8e6, 1.2e6, 1.2e6]);
        assert_eq!(cs, vec![2000.0, 1800.0, 2200.0, 1800.0, 2200.0]);
        assert!(points.iter().all(|p| p[2].1 == 5.0));
        assert_eq!(point_text(&design(), &points[0]), "centre");
        assert_eq!(point_text(&design(), &points[1]), "k=800000 c=1800");
    }

    #[test]
    fn the_grid_box_has_three_levels_of_each_toleranced_variable() {
        let points = box_points(&design(), &[Some(0.2), Some(0.1), None], BoxPoints::Grid);
        assert_eq!(points.len(), 9);
        assert_eq!(points[0], design());
        let mut distinct = points.clone();
        distinct.dedup();
        assert_eq!(distinct.len(), 9);
    }

    #[test]
    fn no_tolerance_leaves_the_design_alone() {
        let points = box_points(&design(), &[None, None, None], BoxPoints::Corners);
        assert_eq!(points, vec![design()]);
    }

    fn value(objective: f64, collision: f64, feasible: bool) -> ObjectiveValue {
        ObjectiveValue {
            objective,
            components: BTreeMap::from([("force".to_string(), objective)]),
            constraints: BTreeMap::from([("collision".to_string(), collision)]),
            feasible,
        }
    }

    #[test]
    fn a_box_is_feasible_only_if_every_point_is_and_scores_its_worst() {
        // Five box points under two scenarios; one corner under one scenario breaks the
        // collision margin.
        let mut values: Vec<ObjectiveValue> = (0..10)
            .map(|i| value(0.1 + 0.01 * i as f64, 0.3 - 0.01 * i as f64, true))
            .collect();
        let all_hold = aggregate(Aggregate::Worst, &[], &values);
        assert!(all_hold.feasible);
        assert!((all_hold.objective - 0.19).abs() < 1e-12);
        assert!((all_hold.constraints["collision"] - 0.21).abs() < 1e-12);
        values[3] = value(0.12, 0.05, false);
        let one_fails = aggregate(Aggregate::Worst, &[], &values);
        assert!(!one_fails.feasible);
        assert!((one_fails.constraints["collision"] - 0.05).abs() < 1e-12);
    }
}
