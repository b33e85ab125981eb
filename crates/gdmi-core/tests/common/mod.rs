//! What gdmi-core's integration tests share.

use gdmi_core::{Activation, MlpConfig};

/// A tanh network with `hidden` hidden layers and a linear output (its sizes set by the
/// problem).
pub fn tanh_learner(hidden: Vec<usize>) -> MlpConfig {
    MlpConfig {
        inputs: 0,
        outputs: 0,
        hidden,
        hidden_activation: Activation::Tanh,
        output_activation: Activation::Linear,
        init_scale: 1.0,
    }
}
