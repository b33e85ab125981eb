use super::*;
use rand::Rng as _;

#[test]
fn clamp_is_the_box_projection() {
    let mut p = Projector::bounds(vec![-1.0, 0.0, 2.0], vec![1.0, 5.0, 3.0]);
    let mut a = [3.0, 2.5, -7.0];
    p.project(&mut a).unwrap();
    assert_eq!(a, [1.0, 2.5, 2.0]);
    assert!(p.contains(&a, 0.0));
    assert!(!p.contains(&[0.0, 6.0, 2.5], 0.0));
}

#[test]
fn nan_becomes_the_middle_of_its_range() {
    let mut p = Projector::bounds(vec![0.0], vec![4.0]);
    let mut a = [f64::NAN];
    p.project(&mut a).unwrap();
    assert_eq!(a, [2.0]);
}

/// The closed form of the projection onto a half-space `c·x ≤ d` (with bounds far away).
fn half_space(c: &[f64], d: f64, a: &[f64]) -> Vec<f64> {
    let v: f64 = c.iter().zip(a).map(|(c, a)| c * a).sum();
    let cc: f64 = c.iter().map(|c| c * c).sum();
    let t = ((v - d) / cc).max(0.0);
    a.iter().zip(c).map(|(a, c)| a - t * c).collect()
}

#[test]
fn the_qp_projection_onto_a_half_space_is_the_closed_form() {
    let c = vec![1.0, 2.0, -0.5];
    let mut p = Projector::new(
        vec![-100.0; 3],
        vec![100.0; 3],
        vec![LinearConstraint::at_most(c.clone(), 1.0)],
    );
    let mut rng = crate::rng::stream(7, 0);
    let mut solved = 0;
    for _ in 0..200 {
        let a: Vec<f64> = (0..3).map(|_| rng.gen_range(-5.0..5.0)).collect();
        let want = half_space(&c, 1.0, &a);
        let mut got = a.clone();
        p.project(&mut got).unwrap();
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 1e-6, "{a:?}: {got:?} vs {want:?}");
        }
        assert!(p.contains(&got, FEASIBILITY_TOLERANCE));
        solved += usize::from(got != a);
    }
    // Both branches ran: points inside kept, points outside moved onto the plane.
    assert!(solved > 50 && solved < 150, "{solved}");
}

#[test]
fn a_min_row_and_an_equality_are_projections_too() {
    // x + y ≥ 1 is −x − y ≤ −1.
    let mut p = Projector::new(
        vec![-10.0; 2],
        vec![10.0; 2],
        vec![LinearConstraint::at_least(vec![1.0, 1.0], 1.0)],
    );
    let mut a = [0.0, 0.0];
    p.project(&mut a).unwrap();
    assert!(
        (a[0] - 0.5).abs() < 1e-6 && (a[1] - 0.5).abs() < 1e-6,
        "{a:?}"
    );
    // The line x − y = 2 is reached from either side: (0, 0) lies above it (x − y < 2)
    // and (4, 0) below (x − y > 2); a point on it, (3, 1), stays.
    let mut p = Projector::new(
        vec![-10.0; 2],
        vec![10.0; 2],
        vec![LinearConstraint::equal(vec![1.0, -1.0], 2.0)],
    );
    for (start, want) in [
        ([0.0, 0.0], [1.0, -1.0]),
        ([4.0, 0.0], [3.0, 1.0]),
        ([3.0, 1.0], [3.0, 1.0]),
    ] {
        let mut a = start;
        p.project(&mut a).unwrap();
        assert!(
            (a[0] - want[0]).abs() < 1e-6 && (a[1] - want[1]).abs() < 1e-6,
            "{start:?} → {a:?}, expected {want:?}"
        );
    }
}

#[test]
fn infinite_components_are_clamped_before_the_qp() {
    // x + y ≤ 1 on [−2, 2]²: +∞ in x is x = 2 first, then the projection of (2, 1).
    let mut p = Projector::new(
        vec![-2.0; 2],
        vec![2.0; 2],
        vec![LinearConstraint::at_most(vec![1.0, 1.0], 1.0)],
    );
    for (start, want) in [
        ([f64::INFINITY, 1.0], [1.0, 0.0]),
        ([f64::INFINITY, f64::INFINITY], [0.5, 0.5]),
        ([f64::NEG_INFINITY, 0.5], [-2.0, 0.5]),
    ] {
        let mut a = start;
        p.project(&mut a).unwrap();
        assert!(
            (a[0] - want[0]).abs() < 1e-6 && (a[1] - want[1]).abs() < 1e-6,
            "{start:?} → {a:?}, expected {want:?}"
        );
        assert!(p.contains(&a, FEASIBILITY_TOLERANCE));
    }
}

#[test]
fn an_answer_off_the_rows_is_an_error_not_an_action() {
    let p = Projector::new(
        vec![0.0; 2],
        vec![1.0; 2],
        vec![
            LinearConstraint::at_least(vec![1.0, 0.0], 0.0),
            LinearConstraint::at_most(vec![1.0, 1.0], 1.0),
        ],
    );
    assert!(p.check(&[0.5, 0.5 + 1e-9]).is_ok());
    let err = p.check(&[0.5, 0.5 + 1e-4]).unwrap_err();
    assert!(err.0.contains("breaks constraints[1] by"), "{err}");
    assert!(!err.0.contains("constraints[0]"), "{err}");
}

#[test]
fn a_budget_row_with_its_box_projects_to_a_shifted_clamp() {
    // 0 ≤ x ≤ 1, Σx ≤ 1: the projection is clamp(a − τ) with τ chosen so Σ = 1 (the
    // closed form of the capped simplex), found here by bisection.
    let n = 10;
    let mut p = Projector::new(
        vec![0.0; n],
        vec![1.0; n],
        vec![LinearConstraint::at_most(vec![1.0; n], 1.0)],
    );
    let mut rng = crate::rng::stream(8, 0);
    for _ in 0..50 {
        let a: Vec<f64> = (0..n).map(|_| rng.gen_range(-0.5..1.5)).collect();
        let sum = |t: f64| a.iter().map(|x| (x - t).clamp(0.0, 1.0)).sum::<f64>();
        let want: Vec<f64> = if sum(0.0) <= 1.0 {
            a.iter().map(|x| x.clamp(0.0, 1.0)).collect()
        } else {
            let (mut lo, mut hi) = (0.0, 2.0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if sum(mid) > 1.0 {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            a.iter().map(|x| (x - lo).clamp(0.0, 1.0)).collect()
        };
        let mut got = a.clone();
        p.project(&mut got).unwrap();
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() < 1e-6, "{got:?} vs {want:?}");
        }
        assert!(p.contains(&got, FEASIBILITY_TOLERANCE));
    }
}

#[test]
fn a_clone_builds_its_own_solver_and_agrees() {
    let mut p = Projector::new(
        vec![-1.0; 3],
        vec![1.0; 3],
        vec![LinearConstraint::at_most(vec![1.0, 1.0, 0.0], 1.0)],
    );
    let mut a = [1.0, 1.0, 0.3];
    p.project(&mut a).unwrap();
    let mut q = p.clone();
    let mut b = [1.0, 1.0, 0.3];
    q.project(&mut b).unwrap();
    assert_eq!(p, q);
    assert!((a[0] - 0.5).abs() < 1e-7 && (a[1] - 0.5).abs() < 1e-7 && (a[2] - 0.3).abs() < 1e-7);
    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
}

/// `--jobs` invariance needs the reused solver to give, bit for bit, what a fresh one
/// gives, whatever it solved before.
#[test]
fn a_reused_solver_is_bit_identical_to_a_fresh_one() {
    let rows = vec![
        LinearConstraint::at_most(vec![1.0, 1.0, 1.0], 1.5),
        LinearConstraint::at_least(vec![1.0, -2.0, 0.5], -0.5),
        LinearConstraint::equal(vec![0.0, 1.0, 1.0], 0.8),
    ];
    let mut reused = Projector::new(vec![0.0; 3], vec![1.0; 3], rows);
    let mut rng = crate::rng::stream(9, 0);
    let mut moved = 0;
    for _ in 0..300 {
        let a: Vec<f64> = (0..3).map(|_| rng.gen_range(-1.0..2.0)).collect();
        let mut x = a.clone();
        reused.project(&mut x).unwrap();
        let mut fresh = reused.clone();
        let mut y = a.clone();
        fresh.project(&mut y).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&x), bits(&y), "{a:?}: {x:?} vs {y:?}");
        moved += usize::from(x != a);
    }
    assert!(moved > 250, "{moved}");
}

#[test]
fn empty_sets_name_the_rows_that_conflict() {
    let rows = vec![
        LinearConstraint::at_most(vec![1.0, 0.0], 0.5),
        LinearConstraint::at_least(vec![0.0, 1.0], -0.5), // harmless
        LinearConstraint::at_least(vec![1.0, 1.0], 1.8),
    ];
    // x ≤ 0.5 and y ≤ 1 leave x + y ≤ 1.5 < 1.8.
    let bad = infeasible_subset(&[-1.0, -1.0], &[1.0, 1.0], &rows).unwrap();
    assert_eq!(bad, Some(vec![0, 2]));
    // A row alone against the box.
    let rows = vec![LinearConstraint::equal(vec![1.0, 1.0], 3.0)];
    assert_eq!(
        infeasible_subset(&[-1.0, -1.0], &[1.0, 1.0], &rows).unwrap(),
        Some(vec![0])
    );
    let fine = vec![LinearConstraint::at_most(vec![1.0, 1.0], 1.0)];
    assert_eq!(
        infeasible_subset(&[0.0; 2], &[1.0; 2], &fine).unwrap(),
        None
    );
}

#[test]
fn projectors_can_cross_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Projector>();
}
