//! How one diagnosis scores against its scenario: the top candidate's magnitude error,
//! the weight given the true fault set, and the error the symptoms can actually show.

use crate::diagnose::Diagnosis;
use crate::scenario::{fraction, Scenario};
use gdmi_core::encoding::Component;

/// The top candidate's error on each cause of scenario `s` (signed range fractions,
/// the unit of `rmse_pct`); `None` when the diagnosis has no candidate.
pub fn top_error(causes: &[Component], s: &Scenario, d: &Diagnosis) -> Option<Vec<f64>> {
    let top = d.candidates.first()?;
    Some(
        causes
            .iter()
            .enumerate()
            .map(|(i, c)| fraction(c, top.causes[i]) - fraction(c, s.causes[i]))
            .collect(),
    )
}

/// The weight diagnosis `d` gives the true fault set of `s` (0 when it is not a
/// candidate).
pub fn true_set_weight(s: &Scenario, d: &Diagnosis) -> f64 {
    d.candidates
        .iter()
        .find(|c| c.faulty == s.faulty)
        .map_or(0.0, |c| c.weight)
}

/// Scores the ambiguity groups of `d` as groups: `e` (the top candidate's error, signed
/// range fractions) loses its component along each direction the symptoms cannot see —
/// the difference between the top candidate and another candidate that fits as well (χ²
/// within 1) and differs from it only by causes of one reported group. What is left is
/// the error in the observable combination (on the three-tank, `leak2 − 0.6·clog20`).
pub fn observable_error(causes: &[Component], d: &Diagnosis, e: &mut [f64]) {
    let Some(top) = d.candidates.first() else {
        return;
    };
    let frac =
        |v: &[f64]| -> Vec<f64> { causes.iter().zip(v).map(|(c, &x)| fraction(c, x)).collect() };
    let at = frac(&top.causes);
    for g in &d.ambiguity_groups {
        let alike = d.candidates.iter().skip(1).find(|c| {
            c.residual <= top.residual + 1.0
                && c.faulty
                    .iter()
                    .filter(|i| !top.faulty.contains(i))
                    .chain(top.faulty.iter().filter(|i| !c.faulty.contains(i)))
                    .all(|i| g.contains(i))
        });
        let Some(other) = alike else { continue };
        let dir: Vec<f64> = frac(&other.causes)
            .iter()
            .zip(&at)
            .map(|(a, b)| a - b)
            .collect();
        let norm2: f64 = dir.iter().map(|x| x * x).sum();
        if norm2 < 1e-12 {
            continue;
        }
        let along: f64 = e.iter().zip(&dir).map(|(a, b)| a * b).sum::<f64>() / norm2;
        for (e, d) in e.iter_mut().zip(&dir) {
            *e -= along * d;
        }
    }
}
