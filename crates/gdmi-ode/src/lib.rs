//! gdmi-ode: the one fixed-step integrator of the physics plant crates.
//!
//! The classical fourth-order Runge–Kutta step on a state of fixed width. The plants
//! step with a fixed internal step of their own, so the same binary gives the same
//! numbers in every host (the built-in plant, the FMU in gdmi, the FMU in FMPy).

/// One classical RK4 step of `h` from time `t` for `dx/dt = f(t, x)`.
pub fn rk4_step<const N: usize>(
    x: &mut [f64; N],
    t: f64,
    h: f64,
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
) {
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &add(x, &k1, 0.5 * h));
    let k3 = f(t + 0.5 * h, &add(x, &k2, 0.5 * h));
    let k4 = f(t + h, &add(x, &k3, h));
    for i in 0..N {
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

/// Integrates from `t` over `span` in steps of at most `h`: whole steps, then one shorter
/// step for the remainder, so that no span is silently truncated. Calls `after` with the
/// state after each step (plants clamp there) and returns the end time.
pub fn integrate<const N: usize>(
    x: &mut [f64; N],
    t: f64,
    span: f64,
    h: f64,
    f: impl Fn(f64, &[f64; N]) -> [f64; N],
    mut after: impl FnMut(&mut [f64; N]),
) -> f64 {
    let end = t + span;
    let whole = (span / h * (1.0 + 1e-12)).floor() as u64;
    let mut now = t;
    for i in 0..whole {
        rk4_step(x, now, h, &f);
        after(x);
        now = t + (i + 1) as f64 * h;
    }
    let rest = end - now;
    // A remainder below a billionth of a step is rounding, not a step.
    if rest > 1e-9 * h {
        rk4_step(x, now, rest, &f);
        after(x);
    }
    end
}

fn add<const N: usize>(x: &[f64; N], k: &[f64; N], s: f64) -> [f64; N] {
    let mut y = *x;
    for i in 0..N {
        y[i] += s * k[i];
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_is_fourth_order_on_exponential_decay() {
        // dx/dt = -x from 1 over 1 s: error shrinks ~16x when the step halves.
        let err = |h: f64| {
            let mut x = [1.0];
            integrate(&mut x, 0.0, 1.0, h, |_, x| [-x[0]], |_| {});
            (x[0] - (-1.0f64).exp()).abs()
        };
        let ratio = err(0.1) / err(0.05);
        assert!((14.0..18.0).contains(&ratio), "ratio {ratio}");
        assert!(err(0.01) < 1e-10);
    }

    #[test]
    fn spans_that_are_not_multiples_of_the_step_are_integrated_whole() {
        // dx/dt = 1: x grows by exactly the span, whatever the step.
        let mut x = [0.0];
        let mut steps = 0;
        let end = integrate(&mut x, 2.0, 0.75, 0.2, |_, _| [1.0], |_| steps += 1);
        assert_eq!(end, 2.75);
        assert!((x[0] - 0.75).abs() < 1e-15, "{}", x[0]);
        assert_eq!(steps, 4, "three whole steps of 0.2 and one of 0.15");
        let mut x = [0.0];
        let mut steps = 0;
        integrate(&mut x, 0.0, 1.0, 0.1, |_, _| [1.0], |_| steps += 1);
        assert_eq!(steps, 10, "no sliver step from rounding");
    }

    #[test]
    fn the_time_argument_reaches_the_right_hand_side() {
        // dx/dt = t from 0 to 2: x = 2 exactly (RK4 integrates polynomials of degree 3).
        let mut x = [0.0];
        integrate(&mut x, 0.0, 2.0, 0.5, |t, _| [t], |_| {});
        assert!((x[0] - 2.0).abs() < 1e-14);
    }
}
