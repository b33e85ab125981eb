//! Fields out of their domain are refused by name with a matching checksum.

use super::*;

#[test]
fn fields_out_of_their_domain_are_refused_by_name_with_a_matching_checksum() {
    let t = trained();
    let mut cases = vec![];
    for (name, says, change) in diagnosis_forgeries() {
        cases.push(refused(
            name,
            Kind::Diagnosis,
            forged(&t.tank, change),
            says,
        ));
    }
    let count = Model::parse(Path::new("m.json"), &t.arm)
        .unwrap()
        .params
        .len();
    let expected = format!("`params`: expected {count} numbers");
    let goal: Vec<(&str, &str, Forgery)> = vec![
        (
            "a parameter missing",
            &expected,
            Box::new(|m| {
                m.params.pop();
            }),
        ),
        ("no parameters", &expected, Box::new(|m| m.params.clear())),
        (
            "more reached than goals",
            "`training.reached`: expected at most training.goals",
            Box::new(|m| m.training.reached = m.training.goals + 1),
        ),
        (
            "another method",
            "`training.method`: expected \"gdmi\"",
            Box::new(|m| m.training.method = "direct".into()),
        ),
        (
            "another learner",
            "does not fit specs/arm2.yaml: the learner",
            Box::new(|m| m.fingerprint.learner.push('!')),
        ),
        (
            "another fingerprint hash",
            "the fingerprint hash",
            Box::new(|m| m.fingerprint.hash = "0000000000000000".into()),
        ),
    ];
    for (name, says, change) in goal {
        cases.push(refused(name, Kind::Goal, forged(&t.arm, change), says));
    }
    // Another spec's model; each kind of model given where the other is read.
    cases.push(refused(
        "the arm's model to diagnose",
        Kind::Diagnosis,
        t.arm.clone(),
        "does not fit",
    ));
    cases.push(refused(
        "a diagnoser to solve another spec",
        Kind::Goal,
        t.tank.clone(),
        "does not fit",
    ));
    cases.push(refused(
        "a diagnoser to solve goals",
        Kind::EvaluateOnTank,
        t.tank.clone(),
        "a diagnosis model; run it with `gdmi diagnose",
    ));
    let goal_model = forged(&t.tank, |m| m.diagnosis = None);
    cases.push(refused(
        "a goal model to diagnose",
        Kind::Diagnosis,
        goal_model,
        "a model for solving goals, not a diagnosis model",
    ));
    check(cases, "domain", 38);
}

/// The file without its checksum entry (the last one).
pub(crate) fn without_checksum(bytes: &[u8]) -> Vec<u8> {
    let at = find(bytes, ",\n  \"checksum\"");
    [&bytes[..at], b"\n}"].concat()
}
