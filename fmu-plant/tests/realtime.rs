//! A master's cycle allocates nothing: in each variant, through FMI 2.0 and
//! FMI 3.0, 10 000 cycles of set (u, f), doStep and get (the measurements,
//! scalar and together) from ExitInitializationMode on make no heap
//! allocation (a counting global allocator, per thread). And FreeInstance
//! gives back every byte, the FMU states the instance wrote included.

use std::ptr;

use fmi2::harness::Fmu;
use fmi3::harness::{Fmu3, OK};
use fmu_plant::{CranePlant, vr};
use fmu_testing::counting::{Counting, allocations, live_bytes};

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const CYCLES: usize = 10_000;
const H: f64 = 1e-3;
const MEASUREMENTS: [u32; 3] = [vr::xp, vr::pLe, vr::aL];

/// The variants: (model, obstacle, noise).
const VARIANTS: [(i32, bool, f64); 3] = [(1, false, 1e-5), (2, false, 0.0), (2, true, 1e-5)];

/// The command and force of cycle `k`: a square wave into the end stops
/// and a force pulse, so every branch of the step runs.
fn inputs(k: usize) -> [f64; 2] {
    let u = if (k / 2000).is_multiple_of(2) {
        1.0
    } else {
        -0.6
    };
    let f = if (k / 500) % 7 == 3 { 2e4 } else { 0.0 };
    [u, f]
}

fn fmi2_instance((model, obstacle, sigma): (i32, bool, f64)) -> Fmu {
    let fmu = Fmu::of::<CranePlant>();
    assert_eq!(fmu.set_integer(&[vr::model], &[model]), 0);
    assert_eq!(fmu.set_boolean(&[vr::obstacle], &[obstacle as i32]), 0);
    assert_eq!(fmu.set(&[vr::sigma_aL], &[sigma]), 0);
    fmu.initialize();
    fmu
}

fn fmi3_instance((model, obstacle, sigma): (i32, bool, f64)) -> Fmu3 {
    let fmu = Fmu3::of::<CranePlant>();
    assert_eq!(fmu.set_int64(&[vr::model], &[model as i64]), OK);
    assert_eq!(
        fmu.set_boolean_bytes(&[vr::obstacle], &[obstacle as u8]),
        OK
    );
    assert_eq!(fmu.set(&[vr::sigma_aL], &[sigma]), OK);
    assert_eq!((fmu.enter(None, 0.0, None), fmu.exit()), (OK, OK));
    fmu
}

#[test]
fn a_masters_cycle_allocates_nothing() {
    for variant in VARIANTS {
        let two = fmi2_instance(variant);
        let (mut one, mut all) = ([0.0], [0.0; 3]);
        let before = allocations();
        for k in 0..CYCLES {
            let [u, f] = inputs(k);
            assert_eq!(two.set(&[vr::u], &[u]), 0);
            assert_eq!(two.set(&[vr::f], &[f]), 0);
            assert_eq!(two.step(k as f64 * H, H), 0);
            assert_eq!(two.get_into(&[vr::xp], &mut one), 0);
            assert_eq!(two.get_into(&MEASUREMENTS, &mut all), 0);
        }
        let fmi2 = allocations() - before;
        let three = fmi3_instance(variant);
        let before = allocations();
        for k in 0..CYCLES {
            let [u, f] = inputs(k);
            assert_eq!(three.set(&[vr::u, vr::f], &[u, f]), OK);
            assert_eq!(three.step(k as f64 * H, H).0, OK);
            assert_eq!(three.get_n(&[vr::xp], &mut one, 1), OK);
            assert_eq!(three.get_n(&MEASUREMENTS, &mut all, 3), OK);
        }
        let fmi3 = allocations() - before;
        assert!(all.iter().all(|x| x.is_finite()));
        assert_eq!(
            (fmi2, fmi3),
            (0, 0),
            "variant {variant:?}: allocations in {CYCLES} cycles"
        );
    }
}

/// 1000 GetFMUState with a NULL slot, then FreeInstance: the bytes held
/// before instantiation are held again (before, 3.7 MB stayed allocated).
#[test]
fn free_instance_gives_back_every_byte() {
    let _warm = (fmi2_instance(VARIANTS[1]), fmi3_instance(VARIANTS[1]));
    let before = live_bytes();
    let two = fmi2_instance(VARIANTS[1]);
    two.steps(0.0, 10, H);
    for _ in 0..1000 {
        let mut s = ptr::null_mut();
        assert_eq!(two.get_state(&mut s), 0);
    }
    drop(two);
    let three = fmi3_instance(VARIANTS[1]);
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
