//! FMUs that misbehave the way vendors' FMUs do (built from plants/quirky-fmu): each
//! quirk, and what gdmi does about it. The model is x' = −k·x from x0, recorded as `x`.

use gdmi_core::PlantFactory;
use gdmi_fmu::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn quirky() -> &'static gdmi_fmu_pack::QuirkyFmus {
    gdmi_fmu_pack::quirky_for_tests().expect("the quirky FMUs build")
}

fn open(path: &Path) -> Arc<Fmu> {
    Arc::new(Fmu::open(path).unwrap_or_else(|e| panic!("{e}")))
}

fn binding(fmu: Arc<Fmu>, reset: ResetMode) -> FmuBinding {
    FmuBinding {
        experiment: Experiment::with_defaults(&fmu.description, None, None, None).unwrap(),
        fmu,
        fixed: vec![("x0".into(), 3.0)],
        actions: vec!["k".into()],
        outcomes: vec![Outcome {
            variable: "x".into(),
            feature: Feature::Final,
        }],
        schedules: vec![],
        time_limit: None,
        input: None,
        reset,
    }
}

/// x(2 s) = x0·exp(−2k), exact up to the FMU's 20 products of step factors.
fn truth(k: f64) -> f64 {
    3.0 * (-2.0 * k).exp()
}

fn rollouts(factory: &FmuPlantFactory, ks: &[f64]) -> Vec<f64> {
    let mut plant = factory.build().unwrap();
    ks.iter()
        .map(|&k| {
            let mut o = [0.0];
            plant.execute(&[k], &mut o).unwrap();
            o[0]
        })
        .collect()
}

#[test]
fn start_values_are_set_after_setup_experiment_so_an_fmu_that_discards_early_ones_takes_them() {
    let fmu = open(&quirky().discard_before_setup);
    let factory = FmuPlantFactory::new(binding(fmu, ResetMode::Auto)).unwrap();
    let got = rollouts(&factory, &[2.0, 0.5]);
    for (g, k) in got.iter().zip([2.0, 0.5]) {
        assert!(
            (g - truth(k)).abs() < 1e-12,
            "k = {k}: {g} against {}",
            truth(k)
        );
    }
    // Had k and x0 been set before fmi2SetupExperiment, the FMU would have run its
    // start values (k = 1, x0 = 1): x(2) = e^-2.
    assert!((got[0] - (-2f64).exp()).abs() > 0.05);
}

#[test]
fn a_reset_that_lies_is_caught_and_every_rollout_gets_a_new_instance() {
    let fmu = open(&quirky().lying_reset);
    let factory = FmuPlantFactory::new(binding(fmu.clone(), ResetMode::Auto)).unwrap();
    assert_eq!(factory.reset().policy, ResetPolicy::Fresh);
    let why = factory.reset().summary();
    assert!(
        why.contains("fmi2Reset returned OK, but the run after it differed"),
        "{why}"
    );
    assert!(
        factory.describe().contains("reset: fresh"),
        "{}",
        factory.describe()
    );
    let ks = [2.0, 0.5, 1.0];
    for (g, k) in rollouts(&factory, &ks).iter().zip(ks) {
        assert!((g - truth(k)).abs() < 1e-12, "k = {k}: {g}");
    }
    // Trusting the reset (`reset: reuse`) gives garbage from the second rollout on:
    // what gdmi did before it checked.
    let trusting = FmuPlantFactory::new(binding(fmu, ResetMode::Reuse)).unwrap();
    assert_eq!(trusting.reset().policy, ResetPolicy::Reuse);
    let got = rollouts(&trusting, &ks);
    assert!((got[0] - truth(2.0)).abs() < 1e-12);
    assert!((got[1] - truth(0.5)).abs() > 0.1, "stuck: {got:?}");
}

#[test]
fn an_honest_reset_is_checked_and_reused_and_fresh_can_be_asked_for() {
    let fmu = open(&quirky().clean);
    let factory = FmuPlantFactory::new(binding(fmu.clone(), ResetMode::Auto)).unwrap();
    assert_eq!(factory.reset().policy, ResetPolicy::Reuse);
    assert!(factory.reset().reason.contains("bit for bit"));
    let ks = [2.0, 0.5];
    for (g, k) in rollouts(&factory, &ks).iter().zip(ks) {
        assert!((g - truth(k)).abs() < 1e-12);
    }
    let fresh = FmuPlantFactory::new(binding(fmu, ResetMode::Fresh)).unwrap();
    assert_eq!(fresh.reset().policy, ResetPolicy::Fresh);
    assert!(fresh.reset().reason.contains("as the spec asks"));
}

#[test]
fn an_fmu_instantiated_only_once_per_process_runs_one_rollout_at_a_time_on_new_instances() {
    let fmu = open(&quirky().once_per_process);
    assert!(fmu.description.once_per_process);
    let factory = Arc::new(FmuPlantFactory::new(binding(fmu, ResetMode::Reuse)).unwrap());
    assert_eq!(factory.reset().policy, ResetPolicy::Fresh);
    assert!(factory.reset().reason.contains("only once per process"));
    let threads: Vec<_> = (0..3)
        .map(|t| {
            let f = factory.clone();
            std::thread::spawn(move || {
                let ks: Vec<f64> = (0..4).map(|i| 0.25 + 0.5 * (t * 4 + i) as f64).collect();
                (ks.clone(), rollouts(&f, &ks))
            })
        })
        .collect();
    for t in threads {
        let (ks, got) = t.join().unwrap();
        for (g, k) in got.iter().zip(ks) {
            assert!((g - truth(k)).abs() < 1e-12);
        }
    }
}

#[test]
fn a_missing_fmi_function_is_named_when_the_fmu_is_opened() {
    let e = Fmu::open(&quirky().missing_function)
        .err()
        .expect("refused");
    let m = e.to_string();
    assert!(
        m.contains("binaries/x86_64-linux/quirky.so lacks FMI 3.0 functions")
            && m.contains("fmi3InstantiateCoSimulation"),
        "{m}"
    );
}

/// A copy of the clean FMU with its entries renamed or replaced.
fn repacked(
    dir: &Path,
    name: &str,
    edit: impl Fn(&str, Vec<u8>) -> Option<(String, Vec<u8>)>,
) -> PathBuf {
    let out = dir.join(name);
    gdmi_fmu_pack::repacked(&quirky().clean, &out, edit).unwrap();
    out
}

#[test]
fn binaries_that_cannot_load_say_what_is_missing() {
    let dir = tempfile::tempdir().unwrap();
    // A binary for another platform only.
    let other = repacked(dir.path(), "win.fmu", |n, b| {
        Some((
            n.replace("binaries/linux64/quirky.so", "binaries/win64/quirky.dll"),
            b,
        ))
    });
    let m = Fmu::open(&other).err().unwrap().to_string();
    assert!(
        m.contains("no binary for this platform (binaries/linux64), only for win64"),
        "{m}"
    );
    // A library whose name is not the model identifier.
    let renamed = repacked(dir.path(), "renamed.fmu", |n, b| {
        Some((n.replace("quirky.so", "Quirky_1.so"), b))
    });
    let m = Fmu::open(&renamed).err().unwrap().to_string();
    assert!(
        m.contains("binaries/linux64/quirky.so is missing: the model identifier is `quirky`")
            && m.contains("Quirky_1.so"),
        "{m}"
    );
    // A library that needs a system library that is not installed: built here from C,
    // linked against a stub library that is then removed.
    let c = dir.path().join("needs.c");
    std::fs::write(
        &c,
        "int gdmi_absent(void);\nint fmi2GetVersion(void) { return gdmi_absent(); }\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("absent.c"),
        "int gdmi_absent(void) { return 0; }\n",
    )
    .unwrap();
    let cc = |args: &[&str]| {
        let out = std::process::Command::new("cc")
            .current_dir(dir.path())
            .args(args)
            .output()
            .expect("a C compiler (cc) runs");
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    cc(&[
        "-shared",
        "-fPIC",
        "-o",
        "libgdmi_absent.so.3",
        "-Wl,-soname,libgdmi_absent.so.3",
        "absent.c",
    ]);
    cc(&[
        "-shared",
        "-fPIC",
        "-o",
        "needs.so",
        "needs.c",
        "-L.",
        "-l:libgdmi_absent.so.3",
    ]);
    let needs = std::fs::read(dir.path().join("needs.so")).unwrap();
    std::fs::remove_file(dir.path().join("libgdmi_absent.so.3")).unwrap();
    let broken = repacked(dir.path(), "needs.fmu", |n, b| {
        Some((
            n.to_string(),
            if n.ends_with(".so") { needs.clone() } else { b },
        ))
    });
    let m = Fmu::open(&broken).err().unwrap().to_string();
    assert!(
        m.contains("binaries/linux64/quirky.so needs libgdmi_absent.so.3, which is not installed"),
        "{m}"
    );
}

#[test]
fn a_vendor_style_model_description_loads_and_runs() {
    let fmu = open(&quirky().vendor);
    let d = &fmu.description;
    assert!(d.variables.len() > 720, "{}", d.variables.len());
    let k = d.variable("k").unwrap();
    assert!(
        k.description.as_deref().unwrap_or_default().contains('°'),
        "Latin-1 decoded"
    );
    assert_eq!(k.max, Some(1e30), "`1e+030`");
    assert!(
        d.description.as_deref().unwrap_or_default().contains('<')
            || d.variables.iter().any(|v| v
                .description
                .as_deref()
                .unwrap_or_default()
                .contains('<')),
        "`&lt;` decoded"
    );
    for alias in ["x[1]", "a@b", "alias_719"] {
        assert_eq!(d.variable(alias).unwrap().value_reference, 3, "{alias}");
    }
    let steps = d.variable("steps").unwrap();
    assert_eq!(
        (steps.kind, steps.value_reference),
        (Some(ValueKind::Int32), 1)
    );
    assert_eq!(d.variable("time").unwrap().causality, "independent");
    // The outputs FMPy records by default, then a run recording an alias and the
    // Integer that shares k's value reference.
    assert_eq!(Recording::default_names(d), vec!["x".to_string()]);
    let names: Vec<String> = ["x", "x[1]", "steps"].map(String::from).to_vec();
    let recording = Recording::new(d, Some(&names)).unwrap();
    assert_eq!(
        recording.names(),
        vec!["x[1]", "x", "steps"],
        "FMPy's order: Reals, then Integers"
    );
    let e = Experiment::with_defaults(d, None, None, None).unwrap();
    let k_index = d.index_of("k").unwrap();
    let trace = Runner::new(fmu.clone())
        .run_setup(&Setup {
            experiment: &e,
            start_values: &[StartValue {
                variable: k_index,
                values: vec![0.5],
            }],
            schedules: &[],
            input: None,
            recording: &recording,
            limit: None,
        })
        .unwrap();
    let last = trace.time.len() - 1;
    assert_eq!(trace.time[last], 2.0);
    assert_eq!(
        trace.columns[0], trace.columns[1],
        "an alias reads its variable"
    );
    assert!((trace.columns[1][last] - (-1f64).exp()).abs() < 1e-12);
    assert_eq!(trace.columns[2][last], 20.0, "20 steps counted");
}
