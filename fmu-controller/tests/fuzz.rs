//! The seeded mutation test of CraneController's FMU states
//! (`fmu_testing::fuzz`): blobs of every mode (at start, identifying, after a
//! detected impact, LQG) forged with the checksum recomputed and restored
//! through both APIs; every accepted one must be a state calls could
//! produce and run 200 steps.

use std::ptr;

use fmi2::harness::Fmu;
use fmu_controller::{CraneController, vr};

/// The controller in `mode` after `n` steps of a moving piston; `impact`
/// gives an acceleration spike at the end.
fn blob(mode: i32, n: usize, impact: bool) -> Vec<u8> {
    let fmu = Fmu::of::<CraneController>();
    assert_eq!(fmu.set_integer(&[vr::mode], &[mode]), 0);
    fmu.initialize();
    let inputs = [vr::xr, vr::xp, vr::pLe, vr::aL];
    for k in 0..n {
        let t = k as f64 * 1e-3;
        let al = if impact && k + 20 > n {
            -40.0
        } else {
            0.2 * (30.0 * t).sin()
        };
        let x = [
            0.5,
            0.4 + 0.05 * (2.0 * t).sin(),
            4e6 + 1e5 * (25.0 * t).sin(),
            al,
        ];
        assert_eq!(fmu.set(&inputs, &x), 0);
        assert_eq!(fmu.step(t, 1e-3), 0);
    }
    let mut s = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut s), 0);
    fmu.serialize(s).expect("serialized")
}

fn bases() -> Vec<Vec<u8>> {
    vec![
        blob(1, 0, false),
        blob(2, 200, false),
        blob(3, 500, false),
        blob(3, 300, true),
        blob(4, 200, false),
    ]
}

/// `n` cases from `seed` (two seeds, two tests: they run in parallel).
fn fuzz(seed: u64) {
    let tally = fmu_testing::fuzz::fuzz::<CraneController>(&bases(), 500, seed);
    println!("{tally:?}");
    assert!(
        tally.accepted > tally.cases / 20,
        "{tally:?}: the forger reaches too little"
    );
}

#[test]
fn forged_states_are_refused_or_reachable() {
    fuzz(0x5EED_0002);
}

#[test]
fn forged_states_are_refused_or_reachable_other_seed() {
    fuzz(0x5EED_0004);
}
