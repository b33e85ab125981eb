//! `modelDescription.xml` for FMI 2.0 and FMI 3.0 co-simulation, written from a
//! [`ModelInfo`].

use crate::{Causality, ModelInfo, Variable};
use std::fmt::Write;

/// The tool named in `generationTool`.
pub const GENERATION_TOOL: &str = concat!("gdmi-fmu-export ", env!("CARGO_PKG_VERSION"));

/// An FMI 2.0 co-simulation model description.
pub fn fmi2(info: &ModelInfo) -> String {
    // FMI 2.0 indexes the ModelVariables list from 1.
    let unknowns: String = outputs(info)
        .map(|i| format!("      <Unknown index=\"{}\"/>\n", i + 1))
        .collect();
    document(
        info,
        "2.0",
        "guid",
        "canNotUseMemoryManagementFunctions=\"true\"",
        |vr, v, common| {
            format!(
                "    <ScalarVariable name=\"{}\" valueReference=\"{vr}\"{common}>\n      <Real{}/>\n    </ScalarVariable>\n",
                esc(v.name),
                attributes(v)
            )
        },
        format!(
            "    <Outputs>\n{unknowns}    </Outputs>\n    <InitialUnknowns>\n{unknowns}    </InitialUnknowns>\n"
        ),
    )
}

/// An FMI 3.0 co-simulation model description.
pub fn fmi3(info: &ModelInfo) -> String {
    let structure: String = outputs(info)
        .map(|i| format!("    <Output valueReference=\"{i}\"/>\n"))
        .chain(outputs(info).map(|i| format!("    <InitialUnknown valueReference=\"{i}\"/>\n")))
        .collect();
    document(
        info,
        "3.0",
        "instantiationToken",
        "canGetAndSetFMUState=\"false\" hasEventMode=\"false\" providesIntermediateUpdate=\"false\"",
        |vr, v, common| {
            format!(
                "    <Float64 name=\"{}\" valueReference=\"{vr}\"{common}{}/>\n",
                esc(v.name),
                attributes(v)
            )
        },
        structure,
    )
}

/// The document both versions share: header, interface, units, default experiment,
/// variables (each written by `variable`, given the attributes common to both) and the
/// model structure.
fn document(
    info: &ModelInfo,
    version: &str,
    token_attribute: &str,
    co_simulation: &str,
    variable: impl Fn(usize, &Variable, &str) -> String,
    structure: String,
) -> String {
    let mut x = String::new();
    header(&mut x, info, version, token_attribute);
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{}\" canHandleVariableCommunicationStepSize=\"true\" {co_simulation}/>",
        info.model_identifier
    );
    units(&mut x, info);
    experiment(&mut x, info);
    x.push_str("  <ModelVariables>\n");
    for (vr, v) in info.variables.iter().enumerate() {
        let common = format!(
            " description=\"{}\" causality=\"{}\" variability=\"{}\"{}",
            esc(v.description),
            v.causality.as_str(),
            v.variability.as_str(),
            initial(v)
        );
        x.push_str(&variable(vr, v, &common));
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    x.push_str(&structure);
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

fn header(x: &mut String, info: &ModelInfo, version: &str, token_attribute: &str) {
    let _ = writeln!(
        x,
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"{version}\" modelName=\"{}\" {token_attribute}=\"{}\" description=\"{}\" generationTool=\"{GENERATION_TOOL}\" variableNamingConvention=\"flat\">",
        esc(info.model_name),
        info.token(),
        esc(info.description),
    );
}

fn units(x: &mut String, info: &ModelInfo) {
    let mut names: Vec<&str> = info
        .variables
        .iter()
        .map(|v| v.unit)
        .filter(|u| !u.is_empty())
        .collect();
    names.sort_unstable();
    names.dedup();
    if names.is_empty() {
        return;
    }
    x.push_str("  <UnitDefinitions>\n");
    for n in names {
        let _ = writeln!(x, "    <Unit name=\"{}\"/>", esc(n));
    }
    x.push_str("  </UnitDefinitions>\n");
}

fn experiment(x: &mut String, info: &ModelInfo) {
    let e = info.experiment;
    let _ = writeln!(
        x,
        "  <DefaultExperiment startTime=\"{}\" stopTime=\"{}\" stepSize=\"{}\"/>",
        e.start, e.stop, e.step
    );
}

fn outputs(info: &ModelInfo) -> impl Iterator<Item = usize> + '_ {
    info.variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i)
}

/// Parameters are `exact` (the default, written out); outputs `calculated`.
fn initial(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Parameter => " initial=\"exact\"",
        Causality::Output => " initial=\"calculated\"",
        _ => "",
    }
}

fn attributes(v: &Variable) -> String {
    let mut a = String::new();
    if let Some(s) = v.start {
        let _ = write!(a, " start=\"{s:?}\"");
    }
    if let Some(m) = v.min {
        let _ = write!(a, " min=\"{m:?}\"");
    }
    if let Some(m) = v.max {
        let _ = write!(a, " max=\"{m:?}\"");
    }
    if !v.unit.is_empty() {
        let _ = write!(a, " unit=\"{}\"", esc(v.unit));
    }
    a
}

/// XML attribute escaping.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Experiment, Variable};

    static VARS: [Variable; 4] = [
        Variable::time(),
        Variable::input("u", 1.0, (0.0, 2.0), "V", "a \"quoted\" <input>"),
        Variable::fault("f", "a fault"),
        Variable::output("y", "A", "current"),
    ];

    const INFO: ModelInfo = ModelInfo {
        model_name: "m",
        ..ModelInfo::new(
            "m_id",
            "test & model",
            Experiment {
                start: 0.0,
                stop: 2.0,
                step: 0.5,
            },
            &VARS,
        )
    };

    #[test]
    fn fmi2_lists_variables_units_and_structure() {
        let x = fmi2(&INFO);
        assert!(x.contains("fmiVersion=\"2.0\""));
        assert!(x.contains(&format!("guid=\"{}\"", INFO.token())));
        assert!(x.contains("description=\"test &amp; model\""));
        assert!(x.contains("a &quot;quoted&quot; &lt;input&gt;"));
        assert!(x.contains("<Unit name=\"A\"/>") && x.contains("<Unit name=\"V\"/>"));
        assert!(!x.contains("<Unit name=\"\"/>"), "faults have no unit");
        assert!(x.contains("<DefaultExperiment startTime=\"0\" stopTime=\"2\" stepSize=\"0.5\"/>"));
        assert!(x.contains("<Real start=\"1.0\" min=\"0.0\" max=\"2.0\" unit=\"V\"/>"));
        // y is the fourth variable: index 4 from 1, twice (Outputs, InitialUnknowns).
        assert_eq!(x.matches("<Unknown index=\"4\"/>").count(), 2);
    }

    #[test]
    fn fmi3_uses_value_references_in_its_structure() {
        let x = fmi3(&INFO);
        assert!(x.contains("fmiVersion=\"3.0\""));
        assert!(x.contains(&format!("instantiationToken=\"{}\"", INFO.token())));
        assert!(x.contains("<Float64 name=\"time\" valueReference=\"0\""));
        assert!(x.contains("<Output valueReference=\"3\"/>"));
        assert!(x.contains("<InitialUnknown valueReference=\"3\"/>"));
        assert!(x.contains("causality=\"parameter\" variability=\"fixed\" initial=\"exact\" start=\"0.0\" min=\"0.0\" max=\"1.0\""));
    }
}
