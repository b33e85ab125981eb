//! The method settings' parsing and checks.

use super::*;

#[test]
fn every_name_parses_to_its_method_and_back() {
    for name in MethodSettings::NAMES {
        let m = MethodSettings::parse(name).unwrap();
        assert_eq!(m.name(), name);
        assert_eq!(m.build(&GoalSampler::Actions).name(), name);
        m.validate().unwrap();
    }
}

#[test]
fn settings_are_typed_per_method_and_checked() {
    let m = MethodSettings::parse("gdmi[replay_steps=0;learned_steps=false]").unwrap();
    match &m {
        MethodSettings::Gdmi(s) => assert!(s.replay_steps == 0 && s.learned_steps == Some(false)),
        other => panic!("{other:?}"),
    }
    // A setting of another method is an error that lists this one's.
    let e = MethodSettings::parse("gdmi[jolt=0.5]").unwrap_err();
    assert!(e.message.contains("no setting `jolt`") && e.message.contains("replay_steps"));
    assert_eq!((e.key.as_str(), e.unknown), ("jolt", true));
    // A value out of range, a wrong type, and a name no method has.
    let e = MethodSettings::parse("gdmi-paper[learning_rate=-1]").unwrap_err();
    assert!(e.message.contains("greater than 0"), "{e}");
    assert!(MethodSettings::parse("dls[fd_step=true]").is_err());
    // A wrong type says what was expected in a user's words, not Rust's.
    let mut m = MethodSettings::parse("gdmi").unwrap();
    let e = m.set("replay_steps", "-1").unwrap_err();
    assert!(
        e.message.contains("expected a whole number of at least 0") && !e.message.contains("usize"),
        "{e}"
    );
    let e = m.set("trust", "true").unwrap_err();
    assert!(
        e.message.contains("expected a number") && !e.message.contains("f64"),
        "{e}"
    );
    assert!(MethodSettings::parse("dls[damping_up=0.5]").is_err());
    assert!(MethodSettings::parse("direct[epochs=0]").is_err());
    assert!(MethodSettings::parse("indirect[inner_steps=0]").is_ok());
    let e = MethodSettings::parse("newton").unwrap_err();
    assert!(e.message.contains("expected one of gdmi"));
    // gdmi-amortized takes gdmi's settings and its training's under `train.`.
    let m = MethodSettings::parse("gdmi-amortized[train.window=5;probe=0.01]").unwrap();
    match &m {
        MethodSettings::GdmiAmortized { gdmi, train } => {
            assert_eq!((train.window, gdmi.probe), (5, 0.01))
        }
        other => panic!("{other:?}"),
    }
    assert!(MethodSettings::parse("gdmi-amortized[train.nope=1]").is_err());
}
