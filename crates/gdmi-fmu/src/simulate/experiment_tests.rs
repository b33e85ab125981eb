use super::*;

#[test]
fn defaults_follow_fmpy() {
    let mut d = crate::Description::parse(
        r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
<DefaultExperiment stopTime="5000" stepSize="1"/></fmiModelDescription>"#,
    )
    .unwrap();
    let e = Experiment::with_defaults(&d, None, None, None).unwrap();
    assert_eq!((e.start, e.stop), (0.0, 5000.0));
    assert_eq!(e.step, 8.0, "1 doubled until at most 1000 steps");
    assert_eq!(
        Experiment::with_defaults(&d, None, None, Some(0.5))
            .unwrap()
            .step,
        0.5
    );
    d.fixed_internal_step = Some(0.25);
    let e = Experiment::with_defaults(&d, None, Some(10.0), None).unwrap();
    assert_eq!(e.step, 0.25);
    assert!(e.check_step(&d).is_ok());
    let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.75)).unwrap();
    assert!(e.check_step(&d).is_ok());
    let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.3)).unwrap();
    assert!(e
        .check_step(&d)
        .unwrap_err()
        .to_string()
        .contains("not a multiple"));
    let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.1)).unwrap();
    assert!(e.check_step(&d).is_err(), "a step below the internal step");
    d.fixed_internal_step = None;
    d.default_experiment = Default::default();
    let e = Experiment::with_defaults(&d, Some(2.0), None, None).unwrap();
    assert_eq!((e.start, e.stop, e.step), (2.0, 3.0, 0.002));
    assert!(Experiment::with_defaults(&d, Some(2.0), Some(1.0), None).is_err());
    // FMPy's auto_interval: 1 s → 0.002, 1500 s → 2, 5000 s → 5.
    assert_eq!(auto_interval(1.0), 0.002);
    assert_eq!(auto_interval(1500.0), 2.0);
    assert_eq!(auto_interval(5000.0), 5.0);
    assert!(Experiment::with_defaults(&d, None, None, Some(0.0)).is_err());
    // An automatic interval of 0 (a span of 5e-324 s) ends the doubling, not a loop.
    assert_eq!(
        Experiment::with_defaults(&d, None, Some(5e-324), None),
        Err(ExperimentError::Step(0.0))
    );
    assert_eq!(
        Experiment::with_defaults(&d, None, Some(1.0), Some(0.3))
            .unwrap()
            .steps(),
        4
    );
}

fn fmu(experiment: &str, co_simulation: &str) -> Description {
    Description::parse(&format!(
        r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
<CoSimulation modelIdentifier="m" {co_simulation}/>{experiment}</fmiModelDescription>"#
    ))
    .unwrap()
}

#[test]
fn a_declared_step_that_is_no_step_is_an_error_not_a_loop() {
    for step in ["0", "-1", "nan", "inf"] {
        let d = fmu(
            &format!(r#"<DefaultExperiment stopTime="10" stepSize="{step}"/>"#),
            "",
        );
        let e = Experiment::with_defaults(&d, None, None, None).unwrap_err();
        assert!(
            matches!(e, ExperimentError::DeclaredStep { what, .. } if what.contains("stepSize")),
            "{step}: {e}"
        );
        // A step given is run at.
        assert_eq!(
            Experiment::with_defaults(&d, None, None, Some(0.5))
                .unwrap()
                .step,
            0.5
        );
        // Neither is the declared step a unit of effort.
        let e = Experiment::with_defaults(&d, None, Some(1e11), Some(1e5)).unwrap();
        assert!(e.check_effort(&d).is_ok(), "{step}");
    }
    let d = fmu("", r#"fixedInternalStepSize="0""#);
    let e = Experiment::with_defaults(&d, None, None, None).unwrap_err();
    assert_eq!(e.to_string(), "the FMU declares fixedInternalStepSize = 0, which is no step to run at (it must be above 0 and finite); give the communication step");
}

#[test]
fn runs_past_the_limits_are_refused_before_any_step() {
    let d = fmu("", "");
    let run = |start, stop, step| Experiment::with_defaults(&d, start, Some(stop), step);
    // Times.
    assert!(run(None, MAX_TIME, Some(1e6)).is_ok());
    for (start, stop) in [(None, 1.0001e12), (None, 1e300), (Some(-2e12), 0.0)] {
        assert!(
            matches!(
                run(start, stop, None),
                Err(ExperimentError::FarTimes { .. })
            ),
            "{start:?} {stop}"
        );
    }
    // Communication steps: 10^7 is the last allowed.
    let at_limit = run(None, 1e7, Some(1.0)).unwrap();
    assert!(at_limit.check_size(2).is_ok());
    let e = run(None, 1e7, Some(0.999_999)).unwrap().check_size(2);
    assert!(
        matches!(e, Err(ExperimentError::TooManySteps { .. })),
        "{e:?}"
    );
    let e = run(None, 1.0, Some(1e-300))
        .unwrap()
        .check_size(1)
        .unwrap_err();
    assert!(
        e.to_string().contains(
            "in steps of 1e-300 s takes 1.000e300 communication steps, more than the limit of 1e7"
        ),
        "{e}"
    );
    // Numbers: 10^7 + 1 rows of 3 are past 2.5·10^7; of 2 they are not.
    let e = at_limit.check_size(3).unwrap_err();
    assert_eq!(
        e,
        ExperimentError::TooManyValues {
            rows: 1e7 + 1.0,
            per_row: 3,
            values: 3e7 + 3.0
        }
    );
    // An array whose size saturates.
    assert!(run(None, 1.0, Some(0.5))
        .unwrap()
        .check_size(usize::MAX)
        .is_err());
    assert!(run(None, 1.0, Some(0.5))
        .unwrap()
        .check_size(8_000_000)
        .is_ok());
    // A last, shorter step is a row; a point within the loop's tolerance is not.
    let e = run(None, 3.3, Some(1.0)).unwrap();
    assert!(matches!(
        e.check_size(10_000_000),
        Err(ExperimentError::TooManyValues { rows, .. }) if rows == 5.0
    ));
    // The effort, in the default experiment's steps when no fixed step is declared.
    let d = fmu(r#"<DefaultExperiment stopTime="10" stepSize="10"/>"#, "");
    let long = Experiment::with_defaults(&d, None, Some(1e11), None).unwrap();
    assert_eq!(
        long.step,
        10.0 * 2f64.powi(24),
        "doubled to at most 1000 steps"
    );
    let e = long.check_effort(&d).unwrap_err();
    assert!(
        e.to_string()
            .contains("1.000e10 of the FMU's default-experiment steps of 10 s"),
        "{e}"
    );
    let fine = Experiment::with_defaults(&d, None, Some(1e10), None).unwrap();
    assert!(fine.check_effort(&d).is_ok());
}
