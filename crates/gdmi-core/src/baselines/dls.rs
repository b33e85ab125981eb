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
//! reported as the result's `restarts`).

use crate::encoding::Component;
use crate::method::{Extras, Method};
use crate::methods::{at_least_one, non_negative, positive, SettingsError, Validate};
use crate::numerics::{damped_least_squares, difference_probe, probe_length, Bounds, Damping};
use crate::run::{Ended, Run, Solver};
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

impl Validate for DlsSettings {
    fn validate(&self) -> Result<(), SettingsError> {
        positive("fd_step", self.fd_step)?;
        positive("damping", self.damping)?;
        above_one("damping_up", self.damping_up)?;
        above_one("damping_down", self.damping_down)?;
        positive("max_step", self.max_step)?;
        at_least_one("rejections", self.rejections)?;
        non_negative("min_step", self.min_step)?;
        if !(0.0..1.0).contains(&self.min_improvement) {
            return Err(SettingsError::new(
                "min_improvement",
                format!(
                    "setting `min_improvement`: expected a fraction in [0, 1), found {}",
                    self.min_improvement
                ),
            ));
        }
        at_least_one("slow_steps", self.slow_steps)
    }
}

/// `key` must be a factor greater than 1.
fn above_one(key: &str, v: f64) -> Result<(), SettingsError> {
    if v.is_finite() && v > 1.0 {
        Ok(())
    } else {
        Err(SettingsError::new(
            key,
            format!("setting `{key}`: expected a factor greater than 1, found {v}"),
        ))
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

    fn start<'m>(&'m self, run: &mut Run<'_>) -> Box<dyn Solver + 'm> {
        let n = run.problem.action_dim();
        Box::new(DlsRun {
            settings: &self.settings,
            n,
            x: DVector::zeros(n),
            action: vec![0.0; n],
            r: DVector::zeros(run.problem.goal_dim()),
            restarts: 0,
        })
    }
}

/// How a descent ended: the run is over, or it stalled (restart from a random action).
enum Stop {
    Ended,
    Stall,
}

impl From<Ended> for Stop {
    fn from(_: Ended) -> Self {
        Stop::Ended
    }
}

struct DlsRun<'s> {
    settings: &'s DlsSettings,
    n: usize,
    /// The current point (normalised, feasible), its action and residual.
    x: DVector<f64>,
    action: Vec<f64>,
    r: DVector<f64>,
    restarts: usize,
}

impl Solver for DlsRun<'_> {
    /// One descent from a uniformly random start, until the run ends or it stalls.
    fn step(&mut self, run: &mut Run<'_>) -> Result<(), Ended> {
        match self.descend(run) {
            Err(Stop::Ended) => Err(Ended),
            Err(Stop::Stall) => {
                self.restarts += 1;
                Ok(())
            }
        }
    }

    fn extras(&self) -> Extras {
        Extras(vec![("restarts", self.restarts)])
    }
}

impl DlsRun<'_> {
    /// One descent; it ends only by a stall or with the run.
    fn descend(&mut self, run: &mut Run<'_>) -> Result<std::convert::Infallible, Stop> {
        let s = self.settings;
        let start = DVector::from_fn(self.n, |_, _| run.rng.gen_range(-1.0..=1.0));
        let (x, r) = self.evaluate(run, &start, CallKind::Proposed)?;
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
                let h = probe_length(&run.problem.actions.components()[j], s.fd_step);
                let probe = DVector::from_vec(difference_probe(self.x.as_slice(), j, h));
                let (probe, r) = self.evaluate(run, &probe, CallKind::Probe)?;
                let h = probe[j] - self.x[j];
                if h != 0.0 {
                    jac.set_column(j, &((r - &self.r) / h));
                }
            }
            let jtj = jac.transpose() * &jac;
            let scale = (jtj.trace() / self.n as f64).max(1e-12);
            let bounds = vec![(-1.0, 1.0); self.n];
            let cost = self.r.norm_squared();
            let mut rejected = 0;
            loop {
                let within = Bounds {
                    x: self.x.as_slice(),
                    bounds: &bounds,
                };
                let damping = Damping::Levenberg(lambda * scale);
                let Some(mut step) =
                    damped_least_squares(&jac, self.r.as_slice(), damping, Some(within))
                else {
                    // Not positive definite (an overflowing Jacobian): damp harder, and
                    // count it as a rejection so that the run always moves on.
                    lambda *= s.damping_up;
                    rejected += 1;
                    if rejected >= s.rejections {
                        return Err(Stop::Stall);
                    }
                    continue;
                };
                let len = step.norm();
                if len.is_nan() || len < s.min_step {
                    return Err(Stop::Stall);
                }
                if len > radius {
                    step *= radius / len;
                }
                let predicted = cost - (&self.r + &jac * &step).norm_squared();
                let trial = &self.x + step;
                let (x, r) = self.evaluate(run, &trial, CallKind::Proposed)?;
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
                    return Err(Stop::Stall);
                }
            }
            if slow >= s.slow_steps {
                return Err(Stop::Stall);
            }
        }
    }

    /// Executes the point `x` (normalised) after projecting it into the feasible set;
    /// returns the feasible point and its residual in tolerances.
    fn evaluate(
        &mut self,
        run: &mut Run<'_>,
        x: &DVector<f64>,
        kind: CallKind,
    ) -> Result<(DVector<f64>, DVector<f64>), Ended> {
        let components = run.problem.actions.components();
        for ((a, c), &u) in self.action.iter_mut().zip(components).zip(x.iter()) {
            *a = from_unit(c, u);
        }
        run.project(&mut self.action)?;
        let feasible = DVector::from_iterator(
            self.n,
            self.action
                .iter()
                .zip(components)
                .map(|(&a, c)| to_unit(c, a)),
        );
        run.execute(kind, &self.action)?;
        if run.is_over() {
            return Err(Ended);
        }
        let r = DVector::from_vec(run.scaled_residual());
        Ok((feasible, r))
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
