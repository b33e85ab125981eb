//! `gdmi experiment aba`: A, B, then A again, one network per trial.

use super::plot::Bar;
use super::{cut_note, goal_json, goal_text, print_json, summary_row, Setup, SUMMARY_HEADER};
use crate::cli::{AbaArgs, Format};
use crate::output::emit;
use anyhow::{bail, Context};
use gdmi_core::experiment::{aba, AbaGoals, LEG_NAMES};
use serde_json::json;
use std::process::ExitCode;

pub fn run(args: AbaArgs, s: Setup) -> anyhow::Result<ExitCode> {
    let c = &args.common;
    let (spec, settings) = (&s.spec, &s.settings);
    let goals = if args.random_goals {
        AbaGoals::random(&spec.sampler, &spec.problem, settings)
            .context("the plant failed while sampling goals")?
    } else {
        if spec.goals.len() < 2 {
            bail!(
                "{}: A→B→A takes A and B from the spec's first two `goals:`, and it has {}; \
                 add them or pass --random-goals",
                spec.path.display(),
                spec.goals.len()
            );
        }
        AbaGoals::Fixed {
            a: spec.goals[0].clone(),
            b: spec.goals[1].clone(),
        }
    };
    let total = args.hidden.len() * settings.trials;
    let report = s.run_trials(c, "aba", total, |done, jobs| {
        Ok(aba(
            &spec.problem,
            s.method.as_ref(),
            &args.hidden,
            &goals,
            settings,
            done,
            jobs,
        ))
    })?;
    let goals_json = match &goals {
        AbaGoals::Fixed { a, b } => {
            json!({"kind": "fixed", "A": goal_json(spec, a), "B": goal_json(spec, b)})
        }
        AbaGoals::PerTrial(_) => {
            json!({"kind": "random", "sample": serde_json::to_value(&spec.sampler)?})
        }
    };
    let caption = format!(
        "Reached legs only; legs cut off at {} calls are counted above the bars.",
        settings.max_calls
    );
    s.plot_calls(
        c,
        ("A, B, then A again", "trials per width"),
        &caption,
        || {
            let groups: Vec<String> = report
                .hidden
                .iter()
                .map(|h| format!("{} hidden units", h.hidden))
                .collect();
            let series: Vec<String> = LEG_NAMES.iter().map(|s| s.to_string()).collect();
            let bars: Vec<Vec<Bar>> = report
                .hidden
                .iter()
                .map(|h| {
                    h.legs
                        .iter()
                        .map(|l| Bar::calls(&l.summary, cut_note(&l.summary)))
                        .collect()
                })
                .collect();
            (groups, series, bars)
        },
    )?;
    match c.run.format {
        Format::Json => {
            let hidden = serde_json::to_value(&report.hidden)?;
            print_json(&json!({
                "method": c.method,
                "trials": settings.trials,
                "hidden": hidden,
                "experiment": "aba",
                "spec": spec.name,
                "seed": settings.seed,
                "max_calls": settings.max_calls,
                "stall_window": settings.stall_window,
                "goals": goals_json,
            }))?;
        }
        Format::Text => {
            let mut out = format!(
                "{} — A→B→A, method {}, {} trials per width, seed {}, cap {} calls per leg\n",
                spec.name, c.method, settings.trials, settings.seed, settings.max_calls
            );
            if let AbaGoals::Fixed { a, b } = &goals {
                out += &format!(
                    "A = ({}), B = ({})\n",
                    goal_text(spec, a),
                    goal_text(spec, b)
                );
            } else {
                out += "A and B drawn anew for every trial\n";
            }
            out += &format!("hidden  leg      {SUMMARY_HEADER}\n");
            for h in &report.hidden {
                for l in &h.legs {
                    out += &format!(
                        "{:>6}  {:<8} {}\n",
                        h.hidden,
                        l.leg,
                        summary_row(&l.summary)
                    );
                }
            }
            emit(&out)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
