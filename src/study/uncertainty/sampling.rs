//! The samples of an uncertainty study: the rows of the Saltelli design on scrambled Sobol
//! points, mapped through each key's distribution, and the cases they make in a results file.

use super::section::Uncertainty;
use crate::hash::content_hash;
use crate::stats::sobol;
use crate::study::Study;
use crate::sweep::Case;

/// Which matrix of the Saltelli design a sample belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Matrix {
    /// The samples proper.
    A,
    /// The second, independent set.
    B,
    /// A with the column of input `i` taken from B.
    Ab(usize),
}

impl Uncertainty {
    /// Rows of A and B the Sobol indices use.
    pub fn sensitivity_samples(&self) -> usize {
        self.spec.sensitivity_samples.unwrap_or(self.spec.samples)
    }

    /// The keys drawn, in order.
    pub fn keys(&self) -> Vec<String> {
        self.spec.vary.keys().cloned().collect()
    }

    /// Samples drawn: A, then (for the indices) B and every `A_B^i`.
    pub fn points(&self) -> usize {
        let ns = self.sensitivity_samples();
        let blocks = if ns == 0 { 0 } else { self.spec.vary.len() + 1 };
        self.spec.samples + blocks * ns
    }

    fn matrix(&self, point: usize) -> (Matrix, usize) {
        let n = self.spec.samples;
        if point < n {
            return (Matrix::A, point);
        }
        let ns = self.sensitivity_samples();
        let (block, row) = ((point - n) / ns, (point - n) % ns);
        (
            if block == 0 {
                Matrix::B
            } else {
                Matrix::Ab(block - 1)
            },
            row,
        )
    }

    /// The drawn values of sample `point`, in key order.
    pub(super) fn values(&self, point: usize) -> Vec<(String, f64)> {
        let d = self.spec.vary.len();
        let seed = self.spec.seed;
        let (matrix, row) = self.matrix(point);
        let unit = match matrix {
            Matrix::A => sobol::unit_point(row, d, false, seed),
            Matrix::B => sobol::unit_point(row, d, true, seed),
            Matrix::Ab(i) => {
                let mut u = sobol::unit_point(row, d, false, seed);
                u[i] = sobol::unit_point(row, d, true, seed)[i];
                u
            }
        };
        self.spec
            .vary
            .iter()
            .zip(unit)
            .map(|((key, distribution), u)| (key.clone(), distribution.sample(u)))
            .collect()
    }

    /// Every drop: each sample under each scenario point, scenarios fastest.
    pub fn cases(&self) -> Vec<Case> {
        let mut cases = Vec::with_capacity(self.points() * self.scenarios.len());
        for point in 0..self.points() {
            let values = self.values(point);
            for scenario in &self.scenarios {
                cases.push(Case::new(cases.len(), values.clone(), scenario));
            }
        }
        cases
    }

    /// The cells a drop's row starts with: its matrix and row in the Saltelli design.
    pub(super) fn design_cells(&self, index: usize) -> Vec<String> {
        let keys = self.keys();
        let (matrix, row) = self.matrix(index / self.scenarios.len());
        let name = match matrix {
            Matrix::A => "A".to_string(),
            Matrix::B => "B".to_string(),
            Matrix::Ab(i) => format!("AB:{}", keys[i]),
        };
        vec![name, row.to_string()]
    }

    /// Hash of everything the samples' results depend on: the machine, the scenarios, the
    /// objective (the rows hold margins and objectives), the design and the section as used.
    pub fn hash(&self, study: &Study) -> String {
        let table = study.doc.table();
        content_hash(&(
            &study.base,
            table.get("scenarios"),
            table.get("objective"),
            &self.spec,
            &self.design,
        ))
    }
}
