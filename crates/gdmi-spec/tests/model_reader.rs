//! Properties of the model-file reader on hostile bytes: whatever the bytes, it never
//! panics; a valid file with bytes changed is refused, or it reads back as exactly the
//! model written (a change that is no change of content: `1e-5` for `1E-5`); any finite
//! parameters read back bit for bit, so the checksum of a file gdmi wrote always matches.

use gdmi_diagnosis::train_diagnoser;
use gdmi_spec::{load_str, Model, Spec, TrainingInfo};
use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;
use support::{apply, config, mutation};

mod support;

const ARM: &str = "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01}\nlearner: {hidden: [4]}\n";

/// Parameters of the arm's learner (2 → 4 → 2).
const ARM_PARAMS: usize = 2 * 4 + 4 + 4 * 2 + 2;

fn arm() -> &'static (Spec, Model, Vec<u8>) {
    static ARM_MODEL: OnceLock<(Spec, Model, Vec<u8>)> = OnceLock::new();
    ARM_MODEL.get_or_init(|| {
        let spec = load_str(Path::new("arm.yaml"), ARM).unwrap();
        let params = (0..ARM_PARAMS).map(|i| (i as f64 * 0.37).sin()).collect();
        let training = TrainingInfo {
            method: "gdmi".into(),
            seed: 3,
            plant_calls: 300,
            goals: 40,
            reached: 39,
        };
        let model = Model::new(&spec, params, training);
        let bytes = model.to_json().into_bytes();
        (spec, model, bytes)
    })
}

/// A small diagnoser of the built-in three-tank machine (a few scenarios, a tiny net).
fn tank() -> &'static (Spec, Model, Vec<u8>) {
    static TANK_MODEL: OnceLock<(Spec, Model, Vec<u8>)> = OnceLock::new();
    TANK_MODEL.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs");
        let text = std::fs::read_to_string(root.join("three_tank_diagnosis.yaml")).unwrap();
        // The shipped sensors stay; the training shrinks.
        let text = text.replacen(
            "  scenarios: 9000",
            "  scenarios: 30\n  epochs: 1\n  hidden: [3]\n  #",
            1,
        );
        let spec = load_str(&root.join("tank.yaml"), &text).unwrap();
        let d = spec.diagnosis.clone().unwrap();
        let diagnoser = train_diagnoser(&spec.problem, &d.noise, &d.settings, 4).unwrap();
        let model = Model::diagnosis(&spec, diagnoser);
        let bytes = model.to_json().into_bytes();
        (spec, model, bytes)
    })
}

/// The reader on `bytes` refuses them, or gives back exactly `original` (which then
/// passes every check against `spec`).
fn refused_or_same(spec: &Spec, original: &Model, bytes: &[u8]) -> Result<(), TestCaseError> {
    let path = Path::new("m.json");
    if let Ok(model) = Model::parse(path, bytes) {
        prop_assert_eq!(&model, original);
        prop_assert!(model.check(path, spec).is_ok());
    }
    Ok(())
}

proptest! {
    #![proptest_config(config(400))]

    #[test]
    fn a_changed_goal_model_is_refused_or_reads_as_the_same(m in mutation()) {
        let (spec, model, bytes) = arm();
        let changed = apply(bytes, &m);
        refused_or_same(spec, model, &changed)?;
    }

    #[test]
    fn any_bytes_are_refused_without_a_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        let path = Path::new("m.json");
        // Nothing but a file gdmi wrote reads as a model.
        prop_assert!(Model::parse(path, &bytes).is_err());
        let headed = [b"{\"format\":\"gdmi-model\",\"version\":2,".as_slice(), &bytes].concat();
        prop_assert!(Model::parse(path, &headed).is_err());
    }

    #[test]
    fn json_like_text_is_refused_without_a_panic(text in "[{}\\[\\],:\"0-9.eE+-]{0,80}|\\{\"format\": ?\"gdmi-model\", ?\"version\": ?[0-9]{1,3}(, ?\"[a-z]{1,8}\": ?[\\[\\]{}0-9.,\"a-z-]{0,30})*\\}") {
        prop_assert!(Model::parse(Path::new("m.json"), text.as_bytes()).is_err());
    }

    #[test]
    fn any_finite_parameters_read_back_bit_for_bit(
        params in prop::collection::vec(
            any::<f64>().prop_filter("finite", |x| x.is_finite()),
            ARM_PARAMS,
        )
    ) {
        let (spec, model, _) = arm();
        let mut model = model.clone();
        model.params = params.clone();
        let back = Model::parse(Path::new("m.json"), model.to_json().as_bytes()).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        prop_assert_eq!(bits(&back.params), bits(&params));
        prop_assert!(back.check(Path::new("m.json"), spec).is_ok());
    }
}

proptest! {
    // A diagnoser's file is larger (about 20 kB): fewer cases.
    #![proptest_config(config(150))]

    #[test]
    fn a_changed_diagnosis_model_is_refused_or_reads_as_the_same(m in mutation()) {
        let (spec, model, bytes) = tank();
        let changed = apply(bytes, &m);
        refused_or_same(spec, model, &changed)?;
    }
}

#[test]
fn the_models_under_test_are_read_back_and_pass_their_checks() {
    for (spec, model, bytes) in [arm(), tank()] {
        let path = Path::new("m.json");
        let back = Model::parse(path, bytes).unwrap();
        assert_eq!(&back, model);
        back.check(path, spec).unwrap();
    }
}
