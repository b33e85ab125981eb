//! The files a spec names (its FMU, its input file, its plant's program), found before
//! the spec is checked, so that a command can refuse to write over one of them before it
//! does any work. A spec that does not parse names none here; loading it reports why.

use std::path::{Path, PathBuf};

/// The files the spec at `path` names, each with the field that names it, resolved
/// against the spec's folder as the plant kinds resolve them.
pub fn files_named_by(path: &Path) -> Vec<(&'static str, PathBuf)> {
    let Ok(text) = crate::yaml::read_file(path, "spec") else {
        return vec![];
    };
    if !crate::yaml::readable(&text) {
        return vec![]; // loading it says why
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let Ok(value) = serde_yaml::from_str::<serde_yaml::Value>(text) else {
        return vec![];
    };
    let folder = path.parent().unwrap_or_else(|| Path::new("."));
    let plant = &value["plant"];
    let mut files = vec![];
    for (field, key) in [("plant.path", "path"), ("plant.input_file", "input_file")] {
        if let Some(rel) = plant[key].as_str() {
            files.push((field, folder.join(rel)));
        }
    }
    // A command plant's program, when it is named by a path rather than found on PATH.
    if let Some(program) = plant["command"][0].as_str().filter(|p| p.contains('/')) {
        let cwd = plant["cwd"]
            .as_str()
            .map_or(folder.to_path_buf(), |c| folder.join(c));
        files.push(("plant.command", cwd.join(program)));
    }
    files
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_spec_names_its_fmu_its_input_file_and_its_program() {
        let dir = tempfile::tempdir().unwrap();
        let spec = dir.path().join("s.yaml");
        std::fs::write(
            &spec,
            "plant: {kind: fmu, path: m/x.fmu, input_file: in.csv}\nactions: []\n",
        )
        .unwrap();
        let files = super::files_named_by(&spec);
        assert_eq!(
            files,
            vec![
                ("plant.path", dir.path().join("m/x.fmu")),
                ("plant.input_file", dir.path().join("in.csv")),
            ]
        );
        std::fs::write(
            &spec,
            "plant: {kind: command, command: [./sim, -v], cwd: w}\n",
        )
        .unwrap();
        let files = super::files_named_by(&spec);
        assert_eq!(files, vec![("plant.command", dir.path().join("w/./sim"))]);
        std::fs::write(
            &spec,
            "plant: {kind: command, command: [python3, sim.py]}\n",
        )
        .unwrap();
        assert!(super::files_named_by(&spec).is_empty());
        std::fs::write(&spec, "plant: [unclosed\n").unwrap();
        assert!(super::files_named_by(&spec).is_empty());
    }
}
