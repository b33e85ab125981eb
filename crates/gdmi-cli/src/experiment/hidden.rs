//! `gdmi experiment hidden`: success and plant calls against hidden units.

use super::plot::Bar;
use super::{learning_settings, print_report, summary_row, Setup, SUMMARY_HEADER};
use crate::cli::{Format, HiddenArgs};
use crate::output::emit;
use anyhow::Context;
use gdmi_core::experiment::{hidden_sweep, RateRule, SweepCell};
use serde_json::json;
use std::process::ExitCode;

pub fn run(args: HiddenArgs, s: Setup) -> anyhow::Result<ExitCode> {
    let c = &args.common;
    let (spec, settings) = (&s.spec, &s.settings);
    let chosen = learning_settings(spec, &c.method, &c.sets)?;
    let rate = chosen.learning_rate().unwrap_or(f64::NAN);
    let variant = |lr: f64| -> anyhow::Result<Box<dyn gdmi_core::Method>> {
        let mut m = chosen.clone();
        m.set_value("learning_rate", serde_json::json!(lr))
            .map_err(anyhow::Error::msg)?;
        Ok(m.build(&spec.sampler))
    };
    let reference = spec.problem.learner.hidden.first().copied().unwrap_or(30);
    let mut cells = vec![];
    for rule in [RateRule::Fixed, RateRule::Scaled] {
        for &h in &args.hidden {
            let lr = rule.learning_rate(rate, reference, h);
            cells.push(SweepCell {
                hidden: h,
                rule,
                learning_rate: lr,
                method: variant(lr)?,
            });
        }
    }
    let goals = spec
        .sampler
        .sample(&spec.problem, settings.trials, &mut settings.goal_rng())
        .context("the plant failed while sampling goals")?;
    let total = cells.len() * settings.trials;
    let report = s.run_trials(c, "hidden", total, |done, jobs| {
        Ok(hidden_sweep(
            &spec.problem,
            &cells,
            &goals,
            settings,
            done,
            jobs,
        ))
    })?;
    let caption = format!(
        "Reached goals only; the % above a bar is its success rate (cap {} calls).",
        settings.max_calls
    );
    let what = ("plant calls against hidden units", "goals");
    s.plot_calls(c, what, &caption, || {
        let groups: Vec<String> = args.hidden.iter().map(|h| format!("{h} hidden")).collect();
        let series = vec![
            format!("fixed rate {rate}"),
            format!("rate × {reference}/width"),
        ];
        let n = args.hidden.len();
        let bars: Vec<Vec<Bar>> = (0..n)
            .map(|i| {
                [i, n + i]
                    .iter()
                    .map(|&j| {
                        let s = &report.cells[j].summary;
                        Bar::calls(s, Some(format!("{:.1} %", 100.0 * s.success_rate)))
                    })
                    .collect()
            })
            .collect();
        (groups, series, bars)
    })?;
    match c.run.format {
        Format::Json => print_report(
            "hidden",
            spec,
            c,
            settings,
            json!({
                "learning_rate": rate,
                "reference_hidden": reference,
                "cells": report.cells,
            }),
        )?,
        Format::Text => {
            let mut out = format!(
                "{} — hidden units, method {}, {} random goals, seed {}, cap {} calls; scaled rate = {rate} × {reference}/width\n",
                spec.name, c.method, settings.trials, settings.seed, settings.max_calls
            );
            out += &format!("hidden  rate   lr       {SUMMARY_HEADER}\n");
            for row in &report.cells {
                let rule = match row.rate {
                    RateRule::Fixed => "fixed",
                    RateRule::Scaled => "scaled",
                };
                out += &format!(
                    "{:>6}  {rule:<7}{:<8.4} {}\n",
                    row.hidden,
                    row.learning_rate,
                    summary_row(&row.summary)
                );
            }
            emit(&out)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
