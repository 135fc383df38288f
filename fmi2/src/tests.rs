//! The FMI 2.0 C functions on the first-order lag of `fmu_core::lag`:
//! NULL arguments, illegal call sequence, panics, FMU state, freed pointers.

use fmu_core::Model;
use fmu_core::lag::Lag;

fmu_core::model_hook!(Lag);

/// The C boundary: NULL arguments, illegal call sequence and panics.
mod c_abi {
    use std::ffi::CString;
    use std::ptr;

    use crate::ffi::*;
    use crate::types::*;

    use fmu_core::Model;
    use fmu_core::lag::{Lag, vr};

    fn instantiate() -> fmi2Component {
        let guid = CString::new(Lag::description().guid()).unwrap();
        let functions = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        };
        unsafe {
            fmi2Instantiate(
                c"lag".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                ptr::null(),
                &functions,
                0,
                0,
            )
        }
    }

    #[test]
    fn wrong_guid_or_type_gives_null() {
        let functions = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        };
        let c = unsafe {
            fmi2Instantiate(
                c"x".as_ptr(),
                FMI2_CO_SIMULATION,
                c"{0}".as_ptr(),
                ptr::null(),
                &functions,
                0,
                0,
            )
        };
        assert!(c.is_null());
        let guid = CString::new(Lag::description().guid()).unwrap();
        let c = unsafe {
            fmi2Instantiate(
                c"x".as_ptr(),
                FMI2_MODEL_EXCHANGE,
                guid.as_ptr(),
                ptr::null(),
                &functions,
                0,
                0,
            )
        };
        assert!(c.is_null());
        let c = unsafe {
            fmi2Instantiate(
                c"x".as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                ptr::null(),
                ptr::null(),
                0,
                0,
            )
        };
        assert!(c.is_null());
    }

    #[test]
    fn null_pointers_and_wrong_state_are_errors_not_crashes() {
        unsafe {
            assert_eq!(fmi2DoStep(ptr::null_mut(), 0.0, 0.1, 0), 3);
            let c = instantiate();
            assert!(!c.is_null());
            assert_eq!(
                fmi2DoStep(c, 0.0, 0.1, 0),
                3,
                "doStep before initialization"
            );
            assert_eq!(fmi2ExitInitializationMode(c), 3, "exit before enter");
            assert_eq!(fmi2SetReal(c, ptr::null(), 1, ptr::null()), 3);
            assert_eq!(
                fmi2SetReal(c, ptr::null(), 0, ptr::null()),
                0,
                "n = 0 with NULL is fine"
            );
            assert_eq!(fmi2EnterInitializationMode(c), 0);
            assert_eq!(fmi2ExitInitializationMode(c), 0);
            let mut y = 0.0;
            assert_eq!(fmi2GetReal(c, &vr::y, 1, ptr::null_mut()), 3);
            assert_eq!(fmi2GetReal(c, &vr::y, 1, &mut y), 0);
            assert_eq!(fmi2GetFMUstate(c, ptr::null_mut()), 3);
            assert_eq!(fmi2SetFMUstate(c, ptr::null_mut()), 3);
            assert_eq!(fmi2CancelStep(c), 3);
            assert_eq!(
                fmi2GetDirectionalDerivative(
                    c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null(),
                    ptr::null_mut()
                ),
                3
            );
            assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), 0, "still usable");
            fmi2FreeInstance(c);
            fmi2FreeInstance(ptr::null_mut());
        }
    }

    #[test]
    fn a_panic_in_the_model_becomes_fatal_and_the_instance_can_be_freed() {
        unsafe {
            let c = instantiate();
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            assert_eq!(fmi2SetReal(c, &vr::u, 1, &1e7), 0);
            assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), 4);
            assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), 4, "fatal stays fatal");
            fmi2FreeInstance(c);
        }
    }

    #[test]
    fn fmu_state_through_the_c_functions() {
        unsafe {
            let c = instantiate();
            fmi2EnterInitializationMode(c);
            fmi2ExitInitializationMode(c);
            fmi2SetReal(c, &vr::u, 1, &1.0);
            let mut s: fmi2FMUstate = ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut s), 0);
            let mut n = 0usize;
            assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut n), 0);
            let mut buf = vec![0 as fmi2Byte; n];
            assert_eq!(
                fmi2SerializeFMUstate(c, s, buf.as_mut_ptr(), n - 1),
                3,
                "buffer too small"
            );
            assert_eq!(fmi2SerializeFMUstate(c, s, buf.as_mut_ptr(), n), 0);
            let mut s2: fmi2FMUstate = ptr::null_mut();
            assert_eq!(fmi2DeSerializeFMUstate(c, buf.as_ptr(), n, &mut s2), 0);
            buf[n / 2] ^= 1;
            let mut s3: fmi2FMUstate = ptr::null_mut();
            assert_eq!(fmi2DeSerializeFMUstate(c, buf.as_ptr(), n, &mut s3), 3);
            assert!(s3.is_null());
            assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), 0);
            assert_eq!(fmi2SetFMUstate(c, s2), 0);
            let mut t = -1.0;
            assert_eq!(fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t), 0);
            assert_eq!(t, 0.0);
            assert_eq!(fmi2FreeFMUstate(c, &mut s), 0);
            assert!(s.is_null());
            assert_eq!(fmi2FreeFMUstate(c, &mut s2), 0);
            fmi2FreeInstance(c);
        }
    }
}

/// After fmi2FreeInstance / fmi2FreeFMUstate the pointers are no longer
/// live: calls with them are refused without reading the freed memory (the
/// registry is consulted first; valgrind checks this from C).
#[test]
fn freed_pointers_are_refused_without_being_read() {
    use crate::ffi::*;
    unsafe {
        let c = c_abi_instantiate();
        assert_eq!(fmi2EnterInitializationMode(c), 0);
        assert_eq!(fmi2ExitInitializationMode(c), 0);
        let mut s: crate::types::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut s), 0);
        let dangling = s;
        assert_eq!(fmi2FreeFMUstate(c, &mut s), 0);
        assert_eq!(fmi2SetFMUstate(c, dangling), 3, "a freed FMU state");
        let mut again = dangling;
        assert_eq!(fmi2FreeFMUstate(c, &mut again), 3, "freed twice");
        fmi2FreeInstance(c);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), 3, "a freed instance");
        assert_eq!(fmi2Reset(c), 3);
        fmi2FreeInstance(c); // twice: ignored
    }
}

fn c_abi_instantiate() -> crate::types::fmi2Component {
    let guid = std::ffi::CString::new(Lag::description().guid()).unwrap();
    let functions = crate::types::fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    unsafe {
        crate::ffi::fmi2Instantiate(
            c"lag".as_ptr(),
            crate::types::FMI2_CO_SIMULATION,
            guid.as_ptr(),
            std::ptr::null(),
            &functions,
            0,
            0,
        )
    }
}
