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
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_the_tables() {
        assert!((normal_quantile(0.975) - 1.959_964).abs() < 1e-5);
        assert!((normal_quantile(0.01) + 2.326_348).abs() < 1e-5);
        // χ² 0.99 quantiles: 6.635 (1), 9.210 (2), 23.209 (10), 37.566 (20).
        for (k, q) in [(1, 6.635), (2, 9.210), (10, 23.209), (20, 37.566)] {
            let got = chi2_quantile(k, 0.99);
            assert!((got - q).abs() / q < 3e-3, "k = {k}: {got} vs {q}");
        }
    }

    #[test]
    fn noisy_healthy_symptoms_exceed_the_threshold_about_alpha_of_the_time() {
        let noise = NoiseModel::independent(vec![0.1, 2.0, 0.5, 0.05, 1.0, 3.0]);
        let clean = [1.0, 20.0, -3.0, 0.2, 7.0, 0.0];
        let t = NoiseModel::threshold(clean.len(), 0.01);
        let mut rng = gdmi_core::rng::stream(3, 0);
        let n = 20_000;
        let alarms = (0..n)
            .filter(|_| {
                let mut y = clean;
                noise.perturb(&mut y, &mut rng);
                noise.chi2(&y, &clean) > t
            })
            .count();
        let rate = alarms as f64 / n as f64;
        // 1 % expected; the binomial standard error at n = 20 000 is 0.07 %.
        assert!((0.0075..0.0125).contains(&rate), "false-alarm rate {rate}");
    }

    /// Three symptoms read off one sensor sampled every second for 100 s — a mean over
    /// 0–20 s, a mean over 10–40 s (sharing 10–20 s with the first) and the value at
    /// 15 s (inside both) — and one symptom of its own.
    fn sensor_model(bias: f64, drift: f64) -> NoiseModel {
        use gdmi_core::features::{Feature, Window};
        let times: Vec<f64> = (0..=100).map(f64::from).collect();
        let window = |a, b| Window {
            from: Some(a),
            to: Some(b),
        };
        let features = [
            (0, Feature::Mean(window(0.0, 20.0))),
            (2, Feature::Mean(window(10.0, 40.0))),
            (3, Feature::At(15.5)),
        ];
        let reads = features
            .iter()
            .map(|(j, f)| {
                let (first, w) = f.weights(&times).unwrap();
                Reading::new(*j, first, w, &times)
            })
            .collect();
        let sensor = Sensor {
            signal: "y".into(),
            noise: 0.3,
            bias,
            drift,
            samples: times.len(),
            reads,
        };
        NoiseModel::with_sensors(&[0.0, 0.2, 0.0, 0.0], vec![sensor]).unwrap()
    }

    #[test]
    fn a_sensors_noise_drawn_per_sample_has_the_covariance_the_model_derives() {
        let noise = sensor_model(0.05, 0.002);
        let c = noise.covariance();
        // The mean over 21 samples with the trapezoid's half weights at its ends:
        // 0.3² (19 + 2·0.25) / 20² plus the bias's 0.05² and the drift at t̄ = 10 s.
        let want = 0.09 * 19.5 / 400.0 + 0.0025 + (0.002f64 * 10.0).powi(2);
        assert!((c[(0, 0)] - want).abs() < 1e-12, "{} vs {want}", c[(0, 0)]);
        assert_eq!(noise.std[1], 0.2, "a symptom of its own keeps its noise");
        assert!(c[(0, 2)] > 0.0 && c[(1, 0)] == 0.0);
        let mut rng = gdmi_core::rng::stream(5, 0);
        let n = 40_000;
        let mut sum = DMatrix::<f64>::zeros(4, 4);
        for _ in 0..n {
            let mut y = [0.0; 4];
            noise.perturb(&mut y, &mut rng);
            let v = DVector::from_row_slice(&y);
            sum += &v * v.transpose();
        }
        let empirical = sum / n as f64;
        for i in 0..4 {
            for j in 0..4 {
                let r = (empirical[(i, j)] - c[(i, j)]) / (c[(i, i)] * c[(j, j)]).sqrt();
                // The standard error of a correlation at n = 40 000 is 0.005.
                assert!(
                    r.abs() < 0.025,
                    "({i}, {j}): {} vs {}",
                    empirical[(i, j)],
                    c[(i, j)]
                );
            }
        }
    }

    #[test]
    fn the_test_in_whitened_units_keeps_its_false_alarm_rate_under_shared_noise() {
        // A bias as large as the white noise correlates the readings strongly: tested as
        // if independent they alarm far more often than asked; whitened, at the rate asked.
        let noise = sensor_model(0.3, 0.0);
        let independent = NoiseModel::independent(noise.std.clone());
        let clean = [1.0, 2.0, 3.0, 4.0];
        let t = NoiseModel::threshold(4, 0.01);
        let mut rng = gdmi_core::rng::stream(6, 0);
        let n = 20_000;
        let (mut whitened, mut diagonal) = (0, 0);
        for _ in 0..n {
            let mut y = clean;
            noise.perturb(&mut y, &mut rng);
            whitened += usize::from(noise.chi2(&y, &clean) > t);
            diagonal += usize::from(independent.chi2(&y, &clean) > t);
        }
        let (w, d) = (whitened as f64 / n as f64, diagonal as f64 / n as f64);
        assert!((0.0075..0.0125).contains(&w), "whitened: {w}");
        assert!(d > 0.03, "as if independent: {d}");
    }

    #[test]
    fn sensors_that_cannot_be_measured_in_or_disagree_with_the_noise_are_refused() {
        let good = sensor_model(0.0, 0.0);
        assert_eq!(good.check(4), Ok(()));
        let mut twice = good.sensors[0].clone();
        let again = Reading {
            symptom: 1,
            ..twice.reads[0].clone()
        };
        twice.reads.push(again);
        let e = NoiseModel::with_sensors(&[0.0; 4], vec![twice.clone()]).unwrap_err();
        assert_eq!(
            e.field, "noise.sensors",
            "the same samples read the same way: {e}"
        );
        // Whatever the noise: the factorisation's last pivot is rounding, not always 0.
        for noise in [0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 0.9, 1.3, 2.0, 3.0, 7.7] {
            let s = Sensor {
                noise,
                ..twice.clone()
            };
            let e = NoiseModel::with_sensors(&[0.0; 4], vec![s]).unwrap_err();
            assert_eq!(e.field, "noise.sensors", "noise {noise}: {e}");
        }
        // A hostile model file's reading that ends past the end of the addresses.
        let mut far = good.sensors[0].clone();
        far.reads[0].first = usize::MAX;
        let e = NoiseModel::with_sensors(&[1.0; 4], vec![far]).unwrap_err();
        assert_eq!(e.field, "noise.sensors[0].reads[0].weights");
        let mut moved = good.clone();
        moved.std[2] *= 1.5;
        assert_eq!(moved.check(4).unwrap_err().field, "noise.std[2]");
        let mut read_twice = good.sensors[0].clone();
        read_twice.reads[1].symptom = 0;
        let e = NoiseModel::with_sensors(&[1.0; 4], vec![read_twice]).unwrap_err();
        assert_eq!(e.field, "noise.sensors[0].reads[1].symptom");
        let mut beyond = good.sensors[0].clone();
        beyond.samples = 30;
        let e = NoiseModel::with_sensors(&[1.0; 4], vec![beyond]).unwrap_err();
        assert_eq!(e.field, "noise.sensors[0].reads[1].weights");
        // Round trip through the model file's JSON.
        let json = serde_json::to_string(&good).unwrap();
        let back: NoiseModel = serde_json::from_str(&json).unwrap();
        assert_eq!(back, good);
        assert_eq!(
            back.chi2(&[1.0, 0.0, 0.0, 0.0], &[0.0; 4]),
            good.chi2(&[1.0, 0.0, 0.0, 0.0], &[0.0; 4])
        );
    }
}
