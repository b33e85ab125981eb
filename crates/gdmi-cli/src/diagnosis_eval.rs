//! `gdmi evaluate SPEC --scenarios N` on a diagnosis spec: sampled fault scenarios,
//! noisy symptoms, and how well the diagnoser does on them.

use crate::cli::{EvaluateArgs, Format};
use crate::output::{csv_field, csv_number, emit, write_atomic};
use crate::solve::number;
use anyhow::Context;
use gdmi_diagnosis::metrics::{top_error, true_set_weight};
use gdmi_diagnosis::{run_scenarios, summarise, ScenarioRun};
use gdmi_spec::Spec;
use serde_json::{json, Map};
use std::process::ExitCode;
use std::time::Instant;

pub fn run(spec: &Spec, args: &EvaluateArgs, n: usize) -> anyhow::Result<ExitCode> {
    let d = crate::diagnose::part(spec)?;
    if args.method.is_some() || args.max_calls.is_some() || args.goals.is_some() {
        anyhow::bail!(
            "--method, --max-calls and --goals are for goals; with --scenarios use --refine-calls"
        );
    }
    let seed = args.seed.unwrap_or(spec.seed);
    let refine = args.refine_calls.unwrap_or(d.refine_calls);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    let start = Instant::now();
    let (diagnoser, trained_here) =
        pool.install(|| crate::diagnose::diagnoser(spec, args.model.as_deref(), seed))?;
    let bar = crate::progress::bar(n, "scenarios");
    let runs =
        pool.install(|| run_scenarios(&spec.problem, &diagnoser, n, seed, refine, &|| bar.inc(1)));
    bar.finish_and_clear();
    let m = summarise(&spec.problem, &diagnoser, &runs);
    if let Some(path) = &args.scenario_csv {
        write_atomic(path, scenario_rows(spec, &runs).as_bytes())?;
    }
    let wall = start.elapsed().as_secs_f64();
    if let Some(path) = &args.csv {
        let c = &m.confusion;
        let mut csv = String::from("true\\top");
        for l in &c.labels {
            csv += &format!(",{}", csv_field(l));
        }
        csv += "\n";
        for (label, row) in c.labels.iter().zip(&c.counts) {
            csv += &csv_field(label);
            for k in row {
                csv += &format!(",{k}");
            }
            csv += "\n";
        }
        write_atomic(path, csv.as_bytes())?;
    }
    match args.format {
        Format::Json => {
            let mut rmse = Map::new();
            for (name, v) in &m.rmse_pct {
                rmse.insert(name.clone(), number(*v));
            }
            rmse.insert("overall".into(), number(m.rmse_pct_overall));
            let by_count: Vec<_> = m
                .rmse_pct_by_fault_count
                .iter()
                .map(|v| number(*v))
                .collect();
            let out = json!({
                "spec": spec.name,
                "scenarios": m.scenarios,
                "seed": seed,
                "by_fault_count": m.by_fault_count,
                "refine_calls": refine,
                "noise": d.noise.std,
                "detection_rate": number(m.detection_rate),
                "false_alarm_rate": number(m.false_alarm_rate),
                "top1_single": number(m.top1_single),
                "top1_single_group": number(m.top1_single_group),
                "top3_double": number(m.top3_double),
                "top3_double_group": number(m.top3_double_group),
                "true_weight_mean": number(m.true_weight_mean),
                "rmse_pct": rmse,
                "rmse_pct_by_fault_count": by_count,
                "rmse_pct_ambiguity_groups_as_groups": {
                    "overall": number(m.rmse_pct_grouped_overall),
                    "by_fault_count": m.rmse_pct_grouped_by_fault_count.iter().map(|v| number(*v)).collect::<Vec<_>>(),
                },
                "training_calls": m.training_calls,
                "trained_here": trained_here > 0,
                "plant_calls_per_diagnosis": {
                    "median": number(m.plant_calls_per_diagnosis.median),
                    "p99": number(m.plant_calls_per_diagnosis.p99),
                },
                "latency_ms": {"p50": number(m.latency_ms.p50), "p99": number(m.latency_ms.p99)},
                "plant_failures": m.plant_failures,
                "ambiguity_groups": m.ambiguity_groups,
                "confusion": {"labels": m.confusion.labels, "counts": m.confusion.counts},
                "wall_seconds": wall,
            });
            emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
        }
        Format::Text => {
            let pct = |x: f64| format!("{:.1} %", 100.0 * x);
            let mut t = format!(
                "{} — {} fault scenarios (healthy/single/double/triple {}/{}/{}/{}), seed {seed}, refinement {refine} calls\n",
                spec.name, m.scenarios, m.by_fault_count[0], m.by_fault_count[1], m.by_fault_count[2], m.by_fault_count[3]
            );
            t += &format!("detection rate        {}\n", pct(m.detection_rate));
            t += &format!("false-alarm rate      {}\n", pct(m.false_alarm_rate));
            t += &format!(
                "single faults top-1   {} ({} within ambiguity groups)\n",
                pct(m.top1_single),
                pct(m.top1_single_group)
            );
            t += &format!(
                "double faults top-3   {} ({} within ambiguity groups)\n",
                pct(m.top3_double),
                pct(m.top3_double_group)
            );
            t += &format!(
                "true fault's weight   {:.3} on average\n",
                m.true_weight_mean
            );
            let r = &m.rmse_pct_by_fault_count;
            t += &format!(
                "magnitude RMSE        {:.2} % of range overall (0/1/2/3 faults: {:.2}/{:.2}/{:.2}/{:.2} %)\n",
                m.rmse_pct_overall, r[0], r[1], r[2], r[3]
            );
            for (name, v) in &m.rmse_pct {
                t += &format!("  {name:<20}{v:.2} %\n");
            }
            let g = &m.rmse_pct_grouped_by_fault_count;
            t += &format!(
                "  groups as groups    {:.2} % (0/1/2/3 faults: {:.2}/{:.2}/{:.2}/{:.2} %; ambiguity groups scored by their observable combination)\n",
                m.rmse_pct_grouped_overall, g[0], g[1], g[2], g[3]
            );
            t += &format!(
                "ambiguity groups      {}\n",
                if m.ambiguity_groups.is_empty() {
                    "none".to_string()
                } else {
                    m.ambiguity_groups
                        .iter()
                        .map(|g| format!("{{{}}}", g.join(", ")))
                        .collect::<Vec<_>>()
                        .join(" ")
                }
            );
            t += &format!(
                "training              {} plant calls{}\n",
                m.training_calls,
                if trained_here > 0 {
                    " (trained here)"
                } else {
                    " (the model's)"
                }
            );
            t += &format!(
                "plant calls/diagnosis median {:.0}, p99 {:.0}\n",
                m.plant_calls_per_diagnosis.median, m.plant_calls_per_diagnosis.p99
            );
            t += &format!(
                "latency               p50 {:.4} ms, p99 {:.4} ms\n",
                m.latency_ms.p50, m.latency_ms.p99
            );
            if m.plant_failures > 0 {
                t += &format!("plant failures        {}\n", m.plant_failures);
            }
            t += &format!("wall time             {wall:.2} s\n");
            emit(&t)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// One CSV row per scenario: its index (the seed's stream), the true fault set and the
/// top candidate's (cause names joined by `+`, empty for healthy), whether a fault was
/// detected, the top candidate's weight and χ² residual, the weight the diagnosis gives
/// the true fault set, the plant calls and wall time of the diagnosis, the scenario's
/// magnitude error (RMSE over the causes, % of range), then each cause's true value and
/// the top candidate's (physical units). A scenario whose symptoms could not be
/// simulated has its diagnosis fields empty.
fn scenario_rows(spec: &Spec, runs: &[ScenarioRun]) -> String {
    let causes = spec.problem.actions.components();
    let names = |set: &[usize]| {
        set.iter()
            .map(|&i| causes[i].name.as_str())
            .collect::<Vec<_>>()
            .join("+")
    };
    let mut csv = String::from(
        "scenario,faults,detected,top,top_weight,top_residual,true_weight,plant_calls,latency_ms,error_pct",
    );
    for c in causes {
        csv += &format!(
            ",{},{}",
            csv_field(&c.name),
            csv_field(&format!("{}_top", c.name))
        );
    }
    csv += "\n";
    for (i, (s, run)) in runs.iter().enumerate() {
        csv += &format!("{i},{}", csv_field(&names(&s.faulty)));
        let top = run.as_ref().and_then(|(d, _)| d.candidates.first());
        match run {
            Some((d, ms)) => {
                let true_weight = true_set_weight(s, d);
                let error = top_error(causes, s, d).map_or(f64::NAN, |e| {
                    let sq: f64 = e.iter().map(|e| e * e).sum();
                    100.0 * (sq / causes.len() as f64).sqrt()
                });
                csv += &format!(
                    ",{},{},{},{},{},{},{},{}",
                    d.detected,
                    csv_field(&top.map_or(String::new(), |t| names(&t.faulty))),
                    csv_number(top.map_or(f64::NAN, |t| t.weight)),
                    csv_number(top.map_or(f64::NAN, |t| t.residual)),
                    csv_number(true_weight),
                    d.plant_calls,
                    csv_number(*ms),
                    csv_number(error),
                );
            }
            None => csv += ",,,,,,,,",
        }
        for (k, v) in s.causes.iter().enumerate() {
            csv += &format!(
                ",{},{}",
                csv_number(*v),
                csv_number(top.map_or(f64::NAN, |t| t.causes[k]))
            );
        }
        csv += "\n";
    }
    csv
}
