//! `learner:`: the inverse model's shape (a small MLP).

use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::raw::{LearnerKind, RawActivation, RawLearner};
use gdmi_core::{Activation, MlpConfig};

impl Checker<'_> {
    pub(crate) fn learner(&self, raw: &RawLearner) -> R<MlpConfig> {
        let at = FieldPath::root().key("learner");
        match raw.kind.unwrap_or(LearnerKind::Mlp) {
            LearnerKind::Mlp => {}
        }
        let hidden = raw.hidden.clone().unwrap_or_else(|| vec![30]);
        if let Some(i) = hidden.iter().position(|&h| h == 0) {
            return Err(self.err(
                &at.key("hidden").index(i),
                "expected a layer size of at least 1",
            ));
        }
        let act = |a: Option<RawActivation>, default| match a {
            None => default,
            Some(RawActivation::Tanh) => Activation::Tanh,
            Some(RawActivation::Sigmoid) => Activation::Sigmoid,
            Some(RawActivation::Linear) => Activation::Linear,
        };
        let init_scale = match raw.init_scale {
            Some(v) => self.positive(&at.key("init_scale"), v)?,
            None => 1.0,
        };
        Ok(MlpConfig {
            inputs: 0,
            outputs: 0,
            hidden,
            hidden_activation: act(raw.activation, Activation::Tanh),
            output_activation: act(raw.output, Activation::Linear),
            init_scale,
        })
    }
}
