//! `gdmi simulate`: the training scenarios of `gdmi train`, simulated (a shard at a time)
//! into a file; and reading such files back as `gdmi train --dataset`.

use crate::cli::{Format, SimulateArgs};
use crate::output::emit;
use crate::resolve::{Overrides, RunArgs};
use crate::shard::{Header, Item, Sink};
use anyhow::bail;
use gdmi_diagnosis::{simulate_training, SimulatedScenario};
use gdmi_spec::Spec;
use serde_json::{json, Value};
use std::process::ExitCode;
use std::time::Instant;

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
    let run = RunArgs::resolve(&args.job.spec, &args.job.run, overrides)?;
    let (spec, seed) = (&run.spec, run.seed);
    let d = run.diagnosis()?;
    let settings = d
        .settings
        .within_budget(args.job.calls, spec.problem.action_dim())?;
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
            simulate_run(n, seed, args.job.calls),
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
pub(super) fn read_dataset(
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
