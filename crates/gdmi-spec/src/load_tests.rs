//! Whole specs: defaults, the places of errors, goals.

use super::*;

const ARM2: &str = "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, unit: rad, range: [-pi, pi]}\n  - {name: q2, unit: rad, range: [-pi, pi]}\ngoal:\n  - {name: x, unit: m, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, unit: m, range: [-1.5, 1.5], tolerance: 0.01}\n";

fn bad(text: &str) -> SpecError {
    match load_str(Path::new("bad.yaml"), text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn a_minimal_spec_gets_the_defaults() {
    let spec = load_str(Path::new("dir/arm2.yaml"), ARM2).unwrap();
    assert_eq!(spec.name, "arm2");
    assert_eq!(spec.problem.learner.hidden, vec![30]);
    assert_eq!(spec.problem.learner.inputs, 2);
    assert_eq!(spec.problem.learner.outputs, 2);
    assert_eq!(spec.method, "gdmi", "the default method is the best one");
    assert_eq!(spec.paper, PaperSettings::default());
    assert!(spec.goals.is_empty());
    assert_eq!(spec.sampler, GoalSampler::Actions);
    assert!((spec.problem.actions.components()[0].lo + std::f64::consts::PI).abs() < 1e-15);
}

#[test]
fn semantic_errors_point_at_the_field() {
    let e = bad(&ARM2.replace(
        "range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y",
        "range: [1.5, -1.5], tolerance: 0.01}\n  - {name: y",
    ));
    assert_eq!(e.field, "goal[0].range");
    assert_eq!(e.position, Some((6, 31)));
    assert!(e.message.contains("lo < hi"), "{e}");
    let e = bad(&ARM2.replace("links: [1.0, 0.5]", "links: [1.0, 0.5, 0.2]"));
    assert_eq!(e.field, "actions");
    assert!(e.message.contains("3 links"), "{e}");
    let e = bad(&ARM2.replace("name: y", "name: z"));
    assert_eq!(e.field, "goal[1].name");
    assert!(
        e.message.contains("expected one of x, y, orientation"),
        "{e}"
    );
}

#[test]
fn goals_are_read_by_component_name() {
    let spec = load_str(
        Path::new("a.yaml"),
        &format!("{ARM2}goals:\n  - {{y: 0.5, x: 1.0}}\n"),
    )
    .unwrap();
    assert_eq!(spec.goals, vec![vec![1.0, 0.5]]);
    let e = bad(&format!("{ARM2}goals:\n  - {{x: 1.0}}\n"));
    assert!(e.message.contains("missing goal component `y`"), "{e}");
    assert_eq!(e.position, Some((9, 5)));
}

#[test]
fn command_line_goals_are_checked() {
    let spec = load_str(Path::new("a.yaml"), ARM2).unwrap();
    assert_eq!(spec.parse_goal("1, -0.5"), Ok(vec![1.0, -0.5]));
    assert!(spec.parse_goal("1").is_err());
    assert!(spec.parse_goal("1,nan").is_err());
    assert!(spec.parse_goal("a,b").is_err());
}
