//! `constraints:` — linear constraints on the actions, checked once: widths, finite
//! numbers, a bound on every row, and a feasible set that is not empty.

use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::Num;
use gdmi_core::{Component, LinearConstraint};
use serde::Deserialize;

/// One row as written: `{coefficients: [1.0, 1.0, 0.0], max: 1.0}` (`min:`, `equal:`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawConstraint {
    pub coefficients: Vec<Num>,
    pub min: Option<Num>,
    pub max: Option<Num>,
    pub equal: Option<Num>,
}

impl Checker<'_> {
    /// The checked rows; with the action ranges they must leave some action feasible.
    pub(crate) fn constraints(
        &self,
        raw: &Option<Vec<RawConstraint>>,
        actions: &[Component],
    ) -> R<Vec<LinearConstraint>> {
        let at = FieldPath::root().key("constraints");
        let Some(list) = raw else { return Ok(vec![]) };
        let mut rows = Vec::with_capacity(list.len());
        for (i, c) in list.iter().enumerate() {
            rows.push(self.constraint(&at.index(i), c, actions)?);
        }
        let lo: Vec<f64> = actions.iter().map(|c| c.lo).collect();
        let hi: Vec<f64> = actions.iter().map(|c| c.hi).collect();
        let conflict = gdmi_core::projector::infeasible_subset(&lo, &hi, &rows).map_err(|e| {
            let all = named(0..rows.len());
            self.err(
                &at,
                format!("could not decide feasibility of {all}: {}", e.0),
            )
        })?;
        if let Some(conflict) = conflict {
            let named = named(conflict.iter().copied());
            let first = conflict.first().copied().unwrap_or(0);
            return Err(self.err(
                &at.index(first),
                format!("no action is feasible: {named} cannot all hold within the action ranges"),
            ));
        }
        Ok(rows)
    }

    fn constraint(
        &self,
        at: &FieldPath,
        c: &RawConstraint,
        actions: &[Component],
    ) -> R<LinearConstraint> {
        let names = actions
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        if c.coefficients.len() != actions.len() {
            return Err(self.err(
                &at.key("coefficients"),
                format!(
                    "expected {} coefficients, one per action ({names}), found {}",
                    actions.len(),
                    c.coefficients.len()
                ),
            ));
        }
        let coefficients = c
            .coefficients
            .iter()
            .enumerate()
            .map(|(j, &v)| self.finite(&at.key("coefficients").index(j), v))
            .collect::<R<Vec<f64>>>()?;
        if coefficients.iter().all(|&v| v == 0.0) {
            return Err(self.err(
                &at.key("coefficients"),
                "every coefficient is 0: the row constrains no action",
            ));
        }
        let bound = |key: &str, v: Option<Num>| -> R<Option<f64>> {
            v.map(|v| self.finite(&at.key(key), v)).transpose()
        };
        let (min, max, equal) = (
            bound("min", c.min)?,
            bound("max", c.max)?,
            bound("equal", c.equal)?,
        );
        match (min, max, equal) {
            (None, None, None) => Err(self.err(
                at,
                "a constraint needs a bound: `min:`, `max:` (or both), or `equal:`",
            )),
            (_, _, Some(_)) if min.is_some() || max.is_some() => Err(self.err(
                &at.key("equal"),
                "`equal:` stands alone; give `min:` and `max:` for a range",
            )),
            (_, _, Some(v)) => Ok(LinearConstraint::equal(coefficients, v)),
            (Some(lo), Some(hi), None) if lo > hi => Err(self.err(
                &at.key("min"),
                format!("expected min ≤ max, found min {lo} > max {hi}"),
            )),
            (min, max, None) => Ok(LinearConstraint {
                coefficients,
                min,
                max,
            }),
        }
    }
}

/// `constraints[i], constraints[j], …` for the rows `indices`.
fn named(indices: impl Iterator<Item = usize>) -> String {
    indices
        .map(|i| format!("constraints[{i}]"))
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use crate::load_str;
    use std::path::Path;

    const SPEC: &str = "plant:\n  kind: arm\n  links: [1.0, 0.8, 0.6]\n  obstacles: [{center: [1.2, 0.6], radius: 0.3}]\nactions:\n  - {name: q1, range: [0, 1]}\n  - {name: q2, range: [0, 1]}\n  - {name: q3, range: [0, 1]}\nconstraints:\n  - {coefficients: [1, 1, 1], max: 1.5}\n  - {coefficients: [1, -1, 0], equal: 0}\n  - {coefficients: [0, 1, 1], min: 0.2, max: 1.2}\ngoal:\n  - {name: x, range: [-2.4, 2.4], tolerance: 0.01}\n  - {name: y, range: [-2.4, 2.4], tolerance: 0.01}\n  - {name: clearance, range: [-0.6, 2.4], min: 0.05}\ngoals:\n  - {x: 1, y: 1}\n  - {x: 1, y: 1, clearance: 0.2}\n";

    #[test]
    fn rows_reach_the_projector_and_bounds_fill_goals() {
        let spec = load_str(Path::new("c.yaml"), SPEC).unwrap();
        let rows = spec.problem.projector.constraints();
        assert_eq!(rows.len(), 3);
        assert_eq!((rows[0].min, rows[0].max), (None, Some(1.5)));
        assert_eq!((rows[1].min, rows[1].max), (Some(0.0), Some(0.0)));
        assert_eq!((rows[2].min, rows[2].max), (Some(0.2), Some(1.2)));
        // A fault budget on any action set: Σ ≤ 1.5 binds the box [0, 1]³.
        let mut p = spec.problem.projector.clone();
        let mut a = [1.0, 1.0, 1.0];
        p.project(&mut a).unwrap();
        assert!(p.contains(&a, 1e-7), "{a:?}");
        assert!((a.iter().sum::<f64>() - 1.5).abs() < 1e-6 && (a[0] - a[1]).abs() < 1e-6);
        // A goal that leaves the one-sided component out keeps its declared bound.
        assert_eq!(spec.goals[0], vec![1.0, 1.0, 0.05]);
        assert_eq!(spec.goals[1], vec![1.0, 1.0, 0.2]);
        assert_eq!(spec.problem.goal[2].kind, gdmi_core::GoalKind::Min(0.05));
        assert_eq!(spec.problem.goal[2].tolerance, 0.0);
    }

    /// A row that misses the box by a hair (Σ ≤ −1e−7 on [0, 1]³) once stalled the
    /// solver into "the feasibility check ended with NumericalError"; now it is an empty
    /// set named at its row, and one that just touches the box (Σ ≤ 0) is accepted.
    #[test]
    fn a_set_on_the_edge_of_empty_is_decided() {
        let spec = |bound: &str| {
            format!(
                "plant:\n  kind: arm\n  links: [1.0, 0.8, 0.6]\nactions:\n  - {{name: q1, range: [0, 1]}}\n  - {{name: q2, range: [0, 1]}}\n  - {{name: q3, range: [0, 1]}}\nconstraints:\n  - {{coefficients: [1, 1, 1], max: {bound}}}\ngoal:\n  - {{name: x, range: [-2.4, 2.4], tolerance: 0.01}}\n  - {{name: y, range: [-2.4, 2.4], tolerance: 0.01}}\ngoals:\n  - {{x: 1, y: 1}}\n"
            )
        };
        let Err(err) = load_str(Path::new("c.yaml"), &spec("-1e-7")) else {
            panic!("an empty set was accepted")
        };
        let text = err.to_string();
        assert!(text.contains("c.yaml:9:5"), "{text}");
        assert!(
            text.contains("no action is feasible: constraints[0]"),
            "{text}"
        );
        assert!(!text.contains("NumericalError"), "{text}");
        let spec = load_str(Path::new("c.yaml"), &spec("0")).unwrap();
        assert_eq!(spec.problem.projector.constraints().len(), 1);
    }
}
