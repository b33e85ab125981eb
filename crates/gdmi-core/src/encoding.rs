//! Physical values (radians, metres, fault fractions) to network units and back.

use serde::{Deserialize, Serialize};

/// How one component is coded for the network.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Encoding {
    /// `[lo, hi]` mapped linearly onto `[-1, 1]`.
    Linear,
    /// Like `Linear`, but a decoded value outside the range wraps around by the period
    /// `hi - lo` instead of being clamped (joint angles over the whole circle).
    Angle,
    /// Two network units, `(sin x, cos x)`; decoded with `atan2` and shifted into range.
    /// Continuous across ±π, where a linear code of an angle jumps.
    Sincos,
    /// `[ln lo, ln hi]` mapped linearly onto `[-1, 1]`; for quantities spanning decades.
    Log,
}

impl Encoding {
    /// Number of network units this encoding uses for one component.
    pub fn width(self) -> usize {
        match self {
            Encoding::Sincos => 2,
            _ => 1,
        }
    }
}

/// One named component of an action or an outcome, with its unit, range and encoding.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Component {
    pub name: String,
    pub unit: String,
    pub lo: f64,
    pub hi: f64,
    pub encoding: Encoding,
    /// A diagnosis cause's healthy value, when its spec declares one (`healthy:`);
    /// without, 0 when the range holds it, else the range's end nearest 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub healthy: Option<f64>,
    /// How much this action's distance from home counts in `gdmi`'s pull toward the home
    /// posture (its `posture` setting): 1 by default; 0 leaves the action free, as an
    /// arm's base joint, whose angle says where the arm points rather than how it bends.
    #[serde(default = "unit_weight", skip_serializing_if = "is_unit_weight")]
    pub posture_weight: f64,
    /// The least change of this action that reaches the plant, in its unit: 1 for an
    /// action the plant rounds to a whole number (an FMU's Integer or Boolean variable,
    /// `encoding: integer` or `boolean`), `None` for a real number. A finite-difference
    /// probe shorter than this would measure nothing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quantum: Option<f64>,
}

fn unit_weight() -> f64 {
    1.0
}

fn is_unit_weight(w: &f64) -> bool {
    *w == 1.0
}

impl Component {
    /// A linearly coded component (the common case), for tests and built-in problems.
    pub fn linear(name: &str, unit: &str, lo: f64, hi: f64) -> Self {
        Component {
            name: name.to_string(),
            unit: unit.to_string(),
            lo,
            hi,
            encoding: Encoding::Linear,
            healthy: None,
            posture_weight: 1.0,
            quantum: None,
        }
    }

    /// A joint angle in [−π, π] rad coded as `encoding`, for tests and benches.
    pub fn joint(name: &str, encoding: Encoding) -> Self {
        let pi = std::f64::consts::PI;
        Component {
            encoding,
            ..Component::linear(name, "rad", -pi, pi)
        }
    }

    /// Writes the network code of the physical value `x` into `out` (`width()` units).
    pub fn encode(&self, x: f64, out: &mut [f64]) {
        match self.encoding {
            Encoding::Linear | Encoding::Angle => out[0] = to_unit(x, self.lo, self.hi),
            // Outside the log's domain (an outcome at or below 0) the code stays finite,
            // far below the range, rather than becoming NaN.
            Encoding::Log => {
                out[0] = to_unit(x.max(self.lo * 1e-12).ln(), self.lo.ln(), self.hi.ln())
            }
            Encoding::Sincos => {
                out[0] = x.sin();
                out[1] = x.cos();
            }
        }
    }

    /// Moves `units` onto the codes this component can take: linear and log codes into
    /// [-1, 1], angle codes wrapped into it, a sin/cos pair onto the unit circle.
    pub fn canonical(&self, units: &mut [f64]) {
        match self.encoding {
            Encoding::Linear | Encoding::Log => units[0] = units[0].clamp(-1.0, 1.0),
            Encoding::Angle => units[0] = (units[0] + 1.0).rem_euclid(2.0) - 1.0,
            Encoding::Sincos => {
                let r = units[0].hypot(units[1]);
                if r > 1e-12 {
                    units[0] /= r;
                    units[1] /= r;
                } else {
                    units[0] = 0.0;
                    units[1] = 1.0;
                }
            }
        }
    }

    /// The physical value coded by `units` (`width()` network units). The result may lie
    /// outside `[lo, hi]` for `Linear` and `Log`; the projector puts it back.
    pub fn decode(&self, units: &[f64]) -> f64 {
        match self.encoding {
            Encoding::Linear => from_unit(units[0], self.lo, self.hi),
            Encoding::Log => from_unit(units[0], self.lo.ln(), self.hi.ln()).exp(),
            Encoding::Angle => {
                let period = self.hi - self.lo;
                let x = from_unit(units[0], self.lo, self.hi);
                self.lo + (x - self.lo).rem_euclid(period)
            }
            Encoding::Sincos => {
                let mut x = units[0].atan2(units[1]);
                let tau = std::f64::consts::TAU;
                while x < self.lo {
                    x += tau;
                }
                while x > self.hi && x - tau >= self.lo {
                    x -= tau;
                }
                x
            }
        }
    }

    /// The period of a component that is an angle: the range's width for an `angle` code
    /// (which wraps over its range), a full turn for a `sincos` code; `None` otherwise.
    pub fn period(&self) -> Option<f64> {
        match self.encoding {
            Encoding::Angle => Some(self.span()),
            Encoding::Sincos => Some(std::f64::consts::TAU),
            Encoding::Linear | Encoding::Log => None,
        }
    }

    /// The range's width in physical units.
    pub fn span(&self) -> f64 {
        self.hi - self.lo
    }
}

fn to_unit(x: f64, lo: f64, hi: f64) -> f64 {
    2.0 * (x - lo) / (hi - lo) - 1.0
}

fn from_unit(u: f64, lo: f64, hi: f64) -> f64 {
    lo + (u + 1.0) * 0.5 * (hi - lo)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn comp(encoding: Encoding, lo: f64, hi: f64) -> Component {
        Component {
            name: "c".into(),
            unit: "u".into(),
            lo,
            hi,
            encoding,
            healthy: None,
            posture_weight: 1.0,
            quantum: None,
        }
    }

    #[test]
    fn every_encoding_round_trips_inside_its_range() {
        let cases = [
            comp(Encoding::Linear, -2.0, 3.0),
            comp(Encoding::Angle, -PI, PI),
            comp(Encoding::Sincos, -PI, PI),
            comp(Encoding::Sincos, 0.0, 1.5),
            comp(Encoding::Log, 1e-3, 10.0),
        ];
        for c in &cases {
            for k in 0..=20 {
                let x = c.lo + (c.hi - c.lo) * k as f64 / 20.0;
                let mut u = [0.0; 2];
                c.encode(x, &mut u);
                let back = c.decode(&u[..c.encoding.width()]);
                let same = (back - x).abs() < 1e-9
                    || (c.encoding == Encoding::Angle
                        && ((back - x).abs() - 2.0 * PI).abs() < 1e-9)
                    || (c.encoding == Encoding::Sincos
                        && ((back - x).abs() - 2.0 * PI).abs() < 1e-9);
                assert!(same, "{:?}: {x} came back as {back}", c.encoding);
            }
        }
    }

    #[test]
    fn linear_maps_the_range_onto_minus_one_to_one() {
        let c = comp(Encoding::Linear, 2.0, 6.0);
        let mut u = [0.0];
        c.encode(2.0, &mut u);
        assert_eq!(u[0], -1.0);
        c.encode(6.0, &mut u);
        assert_eq!(u[0], 1.0);
        c.encode(4.0, &mut u);
        assert_eq!(u[0], 0.0);
    }

    #[test]
    fn angle_wraps_instead_of_leaving_the_circle() {
        let c = comp(Encoding::Angle, -PI, PI);
        // 1.5 network units is 1.5π, which is -0.5π on the circle.
        let x = c.decode(&[1.5]);
        assert!((x + 0.5 * PI).abs() < 1e-12, "{x}");
    }

    #[test]
    fn canonical_codes() {
        let mut u = [1.7];
        comp(Encoding::Linear, 0.0, 1.0).canonical(&mut u);
        assert_eq!(u, [1.0]);
        let mut u = [1.5];
        comp(Encoding::Angle, -PI, PI).canonical(&mut u);
        assert!((u[0] + 0.5).abs() < 1e-12);
        let mut u = [3.0, 4.0];
        comp(Encoding::Sincos, -PI, PI).canonical(&mut u);
        assert!((u[0] - 0.6).abs() < 1e-12 && (u[1] - 0.8).abs() < 1e-12);
    }

    #[test]
    fn a_log_code_of_a_value_at_or_below_zero_is_finite() {
        let c = comp(Encoding::Log, 0.01, 100.0);
        for x in [0.0, -3.0] {
            let mut u = [0.0];
            c.encode(x, &mut u);
            assert!(u[0].is_finite() && u[0] < -1.0, "{x}: {}", u[0]);
        }
    }

    #[test]
    fn angles_know_their_period() {
        assert_eq!(comp(Encoding::Angle, -180.0, 180.0).period(), Some(360.0));
        assert_eq!(comp(Encoding::Sincos, 0.0, 1.0).period(), Some(2.0 * PI));
        assert_eq!(comp(Encoding::Linear, -PI, PI).period(), None);
    }

    #[test]
    fn log_is_linear_in_decades() {
        let c = comp(Encoding::Log, 0.01, 100.0);
        let mut u = [0.0];
        c.encode(1.0, &mut u);
        assert!(u[0].abs() < 1e-12);
        c.encode(10.0, &mut u);
        assert!((u[0] - 0.5).abs() < 1e-12);
    }
}
