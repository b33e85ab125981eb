//! The projection of an action onto its feasible set at 3, 10 and 50 actions: the clamp
//! (bounds only), and Clarabel's QP (a budget row `Σ a ≤ 1` that the clamped point
//! breaks), on a solver built once and reused as a worker reuses it.

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use gdmi_core::{LinearConstraint, Projector};

fn projection(c: &mut Criterion) {
    let mut group = c.benchmark_group("projection");
    for n in [3usize, 10, 50] {
        // Half the components outside [0, 1] (clamped), the rest inside.
        let wanted: Vec<f64> = (0..n)
            .map(|i| {
                if i % 2 == 0 {
                    1.5
                } else {
                    0.2 + 0.5 * i as f64 / n as f64
                }
            })
            .collect();
        let mut clamp = Projector::bounds(vec![0.0; n], vec![1.0; n]);
        let mut action = wanted.clone();
        group.bench_with_input(BenchmarkId::new("clamp", n), &n, |b, _| {
            b.iter(|| {
                action.copy_from_slice(&wanted);
                clamp.project(black_box(&mut action)).unwrap();
            })
        });
        let mut qp = Projector::new(
            vec![0.0; n],
            vec![1.0; n],
            vec![LinearConstraint::at_most(vec![1.0; n], 1.0)],
        );
        // Build the solver outside the measurement, as the first QP of a worker does.
        let mut warm = wanted.clone();
        qp.project(&mut warm).unwrap();
        group.bench_with_input(BenchmarkId::new("clarabel", n), &n, |b, _| {
            b.iter(|| {
                action.copy_from_slice(&wanted);
                qp.project(black_box(&mut action)).unwrap();
            })
        });
    }
    group.finish();
}

criterion_group!(benches, projection);
criterion_main!(benches);
