use super::*;
use gdmi_plant::PlantFactory;
use nalgebra::DMatrix;

/// A plausible level-sensor noise [cm] (DTS200 piezo-resistive sensors), against which
/// separations are judged.
const NOISE: f64 = 0.1;

fn symptoms(d: &Diagnosis, faults: &[f64]) -> Vec<f64> {
    d.outcome(faults).unwrap()
}

fn fault(name: &str, v: f64) -> Vec<f64> {
    let mut a = vec![0.0; FAULTS.len()];
    a[FAULTS.iter().position(|f| *f == name).unwrap()] = v;
    a
}

fn at(d: &Diagnosis, s: &[f64], name: &str) -> f64 {
    s[d.symptoms.iter().position(|x| x.name == name).unwrap()]
}

/// The magnitude of fault `name` whose symptom `symptom` equals `target` (bisection; the
/// symptom is monotone in the fault).
fn matching(d: &Diagnosis, name: &str, symptom: &str, target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0);
    let f = |v: f64| at(d, &symptoms(d, &fault(name, v)), symptom) - target;
    let rising = f(1.0) > f(0.0);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if (f(mid) < 0.0) == rising {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The largest difference of two symptom vectors over the symptoms whose name ends in
/// one of `suffixes`, and over the others.
fn differences(d: &Diagnosis, a: &[f64], b: &[f64], suffixes: &[&str]) -> (f64, f64) {
    let (mut inside, mut outside) = (0.0f64, 0.0f64);
    for (k, s) in d.symptoms.iter().enumerate() {
        let diff = (a[k] - b[k]).abs();
        if suffixes.iter().any(|x| s.name.ends_with(x)) {
            inside = inside.max(diff);
        } else {
            outside = outside.max(diff);
        }
    }
    (inside, outside)
}

#[test]
fn a_sensor_bias_shifts_every_reading_of_its_sensor() {
    let d = Diagnosis::every();
    let healthy = symptoms(&d, &[0.0; 11]);
    let s = symptoms(&d, &fault("bias1", 0.4));
    for (k, sym) in d.symptoms.iter().enumerate() {
        let want = if sym.signal == 0 { 2.0 } else { 0.0 };
        assert!((s[k] - healthy[k] - want).abs() < 1e-9, "{}", sym.name);
    }
}

#[test]
fn look_alike_faults_separate_in_the_transient() {
    let d = Diagnosis::every();
    // A tank-2 leak and a pump-2 loss that give the same level in tank 2 at the
    // benchmark's operating point: all three levels agree within a few noise levels
    // there, but with pump 2 off (and during the rises) they differ by far more.
    let leak = symptoms(&d, &fault("leak2", 0.2));
    let loss = matching(&d, "pump_loss2", "y2_both", at(&d, &leak, "y2_both"));
    let loss = symptoms(&d, &fault("pump_loss2", loss));
    let (same, apart) = differences(&d, &leak, &loss, &["_both"]);
    println!("leak2 vs pump_loss2: {same:.3} cm at the operating point, {apart:.2} cm elsewhere");
    assert!(same < 3.0 * NOISE && apart > 15.0 * NOISE, "{same} {apart}");
    // A clogged 1→3 pipe and a sensor-1 bias that read the same at the operating point's
    // steady state (in closed form: tanks 2 and 3 see neither) are apart by far more in
    // the experiment: in the empty tank and at other flows.
    let p = Params::default();
    let clogged = Faults {
        clog13: 0.2,
        ..Faults::default()
    };
    let ss_clog = ThreeTank::steady_state(&p, &clogged, 25.0, 25.0);
    let ss = ThreeTank::steady_state(&p, &Faults::default(), 25.0, 25.0);
    let b = (ss_clog[0] - ss[0]) / p.bias_max;
    assert!(
        b > 0.3 && b < 1.0,
        "a bias within range reads like the clog: {b}"
    );
    assert_eq!(&ss_clog[1..], &ss[1..]);
    let clog = symptoms(&d, &fault("clog13", 0.2));
    let bias = symptoms(&d, &fault("bias1", b));
    let (_, apart) = differences(&d, &clog, &bias, &[]);
    println!("clog13 vs bias1: the same steady reading, {apart:.2} cm apart in the experiment");
    assert!(apart > 15.0 * NOISE, "{apart}");
}

/// The symptoms' Jacobian with respect to the faults at `base`, in units of [`NOISE`].
fn jacobian(d: &Diagnosis, base: &[f64]) -> DMatrix<f64> {
    let j = d.sensitivity(base, 1e-5, |_| NOISE).unwrap();
    DMatrix::from_fn(j.len(), base.len(), |i, k| j[i][k])
}

#[test]
fn the_experiment_identifies_every_fault_but_one_ambiguity_group() {
    let d = Diagnosis::every();
    let leak2 = 1;
    let clog20 = 5;
    let points: [Vec<f64>; 3] = [
        vec![0.0; 11],
        fault("bias2", 0.5),
        vec![0.1, 0.05, 0.1, 0.1, 0.05, 0.1, 0.1, 0.05, 0.2, 0.1, 0.3],
    ];
    for base in &points {
        let svd = jacobian(&d, base).svd(false, true);
        let sv = svd.singular_values.as_slice();
        let (big, small) = (sv[0], sv[sv.len() - 1]);
        // One direction is invisible: a tank-2 leak and a clogged outflow pipe act on
        // tank 2's outflow only, as az20·(1 − clog20) + leak2, so `leak2 = 0.6 · clog20`
        // shows nothing. It is the only one.
        let v = svd.v_t.as_ref().unwrap().row(sv.len() - 1).clone_owned();
        assert!(small < 1e-5 * big, "{sv:?}");
        let dir = [v[leak2], v[clog20]];
        let az20 = Params::default().az20;
        assert!((dir[0] / dir[1] - az20).abs() < 1e-3, "{v}");
        assert!(sv[sv.len() - 2] > 5.0, "the rest are identified: {sv:?}");
        // Without clogging of the outflow pipe, all ten others are identified: a unit
        // fault moves the symptoms by many noise levels in every direction.
        let mut without: Vec<f64> = base.clone();
        without.remove(clog20);
        let mut d10 = d.clone();
        d10.faults.remove(clog20);
        let sv10 = jacobian(&d10, &without).svd(false, false).singular_values;
        let min10 = sv10.iter().cloned().fold(f64::INFINITY, f64::min);
        println!("at {base:?}: smallest singular values {:.1} (11 faults), {min10:.1} (10 faults), in noise levels per unit fault", small);
        assert!(min10 > 5.0, "{sv10:?}");
    }
    // For single faults the pair is told apart all the same: a leak lowers the levels,
    // a clogged pipe raises them.
    let healthy = symptoms(&d, &[0.0; 11]);
    let l = symptoms(&d, &fault("leak2", 0.2));
    let c = symptoms(&d, &fault("clog20", 0.2));
    for k in 0..healthy.len() {
        assert!(
            (l[k] - healthy[k]) * (c[k] - healthy[k]) <= 1e-12,
            "{}",
            d.symptoms[k].name
        );
    }
}

#[test]
fn the_spec_ranges_keep_the_tanks_from_overflowing() {
    // Up to triple faults within the ranges of specs/three_tank_diagnosis.yaml: no level
    // reaches the tank height, so no symptom is cut off by an overflow.
    let hi = [0.5, 0.5, 0.5, 0.4, 0.4, 0.4, 0.5, 0.5, 1.0, 1.0, 1.0];
    let d = Diagnosis::every();
    let mut rec = Recording::new(SIGNALS.len());
    let mut worst: f64 = 0.0;
    let mut check = |a: &[f64]| {
        d.record(d.faults_of(a).unwrap(), &mut rec);
        for c in &rec.columns[3..6] {
            worst = worst.max(c.iter().cloned().fold(0.0, f64::max));
        }
    };
    // Every single, pair and triple of faults at their largest (i ≤ j ≤ k; repeats are
    // the smaller sets).
    let mut sets = 0;
    for i in 0..11 {
        for j in i..11 {
            for k in j..11 {
                let mut a = vec![0.0; 11];
                for f in [i, j, k] {
                    a[f] = hi[f];
                }
                check(&a);
                sets += 1;
            }
        }
    }
    assert_eq!(sets, 286);
    assert!(worst < Params::default().height, "{worst}");
}

#[test]
fn actions_outside_the_fault_range_fail_the_call() {
    let d = Diagnosis::every();
    let mut p = d.build().unwrap();
    let mut o = vec![0.0; d.symptoms.len()];
    let e = p.execute(&fault("leak1", 1.5), &mut o).unwrap_err();
    assert!(e.to_string().contains("`leak1` = 1.5"), "{e}");
    assert!(p.execute(&fault("clog13", f64::NAN), &mut o).is_err());
    // Rounding at the ends is not a failure.
    assert!(p.execute(&fault("bias3", 1.0 + 1e-12), &mut o).is_ok());
    assert!(d.fingerprint().contains("leak1") && d.fingerprint().contains("y3_low_rise"));
    assert_ne!(
        d.fingerprint(),
        Diagnosis {
            script: Script {
                step: 5.0,
                ..d.script.clone()
            },
            ..d.clone()
        }
        .fingerprint()
    );
}

#[test]
fn the_sensor_faults_added_to_a_run_of_the_dynamics_are_the_run_of_the_faults() {
    // What the plant's kept runs rely on, over fault sets spread through the cube.
    let d = Diagnosis::every();
    assert_eq!(d.faults.len(), FAULTS.len());
    assert_eq!(d.first_sensed_unlike(40), None);
}
