//! `gdmi experiment aba|frozen|hidden`: the seed's experiments, one command each.

use crate::cli::{
    AbaArgs, ExperimentArgs, ExperimentCommand, Format, FrozenArgs, HiddenArgs, JamAngleArg,
};
use crate::experiment_plot::{grouped_bars, Bar};
use crate::output::{emit, write_atomic};
use anyhow::{bail, Context};
use gdmi_core::experiment::{
    aba, frozen, hidden_sweep, AbaGoals, ExperimentSettings, Fault, FreezeAt, JamAngle, LegSummary,
    RateRule, SweepCell, LEG_NAMES,
};
use gdmi_core::{rng, Method};
use gdmi_spec::{PlantBinding, Spec};
use serde_json::{json, Value};
use std::process::ExitCode;

pub fn run(command: ExperimentCommand) -> anyhow::Result<ExitCode> {
    match command {
        ExperimentCommand::Aba(args) => run_aba(args),
        ExperimentCommand::Frozen(args) => run_frozen(args),
        ExperimentCommand::Hidden(args) => run_hidden(args),
    }
}

/// What every experiment has once its flags are checked.
struct Setup {
    spec: Spec,
    method: Box<dyn Method>,
    settings: ExperimentSettings,
    pool: rayon::ThreadPool,
}

fn setup(c: &ExperimentArgs) -> anyhow::Result<Result<Setup, ExitCode>> {
    let spec = match crate::load_spec(&c.spec) {
        Ok(s) => s,
        Err(code) => return Ok(Err(code)),
    };
    let method = learning_method(&spec, &c.method)?;
    let settings = ExperimentSettings {
        trials: c.trials,
        seed: c.seed.unwrap_or(spec.seed),
        max_calls: c.max_calls.unwrap_or(spec.max_calls),
        stall_window: c.stall_window,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(c.jobs.unwrap_or(0))
        .build()
        .context("cannot start the worker threads")?;
    Ok(Ok(Setup {
        spec,
        method,
        settings,
        pool,
    }))
}

/// The experiments are about methods that learn as they go, from the spec's network.
fn learning_method(spec: &Spec, name: &str) -> anyhow::Result<Box<dyn Method>> {
    let base = name.split('[').next().unwrap_or(name).trim();
    if !matches!(base, "gdmi" | "gdmi-paper") {
        bail!(
            "--method {name}: the experiments run the methods that learn as they go, \
             gdmi-paper or gdmi (optionally with overrides)"
        );
    }
    spec.method_named(name).map_err(anyhow::Error::msg)
}

fn write_plot(c: &ExperimentArgs, svg: impl FnOnce() -> String) -> anyhow::Result<()> {
    match &c.plot {
        Some(path) => write_atomic(path, svg().as_bytes()),
        None => Ok(()),
    }
}

fn print_json(v: &Value) -> anyhow::Result<()> {
    emit(&format!("{}\n", serde_json::to_string_pretty(v)?))
}

/// A goal as `x 1.2, y 1.1`.
fn goal_text(spec: &Spec, goal: &[f64]) -> String {
    spec.problem
        .goal
        .iter()
        .zip(goal)
        .map(|(g, v)| format!("{} {v:.3}", g.component.name))
        .collect::<Vec<_>>()
        .join(", ")
}

fn goal_json(spec: &Spec, goal: &[f64]) -> Value {
    let mut m = serde_json::Map::new();
    for (g, v) in spec.problem.goal.iter().zip(goal) {
        m.insert(g.component.name.clone(), json!(v));
    }
    Value::Object(m)
}

/// One text row of a leg summary (the header is [`SUMMARY_HEADER`]).
fn summary_row(s: &LegSummary) -> String {
    format!(
        "{:>6.1} % {:>8.1} {:>8.1} {:>7.0} {:>9.3}   {:>3} ({}/{}/{}) {:>6} {:>7}   {}",
        100.0 * s.success_rate,
        s.mean_calls,
        s.std_calls,
        s.median_calls,
        s.first_error.median,
        s.cut_off,
        s.limit_cycles,
        s.spirals,
        s.plant_failures,
        s.jolted,
        s.stalled,
        if s.spiral_calls.median.is_nan() {
            "-".to_string()
        } else {
            format!("{:.0}/{:.0}", s.spiral_calls.median, s.spiral_calls.max)
        }
    )
}

const SUMMARY_HEADER: &str =
    " reached     mean      std  median 1st error   cut off (cycle/spiral/failed) jolted stalled   spiral calls median/max";

fn cut_note(s: &LegSummary) -> Option<String> {
    (s.cut_off > 0).then(|| format!("{} cut off", s.cut_off))
}

fn run_aba(args: AbaArgs) -> anyhow::Result<ExitCode> {
    let c = &args.common;
    let Setup {
        spec,
        method,
        settings,
        pool,
    } = match setup(c)? {
        Ok(s) => s,
        Err(code) => return Ok(code),
    };
    let goals = if args.random_goals {
        let g = spec
            .sampler
            .sample(
                &spec.problem,
                2 * settings.trials,
                &mut rng::stream(settings.seed, u64::MAX),
            )
            .context("the plant failed while sampling goals")?;
        AbaGoals::PerTrial(g.chunks(2).map(|p| (p[0].clone(), p[1].clone())).collect())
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
    let bar = crate::progress::bar(args.hidden.len() * settings.trials, "trials");
    let report = pool.install(|| {
        aba(
            &spec.problem,
            method.as_ref(),
            &args.hidden,
            &goals,
            &settings,
            &|| bar.inc(1),
        )
    });
    bar.finish_and_clear();
    let goals_json = match &goals {
        AbaGoals::Fixed { a, b } => {
            json!({"kind": "fixed", "A": goal_json(&spec, a), "B": goal_json(&spec, b)})
        }
        AbaGoals::PerTrial(_) => json!({"kind": "random", "sample": format!("{:?}", spec.sampler)}),
    };
    write_plot(c, || {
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
                    .map(|l| Bar {
                        mean: l.summary.mean_calls,
                        std: l.summary.std_calls,
                        note: cut_note(&l.summary),
                    })
                    .collect()
            })
            .collect();
        grouped_bars(
            &format!(
                "{}: A, B, then A again — {} ({} trials per width)",
                spec.name, c.method, settings.trials
            ),
            "plant calls to reach the goal (mean ± std)",
            &groups,
            &series,
            &bars,
            &format!(
                "Reached legs only; legs cut off at {} calls are counted above the bars. Seed {}.",
                settings.max_calls, settings.seed
            ),
        )
    })?;
    match c.format {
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
                    goal_text(&spec, a),
                    goal_text(&spec, b)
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

/// The action component `--joint` names: by name, or by position counting from 1.
fn joint_index(spec: &Spec, joint: &str) -> anyhow::Result<usize> {
    let components = spec.problem.actions.components();
    let names: Vec<&str> = components.iter().map(|c| c.name.as_str()).collect();
    if let Some(i) = names.iter().position(|n| *n == joint) {
        return Ok(i);
    }
    match joint.parse::<usize>() {
        Ok(k) if (1..=names.len()).contains(&k) => Ok(k - 1),
        Ok(k) => bail!(
            "--joint {k}: the arm has joints 1 to {} ({})",
            names.len(),
            names.join(", ")
        ),
        Err(_) => bail!(
            "--joint {joint}: no action component is called so; expected one of {} or 1 to {}",
            names.join(", "),
            names.len()
        ),
    }
}

fn run_frozen(args: FrozenArgs) -> anyhow::Result<ExitCode> {
    let c = &args.common;
    let Setup {
        spec,
        method,
        settings,
        pool,
    } = match setup(c)? {
        Ok(s) => s,
        Err(code) => return Ok(code),
    };
    #[allow(unreachable_patterns)] // other plant kinds have no joints
    let arm = match &spec.plant {
        PlantBinding::Arm(arm) => arm,
        _ => bail!(
            "{}: `gdmi experiment frozen` freezes a joint of an arm; this spec's plant is {}",
            spec.path.display(),
            spec.problem.plant.describe()
        ),
    };
    let k = joint_index(&spec, &args.joint)?;
    let name = spec.problem.actions.components()[k].name.clone();
    if arm.frozen[k].is_some() {
        bail!(
            "--joint {}: joint {name} is already frozen by the spec (plant.frozen)",
            args.joint
        );
    }
    if arm.runtime_freeze.is_some() {
        bail!(
            "{}: the spec freezes a joint itself (plant.freeze); the experiment freezes its own, remove it",
            spec.path.display()
        );
    }
    let at = args.at_call.map_or(FreezeAt::Halfway, FreezeAt::Call);
    let names: Vec<&str> = spec
        .problem
        .goal
        .iter()
        .map(|g| g.component.name.as_str())
        .collect();
    let tolerance = spec
        .problem
        .goal
        .iter()
        .map(|g| g.tolerance)
        .fold(f64::INFINITY, f64::min);
    let reach = |goal: &[f64], angle: f64| {
        arm.reaches_with_jammed(k, angle, [goal[0], goal[1]], tolerance)
            .unwrap_or(true)
    };
    let angle = match args.jam_angle {
        JamAngleArg::Reaching => JamAngle::Reaching,
        JamAngleArg::Current => {
            if names != ["x", "y"] || arm.reaches_with_jammed(k, 0.0, [0.0, 0.0], 0.0).is_none() {
                bail!(
                    "{}: with --jam-angle current the experiment must tell which goals a jam \
                     leaves reachable, which it can for goals x, y of an arm whose joints all \
                     turn the full circle; use --jam-angle reaching",
                    spec.path.display()
                );
            }
            JamAngle::WhereItIs
        }
    };
    let fault = Fault {
        component: k,
        at,
        angle,
        reachable: Some(&reach),
    };
    let bar = crate::progress::bar(settings.trials, "trials");
    let report = pool
        .install(|| {
            frozen(&spec.problem, method.as_ref(), &fault, &settings, &|| {
                bar.inc(1)
            })
        })
        .context("the plant failed while drawing the goals")?;
    bar.finish_and_clear();
    let at_text = match at {
        FreezeAt::Call(c) => format!("after call {c}"),
        FreezeAt::Halfway => "halfway through each control run".to_string(),
    } + match angle {
        JamAngle::WhereItIs => " where it is",
        JamAngle::Reaching => " at a reaching angle",
    };
    let counted = settings.trials - report.unreachable;
    write_plot(c, || {
        let bar = |s: &LegSummary| Bar {
            mean: s.mean_calls,
            std: s.std_calls,
            note: Some(format!("{:.1} % reached", 100.0 * s.success_rate)),
        };
        // The trials the jam struck, apart, when it missed some.
        let mut groups = vec![format!("goals still reachable ({counted})")];
        let mut bars = vec![vec![bar(&report.control), bar(&report.frozen)]];
        if report.affected < counted {
            groups.push(format!("jam struck ({} trials)", report.affected));
            bars.push(vec![
                bar(&report.affected_control),
                bar(&report.affected_frozen),
            ]);
        }
        grouped_bars(
            &format!(
                "{}: joint {name} jams {at_text} — {} ({} goals)",
                spec.name, c.method, settings.trials
            ),
            "plant calls to reach the goal (mean ± std)",
            &groups,
            &["control (no fault)".to_string(), format!("{name} jammed")],
            &bars,
            &format!(
                "{} of {} goals left out of reach by the jam; reached runs only, cap {} calls. Seed {}.",
                report.unreachable, settings.trials, settings.max_calls, settings.seed
            ),
        )
    })?;
    match c.format {
        Format::Json => print_json(&json!({
            "experiment": "frozen",
            "spec": spec.name,
            "method": c.method,
            "trials": settings.trials,
            "seed": settings.seed,
            "max_calls": settings.max_calls,
            "stall_window": settings.stall_window,
            "joint": name,
            "at_call": match at { FreezeAt::Call(c) => json!(c), FreezeAt::Halfway => json!("halfway") },
            "jam_angle": match angle { JamAngle::WhereItIs => "current", JamAngle::Reaching => "reaching" },
            "unreachable": report.unreachable,
            "control": report.control,
            "frozen": report.frozen,
            "affected": report.affected,
            "affected_control": report.affected_control,
            "affected_frozen": report.affected_frozen,
            "extra_calls": {
                "mean": crate::solve::number(report.extra_calls_mean),
                "std": crate::solve::number(report.extra_calls_std),
            },
        }))?,
        Format::Text => {
            let mut out = format!(
                "{} — joint {name} jams {at_text}, method {}, {} goals, seed {}, cap {} calls\n",
                spec.name, c.method, settings.trials, settings.seed, settings.max_calls
            );
            out += &format!(
                "{} of them out of reach once the joint jammed, left out below\n",
                report.unreachable
            );
            out += &format!("runs              {SUMMARY_HEADER}\n");
            for (label, s) in [
                ("control", &report.control),
                ("jammed", &report.frozen),
                ("struck: control", &report.affected_control),
                ("struck: jammed", &report.affected_frozen),
            ] {
                out += &format!("{label:<17} {}\n", summary_row(s));
            }
            out += &format!(
                "the jam struck before the goal on {} of {counted} trials; extra calls it cost where both reached: {:.1} ± {:.1}\n",
                report.affected, report.extra_calls_mean, report.extra_calls_std
            );
            emit(&out)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The method's learning rate (its override, else the spec's or the method's default),
/// and its name with the rate replaced by `rate`.
fn rate_variants(spec: &Spec, name: &str) -> anyhow::Result<(f64, impl Fn(f64) -> String)> {
    let (base, inner) = match name.split_once('[') {
        Some((b, rest)) => (b.trim().to_string(), rest.trim_end_matches(']').to_string()),
        None => (name.trim().to_string(), String::new()),
    };
    let mut rate = if base == "gdmi-paper" {
        spec.paper.learning_rate
    } else {
        gdmi_core::GdmiSettings::default().learning_rate
    };
    let mut others = vec![];
    for kv in inner.split(';').filter(|kv| !kv.trim().is_empty()) {
        match kv.split_once('=') {
            Some((k, v)) if k.trim() == "learning_rate" => {
                rate = v.trim().parse().context("learning_rate override")?;
            }
            _ => others.push(kv.trim().to_string()),
        }
    }
    let variant = move |r: f64| {
        let mut kv = others.clone();
        kv.push(format!("learning_rate={r}"));
        format!("{base}[{}]", kv.join(";"))
    };
    Ok((rate, variant))
}

fn run_hidden(args: HiddenArgs) -> anyhow::Result<ExitCode> {
    let c = &args.common;
    let Setup {
        spec,
        settings,
        pool,
        ..
    } = match setup(c)? {
        Ok(s) => s,
        Err(code) => return Ok(code),
    };
    let (rate, variant) = rate_variants(&spec, &c.method)?;
    let reference = spec.problem.learner.hidden.first().copied().unwrap_or(30);
    let mut cells = vec![];
    for rule in [RateRule::Fixed, RateRule::Scaled] {
        for &h in &args.hidden {
            let lr = match rule {
                RateRule::Fixed => rate,
                RateRule::Scaled => rate * reference as f64 / h as f64,
            };
            cells.push(SweepCell {
                hidden: h,
                rule,
                learning_rate: lr,
                method: learning_method(&spec, &variant(lr))?,
            });
        }
    }
    let goals = spec
        .sampler
        .sample(
            &spec.problem,
            settings.trials,
            &mut rng::stream(settings.seed, u64::MAX),
        )
        .context("the plant failed while sampling goals")?;
    let bar = crate::progress::bar(cells.len() * settings.trials, "trials");
    let report =
        pool.install(|| hidden_sweep(&spec.problem, &cells, &goals, &settings, &|| bar.inc(1)));
    bar.finish_and_clear();
    write_plot(c, || {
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
                        Bar {
                            mean: s.mean_calls,
                            std: s.std_calls,
                            note: Some(format!("{:.1} %", 100.0 * s.success_rate)),
                        }
                    })
                    .collect()
            })
            .collect();
        grouped_bars(
            &format!(
                "{}: plant calls against hidden units — {} ({} goals)",
                spec.name, c.method, settings.trials
            ),
            "plant calls to reach the goal (mean ± std)",
            &groups,
            &series,
            &bars,
            &format!(
                "Reached goals only; the % above a bar is its success rate (cap {} calls). Seed {}.",
                settings.max_calls, settings.seed
            ),
        )
    })?;
    match c.format {
        Format::Json => print_json(&json!({
            "experiment": "hidden",
            "spec": spec.name,
            "method": c.method,
            "trials": settings.trials,
            "seed": settings.seed,
            "max_calls": settings.max_calls,
            "stall_window": settings.stall_window,
            "learning_rate": rate,
            "reference_hidden": reference,
            "cells": report.cells,
        }))?,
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
