//! The `kind: three-tank` and `kind: dc-motor` plant bindings.

use super::*;
use crate::load_str;
use gdmi_three_tank::diagnosis as tank;
use std::path::Path;

fn load(text: &str) -> crate::Spec {
    load_str(Path::new("specs/d.yaml"), text).unwrap_or_else(|e| panic!("{e}"))
}

fn info(spec: &crate::Spec) -> &DiagnosisPlantInfo {
    match &spec.plant {
        PlantBinding::Diagnosis(info) => info,
        _ => panic!("not a diagnosis plant"),
    }
}

fn run(spec: &crate::Spec, action: &[f64]) -> Vec<f64> {
    let mut p = spec.problem.plant.build().unwrap();
    let mut out = vec![0.0; spec.problem.goal_dim()];
    p.execute(action, &mut out).unwrap();
    out
}

const TANK: &str = "plant:\n  kind: three-tank\nactions:\n  - {name: bias2, range: [0, 1]}\n  - {name: leak1, range: [0, 0.5]}\ngoal:\n  - {name: y2_empty, range: [0, 10], tolerance: 0.2}\n  - {name: y1_both, range: [0, 67], tolerance: 0.2}\n";

#[test]
fn the_defaults_are_the_machines_experiment_and_symptoms() {
    let spec = load(TANK);
    let i = info(&spec);
    assert_eq!(i.kind, "three-tank");
    assert_eq!(i.faults, ["bias2", "leak1"]);
    assert_eq!(
        i.script,
        <tank::Tank as gdmi_core::script_plant::FaultMachine>::default_script()
    );
    let names: Vec<&str> = i.symptoms.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["y2_empty", "y1_both"]);
    // The action's order is the spec's: bias2 first.
    let s = run(&spec, &[1.0, 0.0]);
    let healthy = run(&spec, &[0.0, 0.0]);
    assert!((s[0] - healthy[0] - 5.0).abs() < 1e-9);
    assert_eq!(s[1], healthy[1]);
    assert!(
        run(&spec, &[0.0, 0.3])[1] < healthy[1] - 1.0,
        "a leak lowers tank 1"
    );
}

#[test]
fn the_experiment_and_symptoms_can_be_changed() {
    let text = TANK.replace(
        "  kind: three-tank\n",
        "  kind: three-tank\n  stop_time: 1000\n  step: 5\n  schedule: {Q2: [[0, 50]]}\n  outcomes:\n    y1_both: {variable: h1, feature: max}\n",
    );
    let spec = load(&text);
    let i = info(&spec);
    assert_eq!((i.script.stop, i.script.step), (1000.0, 5.0));
    assert_eq!(i.script.inputs[1], vec![(0.0, 50.0)]);
    // Q1's default steps after the shortened run's end are dropped.
    assert_eq!(i.script.inputs[0], vec![(0.0, 35.0), (800.0, 0.0)]);
    assert_eq!(i.symptoms[1].signal, 3);
    assert_eq!(
        i.symptoms[1].feature,
        Feature::Max(gdmi_core::features::Window::default())
    );
    // The true level is the same whatever the sensor's bias.
    assert_eq!(run(&spec, &[1.0, 0.0])[1], run(&spec, &[0.0, 0.0])[1]);
    assert_ne!(
        spec.problem.plant.fingerprint(),
        load(TANK).problem.plant.fingerprint()
    );
}

#[test]
fn a_dc_motor_spec_binds_the_motor() {
    let text = "plant: {kind: dc-motor}\nactions:\n  - {name: load, range: [0, 1]}\ngoal:\n  - {name: I_rev, unit: A, range: [-8, 4], tolerance: 0.02}\n  - {name: I_start, unit: A, range: [0, 8], tolerance: 0.02}\n";
    let spec = load(text);
    assert_eq!(info(&spec).kind, "dc-motor");
    let healthy = run(&spec, &[0.0]);
    let loaded = run(&spec, &[1.0]);
    // 0.5 N·m more load: Ψ·ΔI = 0.5 both ways round.
    for k in 0..2 {
        let di = loaded[k] - healthy[k];
        assert!((di - 0.5 / 0.33).abs() < 0.02, "{k}: {di}");
    }
    let e = load_str(
        Path::new("d.yaml"),
        &text.replace("name: load", "name: brake"),
    )
    .err()
    .unwrap();
    assert_eq!(e.field, "actions[0].name");
    assert!(
        e.message.contains("expected one of resistance, coulomb"),
        "{e}"
    );
}
