//! The checked-in headers are what cbindgen makes from the sources now, and
//! they say what the C API is: the 34 standard functions under their own
//! names, and the block of value references (checked against the variable
//! table by each model crate's header test), nothing else.

use xtask::{MODELS, ModelCrate, generate, header_path, value_reference_block, workspace_root};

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

fn checked_in(model: &ModelCrate) -> String {
    let path = header_path(model);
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
    for model in MODELS {
        // The value references are the model crate's header test's: keep
        // the checked-in block, compare the rest with cbindgen's.
        let old = checked_in(model);
        let block = value_reference_block(&old).expect("a value-reference block");
        let fresh = generate(&root, model, block).expect("cbindgen");
        if fresh != old {
            let (line, (a, b)) = (old.lines().chain(std::iter::repeat("<end of file>")))
                .zip(fresh.lines().chain(std::iter::repeat("<end of file>")))
                .enumerate()
                .find(|(_, (a, b))| a != b)
                .expect("the texts differ");
            panic!(
                "{} is out of date: run `cargo run -p xtask -- headers`\n\
                 first difference at line {}:\n  checked in: {a}\n  generated:  {b}",
                header_path(model).display(),
                line + 1
            );
        }
    }
}

#[test]
fn headers_declare_the_34_functions_under_their_standard_names() {
    for model in MODELS {
        let code = code(&checked_in(model));
        let mut got = declared_functions(&code);
        got.sort();
        let mut want: Vec<String> = FMI2_FUNCTIONS.iter().map(|s| s.to_string()).collect();
        want.sort();
        assert_eq!(got, want, "{}", model.name);
    }
}

#[test]
fn headers_use_the_official_types_and_hide_the_rust_hook() {
    for model in MODELS {
        let header = checked_in(model);
        let code = code(&header);
        assert!(
            code.contains("#include \"fmi2Functions.h\""),
            "{}",
            model.name
        );
        assert!(!header.contains("crane_fmi2_model_type"), "{}", model.name);
        for redefinition in ["typedef", "struct ", "enum ", "union "] {
            assert!(
                !code.contains(redefinition),
                "{} redefines something ({redefinition}); the types belong to fmi2Functions.h",
                model.name
            );
        }
    }
}
