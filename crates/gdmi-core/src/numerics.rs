//! The numerics the local searches share (gdmi's secant model, the `dls` baseline, the
//! diagnosis fit), written once: search coordinates, forward-difference probes, damped
//! least-squares steps (the minimum-norm secant step, Gauss–Newton with an active set
//! in the box, Levenberg–Marquardt with an active set at general bounds), bounded
//! linear least squares, and Broyden's update.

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
/// by ±1: backward when the forward probe would leave the box. Returns the probe.
pub fn difference_probe(x: &[f64], k: usize, h: f64) -> Vec<f64> {
    let mut probe = x.to_vec();
    probe[k] += if probe[k] + h > 1.0 { -h } else { h };
    probe
}

/// The damped least-squares step `Jᵀ (J Jᵀ + λ I)⁻¹ r`, λ = `damping` times the mean
/// diagonal of `J Jᵀ`: the smallest change that the linear model says removes the
/// residual `r` (plain `Jᵀ r` when the system is singular).
pub fn damped_step(j: &DMatrix<f64>, residual: &[f64], damping: f64) -> Vec<f64> {
    let r = DVector::from_column_slice(residual);
    let m = j.nrows();
    let jjt = j * j.transpose();
    let scale = jjt.trace().abs().max(1e-12) / m as f64;
    let a = jjt + DMatrix::identity(m, m) * (damping * scale);
    match a.cholesky() {
        Some(ch) => (j.transpose() * ch.solve(&r)).iter().copied().collect(),
        None => (j.transpose() * r).iter().copied().collect(),
    }
}

/// The damped Gauss–Newton step `−(JᵀJ + μI)⁻¹ g` (g = Jᵀr) at `x` in coordinates
/// bounded by ±1, with the components that sit on a bound and would leave it held fixed
/// (an active set): the projection would cancel their part of the step, and the others
/// must make up for it. `None` when the damped system is not positive definite.
pub fn bounded_gauss_newton_step(
    jtj: &DMatrix<f64>,
    gradient: &DVector<f64>,
    mu: f64,
    x: &DVector<f64>,
) -> Option<DVector<f64>> {
    let n = x.len();
    let mut held = vec![false; n];
    loop {
        let mut damped = jtj.clone();
        let mut g = gradient.clone();
        for j in 0..n {
            if held[j] {
                damped.row_mut(j).fill(0.0);
                damped.column_mut(j).fill(0.0);
                damped[(j, j)] = 1.0;
                g[j] = 0.0;
            } else {
                damped[(j, j)] += mu;
            }
        }
        let step = -damped.cholesky()?.solve(&g);
        let mut changed = false;
        for j in 0..n {
            let leaves =
                (x[j] >= 1.0 - 1e-12 && step[j] > 0.0) || (x[j] <= -1.0 + 1e-12 && step[j] < 0.0);
            if leaves && !held[j] {
                held[j] = true;
                changed = true;
            }
        }
        if !changed || held.iter().all(|&h| h) {
            return Some(step);
        }
    }
}

/// Broyden's rank-one update of the Jacobian `j` of a map from the step `a0 → a1` that
/// moved its value `g0 → g1` (a step shorter than 1e-8 teaches nothing).
pub fn broyden(j: &mut DMatrix<f64>, a0: &[f64], g0: &[f64], a1: &[f64], g1: &[f64]) {
    let s = DVector::from_iterator(a0.len(), a1.iter().zip(a0).map(|(x, y)| x - y));
    let ss = s.dot(&s);
    if ss < 1e-16 {
        return;
    }
    let y = DVector::from_iterator(g0.len(), g1.iter().zip(g0).map(|(x, y)| x - y));
    let r = y - &*j * &s;
    *j += r * s.transpose() / ss;
}

/// The Levenberg–Marquardt step `−(JᵀJ + λ·(diag JᵀJ + 10⁻⁶))⁻¹ Jᵀr` from `x` within
/// `bounds`, over the components free to move: one held at a bound that the gradient
/// pushes against stays there (an active bound), so that the others still move rather
/// than the clamped step stalling. `None` when nothing can move.
pub fn marquardt_step(
    j: &DMatrix<f64>,
    r: &DVector<f64>,
    x: &[f64],
    bounds: &[(f64, f64)],
    lambda: f64,
) -> Option<Vec<f64>> {
    let g = j.transpose() * r;
    let free: Vec<usize> = (0..x.len())
        .filter(|&d| {
            let (lo, hi) = bounds[d];
            let at_lo = x[d] <= lo + 1e-12 && g[d] > 0.0;
            let at_hi = x[d] >= hi - 1e-12 && g[d] < 0.0;
            !(at_lo || at_hi)
        })
        .collect();
    if free.is_empty() {
        return None;
    }
    let jf = j.select_columns(&free);
    let jtj = jf.transpose() * &jf;
    let gf = jf.transpose() * r;
    let mut a = jtj.clone();
    for d in 0..free.len() {
        a[(d, d)] += lambda * (jtj[(d, d)] + 1e-6);
    }
    let s = a.lu().solve(&(-gf))?;
    let mut step = vec![0.0; x.len()];
    for (slot, &d) in free.iter().enumerate() {
        step[d] = s[slot];
    }
    Some(step)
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
            a[(d, d)] += 1e-6 * (a[(d, d)] + 1.0);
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
mod tests {
    use super::*;

    #[test]
    fn the_floor_of_a_nearly_singular_pair_is_what_the_bounds_allow() {
        // Two causes that act almost alike (the second a hair stronger), their sum off by
        // 0.35: the undamped step runs far along the direction the symptoms hardly see,
        // and clamping it coordinate by coordinate would land far above the present χ²;
        // within the bounds the sum is reached exactly.
        let j = DMatrix::from_row_slice(3, 2, &[100.0, 100.1, 50.0, 50.05, 80.0, 80.08]);
        let x0 = [0.2, 0.2];
        let target = DVector::from_column_slice(&[100.0, 50.0, 80.0]) * 0.35;
        let r = -target;
        let chi2 = r.norm_squared();
        let bounds = [(0.05, 1.0), (0.05, 1.0)];
        let (x, floor) = bounded_least_squares(&j, &r, &x0, &bounds).unwrap();
        assert!(floor < 1e-2 * chi2, "{floor} of {chi2}");
        assert!(
            x.iter()
                .zip(&bounds)
                .all(|(v, (lo, hi))| (*lo..=*hi).contains(v)),
            "{x:?}"
        );
        assert!((x[0] + x[1] - 0.75).abs() < 0.02, "{x:?}");
    }

    #[test]
    fn search_coordinates_round_trip_and_unwrap_angles() {
        let pi = std::f64::consts::PI;
        let c = [
            Component::linear("x", "m", 0.0, 4.0),
            Component {
                encoding: crate::Encoding::Angle,
                ..Component::linear("q", "rad", -pi, pi)
            },
        ];
        let at = to_search(&c, &[1.0, 3.0], None);
        assert!((at[0] + 0.5).abs() < 1e-12);
        let back = from_search(&c, &at);
        assert!((back[0] - 1.0).abs() < 1e-12 && (back[1] - 3.0).abs() < 1e-12);
        // -3.0 rad next to +3.0 rad is the short way round: just past +1 in search units.
        let near = to_search(&c, &[1.0, -3.0], Some(&at));
        assert!(near[1] > 1.0 && (near[1] - at[1]).abs() < 0.2, "{near:?}");
        assert!((from_search(&c, &near)[1] + 3.0).abs() < 1e-12);
    }

    #[test]
    fn a_probe_stays_inside_the_box() {
        assert_eq!(difference_probe(&[0.0, 0.99], 1, 0.02), vec![0.0, 0.97]);
        assert_eq!(difference_probe(&[0.0, 0.5], 0, 0.02), vec![0.02, 0.5]);
    }

    #[test]
    fn a_damped_step_solves_a_well_posed_linear_model() {
        let j = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 0.5]);
        let s = damped_step(&j, &[1.0, 1.0], 1e-9);
        assert!(
            (s[0] - 0.5).abs() < 1e-6 && (s[1] - 2.0).abs() < 1e-6,
            "{s:?}"
        );
        // Redundant: the smallest of the many exact steps.
        let j = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
        let s = damped_step(&j, &[2.0], 1e-9);
        assert!(
            (s[0] - 1.0).abs() < 1e-6 && (s[1] - 1.0).abs() < 1e-6,
            "{s:?}"
        );
    }

    #[test]
    fn a_bounded_step_holds_what_sits_on_a_bound_and_pushes_out() {
        // cost ½‖x − (2, 0.5)‖²: the first component would leave the box at x0 = 1.
        let jtj = DMatrix::identity(2, 2);
        let x = DVector::from_column_slice(&[1.0, 0.0]);
        let gradient = DVector::from_column_slice(&[-1.0, -0.5]);
        let step = bounded_gauss_newton_step(&jtj, &gradient, 0.0, &x).unwrap();
        assert_eq!(step[0], 0.0);
        assert!((step[1] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn broyden_makes_the_model_agree_with_the_observed_step() {
        let mut j = DMatrix::zeros(2, 2);
        broyden(&mut j, &[0.0, 0.0], &[0.0, 0.0], &[1.0, 0.0], &[3.0, -1.0]);
        assert_eq!(j[(0, 0)], 3.0);
        assert_eq!(j[(1, 0)], -1.0);
        assert_eq!(j[(0, 1)], 0.0);
    }
}
