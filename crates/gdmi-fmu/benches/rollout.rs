//! One rollout of each project FMU through an FMU plant (release FMUs): the cost of one
//! plant call, to set beside FMPy's `simulate_fmu` on the same FMU and settings.

use criterion::{criterion_group, criterion_main, Criterion};
use gdmi_core::PlantFactory;
use gdmi_fmu::{Experiment, Feature, Fmu, FmuBinding, FmuPlantFactory, Outcome, ResetMode};
use std::sync::Arc;

fn factory(
    fmu: &std::path::Path,
    stop: f64,
    step: f64,
    actions: &[&str],
    outputs: &[&str],
) -> FmuPlantFactory {
    let fmu = Arc::new(Fmu::open(fmu).expect("opens"));
    FmuPlantFactory::new(FmuBinding {
        experiment: Experiment::with_defaults(&fmu.description, None, Some(stop), Some(step))
            .unwrap(),
        fmu,
        fixed: vec![],
        actions: actions.iter().map(|s| s.to_string()).collect(),
        outcomes: outputs
            .iter()
            .map(|v| Outcome {
                variable: v.to_string(),
                feature: Feature::Final,
            })
            .collect(),
        time_limit: None,
        schedules: vec![],
        input: None,
        reset: ResetMode::Auto,
    })
    .expect("binds")
}

fn rollouts(c: &mut Criterion) {
    let dir = gdmi_fmu_pack::workspace_root().join("target/fmus-bench");
    gdmi_fmu_pack::pack_all(&dir, true).expect("packs the release FMUs");
    let tank = factory(
        &dir.join("three_tank.fmu"),
        3000.0,
        20.0,
        &["Q1", "Q2"],
        &["y1", "y2"],
    );
    let mut plant = tank.build().unwrap();
    let mut o = [0.0; 2];
    c.bench_function("three_tank.fmu rollout (3000 s, 150 steps)", |b| {
        b.iter(|| plant.execute(&[25.0, 25.0], &mut o).unwrap())
    });
    let motor = factory(
        &dir.join("dc_motor.fmu"),
        1.0,
        0.01,
        &["U", "M_L"],
        &["w", "I"],
    );
    let mut plant = motor.build().unwrap();
    c.bench_function("dc_motor.fmu rollout (1 s, 100 steps)", |b| {
        b.iter(|| plant.execute(&[24.0, 0.5], &mut o).unwrap())
    });
}

criterion_group!(benches, rollouts);
criterion_main!(benches);
