//! How a leg's record classifies a cut-off run — a limit cycle when it stopped
//! improving, a spiral when it was still improving — and how legs are summed up.

use super::*;
use crate::method::{GoalOutcome, GoalResult};
use crate::trace::{CallKind, CallRecord, Observer};

#[test]
fn a_cut_off_leg_is_a_limit_cycle_when_it_stopped_improving() {
    let record = |errors: &[f64]| {
        let mut w = Watch::default();
        for (i, &e) in errors.iter().enumerate() {
            w.on_call(&CallRecord {
                call: i + 1,
                kind: CallKind::Proposed,
                goal: &[0.0],
                action: &[0.0],
                outcome: Some(&[0.0]),
                error: e,
                failure: None,
                log: None,
            });
        }
        let result = GoalResult {
            goal: vec![0.0],
            outcome: GoalOutcome::Exhausted,
            plant_calls: errors.len(),
            error: 0.0,
            action: vec![],
            reached_outcome: vec![],
            extras: crate::method::Extras(vec![("jolts", 1)]),
        };
        LegRecord::of(&result, &w, 10)
    };
    // Better and better, very slowly: a spiral.
    let spiral: Vec<f64> = (0..50).map(|i| 1.0 - 0.001 * i as f64).collect();
    let s = record(&spiral);
    assert_eq!(s.cut_off, Some(CutOff::Spiral));
    assert_eq!(s.longest_stall, 0);
    assert_eq!(s.first_error, 1.0);
    // Round and round between two errors after an early best: a limit cycle.
    let cycle: Vec<f64> = [0.1]
        .into_iter()
        .chain((0..40).map(|i| if i % 2 == 0 { 0.3 } else { 0.4 }))
        .collect();
    let c = record(&cycle);
    assert_eq!(c.cut_off, Some(CutOff::LimitCycle));
    assert_eq!(c.longest_stall, 40);
    assert!(c.stalled(10) && !s.stalled(10));
    let summary = LegSummary::of(&[&s, &c], 10);
    assert_eq!(
        (summary.cut_off, summary.limit_cycles, summary.spirals),
        (2, 1, 1)
    );
    assert_eq!(summary.jolted, 2);
    assert_eq!(summary.success_rate, 0.0);
    assert!(summary.mean_calls.is_nan(), "no leg reached");
    assert_eq!(summary.mean_calls_all, 45.5);
}
