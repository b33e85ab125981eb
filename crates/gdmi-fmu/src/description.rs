//! What gdmi needs of a `modelDescription.xml`, read by us (not by the `fmi` crate,
//! whose strict parser refuses some valid files): version, names, interfaces, default
//! experiment and the variables.

use crate::value::ValueKind;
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
    /// The kind of its values (`None` for a type element gdmi does not know).
    pub kind: Option<ValueKind>,
    /// FMI 3.0 array dimensions (empty for a scalar).
    pub dimensions: Vec<Dimension>,
    /// The state this variable is the derivative of: its value reference (FMI 3.0) or
    /// its 1-based index among the variables (FMI 2.0), as the file writes it.
    pub derivative: Option<u32>,
    /// The line of the file the variable is declared on, for messages.
    pub line: u32,
}

/// One dimension of an array variable: a fixed size, or the value reference of the
/// structural parameter that holds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dimension {
    Fixed(usize),
    Variable(u32),
}

impl VariableInfo {
    /// A real-valued variable of 64 bits.
    pub fn is_real(&self) -> bool {
        self.kind == Some(ValueKind::Float64)
    }

    /// A scalar number or Boolean: what specs can bind.
    pub fn is_numeric(&self) -> bool {
        self.kind.is_some_and(ValueKind::is_numeric)
    }

    /// `initial` as written, else the standard's default for its causality and
    /// variability (FMPy's table).
    pub fn initial(&self) -> Option<&str> {
        if let Some(i) = self.initial.as_deref() {
            return Some(i);
        }
        Some(match (self.variability.as_str(), self.causality.as_str()) {
            ("constant", "output" | "local") => "exact",
            ("fixed" | "tunable", "parameter" | "structuralParameter") => "exact",
            ("fixed" | "tunable", "calculatedParameter" | "local") => "calculated",
            ("discrete" | "continuous", "input") => "exact",
            ("discrete" | "continuous", "output" | "local") => "calculated",
            _ => return None,
        })
    }

    /// FMPy's `settable_in_instantiated`: a start value may be set before
    /// initialisation.
    pub fn settable_when_instantiated(&self) -> bool {
        self.causality == "input"
            || (self.variability != "constant"
                && matches!(self.initial(), Some("approx" | "exact")))
    }

    /// FMPy's `settable_in_initialization_mode`.
    pub fn settable_in_initialization(&self) -> bool {
        self.causality == "input"
            || (self.causality != "parameter" && self.variability == "tunable")
            || (self.variability != "constant" && self.initial() == Some("exact"))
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
    /// Co-simulation `canHandleVariableCommunicationStepSize`: a last, shorter step to
    /// the stop time (and steps to input events) are allowed.
    pub variable_step: bool,
    /// `canBeInstantiatedOnlyOncePerProcess` (of the co-simulation interface).
    pub once_per_process: bool,
    pub generation_date: Option<String>,
    /// `numberOfEventIndicators` (FMI 2.0), or the `EventIndicator`s of the model
    /// structure (FMI 3.0).
    pub event_indicators: usize,
    /// The derivatives the model structure lists, as variable indices, in its order:
    /// their count is the number of continuous states.
    pub derivatives: Vec<usize>,
    pub variables: Vec<VariableInfo>,
    /// Rules of the standard the file breaks that gdmi can live with; said as warnings.
    pub warnings: Vec<String>,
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

    /// The number of continuous states, as `fmpy info` counts them: the values of every
    /// derivative the model structure lists (an array derivative counts each element).
    pub fn continuous_states(&self) -> usize {
        self.derivatives
            .iter()
            .map(|&i| crate::simulate::width(self, &self.variables[i]).unwrap_or(1))
            .sum()
    }

    /// The index of the variable called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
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

/// A Windows-1252 byte: Latin-1 but for 0x80–0x9F, which hold punctuation and letters
/// (the five bytes the code page leaves undefined keep their Latin-1 meaning).
fn windows_1252(b: u8) -> char {
    const HIGH: [char; 32] = [
        '€', '\u{81}', '‚', 'ƒ', '„', '…', '†', '‡', 'ˆ', '‰', 'Š', '‹', 'Œ', '\u{8d}', 'Ž',
        '\u{8f}', '\u{90}', '‘', '’', '“', '”', '•', '–', '—', '˜', '™', 'š', '›', 'œ', '\u{9d}',
        'ž', 'Ÿ',
    ];
    match b {
        0x80..=0x9f => HIGH[usize::from(b - 0x80)],
        _ => char::from(b),
    }
}

/// The text of a model description file, as vendor tools write them: UTF-8 (with or
/// without a byte-order mark), or the bytes mapped one to one onto
/// characters when the declaration names ISO-8859-1 (Latin-1) or Windows-1252.
pub fn decode(bytes: &[u8]) -> Result<String, DescriptionError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(200)]).to_lowercase();
    let declared = head
        .strip_prefix("<?xml")
        .and_then(|h| h.split("?>").next())
        .and_then(|decl| decl.split("encoding").nth(1))
        .map(|rest| {
            rest.trim_start_matches([' ', '='])
                .trim_start_matches(['"', '\''])
                .split(['"', '\''])
                .next()
                .unwrap_or_default()
                .trim()
                .to_string()
        });
    match declared.as_deref() {
        Some("iso-8859-1" | "latin1" | "latin-1" | "iso_8859-1") => {
            Ok(bytes.iter().map(|&b| char::from(b)).collect())
        }
        Some("windows-1252" | "cp1252") => Ok(bytes.iter().map(|&b| windows_1252(b)).collect()),
        Some(e) if !e.is_empty() && e != "utf-8" && e != "utf8" && e != "us-ascii" => {
            Err(DescriptionError(format!(
                "the file is declared in encoding `{e}`; gdmi reads UTF-8, ISO-8859-1 and Windows-1252"
            )))
        }
        _ => String::from_utf8(bytes.to_vec()).map_err(|e| {
            DescriptionError(format!(
                "the file is not valid UTF-8 (at byte {}) and its declaration names no other encoding",
                e.utf8_error().valid_up_to()
            ))
        }),
    }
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

/// The least model description the `fmi` crate needs to instantiate an FMU: version,
/// name, GUID or token, and the co-simulation model identifier. Given to the crate when
/// it refuses a vendor's file even with [`reduced_for_fmi_crate`]'s cuts: gdmi reads
/// everything else itself and calls the crate only by value reference.
pub fn minimal_for_fmi_crate(d: &Description) -> String {
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
            .replace('"', "&quot;")
    };
    let id = esc(d.co_simulation.as_deref().unwrap_or_default());
    match d.fmi_version {
        FmiVersion::V2 => format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{}\">\n  <CoSimulation modelIdentifier=\"{id}\"/>\n  <ModelVariables/>\n  <ModelStructure/>\n</fmiModelDescription>\n",
            esc(&d.model_name),
            esc(&d.token)
        ),
        FmiVersion::V3 => format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"{}\" modelName=\"{}\" instantiationToken=\"{}\">\n  <CoSimulation modelIdentifier=\"{id}\"/>\n  <ModelVariables/>\n  <ModelStructure/>\n</fmiModelDescription>\n",
            esc(&d.fmi_version_text),
            esc(&d.model_name),
            esc(&d.token)
        ),
    }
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
    fn latin_1_and_windows_1252_files_are_decoded_by_their_declaration() {
        let file = |enc: &str, byte: u8| {
            let mut b = format!("<?xml version=\"1.0\" encoding=\"{enc}\"?>\n<a d=\"").into_bytes();
            b.push(byte);
            b.extend_from_slice(b"\"/>");
            b
        };
        assert!(decode(&file("ISO-8859-1", 0xb0))
            .unwrap()
            .contains("d=\"°\""));
        assert!(decode(&file("windows-1252", 0x80))
            .unwrap()
            .contains("d=\"€\""));
        assert!(decode(&file("windows-1252", 0xe9))
            .unwrap()
            .contains("d=\"é\""));
        assert!(decode(&file("UTF-8", 0xb0)).is_err(), "not UTF-8");
        assert!(decode(&file("Shift_JIS", b'x'))
            .unwrap_err()
            .0
            .contains("`shift_jis`"));
        assert_eq!(decode(b"\xEF\xBB\xBF<a/>").unwrap(), "<a/>", "a BOM");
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
