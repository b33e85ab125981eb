//! A first-order decay as an FMI 2.0 co-simulation FMU (`quirky`) that misbehaves on
//! request, as FMUs exported by other tools do, so that importers can be tested
//! against it.
//!
//! The model: dx/dt = −k·x, integrated exactly over each step (x ← x·exp(−k·h)), with
//! the parameters `k` and `x0` and the output `x`. Which [`Quirks`] an instance has is
//! read at instantiation from the optional resource file `resources/quirks.txt`
//! (whitespace-separated quirk names, see [`parse_quirks`]); without it the FMU
//! behaves. The binary also answers `fmi2GetInteger` for value reference
//! [`STEPS_VR`] (the steps taken), which only the [vendor](vendor_model_description)
//! description declares.
//!
//! For the tests of isolation, it also crashes or hangs on request ([`fault`]): the
//! environment variable `GDMI_QUIRKY_FAULT` names the fault, which strikes inside
//! `fmi2DoStep` of the rollouts it is armed for.

pub mod fault;
mod vendor;

pub use gdmi_fmu_export::Quirks;
pub use vendor::{vendor_model_description, ALIASES, VENDOR_X_INDEX};

use gdmi_fmu_export::{description, Experiment, Model, ModelError, ModelInfo, Variable};

/// The variables, by value reference.
pub static VARIABLES: [Variable; 4] = [
    Variable::time(),
    Variable::parameter("k", 1.0, "1/s", "decay rate"),
    Variable::parameter("x0", 1.0, "", "initial value of x"),
    Variable::output("x", "", "the decaying state"),
];

pub static INFO: ModelInfo = ModelInfo::new(
    "quirky",
    "first-order decay dx/dt = -k x, with the quirks of resources/quirks.txt",
    Experiment {
        start: 0.0,
        stop: 2.0,
        step: 0.1,
    },
    &VARIABLES,
);

/// Value references of the real variables.
pub const K: usize = 1;
pub const X0: usize = 2;
pub const X: usize = 3;
/// The value reference of the integer variable `steps` (communication steps taken since
/// initialisation). It is the number of the real `k` too: FMI 2.0 value references are
/// per type.
pub const STEPS_VR: u32 = 1;

/// The resource file naming the quirks.
pub const QUIRKS_FILE: &str = "quirks.txt";

/// A `quirks.txt` that cannot be read, or names a quirk there is not.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QuirkError(pub String);

impl std::fmt::Display for QuirkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for QuirkError {}

/// The quirk names [`parse_quirks`] knows.
const KNOWN: &str = "discard_before_setup, lying_reset, prints_stdout";

/// The quirks named in `text` (whitespace-separated: `discard_before_setup`,
/// `lying_reset`, `prints_stdout`); an unknown name is an error.
pub fn parse_quirks(text: &str) -> Result<Quirks, QuirkError> {
    let mut q = Quirks::default();
    for word in text.split_whitespace() {
        match word {
            "discard_before_setup" => q.discard_before_setup = true,
            "lying_reset" => q.lying_reset = true,
            "prints_stdout" => q.prints_stdout = true,
            other => {
                return Err(QuirkError(format!(
                    "unknown quirk `{other}` (known: {KNOWN})"
                )))
            }
        }
    }
    Ok(q)
}

/// The text of a `quirks.txt` naming `q`'s quirks, one a line ([`parse_quirks`] reads it).
pub fn quirks_file(q: Quirks) -> String {
    [
        (q.discard_before_setup, "discard_before_setup"),
        (q.lying_reset, "lying_reset"),
        (q.prints_stdout, "prints_stdout"),
    ]
    .iter()
    .filter(|(on, _)| *on)
    .map(|(_, name)| format!("{name}\n"))
    .collect()
}

/// The quirks of the `quirks.txt` in `resources` (a folder path ending with a
/// separator); none when there is no folder or no file.
fn read_quirks(resources: Option<&str>) -> Result<Quirks, QuirkError> {
    let Some(dir) = resources else {
        return Ok(Quirks::default());
    };
    let path = format!("{dir}{QUIRKS_FILE}");
    match std::fs::read_to_string(&path) {
        Ok(text) => parse_quirks(&text).map_err(|e| QuirkError(format!("`{path}`: {e}"))),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(Quirks::default()),
        Err(e) => Err(QuirkError(format!("cannot read `{path}`: {e}"))),
    }
}

/// The FMU's model: the state and the steps taken.
pub struct QuirkyFmu {
    quirks: Quirks,
    k: f64,
    x: f64,
    steps: i32,
    /// The fault this rollout ends in, if it is armed for one.
    fault: Option<fault::Fault>,
}

impl Model for QuirkyFmu {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn new(resources: Option<&str>) -> Result<Self, ModelError> {
        Ok(QuirkyFmu {
            quirks: read_quirks(resources).map_err(|e| e.0)?,
            k: 0.0,
            x: 0.0,
            steps: 0,
            fault: None,
        })
    }

    fn initialize(&mut self, v: &mut [f64], _start_time: f64) -> Result<(), ModelError> {
        self.k = v[K];
        self.x = v[X0];
        self.steps = 0;
        self.fault = fault::armed();
        v[X] = self.x;
        Ok(())
    }

    fn step(&mut self, v: &mut [f64], _t: f64, h: f64) -> Result<(), ModelError> {
        if let Some(f) = self.fault {
            f.strike();
        }
        self.x *= (-self.k * h).exp();
        self.steps = self.steps.saturating_add(1);
        v[X] = self.x;
        Ok(())
    }

    fn quirks(&self) -> Quirks {
        self.quirks
    }

    fn integer(&self, vr: u32) -> Option<i32> {
        (vr == STEPS_VR).then_some(self.steps)
    }
}

/// The FMU's `modelDescription.xml`, as this project writes them.
pub fn model_description() -> String {
    description::fmi2(&INFO)
}

/// [`model_description`], declaring `canBeInstantiatedOnlyOncePerProcess="true"`.
pub fn once_per_process_description() -> String {
    model_description().replacen(
        "<CoSimulation ",
        "<CoSimulation canBeInstantiatedOnlyOncePerProcess=\"true\" ",
        1,
    )
}

/// An FMI 3.0 description of the model (instantiation token, `Float64` variables): put
/// beside the FMI 2.0 binary, it makes every `fmi3*` function an importer looks for
/// missing.
pub fn fmi3_model_description() -> String {
    description::fmi3(&INFO)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_variable_indices_match_the_names() {
        for (i, name) in [(K, "k"), (X0, "x0"), (X, "x")] {
            assert_eq!(VARIABLES[i].name, name);
            assert_eq!(INFO.vr(name), Some(i));
        }
    }

    #[test]
    fn the_model_decays_exactly_and_counts_its_steps() {
        let mut m = QuirkyFmu::new(None).unwrap();
        assert_eq!(m.quirks(), Quirks::default());
        let mut v = INFO.start_values();
        v[K] = 0.5;
        v[X0] = 4.0;
        m.initialize(&mut v, 0.0).unwrap();
        assert_eq!(v[X], 4.0);
        m.step(&mut v, 0.0, 2.0).unwrap();
        m.step(&mut v, 2.0, 2.0).unwrap();
        assert!((v[X] - 4.0 * (-2.0f64).exp()).abs() < 1e-15, "{}", v[X]);
        assert_eq!(m.integer(STEPS_VR), Some(2));
        assert_eq!(m.integer(0), None);
        m.initialize(&mut v, 0.0).unwrap();
        assert_eq!((v[X], m.integer(STEPS_VR)), (4.0, Some(0)));
    }

    #[test]
    fn quirks_are_parsed_from_whitespace_separated_names() {
        assert_eq!(parse_quirks(""), Ok(Quirks::default()));
        assert_eq!(
            parse_quirks("  lying_reset\n\tprints_stdout \r\n"),
            Ok(Quirks {
                lying_reset: true,
                prints_stdout: true,
                ..Quirks::default()
            })
        );
        let e = parse_quirks("lying_reset discard").unwrap_err();
        assert!(e.0.contains("`discard`"), "{e}");
        for q in [
            Quirks::default(),
            Quirks {
                discard_before_setup: true,
                ..Quirks::default()
            },
            Quirks {
                discard_before_setup: true,
                lying_reset: true,
                prints_stdout: true,
            },
        ] {
            assert_eq!(parse_quirks(&quirks_file(q)), Ok(q));
        }
        assert_eq!(quirks_file(Quirks::default()), "");
    }

    #[test]
    fn quirks_are_read_from_the_resources_folder_when_it_has_the_file() {
        let dir = std::env::temp_dir().join(format!("gdmi-quirky-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let folder = format!("{}/", dir.display());
        assert_eq!(read_quirks(None), Ok(Quirks::default()));
        assert_eq!(read_quirks(Some(&folder)), Ok(Quirks::default()));
        std::fs::write(dir.join(QUIRKS_FILE), "prints_stdout\n").unwrap();
        let m = QuirkyFmu::new(Some(&folder)).unwrap();
        assert!(m.quirks().prints_stdout && !m.quirks().lying_reset);
        std::fs::write(dir.join(QUIRKS_FILE), "loud").unwrap();
        let e = QuirkyFmu::new(Some(&folder)).err().unwrap();
        assert!(e.0.contains(QUIRKS_FILE) && e.0.contains("`loud`"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_description_variants_differ_where_they_should() {
        let clean = model_description();
        assert!(
            clean.contains("fmiVersion=\"2.0\"") && clean.contains("modelIdentifier=\"quirky\"")
        );
        assert!(!clean.contains("canBeInstantiatedOnlyOncePerProcess"));
        let once = once_per_process_description();
        assert!(once.contains(
            "<CoSimulation canBeInstantiatedOnlyOncePerProcess=\"true\" modelIdentifier=\"quirky\""
        ));
        let v3 = fmi3_model_description();
        assert!(v3.contains("fmiVersion=\"3.0\""));
        assert!(v3.contains(&format!("instantiationToken=\"{}\"", INFO.token())));
    }
}
