//! The detection limits of the synthetic machine ([`crate::tests`]), checked against the
//! detection test they stand for: a fault at its limit is detected half the time.

use crate::scenario;
use crate::simulate::Simulator;
use crate::threshold::DetectionLimits;
use rand_distr::{Distribution, StandardNormal};

#[test]
fn a_fault_at_its_detection_limit_is_detected_half_the_time() {
    let (p, _, d) = crate::tests::trained();
    let causes = p.actions.components();
    let model = d.model();
    let mut sim = Simulator::new(&p).unwrap();
    let limits = DetectionLimits::measure(&mut sim, causes, model).unwrap();
    assert!(limits.plant_calls > 0);
    let nominal = scenario::nominal(causes);
    let mut rng = gdmi_core::rng::stream(17, 0);
    let mut checked = 0;
    for (i, c) in causes.iter().enumerate() {
        for (side, end) in [c.lo, c.hi].into_iter().enumerate() {
            let Some(limit) = limits.sides[i][side] else {
                // Only a side the range does not extend to has no limit here.
                assert_eq!(end, nominal[i], "{} side {side}", c.name);
                continue;
            };
            assert!(limit > 1e-4 && limit < 0.2, "{}: {limit}", c.name);
            let mut x = nominal.clone();
            x[i] += limit * (end - nominal[i]);
            let mut calls = 0;
            let y = sim.run(&x, &mut calls).unwrap();
            let draws = 4000;
            let detected = (0..draws)
                .filter(|_| {
                    let noisy: Vec<f64> = y
                        .iter()
                        .zip(&model.noise.std)
                        .map(|(v, s)| {
                            let n: f64 = StandardNormal.sample(&mut rng);
                            v + s * n
                        })
                        .collect();
                    model.noise.chi2(&noisy, &model.nominal) > model.threshold
                })
                .count();
            let rate = detected as f64 / draws as f64;
            assert!((rate - 0.5).abs() < 0.04, "{} side {side}: {rate}", c.name);
            checked += 1;
        }
    }
    // leak, clog, twin upward, R upward (healthy 1 at its low end), bias both ways.
    assert_eq!(checked, 6);
}
