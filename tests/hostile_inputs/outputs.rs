//! Outputs never destroy inputs or earlier outputs.

use super::*;

#[test]
fn outputs_never_destroy_inputs_or_earlier_outputs() {
    let mut cases = vec![];
    let fmu_spec = edit(
        &spec_text("three_tank_levels.yaml"),
        "path: ../target/fmus/three_tank.fmu",
        "path: plant.fmu",
    );
    let fmu_bytes = b"not really an FMU, but a file the spec names".to_vec();
    // (command, output flag): each pointed at an input, a folder, a missing folder.
    let commands: [(&[&str], &str); 9] = [
        (&["solve", "arm2.yaml"], "--trace"),
        (&["solve", "arm2.yaml"], "--plot"),
        (&["evaluate", "arm2.yaml", "--goals", "2"], "--csv"),
        (&["train", "arm2.yaml", "--calls", "50"], "--out"),
        (
            &["train", "arm2.yaml", "--calls", "50", "--out", "new.json"],
            "--plot",
        ),
        (&["compare", "arm2.yaml", "--goals", "2"], "--csv"),
        (&["compare", "arm2.yaml", "--goals", "2"], "--plot"),
        (
            &["experiment", "hidden", "arm2.yaml", "--trials", "2"],
            "--plot",
        ),
        (
            &[
                "evaluate",
                "tank.yaml",
                "--model",
                "tank.json",
                "--scenarios",
                "2",
            ],
            "--scenario-csv",
        ),
    ];
    for (command, flag) in commands {
        let spec = command[command.iter().position(|a| a.ends_with(".yaml")).unwrap()];
        let mut targets = vec![(spec.to_string(), "is the spec this command reads")];
        if command.contains(&"--model") {
            targets.push(("tank.json".into(), "is the file this command reads"));
        }
        targets.push((".".into(), "is a folder"));
        targets.push((
            "nowhere/out.csv".into(),
            "the folder nowhere does not exist",
        ));
        for (target, says) in targets {
            let mut args = command.to_vec();
            args.extend([flag, &target]);
            cases.push(case(
                format!("{} {flag} {target}", command[0]),
                &args,
                2,
                &format!("{flag} {target}: {says}"),
            ));
        }
    }
    // The same file twice, and a model as a trace.
    cases.push(case(
        "--csv and --plot the same",
        &[
            "compare",
            "arm2.yaml",
            "--goals",
            "2",
            "--csv",
            "o",
            "--plot",
            "o",
        ],
        2,
        "--csv o: is also the --plot file",
    ));
    cases.push(case(
        "--trace over the model",
        &[
            "solve",
            "arm2.yaml",
            "--model",
            "arm.json",
            "--trace",
            "arm.json",
        ],
        2,
        "--trace arm.json: is the file this command reads",
    ));
    cases.push(
        case(
            "--trace over another name of the spec",
            &["solve", "arm2.yaml", "--trace", "link.yaml"],
            2,
            "is the spec this command reads",
        )
        .hard_link("arm2.yaml", "link.yaml"),
    );
    // The files the spec names: its FMU, its input file.
    for flag in ["--trace", "--plot"] {
        cases.push(
            case(
                format!("solve {flag} over the spec's FMU"),
                &["solve", "f.yaml", flag, "plant.fmu"],
                2,
                &format!("{flag} plant.fmu: is the spec's `plant.path`"),
            )
            .with("f.yaml", fmu_spec.clone())
            .with("plant.fmu", fmu_bytes.clone()),
        );
    }
    cases.push(
        case(
            "solve --trace over the spec's input file",
            &["solve", "f.yaml", "--trace", "in.csv"],
            2,
            "--trace in.csv: is the spec's `plant.input_file`",
        )
        .with(
            "f.yaml",
            edit(
                &fmu_spec,
                "path: plant.fmu",
                "path: plant.fmu\n  input_file: in.csv",
            ),
        )
        .with("plant.fmu", fmu_bytes.clone())
        .with("in.csv", "time,x\n0,1\n"),
    );
    // A good run writes its output, and only it.
    cases.push(
        case(
            "a good --trace",
            &["solve", "arm2.yaml", "--trace", "t.csv"],
            0,
            "",
        )
        .adding("t.csv"),
    );
    family("outputs", cases, 35);
}

impl Case {
    /// Makes `link` another name of the case's `file` before the run.
    fn hard_link(mut self, file: &str, link: &str) -> Case {
        self.links.push((file.into(), link.into()));
        self
    }
}
