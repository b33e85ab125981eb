//! The shipped diagnosis specs: the built-in three-tank and DC-motor plants and the
//! project's FMUs of the same machines, declared with the same faults and symptoms, give
//! the same symptoms for the same faults.

use gdmi_spec::{load, load_str, PlantBinding, Spec};
use std::path::{Path, PathBuf};

fn path(name: &str) -> PathBuf {
    gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../specs")
        .join(name)
}

fn spec(name: &str) -> Spec {
    load(&path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The spec `name` with `line` added to its plant (after its `kind:`).
fn spec_with(name: &str, line: &str) -> Spec {
    let p = path(name);
    let text = std::fs::read_to_string(&p).unwrap();
    let at = text.find("  kind: ").expect("a plant kind");
    let end = at + text[at..].find('\n').unwrap() + 1;
    let text = format!("{}{line}\n{}", &text[..end], &text[end..]);
    load_str(&p, &text).unwrap_or_else(|e| panic!("{e}"))
}

/// Symptoms of `faults` (by name, the rest 0) on the spec's plant.
fn symptoms(spec: &Spec, faults: &[(&str, f64)]) -> Vec<f64> {
    let names: Vec<&str> = spec
        .problem
        .actions
        .components()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    let mut action = vec![0.0; names.len()];
    for (n, v) in faults {
        let i = names
            .iter()
            .position(|x| x == n)
            .expect("a fault of the spec");
        action[i] = *v;
    }
    let mut plant = spec.problem.plant.build().expect("the plant builds");
    let mut out = vec![0.0; spec.problem.goal_dim()];
    plant.execute(&action, &mut out).expect("the plant runs");
    out
}

/// The largest difference between the built-in plant's and the FMU's symptoms, relative
/// to the symptom's size (at least 1).
fn agreement(b: &Spec, f: &Spec, scenarios: &[&[(&str, f64)]]) -> f64 {
    assert!(matches!(b.plant, PlantBinding::Diagnosis(_)));
    assert!(matches!(f.plant, PlantBinding::Fmu(_)));
    let names = |s: &Spec| -> Vec<String> {
        s.problem
            .goal
            .iter()
            .map(|g| g.component.name.clone())
            .collect()
    };
    assert_eq!(names(b), names(f), "the same symptoms, in the same order");
    let mut worst: f64 = 0.0;
    for faults in scenarios {
        let (sb, sf) = (symptoms(b, faults), symptoms(f, faults));
        for (k, (x, y)) in sb.iter().zip(&sf).enumerate() {
            let d = (x - y).abs() / x.abs().max(1.0);
            assert!(
                d < 1e-9,
                "{faults:?}: {} built-in {x}, FMU {y}",
                names(b)[k]
            );
            worst = worst.max(d);
        }
        // The scenario is not trivially healthy: the faults move the symptoms.
        if !faults.is_empty() {
            let healthy = symptoms(b, &[]);
            assert!(sb.iter().zip(&healthy).any(|(x, h)| (x - h).abs() > 0.05));
        }
    }
    worst
}

#[test]
fn the_three_tank_fmu_gives_the_built_in_symptoms() {
    let worst = agreement(
        &spec("three_tank_diagnosis.yaml"),
        &spec("three_tank_diagnosis_fmu.yaml"),
        &[
            &[],
            &[("leak2", 0.3)],
            &[("pump_loss2", 0.4)],
            &[("clog13", 0.35), ("bias1", 0.5)],
            &[("leak1", 0.2), ("clog32", 0.3), ("bias3", 0.8)],
            &[("clog20", 0.4), ("pump_loss1", 0.25), ("leak3", 0.45)],
        ],
    );
    println!("three-tank: largest relative difference {worst:e}");
}

#[test]
fn the_dc_motor_fmu_gives_the_built_in_symptoms() {
    let worst = agreement(
        &spec("dc_motor_diagnosis.yaml"),
        &spec("dc_motor_diagnosis_fmu.yaml"),
        &[
            &[],
            &[("resistance", 0.5)],
            &[("coulomb", 0.3), ("load", 0.6)],
            &[("viscous", 0.8), ("flux_loss", 0.4)],
            &[
                ("current_offset", 0.5),
                ("current_gain", 0.7),
                ("speed_gain", 0.3),
            ],
            &[("speed_offset", 1.0), ("load", 1.0), ("resistance", 1.0)],
        ],
    );
    println!("dc-motor: largest relative difference {worst:e}");
}

#[test]
fn constants_and_initial_states_set_alike_on_both() {
    // A cold motor (R = 1.35 Ω instead of 1.52) already turning at 10 rad/s; tanks that
    // start part full: `set` takes the FMU's parameter names on the built-in plants too.
    let motor = "  set: {R: 1.35, w_0: 10}";
    let (b, f) = (
        spec_with("dc_motor_diagnosis.yaml", motor),
        spec_with("dc_motor_diagnosis_fmu.yaml", motor),
    );
    agreement(&b, &f, &[&[], &[("coulomb", 0.4), ("speed_gain", 0.5)]]);
    let warm = symptoms(&spec("dc_motor_diagnosis.yaml"), &[]);
    let cold = symptoms(&b, &[]);
    assert!(warm.iter().zip(&cold).any(|(w, c)| (w - c).abs() > 0.1));
    let tanks = "  set: {h1_0: 20, h2_0: 5, h3_0: 12}";
    agreement(
        &spec_with("three_tank_diagnosis.yaml", tanks),
        &spec_with("three_tank_diagnosis_fmu.yaml", tanks),
        &[&[], &[("leak3", 0.3)]],
    );
}
