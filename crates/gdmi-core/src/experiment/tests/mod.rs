//! The experiments on a small two-link arm written here (gdmi-core knows no plant crate):
//! the arm, its problem and the settings every experiment's tests share, one file of
//! tests per experiment module.

mod aba;
mod fault;
mod frozen;
mod hidden;
mod leg;

use super::*;
use crate::encoding::Component;
use crate::test_support::{two_link_problem, TwoLink};
use std::sync::Arc;

fn problem() -> Problem {
    let actions = vec![
        Component::linear("q1", "rad", -3.0, 3.0),
        Component::linear("q2", "rad", -3.0, 3.0),
    ];
    two_link_problem(actions, "", 0.03, 10)
}

fn settings(trials: usize) -> ExperimentSettings {
    ExperimentSettings {
        trials,
        seed: 5,
        max_calls: 600,
        stall_window: 100,
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

/// A store for shard `index` of `count`: it runs the jobs i ≡ index (mod count) and keeps
/// their records; [`Shards::merged`] holds every shard's and runs none.
struct Shards {
    index: usize,
    count: usize,
    held: std::collections::BTreeMap<usize, serde_json::Value>,
    kept: std::sync::Mutex<std::collections::BTreeMap<usize, serde_json::Value>>,
}

impl Shards {
    fn shard(index: usize, count: usize) -> Self {
        Shards {
            index,
            count,
            held: Default::default(),
            kept: Default::default(),
        }
    }

    fn merged(shards: Vec<Shards>) -> Self {
        let mut merged = Shards::shard(0, 1);
        merged.count = 0; // runs nothing
        for s in shards {
            merged.held.extend(s.kept.into_inner().unwrap());
        }
        merged
    }
}

impl JobStore for Shards {
    fn runs(&self, job: usize) -> bool {
        self.count > 0 && job % self.count == self.index
    }

    fn held(&self, job: usize) -> Option<serde_json::Value> {
        self.held.get(&job).cloned()
    }

    fn record(&self, job: usize, record: serde_json::Value) {
        self.kept.lock().unwrap().insert(job, record);
    }

    fn unreadable(&self, job: usize, error: String) {
        panic!("job {job}'s record does not read back: {error}");
    }
}

/// Runs `experiment` as 3 shards and merges their records: the merged report is the
/// whole run's, and each shard ran its own jobs only.
fn shards_merge_to_the_whole<R: PartialEq + std::fmt::Debug>(
    experiment: &dyn Fn(&dyn JobStore) -> R,
    jobs: usize,
) {
    let whole = experiment(&AllJobs);
    let shards: Vec<Shards> = (0..3).map(|i| Shards::shard(i, 3)).collect();
    let partial: Vec<R> = shards.iter().map(|s| experiment(s)).collect();
    for (i, s) in shards.iter().enumerate() {
        let kept: Vec<usize> = s.kept.lock().unwrap().keys().copied().collect();
        assert_eq!(kept, (i..jobs).step_by(3).collect::<Vec<_>>());
    }
    assert_ne!(partial[0], whole, "a shard sums up its own trials only");
    assert_eq!(experiment(&Shards::merged(shards)), whole);
}

#[test]
fn experiments_in_shards_merge_to_the_whole_run() {
    let p = problem();
    let s = settings(7);
    let m = crate::GdmiPaper::default();
    let goals = AbaGoals::Fixed {
        a: vec![1.2, 0.6],
        b: vec![-0.4, 1.1],
    };
    shards_merge_to_the_whole(
        &|store| aba(&p, &m, &[4, 12], &goals, &s, &|| {}, store),
        2 * 7,
    );
    let fault = Fault {
        component: 1,
        at: FreezeAt::Halfway,
        angle: JamAngle::Reaching,
        reachable: None,
    };
    shards_merge_to_the_whole(
        &|store| {
            let mut r = frozen(&p, &m, &fault, &s, &|| {}, store).unwrap();
            r.runs.clear(); // compared through the report; a shard has fewer
            r
        },
        7,
    );
}
