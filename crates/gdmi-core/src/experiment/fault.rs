//! A fault injected into any plant: an action component that jams.

use crate::plant::{Plant, PlantError};

/// `inner` with action component `component` jammed at `value` after `after_calls`
/// calls: from call `after_calls + 1` on the plant sees `value` there, whatever is
/// commanded (a frozen joint of an arm, a stuck valve). The learner is not told.
pub struct Jammed<'a> {
    inner: &'a mut dyn Plant,
    component: usize,
    value: f64,
    after_calls: usize,
    calls: usize,
    action: Vec<f64>,
}

impl<'a> Jammed<'a> {
    pub fn new(inner: &'a mut dyn Plant, component: usize, value: f64, after_calls: usize) -> Self {
        let action = vec![0.0; inner.action_dim()];
        Jammed {
            inner,
            component,
            value,
            after_calls,
            calls: 0,
            action,
        }
    }
}

impl Plant for Jammed<'_> {
    fn action_dim(&self) -> usize {
        self.inner.action_dim()
    }

    fn outcome_dim(&self) -> usize {
        self.inner.outcome_dim()
    }

    fn execute(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        self.calls += 1;
        if self.calls <= self.after_calls || self.component >= action.len() {
            return self.inner.execute(action, outcome);
        }
        self.action.clear();
        self.action.extend_from_slice(action);
        self.action[self.component] = self.value;
        self.inner.execute(&self.action, outcome)
    }

    fn state_dim(&self) -> usize {
        self.inner.state_dim()
    }

    fn state(&self, state: &mut [f64]) {
        self.inner.state(state)
    }

    fn reset(&mut self) {
        self.calls = 0;
        self.inner.reset();
    }
}
