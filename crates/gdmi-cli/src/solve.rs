//! `gdmi solve`: the spec's goals (or the given ones), in order, with a trace of every
//! plant call and an optional plot of the arm's learning sequence.

use crate::cli::{Format, SolveArgs};
use crate::goal_error;
use crate::output::{csv_field, csv_number, write_atomic};
use crate::resolve::{Overrides, RunArgs};
use anyhow::Context;
use gdmi_core::evaluate::solve_sequence;
use gdmi_core::{GoalOutcome, GoalResult, Trace};
use gdmi_spec::Spec;
use serde_json::{json, Map, Value};
use std::process::ExitCode;

pub fn run(args: SolveArgs) -> anyhow::Result<ExitCode> {
    let overrides = Overrides {
        max_calls: args.cap.max_calls,
        ..Overrides::default()
    };
    let run = RunArgs::resolve(&args.spec, &args.run, overrides)?;
    let goals = run.solve_goals(&args.goals)?;
    let (spec, seed, max_calls) = (&run.spec, run.seed, run.max_calls);
    let chosen = crate::choose_method(spec, &args.method, &args.start, seed)?;
    let (method_name, method) = (chosen.name.clone(), chosen.method.as_ref());
    let mut traces = vec![Trace::default(); goals.len()];
    let results = solve_sequence(
        &spec.problem,
        method,
        &goals,
        seed,
        max_calls,
        args.keep_weights,
        chosen.start.as_deref(),
        &mut traces,
    );

    if let Some(path) = &args.trace {
        write_atomic(path, trace_csv(spec, &traces).as_bytes())?;
    }
    if let Some(path) = &args.plot {
        let svg = crate::plot::arm_sequence(spec, &traces)
            .with_context(|| format!("cannot draw {}", path.display()))?;
        write_atomic(path, svg.as_bytes())?;
    }
    match run.format {
        Format::Json => {
            let out = json!({
                "method": method_name,
                "seed": seed,
                "training_calls": chosen.training_calls(),
                "results": results.iter().map(|r| result_json(spec, r)).collect::<Vec<_>>(),
            });
            println!("{}", serde_json::to_string_pretty(&out)?);
        }
        Format::Text => print_text(spec, &method_name, seed, &results),
    }
    Ok(if results.iter().all(GoalResult::reached) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn goal_names(spec: &Spec) -> Vec<String> {
    spec.problem
        .goal
        .iter()
        .map(|g| g.component.name.clone())
        .collect()
}

fn action_names(spec: &Spec) -> Vec<String> {
    spec.problem
        .actions
        .components()
        .iter()
        .map(|c| c.name.clone())
        .collect()
}

/// Named values as a JSON object, in the spec's order.
pub fn named(names: &[String], values: &[f64]) -> Value {
    let mut m = Map::new();
    for (n, v) in names.iter().zip(values) {
        m.insert(n.clone(), number(*v));
    }
    Value::Object(m)
}

/// A number for JSON; NaN and infinities become null.
pub fn number(x: f64) -> Value {
    serde_json::Number::from_f64(x)
        .map(Value::Number)
        .unwrap_or(Value::Null)
}

pub(crate) fn result_json(spec: &Spec, r: &GoalResult) -> Value {
    let (goal_n, action_n) = (goal_names(spec), action_names(spec));
    let mut v = json!({
        "goal": named(&goal_n, &r.goal),
        "reached": r.reached(),
        "plant_calls": r.plant_calls,
        "error": number(r.error),
        "action": named(&action_n, &r.action),
        "outcome": named(&goal_n, &r.reached_outcome),
        "extras": r.extras,
        "status": status(&r.outcome),
    });
    if let GoalOutcome::PlantFailed { message } | GoalOutcome::ProjectionFailed { message } =
        &r.outcome
    {
        v["message"] = Value::String(message.clone());
    }
    v
}

fn status(o: &GoalOutcome) -> &'static str {
    match o {
        GoalOutcome::Reached => "reached",
        GoalOutcome::Exhausted => "exhausted",
        GoalOutcome::PlantFailed { .. } => "plant_failed",
        GoalOutcome::ProjectionFailed { .. } => "projection_failed",
        GoalOutcome::Interrupted => "interrupted",
    }
}

fn fmt_named(names: &[String], values: &[f64], units: &[String]) -> String {
    names
        .iter()
        .zip(values)
        .zip(units)
        .map(|((n, v), u)| {
            if u.is_empty() {
                format!("{n}={v:.4}")
            } else {
                format!("{n}={v:.4} {u}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn print_text(spec: &Spec, method: &str, seed: u64, results: &[GoalResult]) {
    let (goal_n, action_n) = (goal_names(spec), action_names(spec));
    let goal_u: Vec<String> = spec
        .problem
        .goal
        .iter()
        .map(|g| g.component.unit.clone())
        .collect();
    let action_u: Vec<String> = spec
        .problem
        .actions
        .components()
        .iter()
        .map(|c| c.unit.clone())
        .collect();
    let unit = goal_error::unit_suffix(spec);
    println!("{} — method {method}, seed {seed}", spec.name);
    for (i, r) in results.iter().enumerate() {
        let how = match &r.outcome {
            GoalOutcome::Reached => format!("reached in {} plant calls", r.plant_calls),
            GoalOutcome::Exhausted => format!("NOT reached after {} plant calls", r.plant_calls),
            GoalOutcome::PlantFailed { message } => {
                format!("plant failed at call {}: {message}", r.plant_calls)
            }
            GoalOutcome::ProjectionFailed { message } => {
                format!("stopped after {} plant calls: {message}", r.plant_calls)
            }
            GoalOutcome::Interrupted => {
                format!("interrupted after {} plant calls", r.plant_calls)
            }
        };
        println!(
            "goal {}: {} — {how}",
            i + 1,
            fmt_named(&goal_n, &r.goal, &goal_u)
        );
        if !r.action.is_empty() && r.action.iter().all(|a| a.is_finite()) {
            println!("  action   {}", fmt_named(&action_n, &r.action, &action_u));
            println!(
                "  outcome  {}",
                fmt_named(&goal_n, &r.reached_outcome, &goal_u)
            );
        }
        let extras: Vec<String> = r
            .extras
            .0
            .iter()
            .map(|(k, v)| format!(", {v} {}", k.replace('_', " ")))
            .collect();
        println!(
            "  error {}{unit}{}",
            crate::output::fixed(r.error, 5),
            extras.concat()
        );
    }
    let reached = results.iter().filter(|r| r.reached()).count();
    println!("{reached} of {} goals reached", results.len());
    println!("{}", goal_error::note(spec));
}

/// One row per plant call: `call,kind,error`, then every goal, action and outcome
/// component by name, then why the call failed and what the plant printed during it.
fn trace_csv(spec: &Spec, traces: &[Trace]) -> String {
    let (goal_n, action_n) = (goal_names(spec), action_names(spec));
    let mut header = vec!["call".to_string(), "kind".into(), "error".into()];
    header.extend(goal_n.iter().map(|n| csv_field(&format!("goal.{n}"))));
    header.extend(action_n.iter().map(|n| csv_field(&format!("action.{n}"))));
    header.extend(goal_n.iter().map(|n| csv_field(&format!("outcome.{n}"))));
    header.extend(["failure".into(), "log".into()]);
    let mut out = header.join(",");
    out.push('\n');
    for row in traces.iter().flat_map(|t| &t.rows) {
        let mut cells = vec![
            row.call.to_string(),
            row.kind.as_str().to_string(),
            csv_number(row.error),
        ];
        cells.extend(row.goal.iter().map(|&v| csv_number(v)));
        cells.extend(row.action.iter().map(|&v| csv_number(v)));
        match &row.outcome {
            Some(o) => cells.extend(o.iter().map(|&v| csv_number(v))),
            None => cells.extend(goal_n.iter().map(|_| String::new())),
        }
        for text in [&row.failure, &row.log] {
            cells.push(text.as_deref().map(csv_field).unwrap_or_default());
        }
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}
