//! The checked-in C header `include/CranePlant.h` names every variable of the
//! model description as `CranePlant_vr_<name>` with its value reference, and
//! names nothing else. (`xtask`'s tests check that the header is what cbindgen
//! makes from the sources; this test ties it to the description itself. It
//! lives here, in the model's own crate, so no crate has to link two models,
//! whose libraries both define the `fmi2*` hook symbol.)

use std::collections::BTreeMap;

use fmi2::Model;
use fmu_plant::CranePlant;

const PREFIX: &str = "CranePlant_vr_";

fn header_constants() -> BTreeMap<String, u32> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../include/CranePlant.h");
    let header = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{path}: {e}; run `cargo run -p xtask -- headers`"));
    header
        .lines()
        .filter_map(|l| l.trim().strip_prefix("#define "))
        .filter_map(|l| l.strip_prefix(PREFIX))
        .map(|l| {
            let (name, value) = l.split_once(' ').expect("#define NAME VALUE");
            let value = value
                .trim()
                .parse()
                .unwrap_or_else(|_| panic!("{PREFIX}{name} is not a plain integer: {value}"));
            (name.to_string(), value)
        })
        .collect()
}

#[test]
fn header_has_a_constant_for_every_variable_and_no_other() {
    let md = CranePlant::description();
    let want: BTreeMap<String, u32> = (md.variables.iter())
        .map(|v| (v.name.to_string(), v.value_reference))
        .collect();
    assert_eq!(want.len(), md.variables.len(), "variable names are unique");
    assert_eq!(
        header_constants(),
        want,
        "include/CranePlant.h and the model description disagree; \
         run `cargo run -p xtask -- headers`"
    );
}
