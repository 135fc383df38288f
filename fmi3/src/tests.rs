//! The FMI 3.0 boundary on the first-order lag of `fmu_core::lag` (the
//! model the FMI 2.0 boundary is tested on): every cell of the state table,
//! the checks of the arguments, FMU state. (The two APIs side by side:
//! fmu-testing's tests.)

use std::ffi::CString;
use std::ptr;

use fmu_core::Model;
use fmu_core::lag::{Lag, vr};
use fmu_core::state::{Rule, State};

use crate::ffi::*;
use crate::harness::*;
use crate::state_machine::Call;
use crate::types::*;

fmu_core::model_hook!(Lag);

/// An instance of the lag in `state`, reached through the C API only.
fn in_state(state: State) -> Fmu3 {
    let fmu = Fmu3::of::<Lag>();
    let steady = |s| assert_eq!(s, OK);
    match state {
        State::Instantiated => {}
        State::InitializationMode => steady(fmu.enter(None, 0.0, None)),
        State::StepComplete | State::StepFailed | State::Terminated | State::Error => {
            steady(fmu.enter(None, 0.0, None));
            steady(fmu.exit());
            match state {
                // Lag discards steps longer than 1e6 s.
                State::StepFailed => assert_eq!(fmu.step(0.0, 2e6), (DISCARD, 0.0)),
                State::Terminated => steady(fmu.terminate()),
                // exp(800) overflows the output expu: an error of the step.
                State::Error => {
                    steady(fmu.set(&[vr::u], &[800.0]));
                    assert_eq!(fmu.step(0.0, 0.1).0, ERROR);
                }
                _ => {}
            }
        }
        State::Fatal => unreachable!("not a state of the table"),
    }
    fmu
}

/// Make the call of `call` (a function of its group) with sound arguments.
fn make(fmu: &Fmu3, call: Call) -> fmi3Status {
    let (vrs, mut out) = ([vr::y], [0.0]);
    fmu.with(|c| unsafe {
        // SAFETY: `c` is live and every pointer has its true length.
        match call {
            Call::SetDebugLogging => fmi3SetDebugLogging(c, false, 0, ptr::null()),
            Call::EnterInitializationMode => {
                fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            }
            Call::ExitInitializationMode => fmi3ExitInitializationMode(c),
            Call::Terminate => fmi3Terminate(c),
            Call::Reset => fmi3Reset(c),
            Call::Get => fmi3GetFloat64(c, vrs.as_ptr(), 1, out.as_mut_ptr(), 1),
            Call::Set => fmi3SetFloat64(c, [vr::u].as_ptr(), 1, [0.1].as_ptr(), 1),
            Call::FmuState => {
                let mut s = ptr::null_mut();
                let got = fmi3GetFMUState(c, &mut s);
                fmi3FreeFMUState(c, &mut s);
                got
            }
            Call::Derivatives => fmi3GetDirectionalDerivative(
                c,
                vrs.as_ptr(),
                1,
                [vr::u].as_ptr(),
                1,
                [1.0].as_ptr(),
                1,
                out.as_mut_ptr(),
                1,
            ),
            Call::GetOutputDerivatives => {
                fmi3GetOutputDerivatives(c, vrs.as_ptr(), 1, [1].as_ptr(), out.as_mut_ptr(), 1)
            }
            Call::DoStep => fmu.step(0.0, 0.1).0,
            Call::EnterConfigurationMode => fmi3EnterConfigurationMode(c),
            Call::ExitConfigurationMode => fmi3ExitConfigurationMode(c),
            Call::EnterEventMode => fmi3EnterEventMode(c),
            Call::EnterStepMode => fmi3EnterStepMode(c),
            Call::Dependencies => {
                let mut n = 0;
                fmi3GetNumberOfVariableDependencies(c, vr::y, &mut n)
            }
            Call::Clocks => fmi3SetIntervalDecimal(c, vrs.as_ptr(), 1, [1.0].as_ptr()),
            Call::OtherInterface => fmi3SetTime(c, 0.0),
        }
    })
}

/// The states of the table (Fatal is tested on its own).
const STATES: &[State] = State::ALL.split_last().expect("states").1;

/// Every (call, state) cell: a call the table forbids is refused as an
/// illegal call sequence and changes nothing; an allowed one is not.
#[test]
fn every_cell_of_the_state_table() {
    for call in Call::ALL {
        for &state in STATES {
            let fmu = in_state(state);
            let n = fmu.messages().len();
            let status = make(&fmu, call);
            let said = fmu.since(n).join(" | ");
            let illegal = said.contains("illegal call sequence");
            assert_eq!(
                illegal,
                !call.allowed_in(state),
                "{call:?} in {state:?}: {status} {said}"
            );
            if illegal {
                assert_eq!(status, ERROR, "{call:?} in {state:?}");
                // Nothing changed: the same cell refuses again.
                assert_eq!(make(&fmu, call), ERROR, "{call:?} in {state:?}");
            } else if matches!(
                call,
                Call::Derivatives
                    | Call::GetOutputDerivatives
                    | Call::EnterConfigurationMode
                    | Call::Dependencies
                    | Call::Clocks
                    | Call::OtherInterface
            ) {
                assert_eq!(status, ERROR, "{call:?} in {state:?}");
                assert!(
                    said.contains("not supported"),
                    "{call:?} in {state:?}: {said}"
                );
            }
        }
    }
}

#[test]
fn the_table_is_fmi3_co_simulation_without_event_mode() {
    // Spot checks against FMI 3.0 §4.2 where it differs from FMI 2.0 or is easy to get wrong.
    assert!(Call::Terminate.allowed_in(State::StepFailed));
    assert!(!Call::Terminate.allowed_in(State::InitializationMode));
    assert!(!Call::DoStep.allowed_in(State::StepFailed));
    assert_eq!(Call::EnterEventMode.allowed(), 0);
    assert_eq!(Call::EnterStepMode.allowed(), 0);
    assert!(!Call::Set.allowed_in(State::Terminated));
    assert!(Call::Get.allowed_in(State::Error));
}

#[test]
fn a_fatal_instance_only_frees() {
    let fmu = in_state(State::StepComplete);
    assert_eq!(fmu.set(&[vr::u], &[2e6]), OK);
    assert_eq!(fmu.step(0.0, 0.1).0, FATAL);
    assert!(fmu.since(0).join(" ").contains("internal error"));
    for call in Call::ALL {
        let n = fmu.messages().len();
        assert_eq!(make(&fmu, call), FATAL, "{call:?}");
        assert!(
            fmu.since(n).join(" ").contains("only fmi3FreeInstance"),
            "{call:?}"
        );
    }
}

#[test]
fn instantiation_checks_token_and_flags() {
    let token = CString::new(Lag::description().guid()).unwrap();
    let wrong = instantiate_with(c"{00000000-0000-0000-0000-000000000000}", false, &[]).err();
    assert!(
        wrong
            .unwrap()
            .join(" ")
            .contains("wrong instantiationToken")
    );
    let event = instantiate_with(&token, true, &[]).err().unwrap();
    assert!(event.join(" ").contains("hasEventMode=false"), "{event:?}");
    let intermediate = instantiate_with(&token, false, &[vr::y]).err().unwrap();
    assert!(
        intermediate
            .join(" ")
            .contains("providesIntermediateUpdate=false")
    );
    // SAFETY: NULL strings are refused, not read.
    let null = unsafe {
        fmi3InstantiateCoSimulation(
            ptr::null(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            false,
            false,
            ptr::null(),
            0,
            ptr::null_mut(),
            None,
            None,
        )
    };
    assert!(null.is_null());
    // SAFETY: as above; the other interfaces always give NULL.
    unsafe {
        let me = fmi3InstantiateModelExchange(
            c"x".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            false,
            false,
            ptr::null_mut(),
            None,
        );
        assert!(me.is_null());
    }
}

#[test]
fn null_and_foreign_handles_are_errors_not_crashes() {
    // SAFETY: the handles are refused without being read.
    unsafe {
        assert_eq!(fmi3Terminate(ptr::null_mut()), ERROR);
        let mut x = 0u64;
        assert_eq!(fmi3Reset((&mut x as *mut u64).cast()), ERROR);
        fmi3FreeInstance(ptr::null_mut());
    }
    let fmu = in_state(State::StepComplete);
    let n = fmu.messages().len();
    // SAFETY: NULL out-pointers are refused before anything is written.
    let s = fmu.with(|c| unsafe {
        let mut b = false;
        fmi3DoStep(
            c,
            0.0,
            0.1,
            false,
            &mut b,
            ptr::null_mut(),
            &mut b,
            ptr::null_mut(),
        )
    });
    assert_eq!(s, ERROR);
    assert!(
        fmu.since(n)
            .join(" ")
            .contains("terminateSimulation is NULL")
    );
    assert_eq!(fmu.get1(vr::y), 0.0, "the refused step did not run");
    let mut freed = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut freed), OK);
    let stale = freed;
    assert_eq!(fmu.free_state(&mut freed), OK);
    assert_eq!(fmu.set_state(stale), ERROR, "a freed state is refused");
    assert_eq!(fmu.set_state(ptr::null_mut()), ERROR);
}

#[test]
fn n_values_must_match_the_variables() {
    let fmu = in_state(State::StepComplete);
    let mut out = [0.0; 3];
    for n in [0, 1, 3] {
        let before = fmu.messages().len();
        assert_eq!(
            fmu.get_n(&[vr::y, vr::u], &mut out, n),
            ERROR,
            "nValues = {n}"
        );
        let expected = match n {
            3 => format!("nValues = {n}, but the 2 value references hold 2"),
            _ => format!("nValueReferences = 2 > nValues = {n}"),
        };
        assert!(fmu.since(before).join(" ").contains(&expected), "{n}");
        assert_eq!(fmu.set_n(&[vr::u, vr::T], &[0.1, 0.2, 0.3], n), ERROR);
    }
    assert_eq!(fmu.get_n(&[vr::y, vr::u], &mut out, 2), OK);
    // NULL arrays only with nothing to hold.
    // SAFETY: NULL with length 0 is the empty array.
    let empty = fmu.with(|c| unsafe { fmi3GetFloat64(c, ptr::null(), 0, ptr::null_mut(), 0) });
    assert_eq!(empty, OK);
    let null = fmu.with(|c| unsafe { fmi3GetFloat64(c, [vr::y].as_ptr(), 1, ptr::null_mut(), 1) });
    assert_eq!(null, ERROR);
}

#[test]
fn types_are_checked_and_time_is_the_independent_variable() {
    let fmu = in_state(State::StepComplete);
    let time = modeldesc::xml3::TIME_VALUE_REFERENCE;
    fmu.steps(0.0, 3, 0.25);
    assert_eq!(fmu.get(&[time, vr::y]).unwrap()[0], 0.75);
    let n = fmu.messages().len();
    assert_eq!(fmu.set(&[time], &[1.0]), ERROR);
    assert!(fmu.since(n).join(" ").contains("independent variable"));
    assert_eq!(fmu.set_int32(&[vr::u], &[1]), ERROR, "u is a Float64");
    assert_eq!(fmu.get_int64(&[vr::on]), Err(ERROR), "on is a Boolean");
    assert!(fmu.since(n).join(" ").contains("is not a Int64 variable"));
    // Any non-zero byte is true; the stored value is exactly 1.
    assert_eq!(fmu.set_boolean_bytes(&[vr::on], &[2]), OK);
    assert_eq!(fmu.get_boolean(&[vr::on]), Ok(vec![true]));
    assert_eq!(fmu.set_boolean_bytes(&[vr::on], &[0]), OK);
    assert_eq!(fmu.get_boolean(&[vr::on]), Ok(vec![false]));
    // Types no variable has refuse every value reference.
    let mut x = [0i8];
    // SAFETY: true lengths.
    let s = fmu.with(|c| unsafe { fmi3GetInt8(c, [vr::y].as_ptr(), 1, x.as_mut_ptr(), 1) });
    assert_eq!(s, ERROR);
}

#[test]
fn bad_values_and_steps_are_refused_like_fmi2() {
    let fmu = in_state(State::Instantiated);
    let n = fmu.messages().len();
    assert_eq!(fmu.set(&[vr::T], &[-1.0]), ERROR);
    assert_eq!(fmu.set(&[vr::u], &[f64::NAN]), ERROR);
    assert!(fmu.since(n).join(" ").contains("refused"));
    assert_eq!(fmu.enter(Some(1e-6), f64::NAN, None), ERROR);
    assert_eq!(fmu.enter(None, 0.0, Some(-1.0)), ERROR);
    // A meaningless tolerance is clamped with a warning, and initialization goes on.
    assert_eq!(fmu.enter(Some(1e-300), 0.0, Some(1.0)), WARNING);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.step(0.5, 0.1).0, ERROR, "not the FMU's time");
    assert_eq!(fmu.step(0.0, 2.0).0, ERROR, "past the stop time");
    assert_eq!(fmu.step(0.0, f64::NAN).0, ERROR);
    assert_eq!(fmu.steps(0.0, 2, 0.5), 1.0);
}

#[test]
fn fmu_state_round_trip_and_bad_blobs() {
    let fmu = in_state(State::StepComplete);
    assert_eq!(fmu.set(&[vr::u], &[1.0]), OK);
    fmu.steps(0.0, 4, 0.1);
    let mut s = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut s), OK);
    let bytes = fmu.serialize(s).unwrap();
    let after = |f: &Fmu3| {
        f.steps(0.4, 5, 0.1);
        f.get1(vr::y).to_bits()
    };
    let first = after(&fmu);
    assert_eq!(fmu.set_state(s), OK);
    assert_eq!(after(&fmu), first, "restored bit for bit");
    let other = Fmu3::of::<Lag>();
    let mut s2 = ptr::null_mut();
    assert_eq!(other.deserialize(&bytes, &mut s2), OK);
    assert_eq!(other.set_state(s2), OK);
    assert_eq!(
        after(&other),
        first,
        "deserialized in a fresh instance, bit for bit"
    );
    for (i, bad) in [bytes[..bytes.len() - 1].to_vec(), vec![], {
        let mut b = bytes.clone();
        b[20] ^= 1;
        b
    }]
    .iter()
    .enumerate()
    {
        let n = other.messages().len();
        let mut slot = ptr::null_mut();
        assert_eq!(other.deserialize(bad, &mut slot), ERROR, "blob {i}");
        assert!(slot.is_null());
        assert!(other.since(n).join(" ").contains("FMU state"), "blob {i}");
    }
    let mut small = vec![0u8; bytes.len() - 1];
    // SAFETY: the buffer holds the size passed.
    let s_small =
        fmu.with(|c| unsafe { fmi3SerializeFMUState(c, s, small.as_mut_ptr(), small.len()) });
    assert_eq!(s_small, ERROR);
    assert_eq!(fmu.free_state(&mut s), OK);
    assert_eq!(other.free_state(&mut s2), OK);
}

#[test]
fn messages_go_to_the_fmi3_callback_with_their_category() {
    let fmu = Fmu3::of::<Lag>();
    assert_eq!(fmu.set(&[vr::T], &[-1.0]), ERROR);
    let (status, category, text) = fmu.messages().pop().unwrap();
    assert_eq!((status, category.as_str()), (ERROR, "logStatusError"));
    assert!(text.starts_with("fmi3SetFloat64: refused: T"), "{text}");
    assert_eq!(fmu.debug_logging(true, &[c"nonsense"]), ERROR);
    assert_eq!(fmu.debug_logging(true, &[c"logAll"]), OK);
    let n = fmu.messages().len();
    assert_eq!(fmu.reset(), OK);
    assert_eq!(fmu.since(n), vec!["fmi3Reset: Ok".to_string()]);
}

/// A caller that says it passes more value references than values is
/// refused before either array is read: the one-element arrays below are
/// never read past (before, nValueReferences = 10^6 read 10^6 references).
/// A length beyond any array (2^24) is refused by both APIs.
#[test]
fn more_references_than_values_are_refused_before_reading() {
    let fmu = in_state(State::StepComplete);
    let (vrs, mut out) = ([vr::y], [0.0]);
    let n = fmu.messages().len();
    // SAFETY: the lengths are lies on purpose; the FMU refuses them unread.
    let got =
        fmu.with(|c| unsafe { fmi3GetFloat64(c, vrs.as_ptr(), 1_000_000, out.as_mut_ptr(), 1) });
    assert_eq!(got, ERROR);
    assert!(
        fmu.since(n)
            .join(" ")
            .contains("nValueReferences = 1000000 > nValues = 1"),
        "{:?}",
        fmu.since(n)
    );
    // SAFETY: as above.
    let set = fmu.with(|c| unsafe { fmi3SetFloat64(c, vrs.as_ptr(), 2, [1.0].as_ptr(), 1) });
    assert_eq!(set, ERROR);
    let huge = fmu_core::pointers::MAX_ARRAY_LENGTH + 1;
    // SAFETY: as above.
    let got =
        fmu.with(|c| unsafe { fmi3GetFloat64(c, vrs.as_ptr(), huge, out.as_mut_ptr(), huge) });
    assert_eq!(got, ERROR);
    assert!(fmu.since(n).join(" ").contains("beyond any array"));
    assert_eq!(out, [0.0], "nothing was written");
    assert_eq!(
        fmu.get_n(&[vr::y], &mut out, 1),
        OK,
        "the instance is unchanged"
    );
}

/// FreeInstance frees the FMU states the instance wrote (FMI 2.0 and 3.0:
/// all memory the FMU allocated); a state used after that is refused, not
/// read. States of a live instance can still be used by another one.
#[test]
fn free_instance_frees_its_fmu_states_and_they_are_refused_after() {
    let (a, b) = (in_state(State::StepComplete), in_state(State::StepComplete));
    let mut states = vec![ptr::null_mut(); 100];
    for s in &mut states {
        assert_eq!(a.get_state(s), OK);
    }
    assert_eq!(b.set_state(states[0]), OK, "a live instance's state");
    drop(a);
    for &s in &states {
        let n = b.messages().len();
        assert_eq!(b.set_state(s), ERROR);
        assert!(b.since(n).join(" ").contains("already freed"));
        let mut slot = s;
        assert_eq!(
            b.free_state(&mut slot),
            ERROR,
            "freed once, with the instance"
        );
    }
}

/// Echoed input is cut at a stated length with its control characters
/// escaped: a 1 MB token with newlines and escape sequences gives one short line.
#[test]
fn a_wrong_token_is_echoed_short_and_escaped() {
    let token = format!("\n\u{1b}[2J{}", "x".repeat(1 << 20));
    let token = CString::new(token).unwrap();
    let log = instantiate_with(&token, false, &[]).err().unwrap();
    let line = log.join(" ");
    assert!(line.contains("wrong instantiationToken"), "{line}");
    assert!(line.starts_with("fmi3InstantiateCoSimulation: "), "{line}");
    assert!(line.len() < 400, "{} bytes", line.len());
    assert!(!line.chars().any(char::is_control), "{line}");
    assert!(line.contains("\\n\\u{1b}[2J") && line.contains("(1048581 characters)"));
}

/// A failed step leaves the time at the last successful one (FMI 3.0's
/// lastSuccessfulTime and `time`; FMI 2.0 reads the same `Instance::time`).
#[test]
fn an_error_step_does_not_advance_time() {
    let fmu = in_state(State::StepComplete);
    fmu.steps(0.0, 2, 0.25);
    assert_eq!(fmu.set(&[vr::u], &[800.0]), OK);
    assert_eq!(fmu.step(0.5, 0.1), (ERROR, 0.5));
    let time = modeldesc::xml3::TIME_VALUE_REFERENCE;
    assert_eq!(fmu.get(&[time]), Ok(vec![0.5]));
}
