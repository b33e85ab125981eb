//! The A→B→A experiment: three legs per hidden size, independent of the pool size, and
//! a method that carries its weights returning to A cheaper than it first reached it.

use super::*;
use crate::GdmiPaper;

#[test]
fn aba_walks_three_legs_per_hidden_size_and_ignores_the_pool_size() {
    let p = problem();
    let goals = AbaGoals::Fixed {
        a: vec![1.2, 0.6],
        b: vec![-0.4, 1.1],
    };
    let run = |threads| {
        pool(threads).install(|| {
            aba(
                &p,
                &GdmiPaper::default(),
                &[4, 12],
                &goals,
                &settings(24),
                &|| {},
                &AllJobs,
            )
        })
    };
    let one = run(1);
    assert_eq!(one, run(2), "results depend on the pool size");
    assert_eq!(one.trials, 24);
    assert_eq!(
        one.hidden.iter().map(|h| h.hidden).collect::<Vec<_>>(),
        [4, 12]
    );
    for h in &one.hidden {
        let names: Vec<&str> = h.legs.iter().map(|l| l.leg).collect();
        assert_eq!(names, LEG_NAMES);
        for l in &h.legs {
            let s = &l.summary;
            assert_eq!(s.trials, 24);
            assert!((0.0..=1.0).contains(&s.success_rate));
            assert_eq!(s.cut_off, s.limit_cycles + s.spirals);
            let reached = (s.success_rate * 24.0).round() as usize;
            assert_eq!(
                reached + s.cut_off + s.plant_failures,
                24,
                "every leg is reached, cut off or failed"
            );
        }
        // The seed's loop reaches most goals of this easy arm.
        assert!(
            h.legs.iter().all(|l| l.summary.success_rate >= 0.7),
            "{h:?}"
        );
    }
}

#[test]
fn gdmi_carrying_its_weights_returns_to_a_cheaper_than_it_first_reached_it() {
    let p = problem();
    let goals = AbaGoals::Fixed {
        a: vec![1.2, 0.6],
        b: vec![-0.4, 1.1],
    };
    let r = aba(
        &p,
        &crate::Gdmi::default(),
        &[12],
        &goals,
        &settings(60),
        &|| {},
        &AllJobs,
    );
    let legs = &r.hidden[0].legs;
    assert!(
        legs[2].summary.mean_calls_all < 0.75 * legs[0].summary.mean_calls_all,
        "A again {} vs A {}",
        legs[2].summary.mean_calls_all,
        legs[0].summary.mean_calls_all
    );
}
