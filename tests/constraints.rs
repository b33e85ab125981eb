//! End-to-end: constraints and one-sided goals on the shipped arm specs.

mod common;

use common::{gdmi, json, timeless};

/// The least distance from the links of the arm at `q` (links 1, 0.8, 0.6 from the
/// origin) to the edge of the disc at (1.2, 0.6) of radius 0.3: the spec's clearance.
fn clearance(q: &[f64]) -> f64 {
    let (mut p, mut phi) = ([0.0f64, 0.0f64], 0.0);
    let mut least = f64::INFINITY;
    for (l, a) in [1.0, 0.8, 0.6].iter().zip(q) {
        phi += a;
        let next = [p[0] + l * phi.cos(), p[1] + l * phi.sin()];
        let (dx, dy) = (next[0] - p[0], next[1] - p[1]);
        let t = (((1.2 - p[0]) * dx + (0.6 - p[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
        let d = (1.2 - p[0] - t * dx).hypot(0.6 - p[1] - t * dy) - 0.3;
        least = least.min(d);
        p = next;
    }
    least
}

#[test]
fn obstacle_runs_keep_the_joint_constraint_and_report_the_clearance() {
    let dir = tempfile::tempdir().unwrap();
    let trace = dir.path().join("trace.csv");
    for method in ["gdmi", "gdmi-paper", "dls"] {
        let out = gdmi(&[
            "solve",
            "specs/arm3-obstacle.yaml",
            "--method",
            method,
            "--trace",
            trace.to_str().unwrap(),
            "--format",
            "json",
        ]);
        let v = json(&out);
        let text = std::fs::read_to_string(&trace).unwrap();
        let mut lines = text.lines();
        assert_eq!(
            lines.next().unwrap(),
            "call,kind,error,goal.x,goal.y,goal.clearance,action.q1,action.q2,action.q3,\
             outcome.x,outcome.y,outcome.clearance,failure,log"
        );
        let mut rows = 0;
        for line in lines {
            // The numbers: goal, action and outcome (no call failed: no failure, no log).
            let cells: Vec<&str> = line.split(',').collect();
            assert_eq!(cells[12..], ["", ""], "{method}: {line}");
            let n: Vec<f64> = cells[3..12].iter().map(|c| c.parse().unwrap()).collect();
            let q = &n[3..6];
            // The spec's row: −2.5 ≤ q2 + q3 ≤ 2.5, within the QP's tolerance.
            assert!((q[1] + q[2]).abs() <= 2.5 + 1e-6, "{method}: {line}");
            assert!((clearance(q) - n[8]).abs() < 1e-9, "{method}: {line}");
            rows += 1;
        }
        assert!(rows > 0);
        for r in v["results"].as_array().unwrap() {
            assert_eq!(r["status"], "reached", "{method}: {r}");
            assert!(
                r["outcome"]["clearance"].as_f64().unwrap()
                    >= r["goal"]["clearance"].as_f64().unwrap()
            );
        }
    }
}

#[test]
fn sampled_obstacle_and_orientation_goals_are_reached() {
    for spec in ["specs/arm3-obstacle.yaml", "specs/arm3-orientation.yaml"] {
        let v = json(&gdmi(&[
            "evaluate", spec, "--goals", "40", "--format", "json",
        ]));
        let rate = v["success_rate"].as_f64().unwrap();
        assert!(rate >= 0.95, "{spec}: {rate}");
        assert_eq!(v["plant_failures"], 0);
    }
}

/// Each worker builds its own QP solver and reuses it: the numbers must not depend on
/// how goals fall to workers, bit for bit (the projections land in every plant call).
#[test]
fn constrained_evaluations_do_not_depend_on_the_number_of_threads() {
    for method in ["gdmi", "direct"] {
        let run = |jobs: &str| {
            timeless(&gdmi(&[
                "evaluate",
                "specs/arm3-obstacle.yaml",
                "--method",
                method,
                "--goals",
                "12",
                "--max-calls",
                "300",
                "--training-calls",
                "300",
                "--jobs",
                jobs,
                "--format",
                "json",
            ]))
        };
        let one = run("1");
        assert_eq!(one, run("2"), "{method}");
        assert_eq!(one["goals"], 12);
    }
}
