//! Sizes past their limits are refused at the door.

use super::*;

#[test]
fn sizes_past_their_limits_are_refused_at_the_door() {
    let mut cases = vec![];
    // Every count flag, each value: past its limit (the limit named), or not a count.
    let flags: [(&str, &[&str], &str); 12] = [
        (
            "--goals",
            &["evaluate", "arm2.yaml"],
            "goals: more than the limit",
        ),
        (
            "--goals",
            &["compare", "arm2.yaml"],
            "goals: more than the limit",
        ),
        (
            "--max-calls",
            &["solve", "arm2.yaml"],
            "plant calls per goal: more than the limit",
        ),
        (
            "--jobs",
            &["evaluate", "arm2.yaml"],
            "worker threads: more than the limit",
        ),
        (
            "--calls",
            &["train", "arm2.yaml", "--out", "m.json"],
            "training calls: more than the limit",
        ),
        (
            "--training-calls",
            &["compare", "arm2.yaml"],
            "training calls: more than the limit",
        ),
        (
            "--training-calls",
            &["evaluate", "arm2.yaml"],
            "training calls: more than the limit",
        ),
        (
            "--scenarios",
            &["evaluate", "tank.yaml", "--model", "tank.json"],
            "scenarios: more than the limit",
        ),
        (
            "--refine-calls",
            &["diagnose", "tank.yaml", "--model", "tank.json"],
            "refine calls: more than the limit",
        ),
        (
            "--trials",
            &["experiment", "hidden", "arm2.yaml"],
            "trials: more than the limit",
        ),
        (
            "--hidden",
            &["experiment", "hidden", "arm2.yaml"],
            "hidden units: more than the limit",
        ),
        (
            "--stall-window",
            &["experiment", "aba", "arm2.yaml"],
            "plant calls: more than the limit",
        ),
    ];
    for (flag, command, says) in flags {
        for value in TOO_BIG {
            let mut args = command.to_vec();
            args.extend([flag, value]);
            cases.push(case(
                format!("{} {flag} {value}", command[0]),
                &args,
                2,
                says,
            ));
        }
        for value in NOT_COUNTS {
            let mut args = command.to_vec();
            let joined = format!("{flag}={value}");
            args.push(&joined);
            cases.push(case(
                format!("{} {flag} {value}", command[0]),
                &args,
                2,
                &format!("invalid value '{value}'"),
            ));
        }
    }
    // Within the count limit, but what training would keep does not fit in memory.
    cases.push(case(
        "train --calls 1e8 (memory)",
        &["train", "arm2.yaml", "--calls", "1e8", "--out", "m.json"],
        2,
        "would keep about",
    ));
    cases.push(case(
        "compare --training-calls 5e7 (memory)",
        &["compare", "arm2.yaml", "--training-calls", "5e7"],
        2,
        "would keep about",
    ));
    cases.push(case(
        "experiment --hidden 5000000 (weights)",
        &["experiment", "hidden", "arm2.yaml", "--hidden", "5,5000000"],
        2,
        "weights",
    ));
    // Spec fields.
    let arm = spec_text("arm2.yaml");
    let fields: [(&str, &str, &str, &str); 6] = [
        (
            "evaluation.goals",
            "  goals: 200",
            "  goals: 100000000000",
            "evaluation.goals: 100 000 000 000 goals: more than the limit",
        ),
        (
            "learner.hidden",
            "hidden: [30]",
            "hidden: [1000000000]",
            "learner.hidden: a net of layers",
        ),
        (
            "learner.hidden deep",
            "hidden: [30]",
            "hidden: [4000, 4000, 4000]",
            "more than the limit of 10 000 000",
        ),
        (
            "solver.max_calls",
            "max_calls: 2000",
            "max_calls: 18446744073709551615",
            "solver.max_calls: 18 446 744 073 709 551 615 plant calls per goal",
        ),
        (
            "solver.max_calls 1e11",
            "max_calls: 2000",
            "max_calls: 1e11",
            "solver.max_calls: invalid type",
        ),
        (
            "hidden overflow",
            "hidden: [30]",
            "hidden: [18446744073709551615, 18446744073709551615]",
            "learner.hidden: a net of layers",
        ),
    ];
    for (name, from, to, says) in fields {
        let spec = edit(&arm, from, to);
        cases.push(case(name, &["check", "s.yaml"], 2, says).with("s.yaml", spec));
    }
    let tank = &shared().tank_spec;
    let diagnosis: [(&str, &str); 7] = [
        ("scenarios: 40", "scenarios: 100000000000"),
        ("epochs: 2", "epochs: 100000000000"),
        ("scenarios: 40", "scenarios: 40\n  batch: 100000000000"),
        ("scenarios: 40", "scenarios: 40\n  candidates: 100000000000"),
        (
            "scenarios: 40",
            "scenarios: 40\n  refine_calls: 100000000000",
        ),
        ("hidden: [6]", "hidden: [1000000000]"),
        ("hidden: [6]", "hidden: [100000, 100000]"),
    ];
    for (from, to) in diagnosis {
        let spec = edit(tank, from, to);
        let says = if to.contains("hidden") {
            "diagnosis.hidden: a net of layers"
        } else {
            "more than the limit"
        };
        cases.push(
            case(format!("diagnosis {to}"), &["check", "s.yaml"], 2, says).with("s.yaml", spec),
        );
    }
    // Method settings that ask for unbounded work per call, or are no setting at all.
    let settings: [(&str, &str, &str); 8] = [
        (
            "gdmi",
            "replay_steps=1000000000000",
            "setting `replay_steps`: 1000000000000 is more than the limit",
        ),
        (
            "gdmi",
            "memory=18446744073709551615",
            "setting `memory`: 18446744073709551615 is more than the limit",
        ),
        (
            "gdmi-amortized",
            "train.replay_steps=1000000000",
            "setting `train.replay_steps`",
        ),
        (
            "gdmi-amortized",
            "train.calls=5",
            "the training budget is the command's --training-calls",
        ),
        ("direct", "epochs=1000000000", "setting `epochs`"),
        (
            "indirect",
            "inner_steps=1000000000",
            "setting `inner_steps`",
        ),
        (
            "indirect",
            "forward_epochs=1000000000",
            "setting `forward_epochs`",
        ),
        (
            "gdmi",
            "replay_steps=1e12",
            "setting `replay_steps`: invalid type",
        ),
    ];
    for (method, set, says) in settings {
        for command in ["solve", "evaluate"] {
            cases.push(case(
                format!("{command} --method {method} --set {set}"),
                &[command, "arm2.yaml", "--method", method, "--set", set],
                2,
                says,
            ));
        }
    }
    family("sizes", cases, 100);
}
