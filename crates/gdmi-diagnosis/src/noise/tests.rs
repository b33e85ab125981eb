//! The noise model: quantiles, false-alarm rates, a sensor's covariance, and the checks.

use super::*;

#[test]
fn quantiles_match_the_tables() {
    assert!((normal_quantile(0.975) - 1.959_964).abs() < 1e-5);
    assert!((normal_quantile(0.01) + 2.326_348).abs() < 1e-5);
    // χ² 0.99 quantiles: 6.635 (1), 9.210 (2), 23.209 (10), 37.566 (20).
    for (k, q) in [(1, 6.635), (2, 9.210), (10, 23.209), (20, 37.566)] {
        let got = chi2_quantile(k, 0.99);
        assert!((got - q).abs() / q < 3e-3, "k = {k}: {got} vs {q}");
    }
}

#[test]
fn noisy_healthy_symptoms_exceed_the_threshold_about_alpha_of_the_time() {
    let noise = NoiseModel::independent(vec![0.1, 2.0, 0.5, 0.05, 1.0, 3.0]);
    let clean = [1.0, 20.0, -3.0, 0.2, 7.0, 0.0];
    let t = NoiseModel::threshold(clean.len(), 0.01);
    let mut rng = gdmi_core::rng::stream(3, 0);
    let n = 20_000;
    let alarms = (0..n)
        .filter(|_| {
            let mut y = clean;
            noise.perturb(&mut y, &mut rng);
            noise.chi2(&y, &clean) > t
        })
        .count();
    let rate = alarms as f64 / n as f64;
    // 1 % expected; the binomial standard error at n = 20 000 is 0.07 %.
    assert!((0.0075..0.0125).contains(&rate), "false-alarm rate {rate}");
}

/// Three symptoms read off one sensor sampled every second for 100 s — a mean over
/// 0–20 s, a mean over 10–40 s (sharing 10–20 s with the first) and the value at
/// 15 s (inside both) — and one symptom of its own.
fn sensor_model(bias: f64, drift: f64) -> NoiseModel {
    use gdmi_core::features::{Feature, Window};
    let times: Vec<f64> = (0..=100).map(f64::from).collect();
    let window = |a, b| Window {
        from: Some(a),
        to: Some(b),
    };
    let features = [
        (0, Feature::Mean(window(0.0, 20.0))),
        (2, Feature::Mean(window(10.0, 40.0))),
        (3, Feature::At(15.5)),
    ];
    let reads = features
        .iter()
        .map(|(j, f)| {
            let (first, w) = f.weights(&times).unwrap();
            Reading::new(*j, first, w, &times)
        })
        .collect();
    let sensor = Sensor {
        signal: "y".into(),
        noise: 0.3,
        bias,
        drift,
        samples: times.len(),
        reads,
    };
    NoiseModel::with_sensors(&[0.0, 0.2, 0.0, 0.0], vec![sensor]).unwrap()
}

#[test]
fn a_sensors_noise_drawn_per_sample_has_the_covariance_the_model_derives() {
    let noise = sensor_model(0.05, 0.002);
    let c = noise.covariance();
    // The mean over 21 samples with the trapezoid's half weights at its ends:
    // 0.3² (19 + 2·0.25) / 20² plus the bias's 0.05² and the drift at t̄ = 10 s.
    let want = 0.09 * 19.5 / 400.0 + 0.0025 + (0.002f64 * 10.0).powi(2);
    assert!((c[(0, 0)] - want).abs() < 1e-12, "{} vs {want}", c[(0, 0)]);
    assert_eq!(noise.std[1], 0.2, "a symptom of its own keeps its noise");
    assert!(c[(0, 2)] > 0.0 && c[(1, 0)] == 0.0);
    let mut rng = gdmi_core::rng::stream(5, 0);
    let n = 40_000;
    let mut sum = DMatrix::<f64>::zeros(4, 4);
    for _ in 0..n {
        let mut y = [0.0; 4];
        noise.perturb(&mut y, &mut rng);
        let v = DVector::from_row_slice(&y);
        sum += &v * v.transpose();
    }
    let empirical = sum / n as f64;
    for i in 0..4 {
        for j in 0..4 {
            let r = (empirical[(i, j)] - c[(i, j)]) / (c[(i, i)] * c[(j, j)]).sqrt();
            // The standard error of a correlation at n = 40 000 is 0.005.
            assert!(
                r.abs() < 0.025,
                "({i}, {j}): {} vs {}",
                empirical[(i, j)],
                c[(i, j)]
            );
        }
    }
}

#[test]
fn the_test_in_whitened_units_keeps_its_false_alarm_rate_under_shared_noise() {
    // A bias as large as the white noise correlates the readings strongly: tested as
    // if independent they alarm far more often than asked; whitened, at the rate asked.
    let noise = sensor_model(0.3, 0.0);
    let independent = NoiseModel::independent(noise.std.clone());
    let clean = [1.0, 2.0, 3.0, 4.0];
    let t = NoiseModel::threshold(4, 0.01);
    let mut rng = gdmi_core::rng::stream(6, 0);
    let n = 20_000;
    let (mut whitened, mut diagonal) = (0, 0);
    for _ in 0..n {
        let mut y = clean;
        noise.perturb(&mut y, &mut rng);
        whitened += usize::from(noise.chi2(&y, &clean) > t);
        diagonal += usize::from(independent.chi2(&y, &clean) > t);
    }
    let (w, d) = (whitened as f64 / n as f64, diagonal as f64 / n as f64);
    assert!((0.0075..0.0125).contains(&w), "whitened: {w}");
    assert!(d > 0.03, "as if independent: {d}");
}

#[test]
fn sensors_that_cannot_be_measured_in_or_disagree_with_the_noise_are_refused() {
    let good = sensor_model(0.0, 0.0);
    assert_eq!(good.check(4), Ok(()));
    let mut twice = good.sensors[0].clone();
    let again = Reading {
        symptom: 1,
        ..twice.reads[0].clone()
    };
    twice.reads.push(again);
    let e = NoiseModel::with_sensors(&[0.0; 4], vec![twice.clone()]).unwrap_err();
    assert_eq!(
        e.field, "noise.sensors",
        "the same samples read the same way: {e}"
    );
    // Whatever the noise: the factorisation's last pivot is rounding, not always 0.
    for noise in [0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 0.9, 1.3, 2.0, 3.0, 7.7] {
        let s = Sensor {
            noise,
            ..twice.clone()
        };
        let e = NoiseModel::with_sensors(&[0.0; 4], vec![s]).unwrap_err();
        assert_eq!(e.field, "noise.sensors", "noise {noise}: {e}");
    }
    // A hostile model file's reading that ends past the end of the addresses.
    let mut far = good.sensors[0].clone();
    far.reads[0].first = usize::MAX;
    let e = NoiseModel::with_sensors(&[1.0; 4], vec![far]).unwrap_err();
    assert_eq!(e.field, "noise.sensors[0].reads[0].weights");
    let mut moved = good.clone();
    moved.std[2] *= 1.5;
    assert_eq!(moved.check(4).unwrap_err().field, "noise.std[2]");
    let mut read_twice = good.sensors[0].clone();
    read_twice.reads[1].symptom = 0;
    let e = NoiseModel::with_sensors(&[1.0; 4], vec![read_twice]).unwrap_err();
    assert_eq!(e.field, "noise.sensors[0].reads[1].symptom");
    let mut beyond = good.sensors[0].clone();
    beyond.samples = 30;
    let e = NoiseModel::with_sensors(&[1.0; 4], vec![beyond]).unwrap_err();
    assert_eq!(e.field, "noise.sensors[0].reads[1].weights");
    // Round trip through the model file's JSON.
    let json = serde_json::to_string(&good).unwrap();
    let back: NoiseModel = serde_json::from_str(&json).unwrap();
    assert_eq!(back, good);
    assert_eq!(
        back.chi2(&[1.0, 0.0, 0.0, 0.0], &[0.0; 4]),
        good.chi2(&[1.0, 0.0, 0.0, 0.0], &[0.0; 4])
    );
}
