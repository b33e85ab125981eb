//! How the diagnoser reads a cause's magnitude off the net, where a fit starts from,
//! and how log-scores become candidate weights.

use crate::diagnose::Candidate;
use crate::scenario::{self, fraction};
use gdmi_core::encoding::Component;

/// A faulty cause's magnitude as the net reads it, kept within the range and at least
/// the smallest fault magnitude ([`scenario::MAGNITUDE`]) away from healthy.
pub(crate) fn net_fraction(c: &Component, f: f64) -> f64 {
    let (lo, hi) = (fraction(c, c.lo), fraction(c, c.hi));
    let f = f.clamp(lo, hi);
    let least = scenario::MAGNITUDE.0;
    let up = if lo < 0.0 && hi > 0.0 {
        f >= 0.0
    } else {
        hi > 0.0
    };
    if up {
        f.max(least * hi)
    } else {
        f.min(least * lo)
    }
}

/// Where a faulty cause starts: the net's magnitude, at least a tenth of the way to the
/// end of the range it points to (a one-sided range points to its far end).
pub(crate) fn start_fraction(c: &Component, f: f64) -> f64 {
    let (lo, hi) = (fraction(c, c.lo), fraction(c, c.hi));
    let f = f.clamp(lo, hi);
    if f.abs() >= 0.05 {
        return f;
    }
    let up = if lo < 0.0 && hi > 0.0 {
        f >= 0.0
    } else {
        hi > 0.0
    };
    if up {
        (0.1 * hi).max(f)
    } else {
        (0.1 * lo).min(f)
    }
}

/// Turns log-scores into weights that sum to 1.
pub(crate) fn normalise(scored: &mut [(f64, Candidate)]) {
    let top = scored.iter().map(|s| s.0).fold(f64::NEG_INFINITY, f64::max);
    let mut total = 0.0;
    for (s, c) in scored.iter_mut() {
        c.weight = (*s - top).exp();
        total += c.weight;
    }
    for (_, c) in scored.iter_mut() {
        c.weight /= total.max(f64::MIN_POSITIVE);
    }
}
