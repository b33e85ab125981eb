//! Diagnosis under a fault budget (a linear constraint row on the causes): scenarios are
//! drawn feasible, and no machine that reaches the plant — in training, refinement or
//! evaluation — and no reported candidate lies outside the feasible set.

use super::scenario::{fraction, FAULT_COUNT_PRIOR, MAGNITUDE};
use super::tests::{noise, recorded_problem, settings, Seen};
use super::*;
use gdmi_core::problem::Problem;
use gdmi_core::projector::{LinearConstraint, FEASIBILITY_TOLERANCE};

/// The synthetic machine with `leak + clog + twin ≤ 0.8` (of ranges [0, 1] each).
fn budgeted() -> (Problem, Seen) {
    let (p, _, seen) = recorded_problem();
    let budget = LinearConstraint::at_most(vec![1.0, 0.0, 0.0, 1.0, 1.0], 0.8);
    (p.constrained(vec![budget]), seen)
}

fn assert_all_feasible(p: &Problem, seen: &Seen, what: &str) {
    let seen = seen.lock().unwrap();
    assert!(!seen.is_empty());
    for x in seen.iter() {
        assert!(
            p.projector.contains(x, FEASIBILITY_TOLERANCE),
            "{what}: infeasible machine simulated: {x:?}"
        );
    }
}

#[test]
fn budgeted_scenarios_keep_the_mix_and_lie_in_the_budget() {
    let (p, _) = budgeted();
    let causes = p.actions.components();
    let mut projector = p.projector.clone();
    let mut rng = gdmi_core::rng::stream(3, 0);
    let n = 6000;
    let mut counts = [0usize; 4];
    let mut triple_sum = 0.0;
    for _ in 0..n {
        let s = Scenario::sample_feasible(causes, &mut projector, &mut rng).unwrap();
        assert!(p.projector.contains(&s.causes, 0.0), "{:?}", s.causes);
        counts[s.faulty.len()] += 1;
        for &i in &s.faulty {
            let f = fraction(&causes[i], s.causes[i]).abs();
            let width = if i == 1 { 0.5 } else { 1.0 };
            assert!(f >= MAGNITUDE.0 * width - 1e-12, "{f}");
        }
        if s.faulty.len() == 3 {
            triple_sum += [0, 3, 4].iter().map(|&i| s.causes[i]).sum::<f64>();
        }
    }
    // Conditioning on the budget keeps the fault-count mix (no fault is relabelled).
    for (k, &p) in FAULT_COUNT_PRIOR.iter().enumerate() {
        let got = counts[k] as f64 / n as f64;
        assert!((got - p).abs() < 0.02, "{k} faults: {got} vs {p}");
    }
    // Triples share the budget: their budgeted causes sum well below the unconstrained
    // mean (about 0.525 per faulty budgeted cause).
    assert!(triple_sum / (counts[3] as f64) < 0.8);
}

#[test]
fn no_infeasible_machine_reaches_the_plant_in_training_refinement_or_evaluation() {
    let (p, seen) = budgeted();
    let model = train_diagnoser(&p, &noise(), &settings(), 5).unwrap();
    assert_all_feasible(&p, &seen, "training");
    let budget_row = &p.projector.constraints()[0];

    // A leak and a clog together on the budget's edge (0.45 + 0.35 = 0.8), refined.
    seen.lock().unwrap().clear();
    let mut d =
        Diagnoser::new(model, p.actions.components().to_vec()).constrained(p.projector.clone());
    let mut sim = simulate::Simulator::new(&p).unwrap();
    let mut n = 0;
    let truth = [0.45, 0.0, 1.0, 0.35, 0.0];
    let mut y = sim.run(&truth, &mut n).unwrap();
    noise().perturb(&mut y, &mut gdmi_core::rng::stream(4, 0));
    let plain = d.diagnose(&y, None);
    let refined = d.diagnose(&y, Some((&mut sim, 40)));
    assert_all_feasible(&p, &seen, "refinement");
    for c in plain.candidates.iter().chain(&refined.candidates) {
        assert!(
            p.projector.contains(&c.causes, FEASIBILITY_TOLERANCE),
            "infeasible candidate {:?}",
            c.causes
        );
    }
    assert!(refined.detected);
    let top = &refined.candidates[0];
    // clog and twin act alike: either explains the clog.
    assert!(top.faulty.contains(&0), "{:?}", top.faulty);
    assert!((top.causes[0] - 0.45).abs() < 0.05, "{:?}", top.causes);
    assert!(budget_row.value(&top.causes) <= 0.8 + 1e-6);

    // Evaluation: the budgeted scenarios and every refinement call stay feasible.
    seen.lock().unwrap().clear();
    let d = Diagnoser::new(d.model().clone(), p.actions.components().to_vec());
    let m = evaluate_scenarios(&p, &d, 60, 9, 25, &|| {});
    assert_all_feasible(&p, &seen, "evaluation");
    assert_eq!(m.scenarios, 60);
    assert!(m.detection_rate > 0.8, "{}", m.detection_rate);
    assert!(m.top1_single_group > 0.8, "{}", m.top1_single_group);
}
