//! The shipped fault-budget diagnosis spec: the three-tank diagnosis plus one constraint
//! row, loaded and checked like any spec.

use gdmi_core::projector::LinearConstraint;
use gdmi_spec::{load, Spec};
use std::path::Path;

fn spec(name: &str) -> Spec {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../specs")
        .join(name);
    load(&p).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_budget_spec_is_the_three_tank_diagnosis_with_a_fault_budget() {
    let plain = spec("three_tank_diagnosis.yaml");
    let budget = spec("three_tank_diagnosis_budget.yaml");
    assert!(budget.diagnosis.is_some());
    assert_eq!(
        budget.problem.actions.components(),
        plain.problem.actions.components()
    );
    assert_eq!(budget.problem.goal.len(), plain.problem.goal.len());
    assert!(plain.problem.projector.constraints().is_empty());
    assert_eq!(
        budget.problem.projector.constraints(),
        &[LinearConstraint::at_most(vec![1.0; 11], 1.0)]
    );
    // Healthy is feasible, and so is every single fault at its full range.
    let mut p = budget.problem.projector.clone();
    let mut x = vec![0.0; 11];
    assert!(p.contains(&x, 0.0));
    for (i, c) in budget.problem.actions.components().iter().enumerate() {
        x.fill(0.0);
        x[i] = c.hi;
        assert!(p.contains(&x, 0.0), "{}", c.name);
    }
    // Two full faults are not: they project onto the budget.
    x.fill(0.0);
    x[0] = 0.5;
    x[8] = 1.0;
    p.project(&mut x).unwrap();
    assert!((x.iter().sum::<f64>() - 1.0).abs() < 1e-6, "{x:?}");
    assert!((x[8] - x[0] - 0.5).abs() < 1e-5, "{x:?}");
}
