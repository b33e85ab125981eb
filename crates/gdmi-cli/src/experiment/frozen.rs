//! `gdmi experiment frozen`: a joint of an arm jams mid-run, beside a control run.

use super::plot::Bar;
use super::{print_report, summary_row, Setup, SUMMARY_HEADER};
use crate::cli::{Format, FrozenArgs, JamAngleArg};
use crate::output::{emit, fixed};
use anyhow::{bail, Context};
use gdmi_core::experiment::{frozen, Fault, FreezeAt, JamAngle, LegSummary};
use gdmi_spec::{PlantBinding, Spec};
use serde_json::json;
use std::process::ExitCode;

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

pub fn run(args: FrozenArgs, s: Setup) -> anyhow::Result<ExitCode> {
    let c = &args.common;
    let (spec, settings) = (&s.spec, &s.settings);
    // Only an arm has joints to freeze: a test of one kind, not a dispatch over kinds.
    let PlantBinding::Arm(arm) = &spec.plant else {
        bail!(
            "{}: `gdmi experiment frozen` freezes a joint of an arm; this spec's plant is {}",
            spec.path.display(),
            spec.problem.plant.describe()
        );
    };
    let k = joint_index(spec, &args.joint)?;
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
    if !spec.problem.projector.constraints().is_empty() {
        bail!(
            "{}: the spec constrains its actions (`constraints:`); a jammed joint holds its \
             angle whatever the projector makes feasible, so the plant would see actions that \
             break the rows, and the reachability test ignores them; `experiment frozen` takes \
             specs without constraints",
            spec.path.display()
        );
    }
    let at = args.at_call.map_or(FreezeAt::Halfway, FreezeAt::Call);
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
            let goal = spec.problem.goal.iter().map(|g| g.component.name.as_str());
            if !goal.eq(["x", "y"]) || !arm.judges_jams_of(k) {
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
    let report = s.run_trials(c, "frozen", settings.trials, |done, jobs| {
        frozen(
            &spec.problem,
            s.method.as_ref(),
            &fault,
            settings,
            done,
            jobs,
        )
        .context("the plant failed while drawing the goals")
    })?;
    let at_text = match at {
        FreezeAt::Call(c) => format!("after call {c}"),
        FreezeAt::Halfway => "halfway through each control run".to_string(),
    } + match angle {
        JamAngle::WhereItIs => " where it is",
        JamAngle::Reaching => " at a reaching angle",
    };
    let counted = settings.trials - report.unreachable;
    let caption = format!(
        "{} of {} goals left out of reach by the jam; reached runs only, cap {} calls.",
        report.unreachable, settings.trials, settings.max_calls
    );
    let what = format!("joint {name} jams {at_text}");
    s.plot_calls(c, (&what, "goals"), &caption, || {
        let bar = |s: &LegSummary| {
            Bar::calls(s, Some(format!("{:.1} % reached", 100.0 * s.success_rate)))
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
        let series = vec!["control (no fault)".to_string(), format!("{name} jammed")];
        (groups, series, bars)
    })?;
    match c.run.format {
        Format::Json => print_report(
            "frozen",
            spec,
            c,
            settings,
            json!({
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
            }),
        )?,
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
                "the jam struck before the goal on {} of {counted} trials; extra calls it cost where both reached: {} ± {}\n",
                report.affected,
                fixed(report.extra_calls_mean, 1),
                fixed(report.extra_calls_std, 1)
            );
            emit(&out)?;
        }
    }
    Ok(ExitCode::SUCCESS)
}
