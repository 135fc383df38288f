//! The model description's XML, structure, GUID and package, on a small
//! description with every kind of variable.

use modeldesc::package::{FmiVersion, Platform, fmu_bytes, fmu_bytes_of};
use modeldesc::{Causality, DefaultExperiment, ModelDescription, Variable as V};

const MODES: &[(&str, &str)] = &[("slow", "the slow one"), ("fast", "the fast one")];

fn description() -> ModelDescription {
    ModelDescription {
        model_identifier: "Probe",
        description: "a probe <with> & \"specials\"",
        version: "1.0",
        variables: vec![
            V::input((0, "u"), 0.0, "1", "input"),
            V::output((1, "p"), "Pa", "pressure")
                .display("MPa")
                .feeds_through(&[("u", modeldesc::DependencyKind::Fixed)]),
            V::parameter((2, "k"), 1.2272e-2, "m2", "area").positive(),
            V::parameter((3, "m"), 6.0e4, "kg", "mass")
                .positive()
                .tunable(),
            V::enumeration((4, "mode"), "Mode", MODES, 2, "mode"),
            V::boolean((5, "hit"), Causality::Output, None, "hit"),
            V::integer((6, "n"), Causality::Output, None, "count"),
        ],
        log_categories: &[("logAll", "everything")],
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            tolerance: 1e-6,
            step_size: 1e-3,
        },
        documentation: "<p>doc</p>",
    }
}

#[test]
fn structure_is_derived_from_the_variables() {
    let md = description();
    assert!(md.problems().is_empty(), "{:?}", md.problems());
    assert_eq!(md.outputs(), vec![2, 6, 7]);
    assert_eq!(md.initial_unknowns(), vec![2, 6, 7]);
    let units: Vec<_> = md.units().iter().map(|u| u.name).collect();
    assert_eq!(units, ["m2", "Pa", "kg"]);
}

#[test]
fn xml_has_the_schema_order_and_no_empty_attributes() {
    let xml = description().to_xml();
    assert!(xml.starts_with(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\""
    ));
    let order = [
        "<CoSimulation",
        "<UnitDefinitions",
        "<TypeDefinitions",
        "<LogCategories",
        "<DefaultExperiment",
        "<ModelVariables",
        "<ModelStructure",
    ];
    let at: Vec<_> = order
        .iter()
        .map(|e| xml.find(e).unwrap_or_else(|| panic!("{e} missing")))
        .collect();
    assert!(at.windows(2).all(|w| w[0] < w[1]), "{at:?}");
    // The one empty attribute with a meaning: an output that depends on no input.
    let nonempty = xml.replace(" dependencies=\"\"", "");
    assert!(
        !nonempty.contains("=\"\""),
        "an empty attribute was written"
    );
    assert!(xml.contains("description=\"a probe &lt;with&gt; &amp; &quot;specials&quot;\""));
    assert!(xml.contains("<Real unit=\"m2\" start=\"0.012272\" min=\"0\"/>"));
    assert!(xml.contains("<Enumeration declaredType=\"Mode\" start=\"2\" min=\"1\" max=\"2\"/>"));
    assert!(xml.contains("<Item name=\"fast\" value=\"2\" description=\"the fast one\"/>"));
    assert!(xml.contains("variability=\"tunable\""));
    assert!(xml.contains("<DisplayUnit name=\"MPa\" factor=\"1e-6\"/>"));
    // Outputs with their exact dependencies on the inputs; initial unknowns
    // without (they depend on inputs and parameters: every known).
    assert!(xml.contains(
        "<Outputs>\n      <Unknown index=\"2\" dependencies=\"1\" dependenciesKind=\"fixed\"/>\n      \
         <Unknown index=\"6\" dependencies=\"\"/>"
    ));
    assert!(xml.contains("<InitialUnknowns>\n      <Unknown index=\"2\"/>"));
}

#[test]
fn guid_is_a_hash_of_the_content() {
    let a = description();
    let mut b = description();
    assert_eq!(a.guid(), b.guid());
    assert!(a.to_xml().contains(&format!("guid=\"{}\"", a.guid())));
    b.variables[2].start = Some(1.0);
    assert_ne!(a.guid(), b.guid());
}

#[test]
fn problems_are_found() {
    let mut md = description();
    md.variables.push(V::output((1, "p"), "furlong", "bad"));
    let p = md.problems().join("\n");
    assert!(p.contains("duplicate variable name p"), "{p}");
    assert!(p.contains("share value reference 1"), "{p}");
    assert!(p.contains("unit furlong is not defined"), "{p}");
    let mut md = description();
    md.variables[1].feedthrough = &[("k", modeldesc::DependencyKind::Dependent)];
    md.variables[2].feedthrough = &[("u", modeldesc::DependencyKind::Dependent)];
    let p = md.problems().join("\n");
    assert!(
        p.contains("p: feeds through from k, which is no input"),
        "{p}"
    );
    assert!(p.contains("k: only an output can feed through"), "{p}");
}

#[test]
fn the_package_is_reproducible_and_complete() {
    let md = description();
    let binaries: [(Platform, &[u8]); 2] = [
        (Platform::Win64, b"MZ binary"),
        (Platform::Linux64, b"\x7fELF binary"),
    ];
    let a = fmu_bytes(&md, &binaries).unwrap();
    let b = fmu_bytes(&md, &binaries).unwrap();
    assert_eq!(a, b, "same input, same bytes");
    let text = String::from_utf8_lossy(&a);
    for name in [
        "modelDescription.xml",
        "binaries/linux64/Probe.so",
        "binaries/win64/Probe.dll",
        "documentation/index.html",
    ] {
        assert!(text.contains(name), "{name} missing");
    }
    let other: [(Platform, &[u8]); 1] = [(Platform::Linux64, b"\x7fELF other")];
    assert_ne!(a, fmu_bytes(&md, &other).unwrap());
    let page = modeldesc::html::documentation(&md, &[Platform::Linux64, Platform::Win64]);
    assert!(page.contains("binaries for linux64, win64"), "{page}");
}

#[test]
fn the_fmi3_package_has_the_fmi3_description_and_platform_tuples() {
    let md = description();
    let binaries: [(Platform, &[u8]); 3] = [
        (Platform::Linux64, b"\x7fELF binary"),
        (Platform::Win64, b"MZ binary"),
        (Platform::Aarch64Linux, b"\x7fELF arm binary"),
    ];
    // FMI 2.0 has no folder for aarch64-linux: its FMU leaves that binary out.
    let fmu2 = fmu_bytes_of(FmiVersion::Fmi2, &md, &binaries).unwrap();
    assert_eq!(fmu2, fmu_bytes(&md, &binaries[..2]).unwrap());
    let fmu = fmu_bytes_of(FmiVersion::Fmi3, &md, &binaries).unwrap();
    assert_eq!(fmu, fmu_bytes_of(FmiVersion::Fmi3, &md, &binaries).unwrap());
    let text = String::from_utf8_lossy(&fmu);
    for name in [
        "binaries/x86_64-linux/Probe.so",
        "binaries/x86_64-windows/Probe.dll",
        "binaries/aarch64-linux/Probe.so",
    ] {
        assert!(text.contains(name), "{name} missing");
    }
    assert!(!text.contains("binaries/linux64") && !text.contains("binaries/win64"));
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(fmu)).unwrap();
    let mut xml = String::new();
    std::io::Read::read_to_string(&mut zip.by_name("modelDescription.xml").unwrap(), &mut xml)
        .unwrap();
    assert_eq!(xml, md.to_xml3());
    let mut page = String::new();
    std::io::Read::read_to_string(
        &mut zip.by_name("documentation/index.html").unwrap(),
        &mut page,
    )
    .unwrap();
    assert!(
        page.contains(
            "FMI 3.0 co-simulation, binaries for x86_64-linux, x86_64-windows, aarch64-linux"
        ),
        "{page}"
    );
}

#[test]
fn the_fmi3_description_says_the_same_in_fmi3_terms() {
    let md = description();
    let xml = md.to_xml3();
    for part in [
        r#"fmiVersion="3.0""#,
        &format!(r#"instantiationToken="{}""#, md.guid()),
        r#"<Float64 name="time" valueReference="999999" description="Simulation time" causality="independent" variability="continuous" unit="s"/>"#,
        r#"<Float64 name="u" valueReference="0""#,
        r#"<Enumeration name="mode" valueReference="4""#,
        r#"declaredType="Mode""#,
        r#"<EnumerationType name="Mode">"#,
        r#"<Boolean name="hit" valueReference="5""#,
        r#"<Int32 name="n" valueReference="6""#,
        r#"<Output valueReference="1" dependencies="0" dependenciesKind="fixed"/>"#,
        r#"<Output valueReference="5" dependencies=""/>"#,
        r#"<Unit name="s">"#,
        r#"hasEventMode="false""#,
        r#"providesIntermediateUpdate="false""#,
    ] {
        assert!(xml.contains(part), "{part} missing in\n{xml}");
    }
    assert!(!xml.contains("ScalarVariable") && !xml.contains("guid="));
    // The FMI 2.0 description is unchanged by it: no `time` there.
    assert!(!md.to_xml().contains(r#"name="time""#));
}

#[test]
fn a_variable_may_not_take_fmi3_times_name_or_value_reference() {
    let mut md = description();
    md.variables.push(V::output((7, "time"), "s", "a clash"));
    md.variables.push(V::output(
        (modeldesc::xml3::TIME_VALUE_REFERENCE, "t2"),
        "s",
        "another",
    ));
    let p = md.problems().join("\n");
    assert!(p.contains("time: the name time"), "{p}");
    assert!(
        p.contains("t2: the name time and value reference 999999"),
        "{p}"
    );
}
