//! What the text reports say about a goal's `error`: the unit it is in, and how it
//! relates to the per-coordinate tolerances that decide whether a goal is reached.

use gdmi_core::GoalKind;
use gdmi_spec::Spec;

/// The unit every goal component shares, if they share one (`m` for the arm's x, y).
pub(crate) fn unit(spec: &Spec) -> Option<&str> {
    let mut units = spec.problem.goal.iter().map(|g| g.component.unit.as_str());
    let first = units.next()?;
    (!first.is_empty() && units.all(|u| u == first)).then_some(first)
}

/// That unit after a space (` m`), or nothing: to follow an error's value.
pub(crate) fn unit_suffix(spec: &Spec) -> String {
    unit(spec).map_or(String::new(), |u| format!(" {u}"))
}

/// `x` with three significant digits.
fn significant(x: f64) -> String {
    if x > 0.0 && x.is_finite() {
        let decimals = (2.0 - x.log10().floor()).max(0.0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x}")
    }
}

/// `x` followed by its unit `u`, if it has one.
fn with_unit(x: impl std::fmt::Display, u: &str) -> String {
    if u.is_empty() {
        x.to_string()
    } else {
        format!("{x} {u}")
    }
}

/// Two footnote lines (no newline at the end): the distance `error` measures and in what
/// unit, and how it relates to the tolerances (a reached goal's error may exceed one).
pub(crate) fn note(spec: &Spec) -> String {
    let goal = &spec.problem.goal;
    let shared = unit(spec);
    let units = match shared {
        Some(u) => format!("in {u}"),
        None if goal.iter().all(|g| g.component.unit.is_empty()) => {
            "in the goal's units".to_string()
        }
        None => "in each coordinate's own unit".to_string(),
    };
    let each: Vec<String> = goal
        .iter()
        .map(|g| {
            let (name, u, t) = (&g.component.name, &g.component.unit, g.tolerance);
            let slack = |sign: char| {
                if t > 0.0 {
                    format!(" {sign} {}", with_unit(t, u))
                } else {
                    String::new()
                }
            };
            match g.kind {
                GoalKind::Target => format!("{name} ±{}", with_unit(t, u)),
                GoalKind::Min(_) => format!("{name} ≥ its bound{}", slack('−')),
                GoalKind::Max(_) => format!("{name} ≤ its bound{}", slack('+')),
            }
        })
        .collect();
    let most = goal.iter().map(|g| g.tolerance.powi(2)).sum::<f64>().sqrt();
    format!(
        "(error: the Euclidean distance from goal to outcome, {units})\n\
         (reached: every coordinate within its tolerance, {}; so a reached goal's error can be up to {})",
        each.join(", "),
        with_unit(significant(most), shared.unwrap_or(""))
    )
}
