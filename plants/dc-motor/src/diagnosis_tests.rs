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
fn the_healthy_start_up_settles_at_the_benchmarks_speed() {
    let d = all();
    let s = symptoms(&d, &[0.0; 9]);
    let i = d.symptoms.iter().position(|s| s.name == "w_start").unwrap();
    assert!((s[i] - 70.6).abs() < 0.1, "{}", s[i]);
}
