//! Keeps actions inside their feasible set before they reach the plant.
//!
//! The feasible set is the action box `lo ≤ a ≤ hi` and any linear constraints on the
//! actions in physical units (`c·a ≤ max`, `c·a ≥ min`, `c·a = v`). The projection is the
//! nearest feasible point (Euclidean, physical units): the clamp when the clamped point
//! satisfies every constraint (exact for a box), otherwise the QP
//! `min ½‖x − a‖² s.t. the box and the rows`, solved by Clarabel ([`qp`]). Each worker
//! owns its projector and so its own solver, built on the first QP and reused after.

mod constraints;
mod qp;

pub use constraints::{infeasible_subset, LinearConstraint};

use std::sync::Arc;
use thiserror::Error;

/// Why an action could not be projected (the QP solver did not report a solution).
#[derive(Debug, Clone, PartialEq, Error)]
#[error("projection onto the feasible set failed: {0}")]
pub struct ProjectionError(pub String);

/// The feasible set of actions, shared by every worker's projector.
#[derive(Debug, Clone, PartialEq)]
pub struct FeasibleSet {
    pub lo: Vec<f64>,
    pub hi: Vec<f64>,
    pub constraints: Vec<LinearConstraint>,
}

impl FeasibleSet {
    /// Clamps every (non-NaN) component of `action` into its range.
    fn clamp(&self, action: &mut [f64]) {
        for ((a, &lo), &hi) in action.iter_mut().zip(&self.lo).zip(&self.hi) {
            *a = a.clamp(lo, hi);
        }
    }
}

/// The feasible set of actions and the projection onto it. Cloning gives a projector
/// with its own (not yet built) solver: clone one per worker.
#[derive(Debug)]
pub struct Projector {
    set: Arc<FeasibleSet>,
    qp: Option<Box<qp::Qp>>,
}

impl Clone for Projector {
    fn clone(&self) -> Self {
        Projector {
            set: Arc::clone(&self.set),
            qp: None,
        }
    }
}

impl PartialEq for Projector {
    fn eq(&self, other: &Self) -> bool {
        self.set == other.set
    }
}

/// Rows are met within this (relative) slack: the QP's interior-point solution is
/// feasible to its own tolerance, not exactly.
pub const FEASIBILITY_TOLERANCE: f64 = 1e-7;

impl Projector {
    /// A box `lo ≤ a ≤ hi`; the caller has checked `lo ≤ hi` componentwise.
    pub fn bounds(lo: Vec<f64>, hi: Vec<f64>) -> Self {
        Self::new(lo, hi, vec![])
    }

    /// The box and linear `constraints` (each as wide as the box); the caller has checked
    /// the rows (finite, of the right width) and that the set is not empty.
    pub fn new(lo: Vec<f64>, hi: Vec<f64>, constraints: Vec<LinearConstraint>) -> Self {
        debug_assert_eq!(lo.len(), hi.len());
        debug_assert!(constraints.iter().all(|c| c.coefficients.len() == lo.len()));
        Projector {
            set: Arc::new(FeasibleSet {
                lo,
                hi,
                constraints,
            }),
            qp: None,
        }
    }

    pub fn set(&self) -> &FeasibleSet {
        &self.set
    }

    pub fn constraints(&self) -> &[LinearConstraint] {
        &self.set.constraints
    }

    /// Replaces `action` by the nearest feasible point (Euclidean, in physical units). A
    /// NaN component becomes the middle of its range first, and an infinite one its bound
    /// (as the box's clamp does), so the QP only ever sees finite numbers. Errors when the
    /// solver reports no solution or one that breaks a row by more than
    /// [`FEASIBILITY_TOLERANCE`]: an infeasible action never reaches the plant.
    pub fn project(&mut self, action: &mut [f64]) -> Result<(), ProjectionError> {
        let set = &*self.set;
        for ((a, &lo), &hi) in action.iter_mut().zip(&set.lo).zip(&set.hi) {
            if a.is_nan() {
                *a = 0.5 * (lo + hi);
            } else if a.is_infinite() {
                *a = a.clamp(lo, hi);
            }
        }
        if set.constraints.is_empty() {
            set.clamp(action);
            return Ok(());
        }
        let wanted = action.to_vec();
        set.clamp(action);
        if set.constraints.iter().all(|c| c.holds(action, 0.0)) {
            return Ok(());
        }
        action.copy_from_slice(&wanted);
        if self.qp.is_none() {
            self.qp = Some(Box::new(qp::Qp::new(set)?));
        }
        let qp = self.qp.as_mut().expect("built above");
        qp.project(action)?;
        // The interior point sits within the solver's tolerance of the box; put it on it.
        set.clamp(action);
        self.check(action)
    }

    /// `Ok` when the QP's (clamped) answer meets every row within
    /// [`FEASIBILITY_TOLERANCE`]; a solver that stopped early (`AlmostSolved`) or a clamp
    /// that pushed the point off a row is an error, naming the rows broken.
    fn check(&self, action: &[f64]) -> Result<(), ProjectionError> {
        if self.contains(action, FEASIBILITY_TOLERANCE) {
            return Ok(());
        }
        let broken = self
            .constraints()
            .iter()
            .enumerate()
            .filter(|(_, c)| !c.holds(action, FEASIBILITY_TOLERANCE))
            .map(|(i, _)| format!("constraints[{i}]"))
            .collect::<Vec<_>>()
            .join(", ");
        Err(ProjectionError(format!(
            "the QP's answer {action:?} breaks {broken} by more than the tolerance {FEASIBILITY_TOLERANCE:e}"
        )))
    }

    /// Whether `action` lies in the feasible set: within `tol` of every bound, and within
    /// `tol` (scaled by the row's size) of every constraint.
    pub fn contains(&self, action: &[f64], tol: f64) -> bool {
        let set = &*self.set;
        action.len() == set.lo.len()
            && action
                .iter()
                .zip(set.lo.iter().zip(&set.hi))
                .all(|(&a, (&lo, &hi))| a >= lo - tol && a <= hi + tol)
            && set.constraints.iter().all(|c| c.holds(action, tol))
    }
}

#[cfg(test)]
#[path = "projector/tests.rs"]
mod tests;
