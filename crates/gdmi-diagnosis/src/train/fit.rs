//! Fitting the diagnoser's net: minibatch Adam on noise-augmented scenario pairs, with a
//! regression head for the fault magnitudes and a softmax head for the fault set.

use super::DiagnosisSettings;
use crate::noise::NoiseModel;
use crate::scenario::Scenario;
use gdmi_core::learner::InverseModel;
use gdmi_core::mlp::Mlp;
use gdmi_core::rng::Rng;
use rand::seq::SliceRandom;

/// Softmax of `logits`, in place.
pub(crate) fn softmax(logits: &mut [f64]) {
    let top = logits.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut total = 0.0;
    for l in logits.iter_mut() {
        *l = (*l - top).exp();
        total += *l;
    }
    logits.iter_mut().for_each(|l| *l /= total);
}

/// Minibatch Adam on noise-augmented pairs: squared error on the magnitudes, cross-entropy
/// on the fault set. (The net's loss is ½‖out − target‖²; a target of `out − (p − y)` on
/// the class outputs makes its gradient there `p − y`, cross-entropy's.)
#[allow(clippy::too_many_arguments)]
pub(super) fn fit(
    net: &mut Mlp,
    data: &[(Scenario, Vec<f64>)],
    targets: &[(Vec<f64>, usize)],
    noise: &NoiseModel,
    (mean, scale): (&[f64], &[f64]),
    settings: &DiagnosisSettings,
    rng: &mut Rng,
    epochs_done: &dyn Fn(usize),
) {
    if data.is_empty() {
        return;
    }
    let (b1, b2, eps): (f64, f64, f64) = (0.9, 0.999, 1e-8);
    let mut params = net.params();
    let mut m = vec![0.0; params.len()];
    let mut v = vec![0.0; params.len()];
    let mut grad = vec![0.0; params.len()];
    let mut order: Vec<usize> = (0..data.len()).collect();
    let mut input = vec![0.0; mean.len()];
    let n = targets.first().map_or(0, |t| t.0.len());
    let mut out = vec![0.0; net.config().outputs];
    let mut want = vec![0.0; out.len()];
    let mut t: i32 = 0;
    let batch = settings.batch.max(1);
    for epoch in 0..settings.epochs {
        order.shuffle(rng);
        // The step size decays over the last third of the epochs.
        let decay = if 3 * epoch >= 2 * settings.epochs {
            0.1_f64.powf((3.0 * epoch as f64 / settings.epochs as f64) - 2.0)
        } else {
            1.0
        };
        let lr = settings.learning_rate * decay;
        for chunk in order.chunks(batch) {
            grad.iter_mut().for_each(|g| *g = 0.0);
            for &k in chunk {
                let mut y = data[k].1.clone();
                noise.perturb(&mut y, rng);
                for j in 0..y.len() {
                    input[j] = (y[j] - mean[j]) / scale[j];
                }
                net.predict(&input, &mut out);
                let (t, class) = &targets[k];
                want[..n].copy_from_slice(t);
                let mut p = out[n..].to_vec();
                softmax(&mut p);
                for (c, w) in want[n..].iter_mut().enumerate() {
                    let y = if c == *class { 1.0 } else { 0.0 };
                    *w = out[n + c] - (p[c] - y);
                }
                let g = net.gradient(&input, &want);
                grad.iter_mut().zip(&g).for_each(|(a, b)| *a += b);
            }
            t += 1;
            let inv = 1.0 / chunk.len() as f64;
            let (c1, c2) = (1.0 - b1.powi(t), 1.0 - b2.powi(t));
            for i in 0..params.len() {
                let g = grad[i] * inv;
                m[i] = b1 * m[i] + (1.0 - b1) * g;
                v[i] = b2 * v[i] + (1.0 - b2) * g * g;
                params[i] -= lr * (m[i] / c1) / ((v[i] / c2).sqrt() + eps);
            }
            net.set_params(&params);
        }
        epochs_done(epoch + 1);
    }
}
