//! The numerics the local searches share (gdmi's secant model, the `dls` baseline, the
//! diagnosis fit), written once: search coordinates, forward-difference probes, the
//! damped least-squares step (Levenberg or Marquardt damping, with an active set at
//! bounds), bounded linear least squares, and Broyden's update.

use crate::encoding::Component;
use nalgebra::{DMatrix, DVector};

/// An action in search coordinates: each component's range mapped onto [-1, 1]; angles
/// (`angle` and `sincos` codes) unwrapped next to `near` so that a step across the end
/// of the range continues the turn.
pub fn to_search(components: &[Component], action: &[f64], near: Option<&[f64]>) -> Vec<f64> {
    components
        .iter()
        .zip(action)
        .enumerate()
        .map(|(i, (c, &x))| {
            let u = 2.0 * (x - c.lo) / c.span() - 1.0;
            match (c.period(), near) {
                (Some(period), Some(near)) if near[i].is_finite() => {
                    // One period in search units (the range maps onto a width of 2).
                    let period = 2.0 * period / c.span();
                    u + period * ((near[i] - u) / period).round()
                }
                _ => u,
            }
        })
        .collect()
}

/// The action at search coordinates `at` (not yet projected); angles wrapped back into
/// their range.
pub fn from_search(components: &[Component], at: &[f64]) -> Vec<f64> {
    components
        .iter()
        .zip(at)
        .map(|(c, &u)| {
            let x = c.lo + (u + 1.0) * 0.5 * c.span();
            match c.period() {
                Some(period) => c.lo + (x - c.lo).rem_euclid(period),
                None => x,
            }
        })
        .collect()
}

/// The forward-difference probe of component `k` of `x` by `h` in coordinates bounded
/// by ±1: backward when the forward probe would leave the box, and to the far end of
/// the box when both would (a probe longer than 1, of a rounded action). Returns the
/// probe.
pub fn difference_probe(x: &[f64], k: usize, h: f64) -> Vec<f64> {
    let mut probe = x.to_vec();
    if probe[k] + h <= 1.0 {
        probe[k] += h;
    } else if probe[k] - h >= -1.0 || h <= 1.0 {
        probe[k] -= h;
    } else {
        probe[k] = if probe[k] >= 0.0 { -1.0 } else { 1.0 };
    }
    probe
}

/// The length of a finite-difference probe of `component` in search coordinates: `h`,
/// or the component's [`Component::quantum`] if that is longer (a rounded action
/// changes the plant only by whole steps).
pub fn probe_length(component: &Component, h: f64) -> f64 {
    match component.quantum {
        Some(q) => h.max(2.0 * q / (component.hi - component.lo)),
        None => h,
    }
}

/// The probe from `x` by `step` (search coordinates bounded by ±1, one entry per
/// component of `components`), as a probe along a direction takes it: each component's
/// part as it is, but a rounded action's nonzero part at least one whole step
/// ([`probe_length`]; a shorter one changes nothing the plant sees), backward when
/// forward would leave the box and to its far end when both would, as
/// [`difference_probe`] does.
pub fn direction_probe(x: &[f64], step: &[f64], components: &[Component]) -> Vec<f64> {
    x.iter()
        .zip(step)
        .zip(components)
        .map(|((&c, &d), component)| match component.quantum {
            Some(_) if d != 0.0 => {
                let h = d.signum() * probe_length(component, d.abs());
                if (c + h).abs() <= 1.0 {
                    c + h
                } else if (c - h).abs() <= 1.0 {
                    c - h
                } else if c >= 0.0 {
                    -1.0
                } else {
                    1.0
                }
            }
            _ => c + d,
        })
        .collect()
}

/// How a damped least-squares step is damped: the penalty `sᵀ D s` added to
/// `‖r + J s‖²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Damping {
    /// Levenberg's `D = μ I`: the step shrinks toward the shortest one, in the
    /// coordinates it is taken in (search coordinates make them comparable).
    Levenberg(f64),
    /// Marquardt's `D = λ (diag JᵀJ + MARQUARDT_FLOOR)`: each component damped by its own
    /// curvature, so that its units do not matter.
    Marquardt(f64),
}

/// Added to each diagonal element of `JᵀJ` under Marquardt damping, so that a component
/// the model says nothing about is still damped.
pub const MARQUARDT_FLOOR: f64 = 1e-6;

/// How close to a bound a component counts as sitting on it.
pub const ON_BOUND: f64 = 1e-12;

/// Where a step may go: the present point `x` and a `(lo, hi)` per component.
#[derive(Debug, Clone, Copy)]
pub struct Bounds<'a> {
    pub x: &'a [f64],
    pub bounds: &'a [(f64, f64)],
}

impl Bounds<'_> {
    /// Whether component `k` sits on a bound that `step` pushes it out of.
    fn leaves(&self, k: usize, step: f64) -> bool {
        let (lo, hi) = self.bounds[k];
        (self.x[k] >= hi - ON_BOUND && step > 0.0) || (self.x[k] <= lo + ON_BOUND && step < 0.0)
    }
}

/// The damped least-squares step: `s` minimising `‖r + J s‖² + sᵀ D s` (the
/// Levenberg–Marquardt step of the linear model `r + J s` of a residual). Within
/// `bounds`, a component that sits on a bound and that the step pushes out is held
/// there (an active set, grown until no held component would leave): a projection
/// would cancel its part of the step, and the others must make up for it. Unbounded
/// and under Levenberg damping with no more residuals than components, the step is
/// solved in its minimum-norm form `−Jᵀ (J Jᵀ + μ I)⁻¹ r` (the same step, by the
/// push-through identity, from the smaller system). Zero when every component is held;
/// `None` when the damped system is not positive definite (a singular undamped one, an
/// overflowing Jacobian).
pub fn damped_least_squares(
    j: &DMatrix<f64>,
    r: &[f64],
    damping: Damping,
    within: Option<Bounds<'_>>,
) -> Option<DVector<f64>> {
    let (m, n) = j.shape();
    let r = DVector::from_column_slice(r);
    if let (None, Damping::Levenberg(mu)) = (within, damping) {
        if m <= n {
            let a = j * j.transpose() + DMatrix::identity(m, m) * mu;
            return Some(-(j.transpose() * a.cholesky()?.solve(&r)));
        }
    }
    let jtj = j.transpose() * j;
    let gradient = j.transpose() * &r;
    let mut held = vec![false; n];
    loop {
        let mut a = jtj.clone();
        let mut g = gradient.clone();
        for k in 0..n {
            if held[k] {
                a.row_mut(k).fill(0.0);
                a.column_mut(k).fill(0.0);
                a[(k, k)] = 1.0;
                g[k] = 0.0;
            } else {
                a[(k, k)] += match damping {
                    Damping::Levenberg(mu) => mu,
                    Damping::Marquardt(lambda) => lambda * (jtj[(k, k)] + MARQUARDT_FLOOR),
                };
            }
        }
        let step = -a.cholesky()?.solve(&g);
        let Some(within) = within else {
            return Some(step);
        };
        let mut changed = false;
        for k in 0..n {
            if !held[k] && within.leaves(k, step[k]) {
                held[k] = true;
                changed = true;
            }
        }
        if held.iter().all(|&h| h) {
            return Some(DVector::zeros(n));
        }
        if !changed {
            return Some(step);
        }
    }
}

/// The shortest step Broyden's update learns from.
pub const MIN_SECANT_STEP: f64 = 1e-8;

/// Broyden's rank-one update of the Jacobian `j` of a map from the step `a0 → a1` that
/// moved its value `g0 → g1` (a step shorter than [`MIN_SECANT_STEP`] teaches nothing).
pub fn broyden(j: &mut DMatrix<f64>, a0: &[f64], g0: &[f64], a1: &[f64], g1: &[f64]) {
    let s = DVector::from_iterator(a0.len(), a1.iter().zip(a0).map(|(x, y)| x - y));
    let ss = s.dot(&s);
    if ss < MIN_SECANT_STEP * MIN_SECANT_STEP {
        return;
    }
    let y = DVector::from_iterator(g0.len(), g1.iter().zip(g0).map(|(x, y)| x - y));
    let r = y - &*j * &s;
    *j += r * s.transpose() / ss;
}

/// `min ‖r + J·(x − x0)‖²` over `x` within `bounds`, by an active set: the least-squares
/// point over the free causes, a cause it puts beyond a bound held there and the others
/// solved again (a cause once held is not released: an approximation). Returns `x` and
/// the χ² there.
pub fn bounded_least_squares(
    j: &DMatrix<f64>,
    r: &DVector<f64>,
    x0: &[f64],
    bounds: &[(f64, f64)],
) -> Option<(Vec<f64>, f64)> {
    let k = x0.len();
    let mut x = x0.to_vec();
    let at = |x: &[f64]| -> DVector<f64> {
        r + j * DVector::from_iterator(k, x.iter().zip(x0).map(|(a, b)| a - b))
    };
    let mut free: Vec<usize> = (0..k).collect();
    for _ in 0..=k {
        if free.is_empty() {
            break;
        }
        let jf = j.select_columns(&free);
        let mut a = jf.transpose() * &jf;
        for d in 0..free.len() {
            a[(d, d)] += MARQUARDT_FLOOR * (a[(d, d)] + 1.0);
        }
        let step = a.lu().solve(&(-(jf.transpose() * at(&x))))?;
        let mut clamped = vec![];
        for (c, &slot) in free.iter().enumerate() {
            let (lo, hi) = bounds[slot];
            let v = x[slot] + step[c];
            x[slot] = v.clamp(lo, hi);
            if v < lo || v > hi {
                clamped.push(slot);
            }
        }
        if clamped.is_empty() {
            break;
        }
        free.retain(|s| !clamped.contains(s));
    }
    let chi2 = at(&x).norm_squared();
    Some((x, chi2))
}

#[cfg(test)]
#[path = "numerics_tests.rs"]
mod tests;
