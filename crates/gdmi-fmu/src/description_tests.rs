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
