//! A fitting best explanation does not take the weight of the neighbours it cannot rule
//! out: on the synthetic machine of [`super::tests`], a large leak with a bias a little
//! below its detection limit.

use super::tests::{noise, problem};
use super::*;

/// Refinement of `draws` noisy runs of `truth` (noise stream `stream`), each from the
/// net's favourite the leak alone with a 60-call budget: the candidates of each, their
/// weights normalised.
fn from_the_leak(truth: &[f64], stream: u64, draws: u64) -> Vec<Vec<(f64, Candidate)>> {
    let (p, _) = problem();
    let causes = p.actions.components().to_vec();
    let mut sim = simulate::Simulator::new(&p).unwrap();
    let noise = noise();
    let healthy = sim.run(&scenario::nominal(&causes), &mut 0).unwrap();
    let threshold = NoiseModel::threshold(6, 1e-2);
    (0..draws)
        .map(|k| {
            let mut y = sim.run(truth, &mut 0).unwrap();
            noise.perturb(&mut y, &mut gdmi_core::rng::stream(stream, k));
            let (mut scored, _) = refine::refine(
                &mut sim,
                &causes,
                &noise,
                &y,
                &[vec![0]],
                &[0.5, 0.0, 0.0, 0.0, 0.0],
                &[0, 3, 4, 2, 1],
                60,
                SMALLEST_FAULT,
                threshold,
                &healthy,
            );
            magnitudes::normalise(&mut scored);
            scored
        })
        .collect()
}

#[test]
fn a_fitting_favourite_shares_its_weight_with_the_neighbour_it_cannot_rule_out() {
    // The bias's signature has a norm of about 105 noise units per unit of its range
    // fraction (1.5 and -0.5 per cm over 0.03, 2 cm to the range's end), so 0.04 cm of
    // bias shows a χ² of about 4: the leak alone still fits (the 0.99 quantile of six
    // symptoms is 16.8), and so does the leak with the bias. The net's favourite is the
    // leak alone: the pair is never proposed.
    let draws = 40;
    let (mut pair_weight, mut pair_listed, mut predicted) = (0.0, 0, 0);
    for scored in from_the_leak(&[0.5, 0.04, 1.0, 0.0, 0.0], 21, draws) {
        let total: f64 = scored.iter().map(|(_, c)| c.weight).sum();
        assert!((total - 1.0).abs() < 1e-9, "{total}");
        for (_, c) in &scored {
            // A predicted candidate made no call of its own.
            assert!(!c.predicted || c.plant_calls == 0, "{c:?}");
            predicted += usize::from(c.predicted);
        }
        if let Some((_, c)) = scored.iter().find(|(_, c)| c.faulty == vec![0, 1]) {
            pair_listed += 1;
            pair_weight += c.weight;
        }
    }
    // Screened once the leak fits, the pair is a candidate in every draw, and it keeps a
    // share of the weight: neither ruled out nor certain.
    assert_eq!(
        pair_listed, draws,
        "the pair listed in {pair_listed} of {draws} draws"
    );
    let mean = pair_weight / draws as f64;
    assert!(
        (0.05..0.9).contains(&mean),
        "mean weight of the true pair {mean}"
    );
    // The neighbours not worth a fit are reported at their predictions.
    assert!(predicted > 0);
}

#[test]
fn a_fitting_favourite_shares_its_weight_with_sets_two_changes_away() {
    // The leak alone, under noise: its best explanation is (mostly) the leak, and a set
    // that adds two causes at next to nothing (clog and twin, which act alike, or the bias
    // and R) explains the symptoms as well and pays only its prior and Occam factors. Such
    // a set is no neighbour of the leak, so only the screening of every fault set weighs
    // it.
    let draws = 20;
    let (mut listed, mut far_weight) = (0u64, 0.0);
    for scored in from_the_leak(&[0.5, 0.0, 1.0, 0.0, 0.0], 22, draws) {
        let best = &scored
            .iter()
            .max_by(|a, b| a.1.weight.total_cmp(&b.1.weight))
            .unwrap()
            .1
            .faulty;
        // Sets that are no neighbour of the best: more than one cause added or removed,
        // and not one swapped for another.
        let far: Vec<&Candidate> = scored
            .iter()
            .map(|(_, c)| c)
            .filter(|c| {
                let added = c.faulty.iter().filter(|i| !best.contains(i)).count();
                let removed = best.iter().filter(|i| !c.faulty.contains(i)).count();
                added + removed >= 2 && !(added == 1 && removed == 1)
            })
            .collect();
        listed += u64::from(!far.is_empty());
        far_weight += far.iter().map(|c| c.weight).sum::<f64>();
    }
    assert!(
        listed >= draws * 9 / 10,
        "sets no neighbour of the best listed in {listed} of {draws}"
    );
    // Weighed, not made likely: together they keep a small share.
    let mean = far_weight / draws as f64;
    assert!((1e-4..0.2).contains(&mean), "their mean weight {mean}");
}
