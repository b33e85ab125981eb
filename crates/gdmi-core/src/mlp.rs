//! The default learner: a small multilayer perceptron on nalgebra, trained by SGD.
//!
//! Written by hand because nets this small (tens of units) are dominated by framework
//! overhead elsewhere; every buffer is allocated once, so a step allocates nothing.

use crate::learner::InverseModel;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// A layer's activation function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Activation {
    Tanh,
    Sigmoid,
    Linear,
}

impl Activation {
    #[inline]
    fn apply(self, z: f64) -> f64 {
        match self {
            Activation::Tanh => tanh(z),
            Activation::Sigmoid => 1.0 / (1.0 + (-z).exp()),
            Activation::Linear => z,
        }
    }

    /// The derivative, written in terms of the activation's output `y`.
    #[inline]
    fn slope(self, y: f64) -> f64 {
        match self {
            Activation::Tanh => 1.0 - y * y,
            Activation::Sigmoid => y * (1.0 - y),
            Activation::Linear => 1.0,
        }
    }
}

/// tanh through one exponential: `(e − 1) / (e + 1)` with `e = exp(2z)`. The activation
/// dominates a forward pass of a net this small, and libm's `tanh` costs three times as
/// much. Within 4e-16 of libm everywhere (absolute error).
#[inline(always)]
fn tanh(z: f64) -> f64 {
    // Beyond ±19.1, tanh is ±1 in double precision.
    let e = exp(2.0 * z.clamp(-19.1, 19.1));
    (e - 1.0) / (e + 1.0)
}

/// e^x for |x| ≤ 38.2 (all `tanh` needs), written so that a loop of them vectorises with
/// plain SSE2: x = n·ln2 + r with |r| ≤ ln2/2, e^r by its Taylor series to degree 12
/// (truncation below 2e-17), 2^n put straight into the exponent bits. Relative error
/// below 4e-16 against libm.
#[inline(always)]
fn exp(x: f64) -> f64 {
    // ln 2 split in two (fdlibm's constants): n·LN2_HI is exact for the n used here.
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    const INV_LN2: f64 = std::f64::consts::LOG2_E;
    // Round to nearest by adding 1.5·2^52: the low bits of the sum then hold n.
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let t = x * INV_LN2 + MAGIC;
    let n = t - MAGIC;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let mut p = 1.0 / 479_001_600.0;
    for c in [
        1.0 / 39_916_800.0,
        1.0 / 3_628_800.0,
        1.0 / 362_880.0,
        1.0 / 40_320.0,
        1.0 / 5_040.0,
        1.0 / 720.0,
        1.0 / 120.0,
        1.0 / 24.0,
        1.0 / 6.0,
        0.5,
        1.0,
        1.0,
    ] {
        p = p * r + c;
    }
    p * f64::from_bits(t.to_bits().wrapping_add(1023) << 52)
}

/// The shape and initialisation of an [`Mlp`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MlpConfig {
    pub inputs: usize,
    pub outputs: usize,
    /// Sizes of the hidden layers, input side first; may be empty (a linear model).
    pub hidden: Vec<usize>,
    pub hidden_activation: Activation,
    pub output_activation: Activation,
    /// Weights start uniform in `±init_scale·sqrt(6 / (fan_in + fan_out))` (Glorot's
    /// range at 1.0); biases start at zero.
    pub init_scale: f64,
}

impl MlpConfig {
    /// A tanh network with `hidden` hidden layers and a linear output, Glorot's start;
    /// its sizes are set by the problem ([`crate::Problem::new`]).
    pub fn tanh(hidden: Vec<usize>) -> Self {
        MlpConfig {
            inputs: 0,
            outputs: 0,
            hidden,
            hidden_activation: Activation::Tanh,
            output_activation: Activation::Linear,
            init_scale: 1.0,
        }
    }
}

#[derive(Clone)]
struct Layer {
    w: DMatrix<f64>,
    b: DVector<f64>,
    activation: Activation,
}

/// A multilayer perceptron with per-layer activations and preallocated buffers.
#[derive(Clone)]
pub struct Mlp {
    config: MlpConfig,
    layers: Vec<Layer>,
    /// `acts[0]` is the input, `acts[k + 1]` the output of layer `k`.
    acts: Vec<DVector<f64>>,
    /// Back-propagated errors, one per layer output.
    deltas: Vec<DVector<f64>>,
    /// Trained since drawn, or given parameters ([`InverseModel::trained`]).
    trained: bool,
}

impl Mlp {
    /// A freshly initialised network, reproducible from `rng`.
    pub fn new(config: &MlpConfig, rng: &mut impl rand::Rng) -> Self {
        let mut sizes = vec![config.inputs];
        sizes.extend(&config.hidden);
        sizes.push(config.outputs);
        let mut layers = Vec::with_capacity(sizes.len() - 1);
        for k in 0..sizes.len() - 1 {
            let (fan_in, fan_out) = (sizes[k], sizes[k + 1]);
            let limit = config.init_scale * (6.0 / (fan_in + fan_out) as f64).sqrt();
            let w = DMatrix::from_fn(fan_out, fan_in, |_, _| rng.gen_range(-limit..=limit));
            let activation = if k + 2 == sizes.len() {
                config.output_activation
            } else {
                config.hidden_activation
            };
            layers.push(Layer {
                w,
                b: DVector::zeros(fan_out),
                activation,
            });
        }
        let acts = sizes.iter().map(|&n| DVector::zeros(n)).collect();
        let deltas = sizes[1..].iter().map(|&n| DVector::zeros(n)).collect();
        Mlp {
            config: config.clone(),
            layers,
            acts,
            deltas,
            trained: false,
        }
    }

    pub fn config(&self) -> &MlpConfig {
        &self.config
    }

    /// Number of trainable parameters.
    pub fn param_count(&self) -> usize {
        self.layers.iter().map(|l| l.w.len() + l.b.len()).sum()
    }

    fn forward(&mut self, input: &[f64]) {
        self.acts[0].copy_from_slice(input);
        for (k, layer) in self.layers.iter().enumerate() {
            let (before, after) = self.acts.split_at_mut(k + 1);
            let (x, y) = (before[k].as_slice(), after[0].as_mut_slice());
            // y = W x + b, column by column of the column-major W: plain loops that the
            // compiler vectorises, without a general gemv's dispatch on nets this small.
            y.copy_from_slice(layer.b.as_slice());
            let rows = y.len();
            for (col, &xj) in layer.w.as_slice().chunks_exact(rows).zip(x) {
                for (yi, &wij) in y.iter_mut().zip(col) {
                    *yi += wij * xj;
                }
            }
            // One loop per activation, so that the tanh loop vectorises.
            match layer.activation {
                Activation::Tanh => y.iter_mut().for_each(|v| *v = tanh(*v)),
                Activation::Sigmoid => y
                    .iter_mut()
                    .for_each(|v| *v = Activation::Sigmoid.apply(*v)),
                Activation::Linear => {}
            }
        }
    }

    /// The gradient of `½‖net(input) − target‖²` with respect to `params()`, by backprop.
    pub fn gradient(&mut self, input: &[f64], target: &[f64]) -> Vec<f64> {
        self.forward(input);
        self.backward(target);
        let mut g = Vec::with_capacity(self.param_count());
        for (k, layer) in self.layers.iter().enumerate() {
            let w_grad = &self.deltas[k] * self.acts[k].transpose();
            debug_assert_eq!(w_grad.shape(), layer.w.shape());
            g.extend(w_grad.iter());
            g.extend(self.deltas[k].iter());
        }
        g
    }

    /// The vector–Jacobian product `vᵀ · ∂net(input)/∂input`, written into `grad` (one
    /// entry per input). With `v` a goal-space error, this is how a distal teacher sends
    /// that error back through a forward model to the actions that caused it.
    pub fn input_gradient(&mut self, input: &[f64], v: &[f64], grad: &mut [f64]) {
        self.forward(input);
        let last = self.layers.len() - 1;
        let act = self.layers[last].activation;
        for ((d, &vi), &y) in self.deltas[last]
            .iter_mut()
            .zip(v)
            .zip(self.acts[last + 1].iter())
        {
            *d = vi * act.slope(y);
        }
        self.propagate_deltas();
        let w = &self.layers[0].w;
        for (i, g) in grad.iter_mut().enumerate() {
            *g = w.column(i).dot(&self.deltas[0]);
        }
    }

    /// Fills `deltas` from the cached forward pass; returns the squared error.
    fn backward(&mut self, target: &[f64]) -> f64 {
        let last = self.layers.len() - 1;
        let out = &self.acts[last + 1];
        let act = self.layers[last].activation;
        let mut sq = 0.0;
        for (i, d) in self.deltas[last].iter_mut().enumerate() {
            let e = out[i] - target[i];
            sq += e * e;
            *d = e * act.slope(out[i]);
        }
        self.propagate_deltas();
        sq
    }

    /// Back-propagates the output layer's delta down to the first layer's.
    fn propagate_deltas(&mut self) {
        let last = self.layers.len() - 1;
        for k in (0..last).rev() {
            let (lower, upper) = self.deltas.split_at_mut(k + 1);
            let (d, up) = (lower[k].as_mut_slice(), upper[0].as_slice());
            // d = Wᵀ δ (one dot product per column of W), times the activation's slope.
            let w = &self.layers[k + 1].w;
            let act = self.layers[k].activation;
            for ((v, col), &y) in d
                .iter_mut()
                .zip(w.as_slice().chunks_exact(w.nrows()))
                .zip(self.acts[k + 1].iter())
            {
                let dot: f64 = col.iter().zip(up).map(|(a, b)| a * b).sum();
                *v = dot * act.slope(y);
            }
        }
    }
}

impl InverseModel for Mlp {
    fn input_dim(&self) -> usize {
        self.config.inputs
    }

    fn output_dim(&self) -> usize {
        self.config.outputs
    }

    fn predict(&mut self, input: &[f64], output: &mut [f64]) {
        self.forward(input);
        output.copy_from_slice(self.acts[self.layers.len()].as_slice());
    }

    fn train_last(&mut self, target: &[f64], learning_rate: f64) -> f64 {
        // A non-finite input or target would poison every weight: learn nothing from it.
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !finite(target) || !finite(self.acts[0].as_slice()) {
            return f64::NAN;
        }
        let sq = self.backward(target);
        for (k, layer) in self.layers.iter_mut().enumerate() {
            // W −= lr · δ aᵀ, column by column; b −= lr · δ.
            let (d, a) = (self.deltas[k].as_slice(), self.acts[k].as_slice());
            let rows = d.len();
            for (col, &aj) in layer.w.as_mut_slice().chunks_exact_mut(rows).zip(a) {
                let scale = learning_rate * aj;
                for (wij, &di) in col.iter_mut().zip(d) {
                    *wij -= scale * di;
                }
            }
            for (bi, &di) in layer.b.iter_mut().zip(d) {
                *bi -= learning_rate * di;
            }
        }
        self.trained = true;
        sq
    }

    fn params(&self) -> Vec<f64> {
        let mut p = Vec::with_capacity(self.param_count());
        for layer in &self.layers {
            p.extend(layer.w.iter());
            p.extend(layer.b.iter());
        }
        p
    }

    fn set_params(&mut self, params: &[f64]) {
        assert_eq!(params.len(), self.param_count(), "parameter count");
        let mut at = 0;
        for layer in &mut self.layers {
            let n = layer.w.len();
            layer.w.as_mut_slice().copy_from_slice(&params[at..at + n]);
            at += n;
            let n = layer.b.len();
            layer.b.as_mut_slice().copy_from_slice(&params[at..at + n]);
            at += n;
        }
        self.trained = true;
    }

    fn trained(&self) -> bool {
        self.trained
    }

    fn box_clone(&self) -> Box<dyn InverseModel> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
#[path = "mlp_tests.rs"]
mod tests;
