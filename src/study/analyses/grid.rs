//! A two-axis sweep read as grids, one per scenario, and the best (and the robust best) grid
//! design among those that meet every requirement.

use std::collections::BTreeMap;

use crate::metrics::WarningKind;
use crate::problem::Scenario;
use crate::study::records::SweepRow;
use crate::study::sweep::SweepRecord;
use crate::sweep::{Axis, SweepSpec};

/// The rows of a two-axis sweep by grid cell: `[row][column]` for the second axis's point
/// `row` and the first axis's point `column`, per scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepGrid {
    /// The first axis (columns).
    pub x: Axis,
    /// The second axis (rows).
    pub y: Axis,
    /// The first axis's points.
    pub xs: Vec<f64>,
    /// The second axis's points.
    pub ys: Vec<f64>,
    /// Scenario label -> the row of each cell, `None` where the file has none.
    cells: BTreeMap<String, Vec<Vec<Option<SweepRow>>>>,
}

/// A design of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridPoint {
    /// Its worst objective over the scenarios.
    pub objective: f64,
    /// Its value on the first axis.
    pub x: f64,
    /// Its value on the second axis.
    pub y: f64,
}

impl SweepGrid {
    /// The grid of `records` over `spec`'s two axes; `None` unless the sweep has exactly two.
    /// Rows of other scenarios or off the grid are left out.
    pub fn new(
        spec: &SweepSpec,
        scenarios: &[Scenario],
        records: &[SweepRecord],
    ) -> Option<SweepGrid> {
        let [x, y] = spec.axis.as_slice() else {
            return None;
        };
        let (xs, ys) = (x.values(), y.values());
        let mut cells: BTreeMap<String, Vec<Vec<Option<SweepRow>>>> = scenarios
            .iter()
            .map(|s| (s.label.clone(), vec![vec![None; xs.len()]; ys.len()]))
            .collect();
        let position =
            |values: &[f64], v: f64| values.iter().position(|x| x.to_bits() == v.to_bits());
        for record in records {
            let (Some(i), Some(j), Some(grid)) = (
                position(&xs, record.values[0]),
                position(&ys, record.values[1]),
                cells.get_mut(&record.scenario),
            ) else {
                continue;
            };
            grid[j][i] = Some(record.row.clone());
        }
        Some(SweepGrid {
            x: x.clone(),
            y: y.clone(),
            xs,
            ys,
            cells,
        })
    }

    /// One quantity over the grid of `scenario`, NaN where there is no value.
    pub fn values(&self, scenario: &str, quantity: fn(&SweepRow) -> Option<f64>) -> Vec<Vec<f64>> {
        self.map(scenario, |row| row.and_then(quantity).unwrap_or(f64::NAN))
    }

    /// Which cells of `scenario` meet every requirement (a missing row does not).
    pub fn feasible(&self, scenario: &str) -> Vec<Vec<bool>> {
        self.map(scenario, |row| row.is_some_and(|r| r.feasible))
    }

    fn map<T: Clone>(&self, scenario: &str, f: impl Fn(Option<&SweepRow>) -> T) -> Vec<Vec<T>> {
        match self.cells.get(scenario) {
            Some(grid) => grid
                .iter()
                .map(|row| row.iter().map(|c| f(c.as_ref())).collect())
                .collect(),
            None => vec![vec![f(None); self.xs.len()]; self.ys.len()],
        }
    }

    /// How many of the grid's drops at `scenario` carry each kind of validity warning, in
    /// the order of [`WarningKind::ALL`], kinds no drop carries left out.
    pub fn warning_counts(&self, scenario: &str) -> Vec<(WarningKind, usize)> {
        let cells = self.cells.get(scenario).into_iter().flatten().flatten();
        let kinds: Vec<&str> = cells
            .flatten()
            .filter_map(|row| row.warnings.as_deref())
            .flat_map(|w| w.split(';'))
            .collect();
        WarningKind::ALL
            .into_iter()
            .map(|kind| (kind, kinds.iter().filter(|k| **k == kind.as_str()).count()))
            .filter(|&(_, n)| n > 0)
            .collect()
    }

    /// Which cells meet every requirement at every scenario.
    pub fn feasible_everywhere(&self) -> Vec<Vec<bool>> {
        let mut all = vec![vec![true; self.xs.len()]; self.ys.len()];
        for scenario in self.cells.keys() {
            for (a, r) in all.iter_mut().zip(self.feasible(scenario)) {
                for (x, y) in a.iter_mut().zip(r) {
                    *x &= y;
                }
            }
        }
        all
    }

    /// The grid design with the best worst-case objective among the feasible ones; with
    /// `robust`, among those whose grid neighbours (all eight) are feasible too, so that a
    /// design error of one grid step in any variable still meets every requirement.
    pub fn best(&self, robust: bool) -> Option<GridPoint> {
        let all = self.feasible_everywhere();
        let ok = |j: usize, i: usize| -> bool {
            if !robust {
                return all[j][i];
            }
            let rows = j.saturating_sub(1)..=(j + 1).min(self.ys.len() - 1);
            rows.into_iter()
                .all(|r| (i.saturating_sub(1)..=(i + 1).min(self.xs.len() - 1)).all(|c| all[r][c]))
        };
        let objectives: Vec<Vec<Vec<f64>>> = self
            .cells
            .keys()
            .map(|s| self.values(s, |r| Some(r.objective)))
            .collect();
        let mut best: Option<GridPoint> = None;
        for (j, y) in self.ys.iter().enumerate() {
            for (i, x) in self.xs.iter().enumerate() {
                if !ok(j, i) {
                    continue;
                }
                let worst = objectives
                    .iter()
                    .map(|g| g[j][i])
                    .fold(f64::NEG_INFINITY, f64::max);
                if best.is_none_or(|b| worst < b.objective) {
                    best = Some(GridPoint {
                        objective: worst,
                        x: *x,
                        y: *y,
                    });
                }
            }
        }
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::evaluate::ScenarioResult;
    use crate::sweep::Scale;

    fn axis(key: &str, points: usize) -> Axis {
        Axis {
            key: key.into(),
            min: 0.0,
            max: (points - 1) as f64,
            points,
            scale: Scale::Linear,
        }
    }

    /// A 5 x 5 grid at two scenarios, objective `x + y`, feasible where `feasible(x, y)`.
    fn grid(feasible: impl Fn(f64, f64) -> bool) -> SweepGrid {
        let spec = SweepSpec {
            axis: vec![axis("a", 5), axis("b", 5)],
        };
        let scenarios = [Scenario::nominal(), {
            let mut s = Scenario::nominal();
            s.label = "other".into();
            s
        }];
        let mut records = Vec::new();
        for x in 0..5 {
            for y in 0..5 {
                for s in &scenarios {
                    let (x, y) = (f64::from(x), f64::from(y));
                    let mut row = SweepRow::new(&ScenarioResult::blank());
                    row.objective = x + y + if s.label == "other" { 0.5 } else { 0.0 };
                    row.feasible = feasible(x, y);
                    records.push(SweepRecord {
                        values: vec![x, y],
                        scenario: s.label.clone(),
                        row,
                    });
                }
            }
        }
        SweepGrid::new(&spec, &scenarios, &records).unwrap()
    }

    #[test]
    fn best_is_the_lowest_worst_case_objective_among_feasible_cells() {
        let g = grid(|x, y| x + y >= 3.0);
        let best = g.best(false).unwrap();
        // x + y = 3 is the lowest feasible sum; the worse scenario adds 0.5.
        assert_eq!(best.objective, 3.5);
        assert_eq!(best.x + best.y, 3.0);
    }

    #[test]
    fn robust_best_needs_every_neighbour_feasible() {
        let g = grid(|x, y| x >= 1.0 && y >= 1.0);
        let robust = g.best(true).unwrap();
        assert_eq!((robust.x, robust.y), (2.0, 2.0));
        assert_eq!(g.best(false).map(|b| (b.x, b.y)), Some((1.0, 1.0)));
        assert_eq!(grid(|x, _| x == 2.0).best(true), None);
    }

    #[test]
    fn values_follow_rows_and_columns() {
        let g = grid(|_, _| true);
        let v = g.values("other", |r| Some(r.objective));
        assert_eq!(v[3][1], 1.0 + 3.0 + 0.5);
        assert!(g.values("missing", |r| Some(r.objective))[0][0].is_nan());
        assert!(g.feasible_everywhere().iter().flatten().all(|f| *f));
    }
}
