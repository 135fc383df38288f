//! The checked-in C header `include/CraneController.h` names every variable of the
//! model description as `CraneController_vr_<name>` with its value reference, and
//! names nothing else (the check is `fmi2::header::check`, shared by the
//! model crates). It lives here, in the model's own crate, so no crate has
//! to link two models, whose libraries both define the `fmi2*` hook symbol.

use fmi2::Model;
use fmu_controller::CraneController;

#[test]
fn header_has_a_constant_for_every_variable_and_no_other() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../include/CraneController.h");
    let header = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{path}: {e}; run `cargo run -p xtask -- headers`"));
    if let Err(e) = fmi2::header::check(&CraneController::description(), &header) {
        panic!(
            "include/CraneController.h and the model description disagree: {e}; run `cargo run -p xtask -- headers`"
        );
    }
}
