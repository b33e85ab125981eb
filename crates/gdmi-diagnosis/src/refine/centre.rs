//! A converged fit moved along a direction its symptoms cannot see, to the middle of the
//! segment the bounds leave: the posterior mean under the uniform magnitude prior.

use super::fit::Fit;
use super::residuals::Residuals;
use nalgebra::DMatrix;

/// The most χ² the linear model may predict for a move along a null direction
/// ([`Fit::centre`]): a Jacobian updated along the way only approximates that direction,
/// so the test is loose and a check call decides.
const MOVE_CHI2: f64 = 100.0;

impl Fit {
    /// Moves a converged fit along a direction its symptoms cannot see (its Jacobian's
    /// null direction: crossing the whole range along it changes χ² by less than 1, or
    /// the Jacobian is that close to singular and the move's predicted χ² stays below
    /// [`MOVE_CHI2`]) to the middle of the segment the bounds leave: every point of that segment explains the symptoms alike, and under the
    /// uniform magnitude prior its middle is the posterior mean, the least expected
    /// error. A finite-difference Jacobian only approximates the null direction, and the
    /// other directions are sharp, so up to three Levenberg–Marquardt iterations bring
    /// the moved point back onto the fit; it is kept if it fits within 1 of the old one.
    pub(super) fn centre(&mut self, res: &mut Residuals<'_, '_>) {
        let Some(mut x) = self.jac.as_ref().and_then(|j| self.along_null(j)) else {
            return;
        };
        let chi2 = self.chi2();
        let faulty = self.faulty.clone();
        let Some((r, v)) = res.at(&faulty, &mut x, &mut self.calls) else {
            return;
        };
        let before = (
            self.x.clone(),
            self.v.clone(),
            self.r.clone(),
            self.jac.clone(),
        );
        (self.x, self.v, self.r) = (x, v, Some(r));
        (self.done, self.lambda, self.rejects) = (false, 1e-3, 0);
        for _ in 0..3 {
            if self.done || self.chi2() <= chi2 + 1.0 {
                break;
            }
            self.iterate(res);
        }
        if self.chi2() > chi2 + 1.0 {
            (self.x, self.v, self.r, self.jac) = before;
        }
        self.done = true;
    }

    /// The middle of the segment through `x` along the null direction of `j` that the
    /// bounds leave ([`Fit::centre`]); `None` when `j` has no such direction or `x` is
    /// already there.
    fn along_null(&self, j: &DMatrix<f64>) -> Option<Vec<f64>> {
        // A column of zeros is a probe that could not move, not a cause without effect.
        if self.x.len() < 2 || j.column_iter().any(|c| c.norm() == 0.0) {
            return None;
        }
        let eigen = nalgebra::SymmetricEigen::new(j.transpose() * j);
        let (k, &l) = eigen
            .eigenvalues
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))?;
        if l >= 1.0_f64.max(1e-4 * eigen.eigenvalues.max()) {
            return None;
        }
        let v = eigen.eigenvectors.column(k);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (d, &vd) in v.iter().enumerate() {
            if vd.abs() < 1e-9 {
                continue;
            }
            let (a, b) = (
                (self.bounds[d].0 - self.x[d]) / vd,
                (self.bounds[d].1 - self.x[d]) / vd,
            );
            lo = lo.max(a.min(b));
            hi = hi.min(a.max(b));
        }
        let t = 0.5 * (lo + hi);
        // Nor a move the linear model says the symptoms would see by more than a few
        // noise units in all (the LM iterations after it could not take that back).
        if !t.is_finite() || t.abs() < 1e-3 || l * t * t > MOVE_CHI2 {
            return None;
        }
        Some(
            self.x
                .iter()
                .zip(v.iter())
                .map(|(x, v)| x + t * v)
                .collect(),
        )
    }
}
