//! The core's semantics, checked on a first-order lag `T y' = u - y`
//! (exact solution known), through the safe `Component` face.

use crate::component::Component;
use crate::instance::Instance;
use crate::lag::{Lag, vr};
use crate::logger::Logger;
use crate::model::Model;
use crate::snapshot::StateWriter;
use crate::state::State;
use crate::status::Status;
use crate::values::{ScalarType, Values};

crate::model_hook!(Lag);

fn instance() -> Instance<Lag> {
    Instance::new(Logger::with_sink(None, "lag", false))
}

fn running() -> Instance<Lag> {
    let mut i = instance();
    i.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn get(i: &mut Instance<Lag>, vr: u32) -> f64 {
    let mut out = f64::NAN;
    i.get(ScalarType::Real, &[vr], &mut |_, x| out = x).unwrap();
    out
}

fn set(i: &mut Instance<Lag>, vr: u32, x: f64) -> Result<Status, String> {
    i.set(ScalarType::Real, &[vr], &|_| x)
        .map_err(|f| f.message)
}

#[test]
fn steps_follow_the_exact_solution() {
    let mut i = running();
    set(&mut i, vr::u, 1.0).unwrap();
    let mut t = 0.0;
    for _ in 0..10 {
        i.do_step(t, 0.1).unwrap();
        t += 0.1;
    }
    let exact = 1.0 - (-1.0f64 / 0.5).exp();
    assert!((get(&mut i, vr::y) - exact).abs() < 1e-12);
}

#[test]
fn values_are_checked_and_refusals_change_nothing() {
    let mut i = instance();
    assert!(
        set(&mut i, vr::T, 0.0)
            .unwrap_err()
            .contains("T = 0 is out of range: must be > 0")
    );
    assert!(
        set(&mut i, vr::u, f64::NAN)
            .unwrap_err()
            .contains("not a finite number")
    );
    assert!(
        set(&mut i, vr::y0, 11.0)
            .unwrap_err()
            .contains("must be in [-10, 10]")
    );
    assert!(
        set(&mut i, vr::y, 1.0)
            .unwrap_err()
            .contains("it is an output")
    );
    assert!(
        set(&mut i, 99, 1.0)
            .unwrap_err()
            .contains("unknown value reference 99")
    );
    let err = i.set(ScalarType::Integer, &[vr::u], &|_| 1.0).unwrap_err();
    assert!(
        err.message.contains("not a Integer variable"),
        "{}",
        err.message
    );
    // Atomic: one bad value in a batch stores none of them.
    assert!(
        i.set(ScalarType::Real, &[vr::u, vr::T], &|k| [0.3, -1.0][k])
            .is_err()
    );
    i.enter_initialization_mode().unwrap();
    assert_eq!(get(&mut i, vr::y), 0.0);
    i.exit_initialization_mode().unwrap();
    i.do_step(0.0, 0.5).unwrap();
    assert_eq!(get(&mut i, vr::y), 0.0, "u stayed 0");
}

#[test]
fn fixed_parameters_only_before_initialization_ends_tunable_ones_retune() {
    let mut i = running();
    assert!(
        set(&mut i, vr::y0, 1.0)
            .unwrap_err()
            .contains("fixed parameter")
    );
    set(&mut i, vr::T, 0.25).unwrap();
    assert!(
        set(&mut i, vr::T, 200.0)
            .unwrap_err()
            .contains("cross-check")
    );
    set(&mut i, vr::u, 1.0).unwrap();
    i.do_step(0.0, 0.25).unwrap();
    let exact = 1.0 - (-1.0f64).exp(); // T = 0.25 kept after the refused retune
    assert!((get(&mut i, vr::y) - exact).abs() < 1e-12);
}

#[test]
fn inconsistent_parameters_are_refused_at_exit_and_can_be_fixed() {
    let mut i = instance();
    set(&mut i, vr::y0, 6.0).unwrap();
    i.enter_initialization_mode().unwrap();
    let e = i.exit_initialization_mode().unwrap_err();
    assert!(e.message.contains("y0 = 6 must be <= 5"), "{}", e.message);
    assert_eq!(i.state(), State::InitializationMode);
    set(&mut i, vr::y0, 2.0).unwrap();
    i.exit_initialization_mode().unwrap();
    assert_eq!(get(&mut i, vr::y), 2.0);
}

#[test]
fn step_arguments_are_checked() {
    let mut i = running();
    for h in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert!(
            i.do_step(0.0, h)
                .unwrap_err()
                .message
                .contains("communicationStepSize")
        );
    }
    assert!(
        i.do_step(0.1, 0.1)
            .unwrap_err()
            .message
            .contains("does not match the FMU's time 0")
    );
    i.do_step(1e-12, 0.5).unwrap(); // rounding is tolerated
    assert!(
        i.do_step(0.5, 0.6)
            .unwrap_err()
            .message
            .contains("pass stopTime")
    );
    i.do_step(0.5, 0.5).unwrap();
    assert_eq!(i.state(), State::StepComplete);
}

#[test]
fn reset_restores_start_values_and_time() {
    let mut i = running();
    set(&mut i, vr::u, 1.0).unwrap();
    i.do_step(0.0, 0.5).unwrap();
    i.reset().unwrap();
    assert_eq!(i.state(), State::Instantiated);
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    assert_eq!(get(&mut i, vr::y), 0.0);
    assert_eq!(i.time(), 0.0);
}

#[test]
fn fmu_state_restores_everything_and_refuses_foreign_bytes() {
    let mut i = running();
    set(&mut i, vr::u, 1.0).unwrap();
    i.do_step(0.0, 0.2).unwrap();
    let saved = i.save_state().unwrap();
    i.do_step(0.2, 0.3).unwrap();
    let y_then = get(&mut i, vr::y);
    set(&mut i, vr::u, -3.0).unwrap();
    i.restore_state(&saved).unwrap();
    assert_eq!(i.time(), 0.2);
    i.do_step(0.2, 0.3).unwrap();
    assert_eq!(get(&mut i, vr::y).to_bits(), y_then.to_bits());
    let mut bad = saved.clone();
    bad[20] ^= 4;
    assert!(i.restore_state(&bad).is_err());
    assert!(i.restore_state(&saved[..10]).is_err());
    assert_eq!(
        get(&mut i, vr::y).to_bits(),
        y_then.to_bits(),
        "refused restore changed nothing"
    );
}

// ----- Boundaries a hostile importer probes -------------------------------

fn running_from(start: f64) -> Instance<Lag> {
    let mut i = instance();
    i.setup_experiment(None, start, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

/// The communication point's tolerance is bounded by the step, not by t:
/// at t = 1e15 the old 1e-9 t admitted a point 1e6 s ahead, which a sampled
/// model then caught up in one call. Rounding (a few ulp) still passes.
#[test]
fn the_communication_point_tolerance_scales_with_the_step_not_the_time() {
    let mut i = running_from(1e15);
    let e = i.do_step(1e15 + 1e6, 1.0).unwrap_err();
    assert!(
        e.message.contains("does not match the FMU's time 1e15"),
        "{}",
        e.message
    );
    let e = i.do_step(1e15 + 2.0, 1.0).unwrap_err();
    assert!(
        e.message.contains("currentCommunicationPoint"),
        "{}",
        e.message
    );
    i.do_step(1e15 + 0.125, 1.0).unwrap(); // one ulp off
    assert_eq!(i.time(), 1e15 + 1.125);
    // At ordinary times 1e-9 relative, as before; with a short step 0.1 % of h.
    let mut i = running();
    assert!(i.do_step(2e-9, 0.1).is_err());
    i.do_step(5e-10, 0.1).unwrap();
    let mut i = running_from(1e3);
    assert!(
        i.do_step(1e3 + 5e-7, 1e-4).is_err(),
        "1e-9 t, but more than 0.1 % of h"
    );
    i.do_step(1e3 + 5e-8, 1e-4).unwrap();
}

/// A step below the time resolution (t + h == t) would not advance time.
#[test]
fn a_step_below_the_time_resolution_is_refused() {
    let mut i = running_from(1e17);
    let e = i.do_step(1e17, 1.0).unwrap_err();
    assert_eq!(e.status, Status::Error);
    assert!(
        e.message.contains("below the time resolution at t = 1e17"),
        "{}",
        e.message
    );
    assert_eq!(i.state(), State::StepComplete, "refused, nothing changed");
    i.do_step(1e17, 16.0).unwrap();
    assert_eq!(i.time(), 1e17 + 16.0);
    // Nor may a step end at an infinite time.
    let mut i = running_from(1.7e308);
    let e = i.do_step(1.7e308, 1e308).unwrap_err();
    assert!(e.message.contains("infinite time"), "{}", e.message);
}

/// fmi2GetReal never hands out a non-finite value with fmi2OK: in
/// initialization mode exp(1000) is refused naming the variable, and
/// nothing is written; the finite ones can still be read.
#[test]
fn a_non_finite_value_is_never_handed_out() {
    let mut i = instance();
    set(&mut i, vr::u, 1000.0).unwrap();
    i.enter_initialization_mode().unwrap();
    let mut out = [7.0, 7.0];
    let e = i
        .get(ScalarType::Real, &[vr::y, vr::expu], &mut |k, x| out[k] = x)
        .unwrap_err();
    assert_eq!(e.status, Status::Error);
    assert!(
        e.message.contains("expu = inf is not a finite number"),
        "{}",
        e.message
    );
    assert_eq!(out, [7.0, 7.0]);
    assert_eq!(get(&mut i, vr::y), 0.0);
    // Leaving initialization mode with a non-finite output is refused too,
    // naming it; the instance stays in initialization mode.
    let e = i.exit_initialization_mode().unwrap_err();
    assert!(e.message.contains("expu = inf"), "{}", e.message);
    assert_eq!(i.state(), State::InitializationMode);
    set(&mut i, vr::u, 1.0).unwrap();
    i.exit_initialization_mode().unwrap();
    assert_eq!(get(&mut i, vr::expu), 1f64.exp());
    // After initialization an input that overflows exp(u) is refused at get.
    set(&mut i, vr::u, 800.0).unwrap();
    assert!(
        i.get(ScalarType::Real, &[vr::expu], &mut |_, _| ())
            .is_err()
    );
    assert_eq!(i.state(), State::StepComplete);
}

/// A tolerance where double precision cannot follow is clamped, with a warning.
#[test]
fn a_meaningless_tolerance_is_clamped_with_a_warning() {
    let mut i = instance();
    let e = i.setup_experiment(Some(1e-300), 0.0, None).unwrap_err();
    assert_eq!(e.status, Status::Warning);
    assert!(
        e.message.contains("tolerance = 1e-300") && e.message.contains("using 1e-14"),
        "{}",
        e.message
    );
    let e = i.setup_experiment(Some(1e300), 0.0, None).unwrap_err();
    assert!(e.message.contains("using 0.1"), "{}", e.message);
    assert_eq!(
        i.setup_experiment(Some(1e-8), 0.0, None).unwrap(),
        Status::Ok
    );
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
}

/// Sealed bytes (valid header and checksum) of a hand-written Lag state:
/// mode `state`, t = 0, the start values changed by `edit`, and the model
/// state `y` if given.
fn crafted_state(state: State, edit: impl Fn(&mut Values), y: Option<f64>) -> Vec<u8> {
    let md = Lag::description();
    let mut values = crate::values::Table::new(&md).start_values();
    edit(&mut values);
    let mut w = StateWriter::default();
    w.u64(state as u64);
    w.f64(0.0);
    w.f64(0.0);
    w.bool(false);
    w.f64(0.0);
    w.bool(false);
    w.f64(0.0);
    w.f64s(values.as_slice());
    w.bool(y.is_some());
    if let Some(y) = y {
        let mut inner = StateWriter::default();
        inner.f64(y);
        w.bytes(&inner.into_bytes());
    }
    crate::snapshot::seal(&md.guid(), &w.into_bytes())
}

/// A restored FMU state passes the checks a set does (finite, range,
/// integer, Boolean) and the outputs it gives must be finite; otherwise it
/// is refused with the reason and the instance is as it was.
#[test]
fn a_restored_state_is_checked_like_set_values() {
    let mut i = running();
    set(&mut i, vr::u, 1.0).unwrap();
    i.do_step(0.0, 0.2).unwrap();
    let y = get(&mut i, vr::y);
    let ok = crafted_state(State::StepComplete, |_| (), Some(0.5));
    for (bytes, why) in [
        (
            crafted_state(State::InitializationMode, |v| v.set(vr::u, f64::NAN), None),
            "u = NaN is not a finite number",
        ),
        (
            crafted_state(State::Instantiated, |v| v.set(vr::T, -1.0), None),
            "T = -1 is out of range: must be > 0",
        ),
        (
            crafted_state(State::Instantiated, |v| v.set(vr::y0, 1e300), None),
            "y0 = 1e300 is out of range",
        ),
        (
            crafted_state(State::Instantiated, |v| v.set(vr::on, 0.5), None),
            "on = 0.5 is not a Boolean",
        ),
        (
            crafted_state(State::StepComplete, |_| (), Some(f64::NAN)),
            "FMU state gives y = NaN",
        ),
        (
            crafted_state(State::StepComplete, |v| v.set(vr::u, 800.0), Some(0.5)),
            "FMU state gives expu = inf",
        ),
        (
            crafted_state(State::StepComplete, |v| v.set(vr::y0, 6.0), Some(0.5)),
            "y0 = 6 must be <= 5",
        ),
    ] {
        let e = i.restore_state(&bytes).unwrap_err();
        assert_eq!(e.status, Status::Error);
        assert!(e.message.contains(why), "{why}: {}", e.message);
        assert_eq!(
            (i.state(), i.time(), get(&mut i, vr::y)),
            (State::StepComplete, 0.2, y)
        );
    }
    i.restore_state(&ok).unwrap();
    assert_eq!((i.time(), get(&mut i, vr::y)), (0.0, 0.5));
}
