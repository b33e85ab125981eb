use super::*;
use rand::SeedableRng;

fn config(hidden: Vec<usize>, h: Activation, o: Activation) -> MlpConfig {
    MlpConfig {
        inputs: 3,
        outputs: 2,
        hidden,
        hidden_activation: h,
        output_activation: o,
        init_scale: 1.0,
    }
}

fn loss(net: &mut Mlp, x: &[f64], t: &[f64]) -> f64 {
    let mut y = vec![0.0; t.len()];
    net.predict(x, &mut y);
    0.5 * y.iter().zip(t).map(|(a, b)| (a - b) * (a - b)).sum::<f64>()
}

/// Net shapes the gradient checks run over: depths 0 to 2, every activation.
fn shapes() -> [(Vec<usize>, Activation, Activation); 4] {
    [
        (vec![5], Activation::Tanh, Activation::Linear),
        (vec![4, 6], Activation::Tanh, Activation::Tanh),
        (vec![7], Activation::Sigmoid, Activation::Sigmoid),
        (vec![], Activation::Tanh, Activation::Linear),
    ]
}

#[test]
fn backprop_gradient_matches_finite_differences() {
    let x = [0.3, -0.7, 0.9];
    let t = [0.2, -0.4];
    for (hidden, h, o) in shapes() {
        let mut rng = crate::rng::Rng::seed_from_u64(3);
        let mut net = Mlp::new(&config(hidden.clone(), h, o), &mut rng);
        let analytic = net.gradient(&x, &t);
        let p = net.params();
        let eps = 1e-6;
        for i in 0..p.len() {
            let mut q = p.clone();
            q[i] += eps;
            net.set_params(&q);
            let up = loss(&mut net, &x, &t);
            q[i] -= 2.0 * eps;
            net.set_params(&q);
            let down = loss(&mut net, &x, &t);
            let numeric = (up - down) / (2.0 * eps);
            assert!(
                (numeric - analytic[i]).abs() < 1e-7 * (1.0 + numeric.abs()),
                "{hidden:?} {h:?}/{o:?} param {i}: backprop {} vs numeric {numeric}",
                analytic[i]
            );
        }
        net.set_params(&p);
    }
}

#[test]
fn input_gradient_matches_finite_differences() {
    let x = [0.3, -0.7, 0.9];
    let v = [0.6, -1.3];
    for (hidden, h, o) in shapes() {
        let mut rng = crate::rng::Rng::seed_from_u64(4);
        let mut net = Mlp::new(&config(hidden.clone(), h, o), &mut rng);
        let mut analytic = [0.0; 3];
        net.input_gradient(&x, &v, &mut analytic);
        let vy = |net: &mut Mlp, x: &[f64]| {
            let mut y = [0.0; 2];
            net.predict(x, &mut y);
            y[0] * v[0] + y[1] * v[1]
        };
        let eps = 1e-6;
        for i in 0..3 {
            let (mut up, mut down) = (x, x);
            up[i] += eps;
            down[i] -= eps;
            let numeric = (vy(&mut net, &up) - vy(&mut net, &down)) / (2.0 * eps);
            assert!(
                (numeric - analytic[i]).abs() < 1e-7 * (1.0 + numeric.abs()),
                "{hidden:?} {h:?}/{o:?} input {i}: vjp {} vs numeric {numeric}",
                analytic[i]
            );
        }
    }
}

#[test]
fn fast_exp_agrees_with_libm() {
    for i in -38_200..=38_200 {
        let x = i as f64 * 0.001;
        let rel = ((exp(x) - x.exp()) / x.exp()).abs();
        assert!(rel < 4e-16, "{x}: {} vs {}", exp(x), x.exp());
    }
}

#[test]
fn fast_tanh_agrees_with_libm() {
    for i in -4000..=4000 {
        let z = i as f64 * 0.01;
        assert!(
            (tanh(z) - z.tanh()).abs() < 4e-16,
            "{z}: {} vs {}",
            tanh(z),
            z.tanh()
        );
    }
    assert_eq!(tanh(1e6), 1.0);
    assert_eq!(tanh(-1e6), -1.0);
}

#[test]
fn sgd_steps_reduce_the_error_at_the_trained_input() {
    let mut rng = crate::rng::Rng::seed_from_u64(5);
    let mut net = Mlp::new(
        &config(vec![8], Activation::Tanh, Activation::Linear),
        &mut rng,
    );
    let (x, t) = ([0.5, 0.1, -0.3], [0.7, -0.2]);
    let before = net.train(&x, &t, 0.1);
    for _ in 0..50 {
        net.train(&x, &t, 0.1);
    }
    let after = net.train(&x, &t, 0.1);
    assert!(after < 0.01 * before, "{before} -> {after}");
}

#[test]
fn the_same_seed_gives_the_same_net() {
    let c = config(vec![4], Activation::Tanh, Activation::Tanh);
    let a = Mlp::new(&c, &mut crate::rng::Rng::seed_from_u64(9)).params();
    let b = Mlp::new(&c, &mut crate::rng::Rng::seed_from_u64(9)).params();
    let d = Mlp::new(&c, &mut crate::rng::Rng::seed_from_u64(10)).params();
    assert_eq!(a, b);
    assert_ne!(a, d);
    let limit = (6.0f64 / 7.0).sqrt();
    assert!(a.iter().all(|w| w.abs() <= limit));
}

#[test]
fn a_non_finite_pair_teaches_nothing() {
    let mut rng = crate::rng::Rng::seed_from_u64(2);
    let mut net = Mlp::new(
        &config(vec![4], Activation::Tanh, Activation::Linear),
        &mut rng,
    );
    let before = net.params();
    assert!(net.train(&[f64::NAN, 0.0, 0.0], &[0.1, 0.2], 0.5).is_nan());
    assert!(net
        .train(&[0.1, 0.0, 0.0], &[f64::INFINITY, 0.2], 0.5)
        .is_nan());
    assert_eq!(net.params(), before);
}

#[test]
fn a_clone_learns_independently() {
    let mut rng = crate::rng::Rng::seed_from_u64(1);
    let mut net = Mlp::new(
        &config(vec![4], Activation::Tanh, Activation::Linear),
        &mut rng,
    );
    let copy = net.box_clone();
    net.train(&[1.0, 0.0, 0.0], &[1.0, 1.0], 0.5);
    assert_ne!(net.params(), copy.params());
}
