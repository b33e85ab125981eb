//! A diagnosis evaluation's report: its text or JSON (with the detection limits and the
//! figures by band of a threshold prior) and its CSV files.

use crate::cli::Format;
use crate::output::{csv_field, emit, write_atomic};
use crate::solve::number;
use crate::traces::Source;
use gdmi_diagnosis::threshold::DetectionLimits;
use gdmi_diagnosis::{by_band, scenario_records, summarise, BandMetrics};
use serde_json::{json, Map};

/// What a diagnosis evaluation's report says besides its figures.
pub(crate) struct Head<'a> {
    pub source: &'a Source<'a>,
    pub seed: u64,
    pub refine: usize,
    /// `mix`, `threshold` or `traces`.
    pub prior: &'a str,
    /// Plant calls spent training the diagnoser here (0: a model's).
    pub trained_here: usize,
    /// A shard's report: the shard, and the whole run's number of scenarios.
    pub shard: Option<(crate::shard::Shard, usize)>,
}

/// Where a report goes.
pub(crate) struct Outputs<'a> {
    pub format: Format,
    pub csv: Option<&'a std::path::Path>,
    pub scenario_csv: Option<&'a std::path::Path>,
}

/// Prints a diagnosis evaluation's report and writes its CSV files: `gdmi evaluate
/// --scenarios`'s (or `--traces`'), and `gdmi merge`'s of a sharded one.
pub(crate) fn report(
    spec: &gdmi_spec::Spec,
    diagnoser: &gdmi_diagnosis::Diagnoser,
    head: &Head,
    runs: &[gdmi_diagnosis::ScenarioRun],
    limits: Option<&DetectionLimits>,
    wall: f64,
    outputs: &Outputs,
) -> anyhow::Result<()> {
    let d = crate::resolve::diagnosis_part(spec)?;
    let (source, seed, refine, trained_here) =
        (head.source, head.seed, head.refine, head.trained_here);
    let causes = spec.problem.actions.components();
    let m = summarise(&spec.problem, diagnoser, runs);
    let bands = limits.map(|l| by_band(&spec.problem, diagnoser, runs, l));
    if let Some(path) = outputs.scenario_csv {
        let records = scenario_records(causes, runs);
        write_atomic(path, crate::csv::to_csv(&records)?.as_bytes())?;
    }
    if let Some(path) = outputs.csv {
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
    match outputs.format {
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
            let mut out = json!({
                "spec": spec.name,
                "prior": head.prior,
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
                "true_log_weight_mean": number(m.true_log_weight_mean),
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
            if let Source::Traces(dir) = &source {
                out["traces"] = json!(dir.display().to_string());
            }
            if let Some((shard, of)) = head.shard {
                out["shard"] =
                    json!({"index": shard.index, "count": shard.count, "of_scenarios": of});
            }
            if let (Some(l), Some(b)) = (limits, &bands) {
                let mut sides = Map::new();
                for (c, [down, up]) in causes.iter().zip(&l.sides) {
                    sides.insert(c.name.clone(), json!({"down": down, "up": up}));
                }
                out["detection_limits"] = json!({
                    "fraction_of_range_end": sides,
                    "noncentrality": l.lambda,
                    "plant_calls": l.plant_calls,
                });
                out["bands"] = serde_json::to_value(b)?;
            }
            emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))?;
        }
        Format::Text => {
            let pct = |x: f64| format!("{:.1} %", 100.0 * x);
            let what = match &source {
                Source::Sampled(_) => format!("{} fault scenarios", m.scenarios),
                Source::Traces(dir) => {
                    format!("{} measured traces of {}", m.scenarios, dir.display())
                }
            };
            let mut t = format!(
                "{} — {what} (healthy/single/double/triple {}/{}/{}/{}), seed {seed}, refinement {refine} calls\n",
                spec.name, m.by_fault_count[0], m.by_fault_count[1], m.by_fault_count[2], m.by_fault_count[3]
            );
            if let Some((shard, of)) = head.shard {
                t += &format!(
                    "shard                 {shard}: the scenarios i of {of} with i mod {} = {} (gdmi merge reports the whole run)\n",
                    shard.count, shard.index
                );
            }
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
                "true fault's weight   {:.3} on average, mean log {:.3} (the log score: higher is better, 0 at best)\n",
                m.true_weight_mean, m.true_log_weight_mean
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
            if let (Some(l), Some(b)) = (limits, &bands) {
                t += &threshold_text(causes, l, b);
            }
            t += &format!("wall time             {wall:.2} s\n");
            emit(&t)?;
        }
    }
    Ok(())
}

/// The detection limits and the figures by band, as text.
fn threshold_text(
    causes: &[gdmi_core::Component],
    l: &DetectionLimits,
    bands: &[BandMetrics],
) -> String {
    let pct = |x: f64| {
        if x.is_nan() {
            "—".to_string()
        } else {
            format!("{:.1} %", 100.0 * x)
        }
    };
    let limit = |x: Option<f64>| x.map_or("none".to_string(), |x| format!("{:.3} %", 100.0 * x));
    let mut t = format!(
        "prior                 threshold: sizes log-uniform from each cause's detection limit (measured in {} plant calls, apart from the diagnoses')\n",
        l.plant_calls
    );
    t += "detection limits      (% of the way from healthy to the range's end, toward lo / hi)\n";
    for (c, [down, up]) in causes.iter().zip(&l.sides) {
        t += &format!("  {:<20}{} / {}\n", c.name, limit(*down), limit(*up));
    }
    t += "band (smallest fault / its limit)  scenarios  detected  top-1 single  top-3 double  true-set weight  calibration error  phantoms  confidently wrong\n";
    for b in bands {
        t += &format!(
            "  {:<33}{:<11}{:<10}{:<14}{:<14}{:<17}{:<19}{:<10}{}\n",
            b.band,
            b.scenarios,
            pct(b.detection_rate),
            pct(b.top1_single_group),
            pct(b.top3_double_group),
            if b.true_weight_mean.is_nan() {
                "—".into()
            } else {
                format!("{:.3}", b.true_weight_mean)
            },
            if b.calibration_error.is_nan() {
                "—".into()
            } else {
                format!("{:.3}", b.calibration_error)
            },
            pct(b.phantom_rate),
            pct(b.confident_wrong_rate),
        );
    }
    t
}

#[cfg(test)]
mod tests {
    use gdmi_diagnosis::{CauseValues, ScenarioRecord};

    /// The columns of `--scenario-csv` and their number format: a change here is a
    /// change of the file users read.
    #[test]
    fn scenario_csv_keeps_its_columns_and_number_format() {
        let diagnosed = ScenarioRecord {
            scenario: 0,
            faults: "leak1+clog,x".into(),
            detected: Some(true),
            top: Some("leak1".into()),
            top_weight: Some(0.75),
            top_residual: Some(f64::NAN),
            true_weight: Some(1.0),
            plant_calls: Some(12),
            latency_ms: Some(0.125),
            error_pct: Some(1e-7),
            causes: CauseValues(vec![
                ("leak1".into(), 0.5, Some(0.25)),
                ("clog,x".into(), -2.0, None),
            ]),
        };
        let failed = ScenarioRecord {
            scenario: 1,
            faults: String::new(),
            detected: None,
            top: None,
            top_weight: None,
            top_residual: None,
            true_weight: None,
            plant_calls: None,
            latency_ms: None,
            error_pct: None,
            causes: CauseValues(vec![
                ("leak1".into(), 0.0, None),
                ("clog,x".into(), 3.5, None),
            ]),
        };
        let csv = crate::csv::to_csv(&[diagnosed, failed]).unwrap();
        assert_eq!(
            csv,
            "scenario,faults,detected,top,top_weight,top_residual,true_weight,plant_calls,\
             latency_ms,error_pct,leak1,leak1_top,\"clog,x\",\"clog,x_top\"\n\
             0,\"leak1+clog,x\",true,leak1,0.75,,1,12,0.125,0.0000001,0.5,0.25,-2,\n\
             1,,,,,,,,,,0,,3.5,\n"
        );
    }
}
