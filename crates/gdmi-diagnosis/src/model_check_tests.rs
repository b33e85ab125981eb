//! A trained model's checks: every field out of its domain is named.

use super::tests::{noise, problem, settings};
use super::*;

#[test]
fn a_trained_model_passes_its_checks_and_each_field_out_of_its_domain_is_named() {
    let (p, _) = problem();
    let small = DiagnosisSettings {
        scenarios: 200,
        epochs: 2,
        hidden: vec![4],
        ..settings()
    };
    let model = train_diagnoser(&p, &noise(), &small, 5).unwrap();
    assert_eq!(model.groups, vec![vec![3, 4]]);
    model.check(5, 6).unwrap();
    let refused = |change: &dyn Fn(&mut DiagnosisModel)| {
        let mut m = model.clone();
        change(&mut m);
        m.check(5, 6).unwrap_err()
    };
    type Change = Box<dyn Fn(&mut DiagnosisModel)>;
    let cases: Vec<(&str, Change)> = vec![
        ("input_scale[3]", Box::new(|m| m.input_scale[3] = 0.0)),
        (
            "input_scale[0]",
            Box::new(|m| m.input_scale[0] = -m.input_scale[0]),
        ),
        ("input_scale[2]", Box::new(|m| m.input_scale[2] = 0.01)),
        ("input_mean[1]", Box::new(|m| m.input_mean[1] = 1e308)),
        (
            "input_mean[4]",
            Box::new(|m| m.input_mean[4] += 1e7 * m.input_scale[4]),
        ),
        ("nominal[5]", Box::new(|m| m.nominal[5] = f64::NAN)),
        ("threshold", Box::new(|m| m.threshold = -1.0)),
        ("threshold", Box::new(|m| m.threshold *= 1.5)),
        ("max_faults", Box::new(|m| m.max_faults = 40)),
        ("net.inputs", Box::new(|m| m.net.inputs = 7)),
        ("net.outputs", Box::new(|m| m.net.outputs += 1)),
        ("net.hidden", Box::new(|m| m.net.hidden = vec![usize::MAX])),
        (
            "net.hidden_activation",
            Box::new(|m| m.net.hidden_activation = gdmi_core::Activation::Sigmoid),
        ),
        (
            "params",
            Box::new(|m| {
                m.params.pop();
            }),
        ),
        ("params[7]", Box::new(|m| m.params[7] = f64::INFINITY)),
        (
            "input_mean",
            Box::new(|m| {
                m.input_mean.pop();
            }),
        ),
        ("noise.std[2]", Box::new(|m| m.noise.std[2] = 0.0)),
        ("groups[0]", Box::new(|m| m.groups = vec![vec![3]])),
        ("groups[0][1]", Box::new(|m| m.groups = vec![vec![3, 5]])),
        ("groups[0]", Box::new(|m| m.groups = vec![vec![4, 3]])),
        (
            "groups[1][0]",
            Box::new(|m| m.groups = vec![vec![3, 4], vec![4, 2]]),
        ),
        (
            "settings.false_alarm",
            Box::new(|m| m.settings.false_alarm = 0.7),
        ),
        (
            "settings.candidates",
            Box::new(|m| m.settings.candidates = 0),
        ),
        (
            "settings.learning_rate",
            Box::new(|m| m.settings.learning_rate = -1.0),
        ),
        ("plant_failures", Box::new(|m| m.plant_failures = 150)),
        ("training_calls", Box::new(|m| m.training_calls = 10_000)),
    ];
    for (field, change) in &cases {
        let e = refused(change.as_ref());
        assert_eq!(&e.field, field, "{e}");
    }
    let e = refused(&|m| m.input_scale[3] = 0.0);
    assert!(e.expected.contains("noise standard deviation 0.03"), "{e}");
    // Another machine's counts.
    assert_eq!(model.check(6, 6).unwrap_err().field, "net.outputs");
    assert_eq!(model.check(5, 7).unwrap_err().field, "noise.std");
}
