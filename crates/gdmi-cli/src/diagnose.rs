//! `gdmi diagnose` and `gdmi train` on a diagnosis spec: symptoms in, ranked fault
//! candidates out.

use crate::cli::{DiagnoseArgs, Format, SimulateArgs, TrainArgs};
use crate::output::{emit, write_atomic};
use crate::resolve::{diagnosis_part, AsIs, Overrides, RunArgs};
use crate::shard::{Header, Item, Sink};
use crate::solve::number;
use anyhow::{bail, Context};
use gdmi_diagnosis::train::DEFAULT_TRAINING_CALLS;
use gdmi_diagnosis::{
    simulate::Simulator, simulate_training, train_diagnoser_showing, train_on_simulated, Diagnoser,
    Diagnosis, DiagnosisModel, SimulatedScenario, TrainError, TrainProgress,
};
use gdmi_spec::{Model, Spec};
use serde_json::{json, Map, Value};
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
    let model = train_model_on(spec, args.calls, seed, dataset).with_context(|| {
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

/// The command a training-scenario file names.
const SIMULATE: &str = "simulate";

/// What identifies a `gdmi simulate` run (besides its spec and shard).
fn simulate_run(scenarios: usize, seed: u64, calls: usize) -> Value {
    json!({"scenarios": scenarios, "seed": seed, "calls": calls})
}

/// `gdmi simulate SPEC --out FILE.jsonl`: the training scenarios of `gdmi train` with
/// the same seed and --calls (of one shard), one line each as it is simulated.
pub fn simulate(args: SimulateArgs) -> anyhow::Result<ExitCode> {
    let overrides = Overrides {
        jobs: args.jobs.jobs,
        ..Overrides::default()
    };
    let run = RunArgs::resolve(&args.spec, &args.run, overrides)?;
    let (spec, seed) = (&run.spec, run.seed);
    let d = run.diagnosis()?;
    let settings = d
        .settings
        .within_budget(args.calls, spec.problem.action_dim())?;
    let n = settings.scenarios;
    let flags = crate::cli::ShardFlags {
        shard: args.shard,
        results: Some(args.out.clone()),
        resume: args.resume,
    };
    let sink = Sink::open(&flags, |shard| {
        Header::new(
            SIMULATE,
            spec,
            vec![],
            simulate_run(n, seed, args.calls),
            shard,
        )
    })?;
    let pool = run.pool(sink.shard.items(n).len())?;
    let start = Instant::now();
    let simulated = sink.items("", n, |items, done| {
        let bar = crate::progress::bar(items.len(), "training scenarios simulated");
        let s = pool.install(|| {
            simulate_training(&spec.problem, seed, items, &|i, s| {
                done(i, s);
                bar.inc(1)
            })
        });
        bar.finish_and_clear();
        s
    })?;
    sink.finish()?;
    let wall = start.elapsed().as_secs_f64();
    let calls: usize = simulated.iter().map(|s| s.calls).sum();
    let failed = simulated.iter().filter(|s| s.simulated.is_none()).count();
    match run.format {
        Format::Json => {
            let out = json!({
                "spec": spec.name,
                "seed": seed,
                "scenarios": simulated.len(),
                "of_scenarios": n,
                "shard": {"index": sink.shard.index, "count": sink.shard.count},
                "plant_calls": calls,
                "plant_failures": failed,
                "out": args.out.display().to_string(),
                "wall_seconds": wall,
            });
            emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
        }
        Format::Text => {
            let mut t = format!(
                "{} — simulated {} of the {n} training scenarios (shard {}) in {calls} plant calls (seed {seed})\n",
                spec.name,
                simulated.len(),
                sink.shard
            );
            if failed > 0 {
                t += &format!("plant failures    {failed} scenarios (not learned from)\n");
            }
            t += &format!("scenarios         {}\n", args.out.display());
            t += &format!("wall time         {wall:.2} s\n");
            emit(&t)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The training scenarios of `files` (every shard's of one `gdmi simulate`), checked to
/// be those `gdmi train` with this spec, seed and budget would simulate.
fn read_dataset(
    spec: &Spec,
    files: &[std::path::PathBuf],
    calls: usize,
    seed: u64,
    scenarios: usize,
) -> anyhow::Result<Vec<SimulatedScenario>> {
    let merged = crate::shard::merge(files)?;
    let h = &merged.header;
    let first = files[0].display();
    if h.command != SIMULATE {
        bail!(
            "{first}: --dataset reads the files of gdmi simulate, not of `{}`",
            h.command
        );
    }
    if crate::shard::spec_hash_of(spec)? != h.spec_hash {
        bail!(
            "{first}: simulated from another spec than {} (or the spec changed since)",
            spec.path.display()
        );
    }
    let want = simulate_run(scenarios, seed, calls);
    if h.run != want {
        bail!(
            "{first}: simulated with {}, this training is {}: give gdmi train the seed and --calls the scenarios were simulated with",
            h.run,
            want
        );
    }
    let (_, items) = merged.items.into_iter().next().expect("one key");
    Ok(items
        .into_iter()
        .map(|i| match i {
            Item::Simulated(s) => s,
            _ => unreachable!("a simulate file holds simulated scenarios"),
        })
        .collect())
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

fn cause_names(spec: &Spec) -> Vec<&str> {
    spec.problem
        .actions
        .components()
        .iter()
        .map(|c| c.name.as_str())
        .collect()
}

fn render_groups(groups: &[Vec<&str>]) -> String {
    if groups.is_empty() {
        return "none".into();
    }
    groups
        .iter()
        .map(|g| format!("{{{}}}", g.join(", ")))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The JSON shape of a diagnosis (issue 6): causes by name, physical units.
pub(crate) fn diagnosis_json(spec: &Spec, d: &Diagnosis) -> Value {
    let names = cause_names(spec);
    let components = spec.problem.actions.components();
    let candidates: Vec<Value> = d
        .candidates
        .iter()
        .map(|c| {
            let mut causes = Map::new();
            for &i in &c.faulty {
                causes.insert(names[i].to_string(), json!(c.causes[i]));
            }
            json!({
                "causes": causes,
                "weight": c.weight,
                "residual": number(c.residual),
                "plant_calls": c.plant_calls,
                "predicted": c.predicted,
            })
        })
        .collect();
    let mut health = Map::new();
    let mut units = Map::new();
    for (i, c) in components.iter().enumerate() {
        health.insert(c.name.clone(), json!(d.health[i]));
        units.insert(c.name.clone(), json!(c.unit));
    }
    let groups: Vec<Vec<&str>> = d
        .ambiguity_groups
        .iter()
        .map(|g| g.iter().map(|&i| names[i]).collect())
        .collect();
    json!({
        "detected": d.detected,
        "statistic": d.statistic,
        "threshold": d.threshold,
        "fits": d.fits,
        "fit_threshold": d.fit_threshold,
        "candidates": candidates,
        "ambiguity_groups": groups,
        "health": health,
        "units": units,
        "plant_calls": d.plant_calls,
    })
}

fn diagnosis_text(spec: &Spec, name: &str, d: &Diagnosis, ms: f64) -> String {
    let names = cause_names(spec);
    let components = spec.problem.actions.components();
    let mut t = format!(
        "{} — symptoms {name}: {} (χ² {:.1} against the healthy machine, threshold {:.1})\n",
        spec.name,
        if d.detected {
            "fault detected"
        } else {
            "no fault detected"
        },
        d.statistic,
        d.threshold
    );
    match (d.fits, d.fit_threshold, d.candidates.first()) {
        (Some(false), Some(limit), Some(top)) => {
            t += &format!(
                "NO CANDIDATE FITS: the best has χ² {:.1}, beyond {limit:.1} (the {} quantile for {} symptoms): the machine behaves as no declared fault makes it (another fault, another operating point, a sensor outside its noise); the ranking below is of misfits\n",
                top.residual,
                gdmi_diagnosis::diagnose::FIT_QUANTILE,
                spec.problem.goal.len(),
            );
        }
        (None, _, _) if d.detected => {
            t += "(not refined on the plant: whether a candidate fits is unknown; --refine-calls N checks it)\n";
        }
        _ => {}
    }
    t += "rank  weight  residual  calls  causes\n";
    for (k, c) in d.candidates.iter().enumerate() {
        let causes = if c.faulty.is_empty() {
            "healthy".to_string()
        } else {
            c.faulty
                .iter()
                .map(|&i| {
                    let unit = &components[i].unit;
                    format!(
                        "{} = {:.4}{}{}",
                        names[i],
                        c.causes[i],
                        if unit.is_empty() { "" } else { " " },
                        unit
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let residual = if c.residual.is_nan() {
            "-".to_string()
        } else if c.predicted {
            format!("~{:.1}", c.residual)
        } else {
            format!("{:.1}", c.residual)
        };
        t += &format!(
            "{:<5} {:<7.3} {:<9} {:<6} {causes}\n",
            k + 1,
            c.weight,
            residual,
            c.plant_calls
        );
    }
    if d.candidates.iter().any(|c| c.predicted) {
        t += "(~: not simulated; a neighbour of the best fit, its magnitudes and residual \
              predicted from the screening's linearisation)\n";
    }
    let groups: Vec<Vec<&str>> = d
        .ambiguity_groups
        .iter()
        .map(|g| g.iter().map(|&i| names[i]).collect())
        .collect();
    t += &format!("ambiguity groups  {}\n", render_groups(&groups));
    let mut suspects: Vec<(usize, f64)> = d
        .health
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, p)| *p >= 0.01)
        .collect();
    suspects.sort_by(|a, b| b.1.total_cmp(&a.1));
    let suspects: Vec<String> = suspects
        .iter()
        .map(|(i, p)| format!("{} {:.3}", names[*i], p))
        .collect();
    t += &format!(
        "fault probability {}\n",
        if suspects.is_empty() {
            "none above 0.01".to_string()
        } else {
            suspects.join(", ")
        }
    );
    t += &format!(
        "plant calls       {}\nlatency           {ms:.3} ms\n",
        d.plant_calls
    );
    t
}
