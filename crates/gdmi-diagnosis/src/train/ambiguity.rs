//! Ambiguity groups: the causes whose symptoms the measurement noise blurs into each
//! other, found from the sensitivity probes before training, so a diagnosis can report
//! them together rather than pretend to tell them apart.

use crate::noise::NoiseModel;

/// Groups of causes whose symptoms the noise blurs into each other: `i` and `j` are
/// linked when the symptoms of each at half its range lie within `within` noise
/// standard deviations of the other's symptom curve (healthy, then a quarter, half and
/// all of its range, joined by segments). Linked causes are grouped transitively.
pub(super) fn ambiguity_groups(
    nominal: &[f64],
    probes: &[Vec<Option<Vec<f64>>>],
    noise: &NoiseModel,
    within: f64,
) -> Vec<Vec<usize>> {
    let n = probes.len();
    let scaled = |y: &[f64]| -> Vec<f64> { noise.whitened(y, nominal) };
    let curve = |i: usize| -> Option<Vec<Vec<f64>>> {
        let mut pts = vec![vec![0.0; nominal.len()]];
        for p in &probes[i] {
            pts.push(scaled(p.as_ref()?));
        }
        Some(pts)
    };
    let curves: Vec<Option<Vec<Vec<f64>>>> = (0..n).map(curve).collect();
    let close = |i: usize, j: usize| -> bool {
        let (Some(a), Some(b)) = (&curves[i], &curves[j]) else {
            return false;
        };
        distance_to_polyline(&a[2], b) < within && distance_to_polyline(&b[2], a) < within
    };
    let mut group: Vec<usize> = (0..n).collect();
    for i in 0..n {
        for j in i + 1..n {
            if close(i, j) {
                let (gi, gj) = (group[i], group[j]);
                group.iter_mut().filter(|g| **g == gj).for_each(|g| *g = gi);
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = vec![];
    for i in 0..n {
        let members: Vec<usize> = (0..n).filter(|&k| group[k] == i).collect();
        if members.len() > 1 {
            groups.push(members);
        }
    }
    groups
}

fn distance_to_polyline(p: &[f64], line: &[Vec<f64>]) -> f64 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let ab: f64 = a.iter().zip(b).map(|(x, y)| (y - x).powi(2)).sum();
            let t = if ab > 0.0 {
                let ap: f64 = a
                    .iter()
                    .zip(b)
                    .zip(p)
                    .map(|((x, y), z)| (z - x) * (y - x))
                    .sum();
                (ap / ab).clamp(0.0, 1.0)
            } else {
                0.0
            };
            a.iter()
                .zip(b)
                .zip(p)
                .map(|((x, y), z)| (z - (x + t * (y - x))).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}
