//! Model descriptions the `fmi` crate accepts, made from files it refuses.

use super::{Description, FmiVersion};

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
