//! The model description's XML, structure, GUID and package, on a small
//! description with every kind of variable.

use modeldesc::package::{FmiVersion, Platform, fmu_bytes, fmu_bytes_of};
use modeldesc::{DefaultExperiment, ModelDescription, Variable as V};

/// A probe model's table, written as a model crate writes its own.
mod probe {
    use modeldesc::{Causality, Rows, Variable as V};

    pub const MODES: &[(&str, &str)] = &[("slow", "the slow one"), ("fast", "the fast one")];

    modeldesc::variables! {
        u = 0 => V::input(0.0, "1", "input");
        p = 1 => V::output("Pa", "pressure")
            .display("MPa")
            .feeds_through(&[("u", modeldesc::DependencyKind::Fixed)]);
        k = 2 => V::parameter(1.2272e-2, "m2", "area").positive();
        m = 3 => V::parameter(6.0e4, "kg", "mass").positive().tunable();
        mode = 4 => V::enumeration("Mode", MODES, 2, "mode");
        hit = 5 => V::boolean(Causality::Output, None, "hit");
        n = 6 => V::integer(Causality::Output, None, "count");
        gain = 10 => Rows::matrix("a gain matrix", &["x", "v"], &["p", "u"], |i, j| {
            let unit = modeldesc::units::per(["m", "m/s"][i], ["Pa", "1"][j]);
            V::output(unit, format!("gain {i} {j}"))
        });
    }
}

fn description() -> ModelDescription {
    let mut variables = probe::variables();
    variables.truncate(7); // the gain family is checked on its own
    ModelDescription {
        model_identifier: "Probe",
        description: "a probe <with> & \"specials\"",
        version: "1.0",
        variables,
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
    let units: Vec<_> = md.units().into_iter().map(|u| u.name).collect();
    assert_eq!(units, ["Pa", "m2", "kg"]);
}

#[test]
fn the_table_macro_places_rows_and_families() {
    assert_eq!((probe::vr::u, probe::vr::mode, probe::vr::gain), (0, 4, 10));
    let v = probe::variables();
    let family: Vec<_> = v[7..]
        .iter()
        .map(|v| {
            (
                v.name.to_string(),
                v.value_reference,
                v.unit().map(str::to_string),
            )
        })
        .collect();
    let unit = |u: &str| Some(u.to_string());
    assert_eq!(
        family,
        [
            ("gain_x_p".to_string(), 10, unit("m/Pa")),
            ("gain_x_u".to_string(), 11, unit("m")),
            ("gain_v_p".to_string(), 12, unit("(m/s)/Pa")),
            ("gain_v_u".to_string(), 13, unit("m/s")),
        ]
    );
    assert_eq!(v[9].description, "gain 1 0");
    let mut md = description();
    md.variables = v;
    assert!(md.problems().is_empty(), "{:?}", md.problems());
    let xml = md.to_xml();
    let unit = xml
        .split(r#"<Unit name="(m/s)/Pa">"#)
        .nth(1)
        .expect("the unit defined");
    assert!(
        unit.trim_start()
            .starts_with(r#"<BaseUnit kg="-1" m="2" s="1"/>"#),
        "{unit}"
    );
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
    md.variables.push(V::output("furlong", "bad").at(1, "p"));
    md.variables.push(V::output("m", "never placed"));
    let p = md.problems().join("\n");
    assert!(p.contains("duplicate variable name p"), "{p}");
    assert!(p.contains("share value reference 1"), "{p}");
    assert!(p.contains("p: unit: unknown symbol \"furlong\""), "{p}");
    assert!(p.contains("without name or value reference"), "{p}");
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
    md.variables.push(V::output("s", "a clash").at(7, "time"));
    md.variables
        .push(V::output("s", "another").at(modeldesc::xml3::TIME_VALUE_REFERENCE, "t2"));
    let p = md.problems().join("\n");
    assert!(p.contains("time: the name time"), "{p}");
    assert!(
        p.contains("t2: the name time and value reference 999999"),
        "{p}"
    );
}
