//! End-to-end: `gdmi compare` on the shipped specs.

mod common;

use common::{gdmi, json_ok as json, spec};
use serde_json::Value;

/// `gdmi compare SPEC --goals N --seed 7 --methods M [more] --format json`, parsed.
fn compare(spec: &str, goals: &str, methods: &str, more: &[&str]) -> Value {
    let mut args = vec![
        "compare",
        spec,
        "--goals",
        goals,
        "--seed",
        "7",
        "--methods",
        methods,
        "--format",
        "json",
    ];
    args.extend(more);
    json(&gdmi(&args))
}

/// A method's fraction of goals reached.
fn rate(m: &Value) -> f64 {
    m["success_rate"].as_f64().unwrap()
}

/// A method's plant calls per goal at quantile `q` (`median`, `p90`).
fn calls(m: &Value, q: &str) -> f64 {
    m["plant_calls"][q].as_f64().unwrap()
}

fn method<'a>(v: &'a Value, name: &str) -> &'a Value {
    v["methods"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["method"] == name)
        .unwrap_or_else(|| panic!("no method {name} in {v}"))
}

/// All four methods on a few arm3 goals, kept small for a debug build.
const SMALL: [&str; 8] = [
    "--goals",
    "4",
    "--max-calls",
    "30",
    "--training-calls",
    "200",
    "--methods",
    "gdmi-paper,direct,indirect,dls",
];

#[test]
fn every_method_gets_the_same_goals_and_the_json_has_its_shape() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("goals.csv");
    let plot = dir.path().join("success.svg");
    let mut args = vec![
        "compare",
        "specs/arm3.yaml",
        "--format",
        "json",
        "--jobs",
        "1",
    ];
    args.extend(SMALL);
    args.extend(["--csv", csv.to_str().unwrap()]);
    args.extend(["--plot", plot.to_str().unwrap()]);
    let v = json(&gdmi(&args));
    assert_eq!(v["goals"], 4);
    assert_eq!(v["seed"], 1);
    let methods = v["methods"].as_array().unwrap();
    let names: Vec<&str> = methods
        .iter()
        .map(|m| m["method"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["gdmi-paper", "direct", "indirect", "dls"]);
    for m in methods {
        for key in ["median", "p90", "max"] {
            let calls = m["plant_calls"][key].as_f64().unwrap();
            assert!((1.0..=30.0).contains(&calls), "{m}");
        }
        for key in ["median", "p90"] {
            assert!(m["error"][key].as_f64().unwrap() >= 0.0, "{m}");
        }
        let rate = m["success_rate"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&rate));
        assert!(m["wall_seconds"].as_f64().unwrap() >= 0.0);
    }
    // Training is spent once, by the methods that have a training phase.
    for (name, calls) in [
        ("gdmi-paper", 0),
        ("direct", 200),
        ("indirect", 200),
        ("dls", 0),
    ] {
        assert_eq!(method(&v, name)["training_calls"], calls, "{name}");
    }
    assert_eq!(method(&v, "direct")["plant_calls"]["max"], 1.0);

    // One CSV row per goal and method, and the same goal columns for every method.
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("method,goal,x,y,reached,plant_calls,error")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 16);
    let goals_of = |name: &str| -> Vec<(String, String, String)> {
        rows.iter()
            .filter(|r| r[0] == name)
            .map(|r| (r[1].to_string(), r[2].to_string(), r[3].to_string()))
            .collect()
    };
    let reference = goals_of("gdmi-paper");
    assert_eq!(reference.len(), 4);
    for name in ["direct", "indirect", "dls"] {
        assert_eq!(goals_of(name), reference, "{name} got other goals");
    }
    for r in &rows {
        assert!(r[4] == "true" || r[4] == "false");
        let calls: usize = r[5].parse().unwrap();
        assert!((1..=30).contains(&calls));
    }

    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for name in names {
        assert!(svg.contains(name), "legend lacks {name}");
    }
    assert_eq!(svg.matches("<polyline").count(), 4);
}

#[test]
fn results_do_not_depend_on_the_number_of_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let runs: Vec<(Value, String)> = ["1", "2"]
        .iter()
        .map(|jobs| {
            let csv = dir.path().join(format!("jobs{jobs}.csv"));
            let mut args = vec!["compare", "specs/arm3.yaml", "--format", "json"];
            args.extend(SMALL);
            args.extend([
                "--seed",
                "7",
                "--jobs",
                jobs,
                "--csv",
                csv.to_str().unwrap(),
            ]);
            let mut v = json(&gdmi(&args));
            for m in v["methods"].as_array_mut().unwrap() {
                m.as_object_mut().unwrap().remove("wall_seconds");
            }
            (v, std::fs::read_to_string(&csv).unwrap())
        })
        .collect();
    assert_eq!(runs[0].0, runs[1].0);
    assert_eq!(runs[0].1, runs[1].1);
}

#[test]
fn direct_stays_far_from_its_goals_on_the_redundant_arm_where_dls_reaches_them() {
    let v = json(&gdmi(&[
        "compare",
        &spec("arm10.yaml"),
        "--methods",
        "direct,dls",
        "--goals",
        "10",
        "--training-calls",
        "500",
        "--max-calls",
        "1000",
        "--format",
        "json",
    ]));
    let (direct, dls) = (method(&v, "direct"), method(&v, "dls"));
    assert_eq!(direct["success_rate"], 0.0, "{direct}");
    let direct_error = direct["error"]["median"].as_f64().unwrap();
    let dls_error = dls["error"]["median"].as_f64().unwrap();
    assert!(direct_error > 0.5, "{direct}");
    assert!(dls_error < 0.024, "{dls}");
    assert!(dls["success_rate"].as_f64().unwrap() >= 0.8, "{dls}");
}

#[test]
fn dls_reaches_nearly_every_arm3_goal_in_a_few_tens_of_calls() {
    let v = json(&gdmi(&[
        "compare",
        &spec("arm3.yaml"),
        "--methods",
        "dls",
        "--goals",
        "40",
        "--max-calls",
        "500",
        "--format",
        "json",
    ]));
    let dls = method(&v, "dls");
    assert!(dls["success_rate"].as_f64().unwrap() >= 0.95, "{dls}");
    assert!(
        dls["plant_calls"]["median"].as_f64().unwrap() <= 60.0,
        "{dls}"
    );
    assert_eq!(dls["training_calls"], 0);
}

#[test]
fn gdmi_paper_in_a_comparison_is_gdmi_evaluate_on_the_same_goals() {
    let common = [
        "specs/arm2.yaml",
        "--goals",
        "8",
        "--max-calls",
        "300",
        "--format",
        "json",
    ];
    let evaluated = json(&gdmi(
        &[&["evaluate", "--method", "gdmi-paper"][..], &common[..]].concat(),
    ));
    let compared = json(&gdmi(
        &[&["compare", "--methods", "gdmi-paper"][..], &common[..]].concat(),
    ));
    let m = method(&compared, "gdmi-paper");
    assert_eq!(m["success_rate"], evaluated["success_rate"]);
    for key in ["median", "p90", "max"] {
        assert_eq!(
            m["plant_calls"][key], evaluated["plant_calls"][key],
            "{key}"
        );
    }
    assert_eq!(m["error"]["median"], evaluated["error"]["median"]);
}

#[test]
fn the_text_table_names_every_method() {
    let mut args = vec!["compare", "specs/arm3.yaml"];
    args.extend(SMALL);
    let out = gdmi(&args);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    let header = text.lines().nth(1).unwrap();
    assert!(header.starts_with("method") && header.contains("training"));
    for name in ["gdmi-paper", "direct", "indirect", "dls"] {
        assert!(
            text.lines().any(|l| l.starts_with(name)),
            "no row for {name}:\n{text}"
        );
    }
}

#[test]
fn bad_methods_exit_2() {
    for (methods, says) in [
        ("gdmi-paper,newton", "unknown method `newton`"),
        ("dls,dls", "names `dls` twice"),
    ] {
        let out = gdmi(&["compare", "specs/arm3.yaml", "--methods", methods]);
        assert_eq!(out.status.code(), Some(2), "{methods}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{methods}: {err}");
    }
}

/// Many joints (issue 19): from a fresh net's random curled posture gdmi struggles on
/// arm20; from the home posture (specs/arm20.yaml sets `home: 0.05`) it reaches nearly
/// every goal in a fraction of the calls.
#[test]
fn on_twenty_joints_the_home_posture_start_beats_the_fresh_net_proposal() {
    let v = compare("specs/arm20.yaml", "24", "gdmi[home=null],gdmi", &[]);
    let proposal = method(&v, "gdmi[home=null]");
    let home = method(&v, "gdmi");
    let median = |m: &Value| calls(m, "median");
    assert!(rate(home) >= 0.95, "{home}");
    assert!(rate(home) >= rate(proposal), "{home} against {proposal}");
    assert!(
        2.0 * median(home) < median(proposal),
        "home {home} against the proposal {proposal}"
    );
}

/// Fifty joints (issue 19): measuring the secant model along 3 directions per step
/// (specs/arm50.yaml) instead of in all 50 components reaches more goals in fewer calls.
#[test]
fn on_fifty_joints_a_model_measured_along_few_directions_beats_full_differences() {
    // Without the pull toward home, which helps both (it is tested on its own).
    let v = compare(
        "specs/arm50.yaml",
        "40",
        "gdmi[directions=0;max_trust=2;posture=0],gdmi[posture=0]",
        &[],
    );
    let full = method(&v, "gdmi[directions=0;max_trust=2;posture=0]");
    let few = method(&v, "gdmi[posture=0]");
    let median = |m: &Value| calls(m, "median");
    assert!(rate(few) >= 0.9, "{few}");
    assert!(rate(few) >= rate(full) + 0.1, "{few} against {full}");
    assert!(2.0 * median(few) < median(full), "{few} against {full}");
}

/// The posture pull (issue 19): on arm10 from a fresh net, pulling each secant step 5 %
/// of the way toward home within the model's null space keeps the spare joints from
/// drifting into a curl, and the goals take far fewer calls.
#[test]
fn on_ten_joints_a_null_space_pull_toward_home_cuts_the_calls() {
    let v = compare("specs/arm10.yaml", "40", "gdmi,gdmi[posture=0.05]", &[]);
    let plain = method(&v, "gdmi");
    let pulled = method(&v, "gdmi[posture=0.05]");
    assert_eq!(rate(pulled), 1.0, "{pulled}");
    assert!(
        calls(pulled, "median") < 0.8 * calls(plain, "median"),
        "{pulled} against {plain}"
    );
    assert!(
        calls(pulled, "p90") < 0.7 * calls(plain, "p90"),
        "{pulled} against {plain}"
    );
}

/// An action's `posture_weight` (issue 19): on arm50 the pull toward home that also
/// pulls the base joint turns the arm's distal joints into a curl whenever a goal needs
/// the base turned (the pull's null-space part trades base angle for bend); with the
/// base free (`posture_weight: 0`, specs/arm50.yaml) every goal is reached.
#[test]
fn on_fifty_joints_a_free_base_joint_lets_the_pull_toward_home_reach_every_goal() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("specs/arm50.yaml").unwrap();
    let free = ", posture_weight: 0}";
    assert!(text.contains(free), "specs/arm50.yaml frees q1");
    let pulled = dir.path().join("arm50.yaml");
    std::fs::write(&pulled, text.replace(free, "}")).unwrap();
    let free = compare("specs/arm50.yaml", "100", "gdmi", &[]);
    let pulled = compare(pulled.to_str().unwrap(), "100", "gdmi", &[]);
    let (free, pulled) = (method(&free, "gdmi"), method(&pulled, "gdmi"));
    assert!(rate(free) >= 0.99, "{free}");
    assert!(rate(free) >= rate(pulled) + 0.02, "{free} against {pulled}");
}

/// Amortized on twenty joints (issue 19): training goals started from the home posture
/// (`train.home`) give the learner pairs from one branch of the inverse; with the
/// secant model measured along 3 directions, goals then take a few calls each.
#[test]
fn on_twenty_joints_amortized_training_from_home_cuts_the_calls_per_goal() {
    let tuned =
        "gdmi-amortized[directions=3;restart_noise=0.02;learned_cut=1;max_trust=0.5;patience=200;train.home=0.05]";
    let methods = format!("gdmi-amortized,{tuned}");
    let v = compare(
        "specs/arm20.yaml",
        "60",
        &methods,
        &["--training-calls", "10000"],
    );
    let plain = method(&v, "gdmi-amortized");
    let home = method(&v, tuned);
    let median = |m: &Value| calls(m, "median");
    assert!(rate(home) >= 0.95, "{home}");
    assert!(median(home) <= 12.0, "{home}");
    assert!(2.0 * median(home) < median(plain), "{home} against {plain}");
}
