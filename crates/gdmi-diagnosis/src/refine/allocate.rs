//! How the call budget is spread over the hypotheses: the net's favourite fitted first,
//! every other start begun, then the calls left to whichever currently explains the
//! symptoms best; a misfit that has converged has its neighbours screened and tried,
//! and a best explanation that fits has every fault set screened from it and weighed.

use super::fit::Fit;
use super::residuals::Residuals;
use super::screen::{neighbours, screen, Neighbour, Reach};
use crate::diagnose::Candidate;
use crate::magnitudes::start_fraction;
use crate::noise::NoiseModel;
use crate::simulate::Simulator;
use gdmi_core::encoding::Component;

/// The tail probability beyond which a fit's χ² is a misfit, one the noise alone would
/// give once in a hundred diagnoses.
const MISFIT: f64 = 1e-2;

/// How far below the best score a fit's hope may fall before it is left (a weight
/// ratio of e⁻⁸).
const PRUNE: f64 = 8.0;

/// A fault set screened from a fitting best explanation is fitted on the plant when its linearised
/// fit predicts a score within this of the best (a weight ratio of e⁻²); one further
/// below is reported at its prediction.
const FIT_MARGIN: f64 = 2.0;

/// Fits every hypothesis of `starts` (sets of faulty causes) from the net's magnitudes
/// `fractions`: the first (the net's favourite) until it converges or has spent half the
/// budget, each other one started (one call and an iteration), then the calls left go,
/// one iteration at a time, to the unconverged hypothesis with the best score; one whose
/// linear model cannot bring it within [`PRUNE`] of the best score is left where it is.
/// Returns each hypothesis's log score and candidate (weights still to normalise) — the
/// healthy machine's among them — and the plant calls spent (failed ones included).
///
/// When all have converged and the best still misfits (χ² beyond its 0.99 quantile),
/// its neighbouring fault sets are screened ([`screen`](super::screen::screen): one probe
/// per cause it does not hold, then a linear prediction of each neighbour's fit) and
/// tried best predicted first, each from its predicted magnitudes; the screening moves on
/// to whichever fit becomes the best misfit. A budget too short to screen tries the
/// neighbours with the causes in `suspects` (most suspected first) added or swapped in.
///
/// When all have converged and the best fits (the healthy machine included), every fault
/// set is screened from it once too: those predicted within [`FIT_MARGIN`] of it are
/// fitted from the screened Jacobian, those within [`PRUNE`] returned at their
/// predictions (`predicted`, no call of their own), so that its weight is shared with
/// every fault set the symptoms cannot rule out, however many changes away.
#[allow(clippy::too_many_arguments)]
pub(crate) fn refine(
    sim: &mut Simulator<'_>,
    causes: &[Component],
    noise: &NoiseModel,
    symptoms: &[f64],
    starts: &[Vec<usize>],
    fractions: &[f64],
    suspects: &[usize],
    budget: usize,
    least: f64,
    threshold: f64,
    healthy: &[f64],
) -> (Vec<(f64, Candidate)>, usize) {
    let n = causes.len();
    let mut res = Residuals {
        sim,
        causes,
        noise,
        symptoms,
        left: budget,
        least,
        lambda: crate::threshold::lambda_for_median(symptoms.len() as f64, threshold),
    };
    // The healthy machine is a hypothesis too, fitted without a call (its symptoms are
    // the model's): when it explains the symptoms best, it is screened from as any best
    // fit is — its neighbours, the single faults, when it misfits (a fault is detected),
    // every fault set when it fits.
    let mut fits: Vec<Fit> = vec![Fit::healthy(
        causes,
        noise.whitened(healthy, symptoms),
        &res,
    )];
    // The net's favourite first, fitted until it converges or has half the budget; then
    // every other start in turn; then the best of them, an iteration at a time.
    for (k, faulty) in starts.iter().enumerate() {
        if res.left == 0 {
            break;
        }
        let x = faulty
            .iter()
            .map(|&i| start_fraction(&causes[i], fractions[i]))
            .collect();
        let mut fit = Fit::new(causes, faulty.clone(), x, &res);
        fit.start(&mut res);
        if k == 0 {
            while !fit.done && res.left > 0 && 2 * fit.calls < budget {
                fit.iterate(&mut res);
            }
        } else if !fit.done {
            fit.iterate(&mut res);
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
    // Fault sets screened from a fitting best explanation, predicted within PRUNE of it
    // but not worth fitting (FIT_MARGIN): their predicted score and candidate.
    let mut predicted: Vec<(f64, Candidate)> = vec![];
    while res.left > 0 {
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
            // neighbours (once per misfit) and start the most promising one untried.
            if !screened.contains(&fits[t].faulty) {
                screened.push(fits[t].faulty.clone());
                ranked = screen(
                    &mut res,
                    causes,
                    &fits[t],
                    &mut screen_calls,
                    Reach::Neighbours,
                );
            }
            // A neighbour already fitted is tried again from the prediction when its fit
            // misfits too (it may have started far off), but only once; the better of
            // the two fits is reported.
            let open = |s: &Vec<usize>| {
                !rescued.contains(s) && !fits.iter().any(|f| f.faulty == *s && f.chi2() <= misfit)
            };
            let rescue = ranked.as_mut().and_then(|ranked| {
                let k = ranked.iter().position(|nb| open(&nb.faulty))?;
                Some(ranked.remove(k))
            });
            if let Some(nb) = &rescue {
                rescued.push(nb.faulty.clone());
            }
            let rescue = rescue.map(|nb| (nb.faulty, nb.x, Some(nb.jac)));
            // No screening (the budget is short of it) or none left: the neighbours in
            // order of suspicion, from the misfit's magnitudes.
            let next = rescue.or_else(|| {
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
                Some((faulty, x, None))
            });
            if let Some((faulty, x, jac)) = next {
                tried.push(faulty.clone());
                let mut fit = Fit::new(causes, faulty, x, &res);
                fit.start(&mut res);
                fit.jac = jac;
                fits.push(fit);
                continue;
            }
        }
        // The best explanation fits and every fit has converged: every set is screened
        // from it too (once per best), those predicted close fitted and the rest within
        // PRUNE kept at their predictions.
        let settled =
            top.filter(|&t| fits.iter().all(|f| f.done) && !screened.contains(&fits[t].faulty));
        if let Some(t) = settled {
            screened.push(fits[t].faulty.clone());
            let best = fits[t].score(n);
            let found = screen(
                &mut res,
                causes,
                &fits[t],
                &mut screen_calls,
                Reach::EverySet {
                    floor: best - PRUNE,
                },
            )
            .unwrap_or_default();
            for Neighbour {
                faulty,
                x,
                jac,
                score,
                chi2,
            } in found
            {
                if score < best - PRUNE || tried.contains(&faulty) {
                    continue;
                }
                tried.push(faulty.clone());
                if res.left == 0 || score < best - FIT_MARGIN {
                    let v = super::residuals::values(causes, &faulty, &x);
                    if res.sim.feasible(&v) {
                        predicted.push((
                            score,
                            Candidate {
                                faulty,
                                causes: v,
                                weight: 0.0,
                                residual: chi2,
                                plant_calls: 0,
                                predicted: true,
                            },
                        ));
                    }
                    continue;
                }
                let mut fit = Fit::new(causes, faulty, x, &res);
                fit.start(&mut res);
                // The screened columns are its first Jacobian: it steps without probing.
                fit.jac = Some(jac);
                fits.push(fit);
            }
            continue;
        }
        let best = fits
            .iter_mut()
            .filter(|f| !f.done)
            .max_by(|a, b| a.score(n).total_cmp(&b.score(n)));
        match best {
            Some(f) => f.iterate(&mut res),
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
        if res.left == 0 {
            break;
        }
        if f.score(n) >= best - PRUNE {
            f.centre(&mut res);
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
    predicted.retain(|(_, c)| !kept.iter().any(|k| k.faulty == c.faulty));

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
                predicted: false,
            };
            (score, c)
        })
        .chain(predicted)
        .collect();
    (scored, spent)
}
