//! Features of an output trace: the numbers an outcome component reads off a signal.
//!
//! A trace is the signal at the communication points, taken as linear in between, so
//! windows, instants and crossings between points are interpolated and the integrals
//! (`mean`, `rms`, `integral`) are exact for that piecewise-linear signal.

/// A time window; either end open means the run's own end.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Window {
    pub from: Option<f64>,
    pub to: Option<f64>,
}

impl Window {
    /// The window from `from` to `to` [s].
    pub fn between(from: f64, to: f64) -> Window {
        Window {
            from: Some(from),
            to: Some(to),
        }
    }
}

/// Which way a crossing goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// The signal reaches the threshold from below (or starts at or above it).
    Up,
    /// The signal reaches the threshold from above (or starts at or below it).
    Down,
}

/// What an outcome component reads off its signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Feature {
    /// The last value.
    Final,
    /// The value at a time.
    At(f64),
    Mean(Window),
    Min(Window),
    Max(Window),
    /// Root mean square.
    Rms(Window),
    /// The time integral.
    Integral(Window),
    /// The first time within the window the signal reaches `threshold`; the window's end
    /// when it never does.
    Crossing {
        threshold: f64,
        direction: Direction,
        window: Window,
    },
}

impl Feature {
    /// The names a spec may use.
    pub const NAMES: [&'static str; 8] = [
        "final", "at", "mean", "min", "max", "rms", "integral", "crossing",
    ];

    /// The feature of the signal `x` sampled at times `t` (increasing, same length, at
    /// least one point).
    pub fn of(&self, t: &[f64], x: &[f64]) -> f64 {
        let n = t.len().min(x.len());
        let (t, x) = (&t[..n], &x[..n]);
        if n == 0 {
            return f64::NAN;
        }
        match *self {
            Feature::Final => x[n - 1],
            Feature::At(time) => value_at(t, x, time),
            Feature::Mean(w) => {
                let (a, b) = bounds(t, w);
                if b > a {
                    integral(t, x, a, b, false) / (b - a)
                } else {
                    value_at(t, x, a)
                }
            }
            Feature::Rms(w) => {
                let (a, b) = bounds(t, w);
                if b > a {
                    (integral(t, x, a, b, true) / (b - a)).sqrt()
                } else {
                    value_at(t, x, a).abs()
                }
            }
            Feature::Integral(w) => {
                let (a, b) = bounds(t, w);
                integral(t, x, a, b, false)
            }
            Feature::Min(w) => extreme(t, x, w, f64::min),
            Feature::Max(w) => extreme(t, x, w, f64::max),
            Feature::Crossing {
                threshold,
                direction,
                window,
            } => crossing(t, x, threshold, direction, window),
        }
    }

    /// For a feature linear in the signal (`final`, `at`, `mean`, `integral`), its weights
    /// on the samples at times `t`: the feature of `x` is `Σ w[i] x[first + i]`, and the
    /// pair is `(first, w)`, the weights from the first to the last sample it reads.
    /// `None` for the others (`min`, `max`, `rms`, `crossing`), which are not.
    pub fn weights(&self, t: &[f64]) -> Option<(usize, Vec<f64>)> {
        let n = t.len();
        if n == 0 {
            return None;
        }
        let mut w = vec![0.0; n];
        match *self {
            Feature::Final => w[n - 1] = 1.0,
            Feature::At(time) => interpolation(t, time, 1.0, &mut w),
            Feature::Mean(win) => {
                let (a, b) = bounds(t, win);
                if b > a {
                    integral_weights(t, a, b, 1.0 / (b - a), &mut w);
                } else {
                    interpolation(t, a, 1.0, &mut w);
                }
            }
            Feature::Integral(win) => {
                let (a, b) = bounds(t, win);
                integral_weights(t, a, b, 1.0, &mut w);
            }
            Feature::Min(_) | Feature::Max(_) | Feature::Rms(_) | Feature::Crossing { .. } => {
                return None
            }
        }
        let first = w.iter().position(|&v| v != 0.0).unwrap_or(0);
        let last = w.iter().rposition(|&v| v != 0.0).unwrap_or(0);
        Some((first, w[first..=last.max(first)].to_vec()))
    }
}

/// Adds `scale` times the weights of [`value_at`]`(t, ·, time)` to `w`.
fn interpolation(t: &[f64], time: f64, scale: f64, w: &mut [f64]) {
    let i = t.partition_point(|&s| s <= time);
    if i == 0 {
        w[0] += scale;
    } else if i == t.len() {
        w[t.len() - 1] += scale;
    } else if t[i] == t[i - 1] {
        w[i] += scale;
    } else {
        let u = (time - t[i - 1]) / (t[i] - t[i - 1]);
        w[i - 1] += scale * (1.0 - u);
        w[i] += scale * u;
    }
}

/// Adds `scale` times the weights of [`integral`]`(t, ·, a, b, false)` to `w`.
fn integral_weights(t: &[f64], a: f64, b: f64, scale: f64, w: &mut [f64]) {
    for i in 1..t.len() {
        let (s0, s1) = (t[i - 1].max(a), t[i].min(b));
        if s1 <= s0 {
            continue;
        }
        let half = scale * (s1 - s0) / 2.0;
        interpolation(t, s0, half, w);
        interpolation(t, s1, half, w);
    }
}

/// The window clipped to the trace.
fn bounds(t: &[f64], w: Window) -> (f64, f64) {
    let (first, last) = (t[0], t[t.len() - 1]);
    let a = w.from.unwrap_or(first).clamp(first, last);
    let b = w.to.unwrap_or(last).clamp(first, last);
    (a, b.max(a))
}

/// Linear interpolation; held constant outside the trace.
fn value_at(t: &[f64], x: &[f64], time: f64) -> f64 {
    interpolate(t, x, t.partition_point(|&s| s <= time), time)
}

/// [`value_at`] with its search done: `i` is the first index whose time is after `time`.
#[inline]
fn interpolate(t: &[f64], x: &[f64], i: usize, time: f64) -> f64 {
    if i == 0 {
        return x[0];
    }
    if i == t.len() {
        return x[t.len() - 1];
    }
    let (t0, t1) = (t[i - 1], t[i]);
    if t1 == t0 {
        return x[i];
    }
    x[i - 1] + (x[i] - x[i - 1]) * (time - t0) / (t1 - t0)
}

/// ∫ x dt (or ∫ x² dt) over [a, b] of the piecewise-linear signal.
fn integral(t: &[f64], x: &[f64], a: f64, b: f64, squared: bool) -> f64 {
    let mut sum = 0.0;
    // Only the segments that can overlap [a, b] (times ascend): the others add nothing,
    // so the sum is the same, term for term, as over every segment.
    let after_a = t.partition_point(|&s| s <= a);
    let last = (t.partition_point(|&s| s < b) + 1).min(t.len());
    // The search of each segment's ends, as `value_at`'s, walked forward from the last:
    // the ends only grow, so each is found where the search would find it.
    let mut after = after_a;
    let mut find = |time: f64| {
        while after < t.len() && t[after] <= time {
            after += 1;
        }
        after
    };
    for i in after_a.max(1)..last {
        let (s0, s1) = (t[i - 1].max(a), t[i].min(b));
        if s1 <= s0 {
            continue;
        }
        let (y0, y1) = (
            interpolate(t, x, find(s0), s0),
            interpolate(t, x, find(s1), s1),
        );
        sum += if squared {
            (s1 - s0) * (y0 * y0 + y0 * y1 + y1 * y1) / 3.0
        } else {
            (s1 - s0) * (y0 + y1) / 2.0
        };
    }
    sum
}

fn extreme(t: &[f64], x: &[f64], w: Window, pick: fn(f64, f64) -> f64) -> f64 {
    let (a, b) = bounds(t, w);
    t.iter()
        .zip(x)
        .filter(|(&s, _)| s > a && s < b)
        .map(|(_, &v)| v)
        .fold(pick(value_at(t, x, a), value_at(t, x, b)), pick)
}

fn crossing(t: &[f64], x: &[f64], threshold: f64, direction: Direction, w: Window) -> f64 {
    let (a, b) = bounds(t, w);
    let reached = |v: f64| match direction {
        Direction::Up => v >= threshold,
        Direction::Down => v <= threshold,
    };
    let mut s0 = a;
    let mut y0 = value_at(t, x, a);
    if reached(y0) {
        return a;
    }
    let later = t
        .iter()
        .copied()
        .filter(|&s| s > a && s < b)
        .chain(std::iter::once(b));
    for s1 in later {
        let y1 = value_at(t, x, s1);
        if reached(y1) {
            return s0 + (s1 - s0) * (threshold - y0) / (y1 - y0);
        }
        (s0, y0) = (s1, y1);
    }
    b
}

#[cfg(test)]
#[path = "features_tests.rs"]
mod tests;
