//! Linear constraints on actions, and which of them make a feasible set empty.

use super::qp;
use serde::Serialize;

/// One row `min ≤ c·a ≤ max` on the actions in physical units (`equal` is `min = max`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LinearConstraint {
    pub coefficients: Vec<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

impl LinearConstraint {
    pub fn at_most(coefficients: Vec<f64>, max: f64) -> Self {
        LinearConstraint {
            coefficients,
            min: None,
            max: Some(max),
        }
    }

    pub fn at_least(coefficients: Vec<f64>, min: f64) -> Self {
        LinearConstraint {
            coefficients,
            min: Some(min),
            max: None,
        }
    }

    pub fn equal(coefficients: Vec<f64>, value: f64) -> Self {
        LinearConstraint {
            coefficients,
            min: Some(value),
            max: Some(value),
        }
    }

    /// `c·a`.
    pub fn value(&self, action: &[f64]) -> f64 {
        self.coefficients
            .iter()
            .zip(action)
            .map(|(c, a)| c * a)
            .sum()
    }

    /// Whether `action` meets the row within `tol` (scaled by `‖c‖` and the bound's size).
    pub fn holds(&self, action: &[f64], tol: f64) -> bool {
        let v = self.value(action);
        let norm = self.coefficients.iter().map(|c| c * c).sum::<f64>().sqrt();
        let slack = |b: f64| tol * norm.max(1.0) * (1.0 + b.abs());
        let below = matches!(self.min, Some(m) if v < m - slack(m));
        let above = matches!(self.max, Some(m) if v > m + slack(m));
        !below && !above
    }
}

/// When the box `lo ≤ a ≤ hi` and `constraints` have no point in common: an irreducible
/// subset of the constraints (by index) that, with the box, is already empty. `None` when
/// the set is not empty. Errors when the solver itself fails.
pub fn infeasible_subset(
    lo: &[f64],
    hi: &[f64],
    constraints: &[LinearConstraint],
) -> Result<Option<Vec<usize>>, super::ProjectionError> {
    if qp::feasible(lo, hi, constraints)? {
        return Ok(None);
    }
    // Deletion filter: drop each row that the rest stays infeasible without.
    let mut kept: Vec<usize> = (0..constraints.len()).collect();
    let mut i = 0;
    while i < kept.len() {
        let without: Vec<LinearConstraint> = kept
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, &k)| constraints[k].clone())
            .collect();
        if qp::feasible(lo, hi, &without)? {
            i += 1;
        } else {
            kept.remove(i);
        }
    }
    Ok(Some(kept))
}
