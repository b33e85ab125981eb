//! `gdmi diagnose` and `gdmi train` on a diagnosis spec: symptoms in, ranked fault
//! candidates out.
//!
//! Here: training a diagnoser and running one on symptoms; `simulate` holds
//! `gdmi simulate` and the training-scenario files it writes, [`report`] the text and
//! JSON of a diagnosis.

mod report;
mod simulate;

pub use simulate::simulate;

use crate::cli::{DiagnoseArgs, Format, TrainArgs};
use crate::output::{emit, write_atomic};
use crate::resolve::{diagnosis_part, AsIs, Overrides, RunArgs};
use anyhow::{bail, Context};
use gdmi_diagnosis::train::DEFAULT_TRAINING_CALLS;
use gdmi_diagnosis::{
    simulate::Simulator, train_diagnoser_showing, train_on_simulated, Diagnoser, DiagnosisModel,
    TrainError, TrainProgress,
};
use gdmi_spec::{Model, Spec};
use report::{cause_names, diagnosis_json, diagnosis_text, render_groups};
use serde_json::{json, Map, Value};
use simulate::read_dataset;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

/// Trains a diagnoser on `spec` within `calls` plant calls, from `seed`. A plant that
/// fails on the healthy machine, or on more than half of the scenarios, is the plant's
/// failure ([`crate::NothingLearned`], exit 3): no diagnoser is returned. Scenarios that
/// failed short of that are warned of (the diagnoser does not know their faults).
pub(crate) fn train_model(spec: &Spec, calls: usize, seed: u64) -> anyhow::Result<DiagnosisModel> {
    train_model_on(spec, calls, seed, None)
}

/// [`train_model`], on the training scenarios `dataset` when given (every shard's file
/// of a `gdmi simulate` of this spec, seed and budget) instead of simulating them.
pub(crate) fn train_model_on(
    spec: &Spec,
    calls: usize,
    seed: u64,
    dataset: Option<&[std::path::PathBuf]>,
) -> anyhow::Result<DiagnosisModel> {
    let d = diagnosis_part(spec)?;
    let settings = d.settings.within_budget(calls, spec.problem.action_dim())?;
    let simulated = match dataset {
        Some(files) => Some(read_dataset(spec, files, calls, seed, settings.scenarios)?),
        None => None,
    };
    // Two bars on a terminal (nothing when piped): the scenarios simulated, then the
    // epochs of fitting.
    let simulating = crate::progress::bar(
        if simulated.is_some() {
            0
        } else {
            settings.scenarios
        },
        "training scenarios simulated",
    );
    let fitting = std::sync::OnceLock::new();
    let progress = |p: TrainProgress| match p {
        TrainProgress::Simulated => simulating.inc(1),
        TrainProgress::Epochs(e) => {
            let bar = fitting.get_or_init(|| {
                simulating.finish_and_clear();
                crate::progress::bar(settings.epochs, "epochs of fitting")
            });
            bar.set_position(e as u64);
        }
    };
    let trained = match simulated {
        Some(data) => train_on_simulated(&spec.problem, &d.noise, &settings, seed, data, &progress),
        None => train_diagnoser_showing(&spec.problem, &d.noise, &settings, seed, &progress),
    };
    simulating.finish_and_clear();
    if let Some(bar) = fitting.get() {
        bar.finish_and_clear();
    }
    let model = trained.map_err(|e| match e {
        TrainError::Build(_) => anyhow::Error::msg(e.to_string()),
        TrainError::Healthy(_) => {
            crate::NothingLearned(format!("{e}: no symptom can be compared to it")).into()
        }
    })?;
    let (failed, scenarios) = (model.plant_failures, model.settings.scenarios);
    if !model.learned_enough() {
        return Err(crate::NothingLearned(format!(
            "{failed} of the {scenarios} training scenarios failed on the plant: too few were simulated to train a diagnoser on (at least half must be)"
        ))
        .into());
    }
    if failed > 0 {
        eprintln!(
            "warning: {failed} of the {scenarios} training scenarios failed on the plant (not learned from: the diagnoser knows less of their faults)"
        );
    }
    Ok(model)
}

/// The diagnoser a command runs: the model file's, or one trained here (within
/// [`DEFAULT_TRAINING_CALLS`]). Returns it and the plant calls trained here.
pub(crate) fn diagnoser(
    spec: &Spec,
    model: Option<&Path>,
    seed: u64,
) -> anyhow::Result<(Diagnoser, usize)> {
    let causes = spec.problem.actions.components().to_vec();
    let smallest = diagnosis_part(spec)?.smallest_fault;
    match model {
        Some(path) => {
            let m = Model::load_diagnosis(path, spec).map_err(anyhow::Error::msg)?;
            Ok((
                Diagnoser::new(m, causes)
                    .constrained(spec.problem.projector.clone())
                    .smallest_fault(smallest),
                0,
            ))
        }
        None => {
            let m = train_model(spec, DEFAULT_TRAINING_CALLS, seed)?;
            let calls = m.training_calls;
            Ok((
                Diagnoser::new(m, causes)
                    .constrained(spec.problem.projector.clone())
                    .smallest_fault(smallest),
                calls,
            ))
        }
    }
}

/// `gdmi train` on a diagnosis spec.
pub fn train(run: &RunArgs, args: &TrainArgs) -> anyhow::Result<ExitCode> {
    if args.plot.is_some() {
        bail!("--plot draws a goal-directed learning curve; a diagnosis spec has none");
    }
    let (spec, seed) = (&run.spec, run.seed);
    let start = Instant::now();
    let dataset = (!args.dataset.is_empty()).then_some(args.dataset.as_slice());
    let model = train_model_on(spec, args.job.calls, seed, dataset).with_context(|| {
        format!(
            "no diagnoser was trained, so {} was not written",
            args.out.display()
        )
    })?;
    let wall = start.elapsed().as_secs_f64();
    let names = cause_names(spec);
    let groups: Vec<Vec<&str>> = model
        .groups
        .iter()
        .map(|g| g.iter().map(|&i| names[i]).collect())
        .collect();
    let file = Model::diagnosis(spec, model.clone());
    crate::refuse_if_interrupted(&args.out)?;
    crate::train::refuse_unreadable(&file, spec, &args.out)?;
    write_atomic(&args.out, file.to_json().as_bytes())?;
    match run.format {
        Format::Json => {
            let out = json!({
                "spec": spec.name,
                "seed": seed,
                "plant_calls": model.training_calls,
                "scenarios": model.settings.scenarios,
                "plant_failures": model.plant_failures,
                "ambiguity_groups": groups,
                "detection_threshold": model.threshold,
                "model": args.out.display().to_string(),
                "wall_seconds": wall,
            });
            emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
        }
        Format::Text => {
            let mut t = format!(
                "{} — trained a diagnoser on {} fault scenarios in {} plant calls (seed {seed})\n",
                spec.name, model.settings.scenarios, model.training_calls
            );
            if model.plant_failures > 0 {
                t += &format!(
                    "plant failures    {} scenarios (not learned from)\n",
                    model.plant_failures
                );
            }
            t += &format!("ambiguity groups  {}\n", render_groups(&groups));
            t += &format!("model             {}\n", args.out.display());
            t += &format!("wall time         {wall:.2} s\n");
            emit(&t)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// `gdmi diagnose SPEC --symptoms FILE` (or `--trace FILE...`).
pub fn run(args: DiagnoseArgs) -> anyhow::Result<ExitCode> {
    let overrides = Overrides {
        refine_calls: args.refine_calls,
        ..Overrides::default()
    };
    let run = RunArgs::resolve(&args.spec, &args.run, overrides)?;
    let (spec, d) = (&run.spec, run.diagnosis()?);
    let sets: Vec<(String, Vec<f64>)> = match &args.symptoms {
        None if !args.trace.is_empty() => crate::traces::files(&args.trace)?
            .iter()
            .map(|path| {
                let symptoms =
                    gdmi_spec::read_trace(path, spec).map_err(|e| AsIs(e.to_string()))?;
                Ok((path.display().to_string(), symptoms))
            })
            .collect::<anyhow::Result<_>>()?,
        Some(path) => {
            let symptoms =
                gdmi_spec::read_symptoms(path, spec).map_err(|e| AsIs(e.to_string()))?;
            vec![(path.display().to_string(), symptoms)]
        }
        None if d.symptoms.is_empty() => bail!(
            "no symptoms to diagnose: give --symptoms FILE, or list sets under `diagnosis.symptoms` in {}",
            spec.path.display()
        ),
        None => d.symptoms.clone(),
    };
    let (refine, seed) = (run.refine_calls, run.seed);
    let (mut diagnoser, trained) = diagnoser(spec, args.model.as_deref(), seed)?;
    let mut sim = if refine > 0 {
        Some(Simulator::new(&spec.problem).context("cannot build the plant")?)
    } else {
        None
    };
    let mut results = vec![];
    for (name, y) in &sets {
        let start = Instant::now();
        let diagnosis = match sim.as_mut() {
            Some(sim) => diagnoser.diagnose(y, Some((sim, refine))),
            None => diagnoser.diagnose(y, None),
        };
        let ms = start.elapsed().as_secs_f64() * 1e3;
        results.push((name, diagnosis, ms, y));
    }
    match run.format {
        Format::Json => {
            let mut all: Vec<Value> = results
                .iter()
                .map(|(name, d, ms, y)| {
                    let mut v = diagnosis_json(spec, d);
                    v["symptoms"] = json!(name);
                    // What was diagnosed: the file's symptoms, or those read off a trace.
                    v["observed"] = spec
                        .goal_names()
                        .iter()
                        .zip(y.iter())
                        .map(|(n, &x)| (n.to_string(), json!(x)))
                        .collect::<Map<String, Value>>()
                        .into();
                    v["latency_ms"] = json!(ms);
                    v["training_calls"] = json!(trained);
                    v
                })
                .collect();
            let out = if all.len() == 1 {
                all.remove(0)
            } else {
                Value::Array(all)
            };
            emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
        }
        Format::Text => {
            let mut t = String::new();
            if trained > 0 {
                t += &format!("(no --model: trained a diagnoser first, {trained} plant calls)\n");
            }
            for (name, d, ms, _) in &results {
                t += &diagnosis_text(spec, name, d, *ms);
            }
            emit(&t)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
