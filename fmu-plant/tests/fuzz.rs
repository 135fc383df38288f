//! The seeded mutation test of CranePlant's FMU states (`fmu_testing::fuzz`):
//! blobs of the linear and the nonlinear plant (with noise, an obstacle and
//! load-holding valves, at rest, after a move, at an end stop) forged with
//! the checksum recomputed and restored through both APIs; every accepted
//! one must be a state calls could produce and run 200 steps.

use std::ptr;

use fmi2::harness::Fmu;
use fmu_plant::{CranePlant, vr};

/// The plant in `variant` (model, obstacle, load holding) after `n` steps of `u`.
fn blob(model: i32, obstacle: bool, holding: bool, u: f64, n: usize) -> Vec<u8> {
    let fmu = Fmu::of::<CranePlant>();
    assert_eq!(fmu.set_integer(&[vr::model], &[model]), 0);
    let flags = [obstacle as i32, holding as i32];
    assert_eq!(
        fmu.set_boolean(&[vr::obstacle, vr::load_holding], &flags),
        0
    );
    assert_eq!(fmu.set(&[vr::sigma_xp, vr::sigma_aL], &[1e-5, 0.01]), 0);
    fmu.initialize();
    assert_eq!(fmu.set(&[vr::u], &[u]), 0);
    fmu.steps(0.0, n, 1e-3);
    let mut s = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut s), 0);
    fmu.serialize(s).expect("serialized")
}

fn bases() -> Vec<Vec<u8>> {
    vec![
        blob(1, false, false, 0.0, 0),
        blob(1, false, false, 0.5, 300),
        blob(2, false, false, 0.0, 1),
        blob(2, true, true, -0.8, 400),
        blob(2, false, false, 1.0, 700), // into the end stop
    ]
}

/// `n` cases from `seed` (two seeds, two tests: they run in parallel).
fn fuzz(seed: u64) {
    let tally = fmu_testing::fuzz::fuzz::<CranePlant>(&bases(), 1500, seed);
    println!("{tally:?}");
    assert!(
        tally.accepted > tally.cases / 20,
        "{tally:?}: the forger reaches too little"
    );
}

#[test]
fn forged_states_are_refused_or_reachable() {
    fuzz(0x5EED_0001);
}

#[test]
fn forged_states_are_refused_or_reachable_other_seed() {
    fuzz(0x5EED_0003);
}
