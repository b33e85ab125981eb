//! Reading a `modelDescription.xml`: the root's attributes, the variables of either
//! version, the model structure, and the rules a vendor file may break.

use super::{
    DefaultExperiment, Description, DescriptionError, Dimension, FmiVersion, VariableInfo,
};
use crate::value::ValueKind;

const FMI3_TYPES: [&str; 15] = [
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Enumeration",
    "Clock",
];

impl Description {
    /// Reads a model description from its XML text.
    pub fn parse(xml: &str) -> Result<Self, DescriptionError> {
        let opts = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        };
        let doc = roxmltree::Document::parse_with_options(xml, opts)
            .map_err(|e| DescriptionError(e.to_string()))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(DescriptionError(format!(
                "the root element is <{}>, expected <fmiModelDescription>",
                root.tag_name().name()
            )));
        }
        let version_text = root
            .attribute("fmiVersion")
            .unwrap_or_default()
            .trim()
            .to_string();
        let fmi_version = if version_text == "2.0" {
            FmiVersion::V2
        } else if version_text.starts_with("3.") {
            FmiVersion::V3
        } else {
            return Err(DescriptionError(format!(
                "FMI version `{version_text}` is not supported (2.0 and 3.0 are)"
            )));
        };
        let mut warnings = vec![];
        let attr = |n: &str| root.attribute(n).map(str::to_string);
        let child = |name: &str| root.children().find(|c| c.has_tag_name(name));
        let identifier = |name: &str| {
            child(name).map(|c| {
                c.attribute("modelIdentifier")
                    .unwrap_or_default()
                    .trim()
                    .to_string()
            })
        };
        let number =
            |node: Option<roxmltree::Node>, a: &str| -> Result<Option<f64>, DescriptionError> {
                match node.and_then(|n| n.attribute(a)) {
                    None => Ok(None),
                    Some(t) => parse_real(t)
                        .map(Some)
                        .ok_or_else(|| DescriptionError(format!("{a}=\"{t}\" is not a number"))),
                }
            };
        let flag = |node: Option<roxmltree::Node>, a: &str| {
            node.and_then(|n| n.attribute(a))
                .is_some_and(|t| t.trim() == "true" || t.trim() == "1")
        };
        let cs = child("CoSimulation");
        let fixed_internal_step = number(cs, "fixedInternalStepSize")?;
        let de = child("DefaultExperiment");
        let default_experiment = DefaultExperiment {
            start: number(de, "startTime")?,
            stop: number(de, "stopTime")?,
            step: number(de, "stepSize")?,
            tolerance: number(de, "tolerance")?,
        };
        let variables = match child("ModelVariables") {
            None => vec![],
            Some(mv) => match fmi_version {
                FmiVersion::V2 => fmi2_variables(mv, &mut warnings)?,
                FmiVersion::V3 => fmi3_variables(mv)?,
            },
        };
        let structure = child("ModelStructure");
        let (derivatives, event_indicators) = match fmi_version {
            FmiVersion::V2 => {
                let indices = structure
                    .and_then(|s| s.children().find(|c| c.has_tag_name("Derivatives")))
                    .map(|d| {
                        d.children()
                            .filter(|c| c.has_tag_name("Unknown"))
                            .filter_map(|u| u.attribute("index")?.trim().parse::<usize>().ok())
                            .filter_map(|i| i.checked_sub(1))
                            .collect::<Vec<_>>()
                    })
                    .unwrap_or_default();
                let n = root
                    .attribute("numberOfEventIndicators")
                    .and_then(|t| t.trim().parse().ok())
                    .unwrap_or(0);
                (indices, n)
            }
            FmiVersion::V3 => {
                let refs = |tag: &str| -> Vec<u32> {
                    structure
                        .map(|s| {
                            s.children()
                                .filter(|c| c.has_tag_name(tag))
                                .filter_map(|c| c.attribute("valueReference")?.trim().parse().ok())
                                .collect()
                        })
                        .unwrap_or_default()
                };
                let indices = refs("ContinuousStateDerivative")
                    .into_iter()
                    .filter_map(|vr| variables.iter().position(|v| v.value_reference == vr))
                    .collect();
                (indices, refs("EventIndicator").len())
            }
        };
        for &i in &derivatives {
            if i >= variables.len() {
                warnings.push(format!(
                    "the model structure lists a derivative at index {} of {} variables; it is ignored",
                    i + 1,
                    variables.len()
                ));
            }
        }
        let derivatives = derivatives
            .into_iter()
            .filter(|&i| i < variables.len())
            .collect();
        check_semantics(fmi_version, &variables, &mut warnings);
        let token = match fmi_version {
            FmiVersion::V2 => attr("guid"),
            FmiVersion::V3 => attr("instantiationToken"),
        }
        .unwrap_or_default();
        Ok(Description {
            fmi_version,
            fmi_version_text: version_text,
            model_name: attr("modelName").unwrap_or_default(),
            description: attr("description"),
            generation_tool: attr("generationTool"),
            generation_date: attr("generationDateAndTime"),
            token,
            co_simulation: identifier("CoSimulation"),
            model_exchange: identifier("ModelExchange"),
            scheduled_execution: identifier("ScheduledExecution"),
            default_experiment,
            fixed_internal_step,
            variable_step: flag(cs, "canHandleVariableCommunicationStepSize"),
            once_per_process: flag(cs, "canBeInstantiatedOnlyOncePerProcess"),
            event_indicators,
            derivatives,
            variables,
            warnings,
        })
    }
}

/// A real as vendors write it: `1.`, `1e+030`, ` 2 `, `INF`; Rust's parser takes all but
/// the spellings of infinity C libraries print.
fn parse_real(t: &str) -> Option<f64> {
    let t = t.trim();
    t.parse::<f64>()
        .ok()
        .or_else(|| match t.to_ascii_lowercase().as_str() {
            "1.#inf" | "inf" | "+inf" => Some(f64::INFINITY),
            "-1.#inf" | "-inf" => Some(f64::NEG_INFINITY),
            _ => None,
        })
}

fn value_reference(node: roxmltree::Node, name: &str) -> Result<u32, DescriptionError> {
    node.attribute("valueReference")
        .and_then(|t| t.trim().parse().ok())
        .ok_or_else(|| DescriptionError(format!("variable `{name}` has no valid valueReference")))
}

fn bound(node: roxmltree::Node, attribute: &str) -> Option<f64> {
    node.attribute(attribute).and_then(parse_real)
}

/// One variable: `var` carries name, reference, causality, variability, initial and
/// description; `ty` the start, bounds and unit (FMI 2.0 splits them over the
/// `ScalarVariable` and its type element, FMI 3.0 has one element for both).
fn variable_info(
    var: roxmltree::Node,
    ty: roxmltree::Node,
    default_variability: &str,
    fmi2: bool,
) -> Result<VariableInfo, DescriptionError> {
    let name = var.attribute("name").unwrap_or_default().to_string();
    let text = |n: roxmltree::Node, a: &str| n.attribute(a).map(|t| t.trim().to_string());
    let dimensions = var
        .children()
        .filter(|c| c.has_tag_name("Dimension"))
        .map(|d| {
            if let Some(n) = d.attribute("start").and_then(|t| t.trim().parse().ok()) {
                Ok(Dimension::Fixed(n))
            } else if let Some(vr) = d
                .attribute("valueReference")
                .and_then(|t| t.trim().parse().ok())
            {
                Ok(Dimension::Variable(vr))
            } else {
                Err(DescriptionError(format!(
                    "variable `{name}` has a <Dimension> with neither start nor valueReference"
                )))
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(VariableInfo {
        value_reference: value_reference(var, &name)?,
        causality: text(var, "causality").unwrap_or_else(|| "local".into()),
        variability: text(var, "variability").unwrap_or_else(|| default_variability.into()),
        initial: text(var, "initial"),
        type_name: ty.tag_name().name().to_string(),
        kind: ValueKind::from_element(ty.tag_name().name(), fmi2),
        start: ty.attribute("start").map(str::to_string),
        min: bound(ty, "min"),
        max: bound(ty, "max"),
        unit: text(ty, "unit"),
        description: var.attribute("description").map(str::to_string),
        derivative: ty
            .attribute("derivative")
            .and_then(|t| t.trim().parse().ok()),
        dimensions,
        line: var.document().text_pos_at(var.range().start).row,
        name,
    })
}

fn fmi2_variables(
    mv: roxmltree::Node,
    warnings: &mut Vec<String>,
) -> Result<Vec<VariableInfo>, DescriptionError> {
    mv.children()
        .filter(|c| c.has_tag_name("ScalarVariable"))
        .map(|sv| {
            let ty = sv
                .children()
                .find(|c| {
                    c.is_element()
                        && ["Real", "Integer", "Boolean", "String", "Enumeration"]
                            .contains(&c.tag_name().name())
                })
                .ok_or_else(|| {
                    DescriptionError(format!(
                        "variable `{}` has no type element",
                        sv.attribute("name").unwrap_or_default()
                    ))
                })?;
            // FMI 2.0: Real variables are continuous by default, the others discrete.
            let default = if ty.has_tag_name("Real") {
                "continuous"
            } else {
                "discrete"
            };
            let v = variable_info(sv, ty, default, true)?;
            if v.causality == "independent" && v.start.is_some() {
                warnings.push(format!(
                    "line {}: the independent variable `{}` has a start value, which the standard forbids; it is ignored",
                    v.line, v.name
                ));
            }
            Ok(v)
        })
        .collect()
}

/// FMI 3.0 variables, then the `<Alias>`es of each (as FMPy lists them: after all the
/// variables, each a copy of its variable under its own name and description).
fn fmi3_variables(mv: roxmltree::Node) -> Result<Vec<VariableInfo>, DescriptionError> {
    let nodes: Vec<roxmltree::Node> = mv
        .children()
        .filter(|c| c.is_element() && FMI3_TYPES.contains(&c.tag_name().name()))
        .collect();
    let mut variables = nodes
        .iter()
        .map(|&v| {
            let float = v.tag_name().name().starts_with("Float");
            variable_info(v, v, if float { "continuous" } else { "discrete" }, false)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut aliases = vec![];
    for (node, v) in nodes.iter().zip(&variables) {
        for a in node.children().filter(|c| c.has_tag_name("Alias")) {
            let mut alias = v.clone();
            alias.name = a.attribute("name").unwrap_or_default().to_string();
            if let Some(d) = a.attribute("description") {
                alias.description = Some(d.to_string());
            }
            alias.line = a.document().text_pos_at(a.range().start).row;
            aliases.push(alias);
        }
    }
    variables.extend(aliases);
    Ok(variables)
}

/// Rules of the standard a vendor file may break without harm to gdmi: each becomes a
/// warning, and gdmi goes on.
fn check_semantics(version: FmiVersion, variables: &[VariableInfo], warnings: &mut Vec<String>) {
    let mut seen = std::collections::HashMap::new();
    for v in variables {
        if let Some(first) = seen.insert(v.name.as_str(), v.line) {
            warnings.push(format!(
                "line {}: a second variable is called `{}` (the first is on line {first}); gdmi uses the first",
                v.line, v.name
            ));
        }
        if v.causality == "input" && v.start.is_none() && version == FmiVersion::V2 {
            warnings.push(format!(
                "line {}: input `{}` has no start value, which FMI 2.0 requires",
                v.line, v.name
            ));
        }
        if v.kind.is_none() {
            warnings.push(format!(
                "line {}: variable `{}` has type element <{}>, which FMI {version} does not define; gdmi cannot read it",
                v.line, v.name, v.type_name
            ));
        }
    }
    // The same value reference on variables of one type is an alias: legal; of
    // variables whose types differ, FMI 3.0 forbids it (FMI 2.0 allows it).
    if version == FmiVersion::V3 {
        let mut by_vr: std::collections::HashMap<u32, &VariableInfo> = Default::default();
        for v in variables {
            if let Some(other) = by_vr.insert(v.value_reference, v) {
                if other.type_name != v.type_name {
                    warnings.push(format!(
                        "line {}: `{}` ({}) shares value reference {} with `{}` ({}), which FMI 3.0 forbids",
                        v.line, v.name, v.type_name, v.value_reference, other.name, other.type_name
                    ));
                }
            }
        }
    }
}
