//! The shipped diagnosis specs: the built-in three-tank and DC-motor plants and the
//! project's FMUs of the same machines, declared with the same faults and symptoms, give
//! the same symptoms for the same faults.

use gdmi_spec::{load, load_str, PlantBinding, Spec};
use std::path::{Path, PathBuf};

fn path(name: &str) -> PathBuf {
    gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../specs")
        .join(name)
}

/// These tests run FMUs in this process (there is no gdmi binary here to host them);
/// isolation has its own tests (tests/fmu_isolation.rs at the root).
fn spec(name: &str) -> Spec {
    gdmi_spec::host_plants_in_process();
    load(&path(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The spec `name` with `line` added to its plant (after its `kind:`).
fn spec_with(name: &str, line: &str) -> Spec {
    gdmi_spec::host_plants_in_process();
    let p = path(name);
    let text = std::fs::read_to_string(&p).unwrap();
    let at = text.find("  kind: ").expect("a plant kind");
    let end = at + text[at..].find('\n').unwrap() + 1;
    let text = format!("{}{line}\n{}", &text[..end], &text[end..]);
    load_str(&p, &text).unwrap_or_else(|e| panic!("{e}"))
}

/// Symptoms of `faults` (by name, the rest 0) on the spec's plant.
fn symptoms(spec: &Spec, faults: &[(&str, f64)]) -> Vec<f64> {
    let names: Vec<&str> = spec
        .problem
        .actions
        .components()
        .iter()
        .map(|c| c.name.as_str())
        .collect();
    let mut action = vec![0.0; names.len()];
    for (n, v) in faults {
        let i = names
            .iter()
            .position(|x| x == n)
            .expect("a fault of the spec");
        action[i] = *v;
    }
    let mut plant = spec.problem.plant.build().expect("the plant builds");
    let mut out = vec![0.0; spec.problem.goal_dim()];
    plant.execute(&action, &mut out).expect("the plant runs");
    out
}

/// The largest difference between the built-in plant's and the FMU's symptoms, relative
/// to the symptom's size (at least 1).
fn agreement(b: &Spec, f: &Spec, scenarios: &[&[(&str, f64)]]) -> f64 {
    assert!(matches!(b.plant, PlantBinding::Diagnosis(_)));
    assert!(matches!(f.plant, PlantBinding::Fmu(_)));
    let names = |s: &Spec| -> Vec<String> {
        s.problem
            .goal
            .iter()
            .map(|g| g.component.name.clone())
            .collect()
    };
    assert_eq!(names(b), names(f), "the same symptoms, in the same order");
    let mut worst: f64 = 0.0;
    for faults in scenarios {
        let (sb, sf) = (symptoms(b, faults), symptoms(f, faults));
        for (k, (x, y)) in sb.iter().zip(&sf).enumerate() {
            let d = (x - y).abs() / x.abs().max(1.0);
            assert!(
                d < 1e-9,
                "{faults:?}: {} built-in {x}, FMU {y}",
                names(b)[k]
            );
            worst = worst.max(d);
        }
        // The scenario is not trivially healthy: the faults move the symptoms.
        if !faults.is_empty() {
            let healthy = symptoms(b, &[]);
            assert!(sb.iter().zip(&healthy).any(|(x, h)| (x - h).abs() > 0.05));
        }
    }
    worst
}

#[test]
fn the_three_tank_fmu_gives_the_built_in_symptoms() {
    let worst = agreement(
        &spec("three_tank_diagnosis.yaml"),
        &spec("three_tank_diagnosis_fmu.yaml"),
        &[
            &[],
            &[("leak2", 0.3)],
            &[("pump_loss2", 0.4)],
            &[("clog13", 0.35), ("bias1", 0.5)],
            &[("leak1", 0.2), ("clog32", 0.3), ("bias3", 0.8)],
            &[("clog20", 0.4), ("pump_loss1", 0.25), ("leak3", 0.45)],
        ],
    );
    println!("three-tank: largest relative difference {worst:e}");
}

#[test]
fn the_dc_motor_fmu_gives_the_built_in_symptoms() {
    let worst = agreement(
        &spec("dc_motor_diagnosis.yaml"),
        &spec("dc_motor_diagnosis_fmu.yaml"),
        &[
            &[],
            &[("resistance", 0.5)],
            &[("coulomb", 0.3), ("load", 0.6)],
            &[("viscous", 0.8), ("flux_loss", 0.4)],
            &[
                ("current_offset", 0.5),
                ("current_gain", 0.7),
                ("speed_gain", 0.3),
            ],
            &[("speed_offset", 1.0), ("load", 1.0), ("resistance", 1.0)],
        ],
    );
    println!("dc-motor: largest relative difference {worst:e}");
}

#[test]
fn constants_and_initial_states_set_alike_on_both() {
    // A cold motor (R = 1.35 Ω instead of 1.52) already turning at 10 rad/s; tanks that
    // start part full: `set` takes the FMU's parameter names on the built-in plants too.
    let motor = "  set: {R: 1.35, w_0: 10}";
    let (b, f) = (
        spec_with("dc_motor_diagnosis.yaml", motor),
        spec_with("dc_motor_diagnosis_fmu.yaml", motor),
    );
    agreement(&b, &f, &[&[], &[("coulomb", 0.4), ("speed_gain", 0.5)]]);
    let warm = symptoms(&spec("dc_motor_diagnosis.yaml"), &[]);
    let cold = symptoms(&b, &[]);
    assert!(warm.iter().zip(&cold).any(|(w, c)| (w - c).abs() > 0.1));
    let tanks = "  set: {h1_0: 20, h2_0: 5, h3_0: 12}";
    agreement(
        &spec_with("three_tank_diagnosis.yaml", tanks),
        &spec_with("three_tank_diagnosis_fmu.yaml", tanks),
        &[&[], &[("leak3", 0.3)]],
    );
}

/// The three-tank's magnitude RMSE has a floor no diagnoser can go below: a tank-2 leak
/// ℓ2 and a clogged outflow pipe c20 show only through `az20·(1 − c20) + ℓ2`, so when both
/// are faulty the symptoms look like one of them alone (a priori far likelier), and the
/// other's magnitude is lost. This integrates, over the scenario prior of
/// `evaluate --scenarios` and the spec's ranges, the squared error of the sparse answer
/// (the likelier of "one alone" and "both", as the diagnosis reports it; "both" in the
/// middle of the segment the symptoms allow) and of the best possible answer, the
/// posterior mean — among the doubles and triples that hold the pair or could be taken
/// for it — and turns it into a share of the overall RMSE (% of range over 11 causes).
#[test]
fn the_leak2_clog20_pair_sets_a_floor_under_the_three_tank_rmse() {
    use gdmi_diagnosis::scenario::{FAULT_COUNT_PRIOR, MAGNITUDE};
    let s = spec("three_tank_diagnosis.yaml");
    let causes = s.problem.actions.components();
    let n = causes.len();
    let span = |name: &str| causes.iter().find(|c| c.name == name).unwrap().span();
    // In range fractions, (ℓ, c) and (ℓ + r·t, c + t) give the same symptoms.
    let r = gdmi_three_tank::Params::default().az20 * span("clog20") / span("leak2");
    assert!((r - 0.48).abs() < 1e-12, "{r}");
    let (lo, hi) = MAGNITUDE;
    let width = hi - lo;
    let choose = |n: usize, k: usize| (0..k).fold(1.0, |a, i| a * (n - i) as f64 / (i + 1) as f64);
    const GRID: usize = 160;
    let grid = |i: usize| lo + width * (i as f64 + 0.5) / GRID as f64;
    let (mut sparse, mut best) = (0.0, 0.0);
    // k = 2: the pair alone, or one of them alone; k = 3: the same beside a third fault
    // (n − 2 choices), which is identified and does not matter.
    for k in [2usize, 3] {
        let contexts = if k == 2 { 1.0 } else { (n - 2) as f64 };
        // Prior mass of one specific fault set of each size, per unit of magnitude.
        let one = FAULT_COUNT_PRIOR[k - 1] / choose(n, k - 1) / width;
        let both = FAULT_COUNT_PRIOR[k] / choose(n, k) / (width * width);
        // Squared error (ℓ, c) of each answer for the truth (l, c) seen as z = l − r·c.
        let errors = |l: f64, c: f64| -> (f64, f64) {
            let z = l - r * c;
            // The posterior over the segment: ℓ alone at z, c alone at −z/r (its density
            // in z is 1/r), both along c ∈ [lo, hi] with ℓ = z + r·c in range.
            let alone_l = if (lo..=hi).contains(&z) { one } else { 0.0 };
            let alone_c = if (lo..=hi).contains(&(-z / r)) {
                one / r
            } else {
                0.0
            };
            let (mut wb, mut lb, mut cb) = (0.0, 0.0, 0.0);
            for i in 0..GRID {
                let cc = grid(i);
                let ll = z + r * cc;
                if (lo..=hi).contains(&ll) {
                    let w = both * width / GRID as f64;
                    wb += w;
                    lb += w * ll;
                    cb += w * cc;
                }
            }
            let total = alone_l + alone_c + wb;
            let mean = (
                (alone_l * z + lb) / total,
                (alone_c * (-z / r) + cb) / total,
            );
            let sparse = if alone_l >= alone_c.max(wb) {
                (z, 0.0)
            } else if alone_c >= wb {
                (0.0, -z / r)
            } else {
                (lb / wb, cb / wb)
            };
            let e = |(a, b): (f64, f64)| (a - l).powi(2) + (b - c).powi(2);
            (e(sparse), e(mean))
        };
        // Expectation over the truths: ℓ alone, c alone, both (probability masses).
        for i in 0..GRID {
            let x = grid(i);
            for (l, c) in [(x, 0.0), (0.0, x)] {
                let (s, b) = errors(l, c);
                let mass = contexts * one * width / GRID as f64;
                sparse += mass * s;
                best += mass * b;
            }
            for j in 0..GRID {
                let (s, b) = errors(x, grid(j));
                let mass = contexts * both * (width / GRID as f64).powi(2);
                sparse += mass * s;
                best += mass * b;
            }
        }
    }
    let pct = |sq: f64| 100.0 * (sq / n as f64).sqrt();
    let (sparse, best) = (pct(sparse), pct(best));
    println!("RMSE floor from the leak2/clog20 pair: {sparse:.3} % (sparse answer), {best:.3} % (posterior mean)");
    // The floor sits close under the 2 % target, and no estimate does much better.
    assert!((1.6..1.95).contains(&sparse), "{sparse}");
    assert!(best <= sparse && best > 0.9 * sparse, "{best} {sparse}");
}
