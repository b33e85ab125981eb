//! The project's own FMUs through gdmi-fmu: import, runs, plants, failures, bindings.

use gdmi_core::{PlantError, PlantFactory};
use gdmi_fmu::*;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

fn fmu_path(name: &str) -> PathBuf {
    let all = gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    all.iter()
        .find(|p| p.file_name().is_some_and(|f| f == name))
        .cloned()
        .expect("packed")
}

fn open(name: &str) -> Arc<Fmu> {
    Arc::new(Fmu::open(&fmu_path(name)).expect("opens"))
}

fn vr(fmu: &Fmu, name: &str) -> u32 {
    fmu.description.variable(name).unwrap().value_reference
}

fn tank_binding(fmu: Arc<Fmu>, limit: Option<Duration>) -> FmuBinding {
    FmuBinding {
        experiment: Experiment::with_defaults(&fmu.description, None, Some(600.0), Some(20.0))
            .unwrap(),
        fmu,
        fixed: vec![("leak3".into(), 0.1)],
        actions: vec!["Q1".into(), "Q2".into()],
        outcomes: vec![
            Outcome {
                variable: "y1".into(),
                feature: Feature::Final,
            },
            Outcome {
                variable: "y2".into(),
                feature: Feature::Mean(Window {
                    from: Some(300.0),
                    to: None,
                }),
            },
            Outcome {
                variable: "y1".into(),
                feature: Feature::Crossing {
                    threshold: 10.0,
                    direction: Direction::Up,
                    window: Window::default(),
                },
            },
        ],
        time_limit: limit,
        schedules: vec![],
        input: None,
        reset: ResetMode::Auto,
    }
}

#[test]
fn the_three_tank_fmu_gives_the_physics_crates_numbers() {
    let fmu = open("three_tank.fmu");
    let d = &fmu.description;
    assert_eq!(d.fmi_version, FmiVersion::V2);
    assert_eq!(d.model_name, "three_tank");
    assert_eq!(d.co_simulation.as_deref(), Some("three_tank"));
    assert!(
        !fmu.reduced_description,
        "the fmi crate reads our file as it is"
    );
    let e = Experiment::with_defaults(d, None, None, None).unwrap();
    assert_eq!((e.start, e.stop, e.step), (0.0, 1500.0, 10.0));
    let mut runner = Runner::new(fmu.clone());
    let record = [vr(&fmu, "y1"), vr(&fmu, "h2"), vr(&fmu, "y3")];
    let start = [(vr(&fmu, "Q1"), 30.0), (vr(&fmu, "bias1"), 0.5)];
    let trace = runner.run(&e, &start, &record, None).unwrap();
    assert_eq!(trace.time.len(), 151);
    assert_eq!(trace.time[150], 1500.0);
    // The same machine stepped directly, communication step by communication step.
    let mut m = gdmi_three_tank::ThreeTank::new(
        Default::default(),
        gdmi_three_tank::Faults {
            bias: [0.5, 0.0, 0.0],
            ..Default::default()
        },
    );
    m.q = [30.0, 25.0];
    for _ in 0..150 {
        m.step(10.0);
    }
    assert_eq!(trace.columns[0][150], m.measured()[0]);
    assert_eq!(trace.columns[1][150], m.levels()[1]);
    assert_eq!(trace.columns[2][150], m.measured()[2]);
    // A second run on the same (reset) instance repeats the first exactly.
    let again = runner.run(&e, &start, &record, None).unwrap();
    assert_eq!(again, trace);
}

#[test]
fn the_dc_motor_fmu_reads_its_load_profile_from_resources() {
    // The fmi crate hands FMI 3.0 FMUs the resources path without its trailing
    // separator; this FMU appends the file name as the standard allows, so it only finds
    // its table through the links gdmi-fmu makes.
    let fmu = open("dc_motor.fmu");
    assert_eq!(fmu.description.fmi_version, FmiVersion::V3);
    assert!(
        fmu.reduced_description,
        "the fmi crate refuses `unit` on Float64 variables, legal in FMI 3.0"
    );
    let e = Experiment::with_defaults(&fmu.description, None, None, None).unwrap();
    assert_eq!((e.stop, e.step), (1.0, 0.001));
    let record = [vr(&fmu, "I"), vr(&fmu, "w"), vr(&fmu, "M_load")];
    let trace = Runner::new(fmu.clone())
        .run(&e, &[(vr(&fmu, "M_L"), 1.0)], &record, None)
        .unwrap();
    let at = |t: f64| {
        trace
            .time
            .iter()
            .position(|&s| (s - t).abs() < 1e-9)
            .unwrap()
    };
    assert_eq!(trace.columns[2][at(0.4)], 0.0);
    assert_eq!(trace.columns[2][at(0.6)], 1.0);
    // Before the step the motor runs at the no-load speed, after it at the loaded one.
    let p = gdmi_dc_motor::Params::default();
    let f = gdmi_dc_motor::Faults::default();
    let (_, w0) = gdmi_dc_motor::DcMotor::steady_state(&p, &f, 24.0, 0.0);
    let (i1, w1) = gdmi_dc_motor::DcMotor::steady_state(&p, &f, 24.0, 1.0);
    assert!((trace.columns[1][at(0.49)] - w0).abs() < 1e-2);
    assert!((trace.columns[1][at(1.0)] - w1).abs() < 1e-2);
    assert!((trace.columns[0][at(1.0)] - i1).abs() < 1e-3);
}

#[test]
fn an_fmu_plant_runs_rollouts_that_reset_and_agree_across_threads() {
    let factory = FmuPlantFactory::new(tank_binding(open("three_tank.fmu"), None)).unwrap();
    assert!(factory.describe().contains("FMU three_tank (FMI 2.0"));
    let mut plant = factory.build().unwrap();
    assert_eq!((plant.action_dim(), plant.outcome_dim()), (2, 3));
    let mut a = [0.0; 3];
    let mut b = [0.0; 3];
    plant.execute(&[40.0, 20.0], &mut a).unwrap();
    plant.execute(&[10.0, 60.0], &mut b).unwrap();
    assert!(
        a[0] > b[0] + 5.0,
        "more flow into tank 1 raises it: {a:?} {b:?}"
    );
    assert!(
        a[2] > 0.0 && a[2] < 600.0,
        "tank 1 crosses 10 cm within the run: {a:?}"
    );
    let mut again = [0.0; 3];
    plant.execute(&[40.0, 20.0], &mut again).unwrap();
    assert_eq!(again, a, "a reset instance repeats the rollout exactly");
    let results: Vec<[f64; 3]> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..3)
            .map(|_| {
                s.spawn(|| {
                    let mut p = factory.build().unwrap();
                    let mut o = [0.0; 3];
                    p.execute(&[40.0, 20.0], &mut o).unwrap();
                    o
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(results.iter().all(|o| *o == a), "{results:?}");
}

#[test]
fn failed_rollouts_are_plant_errors_with_the_fmus_messages() {
    let fmu = open("three_tank.fmu");
    let mut binding = tank_binding(fmu.clone(), None);
    binding.actions = vec!["Q1".into(), "leak2".into()];
    let factory = FmuPlantFactory::new(binding).unwrap();
    let mut plant = factory.build().unwrap();
    let mut o = [0.0; 3];
    let e = plant.execute(&[30.0, 1.5], &mut o).unwrap_err();
    let PlantError::Failed(message) = &e else {
        panic!("{e:?}")
    };
    assert!(message.contains("fmi2ExitInitializationMode"), "{message}");
    assert!(
        message.contains("parameter `leak2` = 1.5 is outside its range [0, 1]"),
        "{message}"
    );
    // The plant recovers: the next rollout runs.
    plant.execute(&[30.0, 0.5], &mut o).unwrap();
    // A wall-clock limit of zero stops the run at its first step.
    let factory = FmuPlantFactory::new(tank_binding(fmu, Some(Duration::ZERO))).unwrap();
    let e = factory
        .build()
        .unwrap()
        .execute(&[30.0, 20.0], &mut o)
        .unwrap_err();
    assert_eq!(e, PlantError::Timeout { seconds: 0.0 });
}

#[test]
fn bindings_are_checked_against_the_model_description() {
    let fmu = open("dc_motor.fmu");
    let d = &fmu.description;
    let e = settable(d, "Psy").unwrap_err();
    assert!(
        matches!(&e, BindError::Unknown { closest, .. } if closest[0] == "Psi"),
        "{e}"
    );
    assert!(e.to_string().contains("closest names are Psi"), "{e}");
    assert!(matches!(
        settable(d, "w"),
        Err(BindError::NotSettable { .. })
    ));
    assert!(matches!(
        settable(d, "time"),
        Err(BindError::NotSettable { .. })
    ));
    assert!(settable(d, "U").is_ok() && settable(d, "f_R").is_ok());
    assert!(matches!(
        readable(d, "R"),
        Err(BindError::NotReadable { .. })
    ));
    assert!(readable(d, "M_load").is_ok());
}

#[test]
fn without_the_resource_links_the_fmu_cannot_find_its_table() {
    let fmu = Fmu::open(&fmu_path("dc_motor.fmu")).unwrap();
    let link = fmu.unpacked_dir().join("resourcesload_profile.csv");
    assert!(
        link.exists(),
        "gdmi-fmu links the name the FMU will ask for"
    );
    std::fs::remove_file(&link).unwrap();
    let e = Instance::new(&fmu, "dc_motor")
        .err()
        .expect("instantiation fails");
    assert!(e.0.contains("instantiation"), "{e}");
    assert!(
        e.0.contains("resourcesload_profile.csv"),
        "the FMU's own message: {e}"
    );
}

/// A copy of `fmu` whose model description went through `edit`.
fn edited_copy(
    fmu: &std::path::Path,
    dir: &std::path::Path,
    edit: impl Fn(&str) -> String,
) -> PathBuf {
    use std::io::{Read, Write};
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
    let out = dir.join(fmu.file_name().unwrap());
    let mut z = zip::ZipWriter::new(std::fs::File::create(&out).unwrap());
    for i in 0..archive.len() {
        let mut f = archive.by_index(i).unwrap();
        let mut bytes = vec![];
        f.read_to_end(&mut bytes).unwrap();
        if f.name() == "modelDescription.xml" {
            bytes = edit(std::str::from_utf8(&bytes).unwrap()).into_bytes();
        }
        z.start_file(f.name(), zip::write::SimpleFileOptions::default())
            .unwrap();
        z.write_all(&bytes).unwrap();
    }
    z.finish().unwrap();
    out
}

#[test]
fn vendor_annotations_the_fmi_crate_refuses_still_load() {
    // AMESim-style per-variable annotations: legal FMI 2.0, refused by the fmi crate 0.8.
    let dir = tempfile::tempdir().unwrap();
    let path = edited_copy(&fmu_path("three_tank.fmu"), dir.path(), |xml| {
        xml.replacen(
            "<Real start=\"25.0\" min=\"0.0\" max=\"150.0\" unit=\"cm3/s\"/>",
            "<Real start=\"25.0\" min=\"0.0\" max=\"150.0\" unit=\"cm3/s\"/>\n      <Annotations><Tool name=\"AMESim\"><Data/></Tool></Annotations>",
            1,
        )
    });
    let fmu = Arc::new(Fmu::open(&path).unwrap());
    assert!(fmu.reduced_description, "the fallback was used");
    assert_eq!(
        fmu.description.variable("Q1").unwrap().start.as_deref(),
        Some("25.0")
    );
    let e = Experiment::with_defaults(&fmu.description, None, Some(100.0), None).unwrap();
    let trace = Runner::new(fmu.clone())
        .run(&e, &[(vr(&fmu, "Q1"), 30.0)], &[vr(&fmu, "h1")], None)
        .unwrap();
    assert!(trace.columns[0].last().unwrap() > &1.0);
    // A wrong GUID is refused at instantiation, with the FMU's message.
    let path = edited_copy(&fmu_path("three_tank.fmu"), dir.path(), |xml| {
        let token = Fmu::open(&fmu_path("three_tank.fmu"))
            .unwrap()
            .description
            .token;
        xml.replace(&token, "{00000000-0000-0000-0000-000000000000}")
    });
    let fmu = Fmu::open(&path).unwrap();
    let e = Instance::new(&fmu, "x").err().unwrap();
    assert!(e.0.contains("does not match the model's"), "{e}");
}

#[test]
fn scheduled_inputs_change_during_the_run() {
    let fmu = open("three_tank.fmu");
    let mut binding = tank_binding(fmu.clone(), None);
    // Pump 1 off until 300 s, then at 50 cm3/s; the action sets only Q2.
    binding.actions = vec!["Q2".into()];
    binding.schedules = vec![("Q1".into(), vec![(0.0, 0.0), (300.0, 50.0)])];
    binding.outcomes[2].feature = Feature::Crossing {
        threshold: 1.0,
        direction: Direction::Up,
        window: Window::default(),
    };
    let factory = FmuPlantFactory::new(binding.clone()).unwrap();
    let mut o = [0.0; 3];
    factory.build().unwrap().execute(&[0.0], &mut o).unwrap();
    assert!(
        o[2] > 300.0 && o[2] < 340.0,
        "tank 1 starts filling at 300 s: {o:?}"
    );
    binding.schedules = vec![("leak1".into(), vec![(0.0, 0.1)])];
    let e = FmuPlantFactory::new(binding).err().unwrap();
    assert!(matches!(e, BindError::NotAnInput { .. }), "{e}");
}

#[test]
fn a_diverging_model_is_a_failed_call_not_a_panic() {
    // An inductance of 1 nH makes the motor's RK4 step (0.1 ms) explode to infinity.
    let fmu = open("dc_motor.fmu");
    let factory = FmuPlantFactory::new(FmuBinding {
        experiment: Experiment::with_defaults(&fmu.description, None, Some(0.05), Some(0.01))
            .unwrap(),
        fmu,
        fixed: vec![("L".into(), 1e-9)],
        actions: vec!["U".into()],
        outcomes: vec![Outcome {
            variable: "I".into(),
            feature: Feature::Final,
        }],
        time_limit: None,
        schedules: vec![],
        input: None,
        reset: ResetMode::Auto,
    })
    .unwrap();
    let mut plant = factory.build().unwrap();
    let mut o = [0.0];
    let e = plant.execute(&[24.0], &mut o).unwrap_err();
    let PlantError::Failed(m) = &e else {
        panic!("{e:?}")
    };
    assert!(
        m.contains("fmi3DoStep") && m.contains("output `I` is"),
        "{m}"
    );
}

#[test]
fn a_runner_refuses_a_run_too_large_before_it_allocates_or_steps() {
    let fmu = open("three_tank.fmu");
    let y1 = vr(&fmu, "y1");
    let mut runner = Runner::new(fmu);
    // Built by hand, past every check a caller makes.
    let e = Experiment {
        start: 0.0,
        stop: 1500.0,
        step: 1e-300,
        tolerance: None,
    };
    match runner.run(&e, &[], &[y1], None) {
        Err(RunError::TooLarge(ExperimentError::TooManySteps { steps, .. })) => {
            assert_eq!(steps, 1.5e303)
        }
        other => panic!("{other:?}"),
    }
    // The runner is fine afterwards.
    let ok = Experiment { step: 100.0, ..e };
    assert_eq!(runner.run(&ok, &[], &[y1], None).unwrap().time.len(), 16);
}

#[test]
fn an_fmu_is_unpacked_into_a_folder_named_for_this_process_and_removed_with_it() {
    let fmu = Fmu::open(&fmu_path("three_tank.fmu")).unwrap();
    let dir = fmu.unpacked_dir().to_path_buf();
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    assert!(
        name.starts_with(&format!("gdmi-fmu-{}-", std::process::id())),
        "{name}"
    );
    assert!(dir.join("modelDescription.xml").is_file());
    // Its environment hands the folder to a child process.
    let env = fmu.shared_env();
    assert_eq!(env[1].1, dir.as_os_str());
    drop(fmu);
    assert!(!dir.exists());
}
