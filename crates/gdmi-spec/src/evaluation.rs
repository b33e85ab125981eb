//! `evaluation:`: how many goals an evaluation draws, and from where.

use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::plants::PlantBinding;
use crate::raw::{RawEvaluation, SampleKind};
use gdmi_core::{GoalSampler, Problem};

impl Checker<'_> {
    pub(crate) fn evaluation(
        &self,
        raw: &RawEvaluation,
        binding: &PlantBinding,
        problem: &Problem,
    ) -> R<(usize, GoalSampler)> {
        let at = FieldPath::root().key("evaluation");
        let n = raw.goals.unwrap_or(100);
        if n == 0 {
            return Err(self.err(&at.key("goals"), "expected at least 1 evaluation goal"));
        }
        crate::limits::at_most(n, crate::limits::MAX_GOALS, "goals")
            .map_err(|e| self.err(&at.key("goals"), e))?;
        let Some(sample) = &raw.sample else {
            return Ok((n, GoalSampler::Actions));
        };
        let at = at.key("sample");
        if !matches!(sample.kind, SampleKind::Disk) {
            let kind = if matches!(sample.kind, SampleKind::Box) {
                "box"
            } else {
                "actions"
            };
            let unused = [
                ("center", sample.center.is_some()),
                ("radius", sample.radius.is_some()),
            ];
            if let Some((field, _)) = unused.iter().find(|f| f.1) {
                return Err(self.err_key(
                    &at.key(field),
                    format!("`{field}` is read by `kind: disk` only; a `kind: {kind}` sample has none: leave it out"),
                ));
            }
        }
        let sampler = match sample.kind {
            SampleKind::Actions => GoalSampler::Actions,
            SampleKind::Box => GoalSampler::Box,
            SampleKind::Disk => {
                if problem.goal_dim() != 2 {
                    return Err(self.err(
                        &at.key("kind"),
                        format!(
                            "a disk needs a 2-D goal, but the goal has {} components",
                            problem.goal_dim()
                        ),
                    ));
                }
                // An arm gives the defaults: its base and its workspace.
                let arm = binding.arm();
                let needs = |field: &str| {
                    self.err(
                        &at,
                        format!("a disk around an FMU plant needs its `{field}`"),
                    )
                };
                let center = match (sample.center, arm) {
                    (Some(c), _) => [
                        self.finite(&at.key("center").index(0), c.0)?,
                        self.finite(&at.key("center").index(1), c.1)?,
                    ],
                    (None, Some(arm)) => arm.base,
                    (None, None) => return Err(needs("center")),
                };
                let (r_min, r_max) = match (sample.radius, arm) {
                    (Some(r), _) => {
                        let (lo, hi) = self.range(&at.key("radius"), r)?;
                        if lo < 0.0 {
                            return Err(self.err(
                                &at.key("radius").index(0),
                                "expected a radius of at least 0",
                            ));
                        }
                        (lo, hi)
                    }
                    (None, Some(arm)) => (arm.inner_radius(), arm.reach()),
                    (None, None) => return Err(needs("radius")),
                };
                GoalSampler::Disk {
                    center,
                    r_min,
                    r_max,
                }
            }
        };
        Ok((n, sampler))
    }
}
