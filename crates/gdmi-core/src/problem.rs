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

    pub fn action_dim(&self) -> usize {
        self.actions.dim()
    }

    pub fn goal_dim(&self) -> usize {
        self.goal.len()
    }

    /// Whether `outcome` reaches `goal` in every component.
    pub fn reached(&self, goal: &[f64], outcome: &[f64]) -> bool {
        self.goal
            .iter()
            .zip(goal.iter().zip(outcome))
            .all(|(g, (&want, &got))| (got - want).abs() <= g.tolerance)
    }

    /// The distance from `outcome` to `goal`: the Euclidean norm of the residual in the
    /// goal's physical units (for the arm, a distance in the plane).
    pub fn error(&self, goal: &[f64], outcome: &[f64]) -> f64 {
        goal.iter()
            .zip(outcome)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    }
}
