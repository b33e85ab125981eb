//! Fmu simulate refuses runs too large at the flag that makes them.

use super::*;

// ---------------------------------------------------------------------------------
// Sizes nothing bounded: runs too long to wait for or too large to hold.

#[test]
fn fmu_simulate_refuses_runs_too_large_at_the_flag_that_makes_them() {
    let sb = Sandbox::new();
    let fmu = sb.copy(&tank(), "three_tank.fmu");
    let out = earlier_output(&sb);
    let cases: [(&[&str], &str); 12] = [
        (
            &["--output-interval", "1e-300"],
            "error: --output-interval: the run from 0 to 1500 s in steps of 1e-300 s takes 1.500e303 communication steps, more than the limit of 1e7 per run",
        ),
        (
            &["--stop-time", "1e12"],
            "error: --stop-time: the run from 0 to 1e12 s takes 1.000e11 of the FMU's default-experiment steps of 10 s, more than the limit of 1e9",
        ),
        (
            &["--stop-time", "2e7", "--output-interval", "1"],
            "error: --output-interval: the run from 0 to 2e7 s in steps of 1 s takes 2.000e7 communication steps, more than the limit of 1e7",
        ),
        (
            // 10^7 steps are allowed, but not with seven columns.
            &["--stop-time", "1e7", "--output-interval", "1"],
            "error: --output-interval: the run records 10000001 rows of 7 numbers, 7.000e7 in all, more than the limit of 2.5e7 per run (200 MB)",
        ),
        (
            &["--stop-time", "1e300"],
            "error: --stop-time: the run from 0 to 1e300 s reaches past ±1e12 s, the limit on a run's times",
        ),
        (
            &["--start-time", "-1e13"],
            "error: --start-time: the run from -1e13 to 1500 s reaches past ±1e12 s",
        ),
        (
            &["--output-interval", "0"],
            "error: --output-interval: the communication step must be above 0, found 0",
        ),
        (
            &["--output-interval", "-1"],
            "error: --output-interval: the communication step must be above 0, found -1",
        ),
        (
            &["--output-interval", "nan"],
            "error: --output-interval: the communication step must be above 0, found NaN",
        ),
        (
            &["--output-interval", "inf"],
            "error: --output-interval: the communication step must be above 0, found inf",
        ),
        (
            &["--stop-time", "nan"],
            "error: --stop-time: the stop time (NaN) must be a finite time after the start time (0)",
        ),
        (
            &["--stop-time", "inf"],
            "error: --stop-time: the stop time (inf) must be a finite time after the start time (0)",
        ),
    ];
    for (flags, want) in cases {
        let mut args = vec!["fmu", "simulate", s(&fmu), "--output", s(&out)];
        args.extend_from_slice(flags);
        refused(&sb, &args, want, &[&fmu, &out]);
        // In process too: the limits hold before any child is started.
        args.push("--in-process");
        refused(&sb, &args, want, &[&fmu, &out]);
    }
}

#[test]
fn check_refuses_runs_too_large_at_the_field_that_makes_them() {
    let sb = Sandbox::new();
    let fmu = sb.copy(&tank(), "three_tank.fmu");
    let cases = [
        (
            "  stop_time: 100\n  step: 1e-9\n",
            "5:9: plant.step: the run from 0 to 100 s in steps of 1e-9 s takes 1.000e11 communication steps, more than the limit of 1e7 per run",
        ),
        (
            "  stop_time: 1e12\n",
            "4:14: plant.stop_time: the run from 0 to 1e12 s takes 1.000e11 of the FMU's default-experiment steps of 10 s, more than the limit of 1e9",
        ),
        (
            "  stop_time: 2e7\n  step: 1\n",
            "5:9: plant.step: the run from 0 to 2e7 s in steps of 1 s takes 2.000e7 communication steps",
        ),
        (
            // 9·10^6 steps, but three numbers a row (time, y1, y2).
            "  stop_time: 9e6\n  step: 1\n",
            "5:9: plant.step: the run records 9000001 rows of 3 numbers, 2.700e7 in all, more than the limit of 2.5e7 per run",
        ),
        (
            "  stop_time: 1e300\n",
            "4:14: plant.stop_time: the run from 0 to 1e300 s reaches past ±1e12 s",
        ),
        (
            "  start_time: -1e13\n",
            "4:15: plant.start_time: the run from -1e13 to 1500 s reaches past ±1e12 s",
        ),
        (
            "  step: 0\n",
            "4:9: plant.step: expected a number greater than 0, found 0",
        ),
        (
            "  step: -1\n",
            "4:9: plant.step: expected a number greater than 0, found -1",
        ),
        ("  step: .nan\n", "4:9: plant.step: expected a finite number"),
        ("  step: .inf\n", "4:9: plant.step: expected a finite number"),
    ];
    for (i, (plant, want)) in cases.into_iter().enumerate() {
        let spec = tank_spec(&sb, &format!("case{i}.yaml"), &fmu, plant);
        let first = refused(&sb, &["check", s(&spec)], want, &[&fmu, &spec]);
        assert!(
            first.starts_with(&format!("{}:", spec.display())),
            "{first}"
        );
    }
}

#[test]
fn a_default_stop_time_of_1e300_is_refused_at_the_fmu() {
    let sb = Sandbox::new();
    let out = earlier_output(&sb);
    // With its step of 10 s, and with no step at all (no unit to measure the run by).
    for (name, experiment) in [
        (
            "far.fmu",
            r#"<DefaultExperiment startTime="0" stopTime="1e300" stepSize="10"/>"#,
        ),
        (
            "far_stepless.fmu",
            r#"<DefaultExperiment startTime="0" stopTime="1e300"/>"#,
        ),
    ] {
        let fmu = tank_with_experiment(&sb, name, experiment);
        let want = "the run from 0 to 1e300 s reaches past ±1e12 s, the limit on a run's times";
        let first = refused(
            &sb,
            &["fmu", "simulate", s(&fmu), "--output", s(&out)],
            want,
            &[&fmu, &out],
        );
        assert!(
            first.starts_with(&format!("error: {}:", fmu.display())),
            "{first}"
        );
        let spec = tank_spec(&sb, "far.yaml", &fmu, "");
        let first = refused(&sb, &["check", s(&spec)], want, &[&fmu, &spec]);
        assert!(first.contains("plant.path: "), "{first}");
    }
    // A default experiment of 1e11 s in steps of 10 s: within the times, past the effort.
    let fmu = tank_with_experiment(
        &sb,
        "long.fmu",
        r#"<DefaultExperiment startTime="0" stopTime="1e11" stepSize="10"/>"#,
    );
    refused(
        &sb,
        &["fmu", "simulate", s(&fmu), "--output", s(&out)],
        "takes 1.000e10 of the FMU's default-experiment steps of 10 s, more than the limit of 1e9",
        &[&fmu, &out],
    );
}

// ---------------------------------------------------------------------------------
// Endless loops: a defaulted step that is no step.

#[test]
fn a_declared_step_of_zero_ends_at_once_with_exit_2() {
    let sb = Sandbox::new();
    let out = earlier_output(&sb);
    for (name, step, shown) in [
        ("zero.fmu", "0", "0"),
        ("negative.fmu", "-1", "-1"),
        ("nan.fmu", "nan", "NaN"),
    ] {
        let fmu = tank_with_experiment(
            &sb,
            name,
            &format!(r#"<DefaultExperiment startTime="0" stopTime="1500" stepSize="{step}"/>"#),
        );
        let want = format!(
            "the FMU declares the default experiment's stepSize = {shown}, which is no step to run at"
        );
        let first = refused(
            &sb,
            &["fmu", "simulate", s(&fmu), "--output", s(&out)],
            &want,
            &[&fmu, &out],
        );
        assert!(first.ends_with("with --output-interval"), "{first}");
        // The stop time given, the step is still the FMU's fault.
        let spec = tank_spec(&sb, "zero.yaml", &fmu, "  stop_time: 100\n");
        let first = refused(&sb, &["check", s(&spec)], &want, &[&fmu, &spec]);
        assert!(first.contains(":3:9: plant.path: "), "{first}");
        assert!(
            first.ends_with("give the communication step as `step`"),
            "{first}"
        );
        // Given a step, the FMU runs.
        let ok = finish(sb.gdmi(&["fmu", "simulate", s(&fmu), "--output-interval", "100"]));
        assert_eq!(ok.status.code(), Some(0), "{}", text(&ok.stderr));
        assert_eq!(text(&ok.stdout).lines().count(), 17);
    }
    // FMI 3.0's fixed internal step of 0.
    let fmu = edited(&sb, &motor(), "fixed_zero.fmu", |x| {
        x.replace(
            r#"<CoSimulation modelIdentifier="dc_motor""#,
            r#"<CoSimulation modelIdentifier="dc_motor" fixedInternalStepSize="0""#,
        )
    });
    refused(
        &sb,
        &["fmu", "simulate", s(&fmu), "--output", s(&out)],
        "the FMU declares fixedInternalStepSize = 0, which is no step to run at",
        &[&fmu, &out],
    );
}

#[test]
fn a_span_too_short_for_any_step_ends_at_once() {
    let sb = Sandbox::new();
    let out = earlier_output(&sb);
    // No declared step: FMPy's automatic interval of 5e-324 s is 0, which doubles
    // forever without a bound.
    let fmu = tank_with_experiment(
        &sb,
        "stepless.fmu",
        r#"<DefaultExperiment startTime="0" stopTime="1500"/>"#,
    );
    refused(
        &sb,
        &[
            "fmu",
            "simulate",
            s(&fmu),
            "--stop-time",
            "5e-324",
            "--output",
            s(&out),
        ],
        &format!(
            "error: {}: the communication step must be above 0, found 0",
            fmu.display()
        ),
        &[&fmu, &out],
    );
}

// ---------------------------------------------------------------------------------
// Archives: bombs, floods, escapes.

/// The three-tank FMU's own entries, and `extra` after them.
pub(crate) fn tank_archive(sb: &Sandbox, name: &str, extra: Vec<Entry>) -> PathBuf {
    let mut entries = craft::entries_of(&tank());
    entries.extend(extra);
    let path = sb.path(name);
    craft::write(&path, &entries);
    path
}

/// `fmu info`, `fmu simulate` and `check` on the archive `fmu` all refuse it with
/// `want`.
pub(crate) fn every_command_refuses(sb: &Sandbox, fmu: &Path, want: &str) -> usize {
    let out = earlier_output(sb);
    refused(sb, &["fmu", "info", s(fmu)], want, &[fmu]);
    refused(
        sb,
        &["fmu", "simulate", s(fmu), "--output", s(&out)],
        want,
        &[fmu, &out],
    );
    let spec = tank_spec(sb, "archive.yaml", fmu, "");
    let first = refused(sb, &["check", s(&spec)], want, &[fmu, &spec]);
    assert!(first.contains("plant.path: "), "{first}");
    3
}
