//! The goals a spec lists (`goals:`) and the goals a command line gives, read by the
//! goal components' names.

use crate::error::{FieldPath, GoalError};
use crate::load::{Checker, Spec, R};
use crate::num::Num;
use gdmi_core::Problem;

impl Spec {
    /// The goal components' names, in the order of `goal:`.
    pub fn goal_names(&self) -> Vec<&str> {
        self.problem
            .goal
            .iter()
            .map(|g| g.component.name.as_str())
            .collect()
    }

    /// Parses a goal given on the command line, `v1,v2,...` in the order of `goal:`.
    pub fn parse_goal(&self, text: &str) -> Result<Vec<f64>, GoalError> {
        let names = self.goal_names();
        let values: Result<Vec<f64>, _> =
            text.split(',').map(|v| v.trim().parse::<f64>()).collect();
        match values {
            Ok(v) if v.len() == names.len() && v.iter().all(|x| x.is_finite()) => Ok(v),
            _ => Err(GoalError {
                text: text.to_string(),
                names: names.iter().map(|n| n.to_string()).collect(),
            }),
        }
    }
}

impl Checker<'_> {
    pub(crate) fn goals(
        &self,
        raw: &Option<Vec<std::collections::BTreeMap<String, Num>>>,
        problem: &Problem,
    ) -> R<Vec<Vec<f64>>> {
        let at = FieldPath::root().key("goals");
        let Some(list) = raw else { return Ok(vec![]) };
        if list.is_empty() {
            return Err(self.err(
                &at,
                "the goal list is empty; give at least one goal, or leave `goals` out",
            ));
        }
        let names: Vec<&str> = problem
            .goal
            .iter()
            .map(|g| g.component.name.as_str())
            .collect();
        list.iter()
            .enumerate()
            .map(|(i, g)| {
                let gi = at.index(i);
                if let Some(extra) = g.keys().find(|k| !names.contains(&k.as_str())) {
                    return Err(self.err_key(
                        &gi.key(extra),
                        format!(
                            "`{extra}` is not a goal component; expected {}",
                            names.join(", ")
                        ),
                    ));
                }
                names
                    .iter()
                    .zip(&problem.goal)
                    .map(|(n, c)| match g.get(*n) {
                        Some(&v) => self.finite(&gi.key(n), v),
                        // A one-sided component left out keeps its declared bound.
                        None => c
                            .kind
                            .bound()
                            .ok_or_else(|| self.err(&gi, format!("missing goal component `{n}`"))),
                    })
                    .collect()
            })
            .collect()
    }
}
