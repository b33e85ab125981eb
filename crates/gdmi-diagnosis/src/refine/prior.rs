//! The magnitude prior of a hypothesis's evidence: each faulty cause's size an even
//! mixture ([`EARLY`]) of uniform over its range and log-uniform from its detection limit
//! to the range's end — as likely per decade from the smallest fault the detection test
//! sees up, the prior of `evaluate --prior threshold` and of a machine whose faults start
//! small and grow.
//!
//! [`super::fit::occam`] measures the posterior's spread against the uniform prior; the
//! ratio here turns that into the mixture, cause by cause, by integrating the Gaussian
//! posterior of the cause's magnitude against both.

use nalgebra::DMatrix;

/// The share of the prior that is log-uniform from the detection limit (early faults);
/// the rest is uniform over the range. An even mixture scores better than either alone on
/// both scenario priors of `evaluate` (mean log weight of the true set: docs/diagnosis.md).
pub(super) const EARLY: f64 = 0.5;

/// Simpson intervals per integral (even).
const INTERVALS: usize = 64;
/// How far from its fitted magnitude a posterior is integrated, in its spreads.
const REACH: f64 = 8.0;

/// A fit at its magnitudes, as its Occam factor and prior weigh it: the noise-scaled
/// residual's Jacobian `j` in range fractions at the magnitudes `x` (within `bounds`),
/// the least magnitude a fit may take and the detection test's λ* (`lambda`).
pub(super) struct Magnitudes<'a> {
    pub j: &'a DMatrix<f64>,
    pub x: &'a [f64],
    pub bounds: &'a [(f64, f64)],
    pub least: f64,
    pub lambda: f64,
}

/// The log ratio, summed over a fit's causes, of its evidence under the mixed magnitude
/// prior to that under the uniform one of [`super::fit::occam`] (density 1 / (1 − `least`)
/// over the fit's bounds). A cause's detection limit is the size whose signature has the
/// χ² `lambda`, and its posterior spread the marginal of (JᵀJ)⁻¹.
pub(super) fn mixed_prior_ratio(m: &Magnitudes) -> f64 {
    let Magnitudes {
        j,
        x,
        bounds,
        least,
        lambda,
    } = *m;
    let cov = (j.transpose() * j).try_inverse();
    (0..x.len())
        .map(|i| {
            let norm = j.column(i).norm();
            let sigma = cov
                .as_ref()
                .map(|c| c[(i, i)])
                .filter(|v| v.is_finite() && *v > 0.0)
                .map_or(1e3, f64::sqrt);
            one(x[i], sigma, bounds[i], limit(norm, lambda), least)
        })
        .sum()
}

/// A cause's detection limit, a fraction of the way to its range's end: the size whose
/// signature (`norm` per unit fraction) has the χ² `lambda`.
fn limit(norm: f64, lambda: f64) -> f64 {
    if norm > 0.0 {
        lambda.sqrt() / norm
    } else {
        f64::INFINITY
    }
}

/// The sides of healthy a range `(lo, hi)` extends to: each one's sign, end, nearest
/// magnitude and share of the prior.
fn sides(lo: f64, hi: f64) -> Vec<(f64, f64, f64, f64)> {
    if lo >= 0.0 {
        vec![(1.0, hi, lo, 1.0)]
    } else if hi <= 0.0 {
        vec![(-1.0, -lo, -hi, 1.0)]
    } else {
        vec![(1.0, hi, 0.0, 0.5), (-1.0, -lo, 0.0, 0.5)]
    }
}

/// Where a side's log-uniform part starts: at the limit, but within the side (a cause
/// with no limit within its range is drawn near its end).
fn early_start(limit: f64, end: f64, inner: f64) -> f64 {
    (limit * end).clamp(inner.max(1e-12), 0.5 * end)
}

/// The most [`mixed_prior_ratio`] can add for one cause whose signature has `norm` per
/// unit fraction, within `(lo, hi)`, wherever it is fitted and however narrow its
/// posterior: the log-uniform part's density over the uniform's is largest at the side's
/// start `f0`, `share (1 − least) / (f0 ln(end / f0))`. One nat is added for the
/// integrals' own error. A fault set that cannot come near the best with every cause's
/// gain needs no integral.
pub(super) fn most_gain(norm: f64, (lo, hi): (f64, f64), lambda: f64, least: f64) -> f64 {
    let l = limit(norm, lambda);
    let ratio = sides(lo, hi)
        .into_iter()
        .map(|(_, end, inner, share)| {
            let f0 = early_start(l, end, inner);
            share * (1.0 - least) / (f0 * (end / f0).ln())
        })
        .fold(0.0, f64::max);
    (EARLY * ratio + (1.0 - EARLY)).ln() + 1.0
}

/// [`mixed_prior_ratio`] for one cause: fitted at `x`, posterior spread `sigma`, within
/// `(lo, hi)`, detection limit `limit` (a fraction of the way to the range's end).
fn one(x: f64, sigma: f64, (lo, hi): (f64, f64), limit: f64, least: f64) -> f64 {
    let g = |f: f64| (-0.5 * ((f - x) / sigma).powi(2)).exp();
    let uniform = simpson(g, lo.max(x - REACH * sigma), hi.min(x + REACH * sigma)) / (1.0 - least);
    let mut log_uniform = 0.0;
    for (sign, end, inner, share) in sides(lo, hi) {
        let f0 = early_start(limit, end, inner);
        let near = sign * x;
        let (a, b) = (f0.max(near - REACH * sigma), end.min(near + REACH * sigma));
        if a >= b {
            continue;
        }
        let integral = simpson(|u: f64| g(sign * u.exp()), a.ln(), b.ln());
        log_uniform += share * integral / (end / f0).ln();
    }
    let mixed = EARLY * log_uniform + (1.0 - EARLY) * uniform;
    mixed.max(1e-300).ln() - uniform.max(1e-300).ln()
}

/// Simpson's rule for `f` over `[a, b]` (0 when empty).
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let h = (b - a) / INTERVALS as f64;
    let mut s = f(a) + f(b);
    for k in 1..INTERVALS {
        s += f(a + k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;

    const LEAST: f64 = 1e-4;

    #[test]
    fn a_narrow_posterior_takes_the_mixed_density_at_its_magnitude() {
        // Fitted at 0.1 of the way, spread 0.001, limit 0.01: the log-uniform part's
        // density there is 1 / (0.1 ln 100), the uniform part's 1 / (1 - least).
        let got = one(0.1, 1e-3, (LEAST, 1.0), 0.01, LEAST);
        let log_uniform = 1.0 / (0.1 * 100f64.ln());
        let uniform = 1.0 / (1.0 - LEAST);
        let want = ((EARLY * log_uniform + (1.0 - EARLY) * uniform) / uniform).ln();
        assert!((got - want).abs() < 1e-3, "{got} vs {want}");
        // Near the top of the range the log-uniform part is thinner than the uniform.
        assert!(one(0.9, 1e-3, (LEAST, 1.0), 0.01, LEAST) < 0.0);
    }

    #[test]
    fn a_magnitude_below_the_limit_keeps_only_the_uniform_share() {
        // Fitted at a tenth of the limit, ten spreads below it: no early fault is that
        // small, so only the uniform part of the prior explains it.
        let got = one(0.001, 1e-4, (LEAST, 1.0), 0.01, LEAST);
        assert!((got - (1.0 - EARLY).ln()).abs() < 1e-6, "{got}");
    }

    #[test]
    fn a_posterior_wider_than_the_range_is_prior_bound_under_either_prior() {
        let got = one(0.4, 50.0, (LEAST, 1.0), 0.01, LEAST);
        assert!(got.abs() < 1e-2, "{got}");
        // Two-sided: half the early prior each side, the uniform over both sides.
        let narrow = one(-0.2, 1e-3, (-1.0, 1.0), 0.01, LEAST);
        let log_uniform = 0.5 / (0.2 * 100f64.ln());
        let uniform = 1.0 / (1.0 - LEAST);
        let want = ((EARLY * log_uniform + (1.0 - EARLY) * uniform) / uniform).ln();
        assert!((narrow - want).abs() < 1e-3, "{narrow} vs {want}");
    }

    #[test]
    fn no_cause_gains_more_than_the_bound_screening_prunes_by() {
        // Narrow and wide posteriors at, below and above the limit, one- and two-sided:
        // the gain never passes the bound, and for a narrow posterior where the early
        // part starts (the limit, or the least magnitude) it comes within a nat and a
        // half of it.
        let lambda = 25.0;
        for norm in [1e2, 1e3, 1e4, 1e6] {
            let l = limit(norm, lambda);
            for bounds in [(LEAST, 1.0), (-1.0, 1.0), (-0.3, 1.0), (-1.0, -LEAST)] {
                let bound = most_gain(norm, bounds, lambda, LEAST);
                for x in [0.5 * l, l, 1.01 * l, 2.0 * l, 10.0 * l, 0.5, -l, -0.5] {
                    for sigma in [1e-3 * l, 0.1 * l, l, 0.1] {
                        let got = one(x, sigma, bounds, l, LEAST);
                        assert!(
                            got <= bound,
                            "{got} > {bound}: {norm} {bounds:?} {x} {sigma}"
                        );
                    }
                }
            }
            let f0 = early_start(l, 1.0, LEAST);
            let tight = one(1.0001 * f0, 1e-4 * f0, (LEAST, 1.0), l, LEAST);
            let bound = most_gain(norm, (LEAST, 1.0), lambda, LEAST);
            assert!(tight > bound - 1.5, "{tight} vs {bound}");
        }
    }

    #[test]
    fn the_limit_and_spread_come_from_the_jacobian() {
        // One cause whose signature has norm 100 per unit fraction: with λ* = 25 its
        // limit is 0.05 and its spread 0.01; fitted at 0.02 (three spreads below the
        // limit) it is mostly unexplained by the early part.
        let j = DMatrix::from_column_slice(2, 1, &[60.0, 80.0]);
        let at = |x: f64| {
            mixed_prior_ratio(&Magnitudes {
                j: &j,
                x: &[x],
                bounds: &[(LEAST, 1.0)],
                least: LEAST,
                lambda: 25.0,
            })
        };
        let (got, at_limit) = (at(0.02), at(0.06));
        assert!(got < at_limit, "{got} vs {at_limit}");
        assert!(got > (1.0 - EARLY).ln() - 1e-9, "{got}");
        assert!(at_limit > 1.0, "{at_limit}");
    }
}
