//! `gdmi compare`: several methods on the same random goals, each trained once (when it
//! has a training phase), with plant calls counted identically.

use crate::cli::{CompareArgs, Format};
use crate::output::{csv_field, csv_number, fixed, write_atomic};
use crate::resolve::{Overrides, RunArgs};
use crate::shard::{Header, Shard, Sink};
use crate::solve::number;
use anyhow::{bail, Context};
use gdmi_core::compare::train_method;
use gdmi_core::{Distribution, GoalResult, Method};
use gdmi_spec::Spec;
use serde_json::{json, Value};
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

/// One method's row of the comparison.
pub struct Row {
    pub method: String,
    pub training_calls: usize,
    /// The training phase's report (`None` without one).
    pub training: Option<gdmi_core::TrainingReport>,
    pub results: Vec<GoalResult>,
    pub wall_seconds: f64,
}

impl Row {
    pub fn success_rate(&self) -> f64 {
        let reached = self.results.iter().filter(|r| r.reached()).count();
        reached as f64 / self.results.len().max(1) as f64
    }

    pub fn plant_calls(&self) -> Distribution {
        Distribution::of(self.results.iter().map(|r| r.plant_calls as f64))
    }

    pub fn error(&self) -> Distribution {
        Distribution::of(self.results.iter().map(|r| r.error))
    }
}

pub fn run(args: CompareArgs) -> anyhow::Result<ExitCode> {
    let overrides = Overrides {
        max_calls: args.cap.max_calls,
        goals: args.batch.goals,
        jobs: args.batch.jobs.jobs,
        ..Overrides::default()
    };
    let run = RunArgs::resolve(&args.spec, &args.batch.run, overrides)?;
    let (spec, n, seed, max_calls) = (&run.spec, run.goals, run.seed, run.max_calls);
    crate::resolve::training_budget(spec, args.training_calls, "--training-calls")?;
    let mut methods: Vec<Box<dyn Method>> = Vec::new();
    for (i, name) in args.methods.iter().enumerate() {
        if args.methods[..i].contains(name) {
            bail!("--methods names `{name}` twice");
        }
        methods.push(spec.method_named(name).map_err(anyhow::Error::msg)?);
    }
    if methods.is_empty() {
        bail!("--methods: name at least one method");
    }
    // The same goals as `gdmi evaluate` with this seed, for every method.
    let (pool, goals) = crate::evaluate::pool_and_goals(&run)?;
    let sink = Sink::open(&args.shards, |shard| {
        Header::new(
            "compare",
            spec,
            args.methods.clone(),
            json!({
                "goals": n,
                "seed": seed,
                "max_calls": max_calls,
                "training_calls": args.training_calls,
            }),
            shard,
        )
    })?;
    let todo = sink.shard.items(n).len();
    let bar = crate::progress::bar(todo * methods.len(), "goal runs");
    let mut rows = Vec::with_capacity(methods.len());
    for (method, name) in methods.iter_mut().zip(&args.methods) {
        let start = Instant::now();
        let (training, trained) = pool
            .install(|| train_method(&spec.problem, method.as_mut(), seed, args.training_calls))
            .with_context(|| format!("{name}: cannot build the plant"))?;
        sink.training(name, training)?;
        let run = crate::evaluate::Goals {
            spec,
            method: method.as_ref(),
            goals: &goals,
            seed,
            max_calls,
            start: trained.as_deref(),
        };
        let results = sink.items(name, n, |items, done| {
            bar.inc((todo - items.len()) as u64);
            run.solve(&pool, items, done, &bar)
        })?;
        rows.push(Row {
            // As the user named it, overrides included (`gdmi[replay_steps=0]`).
            method: name.clone(),
            training_calls: training.map_or(0, |t| t.plant_calls),
            training,
            results,
            wall_seconds: start.elapsed().as_secs_f64(),
        });
    }
    bar.finish_and_clear();
    sink.finish()?;
    let shard = (!sink.shard.is_all()).then_some(sink.shard);
    report(
        spec,
        &Head {
            goals: todo,
            seed,
            max_calls,
            shard,
        },
        &rows,
        run.format,
        args.csv.as_deref(),
        args.plot.as_deref(),
    )?;
    Ok(ExitCode::SUCCESS)
}

/// What a comparison's report says besides its rows.
pub(crate) struct Head {
    /// The goals of the run (of the shard, for a shard's report).
    pub goals: usize,
    pub seed: u64,
    pub max_calls: usize,
    /// A shard's report: which shard.
    pub shard: Option<Shard>,
}

/// Prints a comparison's report and writes its `--csv` and `--plot`: `gdmi compare`'s,
/// and `gdmi merge`'s of a sharded one.
pub(crate) fn report(
    spec: &Spec,
    head: &Head,
    rows: &[Row],
    format: Format,
    csv: Option<&Path>,
    plot: Option<&Path>,
) -> anyhow::Result<()> {
    let (n, seed, max_calls) = (head.goals, head.seed, head.max_calls);
    if let Some(path) = csv {
        let by_method: Vec<(&str, &[GoalResult])> = rows
            .iter()
            .map(|r| (r.method.as_str(), r.results.as_slice()))
            .collect();
        write_atomic(path, goals_csv(spec, &by_method).as_bytes())?;
    }
    if let Some(path) = plot {
        let title = format!("{} — {n} goals, seed {seed}", spec.name);
        let svg = crate::success_plot::cumulative_success(&title, rows, max_calls);
        write_atomic(path, svg.as_bytes())?;
    }
    match format {
        Format::Json => {
            let mut out = json!({
                "goals": n,
                "seed": seed,
                "max_calls": max_calls,
                "methods": rows.iter().map(row_json).collect::<Vec<_>>(),
            });
            if let Some(shard) = head.shard {
                out["shard"] = json!({"index": shard.index, "count": shard.count});
            }
            println!("{}", serde_json::to_string_pretty(&out)?);
        }
        Format::Text => {
            print_table(spec, n, seed, max_calls, rows);
            if let Some(shard) = head.shard {
                println!(
                    "(shard {shard}: the goals i with i mod {} = {}; gdmi merge reports the whole run)",
                    shard.count, shard.index
                );
            }
        }
    }
    Ok(())
}

fn row_json(row: &Row) -> Value {
    let (calls, error) = (row.plant_calls(), row.error());
    json!({
        "method": row.method,
        "training_calls": row.training_calls,
        "training": row.training,
        "success_rate": row.success_rate(),
        "plant_calls": {
            "median": number(calls.median),
            "p90": number(calls.p90),
            "max": number(calls.max),
        },
        "error": {"median": number(error.median), "p90": number(error.p90)},
        "wall_seconds": row.wall_seconds,
    })
}

fn print_table(spec: &Spec, n: usize, seed: u64, max_calls: usize, rows: &[Row]) {
    println!(
        "{} — {n} goals, seed {seed}, cap {max_calls} plant calls per goal",
        spec.name
    );
    let error_head = match crate::goal_error::unit(spec) {
        Some(u) => format!("error p50 ({u})"),
        None => "error p50".to_string(),
    };
    let header = [
        "method",
        "training",
        "success",
        "calls p50",
        "p90",
        "max",
        &error_head,
        "p90",
        "wall s",
    ];
    let mut table: Vec<Vec<String>> = vec![header.iter().map(|h| h.to_string()).collect()];
    for row in rows {
        let (calls, error) = (row.plant_calls(), row.error());
        table.push(vec![
            row.method.clone(),
            row.training_calls.to_string(),
            format!("{} %", fixed(100.0 * row.success_rate(), 1)),
            fixed(calls.median, 0),
            fixed(calls.p90, 0),
            fixed(calls.max, 0),
            fixed(error.median, 4),
            fixed(error.p90, 4),
            fixed(row.wall_seconds, 2),
        ]);
    }
    let widths: Vec<usize> = (0..header.len())
        .map(|c| {
            table
                .iter()
                .map(|r| r[c].chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    for r in &table {
        let cells: Vec<String> = r
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(c, (cell, &w))| {
                if c == 0 {
                    format!("{cell:<w$}")
                } else {
                    format!("{cell:>w$}")
                }
            })
            .collect();
        println!("{}", cells.join("  ").trim_end());
    }
    println!("(plant calls are per goal; training calls are spent once per method)");
    println!("{}", crate::goal_error::note(spec));
}

/// One row per goal and method: the goal, whether it was reached, its calls and error
/// (`rows`: each method's name and its goals' results).
pub(crate) fn goals_csv(spec: &Spec, rows: &[(&str, &[GoalResult])]) -> String {
    let mut out = String::from("method,goal");
    for g in &spec.problem.goal {
        out.push(',');
        out.push_str(&csv_field(&g.component.name));
    }
    out.push_str(",reached,plant_calls,error\n");
    for (method, results) in rows {
        for (i, r) in results.iter().enumerate() {
            out.push_str(&csv_field(method));
            out.push_str(&format!(",{i}"));
            for v in &r.goal {
                out.push(',');
                out.push_str(&csv_number(*v));
            }
            out.push_str(&format!(
                ",{},{},{}\n",
                r.reached(),
                r.plant_calls,
                csv_number(r.error)
            ));
        }
    }
    out
}
