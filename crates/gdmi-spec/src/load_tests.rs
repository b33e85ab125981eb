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
    assert_eq!(
        spec.method,
        gdmi_core::MethodSettings::defaults("gdmi").unwrap(),
        "the default method is the best one, with its own defaults"
    );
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

#[test]
fn methods_take_setting_overrides_for_ablations() {
    let spec = load_str(Path::new("a.yaml"), ARM2).unwrap();
    for name in [
        "gdmi",
        "gdmi[replay_steps=0]",
        "gdmi[learned_steps=false; patience=1000]",
        "gdmi-amortized[train.replay_steps=8;trust=0.25]",
        "gdmi-paper[learning_rate=0.5]",
        "dls",
    ] {
        assert!(spec.method_named(name).is_ok(), "{name}");
    }
    let err = |name: &str| {
        spec.method_named(name)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    assert!(
        err("gdmi[replay=0]").contains("no setting `replay`"),
        "{}",
        err("gdmi[replay=0]")
    );
    assert!(err("gdmi[replay_steps=0").contains("expected `name[key=value;...]`"));
    assert!(err("gdmi[replay_steps]").contains("not `key=value`"));
    assert!(err("gdmi[learned_steps=maybe]").contains("`maybe` is not a value: write a number"));
    assert!(err("gdmi[trust=-1]").contains("greater than 0"));
    assert!(err("gdmi[replay_steps=true]").contains("setting `replay_steps`"));
    assert!(err("dls[damping_up=1]").contains("greater than 1"));
    assert!(spec.method_named("dls[damping=0.01]").is_ok());
    assert!(err("gdmi-amortized[train.nope=1]").contains("train.calls_per_goal"));
    assert!(err("gdmi-amortized[train.calls=1]").contains("--training-calls"));
    assert!(err("gdmi-amortized[train.window=0]").contains("at least 1"));
    assert!(err("gdmi[learning_rate=0]").contains("greater than 0"));
    assert!(err("gdmi[trust=0.1;trust=0.2]").contains("setting `trust` is given twice"));
    assert!(err("gdmi[directions=1000001]").contains("more than the limit"));
    let twice = spec
        .method(Some("gdmi[trust=0.1]"), &["trust=0.2".to_string()])
        .unwrap_err()
        .to_string();
    assert!(twice.contains("`trust` is given twice"), "{twice}");
    assert!(spec
        .method(
            Some("gdmi"),
            &["trust=0.2".to_string(), "trust=0.3".to_string()]
        )
        .is_err());
}

#[test]
fn solver_settings_are_checked_against_the_chosen_method() {
    let with = |solver: &str| format!("{ARM2}solver:\n{solver}");
    let spec = load_str(
        Path::new("a.yaml"),
        &with("  method: gdmi-paper\n  settings: {learning_rate: 0.1, stuck: {absolute: 0.0, relative: 0.5}}\n"),
    )
    .unwrap();
    match &spec.method {
        gdmi_core::MethodSettings::GdmiPaper(s) => {
            assert_eq!((s.learning_rate, s.stuck.relative), (0.1, 0.5))
        }
        other => panic!("{other:?}"),
    }
    // The spec's settings serve its own method; another method takes its defaults.
    assert_eq!(
        spec.method(Some("gdmi"), &[]).unwrap(),
        gdmi_core::MethodSettings::defaults("gdmi").unwrap()
    );
    let e = bad(&with("  method: gdmi\n  settings: {jolt: 0.5}\n"));
    assert_eq!(e.field, "solver.settings.jolt");
    assert!(e.message.contains("no setting `jolt`"), "{e}");
    let e = bad(&with("  perturbation: 0.5\n"));
    assert_eq!(e.field, "solver.perturbation");
    assert!(e.message.contains("solver.settings"), "{e}");
    let e = bad(&with(
        "  method: gdmi-amortized\n  settings: {train: {window: 0}}\n",
    ));
    assert_eq!(e.field, "solver.settings.train.window");
    // --set on the command line, refused when the method has no such setting.
    let m = spec.method(None, &["patience=7".into()]).unwrap();
    assert!(matches!(m, gdmi_core::MethodSettings::GdmiPaper(s) if s.patience == 7));
    assert!(spec.method(Some("dls"), &["patience=7".into()]).is_err());
}
