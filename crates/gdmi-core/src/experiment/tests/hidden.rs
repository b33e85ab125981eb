//! The hidden-units sweep: every cell (hidden size, rate rule, learning rate) solves the
//! same goals, whatever the pool size.

use super::*;
use crate::{GdmiPaper, Method};

#[test]
fn the_sweep_solves_the_same_goals_in_every_cell() {
    let p = problem();
    let goals = vec![
        vec![1.2, 0.6],
        vec![-0.4, 1.1],
        vec![0.2, -1.3],
        vec![1.5, 0.0],
    ];
    let cell = |hidden, rule, lr| SweepCell {
        hidden,
        rule,
        learning_rate: lr,
        method: Box::new(GdmiPaper {
            settings: crate::PaperSettings {
                learning_rate: lr,
                ..Default::default()
            },
        }) as Box<dyn Method>,
    };
    let cells = [
        cell(4, RateRule::Fixed, 0.2),
        cell(16, RateRule::Fixed, 0.2),
        cell(16, RateRule::Scaled, 0.05),
    ];
    let s = settings(goals.len());
    let r = pool(2).install(|| hidden_sweep(&p, &cells, &goals, &s, &|| {}, &AllJobs));
    assert_eq!(
        r,
        pool(1).install(|| hidden_sweep(&p, &cells, &goals, &s, &|| {}, &AllJobs))
    );
    assert_eq!(r.cells.len(), 3);
    assert_eq!(r.cells[2].rate, RateRule::Scaled);
    assert!(r.cells.iter().all(|c| c.summary.trials == 4));
    assert_ne!(r.cells[1], r.cells[2], "the rate matters");
}
