//! The model file: round trips, refusals, the checksum, exact parameters, domains.

use super::*;
use serde_json::Value;

const SPEC: &str = "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01}\nlearner: {hidden: [4]}\n";

fn spec(text: &str) -> Spec {
    crate::load_str(Path::new("m.yaml"), text).unwrap()
}

fn info() -> TrainingInfo {
    TrainingInfo {
        method: "gdmi".into(),
        seed: 1,
        plant_calls: 10,
        goals: 2,
        reached: 1,
    }
}

#[test]
fn a_model_round_trips_and_refuses_another_plant() {
    let s = spec(SPEC);
    let n = 2 * 4 + 4 + 4 * 2 + 2;
    let model = Model::new(&s, (0..n).map(|i| i as f64 * 0.1).collect(), info());
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("m.json");
    std::fs::write(&path, model.to_json()).unwrap();
    assert_eq!(Model::load(&path, &s).unwrap(), model);

    let other = spec(&SPEC.replace("links: [1.0, 0.5]", "links: [1.0, 0.6]"));
    let e = Model::load(&path, &other).unwrap_err().to_string();
    assert!(e.contains("the plant") && e.contains("0.6"), "{e}");
    let other = spec(&SPEC.replace("hidden: [4]", "hidden: [5]"));
    let e = Model::load(&path, &other).unwrap_err().to_string();
    assert!(e.contains("the learner"), "{e}");
    let other = spec(&SPEC.replace(
        "{name: q2, range: [-pi, pi]}",
        "{name: q2, range: [-pi, pi], encoding: angle}",
    ));
    let e = Model::load(&path, &other).unwrap_err().to_string();
    assert!(e.contains("the actions") && e.contains("angle"), "{e}");
    // Tolerances do not matter to a learner.
    let looser = spec(&SPEC.replace("tolerance: 0.01", "tolerance: 0.05"));
    assert!(Model::load(&path, &looser).is_ok());
}

#[test]
fn broken_files_are_refused_with_a_reason() {
    let s = spec(SPEC);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.json");
    let refused = |text: &[u8]| {
        std::fs::write(&path, text).unwrap();
        Model::load(&path, &s).unwrap_err().to_string()
    };
    let e = refused(b"{\"format\": \"gdmi-model\"");
    assert!(e.contains("bad.json:1:23: not a gdmi model file"), "{e}");
    let e = refused(b"");
    assert!(e.contains("an empty file"), "{e}");
    let e = refused(b"{\"format\": \"gdmi\xff\"}");
    assert!(
        e.contains("bad.json:1:17: not a gdmi model file: not UTF-8"),
        "{e}"
    );
    let e = refused(b"\n  [1, 2]");
    assert!(
        e.contains("bad.json:2:3: not a gdmi model file: expected a JSON object"),
        "{e}"
    );

    let m = Model::new(&s, vec![0.0; 3], info());
    let e = refused(m.to_json().as_bytes());
    assert!(e.contains("`params`: expected 22 numbers"), "{e}");
    let mut m = Model::new(&s, vec![0.0; 22], info());
    m.version = 9;
    let e = refused(m.to_json().as_bytes());
    assert!(
        e.contains("of version 9; this gdmi reads `gdmi-model` version 2"),
        "{e}"
    );
    m.version = 1;
    let e = refused(m.to_json().as_bytes());
    assert!(
        e.contains("version 1, written before model files had a checksum"),
        "{e}"
    );
    assert!(Model::load(&dir.path().join("none.json"), &s)
        .unwrap_err()
        .to_string()
        .contains("cannot read"));
}

#[test]
fn the_checksum_covers_every_value_but_not_the_layout() {
    let s = spec(SPEC);
    let model = Model::new(
        &s,
        (0..22).map(|i| (i as f64 - 7.0) / 3.0).collect(),
        info(),
    );
    let text = model.to_json();
    let path = Path::new("m.json");
    assert_eq!(Model::parse(path, text.as_bytes()).unwrap(), model);
    // Whitespace, the order of keys and a byte order mark are no change of content.
    let compact: Value = serde_json::from_str(&text).unwrap();
    let compact = serde_json::to_string(&compact).unwrap();
    assert_eq!(Model::parse(path, compact.as_bytes()).unwrap(), model);
    let bom = [&b"\xEF\xBB\xBF"[..], text.as_bytes()].concat();
    assert_eq!(Model::parse(path, &bom).unwrap(), model);
    // A changed value, an added key, a missing checksum are.
    let edited = text.replacen("\"seed\": 1", "\"seed\": 2", 1);
    assert_ne!(edited, text);
    let e = Model::parse(path, edited.as_bytes())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("m.json: checksum mismatch: the file was changed"),
        "{e}"
    );
    let added = text.replacen("\"hash\"", "\"extra\": 1, \"hash\"", 1);
    let e = Model::parse(path, added.as_bytes())
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `extra`"), "{e}");
    let at = text.find(",\n  \"checksum\"").unwrap();
    let bare = format!("{}\n}}", &text[..at]);
    let e = Model::parse(path, bare.as_bytes()).unwrap_err().to_string();
    assert!(e.contains("no `checksum` field"), "{e}");
    let upper = text.replace("sha256:", "SHA256:");
    let e = Model::parse(path, upper.as_bytes())
        .unwrap_err()
        .to_string();
    assert!(e.contains("`checksum`: expected `sha256:` and 64"), "{e}");
}

#[test]
fn parameters_read_back_bit_for_bit() {
    let s = spec(SPEC);
    let awkward = [
        0.1,
        -0.0,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        -f64::MAX,
        1.0 / 3.0,
        2.0f64.sqrt(),
        1e21,
        1e-7,
        123_456_789.123_456_79,
    ];
    let params: Vec<f64> = (0..22).map(|i| awkward[i % awkward.len()]).collect();
    let model = Model::new(&s, params.clone(), info());
    let back = Model::parse(Path::new("m.json"), model.to_json().as_bytes()).unwrap();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&back.params), bits(&params));
    back.check(Path::new("m.json"), &s).unwrap();
}

#[test]
fn a_goal_model_with_training_counts_out_of_their_domain_is_refused() {
    let s = spec(SPEC);
    let mut m = Model::new(&s, vec![0.5; 22], info());
    m.training.reached = 3;
    let e = m.check(Path::new("m.json"), &s).unwrap_err().to_string();
    assert!(
        e.contains("`training.reached`: expected at most training.goals = 2, found 3"),
        "{e}"
    );
    let mut m = Model::new(&s, vec![0.5; 22], info());
    m.training.method = "direct".into();
    let e = m.check(Path::new("m.json"), &s).unwrap_err().to_string();
    assert!(e.contains("`training.method`"), "{e}");
}
