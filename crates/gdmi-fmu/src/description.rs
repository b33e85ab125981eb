//! What gdmi needs of a `modelDescription.xml`, read by us (not by the `fmi` crate,
//! whose strict parser refuses some valid files): version, names, interfaces, default
//! experiment and the variables.

use std::fmt;

/// The FMI major version of an FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

impl fmt::Display for FmiVersion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        })
    }
}

/// The default experiment; each field only when the file gives it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub tolerance: Option<f64>,
}

/// One model variable.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableInfo {
    pub name: String,
    pub value_reference: u32,
    /// `parameter`, `calculatedParameter`, `input`, `output`, `local`, `independent`,
    /// `structuralParameter` (the standard's words).
    pub causality: String,
    /// `constant`, `fixed`, `tunable`, `discrete`, `continuous`.
    pub variability: String,
    pub initial: Option<String>,
    /// `Real`, `Integer`, ... (FMI 2.0) or `Float64`, `Int32`, ... (FMI 3.0).
    pub type_name: String,
    pub start: Option<String>,
    /// Declared bounds of a numeric variable.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<String>,
    pub description: Option<String>,
}

impl VariableInfo {
    /// A real-valued variable of 64 bits: what gdmi can bind.
    pub fn is_real(&self) -> bool {
        self.type_name == "Real" || self.type_name == "Float64"
    }

    /// The declared `[min, max]`, open ends infinite.
    pub fn bounds(&self) -> (f64, f64) {
        (
            self.min.unwrap_or(f64::NEG_INFINITY),
            self.max.unwrap_or(f64::INFINITY),
        )
    }
}

/// A model description, as far as gdmi reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    pub fmi_version: FmiVersion,
    /// The `fmiVersion` attribute as written (`2.0`, `3.0`, `3.0.1`, ...).
    pub fmi_version_text: String,
    pub model_name: String,
    pub description: Option<String>,
    pub generation_tool: Option<String>,
    /// The GUID (FMI 2.0) or the instantiation token (FMI 3.0).
    pub token: String,
    /// Model identifiers by interface, when offered.
    pub co_simulation: Option<String>,
    pub model_exchange: Option<String>,
    pub scheduled_execution: Option<String>,
    pub default_experiment: DefaultExperiment,
    /// FMI 3.0 co-simulation `fixedInternalStepSize`: the FMU's own step, when declared.
    pub fixed_internal_step: Option<f64>,
    pub variables: Vec<VariableInfo>,
}

/// Why a model description could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("modelDescription.xml: {0}")]
pub struct DescriptionError(pub String);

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
        let doc = roxmltree::Document::parse(xml).map_err(|e| DescriptionError(e.to_string()))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(DescriptionError(format!(
                "the root element is <{}>, expected <fmiModelDescription>",
                root.tag_name().name()
            )));
        }
        let version_text = root.attribute("fmiVersion").unwrap_or_default().to_string();
        let fmi_version = if version_text == "2.0" {
            FmiVersion::V2
        } else if version_text.starts_with("3.") {
            FmiVersion::V3
        } else {
            return Err(DescriptionError(format!(
                "FMI version `{version_text}` is not supported (2.0 and 3.0 are)"
            )));
        };
        let attr = |n: &str| root.attribute(n).map(str::to_string);
        let child = |name: &str| root.children().find(|c| c.has_tag_name(name));
        let identifier = |name: &str| {
            child(name).map(|c| {
                c.attribute("modelIdentifier")
                    .unwrap_or_default()
                    .to_string()
            })
        };
        let number =
            |node: Option<roxmltree::Node>, a: &str| -> Result<Option<f64>, DescriptionError> {
                match node.and_then(|n| n.attribute(a)) {
                    None => Ok(None),
                    Some(t) => t
                        .trim()
                        .parse::<f64>()
                        .map(Some)
                        .map_err(|_| DescriptionError(format!("{a}=\"{t}\" is not a number"))),
                }
            };
        let fixed_internal_step = number(child("CoSimulation"), "fixedInternalStepSize")?;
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
                FmiVersion::V2 => fmi2_variables(mv)?,
                FmiVersion::V3 => fmi3_variables(mv)?,
            },
        };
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
            token,
            co_simulation: identifier("CoSimulation"),
            model_exchange: identifier("ModelExchange"),
            scheduled_execution: identifier("ScheduledExecution"),
            default_experiment,
            fixed_internal_step,
            variables,
        })
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&VariableInfo> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The names closest to `name` (by edit distance), at most `n`, for "did you mean".
    pub fn closest_names(&self, name: &str, n: usize) -> Vec<&str> {
        let mut scored: Vec<(usize, &str)> = self
            .variables
            .iter()
            .map(|v| {
                (
                    edit_distance(&name.to_lowercase(), &v.name.to_lowercase()),
                    v.name.as_str(),
                )
            })
            .collect();
        scored.sort();
        scored.into_iter().take(n).map(|(_, s)| s).collect()
    }

    /// The interfaces offered, in the standard's words.
    pub fn interfaces(&self) -> Vec<&'static str> {
        let mut v = vec![];
        if self.co_simulation.is_some() {
            v.push("CoSimulation");
        }
        if self.model_exchange.is_some() {
            v.push("ModelExchange");
        }
        if self.scheduled_execution.is_some() {
            v.push("ScheduledExecution");
        }
        v
    }
}

fn value_reference(node: roxmltree::Node, name: &str) -> Result<u32, DescriptionError> {
    node.attribute("valueReference")
        .and_then(|t| t.trim().parse().ok())
        .ok_or_else(|| DescriptionError(format!("variable `{name}` has no valid valueReference")))
}

fn bound(node: roxmltree::Node, attribute: &str) -> Option<f64> {
    node.attribute(attribute)
        .and_then(|t| t.trim().parse().ok())
}

/// One variable: `var` carries name, reference, causality, variability, initial and
/// description; `ty` the start, bounds and unit (FMI 2.0 splits them over the
/// `ScalarVariable` and its type element, FMI 3.0 has one element for both).
fn variable_info(
    var: roxmltree::Node,
    ty: roxmltree::Node,
    default_variability: &str,
) -> Result<VariableInfo, DescriptionError> {
    let name = var.attribute("name").unwrap_or_default().to_string();
    let text = |n: roxmltree::Node, a: &str| n.attribute(a).map(str::to_string);
    Ok(VariableInfo {
        value_reference: value_reference(var, &name)?,
        causality: var.attribute("causality").unwrap_or("local").to_string(),
        variability: var
            .attribute("variability")
            .unwrap_or(default_variability)
            .to_string(),
        initial: text(var, "initial"),
        type_name: ty.tag_name().name().to_string(),
        start: text(ty, "start"),
        min: bound(ty, "min"),
        max: bound(ty, "max"),
        unit: text(ty, "unit"),
        description: text(var, "description"),
        name,
    })
}

fn fmi2_variables(mv: roxmltree::Node) -> Result<Vec<VariableInfo>, DescriptionError> {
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
            variable_info(sv, ty, "continuous")
        })
        .collect()
}

fn fmi3_variables(mv: roxmltree::Node) -> Result<Vec<VariableInfo>, DescriptionError> {
    mv.children()
        .filter(|c| c.is_element() && FMI3_TYPES.contains(&c.tag_name().name()))
        .map(|v| {
            let float = v.tag_name().name().starts_with("Float");
            variable_info(v, v, if float { "continuous" } else { "discrete" })
        })
        .collect()
}

/// Levenshtein distance, for suggestions.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// What the `fmi` crate 0.8 refuses in valid files, cut out. Its strict parser rejects
/// FMI 2.0 per-variable `<Annotations>` (AMESim writes them) and, in FMI 3.0, the
/// `unit`, `displayUnit`, `quantity`, `relativeQuantity`, `unbounded` and `nominal`
/// attributes of float variables. The crate needs none of them (gdmi reads them itself).
pub fn reduced_for_fmi_crate(xml: &str, version: FmiVersion) -> String {
    const FLOAT_ATTRIBUTES: [&str; 6] = [
        "unit",
        "displayUnit",
        "quantity",
        "relativeQuantity",
        "unbounded",
        "nominal",
    ];
    let Ok(doc) = roxmltree::Document::parse(xml) else {
        return xml.to_string();
    };
    let mut cuts: Vec<std::ops::Range<usize>> = vec![];
    for n in doc.descendants() {
        match version {
            FmiVersion::V2 => {
                if n.has_tag_name("Annotations")
                    && n.parent_element()
                        .is_some_and(|p| p.has_tag_name("ScalarVariable"))
                {
                    cuts.push(n.range());
                }
            }
            FmiVersion::V3 => {
                let in_variables = n
                    .parent_element()
                    .is_some_and(|p| p.has_tag_name("ModelVariables"));
                if in_variables && (n.has_tag_name("Float64") || n.has_tag_name("Float32")) {
                    cuts.extend(
                        n.attributes()
                            .filter(|a| FLOAT_ATTRIBUTES.contains(&a.name()))
                            .map(|a| a.range()),
                    );
                }
            }
        }
    }
    cuts.sort_by_key(|r| r.start);
    let mut out = String::with_capacity(xml.len());
    let mut at = 0;
    for r in cuts {
        if r.start >= at {
            out.push_str(&xml[at..r.start]);
            at = r.end;
        }
    }
    out.push_str(&xml[at..]);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const FMI2: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="tank" guid="{abc}" generationTool="AMESim">
  <CoSimulation modelIdentifier="tank_cs"/>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="q_in" valueReference="3" causality="input">
      <Real start="1.5" unit="l/s"/>
      <Annotations><Tool name="AMESim"><Data x="1"/></Tool></Annotations>
    </ScalarVariable>
    <ScalarVariable name="level" valueReference="4" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="5" causality="parameter" variability="fixed">
      <Integer start="2"/>
    </ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn reads_an_fmi2_description_with_variable_annotations() {
        let d = Description::parse(FMI2).unwrap();
        assert_eq!(d.fmi_version, FmiVersion::V2);
        assert_eq!(d.model_name, "tank");
        assert_eq!(d.token, "{abc}");
        assert_eq!(d.co_simulation.as_deref(), Some("tank_cs"));
        assert_eq!(d.interfaces(), vec!["CoSimulation"]);
        assert_eq!(d.default_experiment.stop, Some(10.0));
        assert_eq!(d.default_experiment.tolerance, None);
        let q = d.variable("q_in").unwrap();
        assert_eq!((q.value_reference, q.causality.as_str()), (3, "input"));
        assert_eq!(
            (q.variability.as_str(), q.start.as_deref()),
            ("continuous", Some("1.5"))
        );
        assert_eq!(q.unit.as_deref(), Some("l/s"));
        assert_eq!((q.min, q.max), (None, None));
        assert!(q.is_real());
        assert!(!d.variable("mode").unwrap().is_real());
        assert_eq!(d.closest_names("levle", 1), vec!["level"]);
    }

    #[test]
    fn cuts_what_the_fmi_crate_refuses_and_nothing_else() {
        use fmi::schema::traits::FmiModelDescription as _;
        assert!(FMI2
            .parse::<fmi::fmi2::schema::Fmi2ModelDescription>()
            .is_err());
        let cut = reduced_for_fmi_crate(FMI2, FmiVersion::V2);
        assert!(!cut.contains("<Annotations>"));
        assert!(cut.contains("<Real start=\"1.5\" unit=\"l/s\"/>"));
        assert_eq!(
            Description::parse(&cut).unwrap(),
            Description::parse(FMI2).unwrap()
        );
        assert!(
            cut.parse::<fmi::fmi2::schema::Fmi2ModelDescription>()
                .is_ok(),
            "{cut}"
        );
        let fmi3 = r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
  <CoSimulation modelIdentifier="m"/>
  <UnitDefinitions><Unit name="V"/></UnitDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" causality="input" start="1" unit="V" nominal="2"/>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;
        assert!(fmi::fmi3::schema::Fmi3ModelDescription::deserialize(fmi3).is_err());
        let cut = reduced_for_fmi_crate(fmi3, FmiVersion::V3);
        assert!(cut.contains("<Unit name=\"V\"/>"), "unit definitions stay");
        assert!(!cut.contains("unit=") && !cut.contains("nominal="), "{cut}");
        assert!(
            fmi::fmi3::schema::Fmi3ModelDescription::deserialize(&cut).is_ok(),
            "{cut}"
        );
        assert_eq!(
            Description::parse(fmi3)
                .unwrap()
                .variable("u")
                .unwrap()
                .unit
                .as_deref(),
            Some("V")
        );
    }

    #[test]
    fn reads_fmi3_defaults_and_refuses_other_versions() {
        let x = r#"<fmiModelDescription fmiVersion="3.0" modelName="m" instantiationToken="t">
  <ScheduledExecution modelIdentifier="m" fixedInternalStepSize="9"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
    <Int32 name="n" valueReference="1" causality="parameter" variability="fixed" start="3"/>
    <Float64 name="x" valueReference="2"/>
  </ModelVariables></fmiModelDescription>"#;
        let d = Description::parse(x).unwrap();
        assert_eq!(d.fmi_version, FmiVersion::V3);
        assert_eq!(d.token, "t");
        assert!(d.co_simulation.is_none());
        assert_eq!(d.interfaces(), vec!["ScheduledExecution"]);
        assert_eq!(d.fixed_internal_step, None, "only co-simulation's counts");
        assert_eq!(d.variable("x").unwrap().causality, "local");
        assert_eq!(d.variable("x").unwrap().variability, "continuous");
        assert_eq!(d.variable("n").unwrap().type_name, "Int32");
        let e = Description::parse(&x.replace("3.0", "1.0")).unwrap_err();
        assert!(e.0.contains("not supported"), "{e}");
        assert!(Description::parse("<a/>").is_err());
        assert!(Description::parse("<fmiModelDescription").is_err());
    }
}
