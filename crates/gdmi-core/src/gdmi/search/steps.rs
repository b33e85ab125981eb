//! Where an attempt's next point comes from: the learner's correction, the finite
//! differences that measure the secant model, its damped least-squares step, and a
//! restart point; with the coordinate helpers these steps share.

use super::GdmiRun;
use crate::gdmi::Memory;
use crate::numerics::{
    damped_least_squares, difference_probe, from_search, probe_length, to_search, Damping,
};
use crate::problem::Problem;
use crate::run::{Ended, Run};
use crate::trace::CallKind;
use nalgebra::{DMatrix, DVector};
use rand::Rng as _;
use std::borrow::BorrowMut;

impl<M: BorrowMut<Memory>> GdmiRun<'_, M> {
    /// The GDMI correction `A + net(G) − net(G′)` in the learner's codes, as a step in
    /// search coordinates from `base_code`.
    pub(super) fn correction(
        &self,
        run: &mut Run<'_>,
        base_code: &[f64],
        base_outcome: &[f64],
    ) -> Vec<f64> {
        let problem = run.problem;
        let wc = problem.actions.width();
        let mut at_goal = vec![0.0; wc];
        let mut at_outcome = vec![0.0; wc];
        let input = run.learner_input(&self.goal_code);
        run.net.predict(&input, &mut at_goal);
        let input = run.learner_input(base_outcome);
        run.net.predict(&input, &mut at_outcome);
        let components = problem.actions.components();
        let mut action = from_search(components, base_code);
        let mut code = vec![0.0; wc];
        problem.actions.encode(&action, &mut code);
        for ((c, g), o) in code.iter_mut().zip(&at_goal).zip(&at_outcome) {
            *c += g - o;
        }
        problem.actions.decode(&code, &mut action);
        let target = to_search(components, &action, Some(base_code));
        target.iter().zip(base_code).map(|(t, b)| t - b).collect()
    }

    /// The Jacobian at `base_code` by forward differences: one call per component.
    pub(super) fn differences(
        &mut self,
        run: &mut Run<'_>,
        base_code: &[f64],
        measured: &[f64],
    ) -> Result<DMatrix<f64>, Ended> {
        let (wg, wa) = (measured.len(), base_code.len());
        let mut j = DMatrix::zeros(wg, wa);
        for k in 0..wa {
            let component = &run.problem.actions.components()[k];
            let probe =
                difference_probe(base_code, k, probe_length(component, self.settings.probe));
            let (code, outcome_code) = self.call(run, &probe, CallKind::Probe)?;
            let dk = code[k] - base_code[k];
            if dk.abs() > 1e-12 {
                for i in 0..wg {
                    j[(i, k)] = (outcome_code[i] - measured[i]) / dk;
                }
            }
        }
        Ok(j)
    }

    /// The secant model's damped least-squares step, with outcome components whose
    /// bound is met dropped and action components the feasible set holds at a bound
    /// removed (one active-set pass).
    pub(super) fn secant(
        &self,
        run: &mut Run<'_>,
        base_code: &[f64],
        residual: &[f64],
        active: &[bool],
    ) -> Result<Vec<f64>, Ended> {
        let damping = self.settings.damping;
        let mut j = self
            .attempt
            .jacobian
            .clone()
            .expect("measured before a secant step");
        for (i, _) in active.iter().enumerate().filter(|(_, a)| !**a) {
            j.row_mut(i).fill(0.0);
        }
        let mut step = secant_step(&j, residual, damping);
        for _ in 0..2 {
            let trial: Vec<f64> = base_code.iter().zip(&step).map(|(c, d)| c + d).collect();
            let fed = project_code(run, &trial)?;
            let blocked: Vec<usize> = (0..base_code.len())
                .filter(|&k| {
                    (fed[k] - trial[k]).abs() > 1e-9 && (fed[k] - base_code[k]).abs() < 1e-9
                })
                .collect();
            if blocked.is_empty() {
                break;
            }
            for &k in &blocked {
                j.column_mut(k).fill(0.0);
            }
            step = secant_step(&j, residual, damping);
        }
        if self.settings.posture > 0.0 {
            // Home is the centre of every range (0 in search coordinates), for an angle
            // its turn nearest the current one; each action pulled by its weight.
            let components = run.problem.actions.components();
            let centre = from_search(components, &vec![0.0; base_code.len()]);
            let home = to_search(components, &centre, Some(base_code));
            let pull: Vec<f64> = home
                .iter()
                .zip(base_code)
                .zip(components)
                .map(|((h, c), a)| self.settings.posture * a.posture_weight * (h - c))
                .collect();
            for (s, p) in step.iter_mut().zip(null_space_part(&j, &pull, damping)) {
                *s += p;
            }
        }
        Ok(step)
    }

    /// Where a restart begins: a random action, the learner's proposal jittered, or
    /// (with `home`) the home posture jittered twice as much as the first start.
    pub(super) fn restart_code(&self, run: &mut Run<'_>) -> Vec<f64> {
        let problem = run.problem;
        match (self.settings.restart_noise, self.settings.home) {
            (None, Some(noise)) => jittered(run, vec![0.0; problem.action_dim()], 2.0 * noise),
            (None, None) => {
                let action: Vec<f64> = problem
                    .actions
                    .components()
                    .iter()
                    .map(|c| run.rng.gen_range(c.lo..=c.hi))
                    .collect();
                to_search(problem.actions.components(), &action, None)
            }
            (Some(size), _) => {
                let mut code = vec![0.0; problem.actions.width()];
                let input = run.learner_input(&self.goal_code);
                run.net.predict(&input, &mut code);
                jittered(run, search_of_code(problem, &code), size)
            }
        }
    }
}

/// `at` (search coordinates) plus Gaussian noise of standard deviation `noise` in each
/// coordinate; from `at` all 0, the home posture (every action at the centre of its
/// range) jittered.
pub(super) fn jittered(run: &mut Run<'_>, mut at: Vec<f64>, noise: f64) -> Vec<f64> {
    for c in &mut at {
        let n: f64 = rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut *run.rng);
        *c += noise * n;
    }
    at
}

/// `k` orthonormal directions (at most one per component): `towards`'s own, unless it
/// is zero, then Gaussian random ones made orthogonal to those before (Gram–Schmidt).
pub(super) fn directions(run: &mut Run<'_>, towards: &[f64], k: usize) -> Vec<Vec<f64>> {
    let n = towards.len();
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(k.min(n));
    let mut candidate = towards.to_vec();
    while out.len() < k.min(n) {
        for d in &out {
            let dot: f64 = candidate.iter().zip(d).map(|(c, x)| c * x).sum();
            for (c, x) in candidate.iter_mut().zip(d) {
                *c -= dot * x;
            }
        }
        let norm = candidate.iter().map(|c| c * c).sum::<f64>().sqrt();
        if norm > 1e-9 {
            out.push(candidate.iter().map(|c| c / norm).collect());
        }
        candidate = jittered(run, vec![0.0; n], 1.0);
    }
    out
}

/// ∂(search coordinates of net(g ‖ state)) / ∂g at the goal code `g`, by central
/// differences of the learner (no plant calls); `near` unwraps angles.
pub(super) fn net_inverse_jacobian(
    problem: &Problem,
    net: &mut dyn crate::InverseModel,
    g: &[f64],
    state: &[f64],
    near: &[f64],
) -> DMatrix<f64> {
    let h = 1e-4;
    let mut b = DMatrix::zeros(near.len(), g.len());
    let mut out = vec![0.0; net.output_dim()];
    let mut at = |gg: &[f64], net: &mut dyn crate::InverseModel| {
        let input: Vec<f64> = gg.iter().chain(state).copied().collect();
        net.predict(&input, &mut out);
        let mut action = vec![0.0; problem.action_dim()];
        problem.actions.decode(&out, &mut action);
        to_search(problem.actions.components(), &action, Some(near))
    };
    for j in 0..g.len() {
        let mut up = g.to_vec();
        up[j] += h;
        let mut down = g.to_vec();
        down[j] -= h;
        let (a, z) = (at(&up, net), at(&down, net));
        for i in 0..near.len() {
            b[(i, j)] = (a[i] - z[i]) / (2.0 * h);
        }
    }
    b
}

/// Search coordinates of the action the learner's output `code` stands for.
pub(super) fn search_of_code(problem: &Problem, code: &[f64]) -> Vec<f64> {
    let mut action = vec![0.0; problem.action_dim()];
    problem.actions.decode(code, &mut action);
    to_search(problem.actions.components(), &action, None)
}

/// The feasible point nearest to `at`, in search coordinates next to `at`; a failed
/// projection ends the run.
pub(super) fn project_code(run: &mut Run<'_>, at: &[f64]) -> Result<Vec<f64>, Ended> {
    let components = run.problem.actions.components();
    let mut action = from_search(components, at);
    run.project(&mut action)?;
    Ok(to_search(components, &action, Some(at)))
}

/// The Levenberg damping of the secant model `j`'s steps: `damping` times the mean
/// squared row norm of `j`.
fn levenberg(j: &DMatrix<f64>, damping: f64) -> Damping {
    let m = j.nrows();
    Damping::Levenberg(damping * ((j * j.transpose()).trace().abs().max(1e-12) / m as f64))
}

/// The part of `v` that the secant model `j` says leaves the outcome unchanged,
/// `(I − Jᵀ(JJᵀ + μI)⁻¹J)·v`: `v` plus the damped step that undoes its modelled
/// effect `J v` (with the secant step's own damping), so that a pull toward home moves
/// the redundant joints and not the outcome (Liégeois' redundancy resolution). Zero
/// where the damped system cannot be solved.
fn null_space_part(j: &DMatrix<f64>, v: &[f64], damping: f64) -> Vec<f64> {
    let effect = j * DVector::from_column_slice(v);
    match damped_least_squares(j, effect.as_slice(), levenberg(j, damping), None) {
        Some(undo) => v.iter().zip(undo.iter()).map(|(a, b)| a + b).collect(),
        None => vec![0.0; v.len()],
    }
}

/// The damped least-squares step toward removing `residual` (goal − outcome, in search
/// coordinates) under the linear model `j`, with [`levenberg`] damping; the plain
/// gradient step `Jᵀ r` when the system is singular.
fn secant_step(j: &DMatrix<f64>, residual: &[f64], damping: f64) -> Vec<f64> {
    let r: Vec<f64> = residual.iter().map(|v| -v).collect();
    match damped_least_squares(j, &r, levenberg(j, damping), None) {
        Some(step) => step.iter().copied().collect(),
        None => (j.transpose() * DVector::from_column_slice(residual))
            .iter()
            .copied()
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::null_space_part;
    use nalgebra::{DMatrix, DVector};

    /// The pull toward home keeps only what the model says leaves the outcome as it is:
    /// its modelled effect is (nearly) nothing, and a pull already in the null space
    /// passes (nearly) unchanged.
    #[test]
    fn the_null_space_part_has_no_modelled_effect_and_keeps_a_null_direction() {
        let j = DMatrix::from_row_slice(2, 4, &[1.0, 0.5, -0.3, 0.2, 0.0, 1.0, 0.4, -0.7]);
        let v = [0.3, -0.2, 0.5, 0.1];
        let p = null_space_part(&j, &v, 1e-6);
        let effect = &j * DVector::from_column_slice(&p);
        assert!(effect.norm() < 1e-5, "{effect}");
        assert!(DVector::from_column_slice(&p).norm() > 0.1, "{p:?}");
        // The exact null-space part of `v`, by the pseudo-inverse, passes unchanged.
        let v = DVector::from_column_slice(&v);
        let pinv = j.clone().pseudo_inverse(1e-12).unwrap();
        let null = &v - &pinv * (&j * &v);
        let kept = null_space_part(&j, null.as_slice(), 1e-6);
        for (a, b) in kept.iter().zip(null.iter()) {
            assert!((a - b).abs() < 1e-5, "{kept:?} against {null}");
        }
        // And `p` is that part.
        for (a, b) in p.iter().zip(null.iter()) {
            assert!((a - b).abs() < 1e-5, "{p:?} against {null}");
        }
    }
}
