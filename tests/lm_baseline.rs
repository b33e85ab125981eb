//! End-to-end: `lm`, the MINPACK baseline, on the seed's arm — where SciPy's
//! `least_squares(method="lm")` needs a median of 19–21 calls and a p90 of 30–31 on 500
//! goals of seed 7 (docs/comparison.md, `scripts/scipy_lm.py`).

mod common;

use common::{gdmi, json_ok as json};

#[test]
fn lm_reaches_every_arm_goal_with_minpacks_calls() {
    let out = gdmi(&[
        "evaluate",
        "specs/arm3.yaml",
        "--goals",
        "100",
        "--seed",
        "7",
        "--method",
        "lm",
        "--format",
        "json",
    ]);
    let v = json(&out);
    assert_eq!(v["success_rate"], 1.0, "{v}");
    let median = v["plant_calls"]["median"].as_f64().unwrap();
    let p90 = v["plant_calls"]["p90"].as_f64().unwrap();
    // SciPy's spread on this arm, with two calls of margin for 100 goals.
    assert!((17.0..=23.0).contains(&median), "median {median}");
    assert!((26.0..=35.0).contains(&p90), "p90 {p90}");
    // Its restarts are reported as its own counter: on this arm almost never needed.
    let restarts = v["extras"]["restarts"]["mean"].as_f64().unwrap();
    assert!((0.0..0.2).contains(&restarts), "{restarts}");
}
