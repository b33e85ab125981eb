//! What a fit sees of the plant: a hypothesis's faulty causes as signed range fractions,
//! and the noise-scaled residual of the observed symptoms there, one counted call each.

use crate::noise::NoiseModel;
use crate::scenario::{self, fraction, from_fraction};
use crate::simulate::Simulator;
use gdmi_core::encoding::Component;
use nalgebra::DVector;

/// What a fit sees of the plant: the noise-scaled residual of the observed `symptoms` at
/// a hypothesis's magnitudes, one counted call each, within `left` calls.
pub(super) struct Residuals<'a, 'p> {
    pub(super) sim: &'a mut Simulator<'p>,
    pub(super) causes: &'a [Component],
    /// The symptoms' noise.
    pub(super) noise: &'a NoiseModel,
    pub(super) symptoms: &'a [f64],
    /// Plant calls left in the budget.
    pub(super) left: usize,
    /// How close to healthy a fit may bring a cause it holds faulty
    /// ([`crate::SMALLEST_FAULT`] unless the spec's `smallest_fault` says otherwise).
    pub(super) least: f64,
    /// The detection test's λ*: the χ² a fault at its detection limit shows
    /// ([`crate::threshold::lambda_for_median`]).
    pub(super) lambda: f64,
}

impl Residuals<'_, '_> {
    /// The noise-scaled residual at `x` for the causes `faulty`; one counted call. The
    /// machine is projected onto the feasible set first: `x` becomes the projected point's
    /// fractions, and every cause's simulated value is returned with the residual.
    pub(super) fn at(
        &mut self,
        faulty: &[usize],
        x: &mut [f64],
        calls: &mut usize,
    ) -> Option<(DVector<f64>, Vec<f64>)> {
        if self.left == 0 {
            return None;
        }
        self.left -= 1;
        let mut v = values(self.causes, faulty, x);
        let y = self.sim.simulate(&mut v, Some(self.symptoms), calls).ok()?;
        for (slot, &i) in x.iter_mut().zip(faulty) {
            *slot = fraction(&self.causes[i], v[i]);
        }
        let r = DVector::from_vec(self.noise.whitened(&y, self.symptoms));
        Some((r, v))
    }

    /// Whether the machine with the causes `faulty` at `x` is feasible as it is.
    pub(super) fn feasible(&self, faulty: &[usize], x: &[f64]) -> bool {
        self.sim.feasible(&values(self.causes, faulty, x))
    }
}

/// The range fractions each cause of `faulty` may take: a cause declared faulty is at
/// least `least` of the way to its range's end away from healthy when its range lies on
/// one side of healthy (else either side is open to it).
pub(super) fn fault_bounds(causes: &[Component], faulty: &[usize], least: f64) -> Vec<(f64, f64)> {
    faulty
        .iter()
        .map(|&i| {
            let (lo, hi) = (
                fraction(&causes[i], causes[i].lo),
                fraction(&causes[i], causes[i].hi),
            );
            if lo >= 0.0 {
                (least * hi, hi)
            } else if hi <= 0.0 {
                (lo, least * lo)
            } else {
                (lo, hi)
            }
        })
        .collect()
}

/// Every cause's value with the causes `faulty` at the range fractions `x` (the others
/// healthy).
pub(super) fn values(causes: &[Component], faulty: &[usize], x: &[f64]) -> Vec<f64> {
    let mut v = scenario::nominal(causes);
    for (&i, &f) in faulty.iter().zip(x) {
        v[i] = from_fraction(&causes[i], f);
    }
    v
}
