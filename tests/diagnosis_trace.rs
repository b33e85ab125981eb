//! End-to-end: `gdmi diagnose --trace` reads a measured run of the machine (FMPy's CSV
//! layout) into the spec's symptoms with the spec's own features. The run here is the
//! project's three-tank FMU simulated by `gdmi fmu simulate` with a leak in tank 2, on the
//! spec's experiment (`specs/traces/three_tank_inputs.csv`).

mod common;

use common::diagnosis::diagnose;
use common::{gdmi, gdmi_with_fmus, json_ok, stderr, text};
use serde_json::Value;
use std::path::Path;

/// The three-tank FMU's run with `faults` set, on the diagnosis specs' experiment, every
/// `step` seconds, written to `out`.
fn simulate(faults: &str, step: &str, out: &Path) {
    let run = gdmi_with_fmus(&[
        "fmu",
        "simulate",
        "target/fmus/three_tank.fmu",
        "--start-values",
        faults,
        "--stop-time",
        "3200",
        "--output-interval",
        step,
        "--input-file",
        "specs/traces/three_tank_inputs.csv",
        "--output-variables",
        "y1,y2,y3",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
}

/// What the spec's own plant gives for the action `faults` (in the spec's order).
fn plant_symptoms(spec: &str, faults: &[f64]) -> Vec<f64> {
    // An FMU plant runs in a worker process: this binary's gdmi hosts it.
    gdmi_worker::set_host(env!("CARGO_BIN_EXE_gdmi").into());
    let spec = gdmi_spec::load(Path::new(spec)).expect("the spec loads");
    let mut plant = spec.problem.plant.build().expect("the plant builds");
    let mut y = vec![0.0; spec.problem.goal.len()];
    plant.execute(faults, &mut y).expect("the plant runs");
    y
}

fn observed(v: &Value) -> Vec<f64> {
    let names: Vec<String> = gdmi_spec::load(Path::new("specs/three_tank_diagnosis.yaml"))
        .unwrap()
        .goal_names()
        .iter()
        .map(|s| s.to_string())
        .collect();
    names
        .iter()
        .map(|n| {
            v["observed"][n]
                .as_f64()
                .unwrap_or_else(|| panic!("{n}: {v:#}"))
        })
        .collect()
}

#[test]
fn a_measured_run_is_read_into_the_specs_symptoms_and_diagnosed() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (spec, model) = common::diagnosis::small_tank(dir.path());
    let traces = dir.path().join("traces");
    std::fs::create_dir(&traces).unwrap();
    let leak = traces.join("b_leak2.csv");
    simulate("leak2=0.2", "10", &leak);
    simulate("leak2=0", "10", &traces.join("a_healthy.csv"));

    // The symptoms read off the FMU's trace are the built-in plant's for the same
    // faults, and the FMU plant's of the FMU spec (the same features, the same run).
    let mut faults = vec![0.0; 11];
    faults[1] = 0.2;
    let built_in = plant_symptoms("specs/three_tank_diagnosis.yaml", &faults);
    gdmi_fmu_pack::packed_for_tests().unwrap();
    let fmu = plant_symptoms("specs/three_tank_diagnosis_fmu.yaml", &faults);
    {
        let trace = leak.to_str().unwrap();
        let out = diagnose(
            &spec,
            &model,
            &["--trace", trace, "--refine-calls", "30", "--format", "json"],
        );
        let v = json_ok(&out);
        let seen = observed(&v);
        for (i, ((a, b), c)) in seen.iter().zip(&built_in).zip(&fmu).enumerate() {
            assert!(
                (a - b).abs() < 1e-6 && (a - c).abs() < 1e-6,
                "{i}: {a} {b} {c}"
            );
        }
        assert_eq!(v["symptoms"], leak.to_str().unwrap());
        let top = &v["candidates"][0]["causes"];
        assert_eq!(
            top.as_object().unwrap().keys().collect::<Vec<_>>(),
            vec!["leak2"],
            "{v:#}"
        );
        assert!((top["leak2"].as_f64().unwrap() - 0.2).abs() < 0.01, "{v:#}");
    }

    // A folder: every trace in it, by name; the healthy machine is healthy.
    let folder = traces.to_str().unwrap();
    let out = diagnose(
        &spec,
        &model,
        &["--trace", folder, "--refine-calls", "0", "--format", "json"],
    );
    let v = json_ok(&out);
    let runs = v.as_array().expect("one diagnosis per trace");
    assert_eq!(runs.len(), 2, "{v:#}");
    assert!(runs[0]["symptoms"]
        .as_str()
        .unwrap()
        .ends_with("a_healthy.csv"));
    assert_eq!(runs[0]["detected"], false, "{:#}", runs[0]);
    assert_eq!(runs[1]["detected"], true, "{:#}", runs[1]);
}

/// The columns of a trace `gdmi fmu simulate` wrote: each name and its values.
fn columns(path: &Path) -> Vec<(String, Vec<f64>)> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let mut cols: Vec<(String, Vec<f64>)> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|n| (n.trim_matches('"').to_string(), vec![]))
        .collect();
    for line in lines {
        for (c, cell) in cols.iter_mut().zip(line.split(',')) {
            c.1.push(cell.parse().unwrap());
        }
    }
    cols
}

/// Sensor noise as a real sensor makes it — white per sample, a bias per run — added to
/// the samples of a measured run of the healthy machine, and the symptoms read off the
/// noisy run with the spec's own features: the detection test, in the covariance the
/// spec derives from its sensors, alarms at the rate asked (1 %). Tested as if the
/// symptoms were independent, the same runs alarm several times as often.
#[test]
fn per_sample_sensor_noise_on_a_measured_run_alarms_at_the_rate_asked() {
    use rand_distr::{Distribution, StandardNormal};
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("healthy.csv");
    simulate("leak2=0", "10", &csv);
    let shipped = std::fs::read_to_string("specs/three_tank_diagnosis_fmu.yaml").unwrap();
    assert!(
        shipped.contains("    y1: {noise: 0.3}\n"),
        "the shipped sensors"
    );
    // The shipped sensors with a bias of a third of their white noise.
    let biased = shipped
        .replace("{noise: 0.3}", "{noise: 0.3, bias: 0.1}")
        .replace(
            "../target/fmus/",
            &format!("{}/target/fmus/", env!("CARGO_MANIFEST_DIR")),
        );
    let path = dir.path().join("biased.yaml");
    std::fs::write(&path, biased).unwrap();
    gdmi_fmu_pack::packed_for_tests().unwrap();
    let spec = gdmi_spec::load(&path).expect("the spec loads");
    let noise = spec.diagnosis.as_ref().unwrap().noise.clone();
    assert_eq!(noise.sensors.len(), 3);
    let reading = spec.plant.trace_reading().unwrap();
    let cols = columns(&csv);
    let time = &cols[0].1;
    assert_eq!(time.len(), 321);
    let signal = |name: &str| cols.iter().position(|(n, _)| n == name).unwrap();
    let read = |cols: &[(String, Vec<f64>)]| -> Vec<f64> {
        reading
            .symptoms
            .iter()
            .map(|(s, f)| f.of(time, &cols[signal(s)].1))
            .collect()
    };
    let clean = read(&cols);
    let n = clean.len();
    let threshold = gdmi_diagnosis::NoiseModel::threshold(n, 0.01);
    let independent = gdmi_diagnosis::NoiseModel::independent(noise.std.clone());
    let mut rng = gdmi_core::rng::stream(11, 0);
    let draws = 4000;
    let (mut whitened, mut diagonal) = (0, 0);
    for _ in 0..draws {
        let mut noisy = cols.clone();
        for (name, values) in noisy.iter_mut().skip(1) {
            let s = noise.sensors.iter().find(|s| &s.signal == name).unwrap();
            let z: f64 = StandardNormal.sample(&mut rng);
            let bias = s.bias * z;
            for v in values.iter_mut() {
                let white: f64 = StandardNormal.sample(&mut rng);
                *v += s.noise * white + bias;
            }
        }
        let y = read(&noisy);
        whitened += usize::from(noise.chi2(&y, &clean) > threshold);
        diagonal += usize::from(independent.chi2(&y, &clean) > threshold);
    }
    let (w, d) = (
        whitened as f64 / draws as f64,
        diagonal as f64 / draws as f64,
    );
    eprintln!("false alarms: whitened {w}, as if independent {d}");
    // 1 % asked; the binomial standard error at 4000 draws is 0.16 %.
    assert!((0.006..0.015).contains(&w), "whitened: {w}");
    assert!(d > 3.0 * w, "as if independent: {d} (whitened {w})");
}

/// `gdmi evaluate --traces DIR` scores the diagnoses of a folder of measured runs
/// against their true faults (`faults.csv`) as `--scenarios` scores sampled ones; a
/// folder whose true faults do not match its traces is bad input, named by line.
#[test]
fn a_folder_of_traces_with_known_faults_is_evaluated() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let (spec, model) = common::diagnosis::small_tank(dir.path());
    let traces = dir.path().join("runs");
    std::fs::create_dir(&traces).unwrap();
    simulate("leak2=0", "10", &traces.join("healthy.csv"));
    simulate("leak2=0.2", "10", &traces.join("leak.csv"));
    simulate("clog13=0.3", "10", &traces.join("clog.csv"));
    let faults = traces.join("faults.csv");
    std::fs::write(
        &faults,
        "trace,leak2,clog13\nhealthy.csv,0,0\nleak.csv,0.2,0\nclog.csv,0,0.3\n",
    )
    .unwrap();
    let evaluate = |extra: &[&str]| {
        let mut args = vec![
            "evaluate",
            spec.to_str().unwrap(),
            "--model",
            model.to_str().unwrap(),
            "--traces",
            traces.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        gdmi(&args)
    };
    let v = json_ok(&evaluate(&["--refine-calls", "30", "--format", "json"]));
    assert_eq!(v["prior"], "traces", "{v:#}");
    assert_eq!(v["scenarios"], 3);
    assert_eq!(v["by_fault_count"], serde_json::json!([1, 2, 0, 0]));
    assert_eq!(v["false_alarm_rate"], 0.0, "{v:#}");
    assert_eq!(v["detection_rate"], 1.0, "{v:#}");
    assert_eq!(v["top1_single"], 1.0, "{v:#}");
    assert!(v["rmse_pct"]["overall"].as_f64().unwrap() < 2.0, "{v:#}");

    let refused = |needles: &[&str]| {
        let out = evaluate(&[]);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{e}");
        for n in needles {
            assert!(e.contains(n), "`{n}` not in: {e}");
        }
    };
    let truth = faults.display().to_string();
    std::fs::write(
        &faults,
        "trace,leak2\nhealthy.csv,0\nleak.csv,0.2\nclog.csv,0\ngone.csv,0\n",
    )
    .unwrap();
    refused(&[&format!("{truth}:5:1"), "no trace `gone.csv`"]);
    std::fs::write(&faults, "trace,leak2\nhealthy.csv,0\nleak.csv,0.2\n").unwrap();
    refused(&["clog.csv: the trace has no row"]);
    std::fs::write(
        &faults,
        "trace,leak2\nhealthy.csv,0\nleak.csv,0.7\nclog.csv,0\n",
    )
    .unwrap();
    refused(&[
        &format!("{truth}:3:10"),
        "`leak2`: expected a value in its range [0, 0.5], found `0.7`",
    ]);
    std::fs::write(&faults, "trace,leak9\nhealthy.csv,0\n").unwrap();
    refused(&[&format!("{truth}:1:7"), "`leak9` is not a cause"]);
    std::fs::remove_file(&faults).unwrap();
    refused(&["faults.csv: no such file", "a row per trace"]);
}

/// `gdmi check` spells out what the sensors make of each symptom's noise: a reading at
/// rest is one sample (the sensor's own 0.05 A); a mean over 50 ms of 1 ms samples is the
/// trapezoid's over 51, σ·√(49 + 2·¼)/50.
#[test]
fn check_shows_the_noise_each_symptom_gets_from_its_sensor() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let out = gdmi(&["check", "specs/dc_motor_diagnosis.yaml"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let said = text(&out.stdout);
    let mean = 0.05 * 49.5f64.sqrt() / 50.0;
    assert!((mean - 0.007036).abs() < 5e-7);
    assert!(
        said.contains("sensor I (0.05 per sample): I_rest 0.05000, I_start 0.007036,"),
        "{said}"
    );
    assert!(said.contains("sensor w (0.5 per sample): w_rest 0.5000, w_start 0.07036,"));
}

#[test]
fn a_trace_that_cannot_be_read_into_the_symptoms_is_bad_input() {
    std::env::set_current_dir(env!("CARGO_MANIFEST_DIR")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let spec = "specs/three_tank_diagnosis.yaml";
    let refused = |trace: &Path, spec: &str, needles: &[&str]| {
        // No model: the trace is read before any training.
        let out = gdmi(&["diagnose", spec, "--trace", trace.to_str().unwrap()]);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{e}");
        for n in needles {
            assert!(e.contains(n), "`{n}` not in: {e}");
        }
        assert!(out.stdout.is_empty(), "{}", text(&out.stdout));
    };
    // Recorded every 5 s, not on the spec's 10 s grid: the second row is named.
    let fine = dir.path().join("fine.csv");
    simulate("leak2=0.2", "5", &fine);
    refused(
        &fine,
        spec,
        &[
            &format!("{}:3:1", fine.display()),
            "time 5 s where the grid has 10 s",
            "every 10 s from 0 to 3200 s (321 rows)",
        ],
    );
    // Cut short.
    let short = dir.path().join("short.csv");
    let whole = std::fs::read_to_string(&fine).unwrap();
    let rows: Vec<&str> = whole
        .lines()
        .take(1)
        .chain(whole.lines().skip(1).step_by(2).take(50))
        .collect();
    std::fs::write(&short, rows.join("\n")).unwrap();
    refused(&short, spec, &["the trace ends at 490 s"]);
    // A signal the symptoms read is missing.
    let columns = dir.path().join("columns.csv");
    std::fs::write(&columns, "\"time\",\"y1\",\"y2\"\n0,0,0\n").unwrap();
    refused(&columns, spec, &["no column `y3`", "the trace has y1, y2"]);
    // A cell that is not a number, by line and column.
    let cell = dir.path().join("cell.csv");
    std::fs::write(&cell, "time,y1,y2,y3\n0,0,0,0\n10,0,x,0\n").unwrap();
    refused(
        &cell,
        spec,
        &[
            &format!("{}:3:6", cell.display()),
            "`y2`: expected a finite number",
        ],
    );
    // A plant whose outcomes are no features of a run reads no trace.
    let arm = dir.path().join("arm.yaml");
    std::fs::write(
        &arm,
        "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01, noise: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01, noise: 0.01}\ndiagnosis: {scenarios: 10}\n",
    )
    .unwrap();
    refused(
        &fine,
        arm.to_str().unwrap(),
        &["reads its symptoms off no recorded run"],
    );
    // An empty folder.
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    refused(&empty, spec, &["holds no trace"]);
    // --trace and --symptoms are one or the other.
    let out = gdmi(&[
        "diagnose",
        spec,
        "--trace",
        fine.to_str().unwrap(),
        "--symptoms",
        "specs/symptoms/three_tank_leak2.yaml",
    ]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}
