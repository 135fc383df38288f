use fmi2::harness::Fmu;
use fmi2::types::fmi2Status;

const OK: fmi2Status = 0;

use super::*;

#[test]
fn description_is_sound_and_holds_both_models() {
    let md = CraneClosedLoop::description();
    assert_eq!(md.problems(), Vec::<String>::new());
    for e in exposed() {
        if e.side == Side::Plant {
            assert!(
                e.inner.value_reference < CONTROLLER_OFFSET,
                "{}",
                e.inner.name
            );
        }
    }
    for (name, _) in variables::SCENARIO {
        assert!(md.by_name(name).is_some(), "{name}");
    }
    let names: Vec<&str> = md.variables.iter().map(|v| &*v.name).collect();
    for name in [
        "xr",
        "f",
        "freeze",
        "impact_reset",
        "xp",
        "u",
        "impact",
        "plant.M2",
        "controller.M2",
    ] {
        assert!(names.contains(&name), "{name}");
    }
    assert!(!names.iter().any(|n| n.starts_with("Kbar_")));
}

/// The closed loop through its C functions, stepped by `h`, for `seconds`:
/// xp and u at every multiple of 10 ms.
fn run(h: f64, seconds: f64) -> Vec<[f64; 2]> {
    let md = CraneClosedLoop::description();
    let vr = |n: &str| md.by_name(n).unwrap().value_reference;
    let fmu = Fmu::of::<CraneClosedLoop>();
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.set(&[vr("xr")], &[0.45]), OK);
    assert_eq!(fmu.exit(), OK);
    let every = (0.01 / h).round() as usize;
    let mut out = Vec::new();
    for k in 0..(seconds / h).round() as usize {
        if k % every == 0 {
            let y = fmu.get(&[vr("xp"), vr("u")]).expect("outputs");
            out.push([y[0], y[1]]);
        }
        assert_eq!(fmu.step(k as f64 * h, h), OK);
    }
    out
}

#[test]
fn a_communication_step_of_many_inner_steps_gives_the_same_results() {
    let (one, ten) = (run(STEP, 0.5), run(10.0 * STEP, 0.5));
    assert_eq!(one, ten);
    assert!(one.last().unwrap()[0] != one[0][0], "the loop moved");
}

#[test]
fn a_step_of_no_whole_number_of_inner_steps_is_refused() {
    let fmu = Fmu::running::<CraneClosedLoop>();
    assert_eq!(fmu.step(0.0, 1.5 * STEP), 2, "fmi2Discard");
}
