//! The checked-in C headers `include/CranePlant.h` and `include/fmi3/CranePlant.h` name every variable of the
//! model description as `CranePlant_vr_<name>` with its value reference, and
//! name nothing else (the check is `fmu_tools::header::check`, shared by the
//! model crates). It lives here, in the model's own crate, so no crate has
//! to link two models, whose libraries both define the `fmi2*` hook symbol.

use fmu_core::Model;
use fmu_plant::CranePlant;

#[test]
fn header_has_a_constant_for_every_variable_and_no_other() {
    // The FMI 2.0 header and the FMI 3.0 one (whose families are arrays).
    use modeldesc::package::FmiVersion;
    for (file, version) in [
        ("CranePlant.h", FmiVersion::Fmi2),
        ("fmi3/CranePlant.h", FmiVersion::Fmi3),
    ] {
        let path = format!("{}/../include/{file}", env!("CARGO_MANIFEST_DIR"));
        let header = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{path}: {e}; run `cargo run -p xtask -- headers`"));
        if let Err(e) = fmu_tools::header::check(&CranePlant::description(), version, &header) {
            panic!(
                "include/{file} and the model description disagree: {e}; run `cargo run -p xtask -- headers`"
            );
        }
    }
}
