//! `gdmi evaluate`: many random reachable goals, each from a fresh learner, in parallel.

use crate::cli::{EvaluateArgs, Format};
use crate::solve::number;
use anyhow::{bail, Context};
use gdmi_core::{evaluate, rng, EvaluationSummary};
use serde_json::json;
use std::process::ExitCode;
use std::time::Instant;

/// The worker pool (`jobs` threads, default one per core) and the `n` random goals of
/// `seed` that `evaluate` and `compare` solve: drawn from their own stream of the seed,
/// apart from the per-goal streams, so every method of a comparison gets the same ones.
pub(crate) fn pool_and_goals(
    spec: &gdmi_spec::Spec,
    jobs: Option<usize>,
    n: usize,
    seed: u64,
) -> anyhow::Result<(rayon::ThreadPool, Vec<Vec<f64>>)> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let goals = spec
        .sampler
        .sample(&spec.problem, n, &mut rng::stream(seed, u64::MAX))
        .map_err(|e| match e {
            gdmi_core::sampler::SampleError::Plant(e) => {
                anyhow::Error::new(e).context("the plant failed while sampling goals")
            }
            e => anyhow::Error::new(e).context("cannot sample goals"),
        })?;
    Ok((pool, goals))
}

pub fn run(args: EvaluateArgs) -> anyhow::Result<ExitCode> {
    let spec = match crate::load_spec(&args.spec) {
        Ok(s) => s,
        Err(code) => return Ok(code),
    };
    if let Some(n) = args.scenarios {
        return crate::diagnosis_eval::run(&spec, &args, n);
    }
    if args.csv.is_some() || args.scenario_csv.is_some() || args.refine_calls.is_some() {
        bail!("--csv, --scenario-csv and --refine-calls go with --scenarios (diagnosis specs)");
    }

    let n = args.goals.unwrap_or(spec.evaluation_goals);
    let seed = args.seed.unwrap_or(spec.seed);
    let chosen = crate::choose_method(
        &spec,
        args.method.as_deref(),
        &args.sets,
        args.model.as_deref(),
        seed,
        args.training_calls,
    )?;
    let (method_name, method) = (chosen.name.clone(), chosen.method.as_ref());
    let max_calls = args.max_calls.unwrap_or(spec.max_calls);
    if n == 0 || max_calls == 0 {
        bail!("--goals and --max-calls must be at least 1");
    }
    let (pool, goals) = pool_and_goals(&spec, args.jobs, n, seed)?;
    let bar = crate::progress::bar(n, "goals");
    let start = Instant::now();
    let results = pool.install(|| {
        evaluate(
            &spec.problem,
            method,
            &goals,
            seed,
            max_calls,
            chosen.start.as_deref(),
            &|| bar.inc(1),
        )
    });
    let wall = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let s = EvaluationSummary::of(&results);
    let sides = arm_sides(&spec, &results);
    match args.format {
        Format::Json => {
            let mut out = json!({
                "method": method_name,
                "goals": s.goals,
                "seed": seed,
                "max_calls": max_calls,
                "training_calls": chosen.training_calls(),
                "training": chosen.training,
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
                "reached_within": within(&results),
                "wall_seconds": wall,
            });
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
            println!("success rate    {:.1} %", 100.0 * s.success_rate);
            println!(
                "plant calls     median {:.0}, p90 {:.0}, max {:.0}, mean {:.1}",
                s.plant_calls.median, s.plant_calls.p90, s.plant_calls.max, s.plant_calls.mean
            );
            println!(
                "error           median {:.5}, p90 {:.5}",
                s.error.median, s.error.p90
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
                        "{name:<16}{} goals, {:.1} % reached, median {:.0} calls",
                        r.goals,
                        100.0 * r.success_rate,
                        r.plant_calls.median
                    );
                }
            }
            if chosen.training_calls() > 0 {
                println!(
                    "training        {} plant calls, before the goals",
                    chosen.training_calls()
                );
            }
            if s.plant_failures > 0 {
                println!("plant failures  {}", s.plant_failures);
            }
            println!("wall time       {wall:.2} s");
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// For an arm reaching x, y: the goals in front of the base (x at or right of it) and
/// behind it, where the first joint's range wraps and continuous inverses struggle.
fn arm_sides(
    spec: &gdmi_spec::Spec,
    results: &[gdmi_core::GoalResult],
) -> Option<(EvaluationSummary, EvaluationSummary)> {
    let arm = match &spec.plant {
        gdmi_spec::PlantBinding::Arm(arm) => arm,
        _ => return None,
    };
    let ix = spec
        .problem
        .goal
        .iter()
        .position(|g| g.component.name == "x")?;
    let (front, behind): (Vec<_>, Vec<_>) = results
        .iter()
        .cloned()
        .partition(|r| r.goal[ix] >= arm.base[0]);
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
