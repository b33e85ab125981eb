//! The model description of the `quirky` binary as vendor tools write them: everything
//! a careful importer must cope with, in one legal FMI 2.0 document.

use crate::{INFO, STEPS_VR, X};
use std::fmt::Write;

/// How many aliases `alias_0`.. of `x` the vendor description declares.
pub const ALIASES: usize = 720;

/// The 1-based index of `x` among the vendor description's variables (what its
/// `<ModelStructure>` names): after `time`, `k`, `x0`, `x[1]`, `a@b`, `steps` and the
/// aliases.
pub const VENDOR_X_INDEX: usize = 7 + ALIASES;

/// Whether an element is left open or closed where its attributes end.
#[derive(Clone, Copy)]
enum End {
    Open,
    Close,
}

/// `<name` then one attribute a line, indented by `depth` levels. Values are written as
/// given: they are already XML (entities included).
fn tag(x: &mut String, depth: usize, name: &str, attributes: &[(&str, &str)], end: End) {
    let indent = "  ".repeat(depth);
    let _ = write!(x, "{indent}<{name}");
    for (a, v) in attributes {
        let _ = write!(x, "\n{indent}  {a}=\"{v}\"");
    }
    x.push_str(match end {
        End::Open => ">\n",
        End::Close => "/>\n",
    });
}

fn close(x: &mut String, depth: usize, name: &str) {
    let _ = writeln!(x, "{}</{name}>", "  ".repeat(depth));
}

/// One `<ScalarVariable>` with its type element; `annotated` adds a tool annotation.
fn variable(
    x: &mut String,
    attributes: &[(&str, &str)],
    kind: &str,
    type_attributes: &[(&str, &str)],
    annotated: bool,
) {
    tag(x, 2, "ScalarVariable", attributes, End::Open);
    tag(x, 3, kind, type_attributes, End::Close);
    if annotated {
        x.push_str("      <Annotations>\n");
        tag(x, 4, "Tool", &[("name", "Vendor")], End::Open);
        tag(x, 5, "Data", &[("a", "1")], End::Close);
        close(x, 4, "Tool");
        x.push_str("      </Annotations>\n");
    }
    close(x, 2, "ScalarVariable");
}

/// The vendor-style description, in ISO-8859-1 bytes (with a `°` as byte 0xB0, so not
/// valid UTF-8). Same GUID, model identifier and value references as
/// [`model_description`](crate::model_description): `time` 0, `k` 1 (start `1.`,
/// max `1e+030`), `x0` 2 (start `1.`), `x` 3, the last variable; its aliases `x[1]`,
/// `a@b` and `alias_0`.. (locals, value reference 3); and the local `Integer` `steps`
/// sharing value reference 1 with `k`.
pub fn vendor_model_description() -> Vec<u8> {
    let token = INFO.token();
    let x_vr = X.to_string();
    let steps_vr = STEPS_VR.to_string();
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n");
    tag(
        &mut x,
        0,
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", INFO.model_name),
            ("guid", &token),
            ("description", "first-order decay, calibrated at 20 °C"),
            ("generationTool", "Vendor Sim 4.6"),
            ("generationDateAndTime", "2016-03-01T12:00:00Z"),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", "0"),
        ],
        End::Open,
    );
    tag(
        &mut x,
        1,
        "CoSimulation",
        &[
            ("modelIdentifier", INFO.model_identifier),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "false"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "false"),
            ("canSerializeFMUstate", "false"),
            ("providesDirectionalDerivative", "false"),
        ],
        End::Close,
    );
    x.push_str("  <UnitDefinitions>\n");
    for (unit, exponent) in [("s", "1"), ("1/s", "-1")] {
        tag(&mut x, 2, "Unit", &[("name", unit)], End::Open);
        tag(&mut x, 3, "BaseUnit", &[("s", exponent)], End::Close);
        close(&mut x, 2, "Unit");
    }
    x.push_str("  </UnitDefinitions>\n  <LogCategories>\n");
    for category in ["logStatusError", "logStatusWarning"] {
        tag(&mut x, 2, "Category", &[("name", category)], End::Close);
    }
    x.push_str("  </LogCategories>\n");
    tag(
        &mut x,
        1,
        "DefaultExperiment",
        &[
            ("startTime", "0."),
            ("stopTime", "2."),
            ("stepSize", "0.1"),
            ("tolerance", "1e-004"),
        ],
        End::Close,
    );
    x.push_str("  <ModelVariables>\n");
    variable(
        &mut x,
        &[
            ("name", "time"),
            ("valueReference", "0"),
            ("description", "simulation time"),
            ("causality", "independent"),
            ("variability", "continuous"),
        ],
        "Real",
        &[("unit", "s")],
        false,
    );
    variable(
        &mut x,
        &[
            ("name", "k"),
            ("valueReference", "1"),
            ("description", "decay rate at 20 °C, 0 &lt; k for a decay"),
            ("causality", "parameter"),
            ("variability", "fixed"),
            ("initial", "exact"),
        ],
        "Real",
        &[("start", "1."), ("max", "1e+030"), ("unit", "1/s")],
        false,
    );
    variable(
        &mut x,
        &[
            ("name", "x0"),
            ("valueReference", "2"),
            ("description", "initial value of x"),
            ("causality", "parameter"),
            ("variability", "fixed"),
            ("initial", "exact"),
        ],
        "Real",
        &[("start", "1.")],
        false,
    );
    for name in ["x[1]", "a@b"] {
        alias(&mut x, name, &x_vr);
    }
    variable(
        &mut x,
        &[
            ("name", "steps"),
            ("valueReference", &steps_vr),
            ("description", "communication steps since initialization"),
            ("causality", "local"),
            ("variability", "discrete"),
            ("initial", "calculated"),
        ],
        "Integer",
        &[],
        false,
    );
    let _ = writeln!(
        x,
        "    <!-- {ALIASES} aliases of x, indices 7 to {} -->",
        VENDOR_X_INDEX - 1
    );
    for i in 0..ALIASES {
        alias(&mut x, &format!("alias_{i}"), &x_vr);
    }
    variable(
        &mut x,
        &[
            ("name", "x"),
            ("valueReference", &x_vr),
            ("description", "the decaying state"),
            ("causality", "output"),
            ("variability", "continuous"),
            ("initial", "calculated"),
        ],
        "Real",
        &[],
        true,
    );
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let index = VENDOR_X_INDEX.to_string();
    for list in ["Outputs", "InitialUnknowns"] {
        let _ = writeln!(x, "    <{list}>");
        tag(&mut x, 3, "Unknown", &[("index", &index)], End::Close);
        let _ = writeln!(x, "    </{list}>");
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    latin1(&x)
}

/// A local alias of `x`.
fn alias(x: &mut String, name: &str, vr: &str) {
    variable(
        x,
        &[
            ("name", name),
            ("valueReference", vr),
            ("description", "alias of x"),
            ("causality", "local"),
            ("variability", "continuous"),
        ],
        "Real",
        &[],
        false,
    );
}

/// ISO-8859-1 bytes of text written here (every character is below U+0100).
fn latin1(text: &str) -> Vec<u8> {
    text.chars()
        .map(|c| u8::try_from(u32::from(c)).unwrap_or(b'?'))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vendor_description_is_latin1_and_says_what_the_binary_does() {
        let bytes = vendor_model_description();
        assert!(
            std::str::from_utf8(&bytes).is_err(),
            "ISO-8859-1, not UTF-8"
        );
        assert_eq!(bytes.iter().filter(|&&b| b == 0xB0).count(), 2);
        let text: String = bytes.iter().map(|&b| char::from(b)).collect();
        assert!(text.starts_with("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n"));
        for raw in [
            "start=\"1.\"",
            "max=\"1e+030\"",
            "&lt;",
            "<!--",
            "\n      causality=\"independent\"",
        ] {
            assert!(text.contains(raw), "{raw}");
        }
        assert!(!text.contains("\" causality"), "one attribute per line");
        let doc = roxmltree::Document::parse(&text).unwrap();
        let root = doc.root_element();
        assert_eq!(root.attribute("guid"), Some(INFO.token().as_str()));
        let variables: Vec<_> = root
            .children()
            .find(|n| n.has_tag_name("ModelVariables"))
            .unwrap()
            .children()
            .filter(|n| n.has_tag_name("ScalarVariable"))
            .collect();
        assert_eq!(variables.len(), VENDOR_X_INDEX);
        let x = variables[VENDOR_X_INDEX - 1];
        assert_eq!(x.attribute("name"), Some("x"));
        assert_eq!(x.attribute("causality"), Some("output"));
        let typed = |kind: &str, vr: &str| {
            variables
                .iter()
                .filter(|v| v.attribute("valueReference") == Some(vr))
                .filter(|v| v.first_element_child().unwrap().has_tag_name(kind))
                .count()
        };
        assert_eq!(typed("Real", "3"), ALIASES + 3);
        assert_eq!((typed("Real", "1"), typed("Integer", "1")), (1, 1));
        assert_eq!(
            variables[1].attribute("description"),
            Some("decay rate at 20 °C, 0 < k for a decay")
        );
        let tool = x.descendants().find(|n| n.has_tag_name("Tool")).unwrap();
        assert_eq!(tool.attribute("name"), Some("Vendor"));
        let unknowns: Vec<_> = root
            .descendants()
            .filter(|n| n.has_tag_name("Unknown"))
            .map(|n| (n.parent().unwrap().tag_name().name(), n.attribute("index")))
            .collect();
        let index = VENDOR_X_INDEX.to_string();
        assert_eq!(
            unknowns,
            [
                ("Outputs", Some(index.as_str())),
                ("InitialUnknowns", Some(index.as_str()))
            ]
        );
    }
}
