//! `kind: arm`: a planar arm of revolute joints (the seed's kinematics problem), one
//! action per joint; outcomes are the tip's position and orientation, any joint's
//! position, or the clearance to obstacles.

use super::{Bound, Components, Kind, PlantBinding};
use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::{Num, Pair};
use gdmi_arm::{ArmConfig, ArmFactory, ArmOutput, RuntimeFreeze};
use serde::de::IgnoredAny;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::Arc;

/// `plant:` of `kind: arm`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawArm {
    #[serde(rename = "kind")]
    _kind: IgnoredAny,
    /// Link lengths, base first.
    pub links: Option<Vec<Num>>,
    /// The position of the base.
    pub base: Option<Pair>,
    /// Joints frozen from the start, by action name.
    pub frozen: Option<BTreeMap<String, Num>>,
    /// A joint that freezes during a run.
    pub freeze: Option<RawFreeze>,
    /// Discs the `clearance` outcome measures the distance to.
    pub obstacles: Option<Vec<RawObstacle>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawObstacle {
    pub center: Pair,
    pub radius: Num,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFreeze {
    pub joint: String,
    pub after_calls: usize,
}

impl Kind for RawArm {
    fn bind(self, c: &Checker, parts: &Components) -> R<Bound> {
        c.arm(&self, parts.actions, parts.goal_names)
    }
}

impl Checker<'_> {
    fn arm(
        &self,
        plant: &RawArm,
        actions: &[gdmi_core::Component],
        goal_names: &[&str],
    ) -> R<Bound> {
        let at = FieldPath::root().key("plant");
        let links_at = at.key("links");
        let Some(raw_links) = &plant.links else {
            return Err(self.err(&at, "an arm needs `links`: the link lengths, base first"));
        };
        if raw_links.is_empty() {
            return Err(self.err(&links_at, "expected at least one link length"));
        }
        let links = raw_links
            .iter()
            .enumerate()
            .map(|(i, &l)| self.positive(&links_at.index(i), l))
            .collect::<R<Vec<_>>>()?;
        // Distances are squared (goal errors, the workspace): the reach must square.
        let reach: f64 = links.iter().sum();
        if reach > 1e150 {
            return Err(self.err(
                &links_at,
                format!("the links reach {reach:e} in all, past 1e150, where a squared distance overflows"),
            ));
        }
        if actions.len() != links.len() {
            return Err(self.err(
                &FieldPath::root().key("actions"),
                format!(
                    "the arm has {} links, so it takes {} joint angles; found {} action components",
                    links.len(),
                    links.len(),
                    actions.len()
                ),
            ));
        }
        let mut config = ArmConfig::planar(links);
        config.limits = actions.iter().map(|c| (c.lo, c.hi)).collect();
        if let Some(base) = plant.base {
            let b = at.key("base");
            config.base = [
                self.finite(&b.index(0), base.0)?,
                self.finite(&b.index(1), base.1)?,
            ];
        }
        // `is_key`: the name is a mapping key (`frozen: {q3: 0}`), not a value.
        let names = actions
            .iter()
            .map(|c| c.name.as_str())
            .collect::<Vec<_>>()
            .join(", ");
        let joint = |name: &str, at: &FieldPath, is_key: bool| -> R<usize> {
            actions.iter().position(|c| c.name == name).ok_or_else(|| {
                let message =
                    format!("no action component is called `{name}`; expected one of {names}");
                if is_key {
                    self.err_key(at, message)
                } else {
                    self.err(at, message)
                }
            })
        };
        if let Some(frozen) = &plant.frozen {
            for (name, &angle) in frozen {
                let f = at.key("frozen").key(name);
                let i = joint(name, &f, true)?;
                config.frozen[i] = Some(self.finite(&f, angle)?);
            }
        }
        if let Some(freeze) = &plant.freeze {
            let f = at.key("freeze");
            let i = joint(&freeze.joint, &f.key("joint"), false)?;
            if freeze.after_calls == 0 {
                return Err(self.err(
                    &f.key("after_calls"),
                    "expected a number of plant calls of at least 1",
                ));
            }
            config.runtime_freeze = Some(RuntimeFreeze {
                joint: i,
                after_calls: freeze.after_calls,
            });
        }
        if let Some(obstacles) = &plant.obstacles {
            for (i, o) in obstacles.iter().enumerate() {
                let oi = at.key("obstacles").index(i);
                config.obstacles.push(gdmi_arm::Obstacle {
                    center: [
                        self.finite(&oi.key("center").index(0), o.center.0)?,
                        self.finite(&oi.key("center").index(1), o.center.1)?,
                    ],
                    radius: self.positive(&oi.key("radius"), o.radius)?,
                });
            }
        }
        let g = FieldPath::root().key("goal");
        let n_links = config.links.len();
        let joints: Vec<&str> = actions.iter().map(|c| c.name.as_str()).collect();
        config.outputs = goal_names
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let output = ArmOutput::from_name(n, n_links, &joints).ok_or_else(|| {
                    self.err(
                        &g.index(i).key("name"),
                        format!(
                            "an arm has no outcome `{n}`; expected one of {}, or \
                             `<joint>_x`/`<joint>_y` for a joint named by its action",
                            ArmOutput::NAMES.join(", ")
                        ),
                    )
                })?;
                if output == ArmOutput::Clearance && config.obstacles.is_empty() {
                    return Err(self.err(
                        &g.index(i).key("name"),
                        "`clearance` measures the distance to obstacles, but the plant \
                         declares none; add `obstacles: [{center: [x, y], radius: r}]` to \
                         the plant",
                    ));
                }
                Ok(output)
            })
            .collect::<R<Vec<_>>>()?;
        let state_dim = config.links.len();
        Ok(Bound {
            binding: PlantBinding::Arm(config.clone()),
            factory: Arc::new(ArmFactory { config }),
            state_dim,
            worker: None,
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::load_str;
    use std::path::Path;

    #[test]
    fn frozen_joints_and_the_state_input_reach_the_plant_and_learner() {
        let text = "plant: {kind: arm, links: [1.0, 0.5], frozen: {q2: pi/2}, freeze: {joint: q1, after_calls: 2}}\nactions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01}\nlearner: {hidden: [8, 4], state_input: true}\n";
        let spec = load_str(Path::new("f.yaml"), text).unwrap();
        assert_eq!(
            spec.problem.learner.inputs, 4,
            "goal (2) + joint angles (2)"
        );
        assert_eq!(spec.problem.learner.hidden, vec![8, 4]);
        let mut arm = spec.problem.plant.build().unwrap();
        let mut o = [0.0; 2];
        arm.execute(&[0.0, -1.0], &mut o).unwrap();
        assert!(
            (o[0] - 1.0).abs() < 1e-12 && (o[1] - 0.5).abs() < 1e-12,
            "q2 held at pi/2: {o:?}"
        );
        arm.execute(&[0.3, 0.0], &mut o).unwrap();
        let second = o;
        arm.execute(&[-1.0, 0.0], &mut o).unwrap();
        assert_eq!(o, second, "q1 froze after two calls");
    }
}
