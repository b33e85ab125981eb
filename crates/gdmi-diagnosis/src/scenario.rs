//! Fault scenarios: which causes are faulty and how much, drawn as `evaluate --scenarios`
//! and training draw them (10 % nominal, 50 % single, 30 % double, 10 % triple faults;
//! magnitudes uniform in [0.05, 1] of each cause's range). With linear constraints on the
//! causes (a fault budget), scenarios are drawn from that mix conditioned on feasibility
//! ([`Scenario::sample_feasible`]).

use gdmi_core::encoding::Component;
use gdmi_core::projector::{ProjectionError, Projector};
use gdmi_core::rng::Rng;
use rand::seq::index::sample;
use rand::Rng as _;

/// Probabilities of 0, 1, 2 and 3 simultaneous faults.
pub const FAULT_COUNT_PRIOR: [f64; 4] = [0.1, 0.5, 0.3, 0.1];

/// The smallest and largest magnitude of a sampled fault, as a fraction of the way from
/// the healthy value to the end of the cause's range.
pub const MAGNITUDE: (f64, f64) = (0.05, 1.0);

/// The healthy value of a cause: the spec's `healthy:` when it declares one (a pump
/// efficiency of 1 that faults lower), else 0 when the range holds it (a leak of 0, a
/// bias of 0), else the range's end nearest to 0. Every "which side of healthy" —
/// scenarios, probes, fits, scores — is measured from here ([`fraction`]).
pub fn healthy(c: &Component) -> f64 {
    c.healthy.unwrap_or(0.0).clamp(c.lo, c.hi)
}

/// The healthy values of all causes: the nominal machine.
pub fn nominal(causes: &[Component]) -> Vec<f64> {
    causes.iter().map(healthy).collect()
}

/// A cause's value as a signed fraction of its range's width away from healthy, the
/// unit in which magnitudes are learned, refined and scored (`rmse_pct` is 100 × this).
pub fn fraction(c: &Component, value: f64) -> f64 {
    (value - healthy(c)) / c.span()
}

/// The inverse of [`fraction`], clamped into the range.
pub fn from_fraction(c: &Component, f: f64) -> f64 {
    (healthy(c) + f * c.span()).clamp(c.lo, c.hi)
}

/// The fault hypotheses a diagnoser tells apart: the healthy machine, then every set of
/// one, two, ... up to `max_faults` faulty causes (ascending indices), in a fixed order.
pub fn hypotheses(n: usize, max_faults: usize) -> Vec<Vec<usize>> {
    let mut out = vec![vec![]];
    let mut last: Vec<Vec<usize>> = vec![vec![]];
    for _ in 0..max_faults.min(n) {
        let mut next = vec![];
        for set in &last {
            let from = set.last().map_or(0, |&i| i + 1);
            for i in from..n {
                let mut s = set.clone();
                s.push(i);
                next.push(s);
            }
        }
        out.extend(next.iter().cloned());
        last = next;
    }
    out
}

/// The largest fault count whose hypotheses stay within `limit` classes (at most 3, the
/// most the scenario mix holds).
pub fn max_faults_within(n: usize, limit: usize) -> usize {
    (1..=3.min(n))
        .rev()
        .find(|&k| hypotheses_count(n, k) <= limit)
        .unwrap_or(1)
}

fn hypotheses_count(n: usize, k: usize) -> usize {
    let mut total = 1;
    let mut choose = 1;
    for i in 0..k {
        choose = choose * (n - i) / (i + 1);
        total += choose;
    }
    total
}

/// Draws of the faulty causes and magnitudes for a fault count before the sampler gives up
/// on that count (its feasible share is then below about 1 in 500) and takes one fewer.
pub const REJECTIONS: usize = 2000;

/// A fault count drawn from [`FAULT_COUNT_PRIOR`] (one uniform draw).
fn fault_count(rng: &mut Rng) -> usize {
    let u: f64 = rng.gen();
    let mut count = 0;
    let mut acc = FAULT_COUNT_PRIOR[0];
    while u >= acc && count < 3 {
        count += 1;
        acc += FAULT_COUNT_PRIOR[count];
    }
    count
}

/// One sampled machine: the values of every cause (physical units) and which are faulty.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub causes: Vec<f64>,
    /// Indices of the faulty causes, ascending.
    pub faulty: Vec<usize>,
}

impl Scenario {
    /// Draws a scenario: a fault count from [`FAULT_COUNT_PRIOR`] (at most the number of
    /// causes), distinct faulty causes, and for each a magnitude in [`MAGNITUDE`] toward
    /// one end of its range (either end, at random, when healthy lies inside it).
    pub fn sample(causes: &[Component], rng: &mut Rng) -> Self {
        let count = fault_count(rng);
        Self::with_count(causes, count, rng)
    }

    /// Draws a scenario inside `projector`'s feasible set (the cause ranges and any
    /// constraint rows, such as a fault budget): the fault count from the mix, then the
    /// faulty causes and their magnitudes redrawn until the machine is feasible — the mix's
    /// distribution conditioned on feasibility, so a budget makes multiple faults smaller,
    /// never relabels them. A count with no feasible draw in [`REJECTIONS`] gives way to
    /// one fewer; when even the healthy machine is infeasible, its projection is the
    /// scenario (faulty: the causes it moves by at least the smallest magnitude). Without
    /// constraint rows this is [`Scenario::sample`], draw for draw.
    pub fn sample_feasible(
        causes: &[Component],
        projector: &mut Projector,
        rng: &mut Rng,
    ) -> Result<Self, ProjectionError> {
        Self::feasible_by(causes, projector, rng, &Self::with_count)
    }

    /// [`Scenario::sample_feasible`] with the scenarios of a fault count drawn by `draw`
    /// (`draw(causes, count, rng)`: [`Scenario::with_count`], or another prior's).
    pub fn feasible_by(
        causes: &[Component],
        projector: &mut Projector,
        rng: &mut Rng,
        draw: &dyn Fn(&[Component], usize, &mut Rng) -> Scenario,
    ) -> Result<Self, ProjectionError> {
        if projector.constraints().is_empty() {
            let count = fault_count(rng);
            return Ok(draw(causes, count, rng));
        }
        let count = fault_count(rng);
        for k in (0..=count.min(causes.len())).rev() {
            let tries = if k == 0 { 1 } else { REJECTIONS };
            for _ in 0..tries {
                let s = draw(causes, k, rng);
                if projector.contains(&s.causes, 0.0) {
                    return Ok(s);
                }
            }
        }
        let mut values = nominal(causes);
        projector.project(&mut values)?;
        let faulty = causes
            .iter()
            .zip(&values)
            .enumerate()
            .filter(|(_, (c, &v))| fraction(c, v).abs() >= MAGNITUDE.0 * 0.5)
            .map(|(i, _)| i)
            .collect();
        Ok(Scenario {
            causes: values,
            faulty,
        })
    }

    /// Draws a scenario with exactly `count` faults (at most the number of causes).
    pub fn with_count(causes: &[Component], count: usize, rng: &mut Rng) -> Self {
        let count = count.min(causes.len());
        let mut values = nominal(causes);
        let mut faulty = sample(rng, causes.len(), count).into_vec();
        faulty.sort_unstable();
        for &i in &faulty {
            let c = &causes[i];
            let h = values[i];
            let m = rng.gen_range(MAGNITUDE.0..=MAGNITUDE.1);
            let (up, down) = (c.hi - h, h - c.lo);
            let toward_hi = if up > 0.0 && down > 0.0 {
                rng.gen_bool(0.5)
            } else {
                up > 0.0
            };
            values[i] = if toward_hi { h + m * up } else { h - m * down };
        }
        Scenario {
            causes: values,
            faulty,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hypotheses_are_every_set_of_up_to_k_causes() {
        let h = hypotheses(4, 2);
        assert_eq!(h.len(), 1 + 4 + 6);
        assert_eq!(h[0], Vec::<usize>::new());
        assert_eq!(h[1], vec![0]);
        assert_eq!(h[5], vec![0, 1]);
        assert_eq!(h[10], vec![2, 3]);
        assert_eq!(hypotheses(12, 3).len(), 299);
        assert_eq!(max_faults_within(12, 2000), 3);
        assert_eq!(max_faults_within(40, 2000), 2);
    }

    #[test]
    fn fault_counts_and_magnitudes_follow_the_declared_mix() {
        let causes = vec![
            Component::linear("leak", "1", 0.0, 1.0),
            Component::linear("bias", "cm", -5.0, 5.0),
            Component::linear("R", "ohm", 1.0, 3.0),
            Component::linear("clog", "1", 0.0, 0.6),
        ];
        let mut rng = gdmi_core::rng::stream(11, 0);
        let n = 20_000;
        let mut counts = [0usize; 4];
        let mut negative_bias = 0;
        for _ in 0..n {
            let s = Scenario::sample(&causes, &mut rng);
            counts[s.faulty.len()] += 1;
            for (i, (c, &v)) in causes.iter().zip(&s.causes).enumerate() {
                let f = fraction(c, v).abs();
                let width = if i == 1 { 0.5 } else { 1.0 };
                if s.faulty.contains(&i) {
                    assert!((0.05 * width - 1e-12..=width + 1e-12).contains(&f), "{f}");
                } else {
                    assert_eq!(v, healthy(c));
                }
            }
            negative_bias += usize::from(s.causes[1] < 0.0);
        }
        for (k, &p) in FAULT_COUNT_PRIOR.iter().enumerate() {
            let got = counts[k] as f64 / n as f64;
            assert!((got - p).abs() < 0.015, "{k} faults: {got} vs {p}");
        }
        // The bias is faulty in 1.4 / 4 of the scenarios (1.4 faults on average), and then
        // negative half the time (about 0.175 n): both ends of its range are used.
        assert!(negative_bias > n / 8, "{negative_bias}");
        assert_eq!(healthy(&causes[2]), 1.0);
    }

    #[test]
    fn a_declared_healthy_value_is_where_faults_are_measured_from() {
        let mut efficiency = Component::linear("efficiency", "1", 0.5, 1.0);
        // By the default rule healthy would be 0.5, the end nearest 0.
        assert_eq!(healthy(&efficiency), 0.5);
        efficiency.healthy = Some(1.0);
        let causes = vec![efficiency, Component::linear("leak", "1", 0.0, 1.0)];
        assert_eq!(nominal(&causes), vec![1.0, 0.0]);
        assert_eq!(fraction(&causes[0], 0.75), -0.5);
        assert_eq!(from_fraction(&causes[0], -0.5), 0.75);
        let mut rng = gdmi_core::rng::stream(3, 0);
        let mut faulty = 0;
        for _ in 0..2000 {
            let s = Scenario::sample(&causes, &mut rng);
            let e = s.causes[0];
            if s.faulty.contains(&0) {
                faulty += 1;
                assert!((0.5..=1.0 - 0.05 * 0.5 + 1e-12).contains(&e), "{e}");
            } else {
                assert_eq!(e, 1.0);
            }
        }
        assert!(faulty > 500, "{faulty}");
    }
}
