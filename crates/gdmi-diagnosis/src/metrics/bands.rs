//! The figures of `evaluate --scenarios --prior threshold`, by band: how the diagnoser
//! does on faults near their detection limit and far above it ([`crate::threshold`]).

use super::{group_of, grouped, ScenarioRun};
use crate::diagnose::Diagnoser;
use crate::scenario::fraction;
use crate::threshold::{band, DetectionLimits, BANDS};
use gdmi_core::problem::Problem;
use serde::Serialize;

/// A cause the top candidate names at least this far from healthy (a fraction of its
/// range) while it is healthy is a phantom.
pub const PHANTOM: f64 = 0.10;
/// A diagnosis that gives a wrong fault set more than this weight is confidently wrong.
pub const CONFIDENT: f64 = 0.9;
/// Weight bins of the calibration error.
pub const CALIBRATION_BINS: usize = 10;

/// The figures of the faulty scenarios of one band. Fault sets are compared up to
/// exchanging causes within the model's ambiguity groups throughout. Rates are fractions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandMetrics {
    /// `below 2x`, `2x to 10x`, `above 10x`, or `at least 2x` (the two upper together).
    pub band: String,
    /// Diagnosed scenarios of the band, and of them those of 1, 2 and 3 faults.
    pub scenarios: usize,
    /// Scenarios of the band whose symptoms could not be simulated (in no figure).
    pub plant_failures: usize,
    pub by_fault_count: [usize; 3],
    pub detection_rate: f64,
    /// Single faults whose top candidate is the true cause (or one of its group).
    pub top1_single_group: f64,
    /// Double faults whose true pair is among the top three candidates.
    pub top3_double_group: f64,
    /// Mean weight the diagnoses give the true fault set.
    pub true_weight_mean: f64,
    /// Expected calibration error: over every candidate reported, binned by weight
    /// ([`CALIBRATION_BINS`]), the gap between a bin's mean weight and how often its
    /// candidates are the true set, weighted by the bin's share.
    pub calibration_error: f64,
    /// Scenarios whose top candidate names a healthy cause at least [`PHANTOM`] of its
    /// range from healthy (not one grouped with a truly faulty cause).
    pub phantom_rate: f64,
    /// Scenarios whose diagnosis gives a wrong fault set more than [`CONFIDENT`] weight.
    pub confident_wrong_rate: f64,
}

/// The figures of `runs` by band of `limits`, then for the two upper bands together.
pub fn by_band(
    problem: &Problem,
    diagnoser: &Diagnoser,
    runs: &[ScenarioRun],
    limits: &DetectionLimits,
) -> Vec<BandMetrics> {
    let causes = problem.actions.components();
    let group_of = group_of(diagnoser.model(), causes.len());
    let mut tallies = vec![Tally::default(); BANDS.len() + 1];
    for (s, run) in runs {
        let Some(ratio) = limits.ratio(causes, s) else {
            continue;
        };
        let b = band(ratio);
        let tallied = [Some(b), (b > 0).then_some(BANDS.len())];
        let Some((d, _)) = run else {
            for t in tallied.into_iter().flatten() {
                tallies[t].failures += 1;
            }
            continue;
        };
        let truth = grouped(&group_of, &s.faulty);
        let right = |set: &[usize]| grouped(&group_of, set) == truth;
        for t in tallied.into_iter().flatten() {
            let t = &mut tallies[t];
            t.scenarios += 1;
            t.by_count[s.faulty.len().clamp(1, 3) - 1] += 1;
            t.detected += usize::from(d.detected);
            let sets: Vec<&[usize]> = d.candidates.iter().map(|c| c.faulty.as_slice()).collect();
            match s.faulty.len() {
                1 => t.top1 += usize::from(sets.first().is_some_and(|&c| right(c))),
                2 => t.top3 += usize::from(sets.iter().take(3).any(|&c| right(c))),
                _ => {}
            }
            let mut true_weight = 0.0;
            for c in &d.candidates {
                let ok = right(&c.faulty);
                true_weight += if ok { c.weight } else { 0.0 };
                let bin = ((c.weight * CALIBRATION_BINS as f64) as usize).min(CALIBRATION_BINS - 1);
                t.bins[bin].0 += 1;
                t.bins[bin].1 += c.weight;
                t.bins[bin].2 += usize::from(ok);
                if !ok && c.weight > CONFIDENT {
                    t.confident_wrong += 1;
                }
            }
            t.true_weight += true_weight;
            if let Some(top) = d.candidates.first() {
                let faulty_groups: Vec<usize> = s.faulty.iter().map(|&i| group_of[i]).collect();
                let phantom = top.faulty.iter().any(|&i| {
                    !s.faulty.contains(&i)
                        && !faulty_groups.contains(&group_of[i])
                        && fraction(&causes[i], top.causes[i]).abs() >= PHANTOM
                });
                t.phantoms += usize::from(phantom);
            }
        }
    }
    let names = BANDS.iter().map(|b| b.0).chain(["at least 2x"]);
    tallies
        .iter()
        .zip(names)
        .map(|(t, name)| t.metrics(name))
        .collect()
}

#[derive(Debug, Clone, Default)]
struct Tally {
    scenarios: usize,
    failures: usize,
    by_count: [usize; 3],
    detected: usize,
    top1: usize,
    top3: usize,
    true_weight: f64,
    /// Per weight bin: candidates, their weights' sum, how many are the true set.
    bins: [(usize, f64, usize); CALIBRATION_BINS],
    phantoms: usize,
    confident_wrong: usize,
}

impl Tally {
    fn metrics(&self, band: &str) -> BandMetrics {
        let rate = |a: usize, b: usize| {
            if b == 0 {
                f64::NAN
            } else {
                a as f64 / b as f64
            }
        };
        let candidates: usize = self.bins.iter().map(|b| b.0).sum();
        let calibration_error = if candidates == 0 {
            f64::NAN
        } else {
            self.bins
                .iter()
                .filter(|b| b.0 > 0)
                .map(|&(n, w, ok)| {
                    (n as f64 / candidates as f64) * (w / n as f64 - ok as f64 / n as f64).abs()
                })
                .sum()
        };
        BandMetrics {
            band: band.to_string(),
            scenarios: self.scenarios,
            plant_failures: self.failures,
            by_fault_count: self.by_count,
            detection_rate: rate(self.detected, self.scenarios),
            top1_single_group: rate(self.top1, self.by_count[0]),
            top3_double_group: rate(self.top3, self.by_count[1]),
            true_weight_mean: if self.scenarios == 0 {
                f64::NAN
            } else {
                self.true_weight / self.scenarios as f64
            },
            calibration_error,
            phantom_rate: rate(self.phantoms, self.scenarios),
            confident_wrong_rate: rate(self.confident_wrong, self.scenarios),
        }
    }
}
