//! The harder scenario prior of `evaluate --scenarios --prior threshold`: faults drawn
//! from each cause's detection limit up, log-uniformly, so that small faults — where early
//! fault detection lives — are as frequent as large ones, and results reported by how
//! far above its limit a scenario's smallest fault lies.
//!
//! The **detection limit** of a cause (on one side of healthy) is the size, as a fraction
//! of the way from healthy to that end of its range, at which the detection test fires on
//! half of the noisy measurements: the noise-free symptoms' χ² distance from the healthy
//! machine's reaches λ*, the non-centrality at which the non-central χ² with one degree of
//! freedom per symptom has its median at the test's threshold. It is found on the plant
//! by bisection (in log size), so it holds for the machine as it responds, not for a
//! linearisation; a cause that does not reach λ* within its range has no limit (`None`):
//! its faults are drawn at full size and land in the lowest band.

use crate::scenario::{self, fraction, healthy, Scenario};
use crate::simulate::Simulator;
use crate::train::DiagnosisModel;
use gdmi_core::encoding::Component;
use gdmi_core::rng::Rng;
use gdmi_plant::PlantError;
use rand::seq::index::sample;
use rand::Rng as _;

/// The bands results are reported in: a scenario's smallest fault over its cause's
/// detection limit, below 2, 2 to 10, above 10.
pub const BANDS: [(&str, f64, f64); 3] = [
    ("below 2x", 0.0, 2.0),
    ("2x to 10x", 2.0, 10.0),
    ("above 10x", 10.0, f64::INFINITY),
];

/// Bisection steps on a limit's log size (from 1e-6 of the range to all of it: a
/// relative precision of about 1e-5).
const BISECTIONS: usize = 24;
/// The smallest size a limit is looked for at, as a fraction of the way to the range's
/// end.
const SMALLEST: f64 = 1e-6;

/// Each cause's detection limit on each side of healthy (`[toward lo, toward hi]`), as a
/// fraction of the way from healthy to that end; `None` where the range does not extend
/// that way, or no fault within it is detectable.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DetectionLimits {
    pub sides: Vec<[Option<f64>; 2]>,
    /// λ*: the noise-free χ² a fault at its limit shows.
    pub lambda: f64,
    /// Plant calls the bisections took.
    pub plant_calls: usize,
}

/// The median of the non-central χ² with `k` degrees of freedom and non-centrality
/// `lambda` (Patnaik's scaled central χ², its median by Wilson–Hilferty).
pub fn noncentral_chi2_median(k: f64, lambda: f64) -> f64 {
    let c = (k + 2.0 * lambda) / (k + lambda);
    let nu = (k + lambda).powi(2) / (k + 2.0 * lambda);
    let a = 2.0 / (9.0 * nu);
    c * nu * (1.0 - a).powi(3)
}

/// λ* such that the non-central χ² (`k` degrees of freedom) has its median at
/// `threshold` (0 when the central one's already is).
pub fn lambda_for_median(k: f64, threshold: f64) -> f64 {
    if noncentral_chi2_median(k, 0.0) >= threshold {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, threshold.max(1.0));
    while noncentral_chi2_median(k, hi) < threshold {
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if noncentral_chi2_median(k, mid) < threshold {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

impl DetectionLimits {
    /// The limits of `model`'s detection test on the plant `sim` (its noise model and
    /// threshold, its healthy symptoms).
    pub fn measure(
        sim: &mut Simulator<'_>,
        causes: &[Component],
        model: &DiagnosisModel,
    ) -> Result<Self, PlantError> {
        let k = model.nominal.len() as f64;
        let lambda = lambda_for_median(k, model.threshold);
        let mut calls = 0;
        let nominal = scenario::nominal(causes);
        let mut chi2_at = |i: usize, end: f64, m: f64| -> Result<f64, PlantError> {
            let mut x = nominal.clone();
            x[i] = nominal[i] + m * (end - nominal[i]);
            let y = sim.run(&x, &mut calls)?;
            Ok(model.noise.chi2(&y, &model.nominal))
        };
        let mut sides = vec![];
        for (i, c) in causes.iter().enumerate() {
            let h = healthy(c);
            let mut pair = [None, None];
            for (side, end) in [c.lo, c.hi].into_iter().enumerate() {
                if end == h {
                    continue;
                }
                // The largest size the plant runs (a machine that fails at the very end of
                // a range, a tank run dry, is searched below it); none detectable: no limit.
                let mut top = 1.0;
                let reached = loop {
                    match chi2_at(i, end, top) {
                        Ok(chi2) => break chi2 >= lambda,
                        Err(e) if top < 1e-3 => return Err(e),
                        Err(_) => top *= 0.5,
                    }
                };
                if !reached {
                    continue;
                }
                let (mut lo, mut hi) = (SMALLEST.ln(), top.ln());
                if chi2_at(i, end, SMALLEST)? >= lambda {
                    pair[side] = Some(SMALLEST);
                    continue;
                }
                for _ in 0..BISECTIONS {
                    let mid = 0.5 * (lo + hi);
                    if chi2_at(i, end, mid.exp())? < lambda {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                pair[side] = Some(hi.exp());
            }
            sides.push(pair);
        }
        Ok(DetectionLimits {
            sides,
            lambda,
            plant_calls: calls,
        })
    }

    /// A scenario of the threshold prior with exactly `count` faults (at most the number
    /// of causes; the count is drawn from [`scenario::FAULT_COUNT_PRIOR`] by
    /// [`Scenario::feasible_by`]): distinct faulty causes, each on a side of healthy its
    /// range extends to (either, at random, when both), its size log-uniform from the
    /// side's limit to the range's end (the full size when the side has no limit).
    pub fn with_count(&self, causes: &[Component], count: usize, rng: &mut Rng) -> Scenario {
        let count = count.min(causes.len());
        let mut values = scenario::nominal(causes);
        let mut faulty = sample(rng, causes.len(), count).into_vec();
        faulty.sort_unstable();
        for &i in &faulty {
            let c = &causes[i];
            let h = values[i];
            let open = [c.lo < h, c.hi > h];
            let side = match open {
                [true, true] => usize::from(rng.gen_bool(0.5)),
                [false, true] => 1,
                _ => 0,
            };
            let end = if side == 1 { c.hi } else { c.lo };
            let m = match self.sides[i][side] {
                Some(limit) if limit < 1.0 => (limit.ln() * (1.0 - rng.gen::<f64>())).exp(),
                _ => 1.0,
            };
            values[i] = h + m * (end - h);
        }
        Scenario {
            causes: values,
            faulty,
        }
    }

    /// How far above its detection limit each faulty cause of `s` lies (its size over
    /// the limit of its side; 0 where the side has none), the smallest of them: the
    /// scenario's band. `None` for the healthy machine.
    pub fn ratio(&self, causes: &[Component], s: &Scenario) -> Option<f64> {
        s.faulty
            .iter()
            .map(|&i| {
                let c = &causes[i];
                let f = fraction(c, s.causes[i]);
                let (side, end) = if f >= 0.0 { (1, c.hi) } else { (0, c.lo) };
                let reach = fraction(c, end).abs();
                match self.sides[i][side] {
                    Some(limit) if reach > 0.0 => f.abs() / reach / limit,
                    _ => 0.0,
                }
            })
            .reduce(f64::min)
    }
}

/// The band `ratio` falls in ([`BANDS`]).
pub fn band(ratio: f64) -> usize {
    BANDS
        .iter()
        .position(|&(_, lo, hi)| ratio >= lo && ratio < hi)
        .unwrap_or(BANDS.len() - 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn the_noncentral_median_matches_simulated_draws() {
        let mut rng = gdmi_core::rng::stream(5, 0);
        for (k, lambda) in [(27usize, 20.0), (8, 5.0), (27, 0.0), (3, 40.0)] {
            let shift = (lambda / k as f64).sqrt();
            let mut draws: Vec<f64> = (0..20_000)
                .map(|_| {
                    (0..k)
                        .map(|_| {
                            let n: f64 = StandardNormal.sample(&mut rng);
                            (n + shift).powi(2)
                        })
                        .sum()
                })
                .collect();
            draws.sort_by(f64::total_cmp);
            let median = draws[draws.len() / 2];
            let approx = noncentral_chi2_median(k as f64, lambda);
            assert!(
                (approx - median).abs() < 0.02 * median,
                "{k} {lambda}: {approx} {median}"
            );
        }
        // λ* puts the median at the threshold.
        let t = crate::noise::chi2_quantile(27, 0.99);
        let l = lambda_for_median(27.0, t);
        assert!((noncentral_chi2_median(27.0, l) - t).abs() < 1e-9);
        assert!(l > 10.0 && l < t, "{l}");
    }

    #[test]
    fn sizes_are_log_uniform_from_the_limit_and_bands_follow_them() {
        let causes = vec![
            Component::linear("leak", "1", 0.0, 1.0),
            Component::linear("bias", "cm", -2.0, 2.0),
        ];
        let limits = DetectionLimits {
            sides: vec![[None, Some(0.01)], [Some(0.1), Some(0.001)]],
            lambda: 20.0,
            plant_calls: 0,
        };
        let mut rng = gdmi_core::rng::stream(9, 0);
        let mut by_band = [0usize; 3];
        let mut logs = vec![];
        for _ in 0..20_000 {
            let s = limits.with_count(&causes, 1, &mut rng);
            let i = s.faulty[0];
            let f = fraction(&causes[i], s.causes[i]);
            if i == 0 {
                assert!((0.01 - 1e-12..=1.0).contains(&f), "{f}");
                logs.push((f / 0.01).ln() / (1.0f64 / 0.01).ln());
            } else {
                // Either side of 0, from its own limit (fractions of half the range).
                let reach = 0.5;
                let limit = if f < 0.0 { 0.1 } else { 0.001 };
                assert!(f.abs() / reach >= limit - 1e-12, "{f}");
            }
            let r = limits.ratio(&causes, &s).unwrap();
            assert!(r >= 1.0 - 1e-9, "{r}");
            by_band[band(r)] += 1;
        }
        // log-uniform: the log size's position is uniform in [0, 1].
        logs.sort_by(f64::total_cmp);
        for q in [0.1, 0.5, 0.9] {
            let got = logs[(q * logs.len() as f64) as usize];
            assert!((got - q).abs() < 0.02, "{q}: {got}");
        }
        assert!(by_band.iter().all(|&b| b > 1000), "{by_band:?}");
        // A side without a limit draws the full size, in the lowest band.
        let none = DetectionLimits {
            sides: vec![[None, None], [None, None]],
            lambda: 20.0,
            plant_calls: 0,
        };
        let s = none.with_count(&causes, 1, &mut rng);
        assert_eq!(none.ratio(&causes, &s), Some(0.0));
        assert_eq!(band(0.0), 0);
        assert_eq!(band(2.0), 1);
        assert_eq!(band(1e9), 2);
        assert_eq!(
            limits.ratio(
                &causes,
                &Scenario {
                    causes: vec![0.0, 0.0],
                    faulty: vec![]
                }
            ),
            None
        );
    }
}
