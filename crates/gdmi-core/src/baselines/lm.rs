//! `lm`: Levenberg–Marquardt as MINPACK's `lmdif` does it (Moré 1978, "The
//! Levenberg–Marquardt algorithm: implementation and theory") — the standard black-box
//! least-squares solver, the one SciPy's `least_squares(method="lm")` calls.
//!
//! - Variables in the action's physical units; an `angle` or `sincos` component is free
//!   (no wall: it is wrapped into its range when executed), any other is projected onto
//!   its bounds (and the spec's constraints) when executed, and the solver moves on from
//!   the projected point.
//! - A forward-difference Jacobian, one call per component, each with its own step
//!   `√ε · |x_j|` (`√ε` at 0), as `lmdif` with its default `epsfcn`; at least one
//!   whole step for an action the plant rounds (`Component::quantum`), as a user of
//!   `lmdif` would set `epsfcn` for an integer variable.
//! - Column scaling `D = diag(max over the iterations of ‖J_j‖)` (`mode = 1`).
//! - A trust region on `‖D p‖` of initial radius `factor · ‖D x₀‖`, and the
//!   Levenberg–Marquardt parameter found for it by Moré's safeguarded Newton iteration
//!   (`lmpar`); the radius follows the gain ratio of actual to predicted reduction, with
//!   MINPACK's constants (¼, ¾, 10⁻⁴, and the quadratic interpolation on a bad step).
//! - MINPACK's convergence tests (`ftol`, `xtol`, `gtol`); a run that converges away
//!   from the goal, or spends `max_evaluations`, restarts from a uniformly random action
//!   (reported as `restarts`).
//!
//! The residual is the goal's, in tolerances (`(G′ − G) / tolerance`). When there are
//! fewer residuals than variables (an arm reaching a point with three joints), the
//! Gauss–Newton step is MINPACK's basic solution ([`gauss_newton`]).

use crate::method::{Extras, Method};
use crate::methods::{at_least_one, positive, SettingsError, Validate};
use crate::run::{Ended, Run, Solver};
use crate::trace::CallKind;
use nalgebra::{DMatrix, DVector};
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// The solver's settings: MINPACK's names, SciPy's `least_squares` defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LmSettings {
    /// Relative reduction of the sum of squares below which a descent has converged.
    pub ftol: f64,
    /// Relative change of the scaled variables below which a descent has converged.
    pub xtol: f64,
    /// Cosine between the residual and any Jacobian column below which a descent has
    /// converged (a stationary point).
    pub gtol: f64,
    /// Initial trust radius as a multiple of `‖D x₀‖`.
    pub factor: f64,
    /// Plant calls one descent may spend (Jacobian probes included) before it restarts;
    /// `null` for SciPy's default with a finite-difference Jacobian, 100·n·(n + 1) for n
    /// action components.
    pub max_evaluations: Option<usize>,
}

impl Default for LmSettings {
    fn default() -> Self {
        LmSettings {
            ftol: 1e-8,
            xtol: 1e-8,
            gtol: 1e-8,
            factor: 100.0,
            max_evaluations: None,
        }
    }
}

impl Validate for LmSettings {
    fn validate(&self) -> Result<(), SettingsError> {
        positive("ftol", self.ftol)?;
        positive("xtol", self.xtol)?;
        if !(self.gtol.is_finite() && self.gtol >= 0.0) {
            return Err(SettingsError::new(
                "gtol",
                format!(
                    "setting `gtol`: expected a number at least 0, found {}",
                    self.gtol
                ),
            ));
        }
        positive("factor", self.factor)?;
        match self.max_evaluations {
            Some(m) => at_least_one("max_evaluations", m),
            None => Ok(()),
        }
    }
}

/// The `lm` method.
#[derive(Debug, Clone, Default)]
pub struct Lm {
    pub settings: LmSettings,
}

impl Method for Lm {
    fn name(&self) -> &str {
        "lm"
    }

    fn start<'m>(&'m self, _run: &mut Run<'_>) -> Box<dyn Solver + 'm> {
        Box::new(LmRun {
            settings: &self.settings,
            restarts: 0,
        })
    }
}

struct LmRun<'s> {
    settings: &'s LmSettings,
    restarts: usize,
}

impl Solver for LmRun<'_> {
    /// One descent from a uniformly random action, until it converges (then a restart)
    /// or the run ends.
    fn step(&mut self, run: &mut Run<'_>) -> Result<(), Ended> {
        let n = run.problem.action_dim();
        let components = run.problem.actions.components();
        let start: Vec<f64> = components
            .iter()
            .map(|c| run.rng.gen_range(c.lo..=c.hi))
            .collect();
        descend(self.settings, run, DVector::from_vec(start), n)?;
        self.restarts += 1;
        Ok(())
    }

    fn extras(&self) -> Extras {
        Extras(vec![("restarts", self.restarts)])
    }
}

/// `√ε`: MINPACK's relative forward-difference step with the default `epsfcn`.
const SQRT_EPS: f64 = 1.490_116_119_384_765_6e-8;

/// One descent from `x`; returns when it has converged or spent its evaluations (a
/// restart follows), or with the run.
fn descend(s: &LmSettings, run: &mut Run<'_>, x: DVector<f64>, n: usize) -> Result<(), Ended> {
    let most = s.max_evaluations.unwrap_or(100 * n * (n + 1));
    let mut evaluations = 0;
    let (mut x, mut r) = evaluate(run, &x, CallKind::Proposed)?;
    evaluations += 1;
    let mut fnorm = r.norm();
    let mut diag = DVector::<f64>::zeros(n);
    let mut delta = 0.0;
    let mut first = true;
    let mut par = 0.0;
    loop {
        // The Jacobian by forward differences, each component its own step.
        let mut jac = DMatrix::zeros(r.len(), n);
        for j in 0..n {
            let h = if x[j] == 0.0 {
                SQRT_EPS
            } else {
                SQRT_EPS * x[j].abs()
            };
            let mut probe = x.clone();
            let component = &run.problem.actions.components()[j];
            match component.quantum {
                // A rounded action moves the plant only by whole steps: probe by one,
                // backward at the upper end of its range.
                Some(q) if x[j] + h.max(q) > component.hi => probe[j] -= h.max(q),
                Some(q) => probe[j] += h.max(q),
                None => probe[j] += h,
            }
            let (probe, rh) = evaluate(run, &probe, CallKind::Probe)?;
            evaluations += 1;
            let taken = probe[j] - x[j];
            if taken != 0.0 {
                jac.set_column(j, &((rh - &r) / taken));
            }
        }
        let norms = DVector::from_fn(n, |j, _| jac.column(j).norm());
        if first {
            for j in 0..n {
                diag[j] = if norms[j] == 0.0 { 1.0 } else { norms[j] };
            }
            delta = s.factor * diag.component_mul(&x).norm();
            if delta == 0.0 {
                delta = s.factor;
            }
        }
        // The scaled gradient's largest cosine with the residual: a stationary point.
        if fnorm > 0.0 && s.gtol > 0.0 {
            let g = jac.transpose() * &r;
            let gnorm = (0..n)
                .filter(|&j| norms[j] > 0.0)
                .map(|j| (g[j] / (norms[j] * fnorm)).abs())
                .fold(0.0, f64::max);
            if gnorm <= s.gtol {
                return Ok(());
            }
        }
        for j in 0..n {
            diag[j] = diag[j].max(norms[j]);
        }
        loop {
            let (p, new_par) = lmpar(&jac, &diag, &r, delta, par);
            par = new_par;
            let pnorm = diag.component_mul(&p).norm();
            if first {
                delta = delta.min(pnorm);
            }
            let (x1, r1) = evaluate(run, &(&x + &p), CallKind::Proposed)?;
            evaluations += 1;
            let fnorm1 = r1.norm();
            let actred = if 0.1 * fnorm1 < fnorm {
                1.0 - (fnorm1 / fnorm).powi(2)
            } else {
                -1.0
            };
            let jp = (&jac * &p).norm();
            let temp1 = jp / fnorm;
            let temp2 = par.sqrt() * pnorm / fnorm;
            let prered = temp1 * temp1 + temp2 * temp2 / 0.5;
            let dirder = -(temp1 * temp1 + temp2 * temp2);
            let ratio = if prered != 0.0 { actred / prered } else { 0.0 };
            if ratio <= 0.25 {
                let mut temp = if actred >= 0.0 {
                    0.5
                } else {
                    0.5 * dirder / (dirder + 0.5 * actred)
                };
                if 0.1 * fnorm1 >= fnorm || temp < 0.1 {
                    temp = 0.1;
                }
                delta = temp * delta.min(pnorm / 0.1);
                par /= temp;
            } else if par == 0.0 || ratio >= 0.75 {
                delta = pnorm / 0.5;
                par *= 0.5;
            }
            if ratio >= 1e-4 {
                x = x1;
                r = r1;
                fnorm = fnorm1;
                first = false;
            }
            let xnorm = diag.component_mul(&x).norm();
            let converged = (actred.abs() <= s.ftol && prered <= s.ftol && 0.5 * ratio <= 1.0)
                || delta <= s.xtol * xnorm
                || fnorm == 0.0;
            if converged || evaluations + n >= most {
                return Ok(());
            }
            if ratio >= 1e-4 {
                break;
            }
        }
    }
}

/// Moré's `lmpar`: the step `p = −(JᵀJ + par·D²)⁻¹ Jᵀ r` whose scaled length `‖D p‖` is
/// within a tenth of `delta` (or the Gauss–Newton step, `par = 0`, when that is shorter
/// than 1.1 `delta`), by a safeguarded Newton iteration on `par` from `par0`. Returns the
/// step and `par`.
pub(super) fn lmpar(
    jac: &DMatrix<f64>,
    diag: &DVector<f64>,
    r: &DVector<f64>,
    delta: f64,
    par0: f64,
) -> (DVector<f64>, f64) {
    let n = jac.ncols();
    let jtj = jac.transpose() * jac;
    let jtr = jac.transpose() * r;
    let d2 = diag.component_mul(diag);
    let gauss_newton = gauss_newton(jac, r);
    let dxnorm = diag.component_mul(&gauss_newton).norm();
    if dxnorm <= 1.1 * delta {
        return (gauss_newton, 0.0);
    }
    // The step p(par), φ(par) = ‖D p‖ − delta and φ′(par) = −‖D p‖ wᵀ A⁻¹ w, with
    // A = JᵀJ + par·D² and w = D² p / ‖D p‖; `None` when A is not positive definite.
    let step = |par: f64| -> Option<(DVector<f64>, f64, f64)> {
        let mut a = jtj.clone();
        for j in 0..n {
            a[(j, j)] += par * d2[j];
        }
        let chol = a.cholesky()?;
        let p = -chol.solve(&jtr);
        let norm = diag.component_mul(&p).norm();
        let w = d2.component_mul(&p) / norm.max(1e-300);
        Some((p, norm - delta, -norm * w.dot(&chol.solve(&w))))
    };
    // Bounds: below, 0 (J may be rank deficient); above, ‖(J D⁻¹)ᵀ r‖ / delta.
    let gnorm = DVector::from_fn(n, |j, _| jtr[j] / diag[j]).norm();
    let mut paru = gnorm / delta;
    if paru == 0.0 {
        paru = f64::MIN_POSITIVE / delta.min(0.1);
    }
    let mut parl: f64 = 0.0;
    let mut par = par0.clamp(parl, paru);
    if par == 0.0 {
        par = gnorm / dxnorm;
    }
    let mut best = (gauss_newton, 0.0);
    for _ in 0..10 {
        if par == 0.0 {
            par = (0.001 * paru).max(f64::MIN_POSITIVE);
        }
        let Some((p, phi, slope)) = step(par) else {
            par = (0.5 * (parl + paru)).max(2.0 * par);
            continue;
        };
        best = (p, par);
        if phi.abs() <= 0.1 * delta {
            break;
        }
        if phi > 0.0 {
            parl = parl.max(par);
        } else {
            paru = paru.min(par);
        }
        // Newton on 1/‖D p‖ − 1/delta.
        let correction = if slope != 0.0 {
            -((phi + delta) / delta) * (phi / slope)
        } else {
            0.0
        };
        par = (par + correction).max(parl);
        if !(par > parl && par < paru && par.is_finite()) {
            par = 0.5 * (parl + paru);
        }
    }
    best
}

/// MINPACK's Gauss–Newton step: `−x` for the basic least-squares solution `x` of
/// `J x ≈ r` from the QR factorisation with column pivoting — the components past the
/// factor's rank (the trailing pivots, the columns that add least) held at 0, so that an
/// arm with more joints than goal coordinates moves the ones that matter most.
pub(super) fn gauss_newton(jac: &DMatrix<f64>, r: &DVector<f64>) -> DVector<f64> {
    let n = jac.ncols();
    let qr = jac.clone().col_piv_qr();
    let (q, rr) = (qr.q(), qr.r());
    let k = (0..rr.nrows().min(n))
        .take_while(|&j| rr[(j, j)] != 0.0)
        .count();
    let y = q.transpose() * r;
    let mut z = DVector::zeros(n);
    for i in (0..k).rev() {
        let mut s = y[i];
        for j in i + 1..k {
            s -= rr[(i, j)] * z[j];
        }
        z[i] = s / rr[(i, i)];
    }
    qr.p().inv_permute_rows(&mut z);
    -z
}

/// Executes `x` (physical units) after wrapping its angles and projecting it onto the
/// feasible set; returns the point executed and its residual in tolerances.
fn evaluate(
    run: &mut Run<'_>,
    x: &DVector<f64>,
    kind: CallKind,
) -> Result<(DVector<f64>, DVector<f64>), Ended> {
    let components = run.problem.actions.components();
    let mut action: Vec<f64> = x
        .iter()
        .zip(components)
        .map(|(&v, c)| match c.period() {
            Some(period) => c.lo + (v - c.lo).rem_euclid(period),
            None => v,
        })
        .collect();
    run.project(&mut action)?;
    // The point the solver moves on from: the executed one, its angles unwrapped back
    // next to where the step asked for them (no jump of a period).
    let executed = DVector::from_iterator(
        x.len(),
        action
            .iter()
            .zip(components)
            .zip(x.iter())
            .map(|((&a, c), &v)| match c.period() {
                Some(period) => a + ((v - a) / period).round() * period,
                None => a,
            }),
    );
    run.execute(kind, &action)?;
    if run.is_over() {
        return Err(Ended);
    }
    let r = DVector::from_vec(run.scaled_residual());
    Ok((executed, r))
}
