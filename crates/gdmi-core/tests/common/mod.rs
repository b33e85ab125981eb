//! What gdmi-core's integration tests share.

use gdmi_core::MlpConfig;

/// A tanh network with `hidden` hidden layers and a linear output (its sizes set by the
/// problem).
pub fn tanh_learner(hidden: Vec<usize>) -> MlpConfig {
    MlpConfig::tanh(hidden)
}
