//! The FMI 2.0 and FMI 3.0 functions of one library side by side, on the
//! first-order lag of `fmu_core::lag` exported by `export_model!`: the
//! same numbers, FMU states that cross over, and each version's handles
//! refused by the other's functions.

use std::ptr;

use fmi2::harness::Fmu;
use fmi3::harness::{ERROR, Fmu3, OK};
use fmu_core::lag::{Lag, vr};

fmu_core::export_model!(Lag);

#[test]
fn fmi3_steps_are_fmi2_steps_bit_for_bit_and_states_cross_over() {
    let (two, three) = (Fmu::running::<Lag>(), Fmu3::running::<Lag>());
    let mut t = 0.0;
    for k in 0..50 {
        let u = (0.3 * k as f64).sin();
        assert_eq!(two.set(&[vr::u], &[u]), 0);
        assert_eq!(three.set(&[vr::u], &[u]), OK);
        assert_eq!(two.step(t, 0.05), 0);
        assert_eq!(three.step(t, 0.05).0, OK);
        t += 0.05;
        let (a, b) = (two.get1(vr::y), three.get1(vr::y));
        assert_eq!(a.to_bits(), b.to_bits(), "step {k}");
    }
    // An FMI 2.0 serialized state restores in the FMI 3.0 instance (same model, same format).
    let mut s2 = ptr::null_mut();
    assert_eq!(two.get_state(&mut s2), 0);
    let bytes = two.serialize(s2).unwrap();
    let mut s3 = ptr::null_mut();
    assert_eq!(three.deserialize(&bytes, &mut s3), OK);
    assert_eq!(three.steps(t, 1, 0.05), t + 0.05);
    assert_eq!(three.set_state(s3), OK);
    assert_eq!(three.serialize(s3).unwrap(), bytes);
    assert_eq!(three.steps(t, 1, 0.05), t + 0.05);
    assert_eq!(two.steps(t, 1, 0.05), t + 0.05);
    assert_eq!(two.get1(vr::y).to_bits(), three.get1(vr::y).to_bits());
    assert_eq!(three.free_state(&mut s3), OK);
    assert_eq!(two.free_state(&mut s2), 0);
}

#[test]
fn an_fmi2_instance_is_not_an_fmi3_one() {
    let fmi2_instance = Fmu::of::<Lag>();
    // SAFETY: the handle is refused without being read as an FMI 3.0 one.
    let status = fmi2_instance.with(|c| unsafe { fmi3::ffi::fmi3Reset(c) });
    assert_eq!(status, ERROR);
}

/// A length beyond any array (2^24) is refused by both APIs, unread.
#[test]
fn fmi2_refuses_a_length_beyond_any_array_too() {
    let (vrs, mut out) = ([vr::y], [0.0]);
    let huge = fmu_core::pointers::MAX_ARRAY_LENGTH + 1;
    let two = Fmu::running::<Lag>();
    // SAFETY: the length is a lie on purpose; the FMU refuses it unread.
    let got =
        two.with(|c| unsafe { fmi2::ffi::fmi2GetReal(c, vrs.as_ptr(), huge, out.as_mut_ptr()) });
    assert_eq!(got, ERROR);
    assert_eq!(out, [0.0], "nothing was written");
}

/// FreeInstance of an FMI 2.0 instance frees its FMU states as FMI 3.0's does.
#[test]
fn fmi2_free_instance_frees_its_fmu_states() {
    let b = Fmu3::running::<Lag>();
    let two = Fmu::running::<Lag>();
    let mut s = ptr::null_mut();
    assert_eq!(two.get_state(&mut s), 0);
    drop(two);
    assert_eq!(b.set_state(s), ERROR, "FMI 2.0 alike");
}
