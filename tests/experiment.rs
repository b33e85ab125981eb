//! End-to-end: `gdmi experiment aba|frozen|hidden` on the shipped arm specs (small trial
//! counts; the figures in docs/experiments.md come from larger runs).

mod common;

use common::{gdmi, json_ok as json, stderr};
use serde_json::Value;

fn rate(v: &Value) -> f64 {
    let r = v["success_rate"].as_f64().expect("a success rate");
    assert!((0.0..=1.0).contains(&r), "{r}");
    r
}

#[test]
fn aba_reports_three_legs_per_width_whatever_the_jobs_and_draws_their_bars() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("aba.svg");
    let run = |jobs: &str, plot: Option<&str>| {
        let mut args = vec![
            "experiment",
            "aba",
            "specs/arm3.yaml",
            "--hidden",
            "5,15",
            "--trials",
            "6",
            "--seed",
            "3",
            "--format",
            "json",
            "--jobs",
            jobs,
        ];
        if let Some(p) = plot {
            args.extend(["--plot", p]);
        }
        gdmi(&args)
    };
    let one = json(&run("1", Some(plot.to_str().unwrap())));
    let two = json(&run("2", None));
    assert_eq!(one, two, "results depend on --jobs");
    assert_eq!(one["method"], "gdmi-paper");
    assert_eq!(one["trials"], 6);
    let hidden = one["hidden"].as_array().unwrap();
    assert_eq!(
        hidden
            .iter()
            .map(|h| h["hidden"].as_u64().unwrap())
            .collect::<Vec<_>>(),
        [5, 15]
    );
    let mut drawn = 0;
    for h in hidden {
        let legs = h["legs"].as_array().unwrap();
        assert_eq!(legs.len(), 3);
        let names: Vec<&str> = legs.iter().map(|l| l["leg"].as_str().unwrap()).collect();
        assert_eq!(names, ["A", "B", "A again"]);
        for l in legs {
            let r = rate(l);
            let cut = l["cut_off"].as_u64().unwrap();
            assert_eq!((r * 6.0).round() as u64 + cut, 6, "reached or cut off: {l}");
            if r > 0.0 {
                drawn += 1;
                let (mean, std) = (
                    l["mean_calls"].as_f64().unwrap(),
                    l["std_calls"].as_f64().unwrap(),
                );
                assert!(mean >= 1.0 && std >= 0.0, "{l}");
            } else {
                assert!(l["mean_calls"].is_null(), "no reached leg, no mean: {l}");
            }
        }
    }
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert_eq!(svg.matches(r#"<rect class="bar""#).count(), drawn);
    assert!(svg.contains("A again") && svg.contains("15 hidden units"));
}

#[test]
fn gdmi_returns_to_a_faster_than_it_first_reached_it() {
    let v = json(&gdmi(&[
        "experiment",
        "aba",
        "specs/arm3.yaml",
        "--hidden",
        "30",
        "--trials",
        "30",
        "--method",
        "gdmi",
        "--format",
        "json",
    ]));
    let legs = v["hidden"][0]["legs"].as_array().unwrap();
    assert!(legs.iter().all(|l| rate(l) == 1.0), "{v}");
    let mean = |i: usize| legs[i]["mean_calls"].as_f64().unwrap();
    assert!(
        mean(2) < 0.8 * mean(0),
        "A again {} vs A {}",
        mean(2),
        mean(0)
    );
}

#[test]
fn frozen_pairs_every_goal_with_a_control_whatever_the_jobs() {
    let run = |jobs: &str, extra: &[&str]| {
        let mut args = vec![
            "experiment",
            "frozen",
            "specs/arm3.yaml",
            "--trials",
            "8",
            "--format",
            "json",
            "--jobs",
            jobs,
        ];
        if !extra.contains(&"--joint") {
            args.extend(["--joint", "q2"]);
        }
        args.extend(extra);
        json(&gdmi(&args))
    };
    let v = run("1", &[]);
    assert_eq!(v, run("2", &[]));
    assert_eq!(
        (v["joint"].as_str(), v["at_call"].as_str()),
        (Some("q2"), Some("halfway"))
    );
    for k in ["control", "frozen", "affected_control", "affected_frozen"] {
        rate(&v[k]);
    }
    assert_eq!(v["jam_angle"], "current");
    let (affected, unreachable) = (
        v["affected"].as_u64().unwrap(),
        v["unreachable"].as_u64().unwrap(),
    );
    assert!(affected + unreachable <= 8);
    assert_eq!(v["frozen"]["trials"].as_u64().unwrap(), 8 - unreachable);
    // Jammed at the angle of a configuration that reaches the goal, every goal counts.
    let reaching = run("1", &["--jam-angle", "reaching"]);
    assert_eq!(reaching["unreachable"], 0);
    assert_eq!(reaching["frozen"]["trials"], 8);
    // A jam after the runs have ended changes nothing: the same goals, the same runs.
    let late = run("2", &["--at-call", "100000"]);
    assert_eq!(late["affected"], 0);
    assert_eq!(late["control"], late["frozen"]);
    assert_eq!(late["control"], reaching["control"]);
    // The figure: control and jammed bars, and the struck trials apart when the jam
    // missed some (here it strikes after call 60, past the end of some runs).
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("frozen.svg");
    let some = run("2", &["--at-call", "60", "--plot", plot.to_str().unwrap()]);
    let struck = some["affected"].as_u64().unwrap();
    let svg = std::fs::read_to_string(&plot).unwrap();
    let counted = 8 - some["unreachable"].as_u64().unwrap();
    let groups = if struck < counted { 2 } else { 1 };
    let drawn = |k: &str| u64::from(some[k]["success_rate"].as_f64().unwrap() > 0.0);
    let mut want = drawn("control") + drawn("frozen");
    if groups == 2 {
        want += drawn("affected_control") + drawn("affected_frozen");
    }
    assert_eq!(svg.matches(r#"<rect class="bar""#).count() as u64, want);
    assert!(svg.contains("q2 jammed") && svg.trim_end().ends_with("</svg>"));
    // The third joint by position is q3.
    assert_eq!(run("1", &["--joint", "3"])["joint"], "q3");
}

#[test]
fn frozen_refuses_a_joint_the_arm_does_not_have() {
    for (joint, says) in [
        ("4", "joints 1 to 3"),
        ("0", "joints 1 to 3"),
        ("elbow", "q1, q2, q3"),
    ] {
        let out = gdmi(&[
            "experiment",
            "frozen",
            "specs/arm3.yaml",
            "--joint",
            joint,
            "--trials",
            "2",
        ]);
        assert_eq!(out.status.code(), Some(2), "--joint {joint}");
        assert!(stderr(&out).contains(says), "{}", stderr(&out));
    }
}

/// A jammed joint would override the projector and send actions that break the rows:
/// once 91.5 % of the controls reached on this spec, against 100 % from `evaluate`.
#[test]
fn frozen_refuses_a_spec_with_constraints() {
    let out = gdmi(&[
        "experiment",
        "frozen",
        "specs/arm3-obstacle.yaml",
        "--joint",
        "q2",
        "--jam-angle",
        "reaching",
        "--trials",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("constrains its actions (`constraints:`)"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn frozen_refuses_a_plant_that_is_not_an_arm() {
    gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    let out = gdmi(&[
        "experiment",
        "frozen",
        "specs/three_tank_levels.yaml",
        "--joint",
        "1",
        "--trials",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("freezes a joint of an arm"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn hidden_sweeps_widths_at_a_fixed_and_a_scaled_rate() {
    let v = json(&gdmi(&[
        "experiment",
        "hidden",
        "specs/arm3.yaml",
        "--hidden",
        "10,60",
        "--trials",
        "4",
        "--format",
        "json",
    ]));
    assert_eq!(v["learning_rate"], 0.2);
    assert_eq!(v["reference_hidden"], 30);
    let cells = v["cells"].as_array().unwrap();
    let shape: Vec<(u64, &str, f64)> = cells
        .iter()
        .map(|c| {
            rate(c);
            (
                c["hidden"].as_u64().unwrap(),
                c["rate"].as_str().unwrap(),
                c["learning_rate"].as_f64().unwrap(),
            )
        })
        .collect();
    let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
    assert_eq!(shape.len(), 4);
    assert_eq!((shape[0].0, shape[0].1), (10, "fixed"));
    assert!(close(shape[1].2, 0.2) && shape[1].0 == 60);
    assert_eq!((shape[2].0, shape[2].1), (10, "scaled"));
    assert!(
        close(shape[2].2, 0.6) && close(shape[3].2, 0.1),
        "{shape:?}"
    );
}

#[test]
fn experiments_refuse_methods_that_do_not_learn_and_unwritable_plots() {
    let out = gdmi(&[
        "experiment",
        "aba",
        "specs/arm3.yaml",
        "--method",
        "dls",
        "--trials",
        "2",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("gdmi-paper or gdmi"),
        "{}",
        stderr(&out)
    );
    let out = gdmi(&[
        "experiment",
        "hidden",
        "specs/arm2.yaml",
        "--hidden",
        "5",
        "--trials",
        "2",
        "--plot",
        "/no/such/dir/h.svg",
    ]);
    assert_eq!(out.status.code(), Some(2));
    // Refused before the experiment runs.
    assert!(
        stderr(&out).contains("--plot /no/such/dir/h.svg: the folder /no/such/dir does not exist"),
        "{}",
        stderr(&out)
    );
    let out = gdmi(&["experiment", "aba", "specs/no-such.yaml"]);
    assert_eq!(out.status.code(), Some(2));
}

/// A leg no trial reached has no mean, std or median of calls: the text tables of all
/// three experiments show `—` there, never `NaN` (the JSON says `null`).
#[test]
fn text_tables_show_a_dash_for_means_of_no_reached_legs() {
    for args in [
        &["aba", "specs/arm3.yaml", "--hidden", "5", "--trials", "3"][..],
        &[
            "frozen",
            "specs/arm3.yaml",
            "--joint",
            "q2",
            "--trials",
            "5",
        ][..],
        &[
            "hidden",
            "specs/arm3.yaml",
            "--hidden",
            "5",
            "--trials",
            "3",
        ][..],
    ] {
        let mut all = vec!["experiment"];
        all.extend_from_slice(args);
        all.extend(["--max-calls", "20"]);
        let out = gdmi(&all);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let text = common::text(&out.stdout);
        let rows: Vec<&str> = text.lines().filter(|l| l.contains(" % ")).collect();
        assert!(!rows.is_empty(), "{args:?}: no table rows in\n{text}");
        for row in &rows {
            assert!(
                row.contains("0.0 %"),
                "{args:?}: a leg was reached in 20 calls:\n{text}"
            );
            assert!(row.contains('—'), "{args:?}: no dash in `{row}`");
        }
        assert!(!text.contains("NaN"), "{args:?}:\n{text}");
    }
}
