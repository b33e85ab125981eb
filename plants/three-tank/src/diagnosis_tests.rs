use super::*;

fn symptoms(d: &Diagnosis, faults: &[f64]) -> Vec<f64> {
    let mut p = d.build().unwrap();
    let mut o = vec![0.0; d.symptoms.len()];
    p.execute(faults, &mut o).unwrap();
    o
}

fn all() -> Diagnosis {
    let names: Vec<String> = default_symptoms().into_iter().map(|s| s.name).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    Diagnosis::named(&FAULTS, &names).unwrap()
}

#[test]
fn a_sensor_bias_shifts_every_reading_of_its_sensor() {
    let d = all();
    let healthy = symptoms(&d, &[0.0; 11]);
    let mut a = vec![0.0; FAULTS.len()];
    a[8] = 0.4;
    let s = symptoms(&d, &a);
    for (k, sym) in d.symptoms.iter().enumerate() {
        let want = if sym.signal == 0 { 2.0 } else { 0.0 };
        assert!((s[k] - healthy[k] - want).abs() < 1e-9, "{}", sym.name);
    }
}
