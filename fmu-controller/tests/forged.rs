//! CraneController restored from forged FMU states (the checksum
//! recomputed, so the values are reached): every state a restore accepts is
//! one that calls could have produced; the others are refused naming the
//! section and the reason. Through FMI 3.0, whose logger Rust receives.

use std::ptr;

use fmi3::harness::{ERROR, Fmu3, OK};
use fmu_controller::CraneController;
use fmu_core::Model;
use fmu_testing::forge::{reseal, set_count, set_real};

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
        refused(&fmu, &forged, "identification.start_time");
    }
    for n in [u64::MAX, 1 << 40, 1000, 8] {
        let forged = reseal(&guid(), &blob, |p| set_count(p, "samples", n));
        refused(&fmu, &forged, "identification.samples");
    }
    // The state as written restores and steps on.
    let mut slot = ptr::null_mut();
    assert_eq!(fmu.deserialize(&blob, &mut slot), OK);
    assert_eq!(fmu.set_state(slot), OK);
    assert_eq!(fmu.step(0.05, 1e-3).0, OK);
    assert_eq!(fmu.free_state(&mut slot), OK);
}

/// The offset of number `i` of the `n`-th section `name` (a run of numbers).
fn nth(p: &[u8], name: &str, n: usize, i: usize) -> usize {
    fmu_testing::forge::sections(p, name)[n] + 8 + 8 * i
}

/// A forger's change of a payload.
type Edit = Box<dyn Fn(&mut Vec<u8>)>;

/// Restored values pass the checks setting them would: a command beyond
/// the valve's range (u = 1e300 gave GetReal(u) = 1e300 with OK), gains
/// that are not the model's, a covariance beyond Γmax or not positive
/// definite, estimates beyond their stated ranges are refused by section.
#[test]
fn impossible_values_are_refused_by_section() {
    use fmu_testing::forge::put_f64;
    let (fmu, blob) = stepped(50);
    let cases: Vec<(&str, Edit)> = vec![
        ("command", Box::new(|p| set_real(p, "command", 2, 1e300))),
        ("command", Box::new(|p| set_real(p, "command", 1, 0.95))),
        ("command", Box::new(|p| set_real(p, "command", 2, -0.5))),
        ("gains", Box::new(|p| set_real(p, "gains", 0, 1e300))),
        ("pid_type", Box::new(|p| set_real(p, "integral", 0, 1e300))),
        // The position estimator's 1 x 1 P, the pressure estimator's 4 x 4.
        (
            "identification.position",
            Box::new(|p| set_real(p, "P", 0, 1e300)),
        ),
        (
            "identification.position",
            Box::new(|p| set_real(p, "P", 0, -1.0)),
        ),
        (
            "identification.position",
            Box::new(|p| set_real(p, "theta", 0, 1e300)),
        ),
        (
            "identification.pressure",
            Box::new(|p| {
                // Symmetric, same trace, P01 = 10 sqrt(P00 P11): not positive definite.
                let at: Vec<usize> = (0..16).map(|i| nth(p, "P", 1, i)).collect();
                let get = |p: &[u8], i: usize| {
                    f64::from_le_bytes(p[at[i]..at[i] + 8].try_into().unwrap())
                };
                let x = 10.0 * (get(p, 0) * get(p, 5)).sqrt();
                put_f64(p, at[1], x);
                put_f64(p, at[4], x);
            }),
        ),
        (
            "identification.pressure",
            Box::new(|p| {
                let at = nth(p, "P", 1, 1);
                put_f64(p, at, 1e-3)
            }),
        ),
    ];
    for (section, edit) in &cases {
        refused(&fmu, &reseal(&guid(), &blob, |p| edit(p)), section);
    }
}

/// The LQG observer's state beyond its stated range is refused.
#[test]
fn an_impossible_observer_state_is_refused() {
    let fmu = Fmu3::of::<CraneController>();
    assert_eq!(fmu.set_int64(&[fmu_controller::vr::mode], &[4]), OK);
    assert_eq!((fmu.enter(None, 0.0, None), fmu.exit()), (OK, OK));
    fmu.steps(0.0, 20, 1e-3);
    let mut s = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut s), OK);
    let blob = fmu.serialize(s).unwrap();
    let forged = reseal(&guid(), &blob, |p| set_real(p, "x_hat", 3, 1e300));
    refused(&fmu, &forged, "laws.lqg");
}

/// A state saved at once after initialization, before any step, restores.
#[test]
fn a_state_before_the_first_step_restores() {
    let (fmu, blob) = stepped(0);
    let n = fmu.messages().len();
    let mut slot = ptr::null_mut();
    let status = fmu.deserialize(&blob, &mut slot);
    assert_eq!(status, OK, "{:?}", fmu.since(n));
    assert_eq!(fmu.set_state(slot), OK);
    assert_eq!(fmu.free_state(&mut slot), OK);
    assert_eq!(fmu.step(0.0, 1e-3).0, OK);
}
