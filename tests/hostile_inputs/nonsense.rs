//! Nonsense is refused not run.

use super::*;

#[test]
fn nonsense_is_refused_not_run() {
    let mut cases = vec![];
    let arm = spec_text("arm2.yaml");
    let check = |name: String, spec: String, says: &str| {
        case(name, &["check", "s.yaml"], 2, says).with("s.yaml", spec)
    };
    // Fields one kind of sample reads, given to another.
    for kind in ["box", "actions"] {
        for (field, value) in [("radius", "[0.3, 1.7]"), ("center", "[0, 0]")] {
            let spec = edit(
                &arm,
                "sample: {kind: disk, radius: [0.3, 1.7]}",
                &format!("sample: {{kind: {kind}, {field}: {value}}}"),
            );
            cases.push(check(
                format!("{field} on a {kind} sample"),
                spec,
                &format!("`{field}` is read by `kind: disk` only"),
            ));
        }
    }
    // Ranges wider than a double holds.
    for (from, to) in [
        (
            "range: [-pi, pi], encoding: sincos}",
            "range: [-1e308, 1e308]}",
        ),
        (
            "range: [-pi, pi], encoding: sincos}",
            "range: [-1.7e308, 1e308]}",
        ),
        ("range: [-1.7, 1.7]", "range: [-1e308, 1e308]"),
        (
            "range: [-1.7, 1.7]",
            "range: [-1.7976931348623157e308, 1.7976931348623157e308]",
        ),
    ] {
        cases.push(check(
            to.to_string(),
            edit(&arm, from, to),
            "is wider than a number can hold",
        ));
    }
    // An arm whose distances overflow when squared.
    for links in ["[1e308, 1e308]", "[1e200, 1]", "[1e151, 1e151]"] {
        cases.push(check(
            format!("links {links}"),
            edit(&arm, "links: [1.0, 0.7]", &format!("links: {links}")),
            "where a squared distance overflows",
        ));
    }
    // Symptoms no sensor of the machine reads: in a file, and in the spec.
    let diagnose = DIAGNOSE_TANK;
    let leak =
        std::fs::read_to_string(root().join("specs/symptoms/three_tank_leak2.yaml")).unwrap();
    for value in [
        "1e308",
        "-1e308",
        "1e30",
        "20000",
        "-1.7976931348623157e308",
    ] {
        let symptoms = edit(&leak, "y1_empty: 0.94", &format!("y1_empty: {value}"));
        cases.push(
            case(
                format!("symptom {value}"),
                &diagnose,
                2,
                "far outside the symptom's range",
            )
            .with("y.yaml", symptoms),
        );
    }
    for value in [".nan", ".inf", "-.inf", "1e400"] {
        let symptoms = edit(&leak, "y1_empty: 0.94", &format!("y1_empty: {value}"));
        cases.push(
            case(format!("symptom {value}"), &diagnose, 2, "y1_empty").with("y.yaml", symptoms),
        );
    }
    let tank = &shared().tank_spec;
    let in_spec = edit(
        tank,
        "  scenarios: 40",
        "  symptoms: {odd: {y1_empty: 1e308, y2_empty: 0, y3_empty: 0, y1_q1: 0, y2_q1: 0, y3_q1: 0, y1_q2: 0, y2_q2: 0, y3_q2: 0}}\n  scenarios: 40",
    );
    cases.push(check(
        "a spec's symptom 1e308".into(),
        in_spec,
        "far outside the symptom's range",
    ));
    family("nonsense", cases, 20);
}
