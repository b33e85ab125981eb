//! `gdmi evaluate`: many random reachable goals, each from a fresh learner, in parallel.

use crate::cli::{EvaluateArgs, Format};
use crate::output::fixed;
use crate::resolve::{Overrides, RunArgs};
use crate::shard::{Header, Shard, Sink};
use crate::solve::number;
use gdmi_core::{evaluate_items, rng, EvaluationSummary};
use serde_json::json;
use std::process::ExitCode;
use std::time::Instant;

/// The worker pool and the random goals of the seed that `evaluate` and `compare` solve:
/// drawn from their own stream of the seed, apart from the per-goal streams, so every
/// method of a comparison gets the same ones.
pub(crate) fn pool_and_goals(run: &RunArgs) -> anyhow::Result<(rayon::ThreadPool, Vec<Vec<f64>>)> {
    let pool = run.pool(run.goals)?;
    let spec = &run.spec;
    let goals = spec
        .sampler
        .sample(
            &spec.problem,
            run.goals,
            &mut rng::stream(run.seed, u64::MAX),
        )
        .map_err(|e| match e {
            gdmi_core::sampler::SampleError::Plant(e) => {
                anyhow::Error::new(e).context("the plant failed while sampling goals")
            }
            e => anyhow::Error::new(e).context("cannot sample goals"),
        })?;
    let failed = gdmi_core::status::failed_draws();
    if failed > 0 {
        eprintln!(
            "warning: the plant failed on {failed} of the random actions drawn for goals; each was drawn again"
        );
    }
    Ok((pool, goals))
}

pub fn run(args: EvaluateArgs) -> anyhow::Result<ExitCode> {
    let overrides = Overrides {
        max_calls: args.cap.max_calls,
        goals: args.batch.goals,
        refine_calls: args.refine_calls,
        jobs: args.batch.jobs.jobs,
    };
    let run = RunArgs::resolve(&args.spec, &args.batch.run, overrides)?;
    if let Some(n) = args.scenarios {
        return crate::diagnosis_eval::run(&run, &args, crate::traces::Source::Sampled(n));
    }
    if let Some(dir) = &args.traces {
        return crate::diagnosis_eval::run(&run, &args, crate::traces::Source::Traces(dir));
    }
    let (spec, n, seed, max_calls) = (&run.spec, run.goals, run.seed, run.max_calls);
    let chosen = crate::choose_method(spec, &args.method, &args.start, seed)?;
    let (method_name, method) = (chosen.name.clone(), chosen.method.as_ref());
    let (pool, goals) = pool_and_goals(&run)?;
    let sink = Sink::open(&args.shards, |shard| {
        let model = match &args.start.model {
            Some(m) => json!(crate::shard::file_hash(m)?),
            None => serde_json::Value::Null,
        };
        Header::new(
            "evaluate",
            spec,
            vec![method_name.clone()],
            json!({
                "goals": n,
                "seed": seed,
                "max_calls": max_calls,
                "training_calls": args.start.training_calls,
                "sets": args.method.sets,
                "model": model,
            }),
            shard,
        )
    })?;
    sink.training(&method_name, chosen.training)?;
    let start = Instant::now();
    let solving = Goals {
        spec,
        method,
        goals: &goals,
        seed,
        max_calls,
        start: chosen.start.as_deref(),
    };
    let results = sink.items(&method_name, n, |items, done| {
        let bar = crate::progress::bar(items.len(), "goals");
        let results = solving.solve(&pool, items, done, &bar);
        bar.finish_and_clear();
        results
    })?;
    sink.finish()?;
    let head = Head {
        method: &method_name,
        seed,
        max_calls,
        training: chosen.training,
        shard: (!sink.shard.is_all()).then_some((sink.shard, n)),
    };
    report(
        spec,
        &head,
        &results,
        start.elapsed().as_secs_f64(),
        run.format,
        args.csv.as_deref(),
    )?;
    Ok(ExitCode::SUCCESS)
}

/// One method's goals of a run, as `evaluate` and `compare` solve them.
pub(crate) struct Goals<'a> {
    pub spec: &'a gdmi_spec::Spec,
    pub method: &'a dyn gdmi_core::Method,
    pub goals: &'a [Vec<f64>],
    pub seed: u64,
    pub max_calls: usize,
    /// The learner every goal starts from (a model's or a training's), else fresh.
    pub start: Option<&'a [f64]>,
}

impl Goals<'_> {
    /// The goals `items` solved in parallel on `pool`, each told to `done` and counted
    /// on `bar` as it finishes.
    pub fn solve(
        &self,
        pool: &rayon::ThreadPool,
        items: &[usize],
        done: &(dyn Fn(usize, &gdmi_core::GoalResult) + Sync),
        bar: &indicatif::ProgressBar,
    ) -> Vec<gdmi_core::GoalResult> {
        pool.install(|| {
            evaluate_items(
                &self.spec.problem,
                self.method,
                self.goals,
                items,
                self.seed,
                self.max_calls,
                self.start,
                &|i, r| {
                    done(i, r);
                    bar.inc(1)
                },
            )
        })
    }
}

/// What an evaluation's report says besides its results.
pub(crate) struct Head<'a> {
    pub method: &'a str,
    pub seed: u64,
    pub max_calls: usize,
    pub training: Option<gdmi_core::TrainingReport>,
    /// A shard's report: the shard, and the whole run's number of goals.
    pub shard: Option<(Shard, usize)>,
}

/// Prints an evaluation's report (and writes its `--csv`): `gdmi evaluate`'s, and
/// `gdmi merge`'s of a sharded one.
pub(crate) fn report(
    spec: &gdmi_spec::Spec,
    head: &Head,
    results: &[gdmi_core::GoalResult],
    wall: f64,
    format: Format,
    csv: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    let (method_name, seed, max_calls) = (head.method, head.seed, head.max_calls);
    let training_calls = head.training.map_or(0, |t| t.plant_calls);
    if let Some(path) = csv {
        let rows = [(method_name, results)];
        crate::output::write_atomic(path, crate::compare::goals_csv(spec, &rows).as_bytes())?;
    }
    let s = EvaluationSummary::of(results);
    let sides = arm_sides(spec, results);
    match format {
        Format::Json => {
            let mut out = json!({
                "method": method_name,
                "goals": s.goals,
                "seed": seed,
                "max_calls": max_calls,
                "training_calls": training_calls,
                "training": head.training,
                "success_rate": s.success_rate,
                "plant_calls": {
                    "median": number(s.plant_calls.median),
                    "p90": number(s.plant_calls.p90),
                    "max": number(s.plant_calls.max),
                    "mean": number(s.plant_calls.mean),
                },
                "error": {"median": number(s.error.median), "p90": number(s.error.p90)},
                "extras": s.extras_mean.iter().map(|(k, v)| (k.to_string(), json!({"mean": v}))).collect::<serde_json::Map<_, _>>(),
                "plant_failures": s.plant_failures,
                "reached_within": within(results),
                "wall_seconds": wall,
                "results": results.iter().map(|r| crate::solve::result_json(spec, r)).collect::<Vec<_>>(),
            });
            if let Some((shard, of)) = head.shard {
                out["shard"] = json!({"index": shard.index, "count": shard.count, "of_goals": of});
            }
            if let Some(sides) = &sides {
                let side = |r: &EvaluationSummary| {
                    json!({
                        "goals": r.goals,
                        "success_rate": r.success_rate,
                        "plant_calls": {"median": number(r.plant_calls.median), "p90": number(r.plant_calls.p90)},
                    })
                };
                out["sides"] = json!({"front": side(&sides.0), "behind": side(&sides.1)});
            }
            println!("{}", serde_json::to_string_pretty(&out)?);
        }
        Format::Text => {
            println!(
                "{} — method {method_name}, {} goals, seed {seed}, cap {max_calls} calls",
                spec.name, s.goals
            );
            if let Some((shard, of)) = head.shard {
                println!(
                    "shard           {shard}: the goals i of {of} with i mod {} = {} \
                     (gdmi merge reports the whole run)",
                    shard.count, shard.index
                );
            }
            println!("success rate    {:.1} %", 100.0 * s.success_rate);
            println!(
                "plant calls     median {}, p90 {}, max {}, mean {}",
                fixed(s.plant_calls.median, 0),
                fixed(s.plant_calls.p90, 0),
                fixed(s.plant_calls.max, 0),
                fixed(s.plant_calls.mean, 1)
            );
            let unit = crate::goal_error::unit_suffix(spec);
            println!(
                "error           median {}{unit}, p90 {}{unit}",
                fixed(s.error.median, 5),
                fixed(s.error.p90, 5)
            );
            if !s.extras_mean.is_empty() {
                let extras: Vec<String> = s
                    .extras_mean
                    .iter()
                    .map(|(k, v)| format!("{v:.2} {}", k.replace('_', " ")))
                    .collect();
                println!("per goal        {} on average", extras.join(", "));
            }
            if let Some((front, behind)) = &sides {
                for (name, r) in [("front", front), ("behind", behind)] {
                    println!(
                        "{name:<16}{} goals, {} % reached, median {} calls",
                        r.goals,
                        fixed(100.0 * r.success_rate, 1),
                        fixed(r.plant_calls.median, 0)
                    );
                }
                if let Some(base) = base_x(spec) {
                    println!(
                        "                (front: goals with x ≥ {base}, at or right of the base; behind: x < {base}, \
                         where the first joint's range wraps)"
                    );
                }
            }
            if training_calls > 0 {
                println!("training        {training_calls} plant calls, before the goals");
            }
            if s.plant_failures > 0 {
                let goals = if s.plant_failures == 1 {
                    "goal"
                } else {
                    "goals"
                };
                println!("plant failures  {} {goals}", s.plant_failures);
                for (reason, n) in failure_reasons(results).iter().take(5) {
                    println!("  {n} × {reason}");
                }
            }
            println!("wall time       {wall:.2} s");
            println!("{}", crate::goal_error::note(spec));
        }
    }
    Ok(())
}

/// The x of an arm's base.
fn base_x(spec: &gdmi_spec::Spec) -> Option<f64> {
    // Only an arm has a base: a test of one kind, not a dispatch over kinds.
    let gdmi_spec::PlantBinding::Arm(arm) = &spec.plant else {
        return None;
    };
    Some(arm.base[0])
}

/// For an arm reaching x, y: the goals in front of the base (x at or right of it) and
/// behind it, where the first joint's range wraps and continuous inverses struggle.
fn arm_sides(
    spec: &gdmi_spec::Spec,
    results: &[gdmi_core::GoalResult],
) -> Option<(EvaluationSummary, EvaluationSummary)> {
    let base = base_x(spec)?;
    let ix = spec
        .problem
        .goal
        .iter()
        .position(|g| g.component.name == "x")?;
    let (front, behind): (Vec<_>, Vec<_>) =
        results.iter().cloned().partition(|r| r.goal[ix] >= base);
    Some((
        EvaluationSummary::of(&front),
        EvaluationSummary::of(&behind),
    ))
}

/// The fraction of goals reached within 1, 3, 10, 25 and 50 plant calls.
fn within(results: &[gdmi_core::GoalResult]) -> serde_json::Value {
    let n = results.len().max(1) as f64;
    let mut m = serde_json::Map::new();
    for k in [1usize, 3, 10, 25, 50] {
        let hit = results
            .iter()
            .filter(|r| r.reached() && r.plant_calls <= k)
            .count();
        m.insert(k.to_string(), json!(hit as f64 / n));
    }
    serde_json::Value::Object(m)
}

/// The distinct reasons of the goals the plant failed, most frequent first, each as its
/// first line.
fn failure_reasons(results: &[gdmi_core::GoalResult]) -> Vec<(String, usize)> {
    let mut reasons: Vec<(String, usize)> = vec![];
    for r in results {
        if let gdmi_core::GoalOutcome::PlantFailed { message } = &r.outcome {
            let first = message.lines().next().unwrap_or_default().to_string();
            match reasons.iter_mut().find(|(m, _)| *m == first) {
                Some((_, n)) => *n += 1,
                None => reasons.push((first, 1)),
            }
        }
    }
    reasons.sort_by_key(|r| std::cmp::Reverse(r.1));
    reasons
}
