//! Measurement noise on observed symptoms, and the test of symptoms against the healthy
//! machine's that decides whether a fault was detected at all.
//!
//! Noise lives where it physically does: on a sensor's samples ([`Sensor`]: white noise
//! per sample, and optionally a bias and a drift per run), from which the noise of each
//! symptom read off that signal follows — a mean over n samples has σ/√n, and symptoms
//! that read the same samples, or share a bias or drift, are correlated. A symptom that
//! reads no declared sensor has noise of its own, independent of every other. The
//! detection test, the fits and the ambiguity groups measure in whitened units: the
//! symptoms' differences through the inverse of the Cholesky factor of that covariance.

mod quantile;
mod sensor;

pub use quantile::{chi2_quantile, normal_quantile};
pub use sensor::{Reading, Sensor};

use crate::train::InvalidField;
use gdmi_core::rng::Rng;
use nalgebra::{DMatrix, DVector};
use rand_distr::{Distribution as _, StandardNormal};
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;

/// The smallest share of a symptom's variance its own Cholesky pivot must keep: below it
/// the symptom's noise is, up to rounding, a combination of the symptoms' before it.
const PIVOT_TOLERANCE: f64 = 1e-10;

/// Gaussian noise on the symptom vector, whatever plant (built-in or FMU) produced it:
/// each symptom's standard deviation (`std`, in its unit), and the sensors whose
/// per-sample noise the symptoms that read them share.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseModel {
    /// Each symptom's standard deviation: its own for a symptom no sensor gives, else
    /// what its sensor's noise makes of it ([`Sensor::covariance`]).
    pub std: Vec<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensors: Vec<Sensor>,
    /// The lower Cholesky factor of the covariance, when sensors correlate symptoms.
    #[serde(skip)]
    factor: OnceLock<Option<DMatrix<f64>>>,
}

impl PartialEq for NoiseModel {
    fn eq(&self, other: &Self) -> bool {
        self.std == other.std && self.sensors == other.sensors
    }
}

impl NoiseModel {
    /// Independent noise of standard deviation `std[j]` on symptom `j`.
    pub fn independent(std: Vec<f64>) -> Self {
        NoiseModel {
            std,
            sensors: vec![],
            factor: OnceLock::new(),
        }
    }

    /// Noise of `sensors` on the symptoms they are read by, and independent noise of
    /// `own[j]` on each symptom `j` no sensor is read by (`own[j]` is not read for the
    /// others). The sensors are checked ([`Self::check`]).
    pub fn with_sensors(own: &[f64], sensors: Vec<Sensor>) -> Result<Self, InvalidField> {
        let mut std = own.to_vec();
        for s in &sensors {
            for (r, var) in s.reads.iter().zip(s.variances()) {
                if let Some(slot) = std.get_mut(r.symptom) {
                    *slot = var.sqrt();
                }
            }
        }
        let model = NoiseModel {
            std,
            sensors,
            factor: OnceLock::new(),
        };
        model.check(own.len())?;
        Ok(model)
    }

    /// Checks the model for `symptoms` symptoms: a finite standard deviation above 0 each;
    /// sensors with finite noise terms (the white noise above 0), each symptom read by one
    /// sensor at most, finite weights, standard deviations as the sensors give them, and
    /// a covariance the symptoms' differences can be measured in (positive definite).
    pub fn check(&self, symptoms: usize) -> Result<(), InvalidField> {
        let bad = |field: String, expected: &str, found: String| InvalidField {
            field,
            expected: expected.into(),
            found,
        };
        if self.std.len() != symptoms {
            return Err(bad(
                "noise.std".into(),
                &format!("one per symptom: {symptoms}"),
                format!("{}", self.std.len()),
            ));
        }
        let mut read = vec![false; symptoms];
        for (k, s) in self.sensors.iter().enumerate() {
            let at = format!("noise.sensors[{k}]");
            s.check(&at, symptoms, &mut read)?;
            for ((i, r), var) in s.reads.iter().enumerate().zip(s.variances()) {
                let want = var.sqrt();
                let got = self.std[r.symptom];
                if !want.is_finite() || (got - want).abs() > 1e-9 * want || got.is_nan() {
                    return Err(bad(
                        format!("noise.std[{}]", r.symptom),
                        &format!("{want}, what `{at}.reads[{i}]` gives"),
                        format!("{got}"),
                    ));
                }
            }
        }
        if let Some(j) = self.std.iter().position(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(bad(
                format!("noise.std[{j}]"),
                "a finite standard deviation above 0",
                format!("{}", self.std[j]),
            ));
        }
        if !self.sensors.is_empty() && self.factor().is_none() {
            return Err(bad(
                "noise.sensors".into(),
                "symptoms whose noise is not a combination of the others' (a positive definite covariance)",
                "symptoms read off the same samples in the same way".into(),
            ));
        }
        Ok(())
    }

    /// The covariance of the symptoms' noise.
    pub fn covariance(&self) -> DMatrix<f64> {
        let n = self.std.len();
        let mut c =
            DMatrix::from_diagonal(&DVector::from_iterator(n, self.std.iter().map(|s| s * s)));
        for s in &self.sensors {
            s.add_covariance(&mut c);
        }
        c
    }

    /// The covariance's lower Cholesky factor when sensors correlate symptoms (`None`
    /// when they do not, or when the covariance is not positive definite).
    fn factor(&self) -> Option<&DMatrix<f64>> {
        if self.sensors.is_empty() {
            return None;
        }
        self.factor
            .get_or_init(|| {
                let c = self.covariance();
                let l = c.clone().cholesky()?.l();
                // A pivot that is rounding, not variance: the symptoms' noise is (nearly) a
                // combination of the others', and its whitened component would be noise-free.
                let degenerate = (0..c.nrows()).any(|j| {
                    l[(j, j)].powi(2) <= PIVOT_TOLERANCE * c[(j, j)] || l[(j, j)].is_nan()
                });
                (!degenerate).then_some(l)
            })
            .as_ref()
    }

    /// Adds one draw of the noise to `symptoms`, from `rng` (seeded: reproducible): each
    /// symptom no sensor gives its own, in order; then each sensor's noise, drawn per
    /// sample (and its bias and drift per run) and read by its symptoms as they read the
    /// signal.
    pub fn perturb(&self, symptoms: &mut [f64], rng: &mut Rng) {
        let mut given = vec![false; symptoms.len()];
        for s in &self.sensors {
            for r in &s.reads {
                if let Some(g) = given.get_mut(r.symptom) {
                    *g = true;
                }
            }
        }
        for ((y, &s), _) in symptoms
            .iter_mut()
            .zip(&self.std)
            .zip(&given)
            .filter(|(_, g)| !**g)
        {
            let n: f64 = StandardNormal.sample(rng);
            *y += s * n;
        }
        for s in &self.sensors {
            s.perturb(symptoms, rng);
        }
    }

    /// `d` in noise units: divided by each symptom's standard deviation, or, when sensors
    /// correlate symptoms, through the inverse of the covariance's Cholesky factor, so
    /// that the components of a noise draw come out independent with unit variance.
    pub fn whiten(&self, d: &mut [f64]) {
        match self.factor() {
            None => d.iter_mut().zip(&self.std).for_each(|(x, s)| *x /= s),
            Some(l) => {
                // Forward substitution with the lower factor.
                for i in 0..d.len() {
                    let mut v = d[i];
                    for k in 0..i {
                        v -= l[(i, k)] * d[k];
                    }
                    d[i] = v / l[(i, i)];
                }
            }
        }
    }

    /// The whitened difference `a − b` ([`Self::whiten`]).
    pub fn whitened(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let mut d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
        self.whiten(&mut d);
        d
    }

    /// The squared distance of two symptom vectors in noise units (Mahalanobis): for `a`
    /// a noisy measurement of `b`, χ²-distributed with one degree of freedom per
    /// component.
    pub fn chi2(&self, a: &[f64], b: &[f64]) -> f64 {
        self.whitened(a, b).iter().map(|x| x * x).sum()
    }

    /// The χ² threshold above which symptoms differ from the healthy ones by more than
    /// noise, at false-alarm probability `alpha` (`dof` = number of components).
    pub fn threshold(dof: usize, alpha: f64) -> f64 {
        chi2_quantile(dof, 1.0 - alpha)
    }
}

#[cfg(test)]
mod tests;
