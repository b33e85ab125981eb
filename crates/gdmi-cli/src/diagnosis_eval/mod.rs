//! `gdmi evaluate SPEC --scenarios N` on a diagnosis spec: sampled fault scenarios,
//! noisy symptoms, and how well the diagnoser does on them; `--traces DIR`: measured
//! traces of machines whose faults are known, scored the same way.
//!
//! Here: the run (training or loading the diagnoser, the prior, the scenarios, a shard
//! of them); [`report`] holds its report, also `gdmi merge`'s of a sharded run.

mod report;

pub(crate) use report::{report, Head, Outputs};

use crate::cli::{EvaluateArgs, ScenarioPrior};
use crate::resolve::RunArgs;
use crate::shard::{Header, Sink};
use crate::traces::Source;
use anyhow::{bail, Context};
use gdmi_diagnosis::threshold::DetectionLimits;
use gdmi_diagnosis::{run_observed, run_scenario_items, Prior};
use serde_json::json;
use std::process::ExitCode;
use std::time::Instant;

pub fn run(run: &RunArgs, args: &EvaluateArgs, source: Source) -> anyhow::Result<ExitCode> {
    let (spec, seed, refine) = (&run.spec, run.seed, run.refine_calls);
    // The traces are read, and checked, before any training.
    let cases = match source {
        Source::Sampled(_) => None,
        Source::Traces(dir) => Some(crate::traces::with_faults(spec, dir)?),
    };
    let n = match (&source, &cases) {
        (Source::Sampled(n), _) => *n,
        (_, Some(c)) => c.len(),
        _ => 0,
    };
    let recorded = args.shards.results.is_some();
    if recorded && args.start.model.is_none() {
        bail!(
            "--results with --scenarios needs the diagnoser it evaluates as --model, for the \
             shards and gdmi merge to share it: train it once (gdmi train, or gdmi simulate in \
             shards and gdmi train --dataset)"
        );
    }
    if cases.is_some() && refine > 0 {
        // A trace's diagnosis refines on the plant: one that cannot be built is an error
        // of the run, not a failed sample of each trace.
        gdmi_diagnosis::simulate::Simulator::new(&spec.problem)
            .context("cannot build the plant to refine the diagnoses on")?;
    }
    let pool = run.pool(n)?;
    let start = Instant::now();
    let (diagnoser, trained_here) =
        pool.install(|| crate::diagnose::diagnoser(spec, args.start.model.as_deref(), seed))?;
    let prior_name = match (&source, args.prior) {
        (Source::Traces(_), _) => "traces",
        (_, ScenarioPrior::Mix) => "mix",
        (_, ScenarioPrior::Threshold) => "threshold",
    };
    let sink = Sink::open(&args.shards, |shard| {
        let model = args.start.model.as_deref().expect("checked");
        Header::new(
            SCENARIOS,
            spec,
            vec![],
            json!({
                "scenarios": n,
                "seed": seed,
                "refine_calls": refine,
                "prior": prior_name,
                "model": model.display().to_string(),
                "model_hash": crate::shard::file_hash(model)?,
            }),
            shard,
        )
    })?;
    let causes = spec.problem.actions.components();
    let limits = match (args.prior, sink.held_limits()) {
        (ScenarioPrior::Mix, _) => None,
        (ScenarioPrior::Threshold, Some(held)) => Some(held.clone()),
        (ScenarioPrior::Threshold, None) => {
            let mut sim = gdmi_diagnosis::simulate::Simulator::new(&spec.problem)
                .context("cannot build the plant")?;
            let limits = DetectionLimits::measure(&mut sim, causes, diagnoser.model())
                .context("the plant failed while the detection limits were measured")?;
            sink.limits(&limits)?;
            Some(limits)
        }
    };
    let prior = limits.as_ref().map_or(Prior::Mix, Prior::Threshold);
    let what = if cases.is_some() {
        "traces"
    } else {
        "scenarios"
    };
    let runs = match &cases {
        Some(cases) => {
            let bar = crate::progress::bar(n, what);
            let runs = pool
                .install(|| run_observed(&spec.problem, &diagnoser, cases, refine, &|| bar.inc(1)));
            bar.finish_and_clear();
            runs
        }
        None => sink.items("", n, |items, done| {
            let bar = crate::progress::bar(items.len(), what);
            let runs = pool.install(|| {
                run_scenario_items(
                    &spec.problem,
                    &diagnoser,
                    items,
                    seed,
                    refine,
                    prior,
                    &|i, r| {
                        done(i, r);
                        bar.inc(1)
                    },
                )
            });
            bar.finish_and_clear();
            runs
        })?,
    };
    sink.finish()?;
    let head = Head {
        source: &source,
        seed,
        refine,
        prior: prior_name,
        trained_here,
        shard: (!sink.shard.is_all()).then_some((sink.shard, n)),
    };
    let outputs = Outputs {
        format: run.format,
        csv: args.csv.as_deref(),
        scenario_csv: args.scenario_csv.as_deref(),
    };
    report(
        spec,
        &diagnoser,
        &head,
        &runs,
        limits.as_ref(),
        start.elapsed().as_secs_f64(),
        &outputs,
    )?;
    Ok(ExitCode::SUCCESS)
}

/// The command a results file of sampled scenarios names.
pub(crate) const SCENARIOS: &str = "evaluate --scenarios";
