//! CraneController restored from forged FMU states (the checksum
//! recomputed, so the values are reached): every state a restore accepts is
//! one that calls could have produced; the others are refused naming the
//! section and the reason. Through FMI 3.0, whose logger Rust receives.

use std::ptr;

use fmi2::Model;
use fmi2::forge::{reseal, set_count, set_real};
use fmi3::harness::{ERROR, Fmu3, OK};
use fmu_controller::CraneController;

fn guid() -> String {
    CraneController::description().guid()
}

/// A running controller after `n` steps of 1 ms, and its serialized state.
fn stepped(n: usize) -> (Fmu3, Vec<u8>) {
    let fmu = Fmu3::running::<CraneController>();
    fmu.steps(0.0, n, 1e-3);
    let mut s = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut s), OK);
    let blob = fmu.serialize(s).expect("serialized");
    assert_eq!(fmu.free_state(&mut s), OK);
    (fmu, blob)
}

/// `forged` is refused at deserialization, the message naming `section`.
fn refused(fmu: &Fmu3, forged: &[u8], section: &str) {
    let n = fmu.messages().len();
    let mut slot = ptr::null_mut();
    assert_eq!(fmu.deserialize(forged, &mut slot), ERROR, "{section}");
    assert!(slot.is_null());
    let said = fmu.since(n).join(" ");
    assert!(
        said.contains(&format!("FMU state section {section}")),
        "{section}: {said}"
    );
}

/// A start time or sample count forged away from the instance's time made
/// the next step run millions of identification samples (start_time = -1e5:
/// 5e6 samples, 1 s) or none ever again (1e300, 2^64 - 1): refused.
#[test]
fn a_forged_start_time_or_sample_count_is_refused() {
    let (fmu, blob) = stepped(50);
    for x in [-1e5, -1e9, 1e300, 1e-3] {
        let forged = reseal(&guid(), &blob, |p| set_real(p, "start_time", 0, x));
        refused(&fmu, &forged, "start_time");
    }
    for n in [u64::MAX, 1 << 40, 1000, 8] {
        let forged = reseal(&guid(), &blob, |p| set_count(p, "samples", n));
        refused(&fmu, &forged, "samples");
    }
    // The state as written restores and steps on.
    let mut slot = ptr::null_mut();
    assert_eq!(fmu.deserialize(&blob, &mut slot), OK);
    assert_eq!(fmu.set_state(slot), OK);
    assert_eq!(fmu.step(0.05, 1e-3).0, OK);
    assert_eq!(fmu.free_state(&mut slot), OK);
}
