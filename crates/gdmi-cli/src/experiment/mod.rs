//! `gdmi experiment aba|frozen|hidden`: the seed's experiments, one command each. This
//! file holds what they share: the checked flags, the method, output helpers.

mod aba;
mod frozen;
mod hidden;
mod plot;

use crate::cli::{ExperimentArgs, ExperimentCommand};
use crate::output::{emit, write_atomic};
use crate::resolve::{Overrides, RunArgs};
use anyhow::bail;
use gdmi_core::experiment::{ExperimentSettings, LegSummary};
use gdmi_core::{Method, MethodSettings};
use gdmi_spec::Spec;
use serde_json::{json, Value};
use std::process::ExitCode;

pub fn run(command: ExperimentCommand) -> anyhow::Result<ExitCode> {
    match command {
        ExperimentCommand::Aba(args) => with_setup(
            args,
            |a| &a.common,
            |a, s| {
                widths(&s.spec, &a.hidden)?;
                aba::run(a, s)
            },
        ),
        ExperimentCommand::Frozen(args) => with_setup(args, |a| &a.common, frozen::run),
        ExperimentCommand::Hidden(args) => with_setup(
            args,
            |a| &a.common,
            |a, s| {
                widths(&s.spec, &a.hidden)?;
                hidden::run(a, s)
            },
        ),
    }
}

/// `--hidden`: each width's net (one hidden layer between the spec's learner inputs and
/// outputs) within [`gdmi_spec::limits::MAX_PARAMETERS`].
fn widths(spec: &Spec, hidden: &[usize]) -> anyhow::Result<()> {
    let l = &spec.problem.learner;
    for &h in hidden {
        gdmi_spec::limits::net_size(&[l.inputs, h, l.outputs])
            .map_err(|e| anyhow::anyhow!("--hidden {h}: {e}"))?;
    }
    Ok(())
}

/// Runs an experiment on its [`Setup`].
fn with_setup<A>(
    args: A,
    common: impl Fn(&A) -> &ExperimentArgs,
    run: impl FnOnce(A, Setup) -> anyhow::Result<ExitCode>,
) -> anyhow::Result<ExitCode> {
    let s = setup(common(&args))?;
    run(args, s)
}

/// What every experiment has once its flags are checked.
struct Setup {
    spec: Spec,
    method: Box<dyn Method>,
    settings: ExperimentSettings,
    pool: rayon::ThreadPool,
}

fn setup(c: &ExperimentArgs) -> anyhow::Result<Setup> {
    let overrides = Overrides {
        max_calls: c.cap.max_calls,
        jobs: c.jobs.jobs,
        ..Overrides::default()
    };
    let run = RunArgs::resolve(&c.spec, &c.run, overrides)?;
    let method = learning_settings(&run.spec, &c.method, &c.sets)?.build(&run.spec.sampler);
    let settings = ExperimentSettings {
        trials: c.trials,
        seed: run.seed,
        max_calls: run.max_calls,
        stall_window: c.stall_window,
    };
    let pool = run.pool(usize::MAX)?;
    Ok(Setup {
        spec: run.spec,
        method,
        settings,
        pool,
    })
}

/// The experiments are about methods that learn as they go, from the spec's network.
pub(crate) fn learning_settings(
    spec: &Spec,
    name: &str,
    sets: &[String],
) -> anyhow::Result<MethodSettings> {
    let settings = spec.method(Some(name), sets).map_err(anyhow::Error::msg)?;
    if !settings.learns_as_it_goes() {
        bail!(
            "--method {name}: the experiments run the methods that learn as they go, \
             gdmi-paper or gdmi (optionally with --set)"
        );
    }
    Ok(settings)
}

fn write_plot(c: &ExperimentArgs, svg: impl FnOnce() -> String) -> anyhow::Result<()> {
    match &c.plot {
        Some(path) => write_atomic(path, svg().as_bytes()),
        None => Ok(()),
    }
}

fn print_json(v: &Value) -> anyhow::Result<()> {
    emit(&format!("{}\n", serde_json::to_string_pretty(v)?))
}

/// Prints the JSON report of `experiment`: what it ran, then the fields of `results`.
fn print_report(
    experiment: &str,
    spec: &Spec,
    c: &ExperimentArgs,
    settings: &ExperimentSettings,
    results: Value,
) -> anyhow::Result<()> {
    let mut report = json!({
        "experiment": experiment,
        "spec": spec.name,
        "method": c.method,
        "trials": settings.trials,
        "seed": settings.seed,
        "max_calls": settings.max_calls,
        "stall_window": settings.stall_window,
    });
    if let (Value::Object(m), Value::Object(r)) = (&mut report, results) {
        m.extend(r);
    }
    print_json(&report)
}

/// A goal as `x 1.2, y 1.1`.
fn goal_text(spec: &Spec, goal: &[f64]) -> String {
    spec.problem
        .goal
        .iter()
        .zip(goal)
        .map(|(g, v)| format!("{} {v:.3}", g.component.name))
        .collect::<Vec<_>>()
        .join(", ")
}

fn goal_json(spec: &Spec, goal: &[f64]) -> Value {
    let names: Vec<String> = spec
        .problem
        .goal
        .iter()
        .map(|g| g.component.name.clone())
        .collect();
    crate::solve::named(&names, goal)
}

/// One text row of a leg summary (the header is [`SUMMARY_HEADER`]).
fn summary_row(s: &LegSummary) -> String {
    format!(
        "{:>6.1} % {:>8.1} {:>8.1} {:>7.0} {:>9.3}   {:>3} ({}/{}) {:>6} {:>6} {:>7}   {}",
        100.0 * s.success_rate,
        s.mean_calls,
        s.std_calls,
        s.median_calls,
        s.first_error.median,
        s.cut_off,
        s.limit_cycles,
        s.spirals,
        s.plant_failures,
        s.jolted,
        s.stalled,
        if s.spiral_calls.median.is_nan() {
            "-".to_string()
        } else {
            format!("{:.0}/{:.0}", s.spiral_calls.median, s.spiral_calls.max)
        }
    )
}

const SUMMARY_HEADER: &str =
    " reached     mean      std  median 1st error   cut off (cycle/spiral) failed jolted stalled   spiral calls median/max";

fn cut_note(s: &LegSummary) -> Option<String> {
    match (s.cut_off, s.plant_failures) {
        (0, 0) => None,
        (c, 0) => Some(format!("{c} cut off")),
        (0, f) => Some(format!("{f} failed")),
        (c, f) => Some(format!("{c} cut off, {f} failed")),
    }
}
