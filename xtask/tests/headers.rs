//! The checked-in headers are what cbindgen makes from the sources now, and
//! they say what the C API is: the standard's functions under their own
//! names (FMI 2.0: 34, FMI 3.0: 75), and the block of value references
//! (checked against the variable table by each model crate's header test),
//! nothing else. (tests/c/run compiles them against the official headers.)

use xtask::{
    MODELS, ModelCrate, Version, generate_of, header_path_of, value_reference_block, workspace_root,
};

/// Every (model, version) header.
fn headers() -> impl Iterator<Item = (&'static ModelCrate, Version)> {
    MODELS.iter().flat_map(|m| Version::ALL.map(|v| (m, v)))
}

/// The FMI 2.0 common and co-simulation functions (fmi2Functions.h).
const FMI2_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Every function type of the FMI 3.0 fmi3FunctionTypes.h (`fmi3<Name>TYPE`).
const FMI3_FUNCTIONS: [&str; 75] = [
    "fmi3ActivateModelPartition",
    "fmi3CompletedIntegratorStep",
    "fmi3DeserializeFMUState",
    "fmi3DoStep",
    "fmi3EnterConfigurationMode",
    "fmi3EnterContinuousTimeMode",
    "fmi3EnterEventMode",
    "fmi3EnterInitializationMode",
    "fmi3EnterStepMode",
    "fmi3EvaluateDiscreteStates",
    "fmi3ExitConfigurationMode",
    "fmi3ExitInitializationMode",
    "fmi3FreeFMUState",
    "fmi3FreeInstance",
    "fmi3GetAdjointDerivative",
    "fmi3GetBinary",
    "fmi3GetBoolean",
    "fmi3GetClock",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetContinuousStates",
    "fmi3GetDirectionalDerivative",
    "fmi3GetEventIndicators",
    "fmi3GetFMUState",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt16",
    "fmi3GetInt32",
    "fmi3GetInt64",
    "fmi3GetInt8",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetOutputDerivatives",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3GetString",
    "fmi3GetUInt16",
    "fmi3GetUInt32",
    "fmi3GetUInt64",
    "fmi3GetUInt8",
    "fmi3GetVariableDependencies",
    "fmi3GetVersion",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateScheduledExecution",
    "fmi3Reset",
    "fmi3SerializeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SetBinary",
    "fmi3SetBoolean",
    "fmi3SetClock",
    "fmi3SetContinuousStates",
    "fmi3SetDebugLogging",
    "fmi3SetFMUState",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt16",
    "fmi3SetInt32",
    "fmi3SetInt64",
    "fmi3SetInt8",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3SetString",
    "fmi3SetTime",
    "fmi3SetUInt16",
    "fmi3SetUInt32",
    "fmi3SetUInt64",
    "fmi3SetUInt8",
    "fmi3Terminate",
    "fmi3UpdateDiscreteStates",
];

fn checked_in(model: &ModelCrate, version: Version) -> String {
    let path = header_path_of(model, version);
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e}; run `cargo run -p xtask -- headers`",
            path.display()
        )
    })
}

/// The header without comments, so documentation text cannot fake a declaration.
fn code(header: &str) -> String {
    let mut out = String::new();
    let mut rest = header;
    while let Some(i) = rest.find("/*") {
        out.push_str(&rest[..i]);
        rest = rest[i..].find("*/").map_or("", |j| &rest[i + j + 2..]);
    }
    out.push_str(rest);
    out.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Names directly followed by `(`: the declared functions.
fn declared_functions(code: &str) -> Vec<String> {
    let mut names = Vec::new();
    let bytes = code.as_bytes();
    for (i, _) in code.match_indices('(') {
        let start = code[..i]
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .map_or(0, |j| j + 1);
        if start < i && !bytes[start].is_ascii_digit() && !code[..start].ends_with("defined ") {
            names.push(code[start..i].to_string());
        }
    }
    names
}

#[test]
fn checked_in_headers_are_what_cbindgen_makes_now() {
    let root = workspace_root();
    for (model, version) in headers() {
        // The value references are the model crate's header test's: keep
        // the checked-in block, compare the rest with cbindgen's.
        let old = checked_in(model, version);
        let block = value_reference_block(&old).expect("a value-reference block");
        let fresh = generate_of(&root, model, version, block).expect("cbindgen");
        if fresh != old {
            let (line, (a, b)) = (old.lines().chain(std::iter::repeat("<end of file>")))
                .zip(fresh.lines().chain(std::iter::repeat("<end of file>")))
                .enumerate()
                .find(|(_, (a, b))| a != b)
                .expect("the texts differ");
            panic!(
                "{} is out of date: run `cargo run -p xtask -- headers`\n\
                 first difference at line {}:\n  checked in: {a}\n  generated:  {b}",
                header_path_of(model, version).display(),
                line + 1
            );
        }
    }
}

#[test]
fn headers_declare_the_standard_functions_under_their_names() {
    for (model, version) in headers() {
        let code = code(&checked_in(model, version));
        let mut got = declared_functions(&code);
        got.sort();
        let names: &[&str] = match version {
            Version::Fmi2 => &FMI2_FUNCTIONS,
            Version::Fmi3 => &FMI3_FUNCTIONS,
        };
        let mut want: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        want.sort();
        assert_eq!(got, want, "{} {version:?}", model.name);
    }
}

#[test]
fn headers_use_the_official_types_and_hide_the_rust_hook() {
    for (model, version) in headers() {
        let header = checked_in(model, version);
        let code = code(&header);
        let include = format!("#include \"{}\"", version.official_header());
        assert!(code.contains(&include), "{} {version:?}", model.name);
        assert!(!header.contains("crane_fmu_model_type"), "{}", model.name);
        for redefinition in ["typedef", "struct ", "enum ", "union "] {
            assert!(
                !code.contains(redefinition),
                "{} {version:?} redefines something ({redefinition}); the types belong to {}",
                model.name,
                version.official_header()
            );
        }
    }
}
