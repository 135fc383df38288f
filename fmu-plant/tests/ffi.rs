//! CranePlant through its exported `extern "C"` functions, called from Rust
//! (the README's "exported C functions called from Rust" tests): the state
//! machine, NULL and foreign pointers,
//! value references, step arguments, FMU state, independence of instances.
//!
//! No logger is passed (`functions.logger = NULL`, which the library allows):
//! a variadic `fmi2CallbackLogger` cannot be defined in stable Rust, and
//! passing a non-variadic function in its place would be undefined
//! behaviour. These tests check statuses; the messages are checked by the C
//! test (`tests/c/run`) and by pytest through fmpy's logger.
//!
//! All `unsafe` is in `fmi2::harness::Fmu` and the two raw-call helpers below.

use std::ffi::{CStr, CString};
use std::ptr;

use fmi2::ffi::*;
use fmi2::harness::{Fmu, callbacks};
use fmi2::types::*;
use fmu_core::Model;
use fmu_plant::{CranePlant, vr};

const OK: fmi2Status = 0;
const DISCARD: fmi2Status = 2;
const ERROR: fmi2Status = 3;

fn new() -> Fmu {
    Fmu::of::<CranePlant>()
}

fn running() -> Fmu {
    Fmu::running::<CranePlant>()
}

fn guid() -> CString {
    CString::new(CranePlant::description().guid()).expect("no NUL in a GUID")
}

fn outputs(fmu: &Fmu) -> Vec<f64> {
    // The Real outputs of both variants (without f_contact, f_stop, n_steps).
    let both = [
        vr::xp,
        vr::pLe,
        vr::aL,
        vr::xL,
        vr::vp,
        vr::vL,
        vr::p1,
        vr::p2,
        vr::xv,
    ];
    fmu.get(&both).expect("outputs")
}

fn bits(xs: &[f64]) -> Vec<u64> {
    xs.iter().map(|x| x.to_bits()).collect()
}

// ----- Instantiation --------------------------------------------------------

#[test]
fn version_and_platform() {
    // SAFETY: both return pointers to static NUL-terminated strings.
    let (version, platform) = unsafe {
        (
            CStr::from_ptr(fmi2GetVersion()),
            CStr::from_ptr(fmi2GetTypesPlatform()),
        )
    };
    assert_eq!(version, c"2.0");
    assert_eq!(platform, c"default");
}

#[test]
fn wrong_guid_type_or_missing_arguments_give_null() {
    let g = guid();
    assert!(Fmu::instantiate(c"p", FMI2_CO_SIMULATION, &g).is_some());
    assert!(
        Fmu::instantiate(
            c"p",
            FMI2_CO_SIMULATION,
            c"{00000000-0000-0000-0000-000000000000}"
        )
        .is_none()
    );
    assert!(Fmu::instantiate(c"p", FMI2_CO_SIMULATION, c"").is_none());
    let mut braces_off = g.to_str().unwrap().to_string();
    braces_off.retain(|c| c != '{' && c != '}');
    let braces_off = CString::new(braces_off).unwrap();
    assert!(Fmu::instantiate(c"p", FMI2_CO_SIMULATION, &braces_off).is_none());
    assert!(Fmu::instantiate(c"p", FMI2_MODEL_EXCHANGE, &g).is_none());
    assert!(Fmu::instantiate(c"p", 7, &g).is_none());
    assert!(Fmu::instantiate(c"p", -1, &g).is_none());
    let functions = callbacks();
    // SAFETY: every pointer is NULL or a valid NUL-terminated string / callback struct.
    let made = unsafe {
        [
            fmi2Instantiate(
                ptr::null(),
                FMI2_CO_SIMULATION,
                g.as_ptr(),
                ptr::null(),
                &*functions,
                0,
                0,
            ),
            fmi2Instantiate(
                c"p".as_ptr(),
                FMI2_CO_SIMULATION,
                ptr::null(),
                ptr::null(),
                &*functions,
                0,
                0,
            ),
            fmi2Instantiate(
                c"p".as_ptr(),
                FMI2_CO_SIMULATION,
                g.as_ptr(),
                ptr::null(),
                ptr::null(),
                0,
                0,
            ),
            // Not UTF-8.
            fmi2Instantiate(
                c"\xff".as_ptr(),
                FMI2_CO_SIMULATION,
                g.as_ptr(),
                ptr::null(),
                &*functions,
                0,
                0,
            ),
        ]
    };
    assert!(made.iter().all(|c| c.is_null()), "{made:?}");
}

// ----- State machine ----------------------------------------------------------

/// The states of FMI 2.0 §4.2.4 this model can be driven into through the API.
#[derive(Clone, Copy, Debug, PartialEq)]
enum S {
    Instantiated,
    Initialization,
    StepComplete,
    Terminated,
}

const STATES: [S; 4] = [
    S::Instantiated,
    S::Initialization,
    S::StepComplete,
    S::Terminated,
];

fn in_state(s: S) -> Fmu {
    let fmu = new();
    if s == S::Instantiated {
        return fmu;
    }
    assert_eq!(fmu.setup(0.0, Some(1.0)), OK);
    assert_eq!(fmu.enter(), OK);
    if s == S::Initialization {
        return fmu;
    }
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    if s == S::StepComplete {
        return fmu;
    }
    assert_eq!(fmu.terminate(), OK);
    fmu
}

/// Each function in each state, with valid arguments: the status the standard's
/// state machine gives (allowed → its normal result, not allowed → fmi2Error).
#[test]
fn every_call_in_every_state() {
    use S::*;
    type Call = fn(&Fmu) -> fmi2Status;
    let all = &STATES[..];
    // (name, call, the states it is allowed in, its status when allowed)
    let table: Vec<(&str, Call, &[S], fmi2Status)> = vec![
        (
            "fmi2SetDebugLogging",
            |f| f.debug_logging(true, &[c"logAll"]),
            all,
            OK,
        ),
        (
            "fmi2SetupExperiment",
            |f| f.setup(0.0, None),
            &[Instantiated],
            OK,
        ),
        (
            "fmi2EnterInitializationMode",
            Fmu::enter,
            &[Instantiated],
            OK,
        ),
        (
            "fmi2ExitInitializationMode",
            Fmu::exit,
            &[Initialization],
            OK,
        ),
        ("fmi2Terminate", Fmu::terminate, &[StepComplete], OK),
        ("fmi2Reset", Fmu::reset, all, OK),
        (
            "fmi2GetReal",
            |f| f.get_into(&[vr::xp, vr::A1, vr::u], &mut [0.0; 3]),
            &[Initialization, StepComplete, Terminated],
            OK,
        ),
        (
            "fmi2SetReal (input)",
            |f| f.set(&[vr::u], &[0.25]),
            &[Instantiated, Initialization, StepComplete],
            OK,
        ),
        (
            "fmi2SetReal (fixed parameter)",
            |f| f.set(&[vr::A1], &[1e-2]),
            &[Instantiated, Initialization],
            OK,
        ),
        (
            "fmi2SetReal (tunable parameter)",
            |f| f.set(&[vr::M2], &[3e4]),
            &[Instantiated, Initialization, StepComplete],
            OK,
        ),
        (
            "fmi2GetInteger (none)",
            |f| f.get_integer(&[]),
            &[Initialization, StepComplete, Terminated],
            OK,
        ),
        (
            "fmi2GetBoolean (none)",
            |f| f.get_boolean(&[]),
            &[Initialization, StepComplete, Terminated],
            OK,
        ),
        (
            "fmi2GetString (none)",
            |f| f.get_string(&[]),
            &[Initialization, StepComplete, Terminated],
            OK,
        ),
        (
            "fmi2SetInteger (none)",
            |f| f.set_integer(&[], &[]),
            &[Instantiated, Initialization, StepComplete],
            OK,
        ),
        (
            "fmi2SetBoolean (none)",
            |f| f.set_boolean(&[], &[]),
            &[Instantiated, Initialization, StepComplete],
            OK,
        ),
        (
            "fmi2SetString (none)",
            |f| f.set_string(&[]),
            &[Instantiated, Initialization, StepComplete],
            OK,
        ),
        (
            "fmi2GetFMUstate + fmi2FreeFMUstate",
            |f| {
                let mut s = ptr::null_mut();
                let got = f.get_state(&mut s);
                if got == OK {
                    assert_eq!(f.free_state(&mut s), OK);
                }
                got
            },
            all,
            OK,
        ),
        ("fmi2DoStep", |f| f.step(1e-3, 1e-3), &[StepComplete], OK),
        ("fmi2CancelStep", Fmu::cancel, &[], OK),
        (
            "fmi2GetStatus (fmi2DoStepStatus)",
            Fmu::status,
            &[StepComplete, Terminated],
            DISCARD,
        ),
        (
            "fmi2GetBooleanStatus (fmi2Terminated)",
            Fmu::boolean_status,
            &[StepComplete, Terminated],
            OK,
        ),
        (
            "fmi2GetRealStatus (fmi2LastSuccessfulTime)",
            |f| f.last_time().err().unwrap_or(OK),
            &[StepComplete, Terminated],
            OK,
        ),
        // Not offered (capability flags false): an error wherever they are called.
        (
            "fmi2GetDirectionalDerivative",
            |f| f.directional_derivative(vr::xp, vr::u),
            &[],
            OK,
        ),
        (
            "fmi2SetRealInputDerivatives",
            |f| f.input_derivatives(vr::u),
            &[],
            OK,
        ),
        (
            "fmi2GetRealOutputDerivatives",
            |f| f.output_derivatives(vr::xp),
            &[],
            OK,
        ),
    ];
    let mut wrong = Vec::new();
    for (name, call, allowed, when_allowed) in &table {
        for s in STATES {
            let fmu = in_state(s);
            let want = if allowed.contains(&s) {
                *when_allowed
            } else {
                ERROR
            };
            let got = call(&fmu);
            if got != want {
                wrong.push(format!("{name} in {s:?}: {got}, expected {want}"));
            }
        }
    }
    assert!(wrong.is_empty(), "\n{}", wrong.join("\n"));
}

#[test]
fn a_refused_call_leaves_the_state_as_it_was() {
    let fmu = in_state(S::Initialization);
    assert_eq!(fmu.step(0.0, 1e-3), ERROR);
    assert_eq!(fmu.terminate(), ERROR);
    assert_eq!(fmu.exit(), OK, "still in initialization mode");
    assert_eq!(fmu.step(0.0, 1e-3), OK);
}

#[test]
fn reset_from_every_state_gives_start_values_and_time() {
    let start = in_state(S::Initialization)
        .get(&[vr::u, vr::M2, vr::xp0, vr::xp])
        .unwrap();
    for s in STATES {
        let fmu = in_state(s);
        if s != S::Terminated {
            assert_eq!(fmu.set(&[vr::u], &[0.7]), OK);
        }
        assert_eq!(fmu.reset(), OK, "{s:?}");
        assert_eq!(fmu.set(&[vr::M2, vr::xp0], &[2e4, 0.2]), OK);
        assert_eq!(fmu.reset(), OK, "reset of a reset instance");
        assert_eq!(fmu.setup(0.0, None), OK);
        assert_eq!(fmu.enter(), OK);
        assert_eq!(
            bits(&fmu.get(&[vr::u, vr::M2, vr::xp0, vr::xp]).unwrap()),
            bits(&start)
        );
        assert_eq!(fmu.exit(), OK);
        assert_eq!(fmu.last_time(), Ok(0.0));
        assert_eq!(fmu.step(0.0, 1e-3), OK, "time starts again at 0 ({s:?})");
    }
}

// ----- Pointers -----------------------------------------------------------------

/// Every function with a NULL instance: fmi2Error, nothing happens.
#[test]
fn a_null_instance_is_an_error_everywhere() {
    let c: fmi2Component = ptr::null_mut();
    let (vr, mut x, mut i, mut s) = ([vr::xp], [0.0], [0], [ptr::null()]);
    let mut state: fmi2FMUstate = ptr::null_mut();
    let mut n = 0usize;
    let mut st = 0;
    let byte = [0 as fmi2Byte; 1];
    // SAFETY: every pointer is NULL or points to live locals of the right
    // size; the functions refuse a NULL instance before touching anything else.
    let statuses = unsafe {
        fmi2FreeInstance(c);
        [
            fmi2SetDebugLogging(c, 1, 0, ptr::null()),
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2EnterInitializationMode(c),
            fmi2ExitInitializationMode(c),
            fmi2Terminate(c),
            fmi2Reset(c),
            fmi2GetReal(c, vr.as_ptr(), 1, x.as_mut_ptr()),
            fmi2GetInteger(c, vr.as_ptr(), 1, i.as_mut_ptr()),
            fmi2GetBoolean(c, vr.as_ptr(), 1, i.as_mut_ptr()),
            fmi2GetString(c, vr.as_ptr(), 1, s.as_mut_ptr()),
            fmi2SetReal(c, vr.as_ptr(), 1, x.as_ptr()),
            fmi2SetInteger(c, vr.as_ptr(), 1, i.as_ptr()),
            fmi2SetBoolean(c, vr.as_ptr(), 1, i.as_ptr()),
            fmi2SetString(c, vr.as_ptr(), 1, s.as_ptr()),
            fmi2GetFMUstate(c, &mut state),
            fmi2SetFMUstate(c, state),
            fmi2FreeFMUstate(c, &mut state),
            fmi2SerializedFMUstateSize(c, state, &mut n),
            fmi2SerializeFMUstate(c, state, ptr::null_mut(), 0),
            fmi2DeSerializeFMUstate(c, byte.as_ptr(), 1, &mut state),
            fmi2GetDirectionalDerivative(
                c,
                vr.as_ptr(),
                1,
                vr.as_ptr(),
                1,
                x.as_ptr(),
                x.as_mut_ptr(),
            ),
            fmi2SetRealInputDerivatives(c, vr.as_ptr(), 1, i.as_ptr(), x.as_ptr()),
            fmi2GetRealOutputDerivatives(c, vr.as_ptr(), 1, i.as_ptr(), x.as_mut_ptr()),
            fmi2DoStep(c, 0.0, 1e-3, 0),
            fmi2CancelStep(c),
            fmi2GetStatus(c, FMI2_DO_STEP_STATUS, &mut st),
            fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, x.as_mut_ptr()),
            fmi2GetIntegerStatus(c, FMI2_DO_STEP_STATUS, i.as_mut_ptr()),
            fmi2GetBooleanStatus(c, FMI2_TERMINATED, i.as_mut_ptr()),
            fmi2GetStringStatus(c, FMI2_PENDING_STATUS, s.as_mut_ptr()),
        ]
    };
    assert!(statuses.iter().all(|&s| s == ERROR), "{statuses:?}");
    assert!(state.is_null() && x[0] == 0.0);
}

/// A pointer that is not an instance of this library (here: a live buffer
/// of zeros) is recognized and refused, not used.
#[test]
fn a_foreign_instance_pointer_is_refused() {
    let mut foreign = [0u64; 8];
    let c: fmi2Component = foreign.as_mut_ptr().cast();
    // SAFETY: `c` points to 64 readable, writable, aligned bytes; the library
    // finds it in no registry of its live instances and does not read it.
    let statuses = unsafe {
        fmi2FreeInstance(c);
        [
            fmi2EnterInitializationMode(c),
            fmi2DoStep(c, 0.0, 1e-3, 0),
            fmi2Reset(c),
        ]
    };
    assert_eq!(statuses, [ERROR; 3]);
    assert_eq!(foreign, [0; 8]);
}

/// Every array or out-parameter NULL where it has to be given: fmi2Error,
/// and the instance stays usable.
#[test]
fn null_arguments_are_errors() {
    let fmu = in_state(S::StepComplete);
    let (vr, x, i) = ([vr::xp], [0.0], [0]);
    let mut out = [0.0];
    let mut state: fmi2FMUstate = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut state), OK);
    let statuses = fmu.with(|c| {
        // SAFETY: every pointer is NULL or points to live locals of at least
        // the length passed; `state` is a live state object. The library
        // checks each NULL before it reads or writes through any pointer.
        unsafe {
            [
                fmi2SetDebugLogging(c, 1, 1, ptr::null()),
                fmi2SetDebugLogging(c, 1, 1, [ptr::null()].as_ptr()),
                fmi2GetReal(c, ptr::null(), 1, out.as_mut_ptr()),
                fmi2GetReal(c, vr.as_ptr(), 1, ptr::null_mut()),
                fmi2SetReal(c, ptr::null(), 1, x.as_ptr()),
                fmi2SetReal(c, vr.as_ptr(), 1, ptr::null()),
                fmi2GetInteger(c, ptr::null(), 1, ptr::null_mut()),
                fmi2SetInteger(c, ptr::null(), 1, i.as_ptr()),
                fmi2GetBoolean(c, vr.as_ptr(), 1, ptr::null_mut()),
                fmi2SetBoolean(c, ptr::null(), 1, i.as_ptr()),
                fmi2GetString(c, vr.as_ptr(), 1, ptr::null_mut()),
                fmi2SetString(c, vr.as_ptr(), 1, ptr::null()),
                fmi2GetFMUstate(c, ptr::null_mut()),
                fmi2SetFMUstate(c, ptr::null_mut()),
                fmi2FreeFMUstate(c, ptr::null_mut()),
                fmi2SerializedFMUstateSize(c, ptr::null_mut(), &mut 0),
                fmi2SerializedFMUstateSize(c, state, ptr::null_mut()),
                fmi2SerializeFMUstate(c, ptr::null_mut(), [0 as fmi2Byte; 8].as_mut_ptr(), 8),
                fmi2SerializeFMUstate(c, state, ptr::null_mut(), 1 << 20),
                fmi2DeSerializeFMUstate(c, ptr::null(), 100, &mut ptr::null_mut()),
                fmi2DeSerializeFMUstate(c, [0 as fmi2Byte; 8].as_ptr(), 8, ptr::null_mut()),
                fmi2GetStatus(c, FMI2_DO_STEP_STATUS, ptr::null_mut()),
                fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, ptr::null_mut()),
                fmi2GetIntegerStatus(c, FMI2_DO_STEP_STATUS, ptr::null_mut()),
                fmi2GetBooleanStatus(c, FMI2_TERMINATED, ptr::null_mut()),
                fmi2GetStringStatus(c, FMI2_PENDING_STATUS, ptr::null_mut()),
            ]
        }
    });
    let wrong: Vec<_> = statuses
        .iter()
        .enumerate()
        .filter(|(_, s)| **s != ERROR)
        .collect();
    assert!(wrong.is_empty(), "(index, status) not fmi2Error: {wrong:?}");
    // n = 0 with NULL arrays is a call that does nothing.
    let empty = fmu.with(|c| {
        // SAFETY: n = 0: no pointer is read or written.
        unsafe {
            [
                fmi2GetReal(c, ptr::null(), 0, ptr::null_mut()),
                fmi2SetReal(c, ptr::null(), 0, ptr::null()),
                fmi2SetDebugLogging(c, 0, 0, ptr::null()),
            ]
        }
    });
    assert_eq!(empty, [OK; 3]);
    assert_eq!(fmu.free_state(&mut state), OK);
    assert!(state.is_null());
    assert_eq!(fmu.step(1e-3, 1e-3), OK, "still usable");
}

// ----- Values -------------------------------------------------------------------

/// Value references no variable has: a gap, the one past the last, the largest.
fn unknown_value_references() -> Vec<u32> {
    let known: Vec<u32> = (CranePlant::description().variables.iter())
        .map(|v| v.value_reference)
        .collect();
    let max = *known.iter().max().unwrap();
    let gap = (0..max)
        .find(|r| !known.contains(r))
        .expect("the table has gaps");
    vec![gap, max + 1, max + 1000, u32::MAX]
}

fn parameters() -> Vec<(u32, f64)> {
    vec![
        (vr::A1, 1.1e-2),
        (vr::A2, 7.5e-3),
        (vr::l, 0.9),
        (vr::beta, 1.4e9),
        (vr::M1, 120.0),
        (vr::M2, 3.3e4),
        (vr::K, 4.0e7),
        (vr::B, 9.0e4),
        (vr::Bp, 4.0e3),
        (vr::Kq, 1.9e-3),
        (vr::Kc, 1.5e-11),
        (vr::wv, 90.0),
        (vr::zv, 0.65),
        (vr::xp0, 0.3),
    ]
}

#[test]
fn set_and_get_round_trip_bit_for_bit() {
    let (vrs, values): (Vec<u32>, Vec<f64>) = parameters().into_iter().unzip();
    let fmu = new();
    assert_eq!(fmu.set(&vrs, &values), OK);
    assert_eq!(fmu.set(&[vr::u, vr::f], &[-0.375, 1234.5]), OK);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(bits(&fmu.get(&vrs).unwrap()), bits(&values));
    assert_eq!(
        bits(&fmu.get(&[vr::f, vr::u]).unwrap()),
        bits(&[1234.5, -0.375])
    );
    // The initial outputs follow from the parameters: at rest at xp0.
    assert_eq!(fmu.get1(vr::xp), 0.3);
    assert_eq!(fmu.get1(vr::xL), 0.3);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(bits(&fmu.get(&vrs).unwrap()), bits(&values));
    // Repeated and reordered value references are fine.
    let y = fmu.get(&[vr::xp, vr::xp, vr::A1]).unwrap();
    assert_eq!(y, [0.3, 0.3, 1.1e-2]);
    // Every Real variable of the description can be read after initialization.
    let all: Vec<u32> = (CranePlant::description().variables.iter())
        .filter(|v| matches!(v.kind, modeldesc::Kind::Real { .. }))
        .map(|v| v.value_reference)
        .collect();
    assert!(fmu.get(&all).unwrap().iter().all(|x| x.is_finite()));
}

#[test]
fn bad_value_references_and_values_are_refused_and_change_nothing() {
    let fmu = in_state(S::StepComplete);
    let before = fmu.get(&[vr::u, vr::M2]).unwrap();
    let mut out = [7.0, 7.0];
    for bad in unknown_value_references() {
        assert_eq!(fmu.get_into(&[vr::xp, bad], &mut out), ERROR, "vr {bad}");
        assert_eq!(out, [7.0, 7.0], "nothing written on error");
        assert_eq!(fmu.set(&[vr::u, bad], &[0.5, 0.0]), ERROR, "vr {bad}");
    }
    // Real variables through the other types' functions.
    assert_eq!(fmu.get_integer(&[vr::xp]), ERROR);
    assert_eq!(fmu.get_boolean(&[vr::u]), ERROR);
    assert_eq!(fmu.get_string(&[vr::u]), ERROR);
    assert_eq!(fmu.set_integer(&[vr::u], &[1]), ERROR);
    assert_eq!(fmu.set_boolean(&[vr::u], &[1]), ERROR);
    assert_eq!(fmu.set_string(&[vr::u]), ERROR);
    // Non-finite inputs, outputs, fixed parameters now, out-of-range parameters.
    for (vrs, values) in [
        (vec![vr::u], vec![f64::NAN]),
        (vec![vr::f], vec![f64::INFINITY]),
        (vec![vr::u, vr::f], vec![0.5, f64::NEG_INFINITY]),
        (vec![vr::xp], vec![0.1]),
        (vec![vr::A1], vec![1e-2]),
        (vec![vr::M2], vec![-1.0]),
        (vec![vr::M2], vec![0.0]),
        (vec![vr::M2], vec![f64::NAN]),
        (vec![vr::u, vr::M2], vec![0.5, -5.0]),
    ] {
        assert_eq!(fmu.set(&vrs, &values), ERROR, "{vrs:?} = {values:?}");
        assert_eq!(
            bits(&fmu.get(&[vr::u, vr::M2]).unwrap()),
            bits(&before),
            "all or nothing"
        );
    }
    assert_eq!(fmu.step(1e-3, 1e-3), OK, "still usable");
}

#[test]
fn parameters_are_checked_in_instantiated_mode_and_together_at_exit() {
    let fmu = new();
    for (v, bad) in [
        (vr::A1, 0.0),
        (vr::beta, -1e9),
        (vr::B, -1.0),
        (vr::xp0, -0.1),
        (vr::zv, f64::NAN),
    ] {
        assert_eq!(fmu.set(&[v], &[bad]), ERROR, "vr {v} = {bad}");
    }
    // xp0 within its own range but beyond the stroke l: refused when the model is built.
    assert_eq!(fmu.set(&[vr::xp0, vr::l], &[0.9, 0.8]), OK);
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), ERROR);
    assert_eq!(
        fmu.set(&[vr::xp0], &[0.5]),
        OK,
        "still in initialization mode"
    );
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.get1(vr::xp), 0.5);
}

#[test]
fn a_tunable_parameter_changes_the_dynamics_and_keeps_the_state() {
    let (a, b) = (running(), running());
    for f in [&a, &b] {
        assert_eq!(f.set(&[vr::u], &[1.0]), OK);
        f.steps(0.0, 100, 1e-3);
    }
    assert_eq!(bits(&outputs(&a)), bits(&outputs(&b)));
    assert_eq!(b.set(&[vr::M2], &[2e4]), OK);
    assert_eq!(
        bits(&outputs(&a)[..1]),
        bits(&outputs(&b)[..1]),
        "the state is kept"
    );
    a.steps(0.1, 100, 1e-3);
    b.steps(0.1, 100, 1e-3);
    assert_ne!(
        a.get1(vr::aL),
        b.get1(vr::aL),
        "a lighter load moves otherwise"
    );
}

// ----- Steps ----------------------------------------------------------------------

#[test]
fn step_arguments_are_checked() {
    let fmu = in_state(S::Initialization);
    assert_eq!(fmu.exit(), OK);
    // Stop time 1.0 (set by in_state).
    for (t, h) in [
        (0.0, 0.0),
        (0.0, -1e-3),
        (0.0, f64::NAN),
        (0.0, f64::INFINITY),
        (f64::NAN, 1e-3),
        (1e-3, 1e-3),
        (-1e-3, 1e-3),
        (0.0, 1.5),
    ] {
        assert_eq!(fmu.step(t, h), ERROR, "t = {t}, h = {h}");
    }
    assert_eq!(fmu.last_time(), Ok(0.0), "refused steps do not advance");
    // Rounding in the master's time is tolerated.
    assert_eq!(fmu.step(1e-13, 0.25), OK);
    assert_eq!(fmu.step(0.25 - 1e-12, 0.25), OK);
    // Variable step sizes; the last one ends exactly at the stop time.
    assert_eq!(fmu.step(0.5, 0.125), OK);
    assert_eq!(fmu.step(0.625, 0.375), OK);
    assert_eq!(fmu.last_time(), Ok(1.0));
    assert_eq!(fmu.step(1.0, 1e-3), ERROR, "past the stop time");
    assert_eq!(fmu.terminate(), OK);
}

/// The discretization is exact, so with the inputs held one step of 2h and
/// two of h end in the same state (up to rounding).
#[test]
fn step_size_does_not_change_the_result() {
    let (one, two) = (running(), running());
    for f in [&one, &two] {
        assert_eq!(f.set(&[vr::u, vr::f], &[0.6, 2e3]), OK);
    }
    let mut t = 0.0;
    for _ in 0..50 {
        assert_eq!(one.step(t, 4e-3), OK);
        t = two.steps(t, 4, 1e-3);
    }
    for (k, (a, b)) in outputs(&one).iter().zip(outputs(&two)).enumerate() {
        let scale = a.abs().max(b.abs()).max(1e-12);
        assert!((a - b).abs() <= 1e-9 * scale, "output {k}: {a} vs {b}");
    }
}

#[test]
fn step_from_start_time_other_than_zero() {
    let fmu = new();
    assert_eq!(fmu.setup(100.0, Some(101.0)), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.step(0.0, 1e-3), ERROR);
    fmu.steps(100.0, 10, 0.1);
    assert!((fmu.last_time().unwrap() - 101.0).abs() < 1e-9);
    assert_eq!(
        fmu.step(fmu.last_time().unwrap(), 0.01),
        ERROR,
        "past the stop time"
    );
}

// ----- FMU state --------------------------------------------------------------------

/// Outputs of `n` steps of 1 ms with u following a small pattern, from `t`.
fn run(fmu: &Fmu, t: f64, n: usize) -> Vec<u64> {
    let mut out = Vec::new();
    for k in 0..n {
        let u = [0.3, -0.8, 1.0, 0.0][k % 4];
        assert_eq!(fmu.set(&[vr::u], &[u]), OK);
        assert_eq!(fmu.step(t + k as f64 * 1e-3, 1e-3), OK);
        out.extend(bits(&outputs(fmu)));
    }
    out
}

#[test]
fn fmu_state_round_trips_bit_identical() {
    let fmu = running();
    assert_eq!(fmu.set(&[vr::M2], &[4e4]), OK);
    run(&fmu, 0.0, 123);
    let t0 = fmu.last_time().unwrap();
    let mut saved = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut saved), OK);
    let bytes = fmu.serialize(saved).unwrap();
    assert_eq!(
        fmu.serialize(saved).unwrap(),
        bytes,
        "serializing is deterministic"
    );
    let reference = run(&fmu, t0, 200);

    // Back through the state object, twice.
    for _ in 0..2 {
        assert_eq!(fmu.set_state(saved), OK);
        assert_eq!(fmu.last_time(), Ok(t0));
        assert_eq!(run(&fmu, t0, 200), reference);
    }
    // The state object holds its own copy: a later get into it overwrites it.
    assert_eq!(fmu.get_state(&mut saved), OK);
    assert_ne!(fmu.serialize(saved).unwrap(), bytes);

    // Back from the bytes, in this instance and in a fresh one (its tunable
    // M2 still at the start value: the state carries it).
    let other = new();
    for f in [&fmu, &other] {
        let mut restored = ptr::null_mut();
        assert_eq!(f.deserialize(&bytes, &mut restored), OK);
        assert_eq!(f.serialize(restored).unwrap(), bytes);
        assert_eq!(f.set_state(restored), OK);
        assert_eq!(f.get1(vr::M2), 4e4);
        assert_eq!(run(f, t0, 200), reference);
        assert_eq!(f.free_state(&mut restored), OK);
        assert!(restored.is_null());
    }
    // Deserializing into an existing state object replaces its contents.
    assert_eq!(fmu.deserialize(&bytes, &mut saved), OK);
    assert_eq!(fmu.serialize(saved).unwrap(), bytes);
    assert_eq!(fmu.free_state(&mut saved), OK);
    assert_eq!(fmu.free_state(&mut saved), OK, "freeing NULL does nothing");
}

#[test]
fn fmu_state_restores_the_mode_too() {
    let fmu = in_state(S::Initialization);
    let mut init = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut init), OK);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    assert_eq!(fmu.set_state(init), OK);
    assert_eq!(fmu.step(0.0, 1e-3), ERROR, "back in initialization mode");
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.step(0.0, 1e-3), OK);
    assert_eq!(fmu.free_state(&mut init), OK);
}

#[test]
fn corrupted_or_foreign_serialized_state_is_refused() {
    let fmu = in_state(S::StepComplete);
    let mut saved = ptr::null_mut();
    assert_eq!(fmu.get_state(&mut saved), OK);
    let bytes = fmu.serialize(saved).unwrap();
    let before = bits(&outputs(&fmu));
    let mut bad_inputs: Vec<Vec<u8>> = vec![
        Vec::new(),
        vec![0; bytes.len()],
        bytes[..bytes.len() - 1].to_vec(),
        bytes[1..].to_vec(),
        [bytes.as_slice(), &[0]].concat(),
    ];
    // Every byte flipped in turn (the checksum catches each one).
    for i in 0..bytes.len() {
        let mut b = bytes.clone();
        b[i] ^= 0x01 << (i % 8);
        bad_inputs.push(b);
    }
    for bad in &bad_inputs {
        let mut slot = ptr::null_mut();
        assert_eq!(
            fmu.deserialize(bad, &mut slot),
            ERROR,
            "{} bytes",
            bad.len()
        );
        assert!(slot.is_null(), "nothing allocated");
        // Into an existing state object: refused, and the object keeps its contents.
        assert_eq!(fmu.deserialize(bad, &mut saved), ERROR);
    }
    assert_eq!(fmu.serialize(saved).unwrap(), bytes);
    assert_eq!(bits(&outputs(&fmu)), before, "the instance did not change");
    // A state of another model (the same bytes sealed under another GUID).
    let payload = fmu_core::snapshot::open(&CranePlant::description().guid(), &bytes).unwrap();
    let foreign = fmu_core::snapshot::seal("{another-model}", payload);
    assert_eq!(fmu.deserialize(&foreign, &mut ptr::null_mut()), ERROR);
    assert_eq!(fmu.free_state(&mut saved), OK);
    assert_eq!(fmu.step(1e-3, 1e-3), OK, "still usable");
}

/// Sealed bytes (valid header and checksum) of a hand-written payload in the
/// layout of `Instance::payload`: mode `state`, t = 0, no model state.
fn hand_made_state(state: u64) -> Vec<u8> {
    hand_made_state_with(state, |_| ())
}

/// As `hand_made_state`, with the start values changed by `edit`.
fn hand_made_state_with(state: u64, edit: impl Fn(&mut fmu_core::Values)) -> Vec<u8> {
    hand_made_model_state(state, edit, None)
}

/// As `hand_made_state_with`, with the model's own sections `model` if given.
fn hand_made_model_state(
    state: u64,
    edit: impl Fn(&mut fmu_core::Values),
    model: Option<&[u8]>,
) -> Vec<u8> {
    let md = CranePlant::description();
    let mut values = fmu_core::values::Table::new(&md).start_values();
    edit(&mut values);
    let mut w = fmu_core::StateWriter::default();
    w.u64(state);
    w.f64(0.0); // time
    w.f64(0.0); // start time
    w.bool(false);
    w.f64(0.0); // no tolerance
    w.bool(false);
    w.f64(0.0); // no stop time
    w.f64s(values.as_slice());
    w.bool(model.is_some());
    if let Some(m) = model {
        w.bytes(m);
    }
    fmu_core::snapshot::seal(&md.guid(), &w.into_bytes())
}

/// The model's sections of a crafted state go through the same checks: a
/// non-finite state, a section of another length or name, a generator in
/// its forbidden state are refused and the instance is unchanged; the same
/// layout with valid numbers is accepted, which shows the layout is right.
#[test]
fn a_crafted_model_state_is_refused_by_section() {
    let linear = |x: &[f64], name: &str, xoshiro: [u64; 4]| {
        fmu_core::snapshot::to_bytes(|w| {
            w.part("linear", |w| {
                w.reals(name, x);
                w.part("noise", |w| {
                    w.reals("sample", &[0.0; 3]);
                    w.part("generator", |w| {
                        w.words("xoshiro", &xoshiro);
                        w.flag("has_spare", false);
                        w.real("spare", 0.0);
                    });
                });
            })
        })
    };
    let good = [1, 2, 3, 4];
    let fmu = in_state(S::StepComplete);
    let t = fmu.last_time().expect("a running instance");
    let mut nan = [0.0; 8];
    nan[3] = f64::NAN;
    for bad in [
        linear(&nan, "x", good),
        linear(&[0.0; 7], "x", good),
        linear(&[0.0; 8], "state", good),
        linear(&[0.0; 8], "x", [0; 4]),
    ] {
        let bytes = hand_made_model_state(4, |_| (), Some(&bad));
        assert_eq!(restore(&fmu, &bytes), ERROR);
    }
    assert_eq!(fmu.last_time(), Ok(t), "unchanged");
    assert_eq!(fmu.step(t, 1e-3), OK, "still running");
    let ok = hand_made_model_state(4, |_| (), Some(&linear(&[0.0; 8], "x", good)));
    assert_eq!(restore(&fmu, &ok), OK);
}

/// Deserialize and set `bytes`; the first status that is not fmi2OK.
fn restore(fmu: &Fmu, bytes: &[u8]) -> fmi2Status {
    let mut slot = ptr::null_mut();
    match fmu.deserialize(bytes, &mut slot) {
        OK => {
            let s = fmu.set_state(slot);
            assert_eq!(fmu.free_state(&mut slot), OK);
            s
        }
        s => s,
    }
}

/// A payload no instance can have written: mode "step complete" without a
/// model state. Before the check in `Instance::restore_state` it was accepted
/// and the next fmi2DoStep reached an `expect`: the panic was caught
/// (fmi2Fatal, the instance lost), where the standard asks for fmi2Error at
/// restore. The same bytes in mode "instantiated" are valid, which shows the
/// hand-made layout is right and the refusal is for the missing model.
#[test]
fn hand_made_inconsistent_state_is_refused_not_a_panic() {
    let fmu = in_state(S::StepComplete);
    assert_eq!(
        restore(&fmu, &hand_made_state(4)),
        ERROR,
        "step complete, no model"
    );
    assert_eq!(
        fmu.step(1e-3, 1e-3),
        OK,
        "not fatal: the instance is unchanged"
    );
    assert_eq!(
        restore(&fmu, &hand_made_state(1)),
        OK,
        "instantiated, no model"
    );
    assert_eq!(fmu.step(0.0, 1e-3), ERROR, "now in mode instantiated");
    assert_eq!(fmu.setup(0.0, None), OK);
    assert_eq!(fmu.enter(), OK);
    assert_eq!(fmu.exit(), OK);
    assert_eq!(fmu.step(0.0, 1e-3), OK);
}

/// An FMU state object belongs to the library, not to one instance.
#[test]
fn a_state_object_can_be_used_by_another_instance() {
    let (a, b) = (running(), running());
    run(&a, 0.0, 50);
    let mut s = ptr::null_mut();
    assert_eq!(a.get_state(&mut s), OK);
    let reference = run(&a, 0.05, 50);
    assert_eq!(b.set_state(s), OK);
    assert_eq!(run(&b, 0.05, 50), reference);
    assert_eq!(b.free_state(&mut s), OK);
}

// ----- Independence -------------------------------------------------------------------

#[test]
fn two_instances_interleaved_are_independent() {
    let solo = running();
    let reference = run(&solo, 0.0, 300);
    drop(solo);
    let (a, b) = (running(), running());
    assert_eq!(b.set(&[vr::M2, vr::f], &[2e4, -5e3]), OK);
    let mut got = Vec::new();
    for k in 0..300 {
        let t = k as f64 * 1e-3;
        let u = [0.3, -0.8, 1.0, 0.0][k % 4];
        assert_eq!(a.set(&[vr::u], &[u]), OK);
        assert_eq!(b.set(&[vr::u], &[-u]), OK);
        assert_eq!(b.step(t, 1e-3), OK);
        assert_eq!(a.step(t, 1e-3), OK);
        got.extend(bits(&outputs(&a)));
        outputs(&b);
    }
    assert_eq!(got, reference, "b did not disturb a");
    assert_eq!(b.reset(), OK);
    assert_eq!(a.step(0.3, 1e-3), OK, "b's reset did not touch a");
}

#[test]
fn instances_on_threads_give_the_serial_result() {
    let reference = run(&running(), 0.0, 500);
    let handles: Vec<_> = (0..4)
        .map(|_| {
            let fmu = running();
            std::thread::spawn(move || run(&fmu, 0.0, 500))
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), reference);
    }
}

#[test]
fn debug_logging_categories_are_checked() {
    let fmu = new();
    assert_eq!(fmu.debug_logging(true, &[]), OK);
    assert_eq!(fmu.debug_logging(true, &[c"logStatusError", c"logAll"]), OK);
    assert_eq!(fmu.debug_logging(true, &[c"noSuchCategory"]), ERROR);
    assert_eq!(fmu.debug_logging(false, &[]), OK);
    assert_eq!(fmu.setup(0.0, None), OK, "still usable");
}

// ----- Steps beyond what the model can represent ---------------------------------

/// A step that leaves the state non-finite is an error, never fmi2OK with NaN.
#[test]
fn a_step_that_makes_the_state_non_finite_is_an_error() {
    let fmu = running();
    assert_eq!(fmu.step(0.0, 1e300), ERROR);
}

// ----- Boundaries a hostile importer probes -------------------------------------

/// A crafted state (valid seal) whose values fmi2SetReal would refuse is
/// refused at deserialization and at restore; the instance is unchanged.
#[test]
fn a_crafted_state_with_values_a_set_refuses_is_refused() {
    let fmu = in_state(S::StepComplete);
    for (v, x) in [
        (vr::u, f64::NAN),
        (vr::M1, -1.0),
        (vr::A1, 1e300),
        (vr::model, 3.0),
        // Integers within their declared 32-bit type.
        (vr::seed, 2f64.powi(31)),
        (vr::seed, 1e300),
    ] {
        let bytes = hand_made_state_with(1, |values| values.set(v, x));
        let mut slot = ptr::null_mut();
        assert_eq!(fmu.deserialize(&bytes, &mut slot), ERROR, "vr {v} = {x}");
        assert!(slot.is_null());
    }
    assert_eq!(fmu.step(1e-3, 1e-3), OK, "unchanged: still stepping");
}

/// Physically impossible parameters and inputs are refused when set.
#[test]
fn values_beyond_physics_are_refused_at_set() {
    let fmu = new();
    for (v, bad) in [
        (vr::A1, 1e300),
        (vr::M2, 1e-300),
        (vr::M2, 5e-324),
        (vr::wv, 1e12),
        (vr::f, 1e308),
        (vr::K, 1e20),
    ] {
        assert_eq!(fmu.set(&[v], &[bad]), ERROR, "vr {v} = {bad}");
    }
    fmu.initialize();
    assert_eq!(
        fmu.set(&[vr::M2], &[5e-324]),
        ERROR,
        "retune to a denormal mass"
    );
    assert_eq!(fmu.get1(vr::M2), 6e4);
    assert_eq!(fmu.step(0.0, 1e-3), OK);
}

/// The declared ModelStructure dependencies are the feedthrough measured
/// through the C API: each input changed, every Real output read without a
/// step, in both variants.
#[test]
fn declared_dependencies_are_the_measured_feedthrough() {
    use modeldesc::{Causality, Kind};
    let md = CranePlant::description();
    let inputs: Vec<_> = (md.variables.iter())
        .filter(|v| v.causality == Causality::Input)
        .collect();
    let outputs: Vec<_> = (md.variables.iter())
        .filter(|v| v.causality == Causality::Output && matches!(v.kind, Kind::Real { .. }))
        .collect();
    let out_vrs: Vec<u32> = outputs.iter().map(|v| v.value_reference).collect();
    for model in [1, 2] {
        let fmu = new();
        assert_eq!(fmu.set_integer(&[vr::model], &[model]), OK);
        fmu.initialize();
        assert_eq!(fmu.set(&[vr::u, vr::f], &[0.4, 1e3]), OK);
        let t = fmu.steps(0.0, 50, 1e-3);
        for i in &inputs {
            let before = fmu.get(&out_vrs).unwrap();
            let old = fmu.get1(i.value_reference);
            assert_eq!(fmu.set(&[i.value_reference], &[old * 1.5 + 0.1]), OK);
            let after = fmu.get(&out_vrs).unwrap();
            assert_eq!(fmu.set(&[i.value_reference], &[old]), OK);
            for (k, o) in outputs.iter().enumerate() {
                let declared = (md.dependencies(o).iter())
                    .any(|&(index, _)| md.variables[index - 1].name == i.name);
                let changed = before[k].to_bits() != after[k].to_bits();
                assert_eq!(changed, declared, "model {model}: {} <- {}", o.name, i.name);
            }
        }
        assert_eq!(fmu.step(t, 1e-3), OK);
    }
}
