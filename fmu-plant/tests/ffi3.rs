//! CranePlant through its exported FMI 3.0 functions, beside the FMI 2.0
//! ones of the same library in the same process (tests/ffi.rs has the FMI
//! 2.0 probes; the fmi3 crate's tests go through every cell of the state
//! table): the same runs bit for bit, FMU state crossing between the
//! versions, the plant's refusals with their messages (the FMI 3.0 logger is
//! not variadic, so Rust receives it), and the enumeration `model` as Int64.
//!
//! All `unsafe` is in `fmi2::harness::Fmu` and `fmi3::harness::Fmu3`.

use std::ptr;

use fmi2::harness::Fmu;
use fmi3::harness::{ERROR, Fmu3, OK};
use fmu_plant::{CranePlant, vr};

fn bits(xs: &[f64]) -> Vec<u64> {
    xs.iter().map(|x| x.to_bits()).collect()
}

/// The Real outputs of both variants.
const BOTH: [u32; 10] = [
    vr::xp,
    vr::pLe,
    vr::aL,
    vr::xL,
    vr::vp,
    vr::vL,
    vr::p1,
    vr::p2,
    vr::xv,
    vr::deflection,
];

fn outputs3(fmu: &Fmu3) -> Vec<u64> {
    bits(&fmu.get(&BOTH).expect("outputs"))
}

fn outputs2(fmu: &Fmu) -> Vec<u64> {
    bits(&fmu.get(&BOTH).expect("outputs"))
}

/// The nonlinear plant with sensor noise, through FMI 2.0 and FMI 3.0.
fn pair() -> (Fmu, Fmu3) {
    let (two, three) = (Fmu::of::<CranePlant>(), Fmu3::of::<CranePlant>());
    assert_eq!(two.set_integer(&[vr::model], &[2]), 0);
    assert_eq!(three.set_int64(&[vr::model], &[2]), OK);
    assert_eq!(two.set(&[vr::sigma_xp], &[1e-5]), 0);
    assert_eq!(three.set(&[vr::sigma_xp], &[1e-5]), OK);
    two.initialize();
    assert_eq!((three.enter(None, 0.0, None), three.exit()), (OK, OK));
    (two, three)
}

#[test]
fn the_fmi3_run_is_the_fmi2_run_bit_for_bit() {
    let (two, three) = pair();
    assert_eq!(three.get_int64(&[vr::model]), Ok(vec![2]));
    let start = outputs3(&three);
    let h = 1e-3;
    for k in 0..2000 {
        let t = k as f64 * h;
        let (u, f) = (0.2 * (3.0 * t).sin(), 1e4 * (7.0 * t).cos());
        if k == 1000 {
            // A retune of a tunable parameter between steps.
            assert_eq!(two.set(&[vr::M2], &[1.2e5]), 0);
            assert_eq!(three.set(&[vr::M2], &[1.2e5]), OK);
        }
        assert_eq!(two.set(&[vr::u, vr::f], &[u, f]), 0);
        assert_eq!(three.set(&[vr::u, vr::f], &[u, f]), OK);
        assert_eq!(two.step(t, h), 0);
        assert_eq!(three.step(t, h), (OK, t + h));
        assert_eq!(outputs2(&two), outputs3(&three), "step {k}");
    }
    assert_ne!(outputs3(&three), start, "the plant moved");
}

#[test]
fn fmu_state_crosses_between_the_versions_bit_for_bit() {
    let (two, three) = pair();
    let (t2, t3) = (two.steps(0.0, 300, 1e-3), three.steps(0.0, 300, 1e-3));
    assert_eq!(t2, t3);
    // FMI 3.0 state into the FMI 2.0 instance and the other way round.
    let (mut s3, mut s2) = (ptr::null_mut(), ptr::null_mut());
    assert_eq!(three.get_state(&mut s3), OK);
    assert_eq!(two.get_state(&mut s2), 0);
    let (bytes3, bytes2) = (three.serialize(s3).unwrap(), two.serialize(s2).unwrap());
    assert_eq!(bytes3, bytes2, "the same state, the same bytes");
    let (mut into2, mut into3) = (ptr::null_mut(), ptr::null_mut());
    let (fresh2, fresh3) = (Fmu::of::<CranePlant>(), Fmu3::of::<CranePlant>());
    assert_eq!(fresh2.deserialize(&bytes3, &mut into2), 0);
    assert_eq!(fresh3.deserialize(&bytes2, &mut into3), OK);
    assert_eq!(fresh2.set_state(into2), 0);
    assert_eq!(fresh3.set_state(into3), OK);
    for fmu in [&two, &fresh2] {
        fmu.steps(t2, 200, 1e-3);
    }
    for fmu in [&three, &fresh3] {
        fmu.steps(t3, 200, 1e-3);
    }
    let want = outputs2(&two);
    assert_eq!(outputs2(&fresh2), want);
    assert_eq!(outputs3(&three), want);
    assert_eq!(outputs3(&fresh3), want);
    assert_eq!(fresh2.free_state(&mut into2), 0);
    assert_eq!(fresh3.free_state(&mut into3), OK);
    assert_eq!(two.free_state(&mut s2), 0);
    assert_eq!(three.free_state(&mut s3), OK);
}

#[test]
fn refusals_name_the_variable_and_change_nothing() {
    let fmu = Fmu3::of::<CranePlant>();
    let said = |n: usize| fmu.since(n).join(" | ");
    for (vrs, values, text) in [
        (vec![vr::M2], vec![-1.0], "M2 = -1"),
        (vec![vr::u], vec![f64::NAN], "not a finite number"),
        (vec![vr::xp], vec![0.1], "output"),
        (vec![vr::u, vr::M2], vec![0.5, 0.0], "M2 = 0"),
    ] {
        let n = fmu.messages().len();
        assert_eq!(fmu.set(&vrs, &values), ERROR, "{vrs:?}");
        assert!(said(n).contains(text), "{}", said(n));
    }
    // The enumeration's range is its items (1 linear, 2 nonlinear).
    for bad in [0, 3, i64::MAX] {
        let n = fmu.messages().len();
        assert_eq!(fmu.set_int64(&[vr::model], &[bad]), ERROR, "model = {bad}");
        assert!(said(n).contains("model"), "{}", said(n));
    }
    assert_eq!(
        fmu.set_int32(&[vr::model], &[2]),
        ERROR,
        "an enumeration is no Int32"
    );
    // Inconsistent together: xp0 beyond the stroke l, at exit.
    assert_eq!(fmu.enter(None, 0.0, None), OK);
    assert_eq!(fmu.set(&[vr::xp0], &[0.9]), OK);
    let n = fmu.messages().len();
    assert_eq!(fmu.exit(), ERROR);
    assert!(said(n).contains("xp0"), "{}", said(n));
    assert_eq!(fmu.set(&[vr::xp0], &[0.4]), OK);
    assert_eq!(fmu.exit(), OK);
    // Nothing refused was stored: the run equals a fresh one.
    let fresh = Fmu3::running::<CranePlant>();
    fmu.steps(0.0, 100, 1e-3);
    fresh.steps(0.0, 100, 1e-3);
    assert_eq!(outputs3(&fmu), outputs3(&fresh));
}

#[test]
fn an_fmi2_instance_is_no_fmi3_instance() {
    let two = Fmu::running::<CranePlant>();
    // SAFETY: the handle is looked up in the registry, which knows its version.
    let status = two.with(|c| unsafe { fmi3::ffi::fmi3Terminate(c) });
    assert_eq!(status, ERROR);
    assert_eq!(two.step(0.0, 1e-3), 0, "and it still works as FMI 2.0");
}

/// The serialized state of `fmu` after `n` steps of 1 ms.
fn blob_after(fmu: &Fmu3, n: usize) -> Vec<u8> {
    fmu.steps(0.0, n, 1e-3);
    let mut s = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut s), OK);
    let blob = fmu.serialize(s).expect("serialized");
    assert_eq!(fmu.free_state(&mut s), OK);
    blob
}

/// A plant state no calls can reach (the checksum recomputed) is refused
/// naming the state: the noise's spare deviate 1e300 (it gave xp = 1e296 m),
/// the linear x[0] = 1e100, the nonlinear piston a kilometre out, chamber
/// pressures of -1 GPa and 1e15 Pa, a spool far beyond its reach.
#[test]
fn unreachable_plant_states_are_refused_by_section() {
    use fmu_core::Model;
    use fmu_testing::forge::{reseal, set_real};
    let guid = CranePlant::description().guid();
    let linear = Fmu3::running::<CranePlant>();
    let blob = blob_after(&linear, 10);
    let (_, nonlinear) = pair();
    let nonlinear_blob = blob_after(&nonlinear, 10);
    let cases = [
        (&linear, &blob, "spare", 0, 1e300, "generator.spare"),
        (&linear, &blob, "sample", 1, 9.0, "noise.sample"),
        (&linear, &blob, "x", 0, 1e100, "xP = 1e100"),
        (&nonlinear, &nonlinear_blob, "s", 0, -1000.0, "xP = -1000"),
        (&nonlinear, &nonlinear_blob, "s", 4, -1e9, "p1 = -1e9"),
        (&nonlinear, &nonlinear_blob, "s", 5, 1e15, "p2 = 1e15"),
        (&nonlinear, &nonlinear_blob, "s", 6, 2.0, "xV = 2"),
    ];
    for (fmu, blob, name, i, x, said) in cases {
        let forged = reseal(&guid, blob, |p| set_real(p, name, i, x));
        let n = fmu.messages().len();
        let mut slot = ptr::null_mut();
        assert_eq!(
            fmu.deserialize(&forged, &mut slot),
            ERROR,
            "{name}[{i}] = {x}"
        );
        let log = fmu.since(n).join(" ");
        assert!(
            log.contains("FMU state section") && log.contains(said),
            "{log}"
        );
    }
    // A state saved before the first step (no step-size guess yet) restores.
    let (_, fresh) = pair();
    let at_start = blob_after(&fresh, 0);
    let mut slot = ptr::null_mut();
    assert_eq!(fresh.deserialize(&at_start, &mut slot), OK);
    assert_eq!(fresh.set_state(slot), OK);
    assert_eq!(fresh.free_state(&mut slot), OK);
    // Within reach, the same sections restore.
    let ok = reseal(&guid, &nonlinear_blob, |p| set_real(p, "s", 6, 0.5));
    let mut slot = ptr::null_mut();
    assert_eq!(nonlinear.deserialize(&ok, &mut slot), OK);
    assert_eq!(nonlinear.free_state(&mut slot), OK);
}
