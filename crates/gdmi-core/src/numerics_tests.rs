//! Tests of the shared numerics.

use super::*;

#[test]
fn a_rounded_action_is_probed_by_a_whole_step_toward_the_room_it_has() {
    // An integer in [−10, 10]: one step is 0.1 in search coordinates (range 2).
    let int = Component {
        quantum: Some(1.0),
        ..Component::linear("n", "1", -10.0, 10.0)
    };
    assert_eq!(probe_length(&int, 0.02), 0.1);
    assert_eq!(probe_length(&int, 0.5), 0.5);
    assert_eq!(
        probe_length(&Component::linear("x", "m", -10.0, 10.0), 0.02),
        0.02
    );
    // A Boolean in [0, 1]: one step is the whole box, so the probe goes to the end
    // the value is not at (forward and backward both leave the box).
    let boolean = Component {
        quantum: Some(1.0),
        ..Component::linear("b", "1", 0.0, 1.0)
    };
    let h = probe_length(&boolean, 0.02);
    assert_eq!(h, 2.0);
    assert_eq!(difference_probe(&[0.4, -0.3], 1, h), [0.4, 1.0]);
    assert_eq!(difference_probe(&[0.4, 0.3], 1, h), [0.4, -1.0]);
    // Probes of at most 1 keep their rule: forward, else backward.
    assert_eq!(difference_probe(&[0.0, 0.99], 1, 0.02), [0.0, 0.97]);
    assert_eq!(difference_probe(&[0.0, 0.5], 1, 0.25), [0.0, 0.75]);
}

#[test]
fn a_direction_probe_moves_a_rounded_action_by_a_whole_step_and_others_as_asked() {
    let x = Component::linear("x", "m", -10.0, 10.0);
    let int = Component {
        quantum: Some(1.0),
        ..Component::linear("n", "1", -10.0, 10.0)
    };
    let boolean = Component {
        quantum: Some(1.0),
        ..Component::linear("b", "1", 0.0, 1.0)
    };
    let cs = [x, int.clone(), boolean];
    // The real action moves by its part of the step, even out of the box; the integer's
    // 0.01 becomes one whole step (0.1) with its sign; the Boolean goes to the end it
    // is not at.
    let got = direction_probe(&[0.995, 0.2, -1.0], &[0.01, -0.01, 0.001], &cs);
    assert_eq!(got, [0.995 + 0.01, 0.2 - 0.1, 1.0]);
    // A part of exactly 0 stays 0; a step that would leave the box goes backward.
    let got = direction_probe(&[0.0, 0.95, 1.0], &[0.0, 0.02, 0.0], &cs);
    assert_eq!(got, [0.0, 0.95 - 0.1, 1.0]);
    // Parts longer than a step are kept.
    let got = direction_probe(&[0.0, 0.0], &[0.3, -0.3], &cs[..2]);
    assert_eq!(got, [0.3, -0.3]);
    assert_eq!(direction_probe(&[0.5], &[0.25], &[int]), [0.75]);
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

#[test]
fn search_coordinates_round_trip_and_unwrap_angles() {
    let c = [
        Component::linear("x", "m", 0.0, 4.0),
        Component::joint("q", crate::Encoding::Angle),
    ];
    let at = to_search(&c, &[1.0, 3.0], None);
    assert!((at[0] + 0.5).abs() < 1e-12);
    let back = from_search(&c, &at);
    assert!((back[0] - 1.0).abs() < 1e-12 && (back[1] - 3.0).abs() < 1e-12);
    // -3.0 rad next to +3.0 rad is the short way round: just past +1 in search units.
    let near = to_search(&c, &[1.0, -3.0], Some(&at));
    assert!(near[1] > 1.0 && (near[1] - at[1]).abs() < 0.2, "{near:?}");
    assert!((from_search(&c, &near)[1] + 3.0).abs() < 1e-12);
}

#[test]
fn a_probe_stays_inside_the_box() {
    assert_eq!(difference_probe(&[0.0, 0.99], 1, 0.02), vec![0.0, 0.97]);
    assert_eq!(difference_probe(&[0.0, 0.5], 0, 0.02), vec![0.02, 0.5]);
}

fn levenberg(j: &DMatrix<f64>, r: &[f64], mu: f64) -> DVector<f64> {
    damped_least_squares(j, r, Damping::Levenberg(mu), None).unwrap()
}

#[test]
fn a_damped_step_solves_a_well_posed_linear_model() {
    let j = DMatrix::from_row_slice(2, 2, &[2.0, 0.0, 0.0, 0.5]);
    let s = levenberg(&j, &[-1.0, -1.0], 1e-9);
    assert!(
        (s[0] - 0.5).abs() < 1e-6 && (s[1] - 2.0).abs() < 1e-6,
        "{s:?}"
    );
    // Redundant: the smallest of the many exact steps.
    let j = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
    let s = levenberg(&j, &[-2.0], 1e-9);
    assert!(
        (s[0] - 1.0).abs() < 1e-6 && (s[1] - 1.0).abs() < 1e-6,
        "{s:?}"
    );
}

#[test]
fn the_minimum_norm_form_and_the_normal_equations_give_one_step() {
    // 2 residuals, 5 components: unbounded, the 2 × 2 system is solved; bounds far
    // away change nothing but the form (the 5 × 5 normal equations).
    let j = DMatrix::from_fn(2, 5, |i, k| ((i * 5 + k) as f64 * 0.7).sin());
    let r = [0.3, -1.1];
    let bounds = [(-1e9, 1e9); 5];
    let x = [0.0; 5];
    for mu in [1e-3, 0.1, 10.0] {
        let small = levenberg(&j, &r, mu);
        let within = Bounds {
            x: &x,
            bounds: &bounds,
        };
        let normal = damped_least_squares(&j, &r, Damping::Levenberg(mu), Some(within)).unwrap();
        assert!((&small - &normal).norm() < 1e-12 * small.norm(), "μ {mu}");
        // It does decrease the model's residual.
        let after = DVector::from_column_slice(&r) + &j * &small;
        assert!(after.norm() < DVector::from_column_slice(&r).norm());
    }
}

#[test]
fn marquardt_damping_does_not_care_about_a_components_units() {
    let j = DMatrix::from_row_slice(3, 2, &[1.0, 0.5, 0.2, 1.0, 0.3, 0.1]);
    let r = [1.0, -0.5, 0.25];
    let s = damped_least_squares(&j, &r, Damping::Marquardt(0.5), None).unwrap();
    // The second component in units a thousand times larger.
    let mut scaled = j.clone();
    scaled.column_mut(1).scale_mut(1000.0);
    let t = damped_least_squares(&scaled, &r, Damping::Marquardt(0.5), None).unwrap();
    assert!((t[0] - s[0]).abs() < 1e-6, "{s} {t}");
    assert!((t[1] * 1000.0 - s[1]).abs() < 1e-5, "{s} {t}");
    // Levenberg damping does: the large column takes the step.
    let l = damped_least_squares(&scaled, &r, Damping::Levenberg(0.5), None).unwrap();
    assert!((l[0] - s[0]).abs() > 1e-3, "{l}");
}

#[test]
fn a_bounded_step_holds_what_sits_on_a_bound_and_pushes_out() {
    // ½‖x − (2, 0.5)‖² from (1, 0): the first component would leave the box.
    let j = DMatrix::identity(2, 2);
    let (x, bounds) = ([1.0, 0.0], [(-1.0, 1.0); 2]);
    let within = Bounds {
        x: &x,
        bounds: &bounds,
    };
    let step =
        damped_least_squares(&j, &[-1.0, -0.5], Damping::Levenberg(0.0), Some(within)).unwrap();
    assert_eq!(step[0], 0.0);
    assert!((step[1] - 0.5).abs() < 1e-12);
    // Coupled: holding the first, the second makes up for it.
    let j = DMatrix::from_row_slice(1, 2, &[1.0, 1.0]);
    let step = damped_least_squares(&j, &[-1.0], Damping::Levenberg(1e-9), Some(within)).unwrap();
    assert_eq!(step[0], 0.0);
    assert!((step[1] - 1.0).abs() < 1e-6, "{step}");
    // Nothing can move: every component held, the step is zero.
    let x = [1.0, 1.0];
    let within = Bounds {
        x: &x,
        bounds: &bounds,
    };
    let step = damped_least_squares(&j, &[-1.0], Damping::Levenberg(1e-9), Some(within)).unwrap();
    assert_eq!(step.norm(), 0.0);
}

#[test]
fn broyden_makes_the_model_agree_with_the_observed_step() {
    let mut j = DMatrix::zeros(2, 2);
    broyden(&mut j, &[0.0, 0.0], &[0.0, 0.0], &[1.0, 0.0], &[3.0, -1.0]);
    assert_eq!(j[(0, 0)], 3.0);
    assert_eq!(j[(1, 0)], -1.0);
    assert_eq!(j[(0, 1)], 0.0);
}
