//! The numerics the local searches share (gdmi's secant model, the `dls` baseline, the
//! diagnosis fit), written once: search coordinates, forward-difference probes, damped
//! least-squares steps and Broyden's update.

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

#[cfg(test)]
mod tests {
    use super::*;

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
