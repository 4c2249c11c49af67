//! The result of evaluating one point: what the optimiser minimises and the caller's record.

use serde::{Deserialize, Serialize};

/// The result of evaluating one design point, with the caller's typed record `R` of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation<R> {
    /// Value to minimise; always finite (a failed evaluation carries a large penalty).
    pub objective: f64,
    /// Whatever the caller wants logged with the point (components, constraints, metrics).
    pub record: R,
    /// Why the evaluation failed, if it did.
    pub failed: Option<String>,
}

impl<R> Evaluation<R> {
    /// A successful evaluation.
    pub fn success(objective: f64, record: R) -> Self {
        Evaluation {
            objective,
            record,
            failed: None,
        }
    }

    /// A failed evaluation, carrying the caller's penalty as its objective.
    pub fn failure(penalty: f64, reason: impl Into<String>, record: R) -> Self {
        Evaluation {
            objective: penalty,
            record,
            failed: Some(reason.into()),
        }
    }
}
