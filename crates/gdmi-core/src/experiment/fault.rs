//! A fault injected into any plant: an action component that jams.

use crate::plant::{Plant, PlantError};

/// `inner` with action component `component` jammed after `after_calls` calls: from
/// call `after_calls + 1` on the plant sees the jam's value there, whatever is commanded
/// (a frozen joint of an arm, a stuck valve). The value is given, or (`None`) the one the
/// component had in call `after_calls` — where it was when it jammed (in the first call,
/// for a jam from the start). The learner is not told.
pub struct Jammed<'a> {
    inner: &'a mut dyn Plant,
    component: usize,
    given: Option<f64>,
    value: Option<f64>,
    after_calls: usize,
    calls: usize,
    action: Vec<f64>,
}

impl<'a> Jammed<'a> {
    pub fn new(
        inner: &'a mut dyn Plant,
        component: usize,
        value: Option<f64>,
        after_calls: usize,
    ) -> Self {
        let action = vec![0.0; inner.action_dim()];
        Jammed {
            inner,
            component,
            given: value,
            value,
            after_calls,
            calls: 0,
            action,
        }
    }

    /// The value the component is (or will be) held at; `None` while a jam "where it is"
    /// has not yet happened.
    pub fn value(&self) -> Option<f64> {
        self.value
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
        let Some(&commanded) = action.get(self.component) else {
            return self.inner.execute(action, outcome);
        };
        if self.calls <= self.after_calls {
            if self.calls == self.after_calls && self.value.is_none() {
                self.value = Some(commanded);
            }
            return self.inner.execute(action, outcome);
        }
        let value = *self.value.get_or_insert(commanded);
        self.action.clear();
        self.action.extend_from_slice(action);
        self.action[self.component] = value;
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
        self.value = self.given;
        self.inner.reset();
    }

    fn take_log(&mut self) -> Option<String> {
        self.inner.take_log()
    }
}
