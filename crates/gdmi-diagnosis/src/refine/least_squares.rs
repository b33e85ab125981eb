//! Bounded linear least squares by an active set, shared by the fit (the floor its linear
//! model promises) and the screening (a neighbour's predicted fit).

use nalgebra::{DMatrix, DVector};

/// `min ‖r + J·(x − x0)‖²` over `x` within `bounds`, by an active set: the least-squares
/// point over the free causes, a cause it puts beyond a bound held there and the others
/// solved again (a cause once held is not released: an approximation). Returns `x` and
/// the χ² there.
pub(super) fn bounded_least_squares(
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
}
