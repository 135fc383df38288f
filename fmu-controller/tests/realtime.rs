//! A master's cycle allocates nothing: in each mode, through FMI 2.0 and
//! FMI 3.0, 10 000 cycles of set (xr, xp, pLe, aL), doStep and get (u,
//! scalar, and the estimates together) from ExitInitializationMode on make
//! no heap allocation (a counting global allocator, per thread); the first
//! step's preparations are made at ExitInitializationMode. And
//! FreeInstance gives back every byte, the FMU states included.

use std::ptr;

use fmi2::harness::Fmu;
use fmi3::harness::{Fmu3, OK};
use fmu_controller::{CraneController, vr};
use fmu_testing::counting::{Counting, allocations, live_bytes};

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const CYCLES: usize = 10_000;
const H: f64 = 1e-3;
const INPUTS: [u32; 4] = [vr::xr, vr::xp, vr::pLe, vr::aL];
const ESTIMATES: [u32; 4] = [vr::u, vr::Kx_hat, vr::w0_hat, vr::trace_Pp];

/// The measurements of cycle `k`: a reference step every 2 s, a piston
/// that follows it with a lag, a ringing load pressure and an impact-like
/// acceleration pulse, so identification, limits and detection all run.
fn inputs(k: usize) -> [f64; 4] {
    let t = k as f64 * H;
    let xr = if (k / 2000).is_multiple_of(2) {
        0.3
    } else {
        0.5
    };
    let xp = 0.4 + 0.1 * (1.0 - (-t).exp()) * (3.0 * t).sin();
    let ple = 4e6 + 2e5 * (40.0 * t).sin() * (-((t % 2.0) * 2.0)).exp();
    let al = if k % 3000 == 2500 {
        30.0
    } else {
        0.1 * (50.0 * t).sin()
    };
    [xr, xp, ple, al]
}

fn fmi2_instance(mode: i32) -> Fmu {
    let fmu = Fmu::of::<CraneController>();
    assert_eq!(fmu.set_integer(&[vr::mode], &[mode]), 0);
    fmu.initialize();
    fmu
}

fn fmi3_instance(mode: i32) -> Fmu3 {
    let fmu = Fmu3::of::<CraneController>();
    assert_eq!(fmu.set_int64(&[vr::mode], &[mode as i64]), OK);
    assert_eq!((fmu.enter(None, 0.0, None), fmu.exit()), (OK, OK));
    fmu
}

#[test]
fn a_masters_cycle_allocates_nothing() {
    for mode in 1..=4 {
        let two = fmi2_instance(mode);
        let (mut one, mut all) = ([0.0], [0.0; 4]);
        let before = allocations();
        for k in 0..CYCLES {
            let x = inputs(k);
            assert_eq!(two.set(&[vr::xr], &x[..1]), 0);
            assert_eq!(two.set(&INPUTS[1..], &x[1..]), 0);
            assert_eq!(two.step(k as f64 * H, H), 0);
            assert_eq!(two.get_into(&[vr::u], &mut one), 0);
            assert_eq!(two.get_into(&ESTIMATES, &mut all), 0);
        }
        let fmi2 = allocations() - before;
        let three = fmi3_instance(mode);
        let before = allocations();
        for k in 0..CYCLES {
            assert_eq!(three.set(&INPUTS, &inputs(k)), OK);
            assert_eq!(three.step(k as f64 * H, H).0, OK);
            assert_eq!(three.get_n(&[vr::u], &mut one, 1), OK);
            assert_eq!(three.get_n(&ESTIMATES, &mut all, 4), OK);
        }
        let fmi3 = allocations() - before;
        assert!(all.iter().all(|x| x.is_finite()));
        assert_eq!(
            (fmi2, fmi3),
            (0, 0),
            "mode {mode}: allocations in {CYCLES} cycles"
        );
    }
}

/// 1000 GetFMUState with a NULL slot, then FreeInstance: the bytes held
/// before instantiation are held again (before, 15.7 MB stayed allocated).
#[test]
fn free_instance_gives_back_every_byte() {
    let _warm = (fmi2_instance(3), fmi3_instance(3));
    let before = live_bytes();
    let two = fmi2_instance(4);
    two.steps(0.0, 10, H);
    for _ in 0..1000 {
        let mut s = ptr::null_mut();
        assert_eq!(two.get_state(&mut s), 0);
    }
    drop(two);
    let three = fmi3_instance(3);
    three.steps(0.0, 10, H);
    for _ in 0..1000 {
        let mut s = ptr::null_mut();
        assert_eq!(three.get_state(&mut s), OK);
    }
    drop(three);
    assert_eq!(
        live_bytes() - before,
        0,
        "bytes still held after FreeInstance"
    );
}
