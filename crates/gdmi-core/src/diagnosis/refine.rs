//! Refinement of fault hypotheses on the plant: Levenberg–Marquardt on the noise-scaled
//! residual over each hypothesis's faulty causes, all hypotheses started, then the calls
//! left spent on whichever currently explains the symptoms best. Every point simulated
//! is first projected onto the feasible set (the ranges and any constraint rows, such as
//! a fault budget), and the fit moves to the projected point: steps, finite-difference
//! probes and starts alike stay feasible.

use super::diagnose::{start_fraction, Candidate};
use super::noise::NoiseModel;
use super::scenario::{self, fraction, from_fraction};
use super::simulate::simulate;
use super::train::log_prior;
use crate::encoding::Component;
use crate::method::SolveContext;
use nalgebra::{DMatrix, DVector};

/// Finite-difference step, as a fraction of a cause's range.
const STEP: f64 = 0.02;

/// One hypothesis being fitted: its causes' signed range fractions and what the plant
/// said at the best point so far.
struct Fit {
    faulty: Vec<usize>,
    bounds: Vec<(f64, f64)>,
    x: Vec<f64>,
    /// Every cause's value at `x`, as simulated (projected onto the feasible set).
    v: Vec<f64>,
    r: Option<DVector<f64>>,
    jac: Option<DMatrix<f64>>,
    lambda: f64,
    rejects: usize,
    calls: usize,
    done: bool,
}

struct Plant<'a, 'c> {
    ctx: &'a mut SolveContext<'c>,
    causes: &'a [Component],
    std: &'a [f64],
    symptoms: &'a [f64],
    left: usize,
}

impl Plant<'_, '_> {
    /// The noise-scaled residual at `x` for the causes `faulty`; one counted call. The
    /// machine is projected onto the feasible set first: `x` becomes the projected point's
    /// fractions, and every cause's simulated value is returned with the residual.
    fn residual(
        &mut self,
        faulty: &[usize],
        x: &mut [f64],
        calls: &mut usize,
    ) -> Option<(DVector<f64>, Vec<f64>)> {
        if self.left == 0 {
            return None;
        }
        self.left -= 1;
        let mut v = values(self.causes, faulty, x);
        let y = simulate(self.ctx, &mut v, Some(self.symptoms), calls).ok()?;
        for (slot, &i) in x.iter_mut().zip(faulty) {
            *slot = fraction(&self.causes[i], v[i]);
        }
        let r = DVector::from_iterator(
            y.len(),
            y.iter()
                .zip(self.symptoms)
                .zip(self.std)
                .map(|((a, b), s)| (a - b) / s),
        );
        Some((r, v))
    }

    /// Whether the machine with the causes `faulty` at `x` is feasible as it is.
    fn feasible(&self, faulty: &[usize], x: &[f64]) -> bool {
        self.ctx
            .projector
            .contains(&values(self.causes, faulty, x), 0.0)
    }
}

fn values(causes: &[Component], faulty: &[usize], x: &[f64]) -> Vec<f64> {
    let mut v = scenario::nominal(causes);
    for (&i, &f) in faulty.iter().zip(x) {
        v[i] = from_fraction(&causes[i], f);
    }
    v
}

impl Fit {
    fn new(causes: &[Component], faulty: Vec<usize>, x: Vec<f64>) -> Self {
        Fit {
            bounds: faulty
                .iter()
                .map(|&i| {
                    // A cause declared faulty is at least the smallest fault magnitude
                    // away from healthy, as the scenario prior says, when its range lies
                    // on one side of healthy (else either side is open to it).
                    let (lo, hi) = (
                        fraction(&causes[i], causes[i].lo),
                        fraction(&causes[i], causes[i].hi),
                    );
                    let least = scenario::MAGNITUDE.0;
                    if lo >= 0.0 {
                        (least * hi, hi)
                    } else if hi <= 0.0 {
                        (lo, least * lo)
                    } else {
                        (lo, hi)
                    }
                })
                .collect(),
            v: values(causes, &faulty, &x),
            faulty,
            x,
            r: None,
            jac: None,
            lambda: 1e-3,
            rejects: 0,
            calls: 0,
            done: false,
        }
    }

    /// The first call: the residual at the start, projected onto the feasible set.
    fn start(&mut self, plant: &mut Plant<'_, '_>) {
        let mut x = self.x.clone();
        if let Some((r, v)) = plant.residual(&self.faulty, &mut x, &mut self.calls) {
            self.x = x;
            self.v = v;
            self.r = Some(r);
        }
        self.done = self.r.is_none();
    }

    fn chi2(&self) -> f64 {
        self.r.as_ref().map_or(f64::INFINITY, |r| r.norm_squared())
    }

    /// Laplace's approximation of the hypothesis's log evidence: its prior, the fit, and
    /// an Occam factor per fitted magnitude (the posterior's spread over the prior's,
    /// uniform over [0.05, 1] of the range), so that a cause that only fits the noise
    /// does not win.
    fn score(&self, n: usize) -> f64 {
        let occam: f64 = self.jac.as_ref().map_or(0.0, |j| {
            nalgebra::SymmetricEigen::new(j.transpose() * j)
                .eigenvalues
                .iter()
                .map(|&l| {
                    (0.5 * (std::f64::consts::TAU / l.max(1e-300)).ln() - 0.95_f64.ln()).min(0.0)
                })
                .sum()
        });
        log_prior(self.faulty.len(), n) + occam - 0.5 * self.chi2()
    }

    /// One Levenberg–Marquardt iteration: a finite-difference Jacobian when there is
    /// none (or after two rejected steps), then one trial step; Broyden's update of the
    /// Jacobian along each accepted step.
    fn iterate(&mut self, plant: &mut Plant<'_, '_>) {
        let k = self.faulty.len();
        let Some(r) = self.r.clone() else {
            self.done = true;
            return;
        };
        if self.jac.is_none() || self.rejects >= 2 {
            if plant.left < k + 1 {
                self.done = true;
                return;
            }
            let mut j = DMatrix::zeros(r.len(), k);
            for c in 0..k {
                // Forward, unless that leaves the range or the feasible set (then
                // backward); a probe projected back divides by the step actually taken.
                let step = |h: f64| {
                    let mut xh = self.x.clone();
                    xh[c] += h;
                    xh
                };
                let up = self.x[c] + STEP <= self.bounds[c].1;
                let mut xh = if up && plant.feasible(&self.faulty, &step(STEP)) {
                    step(STEP)
                } else if plant.feasible(&self.faulty, &step(-STEP)) {
                    step(-STEP)
                } else {
                    step(if up { STEP } else { -STEP })
                };
                match plant.residual(&self.faulty, &mut xh, &mut self.calls) {
                    Some((rh, _)) => {
                        let h = xh[c] - self.x[c];
                        if h.abs() > 1e-9 {
                            j.set_column(c, &((rh - &r) / h));
                        }
                    }
                    None => {
                        self.done = true;
                        return;
                    }
                }
            }
            self.jac = Some(j);
            self.rejects = 0;
        }
        let j = self.jac.clone().expect("a Jacobian");
        let jtj = j.transpose() * &j;
        let g = j.transpose() * &r;
        let mut a = jtj.clone();
        for d in 0..k {
            a[(d, d)] += self.lambda * (jtj[(d, d)] + 1e-6);
        }
        let Some(step) = a.lu().solve(&(-&g)) else {
            self.done = true;
            return;
        };
        let mut trial: Vec<f64> = self
            .x
            .iter()
            .zip(step.iter())
            .zip(&self.bounds)
            .map(|((v, s), (lo, hi))| (v + s).clamp(*lo, *hi))
            .collect();
        let moved =
            |trial: &[f64]| -> Vec<f64> { trial.iter().zip(&self.x).map(|(t, v)| t - v).collect() };
        if moved(&trial).iter().map(|m| m * m).sum::<f64>() < 1e-10 {
            self.done = true;
            return;
        }
        let result = plant.residual(&self.faulty, &mut trial, &mut self.calls);
        // The step actually taken: the trial projected onto the feasible set.
        let moved = moved(&trial);
        match result {
            Some((rt, v)) if rt.norm_squared() < r.norm_squared() && dx_nonzero(&moved) => {
                let gain = r.norm_squared() - rt.norm_squared();
                let dx = DVector::from_vec(moved);
                let jd = &j * &dx;
                let upd = (&rt - &r - jd) * dx.transpose() / dx.norm_squared();
                self.jac = Some(j + upd);
                self.x = trial;
                self.v = v;
                self.r = Some(rt);
                self.lambda = (self.lambda / 3.0).max(1e-7);
                self.rejects = 0;
                // Converged when a step gains less than a hundredth of a noise unit.
                if gain < 1e-2 {
                    self.done = true;
                }
            }
            _ => {
                self.lambda *= 4.0;
                self.rejects += 1;
                if self.lambda > 1e6 {
                    self.done = true;
                }
            }
        }
    }
}

/// Fits every hypothesis of `starts` (sets of faulty causes) from the net's magnitudes
/// `fractions`: the first (the net's favourite) until it converges or has spent half the
/// budget, each other one started (one call and an iteration), then the calls left go,
/// one iteration at a time, to the unconverged hypothesis with the best score. Returns
/// each simulated hypothesis's log score and candidate (weights still to normalise),
/// and the plant calls spent (failed ones included). When all have converged and the
/// best still misfits (χ² beyond its 0.999 quantile), its neighbours are tried, the
/// causes in `suspects` (most suspected first) added or swapped in.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine(
    ctx: &mut SolveContext<'_>,
    causes: &[Component],
    noise: &NoiseModel,
    symptoms: &[f64],
    starts: &[Vec<usize>],
    fractions: &[f64],
    suspects: &[usize],
    budget: usize,
) -> (Vec<(f64, Candidate)>, usize) {
    let n = causes.len();
    let mut plant = Plant {
        ctx,
        causes,
        std: &noise.std,
        symptoms,
        left: budget,
    };
    let mut fits: Vec<Fit> = vec![];
    // The net's favourite first, fitted until it converges or has half the budget; then
    // every other start in turn; then the best of them, an iteration at a time.
    for (k, faulty) in starts.iter().enumerate() {
        if plant.left == 0 {
            break;
        }
        let x = faulty
            .iter()
            .map(|&i| start_fraction(&causes[i], fractions[i]))
            .collect();
        let mut fit = Fit::new(causes, faulty.clone(), x);
        fit.start(&mut plant);
        if k == 0 {
            while !fit.done && plant.left > 0 && 2 * fit.calls < budget {
                fit.iterate(&mut plant);
            }
        } else if !fit.done {
            fit.iterate(&mut plant);
        }
        fits.push(fit);
    }
    let misfit = NoiseModel::threshold(symptoms.len(), 1e-3);
    let mut tried: Vec<Vec<usize>> = starts.to_vec();
    while plant.left > 0 {
        let best = fits
            .iter_mut()
            .filter(|f| !f.done)
            .max_by(|a, b| a.score(n).total_cmp(&b.score(n)));
        match best {
            Some(f) => f.iterate(&mut plant),
            None => {
                // Everything converged but nothing explains the symptoms: try the
                // neighbours of the best fit (one cause added, or one swapped for another).
                let Some(top) = fits
                    .iter()
                    .max_by(|a, b| a.score(n).total_cmp(&b.score(n)))
                    .filter(|f| f.chi2() > misfit)
                else {
                    break;
                };
                let next = neighbours(&top.faulty, n, suspects)
                    .into_iter()
                    .find(|s| !tried.contains(s));
                let Some(faulty) = next else { break };
                tried.push(faulty.clone());
                let mut x: Vec<f64> = faulty
                    .iter()
                    .map(|&i| start_fraction(&causes[i], fractions[i]))
                    .collect();
                for (slot, &i) in faulty.iter().enumerate() {
                    if let Some(p) = top.faulty.iter().position(|&j| j == i) {
                        x[slot] = top.x[p];
                    }
                }
                let mut fit = Fit::new(causes, faulty, x);
                fit.start(&mut plant);
                fits.push(fit);
            }
        }
    }
    let spent = fits.iter().map(|f| f.calls).sum();
    let scored = fits
        .into_iter()
        .filter(|f| f.r.is_some())
        .map(|f| {
            let score = f.score(n);
            let c = Candidate {
                residual: f.chi2(),
                causes: f.v,
                plant_calls: f.calls,
                faulty: f.faulty,
                weight: 0.0,
            };
            (score, c)
        })
        .collect();
    (scored, spent)
}

fn dx_nonzero(dx: &[f64]) -> bool {
    dx.iter().map(|m| m * m).sum::<f64>() >= 1e-14
}

/// Fault sets next to `set`: one of `suspects` added (up to three faults), then one of
/// the set's causes swapped for one of `suspects`.
fn neighbours(set: &[usize], n: usize, suspects: &[usize]) -> Vec<Vec<usize>> {
    let mut out = vec![];
    let others = suspects
        .iter()
        .copied()
        .filter(|c| !set.contains(c) && *c < n);
    if set.len() < 3 {
        for c in others.clone() {
            let mut s = set.to_vec();
            s.push(c);
            s.sort_unstable();
            out.push(s);
        }
    }
    for c in others {
        for k in 0..set.len() {
            let mut s = set.to_vec();
            s[k] = c;
            s.sort_unstable();
            out.push(s);
        }
    }
    out
}
