//! A problem: a plant with named, coded actions and goals, a learner and a feasible set.

use crate::codec::Codec;
use crate::encoding::Component;
use crate::mlp::MlpConfig;
use crate::plant::PlantFactory;
use crate::projector::Projector;
use std::sync::Arc;

pub use crate::goal::{GoalComponent, GoalKind};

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

    /// Whether `outcome` reaches `goal` in every component (a target within its
    /// tolerance, a one-sided component on its side of the bound).
    pub fn reached(&self, goal: &[f64], outcome: &[f64]) -> bool {
        self.goal
            .iter()
            .zip(goal.iter().zip(outcome))
            .all(|(g, (&want, &got))| g.reached(want, got))
    }

    /// The distance from `outcome` to `goal`: the Euclidean norm of the residual in the
    /// goal's physical units (for the arm, a distance in the plane); a one-sided
    /// component adds only how far it is on the wrong side of its bound (a hinge).
    pub fn error(&self, goal: &[f64], outcome: &[f64]) -> f64 {
        self.goal
            .iter()
            .zip(goal.iter().zip(outcome))
            .map(|(g, (&want, &got))| g.residual(want, got).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// The goal an `outcome` stands for: the outcome with every one-sided component at
    /// its declared bound; and whether the outcome meets those bounds.
    pub fn goal_at(&self, outcome: &[f64]) -> (Vec<f64>, bool) {
        let mut goal = outcome.to_vec();
        let mut met = true;
        for (g, v) in self.goal.iter().zip(&mut goal) {
            if let Some(bound) = g.kind.bound() {
                met &= g.reached(bound, *v);
                *v = bound;
            }
        }
        (goal, met)
    }

    /// What the methods ask the learner for and steer towards: the goal, with each
    /// one-sided bound moved a little inside its side (see [`GoalComponent::aim`]).
    pub fn aim(&self, goal: &[f64]) -> Vec<f64> {
        self.goal
            .iter()
            .zip(goal)
            .map(|(g, &want)| g.aim(want))
            .collect()
    }

    /// The code of [`Problem::aim`].
    pub fn aim_code(&self, goal: &[f64]) -> Vec<f64> {
        let mut code = vec![0.0; self.goal_codec.width()];
        self.goal_codec.encode(&self.aim(goal), &mut code);
        code
    }

    /// What to ask the learner for next, having reached `outcome_code`: the aim, except
    /// that a one-sided component whose bound the outcome meets asks for the value it
    /// reached (keep what is met; a learner need not move it to the aim).
    pub fn keep_met(&self, goal: &[f64], aim_code: &[f64], outcome_code: &[f64]) -> Vec<f64> {
        let (_, active) = self.settle(goal, aim_code, outcome_code);
        aim_code
            .iter()
            .zip(&active)
            .zip(outcome_code)
            .map(|((&aim, &active), &o)| if active { aim } else { o })
            .collect()
    }

    /// An outcome code with every one-sided component that already meets `goal` set to
    /// the aim's code (`aim_code`): the residual `aim − outcome` then holds only the
    /// active components, so that steps do not chase a bound that is already met. Also
    /// returns which code units are active (false for the settled ones).
    pub fn settle(
        &self,
        goal: &[f64],
        aim_code: &[f64],
        outcome_code: &[f64],
    ) -> (Vec<f64>, Vec<bool>) {
        let mut settled = outcome_code.to_vec();
        let mut active = vec![true; settled.len()];
        let mut at = 0;
        for (g, &want) in self.goal.iter().zip(goal) {
            let w = g.component.encoding.width();
            if g.kind != GoalKind::Target {
                let got = g.component.decode(&outcome_code[at..at + w]);
                if g.reached(want, got) {
                    settled[at..at + w].copy_from_slice(&aim_code[at..at + w]);
                    active[at..at + w].fill(false);
                }
            }
            at += w;
        }
        (settled, active)
    }
}
