//! The header check on the first-order lag of `fmu_core::lag`.

use fmu_core::Model;
use fmu_core::lag::Lag;

/// `header::check` accepts exactly the header whose value-reference block
/// is the table's, and says what disagrees otherwise.
#[test]
fn header_check_names_every_disagreement() {
    let md = Lag::description();
    let block = fmu_tools::header::value_references(&md, modeldesc::package::FmiVersion::Fmi2);
    let good = format!("#include \"fmi2Functions.h\"\n{block}\n#define OTHER_vr_x 9\n");
    assert_eq!(
        fmu_tools::header::check(&md, modeldesc::package::FmiVersion::Fmi2, &good),
        Ok(())
    );
    for (bad, says) in [
        (good.replace("Lag_vr_y 1", "Lag_vr_y 7"), "Lag_vr_y 7"),
        (
            good.replace(" * time constant", " * a stale text"),
            "a stale text",
        ),
        (good.replace("#define Lag_vr_on 4\n", ""), "Lag_vr_on 4"),
        (
            format!("{good}#define Lag_vr_u 0\n"),
            "Lag_vr_u is defined outside",
        ),
        (
            "#define Lag_vr_u 0\n".to_string(),
            "no value-reference block",
        ),
    ] {
        let e =
            fmu_tools::header::check(&md, modeldesc::package::FmiVersion::Fmi2, &bad).unwrap_err();
        assert!(e.contains(says), "{e}");
    }
}
