//! Where evaluation goals come from.

use crate::plant::{check_finite, PlantError};
use crate::problem::{GoalKind, Problem};
use crate::projector::Projector;
use crate::rng::Rng;
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// Why goals could not be drawn.
#[derive(Debug, thiserror::Error)]
pub enum SampleError {
    /// The plant failed on one of the random actions.
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// The plant failed on every one of the last `draws` random actions.
    #[error("the plant failed on {draws} random actions in a row while goals were drawn; the last: {last}")]
    PlantKeepsFailing { draws: usize, last: PlantError },
    /// Random feasible actions (almost) never met the one-sided components' bounds.
    #[error(
        "found {found} of {wanted} goals after {draws} random feasible actions: their \
         outcomes almost never meet the goal's bounds ({bounds}); loosen the bounds or \
         check that they are reachable"
    )]
    Exhausted {
        found: usize,
        wanted: usize,
        draws: usize,
        bounds: String,
    },
}

/// How to draw random reachable goals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum GoalSampler {
    /// The outcomes of uniformly random feasible actions: reachable by construction,
    /// distributed as the plant maps the feasible set (the default). Outcomes that miss
    /// a one-sided goal component's declared bound are drawn again, and the bound is the
    /// goal's value there: every goal is reachable with its bounds met. These calls are
    /// not charged to any method.
    Actions,
    /// Uniform by area over an annulus `r_min ≤ |g − center| ≤ r_max` of a 2-D goal.
    Disk {
        center: [f64; 2],
        r_min: f64,
        r_max: f64,
    },
    /// Uniform over the goal components' ranges (not necessarily reachable); one-sided
    /// components at their declared bounds.
    Box,
}

impl GoalSampler {
    /// Draws `n` goals from `rng`, in physical units.
    pub fn sample(
        &self,
        problem: &Problem,
        n: usize,
        rng: &mut Rng,
    ) -> Result<Vec<Vec<f64>>, SampleError> {
        match self {
            GoalSampler::Actions => {
                let mut plant = problem.plant.build()?;
                let mut projector = problem.projector.clone();
                let mut goals = Vec::with_capacity(n);
                let mut outcome = vec![0.0; problem.goal_dim()];
                let mut misses = 0usize;
                // A draw on which the plant fails is drawn again, up to this many in a row.
                const FAILURES_IN_A_ROW: usize = 20;
                let mut failures = 0usize;
                while goals.len() < n {
                    let action = feasible_action(problem, &mut projector, rng)
                        .map_err(|e| PlantError::Failed(e.to_string()))?;
                    plant.reset();
                    if let Err(e) = plant
                        .execute(&action, &mut outcome)
                        .and_then(|()| check_finite(&outcome))
                    {
                        if e == PlantError::Interrupted || crate::status::interrupted() {
                            return Err(PlantError::Interrupted.into());
                        }
                        crate::status::note_failed_draw();
                        failures += 1;
                        if failures >= FAILURES_IN_A_ROW {
                            return Err(SampleError::PlantKeepsFailing {
                                draws: failures,
                                last: e,
                            });
                        }
                        continue;
                    }
                    failures = 0;
                    let (goal, met) = problem.goal_at(&outcome);
                    if met {
                        goals.push(goal);
                        continue;
                    }
                    misses += 1;
                    if misses > 1000 * (n + 1) {
                        return Err(SampleError::Exhausted {
                            found: goals.len(),
                            wanted: n,
                            draws: goals.len() + misses,
                            bounds: bounds(problem),
                        });
                    }
                }
                Ok(goals)
            }
            GoalSampler::Disk {
                center,
                r_min,
                r_max,
            } => Ok((0..n)
                .map(|_| {
                    let u: f64 = rng.gen();
                    let r = (r_min * r_min + u * (r_max * r_max - r_min * r_min)).sqrt();
                    let phi = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
                    vec![center[0] + r * phi.cos(), center[1] + r * phi.sin()]
                })
                .collect()),
            GoalSampler::Box => Ok((0..n)
                .map(|_| {
                    problem
                        .goal
                        .iter()
                        .map(|g| {
                            g.kind
                                .bound()
                                .unwrap_or_else(|| rng.gen_range(g.component.lo..=g.component.hi))
                        })
                        .collect()
                })
                .collect()),
        }
    }
}

/// The one-sided components' bounds, as `name ≥ bound`, `name ≤ bound`.
fn bounds(problem: &Problem) -> String {
    problem
        .goal
        .iter()
        .filter_map(|g| match g.kind {
            GoalKind::Min(b) => Some(format!("{} ≥ {b}", g.component.name)),
            GoalKind::Max(b) => Some(format!("{} ≤ {b}", g.component.name)),
            GoalKind::Target => None,
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A uniformly random action of the box that meets the constraints: drawn again while
/// it does not, and after 20 draws the last one projected (a thin feasible set). Without
/// constraints the first draw is kept: one uniform draw per component.
pub(crate) fn feasible_action(
    problem: &Problem,
    projector: &mut Projector,
    rng: &mut Rng,
) -> Result<Vec<f64>, crate::projector::ProjectionError> {
    let draw = |rng: &mut Rng| -> Vec<f64> {
        problem
            .actions
            .components()
            .iter()
            .map(|c| rng.gen_range(c.lo..=c.hi))
            .collect()
    };
    let mut action = draw(rng);
    for _ in 0..20 {
        if projector.contains(&action, 0.0) {
            return Ok(action);
        }
        action = draw(rng);
    }
    projector.project(&mut action)?;
    Ok(action)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::encoding::Component;
    use crate::plant::{Plant, PlantFactory};
    use crate::problem::GoalComponent;
    use crate::test_support::tanh_learner;
    use std::sync::Arc;

    /// outcome = (a, a²): reachable goals lie on a parabola.
    struct Parabola;
    impl Plant for Parabola {
        fn action_dim(&self) -> usize {
            1
        }
        fn outcome_dim(&self) -> usize {
            2
        }
        fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
            o[0] = a[0];
            o[1] = a[0] * a[0];
            Ok(())
        }
    }
    impl PlantFactory for Parabola {
        fn describe(&self) -> String {
            "parabola".into()
        }
        fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
            Ok(Box::new(Parabola))
        }
    }

    fn problem() -> Problem {
        let goal = ["x", "y"]
            .iter()
            .map(|n| GoalComponent::target(Component::linear(n, "", -2.0, 2.0), 0.1))
            .collect();
        let learner = tanh_learner(vec![]);
        Problem::new(
            Arc::new(Parabola),
            vec![Component::linear("a", "", -1.0, 1.0)],
            goal,
            learner,
            false,
            0,
        )
    }

    #[test]
    fn disk_goals_are_uniform_by_area() {
        let s = GoalSampler::Disk {
            center: [1.0, -1.0],
            r_min: 0.0,
            r_max: 2.0,
        };
        let goals = s
            .sample(&problem(), 20_000, &mut crate::rng::stream(1, 0))
            .unwrap();
        let r = |g: &Vec<f64>| ((g[0] - 1.0).powi(2) + (g[1] + 1.0).powi(2)).sqrt();
        assert!(goals.iter().all(|g| r(g) <= 2.0 + 1e-12));
        // A quarter of the area lies within half the radius.
        let inner = goals.iter().filter(|g| r(g) < 1.0).count() as f64 / goals.len() as f64;
        assert!((inner - 0.25).abs() < 0.015, "{inner}");
        let right = goals.iter().filter(|g| g[0] > 1.0).count() as f64 / goals.len() as f64;
        assert!((right - 0.5).abs() < 0.015, "{right}");
    }

    #[test]
    fn unreachable_bounds_exhaust_sampling_with_their_own_error() {
        // y = a² ≤ 1 on a ∈ [−1, 1]: `y ≥ 1.5` is within y's range but never met.
        let mut p = problem();
        p.goal[1].kind = GoalKind::Min(1.5);
        p.goal[1].tolerance = 0.0;
        let err = GoalSampler::Actions
            .sample(&p, 3, &mut crate::rng::stream(2, 0))
            .unwrap_err();
        assert!(
            matches!(
                err,
                SampleError::Exhausted {
                    found: 0,
                    wanted: 3,
                    ..
                }
            ),
            "{err:?}"
        );
        assert!(err.to_string().contains("(y ≥ 1.5)"), "{err}");
    }

    #[test]
    fn action_goals_are_reachable_by_construction() {
        let goals = GoalSampler::Actions
            .sample(&problem(), 200, &mut crate::rng::stream(2, 0))
            .unwrap();
        assert_eq!(goals.len(), 200);
        assert!(goals
            .iter()
            .all(|g| (g[1] - g[0] * g[0]).abs() < 1e-12 && g[0].abs() <= 1.0));
        let again = GoalSampler::Actions
            .sample(&problem(), 200, &mut crate::rng::stream(2, 0))
            .unwrap();
        assert_eq!(goals, again);
    }
}
