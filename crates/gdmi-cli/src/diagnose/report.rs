//! A diagnosis as the user reads it: JSON (causes by name, physical units) and text.

use crate::solve::number;
use gdmi_diagnosis::Diagnosis;
use gdmi_spec::Spec;
use serde_json::{json, Map, Value};

pub(super) fn cause_names(spec: &Spec) -> Vec<&str> {
    spec.problem
        .actions
        .components()
        .iter()
        .map(|c| c.name.as_str())
        .collect()
}

pub(super) fn render_groups(groups: &[Vec<&str>]) -> String {
    if groups.is_empty() {
        return "none".into();
    }
    groups
        .iter()
        .map(|g| format!("{{{}}}", g.join(", ")))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The JSON shape of a diagnosis (issue 6): causes by name, physical units.
pub(crate) fn diagnosis_json(spec: &Spec, d: &Diagnosis) -> Value {
    let names = cause_names(spec);
    let components = spec.problem.actions.components();
    let candidates: Vec<Value> = d
        .candidates
        .iter()
        .map(|c| {
            let mut causes = Map::new();
            for &i in &c.faulty {
                causes.insert(names[i].to_string(), json!(c.causes[i]));
            }
            json!({
                "causes": causes,
                "weight": c.weight,
                "residual": number(c.residual),
                "plant_calls": c.plant_calls,
                "predicted": c.predicted,
            })
        })
        .collect();
    let mut health = Map::new();
    let mut units = Map::new();
    for (i, c) in components.iter().enumerate() {
        health.insert(c.name.clone(), json!(d.health[i]));
        units.insert(c.name.clone(), json!(c.unit));
    }
    let groups: Vec<Vec<&str>> = d
        .ambiguity_groups
        .iter()
        .map(|g| g.iter().map(|&i| names[i]).collect())
        .collect();
    json!({
        "detected": d.detected,
        "statistic": d.statistic,
        "threshold": d.threshold,
        "fits": d.fits,
        "fit_threshold": d.fit_threshold,
        "candidates": candidates,
        "ambiguity_groups": groups,
        "health": health,
        "units": units,
        "plant_calls": d.plant_calls,
    })
}

pub(super) fn diagnosis_text(spec: &Spec, name: &str, d: &Diagnosis, ms: f64) -> String {
    let names = cause_names(spec);
    let components = spec.problem.actions.components();
    let mut t = format!(
        "{} — symptoms {name}: {} (χ² {:.1} against the healthy machine, threshold {:.1})\n",
        spec.name,
        if d.detected {
            "fault detected"
        } else {
            "no fault detected"
        },
        d.statistic,
        d.threshold
    );
    match (d.fits, d.fit_threshold, d.candidates.first()) {
        (Some(false), Some(limit), Some(top)) => {
            t += &format!(
                "NO CANDIDATE FITS: the best has χ² {:.1}, beyond {limit:.1} (the {} quantile for {} symptoms): the machine behaves as no declared fault makes it (another fault, another operating point, a sensor outside its noise); the ranking below is of misfits\n",
                top.residual,
                gdmi_diagnosis::diagnose::FIT_QUANTILE,
                spec.problem.goal.len(),
            );
        }
        (None, _, _) if d.detected => {
            t += "(not refined on the plant: whether a candidate fits is unknown; --refine-calls N checks it)\n";
        }
        _ => {}
    }
    t += "rank  weight  residual  calls  causes\n";
    for (k, c) in d.candidates.iter().enumerate() {
        let causes = if c.faulty.is_empty() {
            "healthy".to_string()
        } else {
            c.faulty
                .iter()
                .map(|&i| {
                    let unit = &components[i].unit;
                    format!(
                        "{} = {:.4}{}{}",
                        names[i],
                        c.causes[i],
                        if unit.is_empty() { "" } else { " " },
                        unit
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let residual = if c.residual.is_nan() {
            "-".to_string()
        } else if c.predicted {
            format!("~{:.1}", c.residual)
        } else {
            format!("{:.1}", c.residual)
        };
        t += &format!(
            "{:<5} {:<7.3} {:<9} {:<6} {causes}\n",
            k + 1,
            c.weight,
            residual,
            c.plant_calls
        );
    }
    if d.candidates.iter().any(|c| c.predicted) {
        t += "(~: not simulated; a fault set screened from the best fit, its magnitudes and residual \
              predicted from the screening's linearisation)\n";
    }
    let groups: Vec<Vec<&str>> = d
        .ambiguity_groups
        .iter()
        .map(|g| g.iter().map(|&i| names[i]).collect())
        .collect();
    t += &format!("ambiguity groups  {}\n", render_groups(&groups));
    let mut suspects: Vec<(usize, f64)> = d
        .health
        .iter()
        .copied()
        .enumerate()
        .filter(|(_, p)| *p >= 0.01)
        .collect();
    suspects.sort_by(|a, b| b.1.total_cmp(&a.1));
    let suspects: Vec<String> = suspects
        .iter()
        .map(|(i, p)| format!("{} {:.3}", names[*i], p))
        .collect();
    t += &format!(
        "fault probability {}\n",
        if suspects.is_empty() {
            "none above 0.01".to_string()
        } else {
            suspects.join(", ")
        }
    );
    t += &format!(
        "plant calls       {}\nlatency           {ms:.3} ms\n",
        d.plant_calls
    );
    t
}
