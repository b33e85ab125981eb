//! Screening from a converged fit: which fault sets could explain the symptoms — its
//! neighbours (one cause added, removed or swapped), or every set of the model's
//! hypotheses — predicted from one probe per cause it does not hold and the
//! linearised residual.

use super::fit::{occam, Fit};
use super::prior::{most_gain, Magnitudes};
use super::residuals::{fault_bounds, Residuals};
use crate::scenario::{self, fraction};
use crate::train::log_prior;
use gdmi_core::encoding::Component;
use gdmi_core::numerics::bounded_least_squares;
use nalgebra::{DMatrix, DVector};

/// A fault set to try as the linearised residual predicts its fit: the range fractions
/// of its causes to start from, the Jacobian there (the screened columns), the score (as
/// [`Fit::score`]) and the χ².
pub(super) struct Neighbour {
    pub(super) faulty: Vec<usize>,
    pub(super) x: Vec<f64>,
    pub(super) jac: DMatrix<f64>,
    pub(super) score: f64,
    /// The χ² the linearised fit predicts.
    pub(super) chi2: f64,
}

/// The most faulty causes a neighbour holds (as the scenarios' mix).
const MOST_FAULTS: usize = 3;

/// Which fault sets a screening predicts.
#[derive(Clone, Copy, Debug)]
pub(super) enum Reach {
    /// The neighbours: one cause added (up to [`MOST_FAULTS`]), removed or swapped.
    Neighbours,
    /// Every other set of as many causes as the model's classes hold (at most three),
    /// but those whose score cannot reach `floor` even with their causes' largest prior
    /// gains ([`most_gain`]).
    EverySet { floor: f64 },
}

/// Probe of a cause a misfit does not hold, as a fraction of its range: a secant over
/// the magnitudes faults take rather than a tangent at healthy.
const SCREEN_STEP: f64 = 0.1;

/// Screens from a converged fit `top`: one probe of each cause it does not hold gives the
/// whole Jacobian at its point (its own columns are the fit's), and the linearised
/// residual predicts, without a call, how well each fault set of `reach` (the
/// neighbours, or every set, two or three changes off too) could explain the symptoms,
/// and from which magnitudes to start it. Returns the sets best predicted first (by fit
/// and prior), or `None` when the budget cannot pay for the probes.
pub(super) fn screen(
    res: &mut Residuals<'_, '_>,
    causes: &[Component],
    top: &Fit,
    calls: &mut usize,
    reach: Reach,
) -> Option<Vec<Neighbour>> {
    let n = causes.len();
    let k = top.faulty.len();
    let (r0, jac) = (top.r.as_ref()?, top.jac.as_ref()?);
    if res.left < n - k + 1 {
        return None;
    }
    let base: Vec<f64> = causes
        .iter()
        .zip(&top.v)
        .map(|(c, &v)| fraction(c, v))
        .collect();
    let mut cols: Vec<Option<DVector<f64>>> = vec![None; n];
    for (slot, &i) in top.faulty.iter().enumerate() {
        cols[i] = Some(jac.column(slot).into_owned());
    }
    for i in 0..n {
        if cols[i].is_some() {
            continue;
        }
        let mut set = top.faulty.clone();
        set.push(i);
        set.sort_unstable();
        // Towards the end of the range away from healthy (the far end of a two-sided one).
        let (lo, hi) = (
            fraction(&causes[i], causes[i].lo),
            fraction(&causes[i], causes[i].hi),
        );
        let end = if hi > 0.0 { hi } else { lo };
        let mut x: Vec<f64> = set
            .iter()
            .map(|&j| if j == i { SCREEN_STEP * end } else { base[j] })
            .collect();
        let (rh, _) = res.at(&set, &mut x, calls)?;
        // A probe projected back onto the feasible set (a fault budget) may have moved
        // the held causes too: their share, from their known columns, is taken out.
        let mut rest = rh - r0;
        let mut h = 0.0;
        for (slot, &j) in set.iter().enumerate() {
            let moved = x[slot] - base[j];
            if j == i {
                h = moved;
            } else if let Some(col) = &cols[j] {
                rest -= col * moved;
            }
        }
        if h.abs() > 1e-9 {
            cols[i] = Some(rest / h);
        }
    }
    let (sets, floor): (Vec<Vec<usize>>, _) = match reach {
        Reach::Neighbours => (
            neighbours(&top.faulty, n, &(0..n).collect::<Vec<_>>())
                .into_iter()
                .chain((0..k).filter(|_| k > 1).map(|d| {
                    let mut s = top.faulty.clone();
                    s.remove(d);
                    s
                }))
                .collect(),
            None,
        ),
        // The model's own hypotheses but healthy (a fit of its own) and the best.
        Reach::EverySet { floor } => (
            scenario::hypotheses(n, crate::train::max_faults(n))
                .into_iter()
                .filter(|s| !s.is_empty() && *s != top.faulty)
                .collect(),
            Some(floor),
        ),
    };
    // The most each cause's magnitude prior can add to a set's score.
    let gain: Vec<f64> = match floor {
        None => vec![],
        Some(_) => (0..n)
            .map(|i| match &cols[i] {
                Some(c) => most_gain(
                    c.norm(),
                    fault_bounds(causes, &[i], res.least)[0],
                    res.lambda,
                    res.least,
                ),
                None => f64::INFINITY,
            })
            .collect(),
    };
    let mut ranked: Vec<Neighbour> = sets
        .into_iter()
        .filter_map(|set| {
            let (x, chi2, j) = predict(causes, &cols, &base, r0, &top.faulty, &set, res.least)?;
            // The Occam factor is at most 0 but for the mixed prior's gain: a set below
            // `floor` even with its causes' largest gains is left out without its
            // integrals.
            if let Some(floor) = floor {
                let bound = log_prior(set.len(), n) + set.iter().map(|&i| gain[i]).sum::<f64>();
                if bound - 0.5 * chi2 < floor {
                    return None;
                }
            }
            let bounds = fault_bounds(causes, &set, res.least);
            let occam = occam(&Magnitudes {
                j: &j,
                x: &x,
                bounds: &bounds,
                least: res.least,
                lambda: res.lambda,
            });
            let score = log_prior(set.len(), n) + occam - 0.5 * chi2;
            Some(Neighbour {
                faulty: set,
                x,
                jac: j,
                score,
                chi2,
            })
        })
        .collect();
    ranked.sort_by(|a, b| b.score.total_cmp(&a.score));
    Some(ranked)
}

/// The linearised fit of the fault set `set` from the point `base` (every cause's range
/// fraction; `r0` its residual, `cols` the Jacobian's columns): the causes of `held` not
/// in `set` return to healthy, those of `set` move to the least-squares point, a cause
/// that leaves its bounds held there and the others solved again (an active-set
/// approximation of bounded least squares: a cause once held is not released). Returns
/// their fractions, the predicted χ² and the set's Jacobian.
fn predict(
    causes: &[Component],
    cols: &[Option<DVector<f64>>],
    base: &[f64],
    r0: &DVector<f64>,
    held: &[usize],
    set: &[usize],
    least: f64,
) -> Option<(Vec<f64>, f64, DMatrix<f64>)> {
    let mut r = r0.clone();
    for &i in held.iter().filter(|i| !set.contains(i)) {
        r -= cols[i].as_ref()? * base[i];
    }
    let bounds = fault_bounds(causes, set, least);
    let mut j = DMatrix::zeros(r.len(), set.len());
    for (c, &i) in set.iter().enumerate() {
        j.set_column(c, cols[i].as_ref()?);
    }
    let x0: Vec<f64> = set.iter().map(|&i| base[i]).collect();
    let (x, chi2) = bounded_least_squares(&j, &r, &x0, &bounds)?;
    Some((x, chi2, j))
}

/// Fault sets next to `set`: one of `suspects` added (up to [`MOST_FAULTS`]), then one of
/// the set's causes swapped for one of `suspects`.
pub(super) fn neighbours(set: &[usize], n: usize, suspects: &[usize]) -> Vec<Vec<usize>> {
    let mut out = vec![];
    let others = suspects
        .iter()
        .copied()
        .filter(|c| !set.contains(c) && *c < n);
    if set.len() < MOST_FAULTS {
        for c in others.clone() {
            let mut s = set.to_vec();
            s.push(c);
            s.sort_unstable();
            out.push(s);
        }
    }
    for c in others {
        for k in 0..set.len() {
            let mut s = set.to_vec();
            s[k] = c;
            s.sort_unstable();
            out.push(s);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SMALLEST_FAULT as FLOOR;

    fn unit(name: &str) -> Component {
        Component::linear(name, "1", 0.0, 1.0)
    }

    #[test]
    fn the_linear_prediction_is_the_bounded_least_squares_point() {
        let causes = [unit("a"), unit("b"), unit("c")];
        let col = |v: [f64; 3]| Some(DVector::from_column_slice(&v));
        let cols = vec![
            col([1.0, 0.0, 1.0]),
            col([0.0, 2.0, 0.0]),
            col([0.0, 0.0, 1.0]),
        ];
        // At `base` (c at 0.5) the residual is r0. Swapping c for {a, b}: c back to
        // healthy takes 0.5 off the last symptom, r = (-0.3, -0.4, -0.3), which a = 0.3
        // and b = 0.2 explain exactly.
        let base = [0.0, 0.0, 0.5];
        let r0 = DVector::from_column_slice(&[-0.3, -0.4, 0.2]);
        let (x, chi2, _) = predict(&causes, &cols, &base, &r0, &[2], &[0, 1], FLOOR).unwrap();
        assert!((x[0] - 0.3).abs() < 1e-6, "{x:?}");
        assert!((x[1] - 0.2).abs() < 1e-6, "{x:?}");
        assert!(chi2 < 1e-9, "{chi2}");
        // A cause pushed past its bound is held there and the others solved again: a
        // wants 1.5, stays at 1, and leaves (-2, 0, 1) unexplained.
        let far = DVector::from_column_slice(&[-3.0, -0.4, 0.0]);
        let (x, chi2, _) = predict(&causes, &cols, &[0.0; 3], &far, &[], &[0, 1], FLOOR).unwrap();
        assert_eq!(x[0], 1.0);
        assert!((x[1] - 0.2).abs() < 1e-6, "{x:?}");
        assert!((chi2 - (4.0 + 1.0)).abs() < 1e-6, "{chi2}");
        // A faulty cause stays at least the floor from healthy: a set keeps its causes.
        let none = DVector::from_column_slice(&[0.0, -0.4, 0.0]);
        let (x, _, _) = predict(&causes, &cols, &[0.0; 3], &none, &[], &[0, 1], FLOOR).unwrap();
        assert!((x[0] - FLOOR).abs() < 1e-12, "{x:?}");
    }
}
