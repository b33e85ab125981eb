//! Tests of the trace features.

use super::*;

const T: [f64; 5] = [0.0, 1.0, 2.0, 3.0, 4.0];
const X: [f64; 5] = [0.0, 2.0, 4.0, 2.0, -2.0];

fn w(from: f64, to: f64) -> Window {
    Window {
        from: Some(from),
        to: Some(to),
    }
}

#[test]
fn instants_and_extremes_interpolate() {
    assert_eq!(Feature::Final.of(&T, &X), -2.0);
    assert_eq!(Feature::At(1.5).of(&T, &X), 3.0);
    assert_eq!(Feature::At(-1.0).of(&T, &X), 0.0);
    assert_eq!(Feature::At(9.0).of(&T, &X), -2.0);
    assert_eq!(Feature::Max(Window::default()).of(&T, &X), 4.0);
    assert_eq!(Feature::Min(Window::default()).of(&T, &X), -2.0);
    // A window between samples uses the interpolated ends.
    assert_eq!(Feature::Max(w(0.25, 0.75)).of(&T, &X), 1.5);
    assert_eq!(Feature::Min(w(2.5, 3.5)).of(&T, &X), 0.0);
}

#[test]
fn integrals_over_a_window_add_the_terms_of_a_sum_over_every_segment() {
    // The reference: every segment, each end found by the full search.
    let reference = |t: &[f64], x: &[f64], a: f64, b: f64, squared: bool| {
        let mut sum = 0.0;
        for i in 1..t.len() {
            let (s0, s1) = (t[i - 1].max(a), t[i].min(b));
            if s1 > s0 {
                let (y0, y1) = (value_at(t, x, s0), value_at(t, x, s1));
                sum += if squared {
                    (s1 - s0) * (y0 * y0 + y0 * y1 + y1 * y1) / 3.0
                } else {
                    (s1 - s0) * (y0 + y1) / 2.0
                };
            }
        }
        sum
    };
    // A 1 ms grid with a step (two samples at one time) and a -0.0.
    let mut t: Vec<f64> = (0..=400).map(|k| k as f64 * 1e-3).collect();
    t.insert(200, t[200]);
    let x: Vec<f64> = (0..t.len())
        .map(|k| {
            if k == 7 {
                -0.0
            } else {
                (k as f64 * 0.37).sin() * 3.0
            }
        })
        .collect();
    let windows = [
        (0.0, 0.4),
        (0.05, 0.1),
        (0.1995, 0.2005),
        (0.2, 0.25),
        (0.0123, 0.3456),
    ];
    for (a, b) in windows {
        for squared in [false, true] {
            let fast = integral(&t, &x, a, b, squared);
            let want = reference(&t, &x, a, b, squared);
            assert_eq!(
                fast.to_bits(),
                want.to_bits(),
                "[{a}, {b}] squared {squared}"
            );
        }
    }
}

#[test]
fn integrals_are_exact_for_the_piecewise_linear_signal() {
    // ∫0^4: triangles 0→4 over [0,2] = 4, 4→2→-2 over [2,4] = 3 + 0 = 3.
    assert!((Feature::Integral(Window::default()).of(&T, &X) - 7.0).abs() < 1e-12);
    assert!((Feature::Mean(Window::default()).of(&T, &X) - 7.0 / 4.0).abs() < 1e-12);
    // ∫0^1 (2t)² dt = 4/3 over a window of 1: rms = sqrt(4/3).
    assert!((Feature::Rms(w(0.0, 1.0)).of(&T, &X) - (4.0f64 / 3.0).sqrt()).abs() < 1e-12);
    // Half a segment: ∫1^1.5 (2 + 2(t-1)) dt = 1 + 0.25.
    assert!((Feature::Integral(w(1.0, 1.5)).of(&T, &X) - 1.25).abs() < 1e-12);
    // A window of zero width: the value there.
    assert_eq!(Feature::Mean(w(1.5, 1.5)).of(&T, &X), 3.0);
}

#[test]
fn the_weights_of_a_linear_feature_give_the_feature_and_the_others_have_none() {
    // An uneven grid, and windows ending between samples, at samples and outside.
    let t = [0.0, 0.5, 1.0, 2.0, 2.5, 4.0, 5.0];
    let x = [1.0, -2.0, 3.5, 0.25, 7.0, -1.5, 2.0];
    let linear = [
        Feature::Final,
        Feature::At(0.0),
        Feature::At(1.7),
        Feature::At(2.0),
        Feature::At(9.0),
        Feature::Mean(Window::default()),
        Feature::Mean(w(0.7, 2.2)),
        Feature::Mean(w(1.0, 2.5)),
        Feature::Mean(w(3.0, 3.0)),
        Feature::Integral(w(-1.0, 4.5)),
    ];
    for f in linear {
        let (first, wts) = f.weights(&t).unwrap();
        let dot: f64 = wts.iter().zip(&x[first..]).map(|(a, b)| a * b).sum();
        let want = f.of(&t, &x);
        assert!((dot - want).abs() < 1e-12, "{f:?}: {dot} vs {want}");
        assert!(wts[0] != 0.0 && wts[wts.len() - 1] != 0.0, "{f:?}: trimmed");
    }
    // The mean over [1, 2.5] reads the samples at 1, 2 and 2.5 only.
    assert_eq!(Feature::Mean(w(1.0, 2.5)).weights(&t).unwrap().0, 2);
    for f in [
        Feature::Min(Window::default()),
        Feature::Max(Window::default()),
        Feature::Rms(Window::default()),
        Feature::Crossing {
            threshold: 0.0,
            direction: Direction::Up,
            window: Window::default(),
        },
    ] {
        assert_eq!(f.weights(&t), None, "{f:?}");
    }
}

#[test]
fn crossings_interpolate_and_default_to_the_window_end() {
    let up = |thr, win| Feature::Crossing {
        threshold: thr,
        direction: Direction::Up,
        window: win,
    };
    let down = |thr, win| Feature::Crossing {
        threshold: thr,
        direction: Direction::Down,
        window: win,
    };
    assert_eq!(up(3.0, Window::default()).of(&T, &X), 1.5);
    assert_eq!(up(9.0, Window::default()).of(&T, &X), 4.0, "never: the end");
    assert_eq!(down(0.0, w(1.0, 4.0)).of(&T, &X), 3.5);
    assert_eq!(
        up(1.0, w(2.0, 4.0)).of(&T, &X),
        2.0,
        "already above at the start"
    );
    assert_eq!(up(3.0, w(0.0, 1.2)).of(&T, &X), 1.2);
}
