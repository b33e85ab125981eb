//! One diagnosis plant call of the DC motor: the default 1 s experiment (10 000 RK4
//! steps of 0.1 ms, 1001 recorded points) and its 18 symptoms.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gdmi_dc_motor::diagnosis::Diagnosis;
use gdmi_plant::PlantFactory;

fn simulation(c: &mut Criterion) {
    let d = Diagnosis::every();
    let mut plant = d.build().expect("a plant");
    let action = [0.3, 0.2, 0.0, 0.1, 0.0, 0.4, 0.0, 0.0, 0.5];
    let mut out = vec![0.0; d.symptoms.len()];
    c.bench_function(
        "dc-motor diagnosis simulation (9 faults, 18 symptoms)",
        |b| b.iter(|| plant.execute(black_box(&action), &mut out).expect("runs")),
    );
}

criterion_group!(benches, simulation);
criterion_main!(benches);
