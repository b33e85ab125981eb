//! `gdmi merge`: the shards' results files of one `evaluate` (goals or `--scenarios`) or
//! `compare` run, checked whole (crate::shard::merge), reported as the unsharded run
//! reports itself.

use crate::cli::MergeArgs;
use crate::shard::{Item, Merged};
use anyhow::{bail, Context};
use gdmi_core::GoalResult;
use gdmi_spec::Spec;
use std::path::PathBuf;
use std::process::ExitCode;

pub fn run(args: MergeArgs) -> anyhow::Result<ExitCode> {
    let merged = crate::shard::merge(&args.files)?;
    let h = &merged.header;
    let first = args.files[0].display();
    let path = args.spec.clone().unwrap_or_else(|| PathBuf::from(&h.spec));
    let spec = gdmi_spec::load(&path).map_err(|e| crate::resolve::AsIs(e.to_string()))?;
    if crate::shard::spec_hash_of(&spec)? != h.spec_hash {
        bail!(
            "{} is not the spec the shards ran (its text or problem differs); give that one with --spec",
            path.display()
        );
    }
    let number = |key: &str| {
        h.run[key]
            .as_u64()
            .with_context(|| format!("{first}: the header's run has no `{key}`"))
    };
    let seed = number("seed").unwrap_or_default();
    let only = |what: &str, given: bool| -> anyhow::Result<()> {
        if given {
            bail!(
                "{what} goes with the merge of other runs than `{}`",
                h.command
            );
        }
        Ok(())
    };
    match h.command.as_str() {
        "evaluate" => {
            only("--plot", args.plot.is_some())?;
            only("--scenario-csv or --model", args.scenario_csv.is_some() || args.model.is_some())?;
            let max_calls = number("max_calls")? as usize;
            let (method, results) = goals(&merged).into_iter().next().expect("one method");
            let head = crate::evaluate::Head {
                method: &method,
                seed,
                max_calls,
                training: merged.training.get(&method).copied().flatten(),
                shard: None,
            };
            let wall = merged.wall_seconds.get(&method).copied().unwrap_or(0.0);
            crate::evaluate::report(&spec, &head, &results, wall, args.format, args.csv.as_deref())?;
        }
        "compare" => {
            only("--scenario-csv or --model", args.scenario_csv.is_some() || args.model.is_some())?;
            let max_calls = number("max_calls")? as usize;
            let rows: Vec<crate::compare::Row> = goals(&merged)
                .into_iter()
                .map(|(method, results)| {
                    let training = merged.training.get(&method).copied().flatten();
                    crate::compare::Row {
                        training_calls: training.map_or(0, |t| t.plant_calls),
                        training,
                        wall_seconds: merged.wall_seconds.get(&method).copied().unwrap_or(0.0),
                        method,
                        results,
                    }
                })
                .collect();
            let head = crate::compare::Head {
                goals: h.items(),
                seed,
                max_calls,
                shard: None,
            };
            crate::compare::report(
                &spec,
                &head,
                &rows,
                args.format,
                args.csv.as_deref(),
                args.plot.as_deref(),
            )?;
        }
        crate::diagnosis_eval::SCENARIOS => scenarios(&args, &merged, &spec, seed)?,
        crate::experiment::EXPERIMENT => return experiment(&args, &merged, path),
        "simulate" => bail!(
            "{first} holds simulated training scenarios: train on the shards' files with gdmi train --dataset"
        ),
        other => bail!("{first}: `{other}` runs cannot be merged"),
    }
    Ok(ExitCode::SUCCESS)
}

/// Each method's goal results, in the header's order.
fn goals(merged: &Merged) -> Vec<(String, Vec<GoalResult>)> {
    merged
        .items
        .iter()
        .map(|(method, items)| {
            let results = items
                .iter()
                .map(|i| match i {
                    Item::Goal(r) => r.clone(),
                    _ => unreachable!("a goal run's file holds goals"),
                })
                .collect();
            (method.clone(), results)
        })
        .collect()
}

/// The report of a sharded `evaluate --scenarios`, with the diagnoser the shards
/// evaluated (its file's hash checked).
fn scenarios(args: &MergeArgs, merged: &Merged, spec: &Spec, seed: u64) -> anyhow::Result<()> {
    if args.plot.is_some() {
        bail!("--plot goes with the merge of compare runs");
    }
    let h = &merged.header;
    let first = args.files[0].display();
    let model = match &args.model {
        Some(m) => m.clone(),
        None => PathBuf::from(h.run["model"].as_str().unwrap_or_default()),
    };
    if h.run["model_hash"].as_str() != Some(crate::shard::file_hash(&model)?.as_str()) {
        bail!(
            "{} is not the model the shards evaluated (its contents differ); give that one with --model",
            model.display()
        );
    }
    let (diagnoser, _) = crate::diagnose::diagnoser(spec, Some(&model), seed)?;
    let refine = h.run["refine_calls"]
        .as_u64()
        .with_context(|| format!("{first}: the header's run has no `refine_calls`"))?;
    let prior = h.run["prior"].as_str().unwrap_or("mix");
    let runs: Vec<gdmi_diagnosis::ScenarioRun> = merged.items[0]
        .1
        .iter()
        .map(|i| match i {
            Item::Scenario(r) => r.clone(),
            _ => unreachable!("a scenario run's file holds scenarios"),
        })
        .collect();
    let source = crate::traces::Source::Sampled(runs.len());
    let head = crate::diagnosis_eval::Head {
        source: &source,
        seed,
        refine: refine as usize,
        prior,
        trained_here: 0,
        shard: None,
    };
    let outputs = crate::diagnosis_eval::Outputs {
        format: args.format,
        csv: args.csv.as_deref(),
        scenario_csv: args.scenario_csv.as_deref(),
    };
    let wall = merged.wall_seconds.values().sum();
    crate::diagnosis_eval::report(
        spec,
        &diagnoser,
        &head,
        &runs,
        merged.limits.as_ref(),
        wall,
        &outputs,
    )
}

/// The report of a sharded experiment: the experiment's command run again (with the
/// merge's spec, format and figure), every job's record read from the shards' files
/// instead of run.
fn experiment(args: &MergeArgs, merged: &Merged, spec: PathBuf) -> anyhow::Result<ExitCode> {
    use clap::Parser;
    let first = args.files[0].display();
    if args.csv.is_some() || args.scenario_csv.is_some() || args.model.is_some() {
        bail!("--csv, --scenario-csv and --model go with the merge of other runs than experiments");
    }
    let argv = merged
        .header
        .argv
        .clone()
        .with_context(|| format!("{first}: the header has no command line"))?;
    let cli = crate::cli::Cli::try_parse_from(std::iter::once("gdmi".to_string()).chain(argv))
        .map_err(|e| anyhow::anyhow!("{first}: the shards' command line does not parse: {e}"))?;
    let crate::cli::Command::Experiment(mut command) = cli.command else {
        bail!("{first}: the shards' command line is not an experiment's");
    };
    let common = match &mut command {
        crate::cli::ExperimentCommand::Aba(a) => &mut a.common,
        crate::cli::ExperimentCommand::Frozen(a) => &mut a.common,
        crate::cli::ExperimentCommand::Hidden(a) => &mut a.common,
    };
    let records = merged.items[0]
        .1
        .iter()
        .map(|i| match i {
            Item::Job(v) => v.clone(),
            _ => unreachable!("an experiment's file holds jobs"),
        })
        .enumerate()
        .collect();
    common.spec = spec;
    common.plot = args.plot.clone();
    common.run.format = args.format;
    common.shards = crate::cli::ShardFlags {
        shard: None,
        results: None,
        resume: false,
    };
    common.merged = crate::experiment::MergeSlot::new(crate::experiment::MergedJobs::new(records));
    crate::experiment::run(command)
}
