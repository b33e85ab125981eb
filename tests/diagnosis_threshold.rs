//! End-to-end: `gdmi evaluate --scenarios --prior threshold` on a small three-tank
//! diagnoser: the detection limits measured on the plant, faults drawn from them up, and
//! the figures by band.

mod common;

use common::diagnosis::{diagnose, small_tank};
use common::{gdmi, json_ok, stderr};
use serde_json::Value;

fn evaluate(spec: &str, model: &str, extra: &[&str]) -> Value {
    let mut args = vec![
        "evaluate",
        spec,
        "--model",
        model,
        "--scenarios",
        "60",
        "--refine-calls",
        "0",
        "--format",
        "json",
    ];
    args.extend_from_slice(extra);
    json_ok(&gdmi(&args))
}

#[test]
fn the_threshold_prior_draws_from_the_detection_limits_and_reports_by_band() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, model) = small_tank(dir.path());
    let (spec, model) = (spec.to_str().unwrap(), model.to_str().unwrap());

    let v = evaluate(spec, model, &["--prior", "threshold"]);
    assert_eq!(v["prior"], "threshold");
    // Every fault of the three-tank raises its levels: a limit upward, none downward
    // (healthy is the low end), each a small part of the range.
    let limits = v["detection_limits"]["fraction_of_range_end"]
        .as_object()
        .unwrap();
    assert_eq!(limits.len(), 11);
    for (cause, l) in limits {
        assert!(l["down"].is_null(), "{cause}: {l}");
        let up = l["up"].as_f64().unwrap();
        assert!(up > 1e-4 && up < 0.1, "{cause}: {up}");
    }
    assert!(v["detection_limits"]["plant_calls"].as_u64().unwrap() > 11);
    // The bands hold every faulty scenario once; "at least 2x" the two upper ones.
    let bands = v["bands"].as_array().unwrap();
    let names: Vec<&str> = bands.iter().map(|b| b["band"].as_str().unwrap()).collect();
    assert_eq!(names, ["below 2x", "2x to 10x", "above 10x", "at least 2x"]);
    let n = |b: &Value| b["scenarios"].as_u64().unwrap();
    let faulty: u64 = v["by_fault_count"].as_array().unwrap()[1..]
        .iter()
        .map(|c| c.as_u64().unwrap())
        .sum();
    assert_eq!(n(&bands[0]) + n(&bands[1]) + n(&bands[2]), faulty);
    assert_eq!(n(&bands[1]) + n(&bands[2]), n(&bands[3]));
    assert!(n(&bands[0]) > 0 && n(&bands[2]) > 0, "{bands:#?}");
    for b in bands {
        for key in [
            "detection_rate",
            "true_weight_mean",
            "calibration_error",
            "phantom_rate",
        ] {
            let x = b[key].as_f64().unwrap();
            assert!((0.0..=1.0).contains(&x), "{key}: {b}");
        }
    }
    // Far above its limit a fault is detected; near it, less often.
    let rate = |b: &Value| b["detection_rate"].as_f64().unwrap();
    assert_eq!(rate(&bands[2]), 1.0, "{bands:#?}");
    assert!(rate(&bands[0]) <= rate(&bands[2]));

    // The default prior is the training mix, the same run as before the flag existed.
    let mix = evaluate(spec, model, &[]);
    assert_eq!(mix["prior"], "mix");
    assert!(mix.get("bands").is_none());
    let steady = |mut v: Value| {
        for timed in ["wall_seconds", "latency_ms"] {
            v.as_object_mut().unwrap().remove(timed);
        }
        v
    };
    assert_eq!(
        steady(mix.clone()),
        steady(evaluate(spec, model, &["--prior", "mix"]))
    );
    // The two priors draw different machines.
    assert_ne!(mix["rmse_pct"], v["rmse_pct"]);

    // --prior belongs to --scenarios.
    let out = gdmi(&["evaluate", spec, "--prior", "threshold"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
}

/// Every faulty cause's magnitude among `v`'s candidates, as a fraction of its range
/// (the three-tank's causes are healthy at 0, ranges [0, 0.5], [0, 0.4] or [0, 1]).
fn smallest_magnitude(v: &Value) -> f64 {
    let width = |cause: &str| match cause {
        c if c.starts_with("clog") => 0.4,
        c if c.starts_with("bias") => 1.0,
        _ => 0.5,
    };
    v["candidates"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|c| c["causes"].as_object().unwrap().iter())
        .map(|(name, x)| x.as_f64().unwrap() / width(name))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn the_smallest_fault_refinement_fits_is_a_setting() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, model) = small_tank(dir.path());
    let diagnose = |spec: &std::path::Path| {
        let symptoms = "specs/symptoms/three_tank_leak2.yaml";
        let out = diagnose(spec, &model, &["--symptoms", symptoms, "--format", "json"]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        json_ok(&out)
    };
    // By default a fit may bring an added cause next to healthy (the data wants none).
    let free = diagnose(&spec);
    assert!(smallest_magnitude(&free) < 0.01, "{free:#}");
    // With the training mix's 5 %, no candidate names a cause below it.
    let text = std::fs::read_to_string(&spec).unwrap();
    assert!(
        text.contains("\ndiagnosis:\n"),
        "a block-style diagnosis block"
    );
    let floored = dir.path().join("floored.yaml");
    std::fs::write(
        &floored,
        text.replace("\ndiagnosis:\n", "\ndiagnosis:\n  smallest_fault: 0.05\n"),
    )
    .unwrap();
    let held = diagnose(&floored);
    assert!(smallest_magnitude(&held) >= 0.05 - 1e-9, "{held:#}");
    // Either way the leak is found.
    for v in [&free, &held] {
        let top = v["candidates"][0]["causes"].as_object().unwrap();
        assert_eq!(top.keys().collect::<Vec<_>>(), vec!["leak2"], "{v:#}");
    }
    // Out of (0, 1): refused, with the field named.
    let bad = dir.path().join("bad.yaml");
    std::fs::write(
        &bad,
        text.replace("\ndiagnosis:\n", "\ndiagnosis:\n  smallest_fault: 0\n"),
    )
    .unwrap();
    let out = gdmi(&["check", bad.to_str().unwrap()]);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(
        e.contains("diagnosis.smallest_fault") && e.contains("above 0 and below 1"),
        "{e}"
    );
}
