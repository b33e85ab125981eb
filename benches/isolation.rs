//! What isolation costs: one rollout of the project's three-tank FMU in gdmi's process
//! and in a worker process (`gdmi worker`, the default), side by side; and the round
//! trip of a `kind: command` plant that does nothing (the Rust fault plant, healthy, and
//! the same in Python), which is the protocol's own cost.
//!
//! `cargo bench --bench isolation`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gdmi_core::{Plant, PlantFactory};
use gdmi_worker::{WorkerFactory, WorkerSpec};
use std::path::Path;
use std::time::Duration;

fn spec_with(isolation: &str) -> gdmi_spec::Spec {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let path = root.join("specs/three_tank_levels.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replacen(
        "\nplant:\n",
        &format!("\nplant:\n  isolation: {isolation}\n"),
        1,
    );
    let fmu = gdmi_fmu_pack::workspace_root().join("target/fmus-bench/three_tank.fmu");
    let text = text.replace("../target/fmus/three_tank.fmu", &fmu.display().to_string());
    assert!(text.contains("fmus-bench"));
    // On disk, for the worker to read; a folder of its own, as no spec of the project.
    let copy = std::env::temp_dir().join(format!("gdmi-bench-isolation-{isolation}.yaml"));
    std::fs::write(&copy, text).unwrap();
    let spec = gdmi_spec::load(&copy).unwrap();
    spec.start_plant().unwrap();
    spec
}

fn rollout(plant: &mut dyn Plant, action: &[f64]) -> f64 {
    let mut outcome = vec![0.0; plant.outcome_dim()];
    plant.execute(action, &mut outcome).unwrap();
    outcome[0]
}

fn fmu(c: &mut Criterion) {
    let dir = gdmi_fmu_pack::workspace_root().join("target/fmus-bench");
    gdmi_fmu_pack::pack_all(&dir, true).expect("packs the release FMUs");
    gdmi_worker::set_host(env!("CARGO_BIN_EXE_gdmi").into());
    let mut group = c.benchmark_group("three_tank_fmu_rollout");
    group.measurement_time(Duration::from_secs(20));
    let specs = [spec_with("none"), spec_with("process")];
    let mut plants: Vec<Box<dyn Plant>> = specs
        .iter()
        .map(|s| s.problem.plant.build().unwrap())
        .collect();
    let action = [20.0, 15.0];
    let first: Vec<u64> = plants
        .iter_mut()
        .map(|p| rollout(p.as_mut(), &action).to_bits())
        .collect();
    assert_eq!(first[0], first[1], "the same outcome, bit for bit");
    for (name, plant) in ["in_process", "isolated"]
        .into_iter()
        .zip(plants.iter_mut())
    {
        group.bench_function(name, |b| {
            b.iter(|| rollout(plant.as_mut(), black_box(&action)))
        });
    }
    // With a core to spare (one job on this machine's two), the job watches for the
    // reply's arrival instead of sleeping through it.
    let one_job = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let plant = &mut plants[1];
    group.bench_function("isolated_one_job", |b| {
        b.iter_custom(|iters| {
            one_job.install(|| {
                let t = std::time::Instant::now();
                for _ in 0..iters {
                    black_box(rollout(plant.as_mut(), black_box(&action)));
                }
                t.elapsed()
            })
        })
    });
    group.finish();
    drop(plants);
    for s in &specs {
        let _ = std::fs::remove_file(&s.path);
    }
}

fn trivial_command(program: &str, args: &[&str]) -> WorkerFactory {
    WorkerFactory::new(WorkerSpec {
        program: program.into(),
        args: args.iter().map(Into::into).collect(),
        cwd: None,
        env: vec![],
        actions: vec!["u1".into(), "u2".into()],
        outcomes: vec!["y1".into(), "y2".into()],
        fingerprint: None,
        timeout: Some(Duration::from_secs(5)),
        grace: std::time::Duration::ZERO,
        startup_timeout: Duration::from_secs(30),
        label: "trivial".into(),
    })
}

/// The healthy fault plant, built as the tests build it.
fn fault_plant() -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let target = root.join("target/fmu-build");
    let status = std::process::Command::new(std::env::var_os("CARGO").unwrap_or("cargo".into()))
        .current_dir(root)
        .args([
            "build",
            "--quiet",
            "--release",
            "-p",
            "gdmi-fault-plant",
            "--target-dir",
        ])
        .arg(&target)
        .status()
        .unwrap();
    assert!(status.success());
    target
        .join("release/gdmi-fault-plant")
        .display()
        .to_string()
}

const PYTHON_TRIVIAL: &str = r#"
import json, os
req = os.fdopen(3, "r"); rep = os.fdopen(4, "w")
rep.write(json.dumps({"protocol": 1, "actions": ["u1", "u2"], "outcomes": ["y1", "y2"]}) + "\n"); rep.flush()
for line in req:
    r = json.loads(line); u = r["execute"]
    rep.write(json.dumps({"id": r["id"], "outcome": [u[0], u[1]]}) + "\n"); rep.flush()
"#;

fn command(c: &mut Criterion) {
    let mut group = c.benchmark_group("command_round_trip");
    let rust = fault_plant();
    for (name, factory) in [
        ("rust_fault_plant", trivial_command(&rust, &[])),
        // A plant that computes as long as a three-tank rollout: the wake-ups' cost.
        (
            "rust_fault_plant_busy_500us",
            trivial_command(&rust, &["--busy", "500"]),
        ),
        (
            "python",
            trivial_command("python3", &["-c", PYTHON_TRIVIAL]),
        ),
    ] {
        let mut plant = factory.build().unwrap();
        rollout(plant.as_mut(), &[0.1, 0.2]);
        group.bench_function(name, |b| {
            b.iter(|| rollout(plant.as_mut(), black_box(&[0.1, 0.2])))
        });
    }
    group.finish();
}

criterion_group!(benches, fmu, command);
criterion_main!(benches);
