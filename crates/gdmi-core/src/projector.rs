//! Keeps actions inside their feasible set before they reach the plant.

/// The feasible set of actions and the projection onto it. With only bounds declared
/// the projection is a clamp, exact and cheap.
#[derive(Debug, Clone, PartialEq)]
pub struct Projector {
    lo: Vec<f64>,
    hi: Vec<f64>,
}

impl Projector {
    /// A box `lo ≤ a ≤ hi`; the caller has checked `lo ≤ hi` componentwise.
    pub fn bounds(lo: Vec<f64>, hi: Vec<f64>) -> Self {
        debug_assert_eq!(lo.len(), hi.len());
        Projector { lo, hi }
    }

    /// Replaces `action` by the nearest feasible point (Euclidean, in physical units).
    pub fn project(&mut self, action: &mut [f64]) {
        for ((a, &lo), &hi) in action.iter_mut().zip(&self.lo).zip(&self.hi) {
            *a = if a.is_nan() {
                0.5 * (lo + hi)
            } else {
                a.clamp(lo, hi)
            };
        }
    }

    /// Whether `action` lies in the feasible set (within `tol`).
    pub fn contains(&self, action: &[f64], tol: f64) -> bool {
        action
            .iter()
            .zip(self.lo.iter().zip(&self.hi))
            .all(|(&a, (&lo, &hi))| a >= lo - tol && a <= hi + tol)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamp_is_the_box_projection() {
        let mut p = Projector::bounds(vec![-1.0, 0.0, 2.0], vec![1.0, 5.0, 3.0]);
        let mut a = [3.0, 2.5, -7.0];
        p.project(&mut a);
        assert_eq!(a, [1.0, 2.5, 2.0]);
        assert!(p.contains(&a, 0.0));
        assert!(!p.contains(&[0.0, 6.0, 2.5], 0.0));
    }

    #[test]
    fn nan_becomes_the_middle_of_its_range() {
        let mut p = Projector::bounds(vec![0.0], vec![4.0]);
        let mut a = [f64::NAN];
        p.project(&mut a);
        assert_eq!(a, [2.0]);
    }
}
