//! `gdmi train`: amortized GDMI — one learner trained on a stream of goals, saved as a
//! model file for `solve --model` and `evaluate --model`.

use crate::cli::{Format, TrainArgs};
use crate::output::write_atomic;
use crate::resolve::{Overrides, RunArgs};
use crate::solve::number;
use anyhow::Context;
use gdmi_core::amortized::{self, TrainingSettings};
use gdmi_core::Gdmi;
use gdmi_spec::{Model, Spec, TrainingInfo};
use serde_json::json;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

pub fn run(args: TrainArgs) -> anyhow::Result<ExitCode> {
    let resolved = RunArgs::resolve(&args.job.spec, &args.job.run, Overrides::default())?;
    if resolved.spec.diagnosis.is_some() {
        return crate::diagnose::train(&resolved, &args);
    }
    if !args.dataset.is_empty() {
        anyhow::bail!(
            "--dataset trains a diagnoser on simulated scenarios; {} has no `diagnosis:` block",
            args.job.spec.display()
        );
    }
    let (spec, seed, format) = (&resolved.spec, resolved.seed, resolved.format);
    crate::resolve::training_budget(spec, args.job.calls, "--calls")?;
    let gdmi = Gdmi::default();
    let settings = TrainingSettings {
        calls: args.job.calls,
        ..TrainingSettings::default()
    };
    let bar = crate::progress::bar(args.job.calls, "training calls");
    let start = Instant::now();
    let (run, params) = amortized::train_from_seed(
        &gdmi,
        &spec.problem,
        &spec.sampler,
        seed,
        &settings,
        &mut |calls| bar.set_position(calls as u64),
    )
    .with_context(|| format!("cannot build the plant of {}", args.job.spec.display()))?;
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    let model = Model::new(
        spec,
        params,
        TrainingInfo {
            method: "gdmi".into(),
            seed,
            plant_calls: run.plant_calls,
            goals: run.goals,
            reached: run.reached,
        },
    );
    crate::refuse_if_interrupted(&args.out)?;
    if run.plant_calls > 0 && run.plant_failures >= run.plant_calls {
        return Err(crate::NothingLearned(format!(
            "every one of the {} training plant calls failed: nothing was learned, so {} was not written",
            run.plant_calls,
            args.out.display()
        ))
        .into());
    }
    refuse_unreadable(&model, spec, &args.out)?;
    write_atomic(&args.out, model.to_json().as_bytes())?;
    if let Some(path) = &args.plot {
        let points: Vec<(f64, f64)> = run.curve.iter().map(|&(c, e)| (c as f64, e)).collect();
        let svg = crate::plot::line_chart(
            &format!("{}: amortized GDMI learning curve", spec.name),
            "training plant calls",
            "median one-call error",
            &[("gdmi", points)],
            true,
        );
        write_atomic(path, svg.as_bytes())?;
    }
    let last = run.curve.last().map_or(f64::NAN, |p| p.1);
    match format {
        Format::Json => {
            let out = json!({
                "spec": spec.name,
                "seed": seed,
                "plant_calls": run.plant_calls,
                "goals": run.goals,
                "reached": run.reached,
                "plant_failures": run.plant_failures,
                "projection_failures": run.projection_failures,
                "curve": run.curve.iter().map(|&(c, e)| json!({"calls": c, "median_one_call_error": number(e)})).collect::<Vec<_>>(),
                "final_median_one_call_error": number(last),
                "model": args.out.display().to_string(),
                "wall_seconds": wall,
            });
            println!("{}", serde_json::to_string_pretty(&out)?);
        }
        Format::Text => {
            println!(
                "{} — trained gdmi on {} goals in {} plant calls (seed {seed})",
                spec.name, run.goals, run.plant_calls
            );
            println!("training goals reached  {} of {}", run.reached, run.goals);
            println!("median one-call error   {last:.5} over the last goals");
            println!("model                   {}", args.out.display());
            println!("wall time               {wall:.2} s");
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Refuses to write a model that reading it back would refuse (a net whose training
/// diverged to non-finite parameters, say): the file at `out` stays as it was.
pub(crate) fn refuse_unreadable(model: &Model, spec: &Spec, out: &Path) -> anyhow::Result<()> {
    model.check(out, spec).map_err(|e| {
        anyhow::anyhow!(
            "the trained model would not load ({e}), so {} was not written",
            out.display()
        )
    })
}
