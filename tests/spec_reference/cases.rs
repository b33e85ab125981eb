//! The probes: per block of the reference, a small valid spec that has it, and where the
//! extra field goes.

/// The field no block takes.
pub const EXTRA: &str = "zz_undocumented";

/// Where a probe puts [`EXTRA`] in a case's spec: `@` before a field of a flow mapping,
/// or `@` alone on a line at the top level.
pub const MARK: char = '@';

/// A two-link arm, the plant of most probes.
const ARM: &str = "plant: {kind: arm, links: [1.0, 0.5]}\n";
const ARM_PARTS: &str = "actions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01}\n";
/// The parts of a built-in three-tank spec.
const TANK_PARTS: &str = "actions:\n  - {name: leak2, range: [0, 0.5]}\ngoal:\n  - {name: y2_both, unit: cm, range: [0, 67], tolerance: 0.2}\n";
/// The parts of a one-action, one-outcome spec.
const ONE_PARTS: &str =
    "actions:\n  - {name: a, range: [-1, 1]}\ngoal:\n  - {name: y, range: [-2, 2], tolerance: 0.01}\n";

/// One probe: a block, a spec that has it, and where the loader says the extra field is.
pub struct Case {
    pub block: &'static str,
    /// The spec, [`MARK`] where the extra field goes.
    pub spec: String,
    /// The field the loader's error names.
    pub at: &'static str,
    /// `None`: the spec as it is loads. `Some(field)`: it is refused there, past the point
    /// where the block is read (an FMU spec whose file does not exist).
    pub base_error: Option<&'static str>,
}

fn case(block: &'static str, spec: String, at: &'static str) -> Case {
    Case {
        block,
        spec,
        at,
        base_error: None,
    }
}

/// An arm spec with `solver: {method: NAME, settings: SETTINGS}`.
fn settings(block: &'static str, method: &str, settings: &str) -> Case {
    let spec = format!("{ARM}{ARM_PARTS}solver: {{method: {method}, settings: {settings}}}\n");
    let at = if settings.starts_with("{train:") {
        "solver.settings.train.zz_undocumented"
    } else {
        "solver.settings.zz_undocumented"
    };
    case(block, spec, at)
}

pub fn cases() -> Vec<Case> {
    // The FMU file is opened after the plant's fields are read: a missing one is the
    // spec's only fault, and the probe's field is refused before it.
    let fmu = |plant: &str| Case {
        block: "",
        spec: format!("plant: {{kind: fmu, {plant}}}\n{ONE_PARTS}"),
        at: "plant",
        base_error: Some("plant.path"),
    };
    vec![
        case("fields: top", format!("{ARM}{ARM_PARTS}@\nname: probe\n"), ""),
        case(
            "fields: actions[]",
            format!("{ARM}actions:\n  - {{@name: q1, range: [-pi, pi]}}\n  - {{name: q2, range: [-pi, pi]}}\ngoal:\n  - {{name: x, range: [-1.5, 1.5], tolerance: 0.01}}\n  - {{name: y, range: [-1.5, 1.5], tolerance: 0.01}}\n"),
            "actions[0]",
        ),
        case(
            "fields: goal[]",
            format!("{ARM}actions:\n  - {{name: q1, range: [-pi, pi]}}\n  - {{name: q2, range: [-pi, pi]}}\ngoal:\n  - {{@name: x, range: [-1.5, 1.5], tolerance: 0.01}}\n  - {{name: y, range: [-1.5, 1.5], max: 1}}\n"),
            "goal[0]",
        ),
        case(
            "fields: learner",
            format!("{ARM}{ARM_PARTS}learner: {{@hidden: [8]}}\n"),
            "learner",
        ),
        case(
            "fields: solver",
            format!("{ARM}{ARM_PARTS}solver: {{@max_calls: 100}}\n"),
            "solver",
        ),
        case(
            "fields: evaluation",
            format!("{ARM}{ARM_PARTS}evaluation: {{@goals: 10}}\n"),
            "evaluation",
        ),
        case(
            "fields: evaluation.sample",
            format!("{ARM}{ARM_PARTS}evaluation: {{sample: {{@kind: disk, radius: [0.5, 1.4]}}}}\n"),
            "evaluation.sample",
        ),
        case(
            "fields: constraints[]",
            format!("{ARM}{ARM_PARTS}constraints:\n  - {{@coefficients: [1, 1], max: 1.5}}\n"),
            "constraints[0]",
        ),
        case(
            "fields: diagnosis",
            format!("plant: {{kind: three-tank}}\n{TANK_PARTS}diagnosis: {{@scenarios: 100, sensors: {{y2: {{noise: 0.3}}}}}}\n"),
            "diagnosis",
        ),
        case(
            "fields: diagnosis.sensors.SIGNAL",
            format!("plant: {{kind: three-tank}}\n{TANK_PARTS}diagnosis: {{sensors: {{y2: {{@noise: 0.3, bias: 0.05}}}}}}\n"),
            "diagnosis.sensors.y2",
        ),
        case(
            "fields: plant(arm)",
            format!("plant: {{kind: arm, @links: [1.0, 0.5]}}\n{ARM_PARTS}"),
            "plant",
        ),
        case(
            "fields: plant(arm).obstacles[]",
            format!("plant: {{kind: arm, links: [1.0, 0.5], obstacles: [{{@center: [1.2, 0.6], radius: 0.3}}]}}\n{ARM_PARTS}"),
            "plant.obstacles[0]",
        ),
        case(
            "fields: plant(arm).freeze",
            format!("plant: {{kind: arm, links: [1.0, 0.5], freeze: {{@joint: q1, after_calls: 2}}}}\n{ARM_PARTS}"),
            "plant.freeze",
        ),
        Case {
            block: "fields: plant(fmu)",
            ..fmu("@path: no_such.fmu")
        },
        Case {
            block: "fields: plant.outcomes.NAME",
            at: "plant.outcomes.y",
            ..fmu("path: no_such.fmu, outcomes: {y: {@variable: y1}}")
        },
        case(
            "fields: plant(three-tank)",
            format!("plant: {{kind: three-tank, @stop_time: 3200}}\n{TANK_PARTS}"),
            "plant",
        ),
        case(
            "fields: plant.outcomes.NAME",
            format!("plant: {{kind: three-tank, outcomes: {{y2_both: {{@variable: y2, feature: mean, window: [2300, 2400]}}}}}}\n{TANK_PARTS}"),
            "plant.outcomes.y2_both",
        ),
        case(
            "fields: plant(dc-motor)",
            "plant: {kind: dc-motor, @step: 0.001, outcomes: {w_end: {variable: w}}}\nactions:\n  - {name: resistance, range: [0, 0.5]}\ngoal:\n  - {name: w_end, unit: rad/s, range: [0, 200], tolerance: 1}\n".to_string(),
            "plant",
        ),
        case(
            "fields: plant(linear)",
            format!("plant: {{kind: linear, @matrix: [[1.0]]}}\n{ONE_PARTS}"),
            "plant",
        ),
        case(
            "fields: plant(command)",
            format!("plant: {{kind: command, @command: [sh, -c, 'exit 0']}}\n{ONE_PARTS}"),
            "plant",
        ),
        settings("settings: gdmi", "gdmi", "{@trust: 0.5}"),
        settings("settings: gdmi-paper", "gdmi-paper", "{@learning_rate: 0.2}"),
        settings("settings: gdmi-amortized", "gdmi-amortized", "{@probe: 0.02}"),
        settings(
            "settings: gdmi-amortized",
            "gdmi-amortized",
            "{train: {@window: 50}}",
        ),
        settings("settings: dls", "dls", "{@damping: 0.001}"),
        settings("settings: lm", "lm", "{@factor: 100}"),
        settings("settings: direct", "direct", "{@epochs: 60}"),
        settings("settings: indirect", "indirect", "{@inner_steps: 100}"),
    ]
}
