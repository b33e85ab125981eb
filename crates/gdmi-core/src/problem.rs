//! A problem: a plant with named, coded actions and goals, a learner and a feasible set.

use crate::codec::Codec;
use crate::encoding::Component;
use crate::mlp::MlpConfig;
use crate::plant::PlantFactory;
use crate::projector::Projector;
use std::sync::Arc;

/// A goal component: the outcome component it reads and the tolerance within which a
/// goal value counts as reached.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalComponent {
    pub component: Component,
    /// Reached when `|outcome − goal| ≤ tolerance`, in the component's unit.
    pub tolerance: f64,
}

impl GoalComponent {
    /// `got − want` in the component's unit; for an angle (`angle` or `sincos` code) the
    /// shorter way round the circle, so that 3.13 rad and −3.13 rad are 0.02 apart.
    pub fn difference(&self, want: f64, got: f64) -> f64 {
        let Some(period) = self.component.period() else {
            return got - want;
        };
        (got - want + 0.5 * period).rem_euclid(period) - 0.5 * period
    }
}

/// Everything a method needs to solve goals on one plant. Built and checked once (by
/// `gdmi-spec`, or by hand in tests); nothing downstream re-validates it.
#[derive(Clone)]
pub struct Problem {
    pub plant: Arc<dyn PlantFactory>,
    pub actions: Codec,
    pub goal: Vec<GoalComponent>,
    pub goal_codec: Codec,
    pub learner: MlpConfig,
    /// Present the plant's state S to the learner beside the goal.
    pub state_input: bool,
    pub projector: Projector,
}

impl Problem {
    /// Assembles a problem; the learner's input and output widths are derived here from
    /// the codecs (and the plant's state width when `state_input`).
    pub fn new(
        plant: Arc<dyn PlantFactory>,
        actions: Vec<Component>,
        goal: Vec<GoalComponent>,
        mut learner: MlpConfig,
        state_input: bool,
        state_dim: usize,
    ) -> Self {
        let projector = Projector::bounds(
            actions.iter().map(|c| c.lo).collect(),
            actions.iter().map(|c| c.hi).collect(),
        );
        let actions = Codec::new(actions);
        let goal_codec = Codec::new(goal.iter().map(|g| g.component.clone()).collect());
        learner.inputs = goal_codec.width() + if state_input { state_dim } else { 0 };
        learner.outputs = actions.width();
        Problem {
            plant,
            actions,
            goal,
            goal_codec,
            learner,
            state_input,
            projector,
        }
    }

    /// The same problem with linear `constraints` on its actions beside their ranges (the
    /// caller has checked them, and that some action meets them all).
    pub fn constrained(mut self, constraints: Vec<crate::projector::LinearConstraint>) -> Self {
        let set = self.projector.set();
        self.projector = Projector::new(set.lo.clone(), set.hi.clone(), constraints);
        self
    }

    pub fn action_dim(&self) -> usize {
        self.actions.dim()
    }

    pub fn goal_dim(&self) -> usize {
        self.goal.len()
    }

    /// The learner's input for a goal code: the code, then the plant's present state S
    /// when the problem presents it.
    pub fn learner_input(&self, code: &[f64], plant: &dyn crate::Plant) -> Vec<f64> {
        let mut input = code.to_vec();
        if self.state_input {
            let at = input.len();
            input.resize(at + plant.state_dim(), 0.0);
            plant.state(&mut input[at..]);
        }
        input
    }

    /// Whether `outcome` reaches `goal` in every component.
    pub fn reached(&self, goal: &[f64], outcome: &[f64]) -> bool {
        self.goal
            .iter()
            .zip(goal.iter().zip(outcome))
            .all(|(g, (&want, &got))| g.difference(want, got).abs() <= g.tolerance)
    }

    /// The distance from `outcome` to `goal`: the Euclidean norm of the residual in the
    /// goal's physical units (for the arm, a distance in the plane).
    pub fn error(&self, goal: &[f64], outcome: &[f64]) -> f64 {
        self.goal
            .iter()
            .zip(goal.iter().zip(outcome))
            .map(|(g, (&want, &got))| g.difference(want, got).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Encoding;

    #[test]
    fn angular_goal_components_compare_the_short_way_round() {
        let mut c = Component::linear("phi", "rad", -3.2, 3.2);
        let linear = GoalComponent {
            component: c.clone(),
            tolerance: 0.05,
        };
        assert!((linear.difference(3.13, -3.13) + 6.26).abs() < 1e-12);
        c.encoding = Encoding::Sincos;
        let angle = GoalComponent {
            component: c,
            tolerance: 0.05,
        };
        assert!(
            (angle.difference(3.13, -3.13) - (2.0 * std::f64::consts::PI - 6.26)).abs() < 1e-12
        );
        assert!((angle.difference(0.5, 0.7) - 0.2).abs() < 1e-12);
        let degrees = GoalComponent {
            component: Component {
                encoding: Encoding::Angle,
                ..Component::linear("heading", "deg", -180.0, 180.0)
            },
            tolerance: 1.0,
        };
        assert!((degrees.difference(179.0, -179.0) - 2.0).abs() < 1e-12);
    }
}
