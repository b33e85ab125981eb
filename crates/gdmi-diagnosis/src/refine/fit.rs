//! The Levenberg–Marquardt fit of one fault hypothesis on the noise-scaled residual over
//! its faulty causes: finite-difference Jacobians, damped Gauss–Newton steps with an
//! active set at the bounds, Broyden's update along accepted steps, and the hypothesis's
//! score (Laplace's approximation of its log evidence).

use super::prior::{mixed_prior_ratio, Magnitudes};
use super::residuals::{fault_bounds, values, Residuals};
use crate::train::log_prior;
use gdmi_core::encoding::Component;
use gdmi_core::numerics::{bounded_least_squares, broyden, damped_least_squares, Bounds, Damping};
use nalgebra::{DMatrix, DVector};

/// Finite-difference step, as a fraction of a cause's range.
const STEP: f64 = 0.02;

/// One hypothesis being fitted: its causes' signed range fractions and what the plant
/// said at the best point so far.
pub(super) struct Fit {
    pub(super) faulty: Vec<usize>,
    pub(super) bounds: Vec<(f64, f64)>,
    pub(super) x: Vec<f64>,
    /// Every cause's value at `x`, as simulated (projected onto the feasible set).
    pub(super) v: Vec<f64>,
    pub(super) r: Option<DVector<f64>>,
    pub(super) jac: Option<DMatrix<f64>>,
    pub(super) lambda: f64,
    pub(super) rejects: usize,
    pub(super) calls: usize,
    pub(super) done: bool,
    /// The χ² the last linearisation predicts at its bounded minimum (optimistic).
    pub(super) floor: Option<f64>,
    /// The smallest magnitude a faulty cause may take ([`Residuals::least`]).
    least: f64,
    /// The detection test's λ* ([`Residuals::lambda`]).
    detection: f64,
}

impl Fit {
    pub(super) fn new(
        causes: &[Component],
        faulty: Vec<usize>,
        x: Vec<f64>,
        res: &Residuals,
    ) -> Self {
        let (least, lambda) = (res.least, res.lambda);
        let bounds = fault_bounds(causes, &faulty, least);
        // A start below the smallest fault (the net's guess, or a tenth of the range when
        // the spec's smallest fault is larger) starts on it.
        let x: Vec<f64> = x
            .iter()
            .zip(&bounds)
            .map(|(&x, &(lo, hi))| x.clamp(lo, hi))
            .collect();
        Fit {
            bounds,
            least,
            detection: lambda,
            v: values(causes, &faulty, &x),
            faulty,
            x,
            r: None,
            jac: None,
            lambda: 1e-3,
            rejects: 0,
            calls: 0,
            done: false,
            floor: None,
        }
    }

    /// The healthy machine as a converged fit of no cause: its noise-scaled residual `r`
    /// (the healthy machine's symptoms are known without a call).
    pub(super) fn healthy(causes: &[Component], r: Vec<f64>, res: &Residuals) -> Self {
        let mut fit = Fit::new(causes, vec![], vec![], res);
        fit.jac = Some(DMatrix::zeros(r.len(), 0));
        fit.r = Some(DVector::from_vec(r));
        fit.done = true;
        fit
    }

    /// The first call: the residual at the start, projected onto the feasible set.
    pub(super) fn start(&mut self, res: &mut Residuals<'_, '_>) {
        let mut x = self.x.clone();
        if let Some((r, v)) = res.at(&self.faulty, &mut x, &mut self.calls) {
            self.x = x;
            self.v = v;
            self.r = Some(r);
        }
        self.done = self.r.is_none();
    }

    /// The score the fit could still reach if its linear model holds: with the floor
    /// for its χ² (unbounded before its first linearisation).
    pub(super) fn hope(&self, n: usize) -> f64 {
        let Some(floor) = self.floor else {
            return f64::INFINITY;
        };
        let chi2 = self.chi2();
        self.score(n) + 0.5 * (chi2 - floor.min(chi2)).max(0.0)
    }

    pub(super) fn chi2(&self) -> f64 {
        self.r.as_ref().map_or(f64::INFINITY, |r| r.norm_squared())
    }

    /// Laplace's approximation of the hypothesis's log evidence: its prior, the fit, and
    /// an Occam factor per fitted magnitude ([`occam`]), so that a cause that only fits
    /// the noise does not win. Before its first Jacobian a fit has no Occam factor.
    pub(super) fn score(&self, n: usize) -> f64 {
        let occam = self.jac.as_ref().map_or(0.0, |j| {
            occam(&Magnitudes {
                j,
                x: &self.x,
                bounds: &self.bounds,
                least: self.least,
                lambda: self.detection,
            })
        });
        log_prior(self.faulty.len(), n) + occam - 0.5 * self.chi2()
    }

    /// The finite-difference Jacobian at `x` (residual `r`): one probe per cause,
    /// forward unless that leaves the range or the feasible set (then backward); a probe
    /// projected back divides by the step actually taken. `None` when a call fails.
    fn jacobian(&mut self, res: &mut Residuals<'_, '_>, r: &DVector<f64>) -> Option<DMatrix<f64>> {
        let k = self.faulty.len();
        let mut j = DMatrix::zeros(r.len(), k);
        for c in 0..k {
            let step = |h: f64| {
                let mut xh = self.x.clone();
                xh[c] += h;
                xh
            };
            let up = self.x[c] + STEP <= self.bounds[c].1;
            let mut xh = if up && res.feasible(&self.faulty, &step(STEP)) {
                step(STEP)
            } else if res.feasible(&self.faulty, &step(-STEP)) {
                step(-STEP)
            } else {
                step(if up { STEP } else { -STEP })
            };
            let (rh, _) = res.at(&self.faulty, &mut xh, &mut self.calls)?;
            let h = xh[c] - self.x[c];
            if h.abs() > 1e-9 {
                j.set_column(c, &((rh - r) / h));
            }
        }
        Some(j)
    }

    /// One Levenberg–Marquardt iteration: a finite-difference Jacobian when there is
    /// none (or after two rejected steps), then one trial step; Broyden's update of the
    /// Jacobian along each accepted step.
    pub(super) fn iterate(&mut self, res: &mut Residuals<'_, '_>) {
        let k = self.faulty.len();
        let Some(r) = self.r.clone() else {
            self.done = true;
            return;
        };
        if self.jac.is_none() || self.rejects >= 2 {
            if res.left < k + 1 {
                self.done = true;
                return;
            }
            let Some(j) = self.jacobian(res, &r) else {
                self.done = true;
                return;
            };
            self.jac = Some(j);
            self.rejects = 0;
        }
        let j = self.jac.clone().expect("a Jacobian");
        // What the linear model promises at best within the bounds (solved by an active
        // set: clamping the undamped step instead can land far above the present χ²
        // when two causes nearly act alike).
        self.floor = bounded_least_squares(&j, &r, &self.x, &self.bounds).map(|(_, c)| c);
        let within = Bounds {
            x: &self.x,
            bounds: &self.bounds,
        };
        let damping = Damping::Marquardt(self.lambda);
        let Some(step) = damped_least_squares(&j, r.as_slice(), damping, Some(within)) else {
            self.done = true;
            return;
        };
        let mut trial: Vec<f64> = self
            .x
            .iter()
            .zip(&step)
            .zip(&self.bounds)
            .map(|((v, s), (lo, hi))| (v + s).clamp(*lo, *hi))
            .collect();
        let moved =
            |trial: &[f64]| -> Vec<f64> { trial.iter().zip(&self.x).map(|(t, v)| t - v).collect() };
        if moved(&trial).iter().map(|m| m * m).sum::<f64>() < 1e-10 {
            self.done = true;
            return;
        }
        let result = res.at(&self.faulty, &mut trial, &mut self.calls);
        // The step actually taken: the trial projected onto the feasible set.
        let moved = moved(&trial);
        match result {
            Some((rt, v)) if rt.norm_squared() < r.norm_squared() && dx_nonzero(&moved) => {
                let gain = r.norm_squared() - rt.norm_squared();
                let mut j = j;
                broyden(&mut j, &self.x, r.as_slice(), &trial, rt.as_slice());
                self.jac = Some(j);
                self.x = trial;
                self.v = v;
                self.r = Some(rt);
                self.lambda = (self.lambda / 3.0).max(1e-7);
                self.rejects = 0;
                // Converged when a step gains less than a hundredth of a noise unit.
                if gain < 1e-2 {
                    self.done = true;
                }
            }
            _ => {
                self.lambda *= 4.0;
                self.rejects += 1;
                if self.lambda > 1e6 {
                    self.done = true;
                }
            }
        }
    }
}

/// The log Occam factor of a fit at its magnitudes, under the magnitude prior of
/// [`super::prior`]: per eigendirection of JᵀJ the posterior's spread over a uniform
/// prior's (over the magnitudes a fit may take, `least` to 1; at most 1), turned into the
/// mixed prior cause by cause ([`mixed_prior_ratio`]).
pub(super) fn occam(m: &Magnitudes) -> f64 {
    let (j, least) = (m.j, m.least);
    if j.ncols() == 0 {
        return 0.0;
    }
    let uniform: f64 = nalgebra::SymmetricEigen::new(j.transpose() * j)
        .eigenvalues
        .iter()
        .map(|&l| {
            (0.5 * (std::f64::consts::TAU / l.max(1e-300)).ln() - (1.0 - least).ln()).min(0.0)
        })
        .sum();
    uniform + mixed_prior_ratio(m)
}

fn dx_nonzero(dx: &[f64]) -> bool {
    dx.iter().map(|m| m * m).sum::<f64>() >= 1e-14
}
