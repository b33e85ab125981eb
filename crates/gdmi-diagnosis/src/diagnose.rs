//! From observed symptoms to ranked fault candidates: the trained net's proposal, then
//! (optionally) refinement on the plant from several starts, one per fault hypothesis.

use super::magnitudes::{net_fraction, normalise};
use super::scenario::{self, fraction, from_fraction};
use super::simulate::Simulator;
use super::train::{softmax, DiagnosisModel};
use gdmi_core::encoding::Component;
use gdmi_core::learner::InverseModel;
use gdmi_core::mlp::Mlp;
use gdmi_core::projector::Projector;
use serde::Serialize;

/// One explanation of the symptoms: which causes are faulty, and by how much.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    /// Indices of the faulty causes, ascending (empty: the healthy machine).
    pub faulty: Vec<usize>,
    /// The value of every cause, physical units (healthy for those not faulty).
    pub causes: Vec<f64>,
    /// Posterior weight among the candidates; the weights sum to 1.
    pub weight: f64,
    /// χ² of the candidate's simulated symptoms against the observed ones, in noise units
    /// (about the number of symptoms for a right candidate); for a `predicted` candidate
    /// the χ² its linearised fit predicts; NaN when not refined.
    pub residual: f64,
    /// Plant calls spent refining this candidate.
    pub plant_calls: usize,
    /// Not simulated: a fault set that refinement screens from the best fit and predicts
    /// (its magnitudes and `residual` from the linearised residual, no call of its own),
    /// reported so that its weight is not given to the candidates fitted.
    pub predicted: bool,
}

/// A diagnosis of one set of observed symptoms.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Diagnosis {
    /// Whether the symptoms differ from the healthy machine's by more than noise.
    pub detected: bool,
    /// χ² of the symptoms against the healthy machine's, and the detection threshold.
    pub statistic: f64,
    pub threshold: f64,
    /// Best first.
    pub candidates: Vec<Candidate>,
    /// Groups of causes (indices) the symptoms cannot tell apart, among those of the
    /// top candidate.
    pub ambiguity_groups: Vec<Vec<usize>>,
    /// Per cause, the probability that it is faulty (the weight of the candidates that
    /// hold it).
    pub health: Vec<f64>,
    /// Plant calls of this diagnosis (refinement only; candidates beyond those reported
    /// included).
    pub plant_calls: usize,
    /// Whether the top candidate explains the symptoms: its χ² within
    /// [`Diagnosis::fit_threshold`]. `None` without refinement (no candidate was
    /// simulated). `false` says that no candidate fits — a machine outside the model
    /// (another fault, another operating point) — rather than that the top one is right.
    pub fits: Option<bool>,
    /// The [`FIT_QUANTILE`] quantile of χ² with as many degrees of freedom as there are
    /// symptoms less the top candidate's fitted magnitudes (at least 1); `None` without
    /// refinement.
    pub fit_threshold: Option<f64>,
}

/// A candidate fits when its χ² is within this quantile of its distribution under the
/// noise model: one right diagnosis in a thousand is called a misfit.
pub const FIT_QUANTILE: f64 = 0.999;

impl Diagnosis {
    /// The most probable faulty cause, or `None` when the top candidate is the healthy
    /// machine.
    pub fn top_cause(&self) -> Option<usize> {
        let top = self.candidates.first()?;
        top.faulty
            .iter()
            .copied()
            .max_by(|&a, &b| self.health[a].total_cmp(&self.health[b]))
    }
}

/// A trained diagnoser ready to run: the model, the causes it names, and its net.
#[derive(Clone)]
pub struct Diagnoser {
    model: DiagnosisModel,
    causes: Vec<Component>,
    net: Mlp,
    /// The fault sets the net's class outputs stand for.
    classes: Vec<Vec<usize>>,
    input: Vec<f64>,
    output: Vec<f64>,
    /// The feasible set candidates are kept in (the cause ranges unless
    /// [`Diagnoser::constrained`] gives the problem's constraints too).
    projector: Projector,
    /// How close to healthy refinement may bring a faulty cause
    /// ([`Diagnoser::smallest_fault`]).
    smallest_fault: f64,
}

impl Diagnoser {
    /// `causes` are the problem's action components the model was trained on.
    pub fn new(model: DiagnosisModel, causes: Vec<Component>) -> Self {
        let mut rng = gdmi_core::rng::stream(0, 0);
        let mut net = Mlp::new(&model.net, &mut rng);
        net.set_params(&model.params);
        let projector = Projector::bounds(
            causes.iter().map(|c| c.lo).collect(),
            causes.iter().map(|c| c.hi).collect(),
        );
        Diagnoser {
            projector,
            classes: scenario::hypotheses(causes.len(), model.max_faults),
            input: vec![0.0; model.net.inputs],
            output: vec![0.0; model.net.outputs],
            model,
            causes,
            net,
            smallest_fault: crate::SMALLEST_FAULT,
        }
    }

    /// The diagnoser with the problem's feasible set (`Problem::projector`, a fault budget
    /// among its rows): the net's candidates are projected onto it, and refinement only
    /// simulates feasible machines (its simulator's projector).
    pub fn constrained(mut self, projector: Projector) -> Self {
        self.projector = projector;
        self
    }

    /// The smallest fault refinement fits, as a fraction of the way from healthy to the
    /// end of a cause's range (default [`crate::SMALLEST_FAULT`]: next to nothing, so a
    /// small fault is fitted at its size; the training mix's 5 % when faults are known
    /// never to be smaller, which is prior knowledge the fits then use).
    pub fn smallest_fault(mut self, fraction: f64) -> Self {
        assert!(
            fraction > 0.0 && fraction < 1.0,
            "the smallest fault is a fraction in (0, 1), not {fraction}"
        );
        self.smallest_fault = fraction;
        self
    }

    pub fn model(&self) -> &DiagnosisModel {
        &self.model
    }

    /// The net's reading of `symptoms`: each cause's signed fraction of its range, and
    /// the probability of each fault set ([`scenario::hypotheses`]).
    pub fn proposal(&mut self, symptoms: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let m = &self.model;
        for (j, x) in self.input.iter_mut().enumerate() {
            *x = (symptoms[j] - m.input_mean[j]) / m.input_scale[j];
        }
        self.net.predict(&self.input, &mut self.output);
        let n = self.causes.len();
        let fractions = self.output[..n].to_vec();
        let mut probs = self.output[n..].to_vec();
        softmax(&mut probs);
        (fractions, probs)
    }

    /// Diagnoses `symptoms` (physical units, in the order of the goal components). With
    /// `refine`, spends up to `refine_calls` plant calls fitting the most likely fault
    /// hypotheses on the plant, and weighs them by their residuals under the noise model;
    /// without, weighs the net's hypotheses by its fault probabilities (no plant call).
    pub fn diagnose(
        &mut self,
        symptoms: &[f64],
        refine: Option<(&mut Simulator<'_>, usize)>,
    ) -> Diagnosis {
        let n = self.causes.len();
        let statistic = self.model.noise.chi2(symptoms, &self.model.nominal);
        let (fractions, probs) = self.proposal(symptoms);
        let mut presence = vec![0.0; n];
        for (c, p) in self.classes.iter().zip(&probs) {
            for &i in c {
                presence[i] += p;
            }
        }
        let hypotheses = self.hypotheses(&probs, 12);
        let mut plant_calls = 0;
        let refined = matches!(refine, Some((_, b)) if b > 0);
        let mut candidates: Vec<Candidate> = match refine {
            Some((sim, budget)) if budget > 0 => {
                let (c, spent) =
                    self.refine(sim, budget, symptoms, &fractions, &presence, &hypotheses);
                plant_calls = spent;
                c
            }
            _ => {
                let shown = self.model.settings.candidates.max(1);
                let mut c: Vec<(f64, Candidate)> = hypotheses
                    .iter()
                    .filter_map(|(score, faulty)| {
                        let c = self.candidate(faulty, &fractions);
                        self.feasible(c).map(|c| (*score, c))
                    })
                    .take(shown)
                    .collect();
                normalise(&mut c);
                c.into_iter().map(|(_, c)| c).collect()
            }
        };
        candidates.truncate(self.model.settings.candidates.max(1));
        let total: f64 = candidates.iter().map(|c| c.weight).sum();
        candidates.iter_mut().for_each(|c| c.weight /= total);
        // Without refinement the net's marginals (over every fault set, not only the
        // candidates reported); with it, the refined candidates' weights.
        let health = if !refined {
            presence
        } else {
            let mut h = vec![0.0; n];
            for c in &candidates {
                for &i in &c.faulty {
                    h[i] += c.weight;
                }
            }
            h
        };
        let top: &[usize] = candidates.first().map_or(&[], |c| &c.faulty);
        let mut ambiguity_groups: Vec<Vec<usize>> = self
            .model
            .groups
            .iter()
            .filter(|g| g.iter().any(|i| top.contains(i)))
            .cloned()
            .collect();
        if refined {
            self.residual_groups(&candidates, &mut ambiguity_groups);
        }
        let fit_threshold = refined.then(|| {
            let fitted = candidates.first().map_or(0, |c| c.faulty.len());
            let dof = symptoms.len().saturating_sub(fitted).max(1);
            crate::noise::chi2_quantile(dof, FIT_QUANTILE)
        });
        let fits = fit_threshold.map(|t| {
            candidates
                .first()
                .is_some_and(|c| c.residual.is_finite() && c.residual <= t)
        });
        Diagnosis {
            detected: statistic > self.model.threshold,
            statistic,
            threshold: self.model.threshold,
            plant_calls,
            candidates,
            ambiguity_groups,
            health,
            fits,
            fit_threshold,
        }
    }

    /// Adds to `groups` the causes of refined candidates that explain the symptoms as
    /// well as the top one (χ² within 1) while differing from it by faults of at least
    /// the smallest fault magnitude: the symptoms cannot tell those fault sets apart
    /// (on the three-tank, a tank-2 leak alone and with a clogged outflow pipe).
    fn residual_groups(&self, candidates: &[Candidate], groups: &mut Vec<Vec<usize>>) {
        let Some(top) = candidates.first() else {
            return;
        };
        for c in &candidates[1..] {
            let alike = (c.residual - top.residual).abs() < 1.0; // false for NaN
            if !alike || c.faulty == top.faulty {
                continue;
            }
            // A cause that differs by less than the training mix's smallest fault (or
            // sits on the smallest fault refinement fits, when that is larger: it wanted
            // less) fits the noise, not another explanation: it does not count.
            let least = scenario::MAGNITUDE.0.max(self.smallest_fault) * (1.0 + 1e-3);
            let differ = |a: &Candidate, b: &Candidate| {
                a.faulty
                    .iter()
                    .filter(|i| !b.faulty.contains(i))
                    .all(|&i| fraction(&self.causes[i], a.causes[i]).abs() > least)
            };
            if !(differ(c, top) && differ(top, c)) {
                continue;
            }
            let mut g: Vec<usize> = top.faulty.iter().chain(&c.faulty).copied().collect();
            // Merge with the groups it overlaps.
            groups.retain(|h| {
                if h.iter().any(|i| g.contains(i)) {
                    g.extend(h);
                    false
                } else {
                    true
                }
            });
            g.sort_unstable();
            g.dedup();
            groups.push(g);
        }
        groups.sort();
    }

    /// The net's `count` most probable fault sets, with their log-probabilities, best
    /// first.
    fn hypotheses(&self, probs: &[f64], count: usize) -> Vec<(f64, Vec<usize>)> {
        let mut order: Vec<usize> = (0..probs.len()).collect();
        order.sort_by(|&a, &b| probs[b].total_cmp(&probs[a]));
        order
            .into_iter()
            .take(count)
            .map(|c| (probs[c].max(1e-300).ln(), self.classes[c].clone()))
            .collect()
    }

    /// `c` with its causes projected onto the feasible set; `None` when the projection
    /// fails (the candidate is dropped).
    fn feasible(&mut self, mut c: Candidate) -> Option<Candidate> {
        self.projector.project(&mut c.causes).ok()?;
        Some(c)
    }

    /// The candidate `faulty` with the net's magnitudes, not simulated.
    fn candidate(&self, faulty: &[usize], fractions: &[f64]) -> Candidate {
        let mut causes = scenario::nominal(&self.causes);
        for &i in faulty {
            causes[i] = from_fraction(&self.causes[i], net_fraction(&self.causes[i], fractions[i]));
        }
        Candidate {
            faulty: faulty.to_vec(),
            causes,
            weight: 0.0,
            residual: f64::NAN,
            plant_calls: 0,
            predicted: false,
        }
    }

    /// Refinement: restarts from the net's top hypotheses, the single-cause hypotheses of
    /// its most suspected causes, and the top hypothesis with each cause removed, fitted
    /// on the plant within `budget` calls ([`super::refine`]).
    fn refine(
        &self,
        sim: &mut Simulator<'_>,
        budget: usize,
        symptoms: &[f64],
        fractions: &[f64],
        presence: &[f64],
        hypotheses: &[(f64, Vec<usize>)],
    ) -> (Vec<Candidate>, usize) {
        let n = self.causes.len();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| presence[b].total_cmp(&presence[a]));
        let mut starts: Vec<Vec<usize>> = vec![];
        let mut push = |s: Vec<usize>| {
            if !starts.contains(&s) {
                starts.push(s);
            }
        };
        let top = hypotheses.first().map(|h| h.1.clone()).unwrap_or_default();
        if !top.is_empty() {
            push(top.clone());
        }
        for (_, h) in hypotheses.iter().skip(1).take(3) {
            push(h.clone());
        }
        // Single-cause restarts guard a multiple-fault favourite against a single fault
        // it over-explains; a triple favourite's calls go to other multiple faults.
        if top.len() < 3 {
            for &i in order.iter().take(2) {
                push(vec![i]);
            }
        }
        if top.len() > 1 {
            for k in 0..top.len() {
                let mut s = top.clone();
                s.remove(k);
                push(s);
            }
        }
        starts.retain(|s| !s.is_empty());
        // The healthy machine is among the candidates refinement returns.
        let (mut scored, spent) = super::refine::refine(
            sim,
            &self.causes,
            &self.model.noise,
            symptoms,
            &starts,
            fractions,
            &order,
            budget,
            self.smallest_fault,
            self.model.threshold,
            &self.model.nominal,
        );
        normalise(&mut scored);
        scored.sort_by(|a, b| b.1.weight.total_cmp(&a.1.weight));
        (scored.into_iter().map(|(_, c)| c).collect(), spent)
    }
}
