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
use super::simulate::SolveContext;
use super::train::log_prior;
use crate::encoding::Component;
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
    /// The χ² the last linearisation predicts at its bounded minimum (optimistic).
    floor: Option<f64>,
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

/// The range fractions each cause of `faulty` may take: a cause declared faulty is at
/// least the smallest fault magnitude away from healthy, as the scenario prior says, when
/// its range lies on one side of healthy (else either side is open to it).
fn fault_bounds(causes: &[Component], faulty: &[usize]) -> Vec<(f64, f64)> {
    faulty
        .iter()
        .map(|&i| {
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
        .collect()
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
            bounds: fault_bounds(causes, &faulty),
            v: values(causes, &faulty, &x),
            faulty,
            x,
            r: None,
            jac: None,
            lambda: 1e-3,
            rejects: 0,
            calls: 0,
            done: false,
            floor: None,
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

    /// The score the fit could still reach if its linear model holds: with the floor
    /// for its χ² (unbounded before its first linearisation).
    fn hope(&self, n: usize) -> f64 {
        let Some(floor) = self.floor else {
            return f64::INFINITY;
        };
        let chi2 = self.chi2();
        self.score(n) + 0.5 * (chi2 - floor.min(chi2)).max(0.0)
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

    /// The damped Gauss–Newton step from `x`, over the causes free to move: one held at
    /// a bound that the gradient pushes against stays there (an active bound), so that
    /// the others still move rather than the clamped step stalling. `None` when nothing
    /// can move.
    fn step(&self, j: &DMatrix<f64>, r: &DVector<f64>, lambda: f64) -> Option<Vec<f64>> {
        let g = j.transpose() * r;
        let free: Vec<usize> = (0..self.x.len())
            .filter(|&d| {
                let (lo, hi) = self.bounds[d];
                let at_lo = self.x[d] <= lo + 1e-12 && g[d] > 0.0;
                let at_hi = self.x[d] >= hi - 1e-12 && g[d] < 0.0;
                !(at_lo || at_hi)
            })
            .collect();
        if free.is_empty() {
            return None;
        }
        let jf = j.select_columns(&free);
        let jtj = jf.transpose() * &jf;
        let gf = jf.transpose() * r;
        let mut a = jtj.clone();
        for d in 0..free.len() {
            a[(d, d)] += lambda * (jtj[(d, d)] + 1e-6);
        }
        let s = a.lu().solve(&(-gf))?;
        let mut step = vec![0.0; self.x.len()];
        for (slot, &d) in free.iter().enumerate() {
            step[d] = s[slot];
        }
        Some(step)
    }

    /// Moves a converged fit along a direction its symptoms cannot see (its Jacobian's
    /// null direction: crossing the whole range along it changes χ² by less than 1, or
    /// the Jacobian is that close to singular and the move's predicted χ² stays below
    /// [`MOVE_CHI2`]) to the middle of the segment the bounds leave: every point of that segment explains the symptoms alike, and under the
    /// uniform magnitude prior its middle is the posterior mean, the least expected
    /// error. A finite-difference Jacobian only approximates the null direction, and the
    /// other directions are sharp, so up to three Levenberg–Marquardt iterations bring
    /// the moved point back onto the fit; it is kept if it fits within 1 of the old one.
    fn centre(&mut self, plant: &mut Plant<'_, '_>) {
        let Some(mut x) = self.jac.as_ref().and_then(|j| self.along_null(j)) else {
            return;
        };
        let chi2 = self.chi2();
        let faulty = self.faulty.clone();
        let Some((r, v)) = plant.residual(&faulty, &mut x, &mut self.calls) else {
            return;
        };
        let before = (
            self.x.clone(),
            self.v.clone(),
            self.r.clone(),
            self.jac.clone(),
        );
        (self.x, self.v, self.r) = (x, v, Some(r));
        (self.done, self.lambda, self.rejects) = (false, 1e-3, 0);
        for _ in 0..3 {
            if self.done || self.chi2() <= chi2 + 1.0 {
                break;
            }
            self.iterate(plant);
        }
        if self.chi2() > chi2 + 1.0 {
            (self.x, self.v, self.r, self.jac) = before;
        }
        self.done = true;
    }

    /// The middle of the segment through `x` along the null direction of `j` that the
    /// bounds leave ([`Fit::centre`]); `None` when `j` has no such direction or `x` is
    /// already there.
    fn along_null(&self, j: &DMatrix<f64>) -> Option<Vec<f64>> {
        // A column of zeros is a probe that could not move, not a cause without effect.
        if self.x.len() < 2 || j.column_iter().any(|c| c.norm() == 0.0) {
            return None;
        }
        let eigen = nalgebra::SymmetricEigen::new(j.transpose() * j);
        let (k, &l) = eigen
            .eigenvalues
            .iter()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(b.1))?;
        if l >= 1.0_f64.max(1e-4 * eigen.eigenvalues.max()) {
            return None;
        }
        let v = eigen.eigenvectors.column(k);
        let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
        for (d, &vd) in v.iter().enumerate() {
            if vd.abs() < 1e-9 {
                continue;
            }
            let (a, b) = (
                (self.bounds[d].0 - self.x[d]) / vd,
                (self.bounds[d].1 - self.x[d]) / vd,
            );
            lo = lo.max(a.min(b));
            hi = hi.min(a.max(b));
        }
        let t = 0.5 * (lo + hi);
        // Nor a move the linear model says the symptoms would see by more than a few
        // noise units in all (the LM iterations after it could not take that back).
        if !t.is_finite() || t.abs() < 1e-3 || l * t * t > MOVE_CHI2 {
            return None;
        }
        Some(
            self.x
                .iter()
                .zip(v.iter())
                .map(|(x, v)| x + t * v)
                .collect(),
        )
    }

    /// The finite-difference Jacobian at `x` (residual `r`): one probe per cause,
    /// forward unless that leaves the range or the feasible set (then backward); a probe
    /// projected back divides by the step actually taken. `None` when a call fails.
    fn jacobian(&mut self, plant: &mut Plant<'_, '_>, r: &DVector<f64>) -> Option<DMatrix<f64>> {
        let k = self.faulty.len();
        let mut j = DMatrix::zeros(r.len(), k);
        for c in 0..k {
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
            let (rh, _) = plant.residual(&self.faulty, &mut xh, &mut self.calls)?;
            let h = xh[c] - self.x[c];
            if h.abs() > 1e-9 {
                j.set_column(c, &((rh - r) / h));
            }
        }
        Some(j)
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
            let Some(j) = self.jacobian(plant, &r) else {
                self.done = true;
                return;
            };
            self.jac = Some(j);
            self.rejects = 0;
        }
        let j = self.jac.clone().expect("a Jacobian");
        // What the linear model promises at best within the bounds (solved by an active
        // set: clamping the undamped step instead can land far above the present χ²
        // when two causes nearly act alike).
        self.floor = bounded_least_squares(&j, &r, &self.x, &self.bounds).map(|(_, c)| c);
        let Some(step) = self.step(&j, &r, self.lambda) else {
            self.done = true;
            return;
        };
        let mut trial: Vec<f64> = self
            .x
            .iter()
            .zip(&step)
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
/// one iteration at a time, to the unconverged hypothesis with the best score; one whose
/// linear model cannot bring it within [`PRUNE`] of the best score is left where it is.
/// Returns each simulated hypothesis's log score and candidate (weights still to
/// normalise), and the plant calls spent (failed ones included).
///
/// When all have converged and the best still misfits (χ² beyond its 0.99 quantile),
/// its neighbouring fault sets are screened ([`screen`]: one probe per cause it does not
/// hold, then a linear prediction of each neighbour's fit) and tried best predicted
/// first, each from its predicted magnitudes; the screening moves on to whichever fit
/// becomes the best misfit. A budget too short to screen tries the neighbours with the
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
    let misfit = NoiseModel::threshold(symptoms.len(), MISFIT);
    let mut tried: Vec<Vec<usize>> = starts.to_vec();
    // The neighbours of the last misfit screened, best predicted first.
    let mut ranked: Option<Vec<Neighbour>> = None;
    let mut rescued: Vec<Vec<usize>> = vec![];
    let mut screened: Vec<Vec<usize>> = vec![];
    let mut screen_calls = 0;
    while plant.left > 0 {
        let top = (0..fits.len()).max_by(|&a, &b| fits[a].score(n).total_cmp(&fits[b].score(n)));
        if let Some(t) = top {
            // A fit whose linear model cannot bring it near the best is left where it
            // is: its weight would stay negligible.
            let best = fits[t].score(n);
            for f in fits.iter_mut().filter(|f| !f.done) {
                if f.hope(n) < best - PRUNE {
                    f.done = true;
                }
            }
        }
        let stuck = top.filter(|&t| fits[t].chi2() > misfit && fits.iter().all(|f| f.done));
        if let Some(t) = stuck {
            // The best explanation has converged and still misfits: screen its
            // neighbours (once per fault set) and start the most promising one untried.
            if !screened.contains(&fits[t].faulty) {
                screened.push(fits[t].faulty.clone());
                ranked = screen(&mut plant, causes, &fits[t], &mut screen_calls);
            }
            // A neighbour already fitted is tried again from the prediction when its fit
            // misfits too (it may have started far off), but only once; the better of
            // the two fits is reported.
            let open = |s: &Vec<usize>| {
                !rescued.contains(s) && !fits.iter().any(|f| f.faulty == *s && f.chi2() <= misfit)
            };
            let predicted = ranked.as_mut().and_then(|ranked| {
                let k = ranked.iter().position(|(s, _)| open(s))?;
                Some(ranked.remove(k))
            });
            if let Some((faulty, _)) = &predicted {
                rescued.push(faulty.clone());
            }
            // No screening (the budget is short of it) or none left: the neighbours in
            // order of suspicion, from the misfit's magnitudes.
            let next = predicted.or_else(|| {
                let top = &fits[t];
                let faulty = neighbours(&top.faulty, n, suspects)
                    .into_iter()
                    .find(|s| !tried.contains(s))?;
                let x = faulty
                    .iter()
                    .map(|&i| match top.faulty.iter().position(|&j| j == i) {
                        Some(p) => top.x[p],
                        None => start_fraction(&causes[i], fractions[i]),
                    })
                    .collect();
                Some((faulty, x))
            });
            if let Some((faulty, x)) = next {
                tried.push(faulty.clone());
                let mut fit = Fit::new(causes, faulty, x);
                fit.start(&mut plant);
                fits.push(fit);
                continue;
            }
        }
        let best = fits
            .iter_mut()
            .filter(|f| !f.done)
            .max_by(|a, b| a.score(n).total_cmp(&b.score(n)));
        match best {
            Some(f) => f.iterate(&mut plant),
            None => break,
        }
    }
    // With calls left, each fit that matters (within PRUNE of the best) and has a
    // direction the symptoms cannot see is moved to the middle of it.
    let best = fits
        .iter()
        .map(|f| f.score(n))
        .fold(f64::NEG_INFINITY, f64::max);
    for f in fits.iter_mut() {
        if plant.left == 0 {
            break;
        }
        if f.score(n) >= best - PRUNE {
            f.centre(&mut plant);
        }
    }
    let spent = screen_calls + fits.iter().map(|f| f.calls).sum::<usize>();
    // A fault set fitted twice (a screening restart) is reported once, at its better fit,
    // with the calls of both.
    let mut kept: Vec<Fit> = vec![];
    for f in fits.into_iter().filter(|f| f.r.is_some()) {
        match kept.iter_mut().find(|k| k.faulty == f.faulty) {
            Some(k) => {
                let calls = k.calls + f.calls;
                if f.score(n) > k.score(n) {
                    *k = f;
                }
                k.calls = calls;
            }
            None => kept.push(f),
        }
    }
    let scored = kept
        .into_iter()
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

/// The tail probability beyond which a fit's χ² is a misfit, one the noise alone would
/// give once in a hundred diagnoses.
const MISFIT: f64 = 1e-2;

/// How far below the best score a fit's hope may fall before it is left (a weight
/// ratio of e⁻⁸).
const PRUNE: f64 = 8.0;

/// The most χ² the linear model may predict for a move along a null direction
/// ([`Fit::centre`]): a Jacobian updated along the way only approximates that direction,
/// so the test is loose and a check call decides.
const MOVE_CHI2: f64 = 100.0;

/// A fault set to try and the range fractions of its causes to start from.
type Neighbour = (Vec<usize>, Vec<f64>);

/// Probe of a cause a misfit does not hold, as a fraction of its range: a secant over
/// the magnitudes faults take rather than a tangent at healthy.
const SCREEN_STEP: f64 = 0.1;

/// Screens the neighbours of a converged misfit `top`: one probe of each cause it does not
/// hold gives the whole Jacobian at its point (its own columns are the fit's), and the
/// linearised residual predicts, without a call, how well each neighbouring fault set —
/// one cause added, removed or swapped for another — could explain the symptoms, and from
/// which magnitudes to start it. Returns the neighbours best predicted first (by fit and
/// prior), or `None` when the budget cannot pay for the probes.
fn screen(
    plant: &mut Plant<'_, '_>,
    causes: &[Component],
    top: &Fit,
    calls: &mut usize,
) -> Option<Vec<Neighbour>> {
    let n = causes.len();
    let k = top.faulty.len();
    let (r0, jac) = (top.r.as_ref()?, top.jac.as_ref()?);
    if plant.left < n - k + 1 {
        return None;
    }
    let base: Vec<f64> = causes
        .iter()
        .zip(&top.v)
        .map(|(c, &v)| fraction(c, v))
        .collect();
    let mut cols: Vec<Option<DVector<f64>>> = vec![None; n];
    for (slot, &i) in top.faulty.iter().enumerate() {
        cols[i] = Some(jac.column(slot).into_owned());
    }
    for i in 0..n {
        if cols[i].is_some() {
            continue;
        }
        let mut set = top.faulty.clone();
        set.push(i);
        set.sort_unstable();
        // Towards the end of the range away from healthy (the far end of a two-sided one).
        let (lo, hi) = (
            fraction(&causes[i], causes[i].lo),
            fraction(&causes[i], causes[i].hi),
        );
        let end = if hi > 0.0 { hi } else { lo };
        let mut x: Vec<f64> = set
            .iter()
            .map(|&j| if j == i { SCREEN_STEP * end } else { base[j] })
            .collect();
        let (rh, _) = plant.residual(&set, &mut x, calls)?;
        // A probe projected back onto the feasible set (a fault budget) may have moved
        // the held causes too: their share, from their known columns, is taken out.
        let mut rest = rh - r0;
        let mut h = 0.0;
        for (slot, &j) in set.iter().enumerate() {
            let moved = x[slot] - base[j];
            if j == i {
                h = moved;
            } else if let Some(col) = &cols[j] {
                rest -= col * moved;
            }
        }
        if h.abs() > 1e-9 {
            cols[i] = Some(rest / h);
        }
    }
    let mut ranked: Vec<(f64, Vec<usize>, Vec<f64>)> =
        neighbours(&top.faulty, n, &(0..n).collect::<Vec<_>>())
            .into_iter()
            .chain((0..k).filter(|_| k > 1).map(|d| {
                let mut s = top.faulty.clone();
                s.remove(d);
                s
            }))
            .filter_map(|set| {
                let (x, chi2) = predict(causes, &cols, &base, r0, &top.faulty, &set)?;
                Some((log_prior(set.len(), n) - 0.5 * chi2, set, x))
            })
            .collect();
    ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
    Some(ranked.into_iter().map(|(_, s, x)| (s, x)).collect())
}

/// The linearised fit of the fault set `set` from the point `base` (every cause's range
/// fraction; `r0` its residual, `cols` the Jacobian's columns): the causes of `held` not
/// in `set` return to healthy, those of `set` move to the least-squares point, a cause
/// that leaves its bounds held there and the others solved again (an active-set
/// approximation of bounded least squares: a cause once held is not released). Returns
/// their fractions and the predicted χ².
fn predict(
    causes: &[Component],
    cols: &[Option<DVector<f64>>],
    base: &[f64],
    r0: &DVector<f64>,
    held: &[usize],
    set: &[usize],
) -> Option<(Vec<f64>, f64)> {
    let mut r = r0.clone();
    for &i in held.iter().filter(|i| !set.contains(i)) {
        r -= cols[i].as_ref()? * base[i];
    }
    let bounds = fault_bounds(causes, set);
    let mut j = DMatrix::zeros(r.len(), set.len());
    for (c, &i) in set.iter().enumerate() {
        j.set_column(c, cols[i].as_ref()?);
    }
    let x0: Vec<f64> = set.iter().map(|&i| base[i]).collect();
    bounded_least_squares(&j, &r, &x0, &bounds)
}

/// `min ‖r + J·(x − x0)‖²` over `x` within `bounds`, by an active set: the least-squares
/// point over the free causes, a cause it puts beyond a bound held there and the others
/// solved again (a cause once held is not released: an approximation). Returns `x` and
/// the χ² there.
fn bounded_least_squares(
    j: &DMatrix<f64>,
    r: &DVector<f64>,
    x0: &[f64],
    bounds: &[(f64, f64)],
) -> Option<(Vec<f64>, f64)> {
    let k = x0.len();
    let mut x = x0.to_vec();
    let at = |x: &[f64]| -> DVector<f64> {
        r + j * DVector::from_iterator(k, x.iter().zip(x0).map(|(a, b)| a - b))
    };
    let mut free: Vec<usize> = (0..k).collect();
    for _ in 0..=k {
        if free.is_empty() {
            break;
        }
        let jf = j.select_columns(&free);
        let mut a = jf.transpose() * &jf;
        for d in 0..free.len() {
            a[(d, d)] += 1e-6 * (a[(d, d)] + 1.0);
        }
        let step = a.lu().solve(&(-(jf.transpose() * at(&x))))?;
        let mut clamped = vec![];
        for (c, &slot) in free.iter().enumerate() {
            let (lo, hi) = bounds[slot];
            let v = x[slot] + step[c];
            x[slot] = v.clamp(lo, hi);
            if v < lo || v > hi {
                clamped.push(slot);
            }
        }
        if clamped.is_empty() {
            break;
        }
        free.retain(|s| !clamped.contains(s));
    }
    let chi2 = at(&x).norm_squared();
    Some((x, chi2))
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

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(name: &str) -> Component {
        Component::linear(name, "1", 0.0, 1.0)
    }

    #[test]
    fn the_linear_prediction_is_the_bounded_least_squares_point() {
        let causes = [unit("a"), unit("b"), unit("c")];
        let col = |v: [f64; 3]| Some(DVector::from_column_slice(&v));
        let cols = vec![
            col([1.0, 0.0, 1.0]),
            col([0.0, 2.0, 0.0]),
            col([0.0, 0.0, 1.0]),
        ];
        // At `base` (c at 0.5) the residual is r0. Swapping c for {a, b}: c back to
        // healthy takes 0.5 off the last symptom, r = (-0.3, -0.4, -0.3), which a = 0.3
        // and b = 0.2 explain exactly.
        let base = [0.0, 0.0, 0.5];
        let r0 = DVector::from_column_slice(&[-0.3, -0.4, 0.2]);
        let (x, chi2) = predict(&causes, &cols, &base, &r0, &[2], &[0, 1]).unwrap();
        assert!((x[0] - 0.3).abs() < 1e-6, "{x:?}");
        assert!((x[1] - 0.2).abs() < 1e-6, "{x:?}");
        assert!(chi2 < 1e-9, "{chi2}");
        // A cause pushed past its bound is held there and the others solved again: a
        // wants 1.5, stays at 1, and leaves (-2, 0, 1) unexplained.
        let far = DVector::from_column_slice(&[-3.0, -0.4, 0.0]);
        let (x, chi2) = predict(&causes, &cols, &[0.0; 3], &far, &[], &[0, 1]).unwrap();
        assert_eq!(x[0], 1.0);
        assert!((x[1] - 0.2).abs() < 1e-6, "{x:?}");
        assert!((chi2 - (4.0 + 1.0)).abs() < 1e-6, "{chi2}");
        // A faulty cause stays at least the smallest fault magnitude from healthy.
        let none = DVector::from_column_slice(&[0.0, -0.4, 0.0]);
        let (x, _) = predict(&causes, &cols, &[0.0; 3], &none, &[], &[0, 1]).unwrap();
        assert!((x[0] - scenario::MAGNITUDE.0).abs() < 1e-12, "{x:?}");
    }

    #[test]
    fn the_floor_of_a_nearly_singular_pair_is_what_the_bounds_allow() {
        // Two causes that act almost alike (the second a hair stronger), their sum off by
        // 0.35: the undamped step runs far along the direction the symptoms hardly see,
        // and clamping it coordinate by coordinate would land far above the present χ²;
        // within the bounds the sum is reached exactly.
        let j = DMatrix::from_row_slice(3, 2, &[100.0, 100.1, 50.0, 50.05, 80.0, 80.08]);
        let x0 = [0.2, 0.2];
        let target = DVector::from_column_slice(&[100.0, 50.0, 80.0]) * 0.35;
        let r = -target;
        let chi2 = r.norm_squared();
        let bounds = [(0.05, 1.0), (0.05, 1.0)];
        let (x, floor) = bounded_least_squares(&j, &r, &x0, &bounds).unwrap();
        assert!(floor < 1e-2 * chi2, "{floor} of {chi2}");
        assert!(
            x.iter()
                .zip(&bounds)
                .all(|(v, (lo, hi))| (*lo..=*hi).contains(v)),
            "{x:?}"
        );
        assert!((x[0] + x[1] - 0.75).abs() < 0.02, "{x:?}");
    }
}
