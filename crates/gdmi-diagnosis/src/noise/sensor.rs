//! A sensor's noise, per sample of its signal, and the symptoms that read it.

use crate::train::InvalidField;
use gdmi_core::rng::Rng;
use nalgebra::DMatrix;
use rand_distr::{Distribution as _, StandardNormal};

fn normal(rng: &mut Rng) -> f64 {
    StandardNormal.sample(rng)
}
use serde::{Deserialize, Serialize};

/// The noise on one measured signal: white noise on each of its `samples` samples, and
/// per run a constant bias and a drift (a rate, times the time since the run's start),
/// each Gaussian with the standard deviation given (in the signal's unit; the drift's per
/// unit of time); and the symptoms that read the signal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    pub signal: String,
    pub noise: f64,
    #[serde(default)]
    pub bias: f64,
    #[serde(default)]
    pub drift: f64,
    /// How many samples a run records.
    pub samples: usize,
    pub reads: Vec<Reading>,
}

/// How one symptom reads its sensor's samples: `Σ weights[i] x[first + i]` (a linear
/// feature: a value at a time, a mean, an integral); `slope` is the same sum of the
/// samples' times since the run's start, which is what a drift of rate 1 adds to it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reading {
    pub symptom: usize,
    pub first: usize,
    pub weights: Vec<f64>,
    pub slope: f64,
}

impl Reading {
    /// Symptom `symptom` reads the samples at `times` (the run's whole grid) with
    /// `weights` from sample `first` on.
    pub fn new(symptom: usize, first: usize, weights: Vec<f64>, times: &[f64]) -> Self {
        let start = times.first().copied().unwrap_or(0.0);
        let slope = weights
            .iter()
            .zip(&times[first.min(times.len())..])
            .map(|(w, t)| w * (t - start))
            .sum();
        Reading {
            symptom,
            first,
            weights,
            slope,
        }
    }

    /// What a bias of 1 adds to the symptom.
    fn level(&self) -> f64 {
        self.weights.iter().sum()
    }
}

impl Sensor {
    /// Each reading's variance, in order.
    pub fn variances(&self) -> impl Iterator<Item = f64> + '_ {
        self.reads.iter().map(|r| self.covariance_of(r, r))
    }

    /// The covariance of the noise two readings of this sensor see: the white noise on
    /// the samples both read, the bias and the drift they share.
    pub fn covariance_of(&self, a: &Reading, b: &Reading) -> f64 {
        let from = a.first.max(b.first);
        let to =
            (a.first.saturating_add(a.weights.len())).min(b.first.saturating_add(b.weights.len()));
        let shared: f64 = (from..to)
            .map(|i| a.weights[i - a.first] * b.weights[i - b.first])
            .sum();
        self.noise.powi(2) * shared
            + self.bias.powi(2) * a.level() * b.level()
            + self.drift.powi(2) * a.slope * b.slope
    }

    /// Adds what this sensor's noise correlates to `c`, the symptoms' covariance: the
    /// variances of the symptoms it is read by (replacing theirs) and their covariances.
    pub(super) fn add_covariance(&self, c: &mut DMatrix<f64>) {
        for a in &self.reads {
            for b in &self.reads {
                c[(a.symptom, b.symptom)] = self.covariance_of(a, b);
            }
        }
    }

    /// Adds one draw: white noise on every sample, one bias and one drift rate, read by
    /// each symptom through its weights.
    pub(super) fn perturb(&self, symptoms: &mut [f64], rng: &mut Rng) {
        let white: Vec<f64> = (0..self.samples)
            .map(|_| self.noise * normal(rng))
            .collect();
        let bias = self.bias * normal(rng);
        let rate = self.drift * normal(rng);
        for r in &self.reads {
            let e: f64 = r
                .weights
                .iter()
                .zip(&white[r.first..])
                .map(|(w, n)| w * n)
                .sum();
            if let Some(y) = symptoms.get_mut(r.symptom) {
                *y += e + bias * r.level() + rate * r.slope;
            }
        }
    }

    /// Checks the sensor at `at` against `symptoms` symptoms; `read` marks the symptoms
    /// read so far (by this sensor or another).
    pub(super) fn check(
        &self,
        at: &str,
        symptoms: usize,
        read: &mut [bool],
    ) -> Result<(), InvalidField> {
        let bad = |field: String, expected: &str, found: String| InvalidField {
            field: format!("{at}.{field}"),
            expected: expected.into(),
            found,
        };
        if !(self.noise.is_finite() && self.noise > 0.0) {
            return Err(bad(
                "noise".into(),
                "a finite standard deviation above 0",
                format!("{}", self.noise),
            ));
        }
        for (name, v) in [("bias", self.bias), ("drift", self.drift)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(
                    name.into(),
                    "a finite standard deviation, 0 or above",
                    format!("{v}"),
                ));
            }
        }
        if self.reads.is_empty() {
            return Err(bad("reads".into(), "at least one symptom", "none".into()));
        }
        for (i, r) in self.reads.iter().enumerate() {
            if r.symptom >= symptoms {
                return Err(bad(
                    format!("reads[{i}].symptom"),
                    &format!("a symptom's index below {symptoms}"),
                    format!("{}", r.symptom),
                ));
            }
            if std::mem::replace(&mut read[r.symptom], true) {
                return Err(bad(
                    format!("reads[{i}].symptom"),
                    "a symptom no other reading gives",
                    format!("{} a second time", r.symptom),
                ));
            }
            if r.weights.is_empty()
                || r.first
                    .checked_add(r.weights.len())
                    .is_none_or(|end| end > self.samples)
            {
                return Err(bad(
                    format!("reads[{i}].weights"),
                    &format!("weights on the run's {} samples", self.samples),
                    format!("{} from sample {}", r.weights.len(), r.first),
                ));
            }
            if !(r.weights.iter().all(|w| w.is_finite()) && r.slope.is_finite()) {
                return Err(bad(
                    format!("reads[{i}]"),
                    "finite weights and slope",
                    "a number that is not".into(),
                ));
            }
        }
        Ok(())
    }
}
