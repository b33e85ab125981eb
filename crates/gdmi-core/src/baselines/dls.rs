//! `dls`: damped least squares (Levenberg–Marquardt) on a finite-difference Jacobian —
//! the classical answer to "why not just a solver?". It learns nothing between goals and
//! ignores the learner.
//!
//! Actions are handled in normalised units (each component's range onto [-1, 1], as the
//! network codes it), the residual in tolerances (`(G′ − G) / tolerance`, so the goal is
//! reached when every residual is within ±1). One Jacobian costs n probe calls beside the
//! current point; every trial step costs one call. Steps are damped (Nielsen's update of
//! the damping), bounded by a trust radius, and computed with the components that sit on
//! a bound and push outward held fixed, so that joint limits do not slow it to a crawl.
//! When the damping grows without an improvement, the steps become tiny, or progress
//! stays below 1 % a step, the run restarts from a uniformly random action (restarts are
//! reported as the result's `jolts`).

use super::Tally;
use crate::encoding::Component;
use crate::method::{GoalOutcome, GoalResult, Method, SolveContext};
use crate::trace::CallKind;
use nalgebra::{DMatrix, DVector};
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// The solver's settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DlsSettings {
    /// Forward-difference step, in normalised action units.
    pub fd_step: f64,
    /// Initial damping, relative to the mean diagonal of JᵀJ.
    pub damping: f64,
    /// Damping is multiplied by this after a rejected step...
    pub damping_up: f64,
    /// ...and divided by up to this after an accepted one (as far as the linear model
    /// predicted the improvement).
    pub damping_down: f64,
    /// Longest step, in normalised action units: the largest radius of a trust region
    /// that halves after a rejected step and doubles after a well-predicted one.
    pub max_step: f64,
    /// Rejected steps in a row before a restart.
    pub rejections: usize,
    /// Steps shorter than this (normalised units) count as a stall.
    pub min_step: f64,
    /// A restart after `slow_steps` accepted steps in a row that each improve the cost
    /// by less than the fraction `min_improvement`.
    pub min_improvement: f64,
    pub slow_steps: usize,
}

impl Default for DlsSettings {
    fn default() -> Self {
        DlsSettings {
            fd_step: 1e-6,
            damping: 1e-3,
            damping_up: 4.0,
            damping_down: 3.0,
            max_step: 0.5,
            rejections: 8,
            min_step: 1e-9,
            min_improvement: 0.01,
            slow_steps: 3,
        }
    }
}

/// The `dls` method.
#[derive(Debug, Clone, Default)]
pub struct Dls {
    pub settings: DlsSettings,
}

impl Method for Dls {
    fn name(&self) -> &str {
        "dls"
    }

    fn solve(&self, ctx: &mut SolveContext<'_>, goal: &[f64]) -> GoalResult {
        let mut run = DlsRun::new(ctx, goal);
        let end = run.run(&self.settings, ctx);
        let restarts = run.restarts;
        run.tally.finish(end, restarts)
    }
}

/// Why an inner search gave up: restart from a random action.
struct Stall;

struct DlsRun {
    tally: Tally,
    n: usize,
    /// The current point (normalised, feasible), its action and residual.
    x: DVector<f64>,
    action: Vec<f64>,
    r: DVector<f64>,
    restarts: usize,
}

/// Ends the run when a call ends it.
macro_rules! call {
    ($run:expr, $ctx:expr, $x:expr, $kind:expr) => {
        match $run.evaluate($ctx, $x, $kind) {
            Ok(r) => r,
            Err(end) => return Ok(end),
        }
    };
}

impl DlsRun {
    fn new(ctx: &mut SolveContext<'_>, goal: &[f64]) -> Self {
        let n = ctx.problem.action_dim();
        DlsRun {
            tally: Tally::new(ctx.problem, goal),
            n,
            x: DVector::zeros(n),
            action: vec![0.0; n],
            r: DVector::zeros(ctx.problem.goal_dim()),
            restarts: 0,
        }
    }

    fn run(&mut self, s: &DlsSettings, ctx: &mut SolveContext<'_>) -> GoalOutcome {
        loop {
            match self.descend(s, ctx) {
                Ok(end) => return end,
                Err(Stall) => self.restarts += 1,
            }
        }
    }

    /// One descent from a uniformly random start, until the run ends or it stalls.
    fn descend(
        &mut self,
        s: &DlsSettings,
        ctx: &mut SolveContext<'_>,
    ) -> Result<GoalOutcome, Stall> {
        let start = DVector::from_fn(self.n, |_, _| ctx.rng.gen_range(-1.0..=1.0));
        let (x, r) = call!(self, ctx, &start, CallKind::Proposed);
        self.x = x;
        self.r = r;
        let m = self.r.len();
        let mut lambda = s.damping;
        let mut radius = s.max_step;
        let mut slow = 0;
        loop {
            // The Jacobian, by forward differences (backward at the upper bound).
            let mut jac = DMatrix::zeros(m, self.n);
            for j in 0..self.n {
                let mut probe = self.x.clone();
                probe[j] += if probe[j] + s.fd_step > 1.0 {
                    -s.fd_step
                } else {
                    s.fd_step
                };
                let (probe, r) = call!(self, ctx, &probe, CallKind::Probe);
                let h = probe[j] - self.x[j];
                if h != 0.0 {
                    jac.set_column(j, &((r - &self.r) / h));
                }
            }
            let jtj = jac.transpose() * &jac;
            let scale = (jtj.trace() / self.n as f64).max(1e-12);
            let gradient = jac.transpose() * &self.r;
            let cost = self.r.norm_squared();
            let mut rejected = 0;
            loop {
                let Some(mut step) = damped_step(&jtj, &gradient, lambda * scale, &self.x) else {
                    // Not positive definite (an overflowing Jacobian): damp harder, and
                    // count it as a rejection so that the run always moves on.
                    lambda *= s.damping_up;
                    rejected += 1;
                    if rejected >= s.rejections {
                        return Err(Stall);
                    }
                    continue;
                };
                let len = step.norm();
                if len.is_nan() || len < s.min_step {
                    return Err(Stall);
                }
                if len > radius {
                    step *= radius / len;
                }
                let predicted = cost - (&self.r + &jac * &step).norm_squared();
                let trial = &self.x + step;
                let (x, r) = call!(self, ctx, &trial, CallKind::Proposed);
                let new_cost = r.norm_squared();
                if new_cost < cost {
                    slow = if new_cost > (1.0 - s.min_improvement) * cost {
                        slow + 1
                    } else {
                        0
                    };
                    // Nielsen's rule: relax the damping as far as the linear model
                    // predicted the improvement well.
                    let rho = (cost - new_cost) / predicted.max(f64::MIN_POSITIVE);
                    lambda *= (1.0 - (2.0 * rho - 1.0).powi(3)).max(1.0 / s.damping_down);
                    lambda = lambda.max(1e-12);
                    if rho > 0.75 {
                        radius = (2.0 * radius).min(s.max_step);
                    }
                    self.x = x;
                    self.r = r;
                    break;
                }
                lambda *= s.damping_up;
                radius = 0.5 * radius.min(len);
                rejected += 1;
                if rejected >= s.rejections {
                    return Err(Stall);
                }
            }
            if slow >= s.slow_steps {
                return Err(Stall);
            }
        }
    }

    /// Executes the point `x` (normalised) after projecting it into the feasible set;
    /// returns the feasible point and its residual in tolerances, or how the run ended.
    fn evaluate(
        &mut self,
        ctx: &mut SolveContext<'_>,
        x: &DVector<f64>,
        kind: CallKind,
    ) -> Result<(DVector<f64>, DVector<f64>), GoalOutcome> {
        let components = ctx.problem.actions.components();
        for ((a, c), &u) in self.action.iter_mut().zip(components).zip(x.iter()) {
            *a = from_unit(c, u);
        }
        ctx.projector.project(&mut self.action)?;
        let feasible = DVector::from_iterator(
            self.n,
            self.action
                .iter()
                .zip(components)
                .map(|(&a, c)| to_unit(c, a)),
        );
        let action = self.action.clone();
        if let Some(end) = self.tally.call(ctx, &action, kind) {
            return Err(end);
        }
        let goal = &self.tally.goal;
        let r = DVector::from_iterator(
            goal.len(),
            self.tally
                .outcome()
                .iter()
                .zip(goal)
                .zip(&ctx.problem.goal)
                .map(|((&o, &g), c)| c.scaled_residual(g, o)),
        );
        Ok((feasible, r))
    }
}

/// The damped Gauss–Newton step `−(JᵀJ + μI)⁻¹ Jᵀr`, with the components that sit on
/// a bound of the box and would leave it held fixed (an active set): the projection
/// would cancel their part of the step, and the others must make up for it.
fn damped_step(
    jtj: &DMatrix<f64>,
    gradient: &DVector<f64>,
    mu: f64,
    x: &DVector<f64>,
) -> Option<DVector<f64>> {
    let n = x.len();
    let mut held = vec![false; n];
    loop {
        let mut damped = jtj.clone();
        let mut g = gradient.clone();
        for j in 0..n {
            if held[j] {
                damped.row_mut(j).fill(0.0);
                damped.column_mut(j).fill(0.0);
                damped[(j, j)] = 1.0;
                g[j] = 0.0;
            } else {
                damped[(j, j)] += mu;
            }
        }
        let step = -damped.cholesky()?.solve(&g);
        let mut changed = false;
        for j in 0..n {
            let leaves =
                (x[j] >= 1.0 - 1e-12 && step[j] > 0.0) || (x[j] <= -1.0 + 1e-12 && step[j] < 0.0);
            if leaves && !held[j] {
                held[j] = true;
                changed = true;
            }
        }
        if !changed || held.iter().all(|&h| h) {
            return Some(step);
        }
    }
}

/// A physical action component to normalised units: its code when it is one unit wide
/// (linear, angle, log), else its range mapped linearly onto [-1, 1].
fn to_unit(c: &Component, a: f64) -> f64 {
    if c.encoding.width() == 1 {
        let mut u = [0.0];
        c.encode(a, &mut u);
        u[0]
    } else {
        2.0 * (a - c.lo) / c.span() - 1.0
    }
}

fn from_unit(c: &Component, u: f64) -> f64 {
    if c.encoding.width() == 1 {
        c.decode(&[u])
    } else {
        c.lo + (u + 1.0) * 0.5 * c.span()
    }
}
