//! `lm` on the small plants of [`super::tests`], and its two numerical kernels.

use super::lm::{gauss_newton, lmpar};
use super::tests::{problem, run, small, Shape, GOALS};
use super::*;
use crate::trace::CallKind;
use crate::GoalOutcome;
use nalgebra::{DMatrix, DVector};

#[test]
fn lm_solves_a_linear_plant_with_one_jacobian_and_reports_its_probes() {
    let p = problem(small(Shape::Linear), 1e-3);
    for goal in GOALS {
        let (report, r, trace) = run(&p, &mut Lm::default(), Some(0), &goal, 100);
        assert!(report.is_none());
        assert!(r.reached(), "{goal:?}: {r:?}");
        // The start, two probes, and the Gauss–Newton step that lands on the goal.
        assert_eq!(r.plant_calls, 4, "{goal:?}");
        let kinds: Vec<CallKind> = trace.rows.iter().map(|c| c.kind).collect();
        assert_eq!(
            kinds,
            [
                CallKind::Proposed,
                CallKind::Probe,
                CallKind::Probe,
                CallKind::Proposed
            ]
        );
    }
}

#[test]
fn lm_restarts_where_it_converges_short_of_the_goal_and_stops_at_the_cap() {
    let p = problem(small(Shape::Square), 1e-3);
    // x = a² cannot be negative: every descent converges to a = 0 (halving a with each
    // Gauss–Newton step, until MINPACK's xtol holds) and restarts.
    let (_, r, _) = run(&p, &mut Lm::default(), Some(0), &[-0.5, 0.2], 400);
    assert_eq!(r.outcome, GoalOutcome::Exhausted);
    assert_eq!(r.plant_calls, 400);
    assert!(r.extras.get("restarts") >= 2, "{:?}", r.extras);
    assert!((r.error - 0.5).abs() < 0.01, "{}", r.error);
}

#[test]
fn the_gauss_newton_step_is_minpacks_basic_solution() {
    // Square and regular: the exact solution of J p = −r.
    let j = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 3.0]);
    let r = DVector::from_column_slice(&[1.0, 2.0]);
    let p = gauss_newton(&j, &r);
    assert!((&j * &p + &r).norm() < 1e-12, "{p}");
    // Fewer residuals than variables: the column that adds least (the third, 1000 times
    // shorter) is held at 0, the others solve the system.
    let j = DMatrix::from_row_slice(2, 3, &[1.0, 0.0, 1e-3, 0.0, 1.0, 0.0]);
    let p = gauss_newton(&j, &r);
    assert_eq!(p[2], 0.0, "{p}");
    assert!((&j * &p + &r).norm() < 1e-12, "{p}");
}

#[test]
fn the_marquardt_parameter_holds_the_step_to_the_trust_region() {
    let j = DMatrix::<f64>::identity(2, 2);
    let d = DVector::from_column_slice(&[1.0, 2.0]);
    let r = DVector::from_column_slice(&[3.0, 4.0]);
    // The Gauss–Newton step (−3, −4) has ‖D p‖ = √73 ≈ 8.5: within a radius of 10 it is
    // taken as it is.
    let (p, par) = lmpar(&j, &d, &r, 10.0, 0.0);
    assert_eq!(par, 0.0);
    assert!(
        (p[0] + 3.0).abs() < 1e-12 && (p[1] + 4.0).abs() < 1e-12,
        "{p}"
    );
    // Within a radius of 1 the damped step's scaled length is within a tenth of it, and
    // it still points downhill.
    for delta in [1.0, 0.1] {
        let (p, par) = lmpar(&j, &d, &r, delta, 0.0);
        let len = d.component_mul(&p).norm();
        assert!(par > 0.0);
        assert!(
            (len - delta).abs() <= 0.1 * delta,
            "{len} for a radius of {delta}"
        );
        assert!(p.dot(&r) < 0.0);
    }
}
