//! `kind: linear`: the plant `y = M x + b`, one row of `M` per goal component and one
//! column per action. A plant whose inverse is known, for trying methods and specs.

use super::{Bound, Components, Kind, PlantBinding};
use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::Num;
use gdmi_core::{Plant, PlantError, PlantFactory};
use serde::de::IgnoredAny;
use serde::Deserialize;
use std::sync::Arc;

/// `plant:` of `kind: linear`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLinear {
    #[serde(rename = "kind")]
    _kind: IgnoredAny,
    /// `M`: one row per goal component, one coefficient per action in each.
    pub matrix: Option<Vec<Vec<Num>>>,
    /// `b`: one value per goal component (default 0).
    pub offset: Option<Vec<Num>>,
}

/// The plant `y = M x + b`.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearPlant {
    /// `M`, by rows: one per outcome component.
    pub matrix: Vec<Vec<f64>>,
    /// `b`, one per outcome component.
    pub offset: Vec<f64>,
}

impl Plant for LinearPlant {
    fn action_dim(&self) -> usize {
        self.matrix.first().map_or(0, Vec::len)
    }

    fn outcome_dim(&self) -> usize {
        self.matrix.len()
    }

    fn execute(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        for ((y, row), b) in outcome.iter_mut().zip(&self.matrix).zip(&self.offset) {
            *y = row.iter().zip(action).map(|(m, x)| m * x).sum::<f64>() + b;
        }
        gdmi_core::plant::check_finite(outcome)
    }
}

impl PlantFactory for LinearPlant {
    fn describe(&self) -> String {
        format!(
            "linear plant y = Mx + b, M {}×{}",
            self.outcome_dim(),
            self.action_dim()
        )
    }

    fn fingerprint(&self) -> String {
        format!("linear M {:?} b {:?}", self.matrix, self.offset)
    }

    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(self.clone()))
    }
}

impl Kind for RawLinear {
    fn bind(self, c: &Checker, parts: &Components) -> R<Bound> {
        let plant = c.linear(&self, parts)?;
        Ok(Bound {
            binding: PlantBinding::Linear(Box::new(plant.clone())),
            factory: Arc::new(plant),
            state_dim: 0,
            worker: None,
        })
    }
}

impl Checker<'_> {
    /// `matrix` of the goal's rows by the actions' columns, `offset` of the goal's length.
    fn linear(&self, raw: &RawLinear, parts: &Components) -> R<LinearPlant> {
        let at = FieldPath::root().key("plant");
        let goal = parts.goal_names;
        let actions: Vec<&str> = parts.actions.iter().map(|c| c.name.as_str()).collect();
        let Some(rows) = &raw.matrix else {
            return Err(self.err(
                &at,
                format!(
                    "a linear plant needs `matrix`: one row per goal component ({}), one coefficient per action ({}) in each",
                    goal.join(", "),
                    actions.join(", ")
                ),
            ));
        };
        let m_at = at.key("matrix");
        if rows.len() != goal.len() {
            return Err(self.err(
                &m_at,
                format!(
                    "expected {} rows, one per goal component ({}), found {}",
                    goal.len(),
                    goal.join(", "),
                    rows.len()
                ),
            ));
        }
        let mut matrix = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let r_at = m_at.index(i);
            if row.len() != actions.len() {
                return Err(self.err(
                    &r_at,
                    format!(
                        "expected {} coefficients in the row of `{}`, one per action ({}), found {}",
                        actions.len(),
                        goal[i],
                        actions.join(", "),
                        row.len()
                    ),
                ));
            }
            let row = row
                .iter()
                .enumerate()
                .map(|(j, &v)| self.finite(&r_at.index(j), v))
                .collect::<R<Vec<f64>>>()?;
            matrix.push(row);
        }
        let offset = match &raw.offset {
            None => vec![0.0; goal.len()],
            Some(b) if b.len() != goal.len() => {
                return Err(self.err(
                    &at.key("offset"),
                    format!(
                        "expected {} values, one per goal component ({}), found {}",
                        goal.len(),
                        goal.join(", "),
                        b.len()
                    ),
                ))
            }
            Some(b) => b
                .iter()
                .enumerate()
                .map(|(i, &v)| self.finite(&at.key("offset").index(i), v))
                .collect::<R<Vec<f64>>>()?,
        };
        Ok(LinearPlant { matrix, offset })
    }
}

#[cfg(test)]
mod tests {
    use crate::{load_str, PlantBinding, SpecError};
    use std::path::Path;

    const SPEC: &str = "plant:\n  kind: linear\n  matrix: [[1, 0.5, 0], [0, 1, -2]]\n  offset: [0.5, -1]\nactions:\n  - {name: a, range: [-1, 1]}\n  - {name: b, range: [-1, 1]}\n  - {name: c, range: [-1, 1]}\ngoal:\n  - {name: y1, range: [-2, 2], tolerance: 0.01}\n  - {name: y2, range: [-4, 4], tolerance: 0.01}\n";

    fn bad(text: &str) -> SpecError {
        match load_str(Path::new("l.yaml"), text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => e,
        }
    }

    #[test]
    fn the_plant_is_m_x_plus_b() {
        let spec = load_str(Path::new("l.yaml"), SPEC).unwrap();
        assert!(matches!(spec.plant, PlantBinding::Linear(_)));
        let mut p = spec.problem.plant.build().unwrap();
        let mut y = [0.0; 2];
        p.execute(&[1.0, 2.0, 0.5], &mut y).unwrap();
        assert_eq!(y, [1.0 + 1.0 + 0.5, 2.0 - 1.0 - 1.0]);
        let plain = load_str(
            Path::new("l.yaml"),
            &SPEC.replace("  offset: [0.5, -1]\n", ""),
        );
        let mut p = plain.unwrap().problem.plant.build().unwrap();
        p.execute(&[1.0, 0.0, 0.0], &mut y).unwrap();
        assert_eq!(y, [1.0, 0.0], "no offset is a zero offset");
    }

    #[test]
    fn the_shape_is_checked_against_the_actions_and_goal() {
        let e = bad(&SPEC.replace("[0, 1, -2]]", "[0, 1]]"));
        assert_eq!(e.field, "plant.matrix[1]");
        assert_eq!(e.position, Some((3, 25)));
        assert!(
            e.message
                .contains("expected 3 coefficients in the row of `y2`"),
            "{e}"
        );
        let e = bad(&SPEC.replace("[[1, 0.5, 0], [0, 1, -2]]", "[[1, 0.5, 0]]"));
        assert_eq!(e.field, "plant.matrix");
        assert!(e.message.contains("expected 2 rows"), "{e}");
        let e = bad(&SPEC.replace("offset: [0.5, -1]", "offset: [0.5]"));
        assert_eq!(e.field, "plant.offset");
        assert!(e.message.contains("expected 2 values"), "{e}");
        let e = bad(&SPEC.replace("[0, 1, -2]]", "[0, .nan, -2]]"));
        assert_eq!(e.field, "plant.matrix[1][1]");
        let e = bad(&SPEC.replace("  matrix: [[1, 0.5, 0], [0, 1, -2]]\n", ""));
        assert!(e.message.contains("needs `matrix`"), "{e}");
        let e = bad(&SPEC.replace("offset:", "links: [1]\n  offset:"));
        assert!(
            e.message
                .contains("unknown field `links`, expected one of `kind`, `matrix`, `offset`"),
            "{e}"
        );
        assert!(
            e.message
                .contains("(`links` is a field of `kind: arm`, not of `kind: linear`)"),
            "{e}"
        );
        assert_eq!(e.position, Some((4, 3)));
    }
}
