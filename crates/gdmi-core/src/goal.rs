//! Goal components: a target to meet within a tolerance, or a one-sided bound.

use crate::encoding::Component;
use serde::Serialize;

/// What a goal component asks of its outcome.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum GoalKind {
    /// `|outcome − goal| ≤ tolerance`.
    Target,
    /// `outcome ≥ goal − tolerance`; the value is the bound a spec declares (used when a
    /// goal leaves the component out, and for sampled goals).
    Min(f64),
    /// `outcome ≤ goal + tolerance`; the value as for `Min`.
    Max(f64),
}

impl GoalKind {
    /// The bound a one-sided component declares; `None` for a target.
    pub fn bound(self) -> Option<f64> {
        match self {
            GoalKind::Target => None,
            GoalKind::Min(bound) | GoalKind::Max(bound) => Some(bound),
        }
    }
}

/// A goal component: the outcome component it reads, what it asks, and the tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct GoalComponent {
    pub component: Component,
    /// In the component's unit: the half-width of a target, the slack of a bound.
    pub tolerance: f64,
    pub kind: GoalKind,
}

/// How far inside its side a one-sided bound is aimed at, as a share of the range.
pub const AIM_MARGIN: f64 = 0.05;

impl GoalComponent {
    /// A target component (the common case).
    pub fn target(component: Component, tolerance: f64) -> Self {
        GoalComponent {
            component,
            tolerance,
            kind: GoalKind::Target,
        }
    }

    /// `got − want` in the component's unit; for an angle (`angle` or `sincos` code) the
    /// shorter way round the circle, so that 3.13 rad and −3.13 rad are 0.02 apart.
    pub fn difference(&self, want: f64, got: f64) -> f64 {
        let Some(period) = self.component.period() else {
            return got - want;
        };
        (got - want + 0.5 * period).rem_euclid(period) - 0.5 * period
    }

    /// Whether `got` meets `want`.
    pub fn reached(&self, want: f64, got: f64) -> bool {
        match self.kind {
            GoalKind::Target => self.difference(want, got).abs() <= self.tolerance,
            GoalKind::Min(_) => got >= want - self.tolerance,
            GoalKind::Max(_) => got <= want + self.tolerance,
        }
    }

    /// The residual `got − want`: all of it for a target, only the part on the wrong
    /// side of the bound for a one-sided component (0 when the bound is met).
    pub fn residual(&self, want: f64, got: f64) -> f64 {
        let d = self.difference(want, got);
        match self.kind {
            GoalKind::Target => d,
            GoalKind::Min(_) => d.min(0.0),
            GoalKind::Max(_) => d.max(0.0),
        }
    }

    /// The residual in units a solver can weigh across components: tolerances, or for a
    /// bound without slack, hundredths of the range.
    pub fn scaled_residual(&self, want: f64, got: f64) -> f64 {
        let scale = if self.tolerance > 0.0 {
            self.tolerance
        } else {
            0.01 * self.component.span()
        };
        self.residual(want, got) / scale
    }

    /// The value to ask the learner for: the target itself, or a bound moved
    /// [`AIM_MARGIN`] of the range inside its side (an outcome exactly on the bound is
    /// the one a learner's error most often puts on the wrong side).
    pub fn aim(&self, want: f64) -> f64 {
        let margin = AIM_MARGIN * self.component.span();
        let (lo, hi) = (self.component.lo, self.component.hi);
        match self.kind {
            GoalKind::Target => want,
            GoalKind::Min(_) => (want + margin).min(hi).max(want),
            GoalKind::Max(_) => (want - margin).max(lo).min(want),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Encoding;

    #[test]
    fn angular_goal_components_compare_the_short_way_round() {
        let mut c = Component::linear("phi", "rad", -3.2, 3.2);
        let linear = GoalComponent::target(c.clone(), 0.05);
        assert!((linear.difference(3.13, -3.13) + 6.26).abs() < 1e-12);
        c.encoding = Encoding::Sincos;
        let angle = GoalComponent::target(c, 0.05);
        assert!(
            (angle.difference(3.13, -3.13) - (2.0 * std::f64::consts::PI - 6.26)).abs() < 1e-12
        );
        assert!((angle.difference(0.5, 0.7) - 0.2).abs() < 1e-12);
        let degrees = GoalComponent::target(
            Component {
                encoding: Encoding::Angle,
                healthy: None,
                ..Component::linear("heading", "deg", -180.0, 180.0)
            },
            1.0,
        );
        assert!((degrees.difference(179.0, -179.0) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn one_sided_components_are_hinges() {
        let c = Component::linear("clearance", "m", -1.0, 1.0);
        let min = GoalComponent {
            kind: GoalKind::Min(0.1),
            ..GoalComponent::target(c.clone(), 0.0)
        };
        assert!(min.reached(0.1, 0.1) && min.reached(0.1, 0.9) && !min.reached(0.1, 0.09));
        assert_eq!(min.residual(0.1, 0.5), 0.0);
        assert!((min.residual(0.1, -0.2) + 0.3).abs() < 1e-12);
        assert!((min.aim(0.1) - 0.2).abs() < 1e-12);
        let max = GoalComponent {
            kind: GoalKind::Max(0.0),
            ..GoalComponent::target(c, 0.01)
        };
        assert!(max.reached(0.0, 0.005) && !max.reached(0.0, 0.02));
        assert_eq!(max.residual(0.0, -0.5), 0.0);
        assert!((max.residual(0.0, 0.5) - 0.5).abs() < 1e-12);
        assert!((max.scaled_residual(0.0, 0.5) - 50.0).abs() < 1e-9);
        assert!((max.aim(-0.95) + 1.0).abs() < 1e-12);
    }
}
