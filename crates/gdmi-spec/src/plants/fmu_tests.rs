//! The `kind: fmu` plant binding, on the project's three-tank FMU.

use crate::{load_str, SpecError};
use std::path::Path;

fn spec(plant: &str) -> String {
    let all = gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    let fmu = all.iter().find(|p| p.ends_with("three_tank.fmu")).unwrap();
    format!(
        "plant:\n  kind: fmu\n  path: {}\n  stop_time: 200\n  step: 20\n{plant}actions:\n  - {{name: Q1, range: [5, 35]}}\n  - {{name: Q2, range: [5, 35]}}\ngoal:\n  - {{name: y1, range: [0, 60], tolerance: 0.1}}\n  - {{name: h2, range: [0, 60], tolerance: 0.1}}\n",
        fmu.display()
    )
}

fn bad(text: &str) -> SpecError {
    match load_str(Path::new("specs/t.yaml"), text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

#[test]
fn a_scheduled_input_reaches_the_plant() {
    // In this process: there is no gdmi binary here to host the FMU.
    crate::host_plants_in_process();
    let text = spec("  schedule: {h1_0: [[0, 1]]}\n");
    assert!(bad(&text).message.contains("causality `parameter`"));
    // Q2 follows a schedule; the second action binds to a fault instead.
    let text = spec("  schedule: {Q2: [[0, 0], [100, 30]]}\n  bind: {Q2: loss1}\n")
        .replace("name: Q2, range: [5, 35]", "name: Q2, range: [0, 1]");
    let s = load_str(Path::new("specs/t.yaml"), &text).unwrap();
    let mut o = [0.0; 2];
    s.problem
        .plant
        .build()
        .unwrap()
        .execute(&[25.0, 0.0], &mut o)
        .unwrap();
    let mut m = gdmi_three_tank::ThreeTank::new(Default::default(), Default::default());
    m.q = [25.0, 0.0];
    for k in 0..10 {
        if k == 5 {
            m.q[1] = 30.0;
        }
        m.step(20.0);
    }
    assert_eq!(o[1], m.levels()[1]);
}

#[test]
fn a_bound_fmu_plant_runs_its_outcomes() {
    crate::host_plants_in_process();
    let s = load_str(
        Path::new("specs/t.yaml"),
        &spec("  set: {bias1: 1.0}\n  outcomes:\n    h2: {feature: max, window: [100, 200]}\n"),
    )
    .unwrap();
    assert!(s
        .problem
        .plant
        .describe()
        .contains("0 to 200 s in steps of 20 s"));
    let mut plant = s.problem.plant.build().unwrap();
    let mut o = [0.0; 2];
    plant.execute(&[25.0, 25.0], &mut o).unwrap();
    let mut m = gdmi_three_tank::ThreeTank::new(Default::default(), Default::default());
    m.q = [25.0, 25.0];
    for _ in 0..10 {
        m.step(20.0);
    }
    assert_eq!(
        o[0],
        m.levels()[0] + 5.0,
        "y1 reads the level plus the bias"
    );
    assert_eq!(
        o[1],
        m.levels()[1],
        "tank 2 fills: its maximum is at the end"
    );
}

#[test]
fn unknown_variables_name_the_closest_ones_at_their_place() {
    let e = bad(&spec("  bind: {Q2: Q3}\n"));
    assert_eq!(e.field, "plant.bind.Q2");
    assert_eq!(e.position, Some((6, 14)), "at the value Q3");
    assert!(
        e.message
            .contains("no variable `Q3`; the closest names are Q1, Q2"),
        "{e}"
    );
    let e = bad(&spec("").replace("name: h2,", "name: h4,"));
    assert_eq!(e.field, "goal[1].name");
    assert!(e.message.contains("closest names are h1, h2, h3"), "{e}");
    let e = bad(&spec("  bind: {Q9: Q1}\n"));
    assert!(e.message.contains("`Q9` is not an action component"), "{e}");
    assert_eq!(e.position, Some((6, 10)));
}

#[test]
fn causality_and_feature_violations_are_refused() {
    let e = bad(&spec("  set: {y1: 3}\n"));
    assert_eq!(e.field, "plant.set.y1");
    assert!(
        e.message.contains("causality `output`") && e.message.contains("cannot be set"),
        "{e}"
    );
    let e = bad(&spec("  outcomes:\n    h2: {variable: leak1}\n"));
    assert_eq!(e.field, "plant.outcomes.h2.variable");
    assert!(e.message.contains("outcomes read outputs"), "{e}");
    let e = bad(&spec("  set: {leak1: 2}\n"));
    assert_eq!(e.position, Some((6, 16)), "at the value");
    assert!(e.message.contains("2 is outside the range [0, 1]"), "{e}");
    let e = bad(&spec("  set: {Q1: 3}\n"));
    assert!(e.message.contains("set by action `Q1`"), "{e}");
    let e = bad(&spec("  outcomes:\n    h2: {feature: final, time: 3}\n"));
    assert!(e.message.contains("`time` applies to feature `at`"), "{e}");
    let e = bad(&spec("  outcomes:\n    h2: {feature: at, time: 900}\n"));
    assert!(
        e.message.contains("outside the run, from 0 to 200 s"),
        "{e}"
    );
    let e = bad(&spec("  outcomes:\n    h2: {feature: crossing}\n"));
    assert!(e.message.contains("needs `threshold`"), "{e}");
    let e = bad(&spec("").replace(
        "range: [5, 35]}\n  - {name: Q2",
        "range: [5, 200]}\n  - {name: Q2",
    ));
    assert_eq!(e.field, "actions[0].range");
    assert!(
        e.message
            .contains("leaves the range [0, 150] the FMU declares for `Q1`"),
        "{e}"
    );
    let e = bad(&spec("  schedule: {leak1: [[0, 0.1]]}\n"));
    assert!(e.message.contains("only inputs follow a schedule"), "{e}");
    let e = bad(&spec("  schedule: {Q1: [[0, 1]]}\n"));
    assert!(e.message.contains("already set by an action"), "{e}");
    let e = bad(&format!(
        "{}evaluation: {{sample: {{kind: disk}}}}\n",
        spec("")
    ));
    assert!(e.message.contains("needs its `center`"), "{e}");
    let e = bad(&spec("  links: [1.0]\n"));
    assert!(e.message.contains("field of `kind: arm`"), "{e}");
}

#[test]
fn the_fmu_path_is_relative_to_the_spec_and_checked() {
    let text = "plant: {kind: fmu, path: no/such.fmu}\nactions:\n  - {name: Q1, range: [0, 1]}\ngoal:\n  - {name: y1, range: [0, 1], tolerance: 0.1}\n";
    let e = bad(text);
    assert_eq!(e.field, "plant.path");
    assert!(e.message.contains("specs/no/such.fmu"), "{e}");
    assert!(e.message.contains("cannot open"), "{e}");
    let e = bad(&text.replace(
        "kind: fmu, path: no/such.fmu",
        "kind: arm, links: [1], path: x",
    ));
    assert!(e.message.contains("field of `kind: fmu`"), "{e}");
}

#[test]
fn time_limits_past_what_a_clock_holds_are_refused_at_their_field() {
    for field in ["timeout", "startup_timeout"] {
        let e = bad(&spec(&format!("  {field}: 1e30\n")));
        assert_eq!(e.field, format!("plant.{field}"), "{e}");
        assert!(e.message.contains("too long a time"), "{e}");
    }
    let e = bad(&spec("  isolation: none\n  startup_timeout: 5\n"));
    assert!(e.message.contains("`isolation: none` starts none"), "{e}");
}

#[test]
fn a_missing_project_fmu_says_how_to_build_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("specs/t.yaml");
    let text = spec("").replace(
        &spec("").lines().nth(2).unwrap().to_string(),
        "  path: ../target/fmus/three_tank.fmu",
    );
    let refused = |t: &str| match load_str(&file, t) {
        Ok(_) => panic!("accepted:\n{t}"),
        Err(e) => e,
    };
    let e = refused(&text);
    assert!(
        e.message.contains("cannot open")
            && e.message.contains("cargo run --release -p gdmi-fmu-pack"),
        "{e}"
    );
    // Another FMU that is missing is only missing.
    let e = refused(&text.replace("three_tank.fmu", "vendor.fmu"));
    assert!(
        e.message.contains("cannot open") && !e.message.contains("gdmi-fmu-pack"),
        "{e}"
    );
}
