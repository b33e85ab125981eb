//! The learner: anything that maps an input to an output and learns from (input, target)
//! pairs. The seed notes that GDMI's learner need not be a network; the default is
//! [`crate::Mlp`].

/// A supervised learner used as an inverse model `net(goal, state) -> action`.
pub trait InverseModel: Send {
    fn input_dim(&self) -> usize;
    fn output_dim(&self) -> usize;

    /// The learner's output for `input`. Remembers what [`Self::train_last`] needs.
    fn predict(&mut self, input: &[f64], output: &mut [f64]);

    /// One learning step toward `target` at the input of the last [`Self::predict`] call;
    /// returns the squared error before the step. Saves a forward pass where the caller
    /// has just predicted at that input (GDMI's second pass).
    fn train_last(&mut self, target: &[f64], learning_rate: f64) -> f64;

    /// One learning step toward `target` at `input`; returns the squared error before it.
    fn train(&mut self, input: &[f64], target: &[f64], learning_rate: f64) -> f64 {
        let mut out = vec![0.0; self.output_dim()];
        self.predict(input, &mut out);
        self.train_last(target, learning_rate)
    }

    /// All trainable parameters, flattened (for model files and gradient checks).
    fn params(&self) -> Vec<f64>;

    /// Replaces all trainable parameters; `params` has the length `params()` returns.
    fn set_params(&mut self, params: &[f64]);

    /// Whether the learner knows anything yet: it has been trained since it was drawn,
    /// or given parameters (a model file's, a trained copy's). `gdmi`'s default tries
    /// the learner's correction steps only then (its `learned_steps`).
    fn trained(&self) -> bool;

    /// An independent copy (one per worker, or a snapshot to restart from).
    fn box_clone(&self) -> Box<dyn InverseModel>;
}
