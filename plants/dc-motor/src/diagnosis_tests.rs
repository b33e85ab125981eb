use super::*;
use gdmi_plant::PlantFactory;
use nalgebra::DMatrix;

/// Plausible noise levels of the current [A] and speed [rad/s] sensors, against which
/// separations are judged.
const NOISE: [f64; 2] = [0.02, 0.5];

fn symptoms(d: &Diagnosis, faults: &[f64]) -> Vec<f64> {
    d.outcome(faults).unwrap()
}

fn faults(list: &[(&str, f64)]) -> Vec<f64> {
    let mut a = vec![0.0; FAULTS.len()];
    for (name, v) in list {
        a[FAULTS.iter().position(|f| f == name).unwrap()] = *v;
    }
    a
}

fn at(d: &Diagnosis, s: &[f64], name: &str) -> f64 {
    s[d.symptoms.iter().position(|x| x.name == name).unwrap()]
}

/// The largest difference of two symptom vectors in noise levels, over the symptoms
/// named in `only` (all when empty).
fn apart(d: &Diagnosis, a: &[f64], b: &[f64], only: &[&str]) -> f64 {
    d.symptoms
        .iter()
        .enumerate()
        .filter(|(_, s)| only.is_empty() || only.contains(&s.name.as_str()))
        .map(|(k, s)| (a[k] - b[k]).abs() / NOISE[s.signal])
        .fold(0.0, f64::max)
}

#[test]
fn the_healthy_motor_settles_at_the_benchmarks_points() {
    let d = Diagnosis::every();
    let s = symptoms(&d, &[0.0; 9]);
    let p = Params::default();
    let f = Faults::default();
    for (phase, u, load) in [
        ("start", 24.0, 0.0),
        ("high", 60.0, 1.0),
        ("load", 24.0, 1.0),
    ] {
        let (i, w) = DcMotor::steady_state(&p, &f, u, load);
        let (si, sw) = (
            at(&d, &s, &format!("I_{phase}")),
            at(&d, &s, &format!("w_{phase}")),
        );
        assert!(
            (si - i).abs() < 0.01 && (sw - w).abs() < 0.2,
            "{phase}: {si} {sw} against {i} {w}"
        );
    }
    // (Within 50 ms of the phase ends the mechanical transient, τ ≈ 27 ms, has nearly
    // settled.) In reverse: the same speed, the other way.
    assert!((at(&d, &s, "w_rev") + at(&d, &s, "w_start")).abs() < 0.2);
    assert_eq!(at(&d, &s, "I_rest"), 0.0);
}

#[test]
fn look_alike_faults_separate() {
    let d = Diagnosis::every();
    let p = Params::default();
    let pick = |list: &[(&str, f64)]| symptoms(&d, &faults(list));
    // Coulomb and viscous friction that add the same current at 24 V, no load: apart
    // at 60 V, where the viscous torque has grown with the speed.
    let viscous = pick(&[("viscous", 1.0)]);
    let healthy = pick(&[]);
    let extra = at(&d, &viscous, "I_start") - at(&d, &healthy, "I_start");
    let c = extra * p.psi / (p.m_f0 * p.friction_rise_max);
    let coulomb = pick(&[("coulomb", c)]);
    let same = apart(&d, &viscous, &coulomb, &["I_start", "w_start"]);
    let high = apart(&d, &viscous, &coulomb, &["I_high"]);
    println!("coulomb vs viscous: {same:.2} noise levels apart at 24 V, {high:.1} at 60 V");
    assert!(same < 1.0 && high > 5.0, "{same} {high}");
    // Coulomb friction and a load torque of the same size: alike while turning
    // forward, opposite in reverse (friction turns with the motor, the load does not).
    let l = 0.4;
    let load = pick(&[("load", l)]);
    let coulomb = pick(&[(
        "coulomb",
        l * p.load_fault_max / (p.m_f0 * p.friction_rise_max),
    )]);
    let same = apart(
        &d,
        &load,
        &coulomb,
        &["I_start", "w_start", "I_load", "I_high"],
    );
    let rev = apart(&d, &load, &coulomb, &["I_rev"]);
    println!("coulomb vs load: {same:.2} noise levels apart turning forward, {rev:.1} in reverse");
    assert!(same < 1.0 && rev > 10.0, "{same} {rev}");
    // A 50 % resistance rise barely shows at no load, but does under load and in the
    // start-up current.
    let r = pick(&[("resistance", 0.5)]);
    let idle = apart(&d, &r, &healthy, &["I_start", "w_start"]);
    let loaded = apart(&d, &r, &healthy, &["w_load", "I_start_rise"]);
    println!("resistance: {idle:.1} noise levels at no load, {loaded:.1} under load or starting");
    assert!(idle < 3.0 && loaded > 10.0, "{idle} {loaded}");
    // A current-sensor offset and Coulomb friction both raise the steady forward
    // current; the reading at rest tells them apart.
    let offset = pick(&[("current_offset", 0.3)]);
    let rest = apart(&d, &offset, &coulomb, &["I_rest"]);
    assert!(rest > 5.0, "{rest}");
}

/// The symptoms' Jacobian with respect to the faults at `base`, in noise levels.
fn jacobian(d: &Diagnosis, base: &[f64]) -> DMatrix<f64> {
    let j = d.sensitivity(base, 1e-5, |s| NOISE[s.signal]).unwrap();
    DMatrix::from_fn(j.len(), base.len(), |i, k| j[i][k])
}

#[test]
fn the_experiment_identifies_every_fault() {
    let d = Diagnosis::every();
    for base in [
        vec![0.0; 9],
        faults(&[("resistance", 0.5), ("load", 0.5)]),
        vec![0.2; 9],
    ] {
        let sv = jacobian(&d, &base).svd(false, false).singular_values;
        let min = sv.iter().cloned().fold(f64::INFINITY, f64::min);
        println!("at {base:?}: smallest singular value {min:.1} noise levels per unit fault");
        assert!(min > 5.0, "{sv:?}");
    }
}

#[test]
fn actions_outside_the_fault_range_fail_the_call() {
    let d = Diagnosis::every();
    let mut p = d.build().unwrap();
    let mut o = vec![0.0; d.symptoms.len()];
    let e = p.execute(&faults(&[("load", -0.5)]), &mut o).unwrap_err();
    assert!(e.to_string().contains("`load` = -0.5"), "{e}");
    assert!(p
        .execute(&faults(&[("viscous", f64::INFINITY)]), &mut o)
        .is_err());
    assert!(d.fingerprint().contains("load_fault_max"));
    let other = Diagnosis {
        params: Params {
            r: 1.35,
            ..Params::default()
        },
        ..d.clone()
    };
    assert_ne!(d.fingerprint(), other.fingerprint());
}

#[test]
fn the_sensor_faults_added_to_a_run_of_the_dynamics_are_the_run_of_the_faults() {
    // What the plant's kept runs rely on, over fault sets spread through the cube.
    let d = Diagnosis::every();
    assert_eq!(d.faults.len(), FAULTS.len());
    assert_eq!(d.first_sensed_unlike(40), None);
}
